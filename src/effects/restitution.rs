//! Pair rules: the restitution of each collision (elastic, constant `r`, the TC model)
//! and the ideal gas without collisions.

use crate::core::persist::{CheckpointError, Reader, Writer};
use crate::core::seams::PairRule;

/// Elastic collisions, `r = 1`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Elastic;

impl<const D: usize> PairRule<D> for Elastic {
    #[inline(always)]
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        1.0
    }
}

/// No pair collisions at all: the disks pass through each other (an ideal gas, for the
/// bath checks of PHYSICS.md §4.2).
#[derive(Clone, Copy, Debug, Default)]
pub struct Ghost;

impl<const D: usize> PairRule<D> for Ghost {
    const COLLIDES: bool = false;
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        1.0
    }
}

/// Constant restitution `r`.
#[derive(Clone, Copy, Debug)]
pub struct Constant(pub f64);

impl<const D: usize> PairRule<D> for Constant {
    #[inline(always)]
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        self.0
    }
}

/// The TC model (Luding & McNamara, Granular Matter 1, 113 (1998)): a collision
/// dissipates with restitution `r` only if **both** partners' previous collisions lie at
/// least `t_c` in the past; otherwise it is elastic. Removes inelastic collapse.
///
/// Does not guarantee: the dynamics is unchanged only to `O(ω t_c)`; the fraction of
/// collisions made elastic is about `2 ω t_c` in a homogeneous gas (PHYSICS.md §3.4).
#[derive(Clone, Debug)]
pub struct Tc {
    /// Restitution of a dissipative collision.
    pub r: f64,
    /// Contact duration `t_c`.
    pub tc: f64,
    last: Vec<f64>,
    overrides: u64,
}

impl Tc {
    /// TC rule for `n` particles, none of which has collided yet.
    pub fn new(r: f64, tc: f64, n: usize) -> Self {
        Tc {
            r,
            tc,
            last: vec![f64::NEG_INFINITY; n],
            overrides: 0,
        }
    }

    /// Collisions made elastic so far (the [`PairRule`] method, callable without naming
    /// the dimension).
    pub fn elastic_overrides(&self) -> u64 {
        self.overrides
    }
}

impl<const D: usize> PairRule<D> for Tc {
    #[inline]
    fn restitution(&mut self, i: usize, j: usize, t: f64) -> f64 {
        let recent = t - self.last[i] < self.tc || t - self.last[j] < self.tc;
        self.last[i] = t;
        self.last[j] = t;
        if recent {
            self.overrides += 1;
            1.0
        } else {
            self.r
        }
    }
    fn rebase(&mut self, offset: f64) {
        for x in &mut self.last {
            *x -= offset;
        }
    }
    fn elastic_overrides(&self) -> u64 {
        self.overrides
    }
    fn save(&self, w: &mut Writer) {
        w.tag(b"TCMO");
        w.f64s(&self.last);
        w.u64(self.overrides);
    }
    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"TCMO")?;
        self.last = r.f64s("TC last-collision times", Some(self.last.len()))?;
        self.overrides = r.u64()?;
        Ok(())
    }
}

//! Pluggable physics: pair rules (restitution) and one-particle events (bath lines).
//!
//! Each effect is a type; the engine is generic over them, so a scene compiles to
//! exactly the effects it names and an absent effect is a zero-sized no-op that the
//! compiler removes from the hot loop (static dispatch, no run-time flags).

use crate::core::kinematics::{bath_speed, kinetic_energy};
use crate::io::checkpoint::{CheckpointError, Reader, Writer};
use crate::io::scene::{BathLine, SignMode};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A rule giving the restitution coefficient of each collision.
pub trait PairRule {
    /// Whether disks collide at all; `false` only for [`Ghost`] (an ideal gas), and then
    /// the engines skip the pair scans at compile time.
    const COLLIDES: bool = true;
    /// Restitution for a collision of `i` and `j` at time `t`; records what the rule needs.
    fn restitution(&mut self, i: usize, j: usize, t: f64) -> f64;
    /// Shift all stored times by `-offset` (time rebasing).
    fn rebase(&mut self, _offset: f64) {}
    /// Collisions the rule made elastic although `r < 1` (TC model).
    fn elastic_overrides(&self) -> u64 {
        0
    }
    /// Appends the rule's state to a checkpoint (stateless rules write nothing).
    fn save(&self, _w: &mut Writer) {}
    /// Restores what [`PairRule::save`] wrote.
    ///
    /// # Errors
    /// If the saved state does not fit.
    fn load(&mut self, _r: &mut Reader) -> Result<(), CheckpointError> {
        Ok(())
    }
}

/// Elastic collisions, `r = 1`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Elastic;

impl PairRule for Elastic {
    #[inline(always)]
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        1.0
    }
}

/// No pair collisions at all: the disks pass through each other (an ideal gas, for the
/// bath checks of PHYSICS.md §4.2).
#[derive(Clone, Copy, Debug, Default)]
pub struct Ghost;

impl PairRule for Ghost {
    const COLLIDES: bool = false;
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        1.0
    }
}

/// Constant restitution `r`.
#[derive(Clone, Copy, Debug)]
pub struct Constant(pub f64);

impl PairRule for Constant {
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
}

impl PairRule for Tc {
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

/// Result of a bath reset: the energy it injected (may be negative).
pub type EnergyChange = f64;

/// One-particle events tied to horizontal lines (heat baths).
pub trait Baths {
    /// Whether this effect exists (for reporting only; never tested in the hot loop).
    const ACTIVE: bool;
    /// Sets up per-particle state from the initial heights `y`.
    fn init(&mut self, y: &[f64]);
    /// The particle moved vertically by `dy` in free flight.
    fn on_move(&mut self, i: usize, dy: f64);
    /// Absolute time of the next line crossing of particle `i`, from its state at time `t`
    /// with vertical velocity `vy`; infinite if none. A pure function of the state.
    fn crossing_time(&self, i: usize, t: f64, vy: f64) -> f64;
    /// Applies the crossing of particle `i` (already moved to the line): sets `y` exactly on
    /// the line, resets the velocity by Eq. (2) and returns the energy injected.
    fn cross(&mut self, i: usize, mass: f64, y: &mut f64, v: &mut [f64; 2]) -> EnergyChange;
    /// After a collision: resets `v` by Eq. (2) if the particle is within the reset distance
    /// of a line. Returns the energy injected, or `None` if not near a line.
    fn after_collision(&mut self, i: usize, mass: f64, v: &mut [f64; 2]) -> Option<EnergyChange>;
    /// Index of the slab (region between consecutive lines) that particle `i` belongs to.
    fn slab(&self, i: usize) -> usize;
    /// Appends the per-particle state and the random stream's position to a checkpoint.
    fn save(&self, _w: &mut Writer) {}
    /// Restores what [`Baths::save`] wrote.
    ///
    /// # Errors
    /// If the saved state does not fit.
    fn load(&mut self, _r: &mut Reader) -> Result<(), CheckpointError> {
        Ok(())
    }
}

/// No baths: every method is a no-op.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoBaths;

impl Baths for NoBaths {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn init(&mut self, _y: &[f64]) {}
    #[inline(always)]
    fn on_move(&mut self, _i: usize, _dy: f64) {}
    #[inline(always)]
    fn crossing_time(&self, _i: usize, _t: f64, _vy: f64) -> f64 {
        f64::INFINITY
    }
    #[inline(always)]
    fn cross(&mut self, _i: usize, _m: f64, _y: &mut f64, _v: &mut [f64; 2]) -> EnergyChange {
        0.0
    }
    #[inline(always)]
    fn after_collision(&mut self, _i: usize, _m: f64, _v: &mut [f64; 2]) -> Option<EnergyChange> {
        None
    }
    #[inline(always)]
    fn slab(&self, _i: usize) -> usize {
        0
    }
}

/// Heat-bath lines by the paper's Eq. (2): a particle crossing line `j` gets
/// `v' = ± v^{T_j} v/|v|`, with `v^{T_j} = √(2T_j/m) √(−ln U)` (Eqs. (3)–(4)); the same
/// reset is applied after a collision to a particle whose centre is closer than the
/// reset distance to a line (the paper: `a_L`).
///
/// Each particle belongs to a slab (between two consecutive lines, periodic) and carries
/// its height above the slab's lower line, `ζ ∈ [0, w]`. Crossings are predicted from
/// `ζ`, so a particle placed exactly on a line after a crossing belongs to the side its
/// new velocity points into and never re-crosses at zero time. A particle at rest gets
/// a uniformly random direction. Random numbers come from a ChaCha8 stream.
#[derive(Clone, Debug)]
pub struct Lines {
    lines: Vec<BathLine>,
    widths: Vec<f64>,
    ly: f64,
    reset_distance: f64,
    slab: Vec<u32>,
    zeta: Vec<f64>,
    rng: ChaCha8Rng,
    /// Number of post-collision resets applied.
    pub resets: u64,
}

impl Lines {
    /// Lines sorted by `z` (as the scene gives them), in a box of height `ly`.
    pub fn new(lines: Vec<BathLine>, ly: f64, reset_distance: f64, rng: ChaCha8Rng) -> Self {
        let m = lines.len();
        let widths = (0..m)
            .map(|s| {
                if s + 1 < m {
                    lines[s + 1].z - lines[s].z
                } else {
                    lines[0].z + ly - lines[m - 1].z
                }
            })
            .collect();
        Lines {
            lines,
            widths,
            ly,
            reset_distance,
            slab: Vec::new(),
            zeta: Vec::new(),
            rng,
            resets: 0,
        }
    }

    /// A uniform number in (0, 1], portable: `1 − k 2⁻⁵³` for a 53-bit integer `k`.
    #[inline]
    fn uniform_open0(&mut self) -> f64 {
        1.0 - (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// New velocity by Eq. (2) for a particle of mass `mass` at line `line`. After a
    /// collision (`crossing == false`) the "always −" rule keeps the direction instead:
    /// reversing both partners of a collision next to a reflecting line would send them
    /// back into each other, forever.
    fn reset(&mut self, line: usize, mass: f64, v: &mut [f64; 2], crossing: bool) -> EnergyChange {
        let before = kinetic_energy(mass, *v);
        let speed = bath_speed(self.lines[line].temperature, mass, self.uniform_open0());
        let sign = match self.lines[line].sign {
            SignMode::Plus => 1.0,
            SignMode::Minus if crossing => -1.0,
            SignMode::Minus => 1.0,
            SignMode::Random => {
                if self.rng.next_u32() & 1 == 0 {
                    1.0
                } else {
                    -1.0
                }
            }
        };
        let norm = (v[0] * v[0] + v[1] * v[1]).sqrt();
        let dir = if norm > 0.0 {
            [v[0] / norm, v[1] / norm]
        } else {
            let phi = 2.0 * std::f64::consts::PI * self.uniform_open0();
            [phi.cos(), phi.sin()]
        };
        *v = [sign * speed * dir[0], sign * speed * dir[1]];
        kinetic_energy(mass, *v) - before
    }

    /// Height above the lower line of the slab, `ζ`.
    pub fn zeta(&self, i: usize) -> f64 {
        self.zeta[i]
    }
}

impl Baths for Lines {
    const ACTIVE: bool = true;

    fn init(&mut self, y: &[f64]) {
        let m = self.lines.len();
        if m == 0 {
            // No lines: every particle in one slab that never ends.
            self.slab = vec![0; y.len()];
            self.zeta = vec![0.0; y.len()];
            self.widths = vec![f64::INFINITY];
            return;
        }
        self.slab = Vec::with_capacity(y.len());
        self.zeta = Vec::with_capacity(y.len());
        for &yi in y {
            // Slab s spans [z_s, z_{s+1}); below the first line is the last slab.
            let s = match self.lines.iter().rposition(|l| l.z <= yi) {
                Some(s) => s,
                None => m - 1,
            };
            let zeta = (yi - self.lines[s].z)
                .rem_euclid(self.ly)
                .min(self.widths[s]);
            self.slab.push(s as u32);
            self.zeta.push(zeta);
        }
    }

    #[inline(always)]
    fn on_move(&mut self, i: usize, dy: f64) {
        self.zeta[i] += dy;
    }

    #[inline]
    fn crossing_time(&self, i: usize, t: f64, vy: f64) -> f64 {
        if self.lines.is_empty() {
            return f64::INFINITY;
        }
        let s = self.slab[i] as usize;
        let z = self.zeta[i];
        if vy > 0.0 {
            t + (self.widths[s] - z).max(0.0) / vy
        } else if vy < 0.0 {
            t + z.max(0.0) / -vy
        } else {
            f64::INFINITY
        }
    }

    fn cross(&mut self, i: usize, mass: f64, y: &mut f64, v: &mut [f64; 2]) -> EnergyChange {
        let m = self.lines.len();
        let s = self.slab[i] as usize;
        // Moving up, the particle meets the upper line of its slab (line s+1); moving
        // down, the lower one (line s).
        let line = if v[1] > 0.0 { (s + 1) % m } else { s };
        *y = self.lines[line].z;
        let de = self.reset(line, mass, v, true);
        if v[1] >= 0.0 {
            // Into the slab above the line: at its lower edge.
            self.slab[i] = line as u32;
            self.zeta[i] = 0.0;
        } else {
            // Into the slab below the line: at its upper edge.
            let below = (line + m - 1) % m;
            self.slab[i] = below as u32;
            self.zeta[i] = self.widths[below];
        }
        de
    }

    fn after_collision(&mut self, i: usize, mass: f64, v: &mut [f64; 2]) -> Option<EnergyChange> {
        if self.lines.is_empty() {
            return None;
        }
        let s = self.slab[i] as usize;
        let z = self.zeta[i];
        let m = self.lines.len();
        let (line, dist) = if z <= self.widths[s] - z {
            (s, z)
        } else {
            ((s + 1) % m, self.widths[s] - z)
        };
        if dist < self.reset_distance {
            self.resets += 1;
            Some(self.reset(line, mass, v, false))
        } else {
            None
        }
    }

    fn slab(&self, i: usize) -> usize {
        self.slab[i] as usize
    }

    fn save(&self, w: &mut Writer) {
        w.tag(b"LINE");
        w.u32s(&self.slab);
        w.f64s(&self.zeta);
        w.u64(self.resets);
        // The stream is identified by seed and stream number; its position is a 128-bit
        // word offset (rand_chacha's get/set_word_pos restore it exactly).
        for c in self.rng.get_seed().chunks_exact(8) {
            w.u64(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        w.u64(self.rng.get_stream());
        let pos = self.rng.get_word_pos();
        w.u64(pos as u64);
        w.u64((pos >> 64) as u64);
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"LINE")?;
        let n = self.slab.len();
        self.slab = r.u32s("bath slab indices", Some(n))?;
        self.zeta = r.f64s("bath heights", Some(n))?;
        self.resets = r.u64()?;
        let mut seed = [0u8; 32];
        for c in seed.chunks_exact_mut(8) {
            c.copy_from_slice(&r.u64()?.to_le_bytes());
        }
        let stream = r.u64()?;
        let lo = r.u64()? as u128;
        let hi = r.u64()? as u128;
        let mut rng = ChaCha8Rng::from_seed(seed);
        rng.set_stream(stream);
        rng.set_word_pos(lo | (hi << 64));
        self.rng = rng;
        Ok(())
    }
}

/// The dynamics random stream for a run: ChaCha8 seeded from the scene seed, stream 1
/// (stream 0 builds the initial state), so the two never share numbers.
pub fn dynamics_rng(seed: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(1);
    r
}

//! Flat walls bounding an axis of the box (PHYSICS.md §6.1): the box stays periodic along
//! an axis without walls. The walls of an axis stand at `0` and at the box length `l`; a
//! disk of radius `a` touches one when its centre is at `a` or at `l − a`.
//!
//! - **Hard** wall, restitution `r_w`: `v_n' = −r_w v_n`, tangential velocity kept.
//! - **Thermal** wall at `T_w`: the disk leaves with a fresh velocity, the normal
//!   component from the flux-weighted (Rayleigh) density
//!   `p(v_n) = (m/T_w) v_n exp(−m v_n²/(2 T_w))`, drawn as `v_n = √(−2 (T_w/m) ln U)`,
//!   the tangential one Gaussian with variance `T_w/m`. (A half-normal `v_n` would leave
//!   the gas below `T_w`: the classic mistake, caught by the Knudsen-gas check.)
//!
//! Random numbers for thermal walls come from their own ChaCha8 stream (stream 2 of the
//! scene seed), so adding a thermal wall changes neither the initial state nor the bath
//! lines' draws.

use crate::core::kinematics;
use crate::core::persist::{CheckpointError, Reader, Writer, load_chacha, save_chacha};
use crate::core::seams::{Boundary, BoundaryContact, Flight};
use crate::core::system::Particle;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// One wall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Wall {
    /// `v_n' = −r v_n` (elastic at `restitution = 1`).
    Hard {
        /// Normal restitution `r_w ∈ [0, 1]`.
        restitution: f64,
    },
    /// Re-emission at `temperature` (flux-weighted normal component).
    Thermal {
        /// Wall temperature `T_w > 0`.
        temperature: f64,
    },
}

/// The two walls of an axis: at `0` (`low`) and at the box length (`high`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WallPair {
    /// The wall at coordinate 0.
    pub low: Wall,
    /// The wall at the box length.
    pub high: Wall,
}

/// The random stream of the thermal walls: ChaCha8 of the scene seed, stream 2 (stream
/// 0 builds the initial state, stream 1 drives the bath lines).
pub fn walls_rng(seed: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(2);
    r
}

/// Walls along some axes, periodic along the others.
#[derive(Clone, Debug)]
pub struct Walls {
    axes: [Option<WallPair>; 2],
    l: [f64; 2],
    rng: ChaCha8Rng,
}

impl Walls {
    /// Walls `axes[k]` along axis `k` (`None`: periodic) of a box `l`.
    pub fn new(axes: [Option<WallPair>; 2], l: [f64; 2], rng: ChaCha8Rng) -> Self {
        Walls { axes, l, rng }
    }

    /// The walls of each axis.
    pub fn axes(&self) -> [Option<WallPair>; 2] {
        self.axes
    }

    /// Uniform in (0, 1].
    fn uniform_open0(&mut self) -> f64 {
        1.0 - (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box–Muller, one of the pair).
    fn gaussian(&mut self) -> f64 {
        let u1 = self.uniform_open0();
        let u2 = self.uniform_open0();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// The wall `q` (at contact, moving into it) touches: axis and side (`−1` low, `+1`
    /// high), the one with the smallest gap among the walls it moves towards.
    fn touched(&self, q: &Particle) -> Option<(usize, i8)> {
        let mut best: Option<(f64, usize, i8)> = None;
        for axis in 0..2 {
            if self.axes[axis].is_none() {
                continue;
            }
            let v = q.v[axis];
            let (gap, side) = if v < 0.0 {
                (q.x[axis] - q.radius, -1)
            } else if v > 0.0 {
                (self.l[axis] - q.radius - q.x[axis], 1)
            } else {
                continue;
            };
            if best.is_none_or(|b| gap < b.0) {
                best = Some((gap, axis, side));
            }
        }
        best.map(|b| (b.1, b.2))
    }
}

impl Boundary for Walls {
    const CONTACTS: bool = true;

    #[inline(always)]
    fn periodic(&self, axis: usize) -> bool {
        self.axes[axis].is_none()
    }

    #[inline(always)]
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64 {
        if self.axes[axis].is_none() {
            kinematics::image_shift(d, l)
        } else {
            0.0
        }
    }

    #[inline(always)]
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        if self.axes[axis].is_none() {
            kinematics::wrap(x, l)
        } else {
            x
        }
    }

    #[inline]
    fn contact_time<F: Flight>(&self, _i: usize, q: &Particle, flight: &F) -> f64 {
        let mut dt = f64::INFINITY;
        for axis in 0..2 {
            if self.axes[axis].is_some() {
                let below = q.x[axis] - q.radius;
                let above = self.l[axis] - q.radius - q.x[axis];
                dt = dt.min(flight.exit_time(axis, q.v[axis], below, above).0);
            }
        }
        q.t + dt
    }

    fn contact(&mut self, _i: usize, mass: f64, q: &mut Particle) -> BoundaryContact {
        let Some((axis, side)) = self.touched(q) else {
            return BoundaryContact::default();
        };
        let pair = self.axes[axis].expect("touched a walled axis");
        let wall = if side < 0 { pair.low } else { pair.high };
        q.x[axis] = if side < 0 {
            q.radius
        } else {
            self.l[axis] - q.radius
        };
        let before = q.v;
        match wall {
            Wall::Hard { restitution } => q.v[axis] *= -restitution,
            Wall::Thermal { temperature } => {
                let s = (temperature / mass).sqrt();
                let vn = s * (-2.0 * self.uniform_open0().ln()).sqrt();
                let vt = s * self.gaussian();
                q.v[axis] = -(side as f64) * vn;
                q.v[1 - axis] = vt;
            }
        }
        let e = |v: [f64; 2]| 0.5 * mass * (v[0] * v[0] + v[1] * v[1]);
        BoundaryContact {
            energy: e(q.v) - e(before),
            impulse: [mass * (q.v[0] - before[0]), mass * (q.v[1] - before[1])],
            wall: (2 * axis + usize::from(side > 0)) as u8,
        }
    }

    fn violation(&self, x: [f64; 2], radius: f64, tol: f64) -> Option<String> {
        for (axis, &xa) in x.iter().enumerate() {
            if self.axes[axis].is_some() {
                let (lo, hi) = (radius, self.l[axis] - radius);
                if xa < lo - tol || xa > hi + tol {
                    return Some(format!(
                        "centre at {xa:.17e} along axis {axis} is beyond a wall (contact range [{lo}, {hi}]): a wall contact was missed"
                    ));
                }
            }
        }
        None
    }

    fn save(&self, w: &mut Writer) {
        w.tag(b"WALL");
        save_chacha(w, &self.rng);
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"WALL")?;
        self.rng = load_chacha(r)?;
        Ok(())
    }
}

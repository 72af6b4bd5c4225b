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
//! - **Vibrating** wall (PHYSICS.md §6.2): the face moves sinusoidally into the box,
//!   its displacement from the box edge `y_w(t) = A (1 + sin(2π f t + φ))` (so it sweeps
//!   `[0, 2A]`; the low wall's face is at `z = y_w`, the high wall's at `l − y_w`). The
//!   rule acts in the wall's frame, `v_n' − u_w = −r_w (v_n − u_w)`; the energy it gives
//!   is booked. The contact time has no closed form: [`vibrating_contact`] finds it by a
//!   root search whose every step is a guaranteed lower bound, so it never steps past a
//!   contact.
//! - With the TC model (`collisions.tc`), a contact with an inelastic wall less than `t_c`
//!   after the same disk's previous wall contact is elastic (Luding & McNamara 1998
//!   applied to wall contacts): an inelastic disk coming to rest on a floor under gravity
//!   then keeps hopping instead of bouncing infinitely often in a finite time.
//!
//! Random numbers for thermal walls come from their own ChaCha8 stream (stream 2 of the
//! scene seed), so adding a thermal wall changes neither the initial state nor the bath
//! lines' draws.

use crate::core::kinematics;
use crate::core::persist::{CheckpointError, Reader, Writer, load_chacha, save_chacha};
use crate::core::seams::{Boundary, BoundaryContact, Flight};
use crate::core::system::Particle;
use rand::SeedableRng;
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
    /// A face moving sinusoidally into the box, `y_w(t) = A (1 + sin(2π f t + φ))`, with
    /// restitution `r_w` in its frame.
    Vibrating {
        /// Amplitude `A > 0`.
        amplitude: f64,
        /// Frequency `f > 0` (cycles per unit time).
        frequency: f64,
        /// Phase `φ` (radians) at `t = 0`.
        phase: f64,
        /// Normal restitution `r_w ∈ [0, 1]` in the wall's frame.
        restitution: f64,
    },
}

impl Wall {
    /// How far the wall's face reaches into the box beyond its edge: `2A` for a
    /// vibrating wall, zero for a fixed one.
    pub fn reach(&self) -> f64 {
        match *self {
            Wall::Vibrating { amplitude, .. } => 2.0 * amplitude,
            _ => 0.0,
        }
    }
}

/// The motion of a vibrating wall's face as its displacement into the box,
/// `y_w(t) = A (1 + sin(ω t + φ))`, `ω = 2π f`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vibration {
    /// Amplitude `A`.
    pub amplitude: f64,
    /// Angular frequency `ω`.
    pub omega: f64,
    /// Phase `φ` at `t = 0` of the engine's clock (kept in `[0, 2π)` across rebasing).
    pub phase: f64,
}

impl Vibration {
    /// Displacement `y_w(t)` and velocity `u_w(t) = A ω cos(ω t + φ)` of the face.
    #[inline]
    pub fn face(&self, t: f64) -> (f64, f64) {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        (self.amplitude * (1.0 + s), self.amplitude * self.omega * c)
    }

    /// Acceleration of the face, `−A ω² sin(ω t + φ)`.
    #[inline]
    pub fn acceleration(&self, t: f64) -> f64 {
        -self.amplitude * self.omega * self.omega * (self.omega * t + self.phase).sin()
    }
}

/// What [`vibrating_contact`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Search {
    /// The disk touches the face at this time, moving into it.
    Contact(f64),
    /// No contact before this time (the search stopped after its step budget): ask again
    /// from the state then.
    Bound(f64),
    /// The disk never reaches the face's sweep again.
    Never,
}

/// Search steps before [`vibrating_contact`] returns a [`Search::Bound`].
pub const SEARCH_STEPS: usize = 256;

/// First contact at or after `t0` of a disk of radius `a` with a vibrating face, in the
/// coordinate `y` measured from the wall's edge into the box: the disk's centre moves as
/// `y(s) = y0 + v s + g s²/2` (`s = t − t0`), the face as [`Vibration::face`]. Contact is
/// the first zero of the gap `h(s) = y(s) − a − y_w(t0 + s)` with the disk moving into
/// the face (`h' < 0`); `tol` is the gap counted as zero (round-off of the coordinates).
///
/// Every step is a guaranteed lower bound on the time to contact (PHYSICS.md §6.2,
/// conservative advancement), the largest of three:
/// - **quadratic**: `|h''| ≤ M = |g| + A ω²`, so `h(s) ≥ h + h' s − M s²/2`; step to that
///   bound's first zero, `2h / (√(h'² + 2Mh) − h')` (no cancellation while approaching).
///   Near a transversal contact this is a Newton step with a safe side: it converges
///   quadratically and never jumps the root;
/// - **envelope**: the face never passes `y = 2A`, so a disk above that first has to
///   get there (a closed-form quadratic, [`crate::core::kinematics::first_rise`]); if it never
///   does, [`Search::Never`]. A disk above the sweep at `t0` gets that time as a
///   [`Search::Bound`] at once: most meet another disk first, and the search inside the
///   sweep is done only for those that do get there;
/// - **cubic**, leaving the face (`h ≥ 0`, `h' ≥ 0`, relative acceleration `c > 0`):
///   `|h'''| ≤ A ω³`, so `h > 0` until `3c / (A ω³)`.
///
/// The gap is counted closed at `h ≤ tol`; a disk that overlaps while moving in collides
/// now (the stable rule of ALGORITHMS.md), one that overlaps while leaving is let go.
/// After [`SEARCH_STEPS`] steps without a contact the search returns the time reached as
/// a [`Search::Bound`].
pub fn vibrating_contact(
    vib: &Vibration,
    t0: f64,
    y0: f64,
    v: f64,
    g: f64,
    a: f64,
    tol: f64,
) -> Search {
    let big_a = vib.amplitude;
    let w2 = vib.omega * vib.omega;
    let m = g.abs() + big_a * w2;
    let jerk = big_a * w2 * vib.omega;
    let top = 2.0 * big_a;
    // Far above the sweep (most disks, most of the time): the time to reach it is a
    // closed form, and most disks meet another before then, so the search inside the
    // sweep waits for a bound event there.
    let above = y0 - a - top;
    // (Only beyond round-off: a bound that does not move the disk would repeat.)
    if above > tol {
        let reach = crate::core::kinematics::first_rise(-0.5 * g, -v, -above);
        if reach.is_infinite() {
            return Search::Never;
        }
        if t0 + reach > t0 {
            return Search::Bound(t0 + reach);
        }
    }
    let mut s = 0.0f64;
    for _ in 0..SEARCH_STEPS {
        let t = t0 + s;
        let y = y0 + v * s + 0.5 * g * s * s;
        let vy = v + g * s;
        let (yw, uw) = vib.face(t);
        let h = y - a - yw;
        let hd = vy - uw;
        let c = g - vib.acceleration(t);
        if h <= tol && (hd < 0.0 || (hd == 0.0 && c < 0.0)) {
            return Search::Contact(t);
        }
        let hp = h.max(0.0);
        // Quadratic lower bound h + h' s − M s²/2 ≥ 0 up to its positive root.
        let root = (hd * hd + 2.0 * m * hp).sqrt();
        let mut step = if hd <= 0.0 {
            if root - hd > 0.0 {
                2.0 * hp / (root - hd)
            } else {
                0.0
            }
        } else {
            (hd + root) / m
        };
        if hd >= 0.0 && c > 0.0 {
            step = step.max(3.0 * c / jerk);
        }
        let above = y - a - top;
        if above > tol {
            let reach = crate::core::kinematics::first_rise(-0.5 * g, -vy, -above);
            if reach.is_infinite() {
                return Search::Never;
            }
            step = step.max(reach);
        }
        let next = t + step;
        s = if next > t {
            next - t0
        } else {
            // Below the time resolution: move on by one representable time.
            t.next_up() - t0
        };
    }
    Search::Bound(t0 + s)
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

/// The coordinate of wall axis `axis` (0: x, 1: the vertical, the last coordinate; 2:
/// y of spheres) in `D` dimensions.
#[inline(always)]
fn coord<const D: usize>(axis: usize) -> usize {
    match axis {
        0 => 0,
        1 => D - 1,
        _ => 1,
    }
}

/// The wall axis of coordinate `k`: x is 0, the vertical 1, y of spheres 2.
#[inline(always)]
fn wall_axis<const D: usize>(k: usize) -> usize {
    if D == 2 || k == 0 {
        k
    } else if k == D - 1 {
        1
    } else {
        2
    }
}

/// Walls along some axes, periodic along the others: walls may bound x and the vertical
/// (the last axis), for disks and spheres alike, and y for spheres
/// ([`Walls::with_y`]). Axis `D` loops run over the first `D` wall axes, so disks never
/// look at the third.
#[derive(Clone, Debug)]
pub struct Walls {
    /// By wall axis: x, the vertical, y.
    axes: [Option<WallPair>; 3],
    l: [f64; 3],
    rng: ChaCha8Rng,
    /// The vibrating walls' motion, by wall index `2·axis + side`.
    vib: [Option<Vibration>; 6],
    /// TC model for wall contacts: `t_c` and each disk's last wall contact.
    tc: Option<(f64, Vec<f64>)>,
    /// Wall contacts the TC model made elastic.
    overrides: u64,
}

impl Walls {
    /// Walls `axes[k]` along axis `k` (`None`: periodic) of a box `l`.
    pub fn new(axes: [Option<WallPair>; 2], l: [f64; 2], rng: ChaCha8Rng) -> Self {
        Self::with_axes([axes[0], axes[1], None], [l[0], l[1], 0.0], rng)
    }

    /// Spheres: walls `pair` along y too (`None`: y periodic), the box's side `ly` along it.
    pub fn with_y(self, pair: Option<WallPair>, ly: f64) -> Self {
        Self::with_axes(
            [self.axes[0], self.axes[1], pair],
            [self.l[0], self.l[1], ly],
            self.rng,
        )
    }

    fn with_axes(axes: [Option<WallPair>; 3], l: [f64; 3], rng: ChaCha8Rng) -> Self {
        let mut vib = [None; 6];
        for (axis, p) in axes.iter().enumerate() {
            if let Some(p) = p {
                for (side, w) in [p.low, p.high].iter().enumerate() {
                    if let Wall::Vibrating {
                        amplitude,
                        frequency,
                        phase,
                        ..
                    } = *w
                    {
                        vib[2 * axis + side] = Some(Vibration {
                            amplitude,
                            omega: 2.0 * std::f64::consts::PI * frequency,
                            phase: phase.rem_euclid(2.0 * std::f64::consts::PI),
                        });
                    }
                }
            }
        }
        Walls {
            axes,
            l,
            rng,
            vib,
            tc: None,
            overrides: 0,
        }
    }

    /// Applies the TC model to contacts of the `n` disks with inelastic walls: a contact
    /// less than `tc` after the disk's previous wall contact is elastic.
    pub fn with_tc(mut self, tc: f64, n: usize) -> Self {
        self.tc = Some((tc, vec![f64::NEG_INFINITY; n]));
        self
    }

    /// The motion of wall `2·axis + side`, if it vibrates (phase on the engine's clock).
    pub fn vibration(&self, wall: usize) -> Option<Vibration> {
        self.vib[wall]
    }

    /// Gap counted as closed along `axis` (round-off of coordinates up to the box length).
    #[inline]
    fn tol(&self, axis: usize) -> f64 {
        16.0 * f64::EPSILON * self.l[axis]
    }

    /// The disk's centre and velocity along `axis` in the coordinate measured from wall
    /// `side`'s edge into the box.
    #[inline]
    fn inward(&self, axis: usize, side: usize, x: f64, v: f64) -> (f64, f64) {
        if side == 0 {
            (x, v)
        } else {
            (self.l[axis] - x, -v)
        }
    }

    /// The walls of x and the vertical.
    pub fn axes(&self) -> [Option<WallPair>; 2] {
        [self.axes[0], self.axes[1]]
    }

    /// The walls along y (spheres).
    pub fn y_axis(&self) -> Option<WallPair> {
        self.axes[2]
    }

    /// Uniform in (0, 1].
    fn uniform_open0(&mut self) -> f64 {
        crate::core::draw::uniform_open0(&mut self.rng)
    }

    /// Standard normal (Box–Muller, one of the pair).
    fn gaussian(&mut self) -> f64 {
        let u1 = self.uniform_open0();
        let u2 = self.uniform_open0();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// The wall `q` (at its contact time) touches: axis and side (`0` low, `1` high),
    /// the one with the smallest gap among those whose gap is closed (to round-off) and
    /// that the disk moves into (or, a fixed wall, sits at without normal velocity).
    /// `None` if no wall is touched (a vibrating wall's search bound).
    fn touched<const D: usize, F: Flight<D>>(
        &self,
        q: &Particle<D>,
        flight: &F,
    ) -> Option<(usize, usize)> {
        let mut best: Option<(f64, usize, usize)> = None;
        for axis in 0..D {
            if self.axes[axis].is_none() {
                continue;
            }
            let k = coord::<D>(axis);
            for side in 0..2 {
                let (y, vy) = self.inward(axis, side, q.x[k], q.v[k]);
                let gap = y - q.radius;
                let gap = match self.vib[2 * axis + side] {
                    None => {
                        // At contact (the event may be another wall's search bound).
                        // The closed-form contact time, rounded, leaves a gap of the
                        // order of the speed times the time's last digit: counted as
                        // closed up to the state checker's tolerance.
                        if gap > 1e-9 * self.l[axis] || vy > 0.0 {
                            continue;
                        }
                        gap
                    }
                    Some(vib) => {
                        let (yw, uw) = vib.face(q.t);
                        let (h, hd) = (gap - yw, vy - uw);
                        let c = flight.acceleration(k) * if side == 0 { 1.0 } else { -1.0 }
                            - vib.acceleration(q.t);
                        if h > 4.0 * self.tol(axis) || hd > 0.0 || (hd == 0.0 && c >= 0.0) {
                            continue;
                        }
                        h
                    }
                };
                if best.is_none_or(|b| gap < b.0) {
                    best = Some((gap, axis, side));
                }
            }
        }
        best.map(|b| (b.1, b.2))
    }
}

impl Walls {
    /// Whether coordinate `k` is periodic (no walls bound it).
    #[inline(always)]
    fn open<const D: usize>(&self, k: usize) -> bool {
        self.axes[wall_axis::<D>(k)].is_none()
    }
}

impl<const D: usize> Boundary<D> for Walls {
    const CONTACTS: bool = true;

    #[inline(always)]
    fn periodic(&self, axis: usize) -> bool {
        self.open::<D>(axis)
    }

    #[inline(always)]
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64 {
        if self.open::<D>(axis) {
            kinematics::image_shift(d, l)
        } else {
            0.0
        }
    }

    #[inline(always)]
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        if self.open::<D>(axis) {
            kinematics::wrap(x, l)
        } else {
            x
        }
    }

    #[inline]
    fn contact_time<F: Flight<D>>(&self, _i: usize, q: &Particle<D>, flight: &F) -> f64 {
        let mut t = f64::INFINITY;
        for axis in 0..D {
            if self.axes[axis].is_none() {
                continue;
            }
            let k = coord::<D>(axis);
            let l = self.l[axis];
            let (lo, hi) = (self.vib[2 * axis], self.vib[2 * axis + 1]);
            if lo.is_none() || hi.is_none() {
                // Fixed walls: a closed form. A vibrating side is put out of reach (it
                // is met before the disk could travel 2l that way).
                let below = if lo.is_none() {
                    q.x[k] - q.radius
                } else {
                    2.0 * l
                };
                let above = if hi.is_none() {
                    l - q.radius - q.x[k]
                } else {
                    2.0 * l
                };
                t = t.min(q.t + flight.exit_time(k, q.v[k], below, above).0);
            }
            for (side, vib) in [lo, hi].into_iter().enumerate() {
                if let Some(vib) = vib {
                    let (y, vy) = self.inward(axis, side, q.x[k], q.v[k]);
                    let g = flight.acceleration(k) * if side == 0 { 1.0 } else { -1.0 };
                    match vibrating_contact(&vib, q.t, y, vy, g, q.radius, self.tol(axis)) {
                        Search::Contact(tc) | Search::Bound(tc) => t = t.min(tc),
                        Search::Never => {}
                    }
                }
            }
        }
        t
    }

    fn contact<F: Flight<D>>(
        &mut self,
        i: usize,
        mass: f64,
        q: &mut Particle<D>,
        flight: &F,
    ) -> Option<BoundaryContact<D>> {
        let (axis, side) = self.touched(q, flight)?;
        let k = coord::<D>(axis);
        let pair = self.axes[axis].expect("touched a walled axis");
        let wall = if side == 0 { pair.low } else { pair.high };
        let sign = if side == 0 { 1.0 } else { -1.0 };
        let before = q.v;
        // The TC model: elastic if this disk met a wall less than t_c ago.
        let mut tc_elastic = |r: f64| -> f64 {
            match &mut self.tc {
                Some((tc, last)) => {
                    let recent = q.t - last[i] < *tc;
                    last[i] = q.t;
                    if recent && r < 1.0 {
                        self.overrides += 1;
                        1.0
                    } else {
                        r
                    }
                }
                None => r,
            }
        };
        match wall {
            Wall::Hard { restitution } => {
                let r = tc_elastic(restitution);
                q.x[k] = if side == 0 {
                    q.radius
                } else {
                    self.l[axis] - q.radius
                };
                q.v[k] *= -r;
            }
            Wall::Thermal { temperature } => {
                q.x[k] = if side == 0 {
                    q.radius
                } else {
                    self.l[axis] - q.radius
                };
                // Flux-weighted normal speed, then a Gaussian for each tangential
                // component in axis order (one for disks, two for spheres).
                let s = (temperature / mass).sqrt();
                let vn = s * (-2.0 * self.uniform_open0().ln()).sqrt();
                for j in (0..D).filter(|&j| j != k) {
                    q.v[j] = s * self.gaussian();
                }
                q.v[k] = sign * vn;
            }
            Wall::Vibrating { restitution, .. } => {
                let r = tc_elastic(restitution);
                let vib = self.vib[2 * axis + side].expect("a vibrating wall has its motion");
                let (yw, uw) = vib.face(q.t);
                let y = q.radius + yw;
                q.x[k] = if side == 0 { y } else { self.l[axis] - y };
                let vy = sign * q.v[k];
                let vy_after = uw - r * (vy - uw);
                q.v[k] = sign * vy_after;
            }
        }
        let e = |v: [f64; D]| 0.5 * mass * kinematics::dot(v, v);
        Some(BoundaryContact {
            energy: e(q.v) - e(before),
            impulse: std::array::from_fn(|j| mass * (q.v[j] - before[j])),
            wall: (2 * axis + side) as u8,
        })
    }

    fn violation(&self, x: [f64; D], radius: f64, t: f64, tol: f64) -> Option<String> {
        for axis in 0..D {
            let xa = x[coord::<D>(axis)];
            if self.axes[axis].is_some() {
                let reach = |side: usize| self.vib[2 * axis + side].map_or(0.0, |v| v.face(t).0);
                let (lo, hi) = (radius + reach(0), self.l[axis] - radius - reach(1));
                if xa < lo - tol || xa > hi + tol {
                    return Some(format!(
                        "centre at {xa:.17e} along axis {axis} is beyond a wall (contact range [{lo}, {hi}] at t = {t}): a wall contact was missed"
                    ));
                }
            }
        }
        None
    }

    fn elastic_overrides(&self) -> u64 {
        self.overrides
    }

    fn rebase(&mut self, offset: f64) {
        for v in self.vib.iter_mut().flatten() {
            v.phase = (v.phase + v.omega * offset).rem_euclid(2.0 * std::f64::consts::PI);
        }
        if let Some((_, last)) = &mut self.tc {
            for t in last {
                *t -= offset;
            }
        }
    }

    fn save(&self, w: &mut Writer) {
        w.tag(b"WALL");
        save_chacha(w, &self.rng);
        // What a scene with vibrating walls or the TC model adds (the scene decides, so
        // the reader knows what to expect).
        for v in self.vib.iter().flatten() {
            w.f64(v.phase);
        }
        if let Some((_, last)) = &self.tc {
            w.u64(self.overrides);
            for &t in last {
                w.f64(t);
            }
        }
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"WALL")?;
        self.rng = load_chacha(r)?;
        for v in self.vib.iter_mut().flatten() {
            v.phase = r.f64()?;
        }
        if let Some((_, last)) = &mut self.tc {
            self.overrides = r.u64()?;
            for t in last.iter_mut() {
                *t = r.f64()?;
            }
        }
        Ok(())
    }
}

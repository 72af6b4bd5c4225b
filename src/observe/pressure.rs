//! The pressure tensor, the `P_zz(z)` profile by the method of planes, and collision
//! frequencies by species pair, each time-averaged with block standard errors.
//!
//! Kinetic part (sampled at the sampling times, virtual positions and velocities):
//! `P^kin_αβ = Σ_i m_i v_iα v_iβ / A`. Collisional part (from every collision between two
//! samples): `P^coll_αβ = Σ_coll r_α J_β / (A Δt)` with `r = x_i − x_j` the separation at
//! contact and `J` the momentum given to `i` (Allen & Tildesley, *Computer Simulation of
//! Liquids*, 2nd ed., §2.4 and §3.7; PHYSICS.md §2.5). Its isotropic part
//! `(P_xx + P_zz)/2` is the pressure the validation compares with Henderson's equation of
//! state; `Z = P A/(N T)` with `T = Σ ½ m v²/N` (2D, PHYSICS.md §0).
//!
//! `P_zz(z_k)` at the planes `z_k = (k + ½) dz` through the slice centres (Todd, Evans &
//! Daivis, Phys. Rev. E 52, 1627 (1995)), both parts fluxes through the plane itself:
//! kinetic part `Σ_crossings m |v_z| / (l_x Δt)`, the z-momentum the disks carry across
//! it (each flight's crossings counted exactly, at the crossing's own `v_z` under
//! gravity), collisional part `Σ J_z^{upper} / (l_x Δt)` over the collisions whose
//! centre line crosses the plane, `J_z^{upper}` the z-momentum given to the disk above
//! it. Neither uses a slice's mean density, so the profile is exact where the density
//! varies within a slice (next to walls, at lines, in clusters).
//!
//! One block value per sampling interval: the first sample opens the window, each later
//! one closes an interval (kinetic at its end, collisions within it). Bath lines and
//! resets inject momentum that is not part of the stress (a body force in the bath
//! layers); walls would add their own flux and are not counted here.

use crate::core::engine::{Observer, Physical};
use crate::core::persist::{CheckpointError, Persist, Reader, Writer};
use crate::core::seams::{Flight, position_at, velocity_at};
use crate::core::system::{Particle, wrap};
use crate::observe::stats::{BlockAccumulator, MeanSe, mean_se};
use serde::Serialize;

/// Pressure tensor, `P_zz(z)` and collision frequencies of a run (see the module docs).
#[derive(Clone, Debug)]
pub struct Pressure {
    l: [f64; 2],
    slices: usize,
    /// `slices / l_z`.
    inv_dz: f64,
    mass: Vec<f64>,
    counts: Vec<usize>,
    next: f64,
    interval: f64,
    /// Time of the previous sample (NaN before the first).
    last: f64,
    /// Collisional `Σ r_α J_β` since the previous sample: xx, zz, xz, zx.
    coll: [f64; 4],
    /// Collisional `Σ J_z^{upper}` per plane since the previous sample.
    planes: Vec<f64>,
    /// Kinetic `Σ m |v_z|` of the crossings of each plane since the previous sample.
    flux: Vec<f64>,
    /// Collisions since the previous sample, per ordered species pair `(a, b)`: how many
    /// times an `a`-disk met a `b`-disk.
    pairs: Vec<f64>,
    /// `Σ |J_n|` the walls gave since the previous sample, per wall `2·axis + side`.
    walls: [f64; 4],
    /// Axes with walls (their pressures are reported).
    walled: [bool; 2],
    acc: BlockAccumulator,
    buf: Vec<f64>,
    /// `[P_xx, P_zz, P_xz]` of the interval the latest sample closed (NaN before).
    last_tensor: [f64; 3],
    /// A sheared box's rate `γ̇` (zero otherwise): the kinetic parts use the peculiar
    /// `V_x = v_x − γ̇ z`.
    rate: f64,
    /// A sheared box: `P_xz` at the planes too, kinetic `Σ m V_x sign(v_z)` of the
    /// crossings and collisional `Σ J_x^{upper}`, since the previous sample.
    xz: Option<(Vec<f64>, Vec<f64>)>,
    /// Scratch: the flights a sample books crossings for.
    cand: Vec<u32>,
}

const KIN: usize = 0;
const COLL: usize = 3;
const SLICES: usize = 6;

/// The pressure tensor `(xx, zz, xz)`, one component's mean and block SE each.
#[derive(Clone, Copy, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct Tensor {
    /// `P_xx`.
    pub xx: MeanSe,
    /// `P_zz`.
    pub zz: MeanSe,
    /// `P_xz` (the symmetric part `(P_xz + P_zx)/2`).
    pub xz: MeanSe,
}

/// What `summary.json` reports of the pressure.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct PressureSummary {
    /// Total tensor, kinetic plus collisional.
    pub total: Tensor,
    /// Kinetic part `Σ m v_α v_β / A`.
    pub kinetic: Tensor,
    /// Collisional part `Σ r_α J_β / (A Δt)`.
    pub collisional: Tensor,
    /// Isotropic pressure `(P_xx + P_zz)/2`.
    pub p: MeanSe,
    /// `Z = P A/(N T)`, `T = Σ ½ m v²/N`, where one temperature and one density apply to
    /// the whole box (no bath lines, no walls); `None` otherwise.
    pub z: Option<MeanSe>,
    /// Block values behind the means (each one sampling interval or more long).
    pub blocks: usize,
    /// The mechanical pressure on each wall: the normal momentum it gives per unit time
    /// and unit wall length (empty in a periodic box).
    pub walls: Vec<WallPressure>,
}

/// The time-averaged normal force per unit length on one wall.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct WallPressure {
    /// `x low`, `x high`, `z low` or `z high` (low: at coordinate 0).
    pub wall: String,
    /// `Σ |J_n| / (l Δt)`, `l` the wall's length.
    pub pressure: MeanSe,
}

impl Pressure {
    /// Pressure in a box `l`, `P_zz` at `slices` planes, sampled every `interval` from
    /// time `start` on; `counts[k]` disks of mass `mass[k]` per species.
    pub fn new(
        l: [f64; 2],
        slices: usize,
        mass: Vec<f64>,
        counts: Vec<usize>,
        start: f64,
        interval: f64,
    ) -> Self {
        let ns = mass.len();
        let dim = SLICES + 2 * slices + ns * ns + 4;
        Pressure {
            l,
            slices,
            inv_dz: slices as f64 / l[1],
            mass,
            counts,
            next: start,
            interval,
            last: f64::NAN,
            coll: [0.0; 4],
            planes: vec![0.0; slices],
            flux: vec![0.0; slices],
            pairs: vec![0.0; ns * ns],
            walls: [0.0; 4],
            walled: [false; 2],
            acc: BlockAccumulator::new(dim, 16),
            buf: vec![0.0; dim],
            last_tensor: [f64::NAN; 3],
            rate: 0.0,
            xz: None,
            cand: Vec::new(),
        }
    }

    /// A sheared box at rate `γ̇`: kinetic parts in the peculiar velocity
    /// `V = v − γ̇ z x̂`, and `P_xz` at the planes beside `P_zz`
    /// ([`Pressure::pxz_profile`]).
    pub fn with_shear(mut self, rate: f64) -> Self {
        let s = self.slices;
        self.rate = rate;
        self.xz = Some((vec![0.0; s], vec![0.0; s]));
        let dim = self.buf.len() + 2 * s;
        self.acc = BlockAccumulator::new(dim, 16);
        self.buf = vec![0.0; dim];
        self
    }

    fn xz_base(&self) -> usize {
        self.walls_base() + 4
    }

    /// A sheared box: `P_xz` at the plane through the centre of each slice, total and
    /// kinetic part (empty otherwise).
    pub fn pxz_profile(&self) -> Vec<(MeanSe, MeanSe)> {
        if self.xz.is_none() {
            return Vec::new();
        }
        let (s, b0) = (self.slices, self.xz_base());
        (0..s)
            .map(|k| {
                (
                    self.component(|b| b[b0 + k] + b[b0 + s + k]),
                    self.component(|b| b[b0 + k]),
                )
            })
            .collect()
    }

    /// `[P_xx, P_zz, P_xz]` (kinetic at the latest sample plus collisional over the
    /// interval it closed); NaN until a sample has closed an interval.
    pub fn last_tensor(&self) -> [f64; 3] {
        self.last_tensor
    }

    /// Reports the pressure on the walls of the axes marked `true`.
    pub fn with_walls(mut self, walled: [bool; 2]) -> Self {
        self.walled = walled;
        self
    }

    fn walls_base(&self) -> usize {
        SLICES + 2 * self.slices + self.mass.len() * self.mass.len()
    }

    /// Sampling intervals in complete blocks.
    pub fn intervals(&self) -> usize {
        self.acc.samples()
    }

    fn component(&self, idx: impl Fn(&[f64]) -> f64) -> MeanSe {
        let bs = self.acc.block_size() as f64;
        let v: Vec<f64> = self.acc.blocks().iter().map(|b| idx(b) / bs).collect();
        mean_se(&v)
    }

    fn tensor(&self, base: usize, with: Option<usize>) -> Tensor {
        let get = |k: usize| {
            self.component(move |b: &[f64]| b[base + k] + with.map_or(0.0, |w| b[w + k]))
        };
        Tensor {
            xx: get(0),
            zz: get(1),
            xz: get(2),
        }
    }

    /// The tensor, its parts, the pressure and (if `homogeneous`) `Z`.
    pub fn summary(&self, homogeneous: bool) -> PressureSummary {
        let z = homogeneous.then(|| {
            // Per block: P A/(N T) with T = (P^kin_xx + P^kin_zz) A/(2N), so
            // Z = (P_xx + P_zz)/(P^kin_xx + P^kin_zz).
            let v: Vec<f64> = self
                .acc
                .blocks()
                .iter()
                .map(|b| {
                    let kin = b[KIN] + b[KIN + 1];
                    (kin + b[COLL] + b[COLL + 1]) / kin
                })
                .collect();
            mean_se(&v)
        });
        PressureSummary {
            total: self.tensor(KIN, Some(COLL)),
            kinetic: self.tensor(KIN, None),
            collisional: self.tensor(COLL, None),
            p: self.component(|b| 0.5 * (b[KIN] + b[KIN + 1] + b[COLL] + b[COLL + 1])),
            z,
            blocks: self.acc.blocks().len(),
            walls: (0..4)
                .filter(|w| self.walled[w / 2])
                .map(|w| WallPressure {
                    wall: format!(
                        "{} {}",
                        ["x", "z"][w / 2],
                        if w % 2 == 0 { "low" } else { "high" }
                    ),
                    pressure: self.component(|b| b[self.walls_base() + w]),
                })
                .collect(),
        }
    }

    /// `P_zz` at the plane through the centre of each slice, total and kinetic part.
    pub fn pzz_profile(&self) -> Vec<(MeanSe, MeanSe)> {
        let s = self.slices;
        (0..s)
            .map(|k| {
                (
                    self.component(|b| b[SLICES + k] + b[SLICES + s + k]),
                    self.component(|b| b[SLICES + k]),
                )
            })
            .collect()
    }

    /// Each block's mean kinetic and total tensors `[xx, zz, xz]` (the values behind
    /// [`Pressure::summary`]), for quantities that are ratios of its components.
    pub fn block_tensors(&self) -> Vec<([f64; 3], [f64; 3])> {
        let bs = self.acc.block_size() as f64;
        self.acc
            .blocks()
            .iter()
            .map(|b| {
                let kin = [0, 1, 2].map(|k| b[KIN + k] / bs);
                let tot = [0, 1, 2].map(|k| (b[KIN + k] + b[COLL + k]) / bs);
                (kin, tot)
            })
            .collect()
    }

    /// Collision frequencies: `[a][b]` is how often one `a`-disk meets a `b`-disk, per
    /// unit time (a collision of two `a`-disks counts for both).
    pub fn frequencies(&self) -> Vec<Vec<MeanSe>> {
        let ns = self.mass.len();
        let base = SLICES + 2 * self.slices;
        (0..ns)
            .map(|a| {
                (0..ns)
                    .map(|b| self.component(|x| x[base + a * ns + b]))
                    .collect()
            })
            .collect()
    }
}

impl Pressure {
    /// `Σ_b w_b ω_ab`, a weighted sum of one `a`-disk's collision frequencies, with its
    /// block SE.
    pub fn frequency_weighted(&self, a: usize, w: &[f64]) -> MeanSe {
        let ns = self.mass.len();
        let base = SLICES + 2 * self.slices + a * ns;
        self.component(|x| x[base..base + ns].iter().zip(w).map(|(f, w)| f * w).sum())
    }

    /// How often one `a`-disk meets any disk, per unit time, with its block SE.
    pub fn frequency_with_all(&self, a: usize) -> MeanSe {
        let ns = self.mass.len();
        let base = SLICES + 2 * self.slices + a * ns;
        self.component(|x| x[base..base + ns].iter().sum())
    }
}

/// `⌊x⌋` without a libm call (no SSE4.1 rounding on baseline x86-64).
#[inline(always)]
fn floor_i64(x: f64) -> i64 {
    let k = x as i64;
    if (k as f64) > x { k - 1 } else { k }
}

impl Pressure {
    /// Books the plane crossings of `q`'s flight from `t0` to `t1` (its stored state
    /// valid over the whole interval): every plane `z_k + m l_z` passed, with
    /// `m |v_z|` at the crossing.
    #[inline]
    fn crossings<F: Flight>(&mut self, q: &Particle, flight: &F, t0: f64, t1: f64) {
        let z0 = position_at(flight, q, t0)[1];
        let z1 = position_at(flight, q, t1)[1];
        let v0 = velocity_at(flight, q, t0)[1];
        let g = flight.acceleration(1);
        if g == 0.0 {
            let w = q.mass * v0.abs();
            if self.xz.is_some() {
                // A sheared box (straight flights): x-momentum `m V_x` at the plane,
                // carried up or down.
                let (m, vx, rate) = (q.mass * v0.signum(), q.v[0], self.rate);
                self.pass_xz(z0, z1, |z| m * (vx - rate * z));
            }
            self.pass(z0, z1, |_| w);
        } else {
            // `v_z² = v0² + 2 g (z − z0)` along the whole parabola; split at the turn.
            let m = q.mass;
            let speed = move |z: f64| m * (v0 * v0 + 2.0 * g * (z - z0)).max(0.0).sqrt();
            let turn = t0 - v0 / g;
            if turn > t0 && turn < t1 {
                let zt = position_at(flight, q, turn)[1];
                self.pass(z0, zt, speed);
                self.pass(zt, z1, speed);
            } else {
                self.pass(z0, z1, speed);
            }
        }
    }

    /// Books `w(z_plane)` on every plane passed by a monotone stretch from `za` to `zb`
    /// (unwrapped). In units of `dz` shifted by ½ the planes are the integers. A plane
    /// in the lower half of the box counts as lying just above itself, one in the upper
    /// half just below: a flight that ends on a plane and the next one that starts there
    /// count it once, and a disk reversing exactly on a plane next to a wall (a contact
    /// at a plane's height) counts twice, as it would a plane just inside the gas.
    ///
    /// An end within 1e-9 of a plane is taken as on it: an event that puts a disk at a
    /// given height (a wall contact, a line) sets it exactly, while the flight that
    /// brought it there ends a rounding error away, on either side.
    #[inline]
    fn pass(&mut self, za: f64, zb: f64, w: impl Fn(f64) -> f64) {
        let (n, inv) = (self.slices, self.inv_dz);
        pass_planes(&mut self.flux, n, inv, za, zb, w);
    }

    /// As [`Pressure::pass`], into the `P_xz` crossings of a sheared box.
    fn pass_xz(&mut self, za: f64, zb: f64, w: impl Fn(f64) -> f64) {
        let (n, inv) = (self.slices, self.inv_dz);
        if let Some((flux, _)) = self.xz.as_mut() {
            pass_planes(flux, n, inv, za, zb, w);
        }
    }
}

/// The body of [`Pressure::pass`] on the per-plane sums `flux`.
#[inline(always)]
fn pass_planes(
    flux: &mut [f64],
    slices: usize,
    inv_dz: f64,
    za: f64,
    zb: f64,
    w: impl Fn(f64) -> f64,
) {
    {
        let snap = |u: f64| {
            let k = floor_i64(u + 0.5) as f64;
            if (u - k).abs() < 1e-9 { k } else { u }
        };
        let (ua, ub) = (snap(za * inv_dz - 0.5), snap(zb * inv_dz - 0.5));
        let (lo, hi) = if ua < ub {
            (ua, ub)
        } else if ub < ua {
            (ub, ua)
        } else {
            return;
        };
        let (first, last) = (-floor_i64(-lo), floor_i64(hi));
        if first > last {
            return;
        }
        let n = slices as i64;
        let dz = 1.0 / inv_dz;
        // The slot of plane `first` (no integer division: a flight spans few boxes).
        let mut slot = first;
        while slot < 0 {
            slot += n;
        }
        while slot >= n {
            slot -= n;
        }
        for k in first..=last {
            let upper = 2 * slot >= n;
            let kf = k as f64;
            if !((kf == lo && upper) || (kf == hi && !upper)) {
                flux[slot as usize] += w((kf + 0.5) * dz);
            }
            slot += 1;
            if slot == n {
                slot = 0;
            }
        }
    }
}

impl Pressure {
    /// Books a wall's normal impulse `j` on the planes between its face and the centre
    /// of the disk it touches (the force acts across them), `low` for the wall at
    /// `z = 0`: with the crossings counted by [`Pressure::pass`], `P_zz` is the wall
    /// pressure on every plane up to the wall.
    fn wall_planes(&mut self, centre: f64, radius: f64, low: bool, j: f64) {
        let uc = centre * self.inv_dz - 0.5;
        let uf = if low {
            uc - radius * self.inv_dz
        } else {
            uc + radius * self.inv_dz
        };
        let (lo, hi) = if low { (uf, uc) } else { (uc, uf) };
        let n = self.slices as i64;
        for k in -floor_i64(-lo)..=floor_i64(hi) {
            let kf = k as f64;
            if k < 0 || k >= n || kf == uf {
                continue;
            }
            // A plane exactly at the centre: its reversal was counted twice as
            // crossings unless the plane lies on the other side of its half.
            let upper = 2 * k >= n;
            if kf == uc && upper != low {
                continue;
            }
            self.planes[k as usize] += j;
        }
    }
}

impl Observer for Pressure {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        self.next
    }

    fn sample<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        self.next = t + self.interval;
        let dt = t - self.last;
        if self.last.is_nan() || dt <= 0.0 {
            // The first sample (or a repeated time): open the window.
            self.last = t;
            self.coll = [0.0; 4];
            self.planes.iter_mut().for_each(|x| *x = 0.0);
            self.flux.iter_mut().for_each(|x| *x = 0.0);
            self.pairs.iter_mut().for_each(|x| *x = 0.0);
            self.walls = [0.0; 4];
            if let Some((flux, planes)) = self.xz.as_mut() {
                flux.iter_mut().for_each(|x| *x = 0.0);
                planes.iter_mut().for_each(|x| *x = 0.0);
            }
            return;
        }
        let s = self.slices;
        let area = self.l[0] * self.l[1];
        self.buf.iter_mut().for_each(|x| *x = 0.0);
        let (mut kxx, mut kzz, mut kxz) = (0.0, 0.0, 0.0);
        let last = self.last;
        // The crossings of the open flights so far, up to this sample. Most straight
        // flights cross no plane between the previous sample and this one, and which do
        // is a coin toss for the branch predictor: a first, branch-free pass lists the
        // flights that may cross one (every plane within 1e-8 of the stretch, wider than
        // the 1e-9 at which `pass_planes` snaps an end onto a plane), a second books
        // them in particle order, as booking every flight would: the same sums bit for
        // bit. Curved flights (gravity) are booked in the one pass, as before.
        let inv = self.inv_dz;
        if !F::ACTIVE {
            self.cand.resize(p.len(), 0);
        }
        let mut n_cand = 0;
        for (i, q) in p.iter().enumerate() {
            let m = q.mass;
            let mut v = velocity_at(flight, q, t);
            if self.rate != 0.0 {
                v[0] -= self.rate * position_at(flight, q, t)[1];
            }
            let (mx, mz) = (m * v[0], m * v[1]);
            kxx += mx * v[0];
            kzz += mz * v[1];
            kxz += mx * v[1];
            let t0 = q.t.max(last);
            if F::ACTIVE {
                if t > t0 {
                    self.crossings(q, flight, t0, t);
                }
                continue;
            }
            let ua = position_at(flight, q, t0)[1] * inv - 0.5;
            let ub = position_at(flight, q, t)[1] * inv - 0.5;
            let may_cross = floor_i64(ua.min(ub) - 1e-8) != floor_i64(ua.max(ub) + 1e-8);
            self.cand[n_cand] = i as u32;
            n_cand += (may_cross & (t > t0)) as usize;
        }
        for c in 0..n_cand {
            let q = &p[self.cand[c] as usize];
            self.crossings(q, flight, q.t.max(last), t);
        }
        self.buf[KIN] = kxx;
        self.buf[KIN + 1] = kzz;
        self.buf[KIN + 2] = kxz;
        for k in 0..3 {
            self.buf[KIN + k] /= area;
        }
        for k in 0..s {
            self.buf[SLICES + k] = self.flux[k] / (self.l[0] * dt);
            self.buf[SLICES + s + k] = self.planes[k] / (self.l[0] * dt);
        }
        self.buf[COLL] = self.coll[0] / (area * dt);
        self.buf[COLL + 1] = self.coll[1] / (area * dt);
        self.buf[COLL + 2] = 0.5 * (self.coll[2] + self.coll[3]) / (area * dt);
        let ns = self.mass.len();
        let base = SLICES + 2 * s;
        for a in 0..ns {
            for b in 0..ns {
                self.buf[base + a * ns + b] =
                    self.pairs[a * ns + b] / (self.counts[a].max(1) as f64 * dt);
            }
        }
        let wb = self.walls_base();
        for w in 0..4 {
            self.buf[wb + w] = self.walls[w] / (self.l[1 - w / 2] * dt);
        }
        self.walls = [0.0; 4];
        let xb = self.xz_base();
        if let Some((flux, planes)) = self.xz.as_mut() {
            for k in 0..s {
                self.buf[xb + k] = flux[k] / (self.l[0] * dt);
                self.buf[xb + s + k] = planes[k] / (self.l[0] * dt);
            }
            flux.iter_mut().for_each(|x| *x = 0.0);
            planes.iter_mut().for_each(|x| *x = 0.0);
        }
        self.last_tensor = [0, 1, 2].map(|k| self.buf[KIN + k] + self.buf[COLL + k]);
        self.acc.push(&self.buf);
        self.last = t;
        self.coll = [0.0; 4];
        self.planes.iter_mut().for_each(|x| *x = 0.0);
        self.flux.iter_mut().for_each(|x| *x = 0.0);
        self.pairs.iter_mut().for_each(|x| *x = 0.0);
    }

    /// The stored states, never a peculiar snapshot: the flights open at the sample
    /// still have plane crossings to book.
    fn sample_system<
        P: crate::core::seams::PairRule,
        B: crate::core::seams::Baths,
        F: Flight,
        W: crate::core::seams::Boundary,
    >(
        &mut self,
        sys: &crate::core::system::System<P, B, F, W>,
        t: f64,
    ) {
        self.sample(&sys.p, &sys.flight, t);
    }

    #[inline]
    fn before_event<F: Flight>(&mut self, _i: usize, q: &Particle, flight: &F, t: f64) {
        // The flight since the later of its start and the previous sample; nothing
        // before the first sample opens the window.
        if self.last.is_nan() {
            return;
        }
        let t0 = q.t.max(self.last);
        if t > t0 {
            self.crossings(q, flight, t0, t);
        }
    }

    #[inline]
    fn on_physical(&mut self, e: Physical, p: &[Particle]) {
        if let Physical::Boundary {
            i, impulse, wall, ..
        } = e
        {
            let w = (wall as usize).min(3);
            self.walls[w] += impulse[w / 2].abs();
            if w / 2 == 1 {
                self.wall_planes(p[i].x[1], p[i].radius, w == 2, impulse[1].abs());
            }
            return;
        }
        if let Physical::Collision {
            i,
            j,
            impulse: g,
            separation: r,
            ..
        } = e
        {
            self.coll[0] += r[0] * g[0];
            self.coll[1] += r[1] * g[1];
            self.coll[2] += r[0] * g[1];
            self.coll[3] += r[1] * g[0];
            let ns = self.mass.len();
            let (a, b) = (p[i].species as usize, p[j].species as usize);
            self.pairs[a * ns + b] += 1.0;
            self.pairs[b * ns + a] += 1.0;
            // Planes z_k + m·l_z strictly between the two centres; the disk above gets
            // `sign(r_z) J_z` (J is the momentum given to i). In units of dz shifted by ½
            // the planes are the integers; the centres are at most one box from [0, l_z),
            // so k needs at most one shift by the number of planes.
            let inv = self.inv_dz;
            let yb = wrap(p[j].x[1], self.l[1]) * inv - 0.5;
            let ya = yb + r[1] * inv;
            let (lo, hi, up) = if r[1] >= 0.0 {
                (yb, ya, g[1])
            } else {
                (ya, yb, -g[1])
            };
            let n = self.slices as i64;
            let mut k = floor_i64(lo) + 1;
            while (k as f64) < hi {
                let m = if k < 0 {
                    k + n
                } else if k >= n {
                    k - n
                } else {
                    k
                };
                let m = m.clamp(0, n - 1) as usize;
                self.planes[m] += up;
                if let Some((_, planes)) = self.xz.as_mut() {
                    planes[m] += if r[1] >= 0.0 { g[0] } else { -g[0] };
                }
                k += 1;
            }
        }
    }

    fn rebase(&mut self, offset: f64) {
        self.next -= offset;
        self.last -= offset;
    }
}

impl Persist for Pressure {
    fn save(&self, w: &mut Writer) {
        w.tag(b"PRES");
        w.u64(self.slices as u64);
        w.u64(self.mass.len() as u64);
        w.f64(self.next);
        w.f64(self.interval);
        w.f64(self.last);
        w.f64s(&self.coll);
        w.f64s(&self.planes);
        w.f64s(&self.flux);
        w.f64s(&self.pairs);
        w.f64s(&self.walls);
        self.acc.save(w);
    }
    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"PRES")?;
        let (s, ns) = (r.u64()? as usize, r.u64()? as usize);
        if s != self.slices || ns != self.mass.len() {
            return Err(CheckpointError::Mismatch(format!(
                "pressure with {s} planes and {ns} species, the scene has {} and {}",
                self.slices,
                self.mass.len()
            )));
        }
        self.next = r.f64()?;
        self.interval = r.f64()?;
        self.last = r.f64()?;
        let c = r.f64s("collisional stress", Some(4))?;
        self.coll.copy_from_slice(&c);
        self.planes = r.f64s("plane fluxes", Some(s))?;
        self.flux = r.f64s("plane crossings", Some(s))?;
        self.pairs = r.f64s("pair counts", Some(ns * ns))?;
        let w = r.f64s("wall impulses", Some(4))?;
        self.walls.copy_from_slice(&w);
        self.acc.load(r)
    }
}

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

mod planes;
use planes::floor_i64;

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
    /// Spheres with walls along y: `Σ |J_y|` of the low and high y wall since the
    /// previous sample (their pressures sit after every other block).
    walls_y: Option<[f64; 2]>,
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
    /// The box's side across x and the vertical (1 for disks, `l_y` for spheres): areas
    /// of planes and walls are lengths times it, the box's measure `l_x l_z` times it.
    depth: f64,
    /// Spheres: the collisional `Σ r_α J_β` of the components disks do not have, `yy`,
    /// `xy`, `yx`, `yz`, `zy`, since the previous sample (`None` for disks).
    coll3: Option<[f64; 5]>,
}

const KIN: usize = 0;
const COLL: usize = 3;
const SLICES: usize = 6;

/// The pressure tensor `(xx, zz, xz)`, one component's mean and block SE each; for
/// spheres also `yy`, `xy` and `yz` (the full symmetric tensor).
#[derive(Clone, Copy, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct Tensor {
    /// `P_xx`.
    pub xx: MeanSe,
    /// `P_zz`.
    pub zz: MeanSe,
    /// `P_xz` (the symmetric part `(P_xz + P_zx)/2`).
    pub xz: MeanSe,
    /// Spheres: `P_yy`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yy: Option<MeanSe>,
    /// Spheres: `P_xy` (symmetric part).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xy: Option<MeanSe>,
    /// Spheres: `P_yz` (symmetric part).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yz: Option<MeanSe>,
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
    /// Isotropic pressure: the trace over `d`, `(P_xx + P_zz)/2` for disks,
    /// `(P_xx + P_yy + P_zz)/3` for spheres.
    pub p: MeanSe,
    /// `Z = P V/(N T)`, `T = Σ m v²/(d N)`, where one temperature and one density apply
    /// to the whole box (no bath lines, no walls); `None` otherwise.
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
            walls_y: None,
            acc: BlockAccumulator::new(dim, 16),
            buf: vec![0.0; dim],
            last_tensor: [f64::NAN; 3],
            rate: 0.0,
            xz: None,
            cand: Vec::new(),
            depth: 1.0,
            coll3: None,
        }
    }

    /// Spheres in a box whose side across x and the vertical is `ly` (the box given to
    /// [`Pressure::new`] is then `[l_x, l_z]`): the full tensor, plane and wall areas.
    pub fn with_depth(mut self, ly: f64) -> Self {
        self.depth = ly;
        self.coll3 = Some([0.0; 5]);
        let dim = self.buf.len() + 6;
        self.acc = BlockAccumulator::new(dim, 16);
        self.buf = vec![0.0; dim];
        self
    }

    /// Where the sphere components sit in a block: kinetic `yy, xy, yz`, then
    /// collisional.
    fn extra_base(&self) -> usize {
        self.xz_base() + self.xz.as_ref().map_or(0, |_| 2 * self.slices)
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

    /// Spheres: also reports the pressure on the two walls along y (area `l_x l_z`).
    pub fn with_y_walls(mut self) -> Self {
        self.walls_y = Some([0.0; 2]);
        let dim = self.buf.len() + 2;
        self.acc = BlockAccumulator::new(dim, 16);
        self.buf = vec![0.0; dim];
        self
    }

    /// Where the y walls' pressures sit in a block: after the sphere components.
    fn y_walls_base(&self) -> usize {
        self.extra_base() + self.coll3.as_ref().map_or(0, |_| 6)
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
        // The sphere components: kinetic at `e`, collisional at `e + 3`.
        let e = self.extra_base();
        let (eb, ew) = if base == KIN {
            (e, with.map(|_| e + 3))
        } else {
            (e + 3, None)
        };
        let extra = |k: usize| {
            self.coll3
                .map(|_| self.component(move |b: &[f64]| b[eb + k] + ew.map_or(0.0, |w| b[w + k])))
        };
        Tensor {
            xx: get(0),
            zz: get(1),
            xz: get(2),
            yy: extra(0),
            xy: extra(1),
            yz: extra(2),
        }
    }

    /// Per block: the trace of the total tensor and of its kinetic part.
    fn traces(&self, b: &[f64]) -> (f64, f64) {
        let e = self.extra_base();
        if self.coll3.is_some() {
            let kin = b[KIN] + b[KIN + 1] + b[e];
            (kin + b[COLL] + b[COLL + 1] + b[e + 3], kin)
        } else {
            let kin = b[KIN] + b[KIN + 1];
            (kin + b[COLL] + b[COLL + 1], kin)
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
                    let (tot, kin) = self.traces(b);
                    tot / kin
                })
                .collect();
            mean_se(&v)
        });
        PressureSummary {
            total: self.tensor(KIN, Some(COLL)),
            kinetic: self.tensor(KIN, None),
            collisional: self.tensor(COLL, None),
            p: if self.coll3.is_some() {
                self.component(|b| self.traces(b).0 / 3.0)
            } else {
                self.component(|b| 0.5 * (b[KIN] + b[KIN + 1] + b[COLL] + b[COLL + 1]))
            },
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
                .chain(self.walls_y.iter().flat_map(|_| {
                    (0..2).map(|side| WallPressure {
                        wall: format!("y {}", if side == 0 { "low" } else { "high" }),
                        pressure: self.component(|b| b[self.y_walls_base() + side]),
                    })
                }))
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

impl Pressure {
    /// Time of the next sample (the observer's [`Observer::next_due`], in any dimension).
    #[inline(always)]
    pub fn next_due(&self) -> f64 {
        self.next
    }

    /// Shifts stored times by `-offset` ([`Observer::rebase`]).
    pub fn rebase(&mut self, offset: f64) {
        self.next -= offset;
        self.last -= offset;
    }
}

/// In `D` dimensions: the vertical is the last axis; spheres (after
/// [`Pressure::with_depth`]) also get `yy`, `xy` and `yz`.
impl<const D: usize> Observer<D> for Pressure {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        Pressure::next_due(self)
    }

    fn sample<F: Flight<D>>(&mut self, p: &[Particle<D>], flight: &F, t: f64) {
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
            if let Some(c) = self.coll3.as_mut() {
                *c = [0.0; 5];
            }
            return;
        }
        let s = self.slices;
        // The box's area (disks) or volume (spheres); planes' and walls' measures.
        let area = self.l[0] * self.l[1] * self.depth;
        let section = self.l[0] * self.depth;
        self.buf.iter_mut().for_each(|x| *x = 0.0);
        let (mut kxx, mut kzz, mut kxz) = (0.0, 0.0, 0.0);
        let (mut kyy, mut kxy, mut kyz) = (0.0, 0.0, 0.0);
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
                v[0] -= self.rate * position_at(flight, q, t)[D - 1];
            }
            let (mx, mz) = (m * v[0], m * v[D - 1]);
            kxx += mx * v[0];
            kzz += mz * v[D - 1];
            kxz += mx * v[D - 1];
            if D == 3 {
                let my = m * v[1];
                kyy += my * v[1];
                kxy += mx * v[1];
                kyz += my * v[D - 1];
            }
            let t0 = q.t.max(last);
            if F::ACTIVE {
                if t > t0 {
                    self.crossings(q, flight, t0, t);
                }
                continue;
            }
            let ua = position_at(flight, q, t0)[D - 1] * inv - 0.5;
            let ub = position_at(flight, q, t)[D - 1] * inv - 0.5;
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
            self.buf[SLICES + k] = self.flux[k] / (section * dt);
            self.buf[SLICES + s + k] = self.planes[k] / (section * dt);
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
            self.buf[wb + w] = self.walls[w] / (self.l[1 - w / 2] * self.depth * dt);
        }
        self.walls = [0.0; 4];
        let yb = self.y_walls_base();
        if let Some(wy) = self.walls_y.as_mut() {
            for (side, j) in wy.iter().enumerate() {
                self.buf[yb + side] = j / (self.l[0] * self.l[1] * dt);
            }
            *wy = [0.0; 2];
        }
        let xb = self.xz_base();
        if let Some((flux, planes)) = self.xz.as_mut() {
            for k in 0..s {
                self.buf[xb + k] = flux[k] / (section * dt);
                self.buf[xb + s + k] = planes[k] / (section * dt);
            }
            flux.iter_mut().for_each(|x| *x = 0.0);
            planes.iter_mut().for_each(|x| *x = 0.0);
        }
        let eb = self.extra_base();
        if let Some(c) = self.coll3.as_mut() {
            self.buf[eb] = kyy / area;
            self.buf[eb + 1] = kxy / area;
            self.buf[eb + 2] = kyz / area;
            self.buf[eb + 3] = c[0] / (area * dt);
            self.buf[eb + 4] = 0.5 * (c[1] + c[2]) / (area * dt);
            self.buf[eb + 5] = 0.5 * (c[3] + c[4]) / (area * dt);
            *c = [0.0; 5];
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
        P: crate::core::seams::PairRule<D>,
        B: crate::core::seams::Baths<D>,
        F: Flight<D>,
        W: crate::core::seams::Boundary<D>,
    >(
        &mut self,
        sys: &crate::core::system::System<P, B, F, W, D>,
        t: f64,
    ) {
        self.sample(&sys.p, &sys.flight, t);
    }

    #[inline]
    fn before_event<F: Flight<D>>(&mut self, _i: usize, q: &Particle<D>, flight: &F, t: f64) {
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
    fn on_physical(&mut self, e: Physical<D>, p: &[Particle<D>]) {
        if let Physical::Boundary {
            i, impulse, wall, ..
        } = e
        {
            // Walls `2·axis + side` with axis 0 (x), 1 (the vertical) or 2 (y of spheres).
            let w = wall as usize;
            if w >= 4 {
                if let Some(wy) = self.walls_y.as_mut() {
                    wy[(w - 4).min(1)] += impulse[1].abs();
                }
                return;
            }
            let axis = if w / 2 == 0 { 0 } else { D - 1 };
            self.walls[w] += impulse[axis].abs();
            if w / 2 == 1 {
                self.wall_planes(p[i].x[D - 1], p[i].radius, w == 2, impulse[D - 1].abs());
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
            let z = D - 1;
            self.coll[0] += r[0] * g[0];
            self.coll[1] += r[z] * g[z];
            self.coll[2] += r[0] * g[z];
            self.coll[3] += r[z] * g[0];
            if D == 3
                && let Some(c) = self.coll3.as_mut()
            {
                c[0] += r[1] * g[1];
                c[1] += r[0] * g[1];
                c[2] += r[1] * g[0];
                c[3] += r[1] * g[z];
                c[4] += r[z] * g[1];
            }
            let ns = self.mass.len();
            let (a, b) = (p[i].species as usize, p[j].species as usize);
            self.pairs[a * ns + b] += 1.0;
            self.pairs[b * ns + a] += 1.0;
            // Planes z_k + m·l_z strictly between the two centres; the disk above gets
            // `sign(r_z) J_z` (J is the momentum given to i). In units of dz shifted by ½
            // the planes are the integers; the centres are at most one box from [0, l_z),
            // so k needs at most one shift by the number of planes.
            let inv = self.inv_dz;
            let yb = wrap(p[j].x[z], self.l[1]) * inv - 0.5;
            let ya = yb + r[z] * inv;
            let (lo, hi, up) = if r[z] >= 0.0 {
                (yb, ya, g[z])
            } else {
                (ya, yb, -g[z])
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
                    planes[m] += if r[z] >= 0.0 { g[0] } else { -g[0] };
                }
                k += 1;
            }
        }
    }

    fn rebase(&mut self, offset: f64) {
        Pressure::rebase(self, offset);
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
        if let Some(wy) = &self.walls_y {
            w.f64s(wy);
        }
        if let Some(c) = &self.coll3 {
            w.f64s(c);
        }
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
        if let Some(wy) = self.walls_y.as_mut() {
            wy.copy_from_slice(&r.f64s("y wall impulses", Some(2))?);
        }
        if let Some(c) = self.coll3.as_mut() {
            c.copy_from_slice(&r.f64s("sphere stress components", Some(5))?);
        }
        self.acc.load(r)
    }
}

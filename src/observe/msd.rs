//! Mean squared displacement and velocity autocorrelation per species (PHYSICS.md §10.4),
//! from unwrapped positions, at log-spaced lags.
//!
//! **Unwrapping is exact.** The engine wraps a disk into the box only when a physical
//! event moves it ([`Observer::before_event`] is called just before); there the observer
//! counts the images the flight crossed, `k = (x_end − wrap(x_end))/l` along each
//! periodic axis, with the engine's own `x_end = x + displacement(v, t − t_q)` and
//! [`wrap`]. The unwrapped position at any time is then the virtual position plus the
//! image count times the side.
//!
//! **In a sheared box** ([`Msd::sheared`]) the displacement is the peculiar path
//! `∫ V dt`, `V = v − γ̇ z x̂`, and the VACF `⟨V(0)·V(τ)⟩`, so the identity below holds as
//! at rest. Along a straight flight of length `τ`, `∫ V_x = v_x τ − γ̇ τ (z + v_z τ/2)`; at
//! each event the path's end minus the disk's new stored position is booked (a crossing's
//! jumps of x and z are not part of the path). The mean flow's advection is not in it.
//!
//! **Estimator.** Time origins every `origin_interval`; at each origin the unwrapped
//! positions and velocities of all disks are kept, and at each lag `τ_k` after it
//! (`τ_0 = 0`, then `lag_min·q^{k−1}` up to `lag_max`, `q = 10^{1/per_decade}`)
//! `⟨|r(t₀+τ) − r(t₀)|²⟩` and `⟨v(t₀)·v(t₀+τ)⟩` per species are added. An origin
//! whose lags are all taken is one sample of the block accumulator, so the SEs are the
//! blocks' (blocks span many origins; neighbouring origins overlap within `lag_max`).
//!
//! The identity `⟨Δr²(τ)⟩ = 2∫₀^τ (τ − s) C(s) ds` (exact for a stationary process) is
//! evaluated per block with [`msd_from_vacf`], so its
//! difference has the joint SE of both estimators.

use crate::core::engine::Observer;
use crate::core::persist::{CheckpointError, Persist, Reader, Writer};
use crate::core::seams::{Flight, velocity_at};
use crate::core::system::{Particle, wrap};
use crate::observe::stats::{BlockAccumulator, MeanSe, extrapolation_weights, mean_se};
use serde::Serialize;
use std::collections::VecDeque;

/// One row of `msd.csv`.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct MsdRow {
    /// Species name.
    pub species: String,
    /// Lag.
    pub t: f64,
    /// `⟨|Δr|²⟩`.
    pub msd: f64,
    /// Its block SE.
    pub msd_se: f64,
    /// `C(t) = ⟨v(0)·v(t)⟩`.
    pub vacf: f64,
    /// Its block SE.
    pub vacf_se: f64,
    /// `C(t)/C(0)`.
    pub psi: f64,
    /// `2∫₀^t (t − s) C(s) ds` from the measured `C` (cubic interpolation between lags).
    pub msd_from_vacf: f64,
    /// Block SE of `msd − msd_from_vacf` (the identity's joint SE).
    pub identity_se: f64,
    /// `msd_from_vacf` with cubic minus with quadratic interpolation: the quadrature's
    /// error scale.
    pub quadrature_bias: f64,
    /// The ballistic line `C(0) t²`.
    pub ballistic: f64,
    /// The Enskog line `4 D_E t` (NaN where no `D_E` was given).
    pub enskog: f64,
    /// `D(t)/D_E` with `D(t) = ⟨|Δr|²⟩/(4t)`.
    pub d_over_enskog: f64,
    /// Its block SE.
    pub d_over_enskog_se: f64,
}

/// The initial slope of `ψ(t) = C(t)/C(0)` of one species, for `summary.json`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct VacfSlope {
    /// `ψ'(0)`: `(ψ(τ) − 1)/τ` over the lags of the first decade, a line extrapolated
    /// to `τ = 0`, per block.
    pub slope: MeanSe,
    /// The quadratic's value minus the line's: the extrapolation's bias allowance.
    pub bias: f64,
    /// Lags in the fit.
    pub lags: usize,
}

/// One block's MSD, VACF and MSD from the VACF, at the lags.
type BlockCurves = (Vec<f64>, Vec<f64>, Vec<f64>);

struct Origin {
    t0: f64,
    next: usize,
    x: Vec<[f64; 2]>,
    v: Vec<[f64; 2]>,
    /// Per species and lag: `Σ |Δr|²`, then `Σ v(0)·v(τ)`.
    sums: Vec<f64>,
}

/// The MSD/VACF observer (see the module docs).
pub struct Msd {
    lags: Vec<f64>,
    interval: f64,
    next_origin: f64,
    l: [f64; 2],
    periodic: [bool; 2],
    ns: usize,
    counts: Vec<f64>,
    images: Vec<[i32; 2]>,
    live: VecDeque<Origin>,
    acc: BlockAccumulator,
    origins: u64,
    /// Deliberately broken (tests only): wrapped positions, the crossings missed.
    wrapped: bool,
    /// A sheared box: the peculiar path (see the module docs).
    sheared: Option<Sheared>,
}

/// The peculiar path in a sheared box: per disk the path minus the stored position
/// (`base`), and path ends booked before an event, settled after it (`pending`).
struct Sheared {
    rate: f64,
    base: Vec<[f64; 2]>,
    pending: Vec<(usize, [f64; 2])>,
}

/// The peculiar path of `q` at `t` (without the disk's base) and its peculiar velocity
/// `V = v − γ̇ z x̂`, for a straight flight.
#[inline(always)]
fn peculiar_path<F: Flight>(q: &Particle, flight: &F, t: f64, rate: f64) -> ([f64; 2], [f64; 2]) {
    let tau = t - q.t;
    let d = flight.displacement(q.v, tau);
    let z = q.x[1] + d[1];
    let v = velocity_at(flight, q, t);
    (
        [q.x[0] + d[0] - rate * tau * (q.x[1] + 0.5 * d[1]), z],
        [v[0] - rate * z, v[1]],
    )
}

impl Msd {
    /// Lags `0, lag_min, …, lag_max` (`per_decade` per factor ten), origins every
    /// `origin_interval` from `start`, for `n` disks of `counts` per species in a box
    /// `l` periodic along `periodic`. `wrapped` breaks the estimator on purpose (the
    /// image counts are ignored), for the tests that show the identity catches it.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        lag_min: f64,
        lag_max: f64,
        per_decade: u32,
        origin_interval: f64,
        start: f64,
        l: [f64; 2],
        periodic: [bool; 2],
        counts: Vec<usize>,
        wrapped: bool,
    ) -> Self {
        let lags = lag_grid(lag_min, lag_max, per_decade);
        let ns = counts.len();
        let n: usize = counts.iter().sum();
        Msd {
            acc: BlockAccumulator::new(ns * lags.len() * 2, 16),
            lags,
            interval: origin_interval,
            next_origin: start,
            l,
            periodic,
            ns,
            counts: counts.iter().map(|&c| c as f64).collect(),
            images: vec![[0; 2]; n],
            live: VecDeque::new(),
            origins: 0,
            wrapped,
            sheared: None,
        }
    }

    /// A sheared box at rate `γ̇`, straight flights (module docs); with `wrapped`, the
    /// broken estimator keeps the plane's jumps.
    pub fn sheared(mut self, rate: f64) -> Self {
        self.sheared = Some(Sheared {
            rate,
            base: vec![[0.0; 2]; self.images.len()],
            pending: Vec::with_capacity(2),
        });
        self
    }

    /// The peculiar position and velocity of `q` (disk `i`) at `t` in a sheared box.
    #[inline]
    fn peculiar<F: Flight>(
        sh: &Sheared,
        i: usize,
        q: &Particle,
        flight: &F,
        t: f64,
    ) -> ([f64; 2], [f64; 2]) {
        let (x, v) = peculiar_path(q, flight, t, sh.rate);
        let b = sh.base[i];
        ([x[0] + b[0], x[1] + b[1]], v)
    }

    /// The lags, `0` first.
    pub fn lags(&self) -> &[f64] {
        &self.lags
    }

    /// Origins whose lags are all taken.
    pub fn origins(&self) -> u64 {
        self.origins
    }

    /// The unwrapped position of `q` (disk `i`) at `t`.
    #[inline]
    fn unwrapped<F: Flight>(&self, i: usize, q: &Particle, flight: &F, t: f64) -> [f64; 2] {
        unwrapped_at(
            q,
            flight,
            t,
            self.images[i],
            self.l,
            self.periodic,
            self.wrapped,
        )
    }

    fn open(&mut self, p: &[Particle], flight: &impl Flight, t: f64) {
        let nl = self.lags.len();
        let mut o = Origin {
            t0: t,
            next: 1,
            x: Vec::with_capacity(p.len()),
            v: Vec::with_capacity(p.len()),
            sums: vec![0.0; self.ns * nl * 2],
        };
        for (i, q) in p.iter().enumerate() {
            let (x, v) = match &self.sheared {
                Some(sh) => Self::peculiar(sh, i, q, flight, t),
                None => (self.unwrapped(i, q, flight, t), velocity_at(flight, q, t)),
            };
            o.x.push(x);
            o.v.push(v);
            let s = q.species as usize;
            o.sums[(s * nl) * 2 + 1] += v[0] * v[0] + v[1] * v[1];
        }
        self.live.push_back(o);
    }

    fn take(&mut self, k: usize, p: &[Particle], flight: &impl Flight) {
        let nl = self.lags.len();
        let Msd {
            live,
            lags,
            images,
            l,
            periodic,
            wrapped,
            ns,
            sheared,
            ..
        } = self;
        let o = &mut live[k];
        let (t, lag) = (o.t0 + lags[o.next], o.next);
        // Per species Σ|Δr|² and Σ v(0)·v(τ), in disk order (each lag's slot starts at 0,
        // so adding the totals at the end gives the same bits as adding disk by disk).
        let mut acc = vec![0.0; 2 * *ns];
        for (i, (((q, x0), v0), &im)) in p.iter().zip(&o.x).zip(&o.v).zip(images.iter()).enumerate()
        {
            let (x, v) = match sheared {
                Some(sh) => Self::peculiar(sh, i, q, flight, t),
                None => (
                    unwrapped_at(q, flight, t, im, *l, *periodic, *wrapped),
                    velocity_at(flight, q, t),
                ),
            };
            let s = q.species as usize;
            let (dx, dy) = (x[0] - x0[0], x[1] - x0[1]);
            acc[2 * s] += dx * dx + dy * dy;
            acc[2 * s + 1] += v[0] * v0[0] + v[1] * v0[1];
        }
        for s in 0..*ns {
            o.sums[(s * nl + lag) * 2] += acc[2 * s];
            o.sums[(s * nl + lag) * 2 + 1] += acc[2 * s + 1];
        }
        o.next += 1;
    }

    fn finish_complete(&mut self) {
        let nl = self.lags.len();
        while self.live.front().is_some_and(|o| o.next == nl) {
            let o = self.live.pop_front().expect("front");
            let mut row = o.sums;
            for s in 0..self.ns {
                let c = self.counts[s].max(1.0);
                for x in &mut row[s * nl * 2..(s + 1) * nl * 2] {
                    *x /= c;
                }
            }
            self.acc.push(&row);
            self.origins += 1;
        }
    }

    /// Per block and species: the MSD and VACF at each lag.
    fn block_curves(&self) -> Vec<Vec<(Vec<f64>, Vec<f64>)>> {
        let nl = self.lags.len();
        let bs = self.acc.block_size().max(1) as f64;
        self.acc
            .blocks()
            .iter()
            .map(|b| {
                (0..self.ns)
                    .map(|s| {
                        let m = (0..nl).map(|k| b[(s * nl + k) * 2] / bs).collect();
                        let c = (0..nl).map(|k| b[(s * nl + k) * 2 + 1] / bs).collect();
                        (m, c)
                    })
                    .collect()
            })
            .collect()
    }

    /// Per species `C(0) = ⟨v²⟩` with its block SE (the species' temperature is
    /// `m C(0)/2`).
    pub fn mean_square_velocity(&self) -> Vec<MeanSe> {
        let curves = self.block_curves();
        (0..self.ns)
            .map(|s| mean_se(&curves.iter().map(|b| b[s].1[0]).collect::<Vec<_>>()))
            .collect()
    }

    /// The table, species by species; `d_enskog` per species (NaN where unknown).
    pub fn table(&self, names: &[String], d_enskog: &[f64]) -> Vec<MsdRow> {
        let curves = self.block_curves();
        let nl = self.lags.len();
        let mut rows = vec![];
        for (s, name) in names.iter().enumerate().take(self.ns) {
            let per_block: Vec<BlockCurves> = curves
                .iter()
                .map(|b| {
                    let (m, c) = &b[s];
                    (m.clone(), c.clone(), msd_from_vacf(&self.lags, c, 3))
                })
                .collect();
            let col = |f: &dyn Fn(&BlockCurves) -> f64| {
                mean_se(&per_block.iter().map(f).collect::<Vec<_>>())
            };
            let c0 = col(&|b| b.1[0]).mean;
            let mean_c: Vec<f64> = (0..nl)
                .map(|k| per_block.iter().map(|b| b.1[k]).sum::<f64>() / per_block.len() as f64)
                .collect();
            let quad2 = msd_from_vacf(&self.lags, &mean_c, 2);
            let quad3 = msd_from_vacf(&self.lags, &mean_c, 3);
            let de = d_enskog.get(s).copied().unwrap_or(f64::NAN);
            for k in 0..nl {
                let t = self.lags[k];
                let msd = col(&|b| b.0[k]);
                let vacf = col(&|b| b.1[k]);
                let from = col(&|b| b.2[k]);
                let diff = col(&|b| b.0[k] - b.2[k]);
                let d = if k == 0 {
                    MeanSe {
                        mean: f64::NAN,
                        se: f64::NAN,
                    }
                } else {
                    col(&|b| b.0[k] / (4.0 * t * de))
                };
                rows.push(MsdRow {
                    species: name.clone(),
                    t,
                    msd: msd.mean,
                    msd_se: msd.se,
                    vacf: vacf.mean,
                    vacf_se: vacf.se,
                    psi: vacf.mean / c0,
                    msd_from_vacf: from.mean,
                    identity_se: diff.se,
                    quadrature_bias: quad3[k] - quad2[k],
                    ballistic: c0 * t * t,
                    enskog: 4.0 * de * t,
                    d_over_enskog: d.mean,
                    d_over_enskog_se: d.se,
                });
            }
        }
        rows
    }

    /// Per species the initial slope of `ψ` (see [`VacfSlope`]).
    pub fn vacf_slopes(&self) -> Vec<VacfSlope> {
        let curves = self.block_curves();
        let top = self.lags.get(1).map_or(0.0, |l| 10.0 * l * (1.0 + 1e-9));
        let idx: Vec<usize> = (1..self.lags.len())
            .filter(|&k| self.lags[k] <= top)
            .collect();
        let x: Vec<f64> = idx.iter().map(|&k| self.lags[k]).collect();
        let (w1, w2) = if x.len() >= 3 {
            (
                extrapolation_weights(&x, 0.0, 1),
                extrapolation_weights(&x, 0.0, 2),
            )
        } else {
            (vec![], vec![])
        };
        (0..self.ns)
            .map(|s| {
                let fit = |w: &[f64], b: &(Vec<f64>, Vec<f64>)| -> f64 {
                    idx.iter()
                        .zip(w)
                        .map(|(&k, wk)| wk * (b.1[k] / b.1[0] - 1.0) / self.lags[k])
                        .sum()
                };
                if w1.is_empty() {
                    return VacfSlope {
                        slope: MeanSe {
                            mean: f64::NAN,
                            se: f64::NAN,
                        },
                        bias: f64::NAN,
                        lags: x.len(),
                    };
                }
                let lin: Vec<f64> = curves.iter().map(|b| fit(&w1, &b[s])).collect();
                let quad: Vec<f64> = curves.iter().map(|b| fit(&w2, &b[s])).collect();
                let (ml, mq) = (mean_se(&lin), mean_se(&quad));
                VacfSlope {
                    slope: ml,
                    bias: mq.mean - ml.mean,
                    lags: x.len(),
                }
            })
            .collect()
    }

    /// The due instant of origin `k`'s next lag.
    fn due_of(&self, k: usize) -> f64 {
        let o = &self.live[k];
        o.t0 + self.lags[o.next]
    }
}

/// The unwrapped position of `q` at `t`: its virtual position plus `images` box sides
/// along the periodic axes (or wrapped into the box: the deliberately broken estimator).
#[inline(always)]
fn unwrapped_at<F: Flight>(
    q: &Particle,
    flight: &F,
    t: f64,
    images: [i32; 2],
    l: [f64; 2],
    periodic: [bool; 2],
    wrapped: bool,
) -> [f64; 2] {
    let d = flight.displacement(q.v, t - q.t);
    let mut x = [q.x[0] + d[0], q.x[1] + d[1]];
    for (a, xa) in x.iter_mut().enumerate() {
        if periodic[a] {
            if wrapped {
                *xa = wrap(*xa, l[a]);
            } else {
                *xa += f64::from(images[a]) * l[a];
            }
        }
    }
    x
}

/// `0`, then `lag_min·q^j` for `j = 0, 1, …` while at most `lag_max` (`q =
/// 10^{1/per_decade}`), `lag_max` itself last if the grid stops short of it by more than
/// round-off.
pub fn lag_grid(lag_min: f64, lag_max: f64, per_decade: u32) -> Vec<f64> {
    let q = 10f64.powf(1.0 / f64::from(per_decade.max(1)));
    let mut lags = vec![0.0];
    let mut j = 0;
    loop {
        let t = lag_min * q.powi(j);
        if t > lag_max * (1.0 + 1e-9) {
            break;
        }
        lags.push(t);
        j += 1;
    }
    if lags.last().is_some_and(|&t| t < lag_max * (1.0 - 1e-9)) {
        lags.push(lag_max);
    }
    lags
}

/// `2∫₀^{τ_m} (τ_m − s) C(s) ds` at every lag `τ_m` from `C` at the lags (`τ_0 = 0`),
/// with `C` interpolated between lags by the Lagrange polynomial of degree `order`
/// (2 or 3) through the nearest lags, each interval integrated exactly by 3-point
/// Gauss–Legendre. The two orders' difference is the quadrature's error scale.
pub fn msd_from_vacf(lags: &[f64], c: &[f64], order: usize) -> Vec<f64> {
    let m = lags.len();
    let pts = (order + 1).min(m);
    // Per interval [τ_k, τ_k+1]: ∫ C ds and ∫ s C ds.
    let gl = [
        (-(0.6f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6f64).sqrt(), 5.0 / 9.0),
    ];
    let mut a = vec![0.0; m];
    let mut b = vec![0.0; m];
    for k in 0..m.saturating_sub(1) {
        let first = k.saturating_sub((pts - 1) / 2).min(m - pts);
        let idx: Vec<usize> = (first..first + pts).collect();
        let (lo, hi) = (lags[k], lags[k + 1]);
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        for (u, w) in gl {
            let s = mid + half * u;
            let mut cs = 0.0;
            for &i in &idx {
                let mut li = 1.0;
                for &j in &idx {
                    if j != i {
                        li *= (s - lags[j]) / (lags[i] - lags[j]);
                    }
                }
                cs += li * c[i];
            }
            a[k] += w * half * cs;
            b[k] += w * half * s * cs;
        }
    }
    let mut out = vec![0.0; m];
    let (mut sa, mut sb) = (0.0, 0.0);
    for mm in 1..m {
        sa += a[mm - 1];
        sb += b[mm - 1];
        out[mm] = 2.0 * (lags[mm] * sa - sb);
    }
    out
}

impl Observer for Msd {
    fn next_due(&self) -> f64 {
        (0..self.live.len())
            .map(|k| self.due_of(k))
            .fold(self.next_origin, f64::min)
    }

    fn sample<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        // Each instant due at or before `t` at its own time, in time order.
        loop {
            let mut best = (self.next_origin, usize::MAX);
            for k in 0..self.live.len() {
                let d = self.due_of(k);
                if d < best.0 {
                    best = (d, k);
                }
            }
            if best.0 > t {
                break;
            }
            if best.1 == usize::MAX {
                self.open(p, flight, best.0);
                self.next_origin += self.interval;
            } else {
                self.take(best.1, p, flight);
            }
            self.finish_complete();
        }
    }

    #[inline(always)]
    fn before_event<F: Flight>(&mut self, i: usize, q: &Particle, flight: &F, t: f64) {
        if let Some(sh) = self.sheared.as_mut() {
            let end = peculiar_path(q, flight, t, sh.rate).0;
            sh.pending.push((i, end));
            return;
        }
        let d = flight.displacement(q.v, t - q.t);
        for (a, image) in self.images[i].iter_mut().enumerate() {
            if self.periodic[a] {
                let end = q.x[a] + d[a];
                let w = wrap(end, self.l[a]);
                if w != end {
                    *image += ((end - w) / self.l[a]).round() as i32;
                }
            }
        }
    }

    #[inline(always)]
    fn on_physical(&mut self, e: crate::core::engine::Physical, p: &[Particle]) {
        if let Some(sh) = self.sheared.as_mut() {
            if self.wrapped && matches!(e, crate::core::engine::Physical::Crossing { .. }) {
                // Deliberately broken: the plane's jumps stay in the path.
                sh.pending.clear();
                return;
            }
            for (i, end) in sh.pending.drain(..) {
                let b = &mut sh.base[i];
                *b = [b[0] + (end[0] - p[i].x[0]), b[1] + (end[1] - p[i].x[1])];
            }
        }
    }

    fn rebase(&mut self, offset: f64) {
        self.next_origin -= offset;
        for o in &mut self.live {
            o.t0 -= offset;
        }
    }
}

impl Msd {
    /// Writes the state a resumed run needs.
    pub fn save(&self, w: &mut Writer) {
        w.tag(b"MSD1");
        w.u64(self.lags.len() as u64);
        w.f64(self.next_origin);
        w.u64(self.origins);
        let im: Vec<f64> = self
            .images
            .iter()
            .flat_map(|m| [f64::from(m[0]), f64::from(m[1])])
            .collect();
        w.f64s(&im);
        if let Some(sh) = &self.sheared {
            w.f64s(&sh.base.iter().flatten().copied().collect::<Vec<_>>());
        }
        w.u64(self.live.len() as u64);
        for o in &self.live {
            w.f64(o.t0);
            w.u64(o.next as u64);
            w.f64s(&o.x.iter().flatten().copied().collect::<Vec<_>>());
            w.f64s(&o.v.iter().flatten().copied().collect::<Vec<_>>());
            w.f64s(&o.sums);
        }
        self.acc.save(w);
    }

    /// Reads what [`Msd::save`] wrote.
    ///
    /// # Errors
    /// A malformed checkpoint, or one with other lags or disks.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"MSD1")?;
        let nl = r.u64()? as usize;
        if nl != self.lags.len() {
            return Err(CheckpointError::Mismatch(format!(
                "MSD of {nl} lags, the scene has {}",
                self.lags.len()
            )));
        }
        self.next_origin = r.f64()?;
        self.origins = r.u64()?;
        let n = self.images.len();
        let im = r.f64s("image counts", Some(2 * n))?;
        self.images = im
            .chunks_exact(2)
            .map(|c| [c[0] as i32, c[1] as i32])
            .collect();
        if let Some(sh) = self.sheared.as_mut() {
            let b = r.f64s("peculiar paths", Some(2 * n))?;
            sh.base = b.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        }
        let live = r.u64()? as usize;
        if live > 1 << 20 {
            return Err(CheckpointError::Mismatch(format!(
                "{live} open MSD origins"
            )));
        }
        let pairs = |v: Vec<f64>| v.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        self.live.clear();
        for _ in 0..live {
            let t0 = r.f64()?;
            let next = r.u64()? as usize;
            if next == 0 || next >= nl {
                return Err(CheckpointError::Mismatch(format!(
                    "an MSD origin at lag {next} of {nl}"
                )));
            }
            let x = pairs(r.f64s("origin positions", Some(2 * n))?);
            let v = pairs(r.f64s("origin velocities", Some(2 * n))?);
            let sums = r.f64s("origin sums", Some(self.ns * nl * 2))?;
            self.live.push_back(Origin {
                t0,
                next,
                x,
                v,
                sums,
            });
        }
        self.acc.load(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::seams::Ballistic;

    fn disk(x: [f64; 2], v: [f64; 2]) -> Particle {
        Particle {
            x,
            v,
            t: 0.0,
            radius: 0.5,
            count: 0,
            species: 0,
            mass: 1.0,
        }
    }

    /// Moves disk 0 to `t` as the engine does at an event: the hook, then the wrap.
    fn event(m: &mut Msd, p: &mut [Particle], t: f64, l: [f64; 2]) {
        m.before_event(0, &p[0], &Ballistic, t);
        let q = &mut p[0];
        let d = Ballistic.displacement(q.v, t - q.t);
        q.x = [wrap(q.x[0] + d[0], l[0]), wrap(q.x[1] + d[1], l[1])];
        q.t = t;
    }

    #[test]
    fn the_quadrature_is_exact_for_cubics_and_close_for_an_exponential() {
        let g = lag_grid(0.01, 10.0, 10);
        // C = 1 − s + s² − s³/4: 2∫₀^τ (τ − s) C ds = τ² − τ³/3 + τ⁴/6 − τ⁵/40.
        let c: Vec<f64> = g
            .iter()
            .map(|s| 1.0 - s + s * s - s * s * s / 4.0)
            .collect();
        let m = msd_from_vacf(&g, &c, 3);
        for (t, v) in g.iter().zip(&m) {
            let exact = t * t - t.powi(3) / 3.0 + t.powi(4) / 6.0 - t.powi(5) / 40.0;
            assert!(
                (v - exact).abs() <= 1e-10 * (1.0 + exact.abs()),
                "{t} {v} {exact}"
            );
        }
        // C = e^{−s}: 2(τ − 1 + e^{−τ}) up to ten decay times. The error comes from the
        // late lags, where the log grid is coarse against the decay: ∝ h⁴ for cubics.
        for (per_decade, order, tol) in [(10, 2, 3e-3), (10, 3, 6e-4), (20, 2, 4e-4), (20, 3, 5e-5)]
        {
            let g = lag_grid(0.01, 10.0, per_decade);
            let c: Vec<f64> = g.iter().map(|s| (-s).exp()).collect();
            let m = msd_from_vacf(&g, &c, order);
            let worst = g
                .iter()
                .zip(&m)
                .skip(1)
                .map(|(t, v)| (v / (2.0 * (t - 1.0 + (-t).exp())) - 1.0).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < tol,
                "{per_decade} per decade, order {order}: {worst}"
            );
        }
    }

    #[test]
    fn lag_grid_is_log_spaced_and_ends_at_lag_max() {
        let g = lag_grid(0.01, 1.0, 10);
        assert_eq!(g.len(), 22);
        assert_eq!(g[0], 0.0);
        assert!((g[1] - 0.01).abs() < 1e-15);
        assert!((g[11] - 0.1).abs() < 1e-12);
        assert!((g[21] - 1.0).abs() < 1e-12);
        let g = lag_grid(0.01, 0.5, 10);
        assert_eq!(*g.last().unwrap(), 0.5);
    }

    #[test]
    fn a_disk_crossing_the_box_k_times_keeps_its_ballistic_msd() {
        // One disk at v = (3, −2) in a 1 × 1 box, events every 0.1 (each a wrap along x
        // or z or both): over a lag τ it moves v τ, so MSD = 13 τ² and C = 13 at every
        // lag, however many images it crossed (up to 30 along x here).
        let l = [1.0, 1.0];
        for wrapped in [false, true] {
            let mut m = Msd::new(0.1, 10.0, 5, 10.0, 0.0, l, [true, true], vec![1], wrapped);
            let mut p = vec![disk([0.5, 0.5], [3.0, -2.0])];
            let mut t = 0.0;
            for step in 0..2000 {
                let next = 0.1 * f64::from(step + 1);
                while m.next_due() <= next {
                    let due = m.next_due();
                    m.sample(&p, &Ballistic, due);
                }
                event(&mut m, &mut p, next, l);
                t = next;
            }
            assert!(t > 100.0);
            assert!(m.origins() >= 10);
            let rows = m.table(&["d".into()], &[f64::NAN]);
            for r in &rows {
                if wrapped {
                    continue;
                }
                assert!(
                    (r.msd - 13.0 * r.t * r.t).abs() <= 1e-9 * (1.0 + r.msd),
                    "{r:?}"
                );
                assert!((r.vacf - 13.0).abs() < 1e-12);
                assert!((r.msd_from_vacf - 13.0 * r.t * r.t).abs() <= 1e-9 * (1.0 + r.msd));
            }
            if wrapped {
                // The broken estimator: displacements never exceed the box diagonal.
                let last = rows.last().unwrap();
                assert!(last.msd <= 2.0 + 1e-9, "{last:?}");
                assert!(last.msd_from_vacf > 1000.0);
            }
        }
    }
}

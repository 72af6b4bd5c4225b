//! Observers: time-averaged slice profiles per species with block-averaged errors,
//! and an event log for tests.

pub mod flow;
pub mod msd;
pub mod pressure;
pub mod rdf;
pub mod schedule;
pub mod series;
pub mod stats;
pub mod velocities;
mod xyz;

pub use pressure::{Pressure, PressureSummary, WallPressure};
pub use xyz::XyzFrames;

use crate::core::engine::{Observer, Physical};
use crate::core::seams::{Baths, Boundary, Flight, PairRule, position_at, velocity_at};
use crate::core::system::{Particle, System, wrap};
use crate::observe::stats::{BlockAccumulator, mean_se};
use serde::Serialize;

/// Density and temperature profiles along `z` (the vertical: the box's last axis).
///
/// At each sampling time every particle is placed at its virtual position and binned:
/// `ρ_k(Z) = n_k(Z)/N_k` (the fraction of species `k` in slice `Z`, so `Σ_Z ρ_k = 1`) and
/// `τ_k(Z) = m_k⟨v²⟩/d` over the particles of species `k` in the slice (PHYSICS.md §4.1;
/// the temperature of §0 in `d` dimensions: `m⟨v²⟩/2` for disks, `m⟨v²⟩/3` for
/// spheres). Samples are grouped into 16–32 equal blocks; the standard errors are those
/// of the block means.
#[derive(Clone, Debug)]
pub struct Profiles {
    slices: usize,
    ly: f64,
    mass: Vec<f64>,
    counts: Vec<usize>,
    next: f64,
    interval: f64,
    acc: BlockAccumulator,
    buf: Vec<f64>,
    lx: f64,
    grid: usize,
    cells: Vec<f64>,
    cluster: crate::observe::stats::BlockAccumulator,
    /// Rough disks: `I ω²` of each disk at the sample being taken, and the sums by
    /// species and slice.
    rot: Vec<f64>,
    rot_acc: Option<BlockAccumulator>,
    rot_buf: Vec<f64>,
    /// The clustering index of the latest sample (NaN before the first).
    last_cluster: f64,
    /// A sheared box: its rate `γ̇` and the sums of the lab-frame `v_x` by species and
    /// slice (the mean flow `u_x(z)`; the samples carry peculiar velocities).
    flow: Option<(f64, BlockAccumulator, Vec<f64>)>,
    /// The box's horizontal cross-section (`l_x` for disks, `l_x l_y` for spheres): a
    /// slice's volume is it times the slice width.
    section: f64,
}

/// One row of a profile table.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct ProfileRow {
    /// Slice centre in the paper's units `Z = z/z_unit`.
    pub z_paper: f64,
    /// Species name.
    pub species: String,
    /// `n_k(Z)/N_k`, fraction of the species in the slice.
    pub density: f64,
    /// Standard error of `density`.
    pub density_se: f64,
    /// `density × slices` (1 for a flat profile).
    pub density_rel: f64,
    /// `m⟨v²⟩/2` in the slice.
    pub temperature: f64,
    /// Standard error of `temperature`.
    pub temperature_se: f64,
    /// Mean number of particles of the species in the slice per sample.
    pub mean_count: f64,
    /// `n_k T_k`: the species' kinetic pressure in the slice, `Σ ½ m v² / (l_x dz)`
    /// (2D; summed over species, the kinetic part of the isotropic pressure).
    #[serde(default = "nan")]
    pub n_t: f64,
    /// Standard error of `n_t`.
    #[serde(default = "nan")]
    pub n_t_se: f64,
    /// `P_zz` of the whole mixture at the plane through the slice centre (method of
    /// planes, [`pressure::Pressure`]), the same in every species' row; NaN where the
    /// run did not measure it.
    #[serde(default = "nan")]
    pub p_zz: f64,
    /// Standard error of `p_zz`.
    #[serde(default = "nan")]
    pub p_zz_se: f64,
    /// A sheared box: `P_xz` of the whole mixture at the plane through the slice centre
    /// (method of planes, in the peculiar velocity), the same in every species' row.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_xz: Option<f64>,
    /// Standard error of `p_xz`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_xz_se: Option<f64>,
    /// A sheared box: the species' mean flow `⟨v_x⟩` in the slice (lab frame; the
    /// imposed profile is `γ̇ z`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_x: Option<f64>,
    /// Standard error of `u_x`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_x_se: Option<f64>,
    /// Rough disks: rotational temperature `I⟨ω²⟩` in the slice (absent for smooth ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rot_temperature: Option<f64>,
    /// Standard error of `rot_temperature`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rot_temperature_se: Option<f64>,
}

fn nan() -> f64 {
    f64::NAN
}

/// Fills `p_zz` of the profile rows (species-major, slices in `z` order, as
/// [`Profiles::table`] makes them) from a pressure observer with as many planes.
pub fn attach_pzz(rows: &mut [ProfileRow], pressure: &Pressure) {
    let planes = pressure.pzz_profile();
    if planes.is_empty() {
        return;
    }
    let xz = pressure.pxz_profile();
    for (i, r) in rows.iter_mut().enumerate() {
        let (p, _) = planes[i % planes.len()];
        r.p_zz = p.mean;
        r.p_zz_se = p.se;
        if !xz.is_empty() {
            let (p, _) = xz[i % xz.len()];
            r.p_xz = Some(p.mean);
            r.p_xz_se = Some(p.se);
        }
    }
}

impl Profiles {
    /// Profiles with `slices` slices over a box of height `ly`, sampled every `interval`
    /// from time `start` on; `counts[k]` particles of mass `mass[k]` per species.
    pub fn new(
        slices: usize,
        ly: f64,
        mass: Vec<f64>,
        counts: Vec<usize>,
        start: f64,
        interval: f64,
    ) -> Self {
        let dim = mass.len() * slices * 2;
        Profiles {
            lx: ly,
            grid: 16,
            cells: vec![0.0; 16 * 16],
            cluster: BlockAccumulator::new(1, 16),
            slices,
            ly,
            mass,
            counts,
            next: start,
            interval,
            acc: BlockAccumulator::new(dim, 16),
            buf: vec![0.0; dim],
            rot: Vec::new(),
            rot_acc: None,
            rot_buf: Vec::new(),
            last_cluster: f64::NAN,
            flow: None,
            section: ly,
        }
    }

    /// A sheared box at rate `γ̇`: also the mean flow `u_x` by species and slice (the
    /// samples it is given carry peculiar velocities, [`System::peculiar_at`]).
    pub fn with_shear(mut self, rate: f64) -> Self {
        let dim = self.mass.len() * self.slices;
        self.flow = Some((rate, BlockAccumulator::new(dim, 16), vec![0.0; dim]));
        self
    }

    /// The clustering index of the latest sample alone (see [`Profiles::clustering`]);
    /// NaN before the first sample.
    pub fn last_clustering(&self) -> f64 {
        self.last_cluster
    }

    /// Also profiles the rotational temperature `I⟨ω²⟩` (disks; `I⟨|ω|²⟩/3` for
    /// spheres) by species and slice (rough particles; the engine hands the spins to the
    /// observer before each sample).
    pub fn with_rotation(mut self) -> Self {
        let dim = self.mass.len() * self.slices;
        self.rot_acc = Some(BlockAccumulator::new(dim, 16));
        self.rot_buf = vec![0.0; dim];
        self
    }

    /// Time-averaged rotational temperature `I⟨ω²⟩` of each species with its block SE
    /// (`None` without [`Profiles::with_rotation`]).
    pub fn species_rot_temperature(&self) -> Option<Vec<crate::observe::stats::MeanSe>> {
        let acc = self.rot_acc.as_ref()?;
        let ns = self.mass.len();
        Some(
            (0..ns)
                .map(|k| {
                    let per_block: Vec<f64> = acc
                        .blocks()
                        .iter()
                        .zip(self.acc.blocks())
                        .map(|(r, b)| {
                            let (mut c, mut e) = (0.0, 0.0);
                            for z in 0..self.slices {
                                c += b[(k * self.slices + z) * 2];
                                e += r[k * self.slices + z];
                            }
                            e / c
                        })
                        .collect();
                    mean_se(&per_block)
                })
                .collect(),
        )
    }

    /// Sets the box width and the clustering grid (`grid × grid` cells) used by
    /// [`Profiles::clustering`] (each disk's area counted from its own radius).
    pub fn with_geometry(mut self, lx: f64, grid: usize) -> Self {
        self.lx = lx;
        self.section = lx;
        self.grid = grid.max(1);
        self.cells = vec![0.0; self.grid * self.grid];
        self
    }

    /// Clustering index: the variance of the local area fraction over a `grid × grid`
    /// cell partition (disk areas counted at their centres), divided by the squared mean
    /// area fraction, averaged over samples, with its block SE. A homogeneous gas gives a
    /// small baseline (the r = 1 value); clusters raise it many times.
    pub fn clustering(&self) -> crate::observe::stats::MeanSe {
        let bs = self.cluster.block_size() as f64;
        let v: Vec<f64> = self.cluster.blocks().iter().map(|b| b[0] / bs).collect();
        mean_se(&v)
    }

    /// Number of samples in complete blocks.
    pub fn samples(&self) -> usize {
        self.acc.samples()
    }

    /// The profile table, slices in `z` order within each species.
    #[allow(clippy::needless_range_loop)]
    pub fn table(&self, names: &[String], z_unit: f64) -> Vec<ProfileRow> {
        let ns = self.mass.len();
        let blocks = self.acc.blocks();
        let bs = self.acc.block_size() as f64;
        let width = self.ly / self.slices as f64;
        let mut rows = Vec::new();
        for k in 0..ns {
            for z in 0..self.slices {
                let idx = (k * self.slices + z) * 2;
                let dens: Vec<f64> = blocks
                    .iter()
                    .map(|b| b[idx] / (self.counts[k] as f64 * bs))
                    .collect();
                let temps: Vec<f64> = blocks
                    .iter()
                    .filter(|b| b[idx] > 0.0)
                    .map(|b| b[idx + 1] / b[idx])
                    .collect();
                let (c_tot, e_tot): (f64, f64) = blocks
                    .iter()
                    .fold((0.0, 0.0), |a, b| (a.0 + b[idx], a.1 + b[idx + 1]));
                let d = mean_se(&dens);
                let t = mean_se(&temps);
                let nt: Vec<f64> = blocks
                    .iter()
                    .map(|b| b[idx + 1] / (bs * self.section * width))
                    .collect();
                let nt = mean_se(&nt);
                rows.push(ProfileRow {
                    z_paper: (z as f64 + 0.5) * width / z_unit,
                    species: names[k].clone(),
                    density: d.mean,
                    density_se: d.se,
                    density_rel: d.mean * self.slices as f64,
                    temperature: if c_tot > 0.0 { e_tot / c_tot } else { f64::NAN },
                    temperature_se: t.se,
                    mean_count: c_tot / (blocks.len() as f64 * bs),
                    n_t: nt.mean,
                    n_t_se: nt.se,
                    p_zz: f64::NAN,
                    p_zz_se: f64::NAN,
                    p_xz: None,
                    p_xz_se: None,
                    u_x: None,
                    u_x_se: None,
                    rot_temperature: None,
                    rot_temperature_se: None,
                });
                if let Some((_, acc, _)) = &self.flow {
                    let fb = acc.blocks();
                    let sum: f64 = fb.iter().map(|f| f[k * self.slices + z]).sum();
                    let per: Vec<f64> = fb
                        .iter()
                        .zip(blocks)
                        .filter(|(_, b)| b[idx] > 0.0)
                        .map(|(f, b)| f[k * self.slices + z] / b[idx])
                        .collect();
                    let row = rows.last_mut().expect("pushed above");
                    row.u_x = Some(if c_tot > 0.0 { sum / c_tot } else { f64::NAN });
                    row.u_x_se = Some(mean_se(&per).se);
                }
                if let Some(acc) = &self.rot_acc {
                    let rb = acc.blocks();
                    let e: f64 = rb.iter().map(|r| r[k * self.slices + z]).sum();
                    let per: Vec<f64> = rb
                        .iter()
                        .zip(blocks)
                        .filter(|(_, b)| b[idx] > 0.0)
                        .map(|(r, b)| r[k * self.slices + z] / b[idx])
                        .collect();
                    let row = rows.last_mut().expect("pushed above");
                    row.rot_temperature = Some(if c_tot > 0.0 { e / c_tot } else { f64::NAN });
                    row.rot_temperature_se = Some(mean_se(&per).se);
                }
            }
        }
        rows
    }

    /// Time-averaged temperature `m⟨v²⟩/2` of each species over all samples, with its
    /// block standard error.
    pub fn species_temperature(&self) -> Vec<crate::observe::stats::MeanSe> {
        let ns = self.mass.len();
        (0..ns)
            .map(|k| {
                let per_block: Vec<f64> = self
                    .acc
                    .blocks()
                    .iter()
                    .map(|b| {
                        let (mut c, mut e) = (0.0, 0.0);
                        for z in 0..self.slices {
                            let idx = (k * self.slices + z) * 2;
                            c += b[idx];
                            e += b[idx + 1];
                        }
                        e / c
                    })
                    .collect();
                mean_se(&per_block)
            })
            .collect()
    }
}

impl Profiles {
    /// Spheres: the box's side `ly` across x and the vertical, so that a slice's volume
    /// is `l_x l_y dz` (after [`Profiles::with_geometry`]).
    pub fn with_depth(mut self, ly: f64) -> Self {
        self.section = self.lx * ly;
        self
    }
}

impl Profiles {
    /// Time of the next sample (the observer's [`Observer::next_due`], in any dimension).
    #[inline(always)]
    pub fn next_due(&self) -> f64 {
        self.next
    }

    /// Shifts stored times by `-offset` ([`Observer::rebase`]).
    pub fn rebase(&mut self, offset: f64) {
        self.next -= offset;
    }
}

/// In `D` dimensions: the vertical is the last axis, a particle's temperature is
/// `m v²/D` (PHYSICS.md §0, PHYSICS-3D.md §2), and the clustering index is taken on a
/// grid over x and the vertical (columns through y for spheres), each particle counted
/// by its area or volume.
impl<const D: usize> Observer<D> for Profiles {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        Profiles::next_due(self)
    }

    fn spins(&mut self, _t: f64, omega: &[f64], inertia: &[f64]) {
        if self.rot_acc.is_some() {
            self.rot.clear();
            if D == 2 {
                self.rot
                    .extend(omega.iter().zip(inertia).map(|(w, i)| i * w * w));
            } else {
                // Three components: the temperature per rotational degree of freedom.
                self.rot
                    .extend(omega.chunks_exact(3).zip(inertia).map(|(w, i)| {
                        i * crate::core::kinematics::dot([w[0], w[1], w[2]], [w[0], w[1], w[2]])
                            / 3.0
                    }));
            }
        }
    }

    fn sample<F: Flight<D>>(&mut self, p: &[Particle<D>], flight: &F, t: f64) {
        self.buf.iter_mut().for_each(|x| *x = 0.0);
        self.cells.iter_mut().for_each(|x| *x = 0.0);
        let rot = self.rot_acc.is_some() && self.rot.len() == p.len();
        self.rot_buf.iter_mut().for_each(|x| *x = 0.0);
        let width = self.ly / self.slices as f64;
        let g = self.grid;
        let (gx, gy) = (self.lx / g as f64, self.ly / g as f64);
        for (i, q) in p.iter().enumerate() {
            let pos = position_at(flight, q, t);
            let v = velocity_at(flight, q, t);
            let y = wrap(pos[D - 1], self.ly);
            let z = ((y / width) as usize).min(self.slices - 1);
            let k = q.species as usize;
            if rot {
                self.rot_buf[k * self.slices + z] += self.rot[i];
            }
            if let Some((rate, _, fbuf)) = self.flow.as_mut() {
                fbuf[k * self.slices + z] += v[0] + *rate * pos[D - 1];
            }
            let idx = (k * self.slices + z) * 2;
            self.buf[idx] += 1.0;
            let v2 = crate::core::kinematics::dot(v, v);
            self.buf[idx + 1] += if D == 2 {
                0.5 * q.mass * v2
            } else {
                q.mass * v2 / D as f64
            };
            let x = wrap(pos[0], self.lx);
            let c = ((y / gy) as usize).min(g - 1) * g + ((x / gx) as usize).min(g - 1);
            let a = q.radius;
            self.cells[c] += if D == 3 {
                4.0 / 3.0 * std::f64::consts::PI * a * a * a
            } else {
                std::f64::consts::PI * a * a
            };
        }
        self.acc.push(&self.buf);
        if let Some(acc) = &mut self.rot_acc {
            acc.push(&self.rot_buf);
        }
        if let Some((_, acc, fbuf)) = self.flow.as_mut() {
            acc.push(fbuf);
            fbuf.iter_mut().for_each(|x| *x = 0.0);
        }
        let area = gx * gy;
        let m = self.cells.iter().sum::<f64>() / (area * self.cells.len() as f64);
        let var = self
            .cells
            .iter()
            .map(|c| (c / area - m) * (c / area - m))
            .sum::<f64>()
            / self.cells.len() as f64;
        self.last_cluster = var / (m * m);
        self.cluster.push(&[self.last_cluster]);
        self.next = t + self.interval;
    }

    fn rebase(&mut self, offset: f64) {
        Profiles::rebase(self, offset);
    }
}

impl crate::core::persist::Persist for Profiles {
    fn save(&self, w: &mut crate::core::persist::Writer) {
        w.tag(b"PROF");
        w.u64(self.slices as u64);
        w.f64(self.next);
        w.f64(self.interval);
        self.acc.save(w);
        self.cluster.save(w);
        if let Some(acc) = &self.rot_acc {
            w.tag(b"PROR");
            acc.save(w);
        }
        if let Some((_, acc, _)) = &self.flow {
            w.tag(b"PROU");
            acc.save(w);
        }
    }
    fn load(
        &mut self,
        r: &mut crate::core::persist::Reader,
    ) -> Result<(), crate::core::persist::CheckpointError> {
        r.tag(b"PROF")?;
        let slices = r.u64()? as usize;
        if slices != self.slices {
            return Err(crate::core::persist::CheckpointError::Mismatch(format!(
                "profiles with {slices} slices, the scene has {}",
                self.slices
            )));
        }
        self.next = r.f64()?;
        self.interval = r.f64()?;
        self.acc.load(r)?;
        self.cluster.load(r)?;
        if let Some(acc) = &mut self.rot_acc {
            r.tag(b"PROR")?;
            acc.load(r)?;
        }
        if let Some((_, acc, _)) = &mut self.flow {
            r.tag(b"PROU")?;
            acc.load(r)?;
        }
        Ok(())
    }
}

/// Records every physical event (for the reference tests and debugging), in `D`
/// dimensions (2 unless named).
#[derive(Clone, Debug, Default)]
pub struct EventLog<const D: usize = 2> {
    /// The events in order, times in the frame they happened in.
    pub events: Vec<Physical<D>>,
}

impl<const D: usize> Observer<D> for EventLog<D> {
    fn on_physical(&mut self, e: Physical<D>, _p: &[Particle<D>]) {
        self.events.push(e);
    }
}

/// Runs two observers side by side.
pub struct Both<'a, A, C>(pub &'a mut A, pub &'a mut C);

impl<const D: usize, A: Observer<D>, C: Observer<D>> Observer<D> for Both<'_, A, C> {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        self.0.next_due().min(self.1.next_due())
    }
    fn spins(&mut self, t: f64, omega: &[f64], inertia: &[f64]) {
        if self.0.next_due() <= t {
            self.0.spins(t, omega, inertia);
        }
        if self.1.next_due() <= t {
            self.1.spins(t, omega, inertia);
        }
    }
    fn sample<F: Flight<D>>(&mut self, p: &[Particle<D>], flight: &F, t: f64) {
        if self.0.next_due() <= t {
            self.0.sample(p, flight, t);
        }
        if self.1.next_due() <= t {
            self.1.sample(p, flight, t);
        }
    }
    fn sample_system<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        &mut self,
        sys: &System<P, B, F, W, D>,
        t: f64,
    ) {
        if self.0.next_due() <= t {
            self.0.sample_system(sys, t);
        }
        if self.1.next_due() <= t {
            self.1.sample_system(sys, t);
        }
    }
    #[inline(always)]
    fn stop_requested(&self) -> bool {
        self.0.stop_requested() || self.1.stop_requested()
    }
    #[inline(always)]
    fn before_event<F: Flight<D>>(&mut self, i: usize, q: &Particle<D>, flight: &F, t: f64) {
        self.0.before_event(i, q, flight, t);
        self.1.before_event(i, q, flight, t);
    }
    #[inline(always)]
    fn on_physical(&mut self, e: Physical<D>, p: &[Particle<D>]) {
        self.0.on_physical(e, p);
        self.1.on_physical(e, p);
    }
    fn rebase(&mut self, offset: f64) {
        self.0.rebase(offset);
        self.1.rebase(offset);
    }
}

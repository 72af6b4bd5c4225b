//! What accuracy costs in time: how the error and the standard error of the
//! observables a physicist asks for shrink with run length, in collisions and in CPU
//! seconds, and what that costs on this machine; and the systematic knobs (TC model,
//! slices, sampling interval, state checker).
//!
//! The production run is cut into `B` equal micro-blocks of collisions. Each micro-block
//! records the collisional virial, the collision count, the elapsed simulated and CPU
//! time, the time-averaged kinetic energy per species and the density profile of the
//! largest species. A run of length `k` micro-blocks is then the first `k` of them: its
//! estimate is their mean, its standard error the plateau of a Flyvbjerg–Petersen
//! blocking analysis over them (at least 8 blocks), and its error the distance from the
//! reference (theory where it applies, the golden profile otherwise).

use crate::core::engine::{Control, Engine, NoObserver, Observer, Stop, StopReason};
use crate::core::seams::{Flight, position_at, velocity_at};
use crate::core::system::{Particle, wrap};
use crate::effects::{Baths, Boundary, PairRule};
use crate::io::scene::{Checker, Scene};
use crate::observe::stats::{blocked_se, blocking, mean_se};
use crate::run::{Effects, WithEffects, build_system_with, dispatch};
use crate::studies::golden::GoldenFile;
use crate::theory;
use serde::Serialize;
use std::time::Instant;

mod knobs;

pub use knobs::{
    Blocking, CheckerRow, SamplingRow, SliceRow, TcHaffRow, TcRow, blocking_study, checker_study,
    sampling_study, slice_study, tc_haff, tc_study,
};

/// One run length of one observable.
#[derive(Clone, Debug, Serialize)]
pub struct Point {
    /// Production collisions.
    pub collisions: u64,
    /// CPU seconds of those collisions (one thread).
    pub cpu_seconds: f64,
    /// Estimate.
    pub estimate: f64,
    /// Standard error (blocking plateau).
    pub se: f64,
    /// `se / |reference or estimate|`.
    pub rel_se: f64,
    /// `|estimate − reference| / |reference|`, if there is a reference.
    pub rel_error: Option<f64>,
}

/// An observable against run length.
#[derive(Clone, Debug, Serialize)]
pub struct Series {
    /// Name.
    pub name: String,
    /// Reference value, if any.
    pub reference: Option<f64>,
    /// Where the reference comes from, and its own uncertainty.
    pub reference_source: String,
    /// The relative uncertainty of the reference itself (a floor for the error).
    pub reference_rel_uncertainty: f64,
    /// Run lengths 8, 16, 32, … micro-blocks.
    pub points: Vec<Point>,
}

/// Cost to reach a relative standard error.
#[derive(Clone, Debug, Serialize)]
pub struct Cost {
    /// Observable.
    pub observable: String,
    /// Target relative SE.
    pub target: f64,
    /// Production collisions needed (`∝ 1/target²`, from the longest run).
    pub collisions: f64,
    /// Collisions per particle.
    pub collisions_per_particle: f64,
    /// CPU seconds on this machine.
    pub cpu_seconds: f64,
}

/// The statistical side of a study.
#[derive(Clone, Debug, Serialize)]
pub struct Study {
    /// Scene name.
    pub scene: String,
    /// Seed.
    pub seed: u64,
    /// Particles.
    pub n: usize,
    /// Production collisions in all.
    pub collisions: u64,
    /// Micro-blocks.
    pub micro_blocks: usize,
    /// Collisions per CPU second of the study run.
    pub collisions_per_second: f64,
    /// The observables.
    pub series: Vec<Series>,
    /// Cost table.
    pub costs: Vec<Cost>,
    /// Production collisions of the golden run used as reference, if any.
    pub golden_collisions: Option<u64>,
}

/// The scene's engine after its warm-up, and the initial kinetic energy.
#[allow(clippy::type_complexity)]
fn warmed_up<P: PairRule, B: Baths, F: Flight, W: Boundary>(
    scene: &Scene,
    fx: Effects<P, B, F, W>,
) -> Result<(Engine<P, B, F, W>, f64), String> {
    let sys = build_system_with(scene, fx).map_err(|e| e.to_string())?;
    let e0 = sys.kinetic_energy();
    let mut e = Engine::new(sys, Checker::Off);
    let r = e
        .run(
            Stop {
                collisions: scene.warmup_collisions,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .map_err(|x| x.to_string())?;
    if r != StopReason::Collisions {
        return Err(format!("warm-up ended early: {r:?}"));
    }
    Ok((e, e0))
}

/// Per-micro-block sums of an accuracy run.
///
/// Not an engine observer: the study stops the engine at each sampling instant
/// ([`run_sampled`]) and samples the state there. A time stop leaves the trajectory as
/// it is (flights are virtual), so the samples are those an observer inside the loop
/// would take, and every effect combination keeps one engine loop fewer to compile.
#[derive(Clone, Debug)]
struct BlockObs {
    /// The next sampling instant (absolute time).
    next: f64,
    interval: f64,
    ly: f64,
    slices: usize,
    mass: Vec<f64>,
    largest: u32,
    ke: Vec<f64>,
    count: Vec<f64>,
    dens: Vec<f64>,
    samples: u64,
    /// Profiles taken at the same instants (the slice study; empty otherwise).
    profiles: Vec<crate::observe::Profiles>,
}

impl BlockObs {
    /// Sums over `slices` slices, the first sample at absolute time `t0`.
    #[inline(never)]
    fn new(scene: &Scene, t0: f64, slices: usize, profiles: Vec<crate::observe::Profiles>) -> Self {
        let ns = scene.species.len();
        BlockObs {
            next: t0,
            interval: scene.sample_interval,
            ly: scene.box_l[1],
            slices,
            mass: scene.species.iter().map(|s| s.mass).collect(),
            largest: scene.largest_species() as u32,
            ke: vec![0.0; ns],
            count: vec![0.0; ns],
            dens: vec![0.0; slices],
            samples: 0,
            profiles,
        }
    }

    fn reset(&mut self) {
        self.ke.iter_mut().for_each(|x| *x = 0.0);
        self.count.iter_mut().for_each(|x| *x = 0.0);
        self.dens.iter_mut().for_each(|x| *x = 0.0);
        self.samples = 0;
    }

    /// Samples the disks at time `t` of the engine's (rebased) frame.
    fn sample<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        let w = self.ly / self.slices as f64;
        for q in p {
            let k = q.species as usize;
            let v = velocity_at(flight, q, t);
            self.ke[k] += 0.5 * self.mass[k] * (v[0] * v[0] + v[1] * v[1]);
            self.count[k] += 1.0;
            if q.species == self.largest {
                let y = wrap(position_at(flight, q, t)[1], self.ly);
                let z = ((y / w) as usize).min(self.slices - 1);
                self.dens[z] += 1.0;
            }
        }
        self.samples += 1;
        for pr in &mut self.profiles {
            pr.sample(p, flight, t);
        }
    }
}

/// Runs `e` until its collision count reaches `collisions`, stopping at each of `obs`'s
/// instants to sample the state there.
fn run_sampled<P: PairRule, B: Baths, F: Flight, W: Boundary>(
    e: &mut Engine<P, B, F, W>,
    collisions: u64,
    obs: &mut BlockObs,
) -> Result<StopReason, String> {
    loop {
        let stop = Stop {
            collisions,
            time: Some(obs.next),
        };
        let r = e
            .run(stop, &mut NoObserver, &mut Control::none())
            .map_err(|x| x.to_string())?;
        if r != StopReason::Time {
            return Ok(r);
        }
        let t = obs.next - e.sys.time_offset;
        obs.sample(&e.sys.p, &e.sys.flight, t);
        obs.next += obs.interval;
    }
}

/// Raw micro-block records.
#[derive(Clone, Debug, Default)]
struct Blocks {
    z_excess: Vec<f64>,
    omega: Vec<f64>,
    ratio: Vec<f64>,
    profile: Vec<Vec<f64>>,
    cpu: Vec<f64>,
    collisions: Vec<u64>,
    temperature: Vec<f64>,
}

impl Blocks {
    /// Books one micro-block: `dt` its simulated time, `dv` its collisional virial.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn push_block(
        &mut self,
        scene: &Scene,
        obs: &BlockObs,
        e0: f64,
        n: usize,
        dt: f64,
        dv: f64,
        per_block: u64,
        cpu: f64,
    ) {
        let elastic_closed = scene.restitution >= 1.0 && scene.lines.is_empty();
        // T: exact for a closed elastic gas (E/(N−1), zero momentum), else the
        // time average of the kinetic energy per particle over the block's samples.
        let t = if elastic_closed {
            e0 / (n as f64 - 1.0)
        } else {
            obs.ke.iter().sum::<f64>() / obs.count.iter().sum::<f64>().max(1.0)
        };
        self.z_excess.push(dv / (2.0 * n as f64 * t * dt));
        self.omega.push(2.0 * per_block as f64 / (n as f64 * dt));
        if scene.species.len() == 2 {
            let ts = obs.ke[0] / obs.count[0];
            let tl = obs.ke[1] / obs.count[1];
            self.ratio.push(tl / ts);
        }
        let nl = scene.species[obs.largest as usize].count as f64;
        self.profile.push(
            obs.dens
                .iter()
                .map(|c| c / (nl * obs.samples.max(1) as f64))
                .collect(),
        );
        self.cpu.push(cpu);
        self.collisions.push(per_block);
        self.temperature.push(t);
    }
}

struct Measure {
    micro: usize,
    per_block: u64,
}

impl WithEffects for Measure {
    type Output = Result<(Blocks, u64), String>;
    fn with<P: PairRule, B: Baths, F: Flight, W: Boundary>(
        self,
        scene: &Scene,
        fx: Effects<P, B, F, W>,
    ) -> Self::Output {
        let (mut e, e0) = warmed_up(scene, fx)?;
        let n = e.sys.n();
        let mut obs = BlockObs::new(scene, e.time(), scene.slices, vec![]);
        let mut out = Blocks::default();
        for _ in 0..self.micro {
            obs.reset();
            let (v0, t0, c0) = (e.sys.tally.virial.value(), e.time(), e.sys.tally.collisions);
            let cpu0 = crate::core::cpu::thread_seconds();
            let r = run_sampled(&mut e, c0 + self.per_block, &mut obs)?;
            let cpu = crate::core::cpu::thread_seconds() - cpu0;
            if r != StopReason::Collisions {
                return Err(format!("run ended early: {r:?}"));
            }
            let dv = e.sys.tally.virial.value() - v0;
            out.push_block(scene, &obs, e0, n, e.time() - t0, dv, self.per_block, cpu);
        }
        Ok((out, n as u64))
    }
}

/// Averages a periodic profile over the half-box shift (an exact symmetry of the
/// T2/T1 = 1 paper cases; see [`crate::studies::golden::comparable`]).
fn half_shift_mean(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    (0..n).map(|z| 0.5 * (v[z] + v[(z + n / 2) % n])).collect()
}

/// Runs the statistical study of a scene: `collisions` production collisions cut into
/// `micro` micro-blocks (a power of two ≥ 16 is best), after the scene's warm-up.
/// `golden`, if given, is the reference for the profile and for `T_L/T_S`.
///
/// # Errors
/// A message if the scene cannot be run to the end.
pub fn study(
    scene: &Scene,
    collisions: u64,
    micro: usize,
    golden: Option<&GoldenFile>,
) -> Result<Study, String> {
    let micro = micro.max(16);
    let per_block = (collisions / micro as u64).max(1);
    let (b, n) = dispatch(scene, Measure { micro, per_block })?;
    let nu = scene.area_fraction();
    let mono = scene.species.len() == 1;
    let elastic_closed = scene.restitution >= 1.0 && scene.lines.is_empty();
    let t = mean_se(&b.temperature).mean;
    let mut series = Vec::new();
    // Pressure and collision rate: theory for a closed elastic gas.
    let (z_ref, om_ref, src, unc) = if elastic_closed && mono {
        let s = 2.0 * scene.species[0].radius;
        let m = scene.species[0].mass;
        let zh = theory::henderson_z(nu);
        let acc = (zh - theory::virial_z(nu)).abs().max(1e-4) / (zh - 1.0);
        (
            Some(zh - 1.0),
            Some(theory::enskog_omega_mono(nu, s, t, m)),
            "Henderson (1975) / Enskog with Henderson g(σ)".to_string(),
            acc,
        )
    } else if elastic_closed && scene.species.len() == 2 {
        let sp = theory::paper_mixture(t);
        let ntot = sp[0].n + sp[1].n;
        let z = theory::pressure(&sp, 1.0) / ntot / t;
        let om = (0..2)
            .map(|i| {
                (0..2)
                    .map(|j| sp[i].n * theory::enskog_omega(&sp, i, j))
                    .sum::<f64>()
            })
            .sum::<f64>()
            / ntot;
        (
            Some(z - 1.0),
            Some(om),
            "Jenkins–Mancini χ_ij (about 1 %)".to_string(),
            0.01,
        )
    } else {
        (
            None,
            None,
            "none (driven or inelastic: SE only)".to_string(),
            0.0,
        )
    };
    series.push(make_series(
        "Z − 1 (collisional pressure)",
        &b.z_excess,
        &b,
        z_ref,
        &src,
        unc,
    ));
    series.push(make_series(
        "collision rate per particle ω",
        &b.omega,
        &b,
        om_ref,
        &src,
        unc,
    ));
    if !b.ratio.is_empty() {
        let (r_ref, r_src, r_unc) = if elastic_closed {
            let sp = theory::paper_mixture(t);
            let tz = theory::zero_momentum_temperatures(&sp);
            (
                Some(tz[1] / tz[0]),
                "equipartition with zero total momentum (exact)".to_string(),
                0.0,
            )
        } else if let Some(g) = golden {
            let ts = g.temperature_by_species.get(&scene.species[0].name);
            let tl = g.temperature_by_species.get(&scene.species[1].name);
            match (ts, tl) {
                (Some(a), Some(b)) => (
                    Some(b.mean / a.mean),
                    format!("golden run ({} collisions)", g.provenance.collisions),
                    (b.se / b.mean).hypot(a.se / a.mean),
                ),
                _ => (None, "none".into(), 0.0),
            }
        } else {
            (None, "none".into(), 0.0)
        };
        series.push(make_series("T_L/T_S", &b.ratio, &b, r_ref, &r_src, r_unc));
    }
    // The profile of the largest species: RMS over slices, relative to the mean density.
    let sym = crate::studies::golden::has_half_box_symmetry(&scene.name);
    let prof: Vec<Vec<f64>> = b
        .profile
        .iter()
        .map(|p| if sym { half_shift_mean(p) } else { p.clone() })
        .collect();
    let largest = scene.species[scene.largest_species()].name.clone();
    let flat = elastic_closed.then(|| (vec![1.0 / scene.slices as f64; scene.slices], 0.0));
    let reference: Option<(Vec<f64>, f64)> = golden.and_then(|g| {
        let rows = crate::studies::golden::comparable(&g.case, &g.profiles);
        let v: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.species == largest)
            .map(|r| (r.density, r.density_se))
            .collect();
        (v.len() == scene.slices).then(|| {
            let mean = v.iter().map(|x| x.0).sum::<f64>() / v.len() as f64;
            let rms_se = (v.iter().map(|x| x.1 * x.1).sum::<f64>() / v.len() as f64).sqrt();
            (v.iter().map(|x| x.0).collect(), rms_se / mean)
        })
    });
    let (reference, src) = match (reference, flat) {
        (Some(r), _) => (
            Some(r),
            "golden profile (same case, 3e8 collisions; symmetrised where the case is)",
        ),
        (None, Some(f)) => (Some(f), "flat (a closed elastic gas is homogeneous; exact)"),
        (None, None) => (None, "none"),
    };
    series.push(profile_series(
        &format!("ρ_{largest}(Z) profile, RMS over slices"),
        &prof,
        &b,
        reference.as_ref(),
        src,
    ));
    let cps = b.collisions.iter().sum::<u64>() as f64 / b.cpu.iter().sum::<f64>();
    let mut costs = Vec::new();
    for s in &series {
        let Some(last) = s.points.last() else {
            continue;
        };
        for target in [0.01, 0.003, 0.001] {
            let f = (last.rel_se / target).powi(2);
            costs.push(Cost {
                observable: s.name.clone(),
                target,
                collisions: last.collisions as f64 * f,
                collisions_per_particle: last.collisions as f64 * f / n as f64,
                cpu_seconds: last.cpu_seconds * f,
            });
        }
    }
    Ok(Study {
        scene: scene.name.clone(),
        seed: scene.seed,
        n: n as usize,
        collisions: b.collisions.iter().sum(),
        micro_blocks: micro,
        collisions_per_second: cps,
        series,
        costs,
        golden_collisions: golden.map(|g| g.provenance.collisions - g.provenance.warmup_collisions),
    })
}

fn lengths(total: usize) -> Vec<usize> {
    let mut k = 8;
    let mut v = Vec::new();
    while k < total {
        v.push(k);
        k *= 2;
    }
    v.push(total);
    v
}

fn make_series(
    name: &str,
    x: &[f64],
    b: &Blocks,
    reference: Option<f64>,
    src: &str,
    unc: f64,
) -> Series {
    let points = lengths(x.len())
        .into_iter()
        .map(|k| {
            let est = x[..k].iter().sum::<f64>() / k as f64;
            let se = blocked_se(&x[..k], 8);
            let scale = reference.unwrap_or(est).abs();
            Point {
                collisions: b.collisions[..k].iter().sum(),
                cpu_seconds: b.cpu[..k].iter().sum(),
                estimate: est,
                se,
                rel_se: se / scale,
                rel_error: reference.map(|r| (est - r).abs() / r.abs()),
            }
        })
        .collect();
    Series {
        name: name.into(),
        reference,
        reference_source: src.into(),
        reference_rel_uncertainty: unc,
        points,
    }
}

fn profile_series(
    name: &str,
    prof: &[Vec<f64>],
    b: &Blocks,
    reference: Option<&(Vec<f64>, f64)>,
    src: &str,
) -> Series {
    let slices = prof[0].len();
    let points = lengths(prof.len())
        .into_iter()
        .map(|k| {
            let mean: Vec<f64> = (0..slices)
                .map(|z| prof[..k].iter().map(|p| p[z]).sum::<f64>() / k as f64)
                .collect();
            let ms = (0..slices)
                .map(|z| {
                    let col: Vec<f64> = prof[..k].iter().map(|p| p[z]).collect();
                    blocked_se(&col, 8).powi(2)
                })
                .sum::<f64>()
                / slices as f64;
            let avg = 1.0 / slices as f64;
            let rel_error = reference.map(|(r, _)| {
                ((0..slices).map(|z| (mean[z] - r[z]).powi(2)).sum::<f64>() / slices as f64).sqrt()
                    / avg
            });
            Point {
                collisions: b.collisions[..k].iter().sum(),
                cpu_seconds: b.cpu[..k].iter().sum(),
                estimate: (mean.iter().map(|m| (m - avg).powi(2)).sum::<f64>() / slices as f64)
                    .sqrt()
                    / avg,
                se: ms.sqrt() / avg,
                rel_se: ms.sqrt() / avg,
                rel_error,
            }
        })
        .collect();
    Series {
        name: name.into(),
        reference: None,
        reference_source: src.into(),
        reference_rel_uncertainty: reference.map_or(0.0, |r| r.1),
        points,
    }
}

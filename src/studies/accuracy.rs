//! What accuracy costs in time (issue 6): how the error and the standard error of the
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
use crate::core::system::{Particle, wrap};
use crate::effects::{Baths, PairRule};
use crate::io::scene::{Checker, Scene};
use crate::observe::stats::{blocked_se, blocking, mean_se};
use crate::run::{WithEffects, build_system, dispatch};
use crate::studies::golden::GoldenFile;
use crate::studies::theory;
use serde::Serialize;
use std::time::Instant;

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
fn warmed_up<P: PairRule, B: Baths>(
    scene: &Scene,
    rule: P,
    baths: B,
) -> Result<(Engine<P, B>, f64), String> {
    let sys = build_system(scene, rule, baths).map_err(|e| e.to_string())?;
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
#[derive(Clone, Debug)]
struct BlockObs {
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
}

impl BlockObs {
    fn reset(&mut self) {
        self.ke.iter_mut().for_each(|x| *x = 0.0);
        self.count.iter_mut().for_each(|x| *x = 0.0);
        self.dens.iter_mut().for_each(|x| *x = 0.0);
        self.samples = 0;
    }
}

impl Observer for BlockObs {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        self.next
    }
    fn sample(&mut self, p: &[Particle], t: f64) {
        let w = self.ly / self.slices as f64;
        for q in p {
            let k = q.species as usize;
            self.ke[k] += 0.5 * self.mass[k] * (q.v[0] * q.v[0] + q.v[1] * q.v[1]);
            self.count[k] += 1.0;
            if q.species == self.largest {
                let y = wrap(q.x[1] + q.v[1] * (t - q.t), self.ly);
                let z = ((y / w) as usize).min(self.slices - 1);
                self.dens[z] += 1.0;
            }
        }
        self.samples += 1;
        self.next = t + self.interval;
    }
    fn rebase(&mut self, offset: f64) {
        self.next -= offset;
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

struct Measure {
    micro: usize,
    per_block: u64,
}

impl WithEffects for Measure {
    type Output = Result<(Blocks, u64), String>;
    fn with<P: PairRule, B: Baths>(self, scene: &Scene, rule: P, baths: B) -> Self::Output {
        let (mut e, e0) = warmed_up(scene, rule, baths)?;
        let n = e.sys.n();
        let stop = |c| Stop {
            collisions: c,
            time: None,
        };
        let ns = scene.species.len();
        let largest = scene.largest_species() as u32;
        let mut obs = BlockObs {
            next: e.now,
            interval: scene.sample_interval,
            ly: scene.box_l[1],
            slices: scene.slices,
            mass: scene.species.iter().map(|s| s.mass).collect(),
            largest,
            ke: vec![0.0; ns],
            count: vec![0.0; ns],
            dens: vec![0.0; scene.slices],
            samples: 0,
        };
        let elastic_closed = scene.restitution >= 1.0 && scene.lines.is_empty();
        let mut out = Blocks::default();
        for _ in 0..self.micro {
            obs.reset();
            let (v0, t0, c0) = (e.sys.tally.virial.value(), e.time(), e.sys.tally.collisions);
            let start = Instant::now();
            let r = e
                .run(stop(c0 + self.per_block), &mut obs, &mut Control::none())
                .map_err(|x| x.to_string())?;
            let cpu = start.elapsed().as_secs_f64();
            if r != StopReason::Collisions {
                return Err(format!("run ended early: {r:?}"));
            }
            let dt = e.time() - t0;
            // T: exact for a closed elastic gas (E/(N−1), zero momentum), else the
            // time average of the kinetic energy per particle over the block's samples.
            let t = if elastic_closed {
                e0 / (n as f64 - 1.0)
            } else {
                obs.ke.iter().sum::<f64>() / obs.count.iter().sum::<f64>().max(1.0)
            };
            out.z_excess
                .push((e.sys.tally.virial.value() - v0) / (2.0 * n as f64 * t * dt));
            out.omega
                .push(2.0 * self.per_block as f64 / (n as f64 * dt));
            if ns == 2 {
                let ts = obs.ke[0] / obs.count[0];
                let tl = obs.ke[1] / obs.count[1];
                out.ratio.push(tl / ts);
            }
            let nl = scene.species[largest as usize].count as f64;
            out.profile.push(
                obs.dens
                    .iter()
                    .map(|c| c / (nl * obs.samples.max(1) as f64))
                    .collect(),
            );
            out.cpu.push(cpu);
            out.collisions.push(self.per_block);
            out.temperature.push(t);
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

/// A blocking analysis of one time series (for the sampling-interval question).
#[derive(Clone, Debug, Serialize)]
pub struct Blocking {
    /// What was sampled.
    pub observable: String,
    /// Sampling interval.
    pub interval: f64,
    /// SE at block sizes 1, 2, 4, … samples.
    pub levels: Vec<crate::observe::stats::BlockLevel>,
    /// Integrated correlation time `τ = Δt · (SE²_plateau / SE²_naive) / 2` (a lower
    /// bound when there is no plateau).
    pub correlation_time: f64,
    /// Whether the SE levelled off: the last two levels agree within twice the
    /// statistical uncertainty of an SE estimate from that many blocks.
    pub plateau: bool,
}

/// Blocking analysis of the temperature of the small disks sampled every `dt`.
pub fn blocking_study(scene: &Scene, samples: usize, dt: f64) -> Result<Blocking, String> {
    struct Go {
        samples: usize,
        dt: f64,
    }
    impl WithEffects for Go {
        type Output = Result<Vec<f64>, String>;
        fn with<P: PairRule, B: Baths>(self, scene: &Scene, rule: P, baths: B) -> Self::Output {
            let (mut e, _) = warmed_up(scene, rule, baths)?;
            let mut out = Vec::with_capacity(self.samples);
            for _ in 0..self.samples {
                let t = e.time() + self.dt;
                e.run(
                    Stop {
                        collisions: u64::MAX,
                        time: Some(t),
                    },
                    &mut NoObserver,
                    &mut Control::none(),
                )
                .map_err(|x| x.to_string())?;
                // Velocities are constant between events: the state at `t` is exact.
                let (mut ke, mut c) = (0.0, 0.0);
                for q in &e.sys.p {
                    if q.species == 0 {
                        ke += 0.5 * e.sys.mass[0] * (q.v[0] * q.v[0] + q.v[1] * q.v[1]);
                        c += 1.0;
                    }
                }
                out.push(ke / c);
            }
            Ok(out)
        }
    }
    let x = dispatch(scene, Go { samples, dt })?;
    let levels = blocking(&x, 16);
    let naive = levels.first().map_or(f64::NAN, |l| l.se);
    let top = levels.iter().map(|l| l.se).fold(f64::NAN, f64::max);
    let flat = match levels.as_slice() {
        [.., a, b] => b.se / a.se - 1.0 < 2.0 / (2.0 * (b.blocks as f64 - 1.0)).sqrt(),
        _ => false,
    };
    Ok(Blocking {
        observable: format!(
            "T of species `{}`, sampled every {dt}",
            scene.species[0].name
        ),
        interval: dt,
        levels,
        correlation_time: dt * (top / naive).powi(2) / 2.0,
        plateau: flat,
    })
}

/// The TC model's contact duration on a clustering scene.
#[derive(Clone, Debug, Serialize)]
pub struct TcRow {
    /// `t_c` (0: no TC model).
    pub tc: f64,
    /// How the run ended (`ok`, or the collapse message).
    pub outcome: String,
    /// Collisions done.
    pub collisions: u64,
    /// Fraction of collisions made elastic.
    pub elastic_fraction: f64,
    /// `1 − e^{−2ωt_c}` with the run's mean collision rate ω (homogeneous estimate).
    pub poisson_estimate: f64,
    /// Segregation measure of the profiles.
    pub segregation: f64,
    /// RMS over slices of `ρ_L − ρ_L(golden)`, relative to the mean density (symmetrised
    /// where the case is), if a golden file is given.
    pub profile_rms_vs_golden: Option<f64>,
    /// The same RMS expected from the two runs' standard errors alone.
    pub profile_rms_noise: Option<f64>,
    /// Clustering index.
    pub clustering: f64,
    /// Collisions per CPU second.
    pub collisions_per_second: f64,
    /// Simulated time per CPU second.
    pub sim_time_per_second: f64,
}

/// Runs `scene` with each `t_c` (0 = without the TC model) for `collisions` production
/// collisions after `warmup`.
pub fn tc_study(
    scene: &Scene,
    tcs: &[f64],
    warmup: u64,
    collisions: u64,
    golden: Option<&GoldenFile>,
) -> Vec<TcRow> {
    tcs.iter()
        .map(|&tc| {
            let mut s = scene.clone();
            s.tc = (tc > 0.0).then_some(tc);
            let opts = crate::run::RunOptions {
                seed: None,
                collisions: Some(collisions),
                warmup: Some(warmup),
            };
            let start = Instant::now();
            match crate::run::run_scene(&s, opts, &mut Control::none()) {
                Ok(o) => {
                    let sm = &o.summary;
                    let omega = 2.0 * sm.collisions as f64 / (sm.n as f64 * sm.sim_time);
                    let (rms, noise) = match golden {
                        Some(g) => {
                            let a = crate::studies::golden::comparable(&g.case, &g.profiles);
                            let b = crate::studies::golden::comparable(&g.case, &o.profiles);
                            let largest = s.species[s.largest_species()].name.clone();
                            let pairs: Vec<(f64, f64)> = a
                                .iter()
                                .zip(&b)
                                .filter(|(x, _)| x.species == largest)
                                .map(|(x, y)| {
                                    (y.density - x.density, x.density_se.hypot(y.density_se))
                                })
                                .collect();
                            let k = pairs.len().max(1) as f64;
                            let avg = 1.0 / k;
                            (
                                Some(
                                    (pairs.iter().map(|p| p.0 * p.0).sum::<f64>() / k).sqrt() / avg,
                                ),
                                Some(
                                    (pairs.iter().map(|p| p.1 * p.1).sum::<f64>() / k).sqrt() / avg,
                                ),
                            )
                        }
                        None => (None, None),
                    };
                    TcRow {
                        profile_rms_vs_golden: rms,
                        profile_rms_noise: noise,
                        tc,
                        outcome: "ok".into(),
                        collisions: sm.collisions,
                        elastic_fraction: sm.tc_elastic as f64 / sm.collisions as f64,
                        poisson_estimate: theory::tc_elastic_fraction(omega, tc),
                        segregation: crate::studies::paper::segregation_of(&o.profiles)
                            .unwrap_or(f64::NAN),
                        clustering: sm.clustering.mean,
                        collisions_per_second: sm.collisions_per_second,
                        sim_time_per_second: sm.sim_time / sm.wall_seconds,
                    }
                }
                Err(e) => {
                    let (ev, what) = match &e {
                        crate::error::RunError::Collapse { event, .. } => {
                            (*event, "inelastic collapse (watchdog)".to_string())
                        }
                        other => (0, other.to_string()),
                    };
                    TcRow {
                        profile_rms_vs_golden: None,
                        profile_rms_noise: None,
                        tc,
                        outcome: format!(
                            "{what} after {ev} events, {:.0} s",
                            start.elapsed().as_secs_f64()
                        ),
                        collisions: 0,
                        elastic_fraction: f64::NAN,
                        poisson_estimate: f64::NAN,
                        segregation: f64::NAN,
                        clustering: f64::NAN,
                        collisions_per_second: f64::NAN,
                        sim_time_per_second: f64::NAN,
                    }
                }
            }
        })
        .collect()
}

/// Haff's law under the TC model.
#[derive(Clone, Debug, Serialize)]
pub struct TcHaffRow {
    /// `t_c` (0: constant restitution).
    pub tc: f64,
    /// Fitted `d ln T/dC` and its SE over replicas.
    pub slope: crate::observe::stats::MeanSe,
    /// Haff with van Noije–Ernst a2.
    pub theory: f64,
    /// Fraction of collisions made elastic.
    pub elastic_fraction: f64,
}

/// Haff slopes at `r` (N = 100, ν = 0.2, the suite's fit range) for each `t_c`.
pub fn tc_haff(r: f64, tcs: &[f64], replicas: usize) -> Vec<TcHaffRow> {
    use crate::effects::{Constant, Tc};
    let (n, c0, c1, dc) = (100usize, 5.0, 40.0, 2.5);
    let th = theory::haff_slope(r, theory::a2_van_noije_ernst(r));
    tcs.iter()
        .map(|&tc| {
            let (slopes, frac) = if tc > 0.0 {
                let rule = Tc::new(r, tc, n);
                let (s, _, _) =
                    crate::studies::validate::cooling_series(&rule, n, replicas, c0, c1, dc);
                // The elastic fraction of the same protocol, one replica per 8.
                let f = crate::studies::validate::tc_fraction_in_cooling(
                    r,
                    tc,
                    n,
                    c1,
                    replicas.div_ceil(8),
                );
                (s, f)
            } else {
                let (s, _, _) =
                    crate::studies::validate::cooling_series(&Constant(r), n, replicas, c0, c1, dc);
                (s, 0.0)
            };
            TcHaffRow {
                tc,
                slope: mean_se(&slopes),
                theory: th,
                elastic_fraction: frac,
            }
        })
        .collect()
}

/// Profile SE against the number of slices.
#[derive(Clone, Debug, Serialize)]
pub struct SliceRow {
    /// Slices.
    pub slices: usize,
    /// Slice width in the paper's `Z` units.
    pub width: f64,
    /// RMS over slices of the relative SE of `ρ_L`.
    pub rel_se: f64,
    /// `rel_se / √(slices/80)`: constant if the SE grows as `√slices`.
    pub rel_se_scaled: f64,
    /// Largest relative density change between neighbouring slices (the resolution a
    /// coarser binning loses).
    pub max_step: f64,
}

/// One run of `scene` observed with several slice counts at once.
pub fn slice_study(
    scene: &Scene,
    counts: &[usize],
    collisions: u64,
) -> Result<Vec<SliceRow>, String> {
    struct Go<'a> {
        counts: &'a [usize],
        collisions: u64,
    }
    impl WithEffects for Go<'_> {
        type Output = Result<Vec<crate::observe::Profiles>, String>;
        fn with<P: PairRule, B: Baths>(self, scene: &Scene, rule: P, baths: B) -> Self::Output {
            let (mut e, _) = warmed_up(scene, rule, baths)?;
            let stop = |c| Stop {
                collisions: c,
                time: None,
            };
            let mut profs: Vec<crate::observe::Profiles> = self
                .counts
                .iter()
                .map(|&k| {
                    crate::observe::Profiles::new(
                        k,
                        scene.box_l[1],
                        scene.species.iter().map(|s| s.mass).collect(),
                        scene.species.iter().map(|s| s.count).collect(),
                        e.now,
                        scene.sample_interval,
                    )
                })
                .collect();
            let mut all = Many(&mut profs);
            e.run(
                stop(scene.warmup_collisions + self.collisions),
                &mut all,
                &mut Control::none(),
            )
            .map_err(|x| x.to_string())?;
            Ok(profs)
        }
    }
    let profs = dispatch(scene, Go { counts, collisions })?;
    let names: Vec<String> = scene.species.iter().map(|s| s.name.clone()).collect();
    let largest = scene.species[scene.largest_species()].name.clone();
    Ok(profs
        .iter()
        .zip(counts)
        .map(|(p, &k)| {
            let rows: Vec<_> = p
                .table(&names, scene.z_unit)
                .into_iter()
                .filter(|r| r.species == largest)
                .collect();
            let rel: Vec<f64> = rows.iter().map(|r| r.density_se / r.density).collect();
            let rms = (rel.iter().map(|x| x * x).sum::<f64>() / rel.len() as f64).sqrt();
            let max_step = (0..rows.len())
                .map(|z| {
                    let a = rows[z].density_rel;
                    let b = rows[(z + 1) % rows.len()].density_rel;
                    (a - b).abs()
                })
                .fold(0.0, f64::max);
            SliceRow {
                slices: k,
                width: scene.box_l[1] / k as f64 / scene.z_unit,
                rel_se: rms,
                rel_se_scaled: rms / (k as f64 / 80.0).sqrt(),
                max_step,
            }
        })
        .collect())
}

/// Several observers of one type side by side.
struct Many<'a, O>(&'a mut [O]);

impl<O: Observer> Observer for Many<'_, O> {
    fn next_due(&self) -> f64 {
        self.0
            .iter()
            .map(|o| o.next_due())
            .fold(f64::INFINITY, f64::min)
    }
    fn sample(&mut self, p: &[Particle], t: f64) {
        for o in self.0.iter_mut() {
            if o.next_due() <= t {
                o.sample(p, t);
            }
        }
    }
    fn rebase(&mut self, offset: f64) {
        for o in self.0.iter_mut() {
            o.rebase(offset);
        }
    }
}

/// The sampling interval against the standard error at a fixed run length.
#[derive(Clone, Debug, Serialize)]
pub struct SamplingRow {
    /// Sampling interval.
    pub interval: f64,
    /// Profile samples taken.
    pub samples: usize,
    /// Relative SE of `T_L/T_S`.
    pub ratio_rel_se: f64,
    /// RMS relative SE of the large-disk profile.
    pub profile_rel_se: f64,
    /// Collisions per CPU second with this sampling.
    pub collisions_per_second: f64,
}

/// Runs `scene` for `collisions` with each sampling interval.
pub fn sampling_study(scene: &Scene, intervals: &[f64], collisions: u64) -> Vec<SamplingRow> {
    intervals
        .iter()
        .filter_map(|&dt| {
            let mut s = scene.clone();
            s.sample_interval = dt;
            let opts = crate::run::RunOptions {
                seed: None,
                collisions: Some(collisions),
                warmup: None,
            };
            let o = crate::run::run_scene(&s, opts, &mut Control::none()).ok()?;
            let t = &o.summary.temperature_by_species;
            let names: Vec<&String> = t.keys().collect();
            let ratio_rel_se = if names.len() == 2 {
                let (a, b) = (&t[&s.species[0].name], &t[&s.species[1].name]);
                (a.se / a.mean).hypot(b.se / b.mean)
            } else {
                f64::NAN
            };
            let largest = s.species[s.largest_species()].name.clone();
            let rel: Vec<f64> = o
                .profiles
                .iter()
                .filter(|r| r.species == largest)
                .map(|r| r.density_se / r.density)
                .collect();
            Some(SamplingRow {
                interval: dt,
                samples: o.summary.profile_samples,
                ratio_rel_se,
                profile_rel_se: (rel.iter().map(|x| x * x).sum::<f64>() / rel.len() as f64).sqrt(),
                collisions_per_second: o.summary.collisions_per_second,
            })
        })
        .collect()
}

/// The state checker's cost.
#[derive(Clone, Debug, Serialize)]
pub struct CheckerRow {
    /// Checker mode.
    pub checker: String,
    /// Collisions timed.
    pub collisions: u64,
    /// Collisions per CPU second.
    pub collisions_per_second: f64,
    /// Slowdown against `off`.
    pub slowdown: f64,
}

/// Times `scene` with the checker off, local and full (full on fewer collisions: it
/// checks every pair of neighbours after every event).
pub fn checker_study(scene: &Scene, collisions: u64) -> Vec<CheckerRow> {
    let mut out: Vec<CheckerRow> = Vec::new();
    for (mode, c) in [
        (Checker::Off, collisions),
        (Checker::Local, collisions),
        (Checker::Full, (collisions / 200).max(2000)),
    ] {
        let mut s = scene.clone();
        s.checker = mode;
        let opts = crate::run::RunOptions {
            seed: None,
            collisions: Some(c),
            warmup: Some(0),
        };
        if let Ok(o) = crate::run::run_scene(&s, opts, &mut Control::none()) {
            let cps = o.summary.collisions_per_second;
            let base = out.first().map_or(cps, |r| r.collisions_per_second);
            out.push(CheckerRow {
                checker: format!("{mode:?}").to_lowercase(),
                collisions: c,
                collisions_per_second: cps,
                slowdown: base / cps,
            });
        }
    }
    out
}

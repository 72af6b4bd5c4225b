//! The systematic knobs of the accuracy study: the sampling interval and its blocking
//! analysis, the TC model's contact duration, the number of slices and the state
//! checker's cost.

use super::*;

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

/// `⟨m v²⟩/2` of species 0 at time `t` (the engine's frame).
#[inline(never)]
fn species0_temperature<F: Flight>(p: &[Particle], flight: &F, t: f64, m: f64) -> f64 {
    let (mut ke, mut c) = (0.0, 0.0);
    for q in p {
        if q.species == 0 {
            let v = crate::core::seams::velocity_at(flight, q, t);
            ke += 0.5 * m * (v[0] * v[0] + v[1] * v[1]);
            c += 1.0;
        }
    }
    ke / c
}

/// Blocking analysis of the temperature of the small disks sampled every `dt`.
pub fn blocking_study(scene: &Scene, samples: usize, dt: f64) -> Result<Blocking, String> {
    struct Go {
        samples: usize,
        dt: f64,
    }
    impl WithEffects for Go {
        type Output = Result<Vec<f64>, String>;
        fn with<P: PairRule, B: Baths, F: Flight, W: Boundary>(
            self,
            scene: &Scene,
            fx: Effects<P, B, F, W>,
        ) -> Self::Output {
            let (mut e, _) = warmed_up(scene, fx)?;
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
                // Flights are virtual: the state at `t` is exact.
                out.push(species0_temperature(
                    &e.sys.p,
                    &e.sys.flight,
                    e.now,
                    e.sys.mass[0],
                ));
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
                        collisions_per_second: sm.collisions_per_cpu_second,
                        sim_time_per_second: sm.sim_time / sm.cpu_seconds,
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

/// Empty profiles with each of `counts` slices, starting at `now`.
#[inline(never)]
fn slice_profiles(scene: &Scene, counts: &[usize], now: f64) -> Vec<crate::observe::Profiles> {
    counts
        .iter()
        .map(|&k| {
            crate::observe::Profiles::new(
                k,
                scene.box_l[1],
                scene.species.iter().map(|s| s.mass).collect(),
                scene.species.iter().map(|s| s.count).collect(),
                now,
                scene.sample_interval,
            )
        })
        .collect()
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
        fn with<P: PairRule, B: Baths, F: Flight, W: Boundary>(
            self,
            scene: &Scene,
            fx: Effects<P, B, F, W>,
        ) -> Self::Output {
            let (mut e, _) = warmed_up(scene, fx)?;
            let mut obs = BlockObs::new(
                scene,
                e.time(),
                1,
                slice_profiles(scene, self.counts, e.now),
            );
            run_sampled(&mut e, scene.warmup_collisions + self.collisions, &mut obs)?;
            let profs = obs.profiles;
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
                collisions_per_second: o.summary.collisions_per_cpu_second,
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
            let cps = o.summary.collisions_per_cpu_second;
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

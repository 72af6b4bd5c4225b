//! Bath checks: what the lines inject into an ideal gas, the flat `P_zz` profile and
//! the sign rules (PHYSICS.md §4).

use super::*;

/// Renewal-reward estimate of the long-run time average of a particle's kinetic energy
/// in the ideal gas: `Σ E_k τ_k / Σ τ_k` over complete flights (line to line) that start
/// inside the window `[start, stop)`, each followed to its end. A fixed-window time
/// average would be biased: flight times ∝ 1/v have infinite variance for Rayleigh
/// speeds, and a window cuts off exactly the long, slow, low-energy flights. Flights still
/// open when the run ends are dropped. Dropping them removes slow flights, most of all
/// for particles flying nearly parallel to the lines (all their flights are long, and
/// they weigh ∝ 1/|sin θ|), so only particles with `|sin θ| > 0.3` are used: the flight
/// direction is kept for ever, so this selects on the initial state only, and each
/// particle's own average has the same expectation whatever its direction.
pub(super) struct RenewalEnergy {
    start: f64,
    stop: f64,
    use_it: Vec<bool>,
    open: Vec<Option<(f64, f64)>>,
    reward: Vec<f64>,
    length: Vec<f64>,
}

impl RenewalEnergy {
    pub(super) fn new<const D: usize>(
        p: &[crate::core::system::Particle<D>],
        start: f64,
        stop: f64,
    ) -> Self {
        // |sin θ| of the flight against the lines: the vertical component over the speed.
        let speed = |v: [f64; D]| {
            if D == 2 {
                v[0].hypot(v[1])
            } else {
                crate::core::kinematics::dot(v, v).sqrt()
            }
        };
        RenewalEnergy {
            start,
            stop,
            use_it: p
                .iter()
                .map(|q| q.v[D - 1].abs() > 0.3 * speed(q.v))
                .collect(),
            open: vec![None; p.len()],
            reward: vec![],
            length: vec![],
        }
    }
    /// Ratio estimate with its delta-method SE, and the number of flights.
    pub(super) fn average(&self) -> (MeanSe, usize) {
        let sr: f64 = self.reward.iter().sum();
        let st: f64 = self.length.iter().sum();
        let r = sr / st;
        let var: f64 = self
            .reward
            .iter()
            .zip(&self.length)
            .map(|(a, b)| (a - r * b).powi(2))
            .sum();
        (
            MeanSe {
                mean: r,
                se: var.sqrt() / st,
            },
            self.reward.len(),
        )
    }
}

impl<const D: usize> crate::core::engine::Observer<D> for RenewalEnergy {
    fn on_physical(
        &mut self,
        e: crate::core::engine::Physical<D>,
        p: &[crate::core::system::Particle<D>],
    ) {
        if let crate::core::engine::Physical::Line { i, t } = e {
            if let Some((t0, e0)) = self.open[i].take() {
                self.reward.push(e0 * (t - t0));
                self.length.push(t - t0);
            }
            if t >= self.start && t < self.stop && self.use_it[i] {
                self.open[i] = Some((t, 0.5 * crate::core::kinematics::dot(p[i].v, p[i].v)));
            }
        }
    }
}

/// The paper's mixture at r = 0.9 between a hot (T2/T1 = 3) and a cold line, with the
/// given sign rule and seed: the scene of the bath checks, and its engine.
fn paper_bath_engine(sign: &str, seed: u64) -> (Scene, Engine<Constant, Lines>) {
    let text = format!(
        "{}[collisions]\nrestitution = 0.9\n[baths]\nsign = \"{sign}\"\n[[baths.line]]\nz = 30.0\ntemperature = 3.0\n[[baths.line]]\nz = 110.0\ntemperature = 1.0\n",
        scene_text(&[(1.0, 1.0, 1176), (2.0, 8.0, 120)], 160.0, seed, "")
    );
    let s = Scene::from_toml(&text, "baths").expect("valid");
    let lines = Lines::new(s.lines.clone(), 160.0, s.reset_distance, dynamics_rng(seed));
    let e = Engine::new(
        build_system(&s, Constant(0.9), lines).expect("placement"),
        Checker::Off,
    );
    (s, e)
}

/// The P_zz(z) check on its own (also used to inspect the profile).
pub fn pzz_check(size: Size) -> Check {
    let (s, mut e) = paper_bath_engine("random", 51);
    run_to(&mut e, 2_000_000);
    let coll = (size.blocks as f64 * size.block_cpp * 648.0 * 4.0) as u64;
    // The run's own P_zz(z) observer (profiles.csv), planes through the centres of 40
    // slices, 16–32 blocks of sampling intervals.
    let mut obs = crate::observe::Pressure::new(
        [160.0, 160.0],
        40,
        e.sys.mass.clone(),
        vec![1176, 120],
        e.now,
        1.0,
    );
    let target = e.sys.tally.collisions + coll;
    e.run(
        Stop {
            collisions: target,
            time: None,
        },
        &mut obs,
        &mut Control::none(),
    )
    .unwrap();
    let nb = obs.summary(false).blocks;
    let all: Vec<MeanSe> = obs.pzz_profile().iter().map(|p| p.0).collect();
    // Momentum balance makes P_zz constant only outside the bath layers, where crossing
    // and post-collision resets act as a body force on the particles. Planes whose kinetic
    // bin (±dz/2) overlaps |z − z_line| < reset distance are left out: at full length
    // those two planes (on the lines) stood 6σ and 11σ above the mean, all others within
    // ±2.5σ.
    let dz = 4.0;
    let inside = |k: usize| {
        let z = (k as f64 + 0.5) * dz;
        [30.0, 110.0]
            .iter()
            .any(|zl: &f64| (z - zl).abs() < s.reset_distance + dz / 2.0)
    };
    let excluded: Vec<String> = (0..40)
        .filter(|&k| inside(k))
        .map(|k| format!("Z = {}", (k as f64 + 0.5) * dz / 2.0))
        .collect();
    let planes: Vec<MeanSe> = (0..40).filter(|&k| !inside(k)).map(|k| all[k]).collect();
    let np = planes.len();
    let mean = planes.iter().map(|m| m.mean).sum::<f64>() / np as f64;
    let worst = planes
        .iter()
        .map(|m| ((m.mean - mean) / m.se).abs())
        .fold(0.0, f64::max);
    let dev_in: Vec<String> = (0..40)
        .filter(|&k| inside(k))
        .map(|k| format!("{:+.1}σ", (all[k].mean - mean) / all[k].se))
        .collect();
    let spread = planes.iter().map(|m| m.mean).fold(f64::MIN, f64::max)
        / planes.iter().map(|m| m.mean).fold(f64::MAX, f64::min)
        - 1.0;
    let thr = crate::studies::golden::bonferroni_t(1e-4, np, (nb.max(3) - 1) as f64);
    bound(
        "baths",
        "P_zz(z) flat (method of planes): largest |z| of a plane against the mean",
        worst,
        thr,
        "momentum balance with mirror symmetry about each line, PHYSICS.md §4.2",
        format!(
            "paper mixture, r = 0.9, T2/T1 = 3, {np} of 40 planes, {nb} blocks, {coll} collisions; mean P_zz = {mean:.5}, (max − min)/min = {:.2} %; \
             left out (bath layers, body force): {} at {}; threshold: Bonferroni at 1e-4 over {np} planes, Student t",
            100.0 * spread,
            excluded.join(", "),
            dev_in.join(", ")
        ),
    )
}

pub(super) fn bath_checks(size: Size) -> Vec<Check> {
    let g = "baths";
    let mut out = vec![];
    for t2 in [1.0, 4.0, 9.0] {
        let text = scene_text(
            &[(1.0, 1.0, 1296)],
            160.0,
            31,
            &format!(
                "[baths]\n[[baths.line]]\nz = 30.0\ntemperature = {t2}\n[[baths.line]]\nz = 110.0\ntemperature = 1.0\n"
            ),
        );
        let s = Scene::from_toml(&text, "ideal").unwrap();
        let lines = Lines::new(s.lines.clone(), 160.0, 0.0, dynamics_rng(31));
        let mut e = Engine::new(build_system(&s, Ghost, lines).unwrap(), Checker::Off);
        let warm = size.ideal_time / 10.0;
        let why = e
            .run(
                Stop {
                    collisions: u64::MAX,
                    time: Some(warm),
                },
                &mut NoObserver,
                &mut Control::none(),
            )
            .unwrap();
        assert_eq!(
            why,
            crate::core::engine::StopReason::Time,
            "ideal-gas warm-up ended early"
        );
        // No rebasing, so that event times stay absolute for the observer.
        e.rebase_every = 0;
        let mut obs = RenewalEnergy::new(&e.sys.p, warm, warm + size.ideal_time);
        let why = e
            .run(
                Stop {
                    collisions: u64::MAX,
                    time: Some(warm + 4.0 * size.ideal_time),
                },
                &mut obs,
                &mut Control::none(),
            )
            .unwrap();
        assert_eq!(
            why,
            crate::core::engine::StopReason::Time,
            "ideal-gas run ended early"
        );
        let (m, flights) = obs.average();
        let th = theory::ideal_gas_bath_energy(1.0, t2);
        out.push(check(
            g,
            &format!("ideal gas ⟨E⟩ per particle, T2/T1 = {t2}"),
            m,
            th,
            0.01 * th,
            "exact time average √(T1T2)/2, PHYSICS.md §4.2",
            format!("collisions off, 1296 particles; renewal-reward over the {flights} complete flights that start in a window of {} time units, particles with |sin θ| > 0.3; δ_th = 1 % for flights still open 3 windows later", size.ideal_time),
        ));
    }
    out.push(pzz_check(size));
    // "Always −": each slab keeps its particles; energy budget closes.
    let (_, mut e) = paper_bath_engine("minus", 41);
    let inside = |e: &Engine<Constant, Lines>| {
        (0..e.sys.n()).filter(|&i| e.sys.baths.slab(i) == 0).count() as f64
    };
    let n0 = inside(&e);
    let e0 = e.sys.kinetic_energy();
    run_to(&mut e, (size.blocks as f64 * size.block_cpp * 648.0) as u64);
    let n1 = inside(&e);
    let coll = e.sys.tally.collisions;
    out.push(Check {
        diagnosis: String::new(),
        group: g.into(),
        name: "\"always −\": change of the particle count between the lines".into(),
        measured: n1 - n0,
        se: 0.0,
        theory: 0.0,
        source: "exact (the paper; PHYSICS.md §4.2)".into(),
        tolerance: 0.0,
        z: 0.0,
        pass: n1 == n0,
        note: format!(
            "paper mixture, r = 0.9, T2/T1 = 3, {coll} collisions, {} line crossings",
            e.sys.tally.line_crossings
        ),
    });
    let t = &e.sys.tally;
    let res = (e.sys.kinetic_energy() - e0) - (t.bath_input.value() - t.collision_loss.value());
    let rel = res.abs() / t.gross_flux.value();
    out.push(Check {
        diagnosis: String::new(),
        group: g.into(),
        name: "energy budget |ΔE − (in − loss)| / Σ|ΔE|".into(),
        measured: rel,
        se: 0.0,
        theory: 0.0,
        source: "exact identity, PHYSICS.md §1.1".into(),
        tolerance: 1e-9,
        z: 0.0,
        pass: rel <= 1e-9,
        note: format!("same run; gross flux {:.4e}", t.gross_flux.value()),
    });
    out
}

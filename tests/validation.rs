//! The validation suite in its quick form (the same code as `edmd validate`, shorter
//! runs), and a check shown to catch a deliberately broken collision rule.
//!
//! False-alarm rate: each statistical check passes within √((4.5 SE)² + δ_th²), a
//! two-sided rate of 7e-6 per check; about 2e-4 for the checks together (fixed seeds,
//! so a failure repeats: it is a bug until shown otherwise).

use granular_edmd::effects::{Constant, PairRule};
use granular_edmd::studies::validate::{GROUPS, Raw, Size, haff_check, run_group, table};

/// One group of the quick suite (the groups run as separate tests, side by side); every
/// check passes.
fn quick_group(group: &str) -> Raw {
    let mut raw = Raw::default();
    let checks = run_group(group, Size::quick(), &mut raw).expect("a known group");
    assert!(!checks.is_empty(), "{group}: no checks");
    let failed: Vec<_> = checks.iter().filter(|c| !c.pass).collect();
    assert!(failed.is_empty(), "failed checks:\n{}", table(&checks));
    raw
}

macro_rules! quick_groups {
    ($($name:ident = $g:expr),*) => {
        $( #[test] fn $name() { quick_group($g); } )*
        /// Every group of the suite has its test above.
        #[test]
        fn every_group_is_tested() {
            let tested = [$($g,)* "kinetic"];
            for g in GROUPS {
                assert!(tested.contains(&g), "group {g} has no quick test");
            }
        }
    };
}

quick_groups!(
    quick_equilibrium = "equilibrium",
    quick_cooling = "cooling",
    quick_transients = "transients",
    quick_structure = "structure",
    quick_baths = "baths",
    quick_long_run = "long-run",
    quick_walls = "walls",
    quick_rough = "rough",
    quick_sizes = "sizes",
    quick_shear = "shear",
    quick_spheres = "spheres",
    quick_rough_spheres = "rough-spheres"
);

/// The dilute rough-sphere check fails when the engine's tangential restitution is not
/// the theory's (β = 0.3 against the Boltzmann solution for β = 0).
#[test]
fn the_dilute_rough_sphere_check_catches_a_wrong_beta() {
    let c = granular_edmd::studies::validate::boltzmann_check3(0.9, 0.3, 0.0, Size::quick());
    assert!(!c.pass, "{c:?}");
}

/// The bath-plane identity for spheres fails when the planes draw the disks' speed law
/// `√(−ln U)` (which injects `T` per crossing instead of `3T/2`).
#[test]
fn the_bath_plane_check_catches_the_disks_speed_law() {
    let c = granular_edmd::studies::validate::bath_plane_check(4.0, true, Size::quick());
    assert!(!c.pass, "{c:?}");
    assert!((c.measured - 0.5).abs() < 0.05, "{c:?}");
}

/// The kinetic group, and the theory without its heat-flux terms failing the same run.
#[test]
fn quick_kinetic() {
    let raw = quick_group("kinetic");
    let without = raw.thermal_diffusion_without_heat_flux.expect("kept");
    assert!(!without.pass, "{without:?}");
}

/// The mistake of applying the restitution twice (r² instead of r).
#[derive(Clone)]
struct RestitutionTwice(f64);

impl PairRule for RestitutionTwice {
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        self.0 * self.0
    }
}

#[test]
fn haff_check_catches_restitution_applied_twice() {
    // Same run length as the quick suite's r = 0.95 check.
    let good = haff_check(&Constant(0.95), 0.95, 196, 24, 5.0, 60.0, 5.0);
    assert!(good.pass, "the correct rule must pass: {good:?}");
    let bad = haff_check(&RestitutionTwice(0.95), 0.95, 196, 24, 5.0, 60.0, 5.0);
    assert!(
        !bad.pass,
        "restitution applied twice must fail the Haff check: {bad:?}"
    );
    // It cools by (1 − r⁴)/(1 − r²) = 1 + r² ≈ 1.9 times faster per collision.
    assert!(bad.measured / good.measured > 1.7);
}

/// The accuracy study on the monodisperse elastic gas (`scenes/elastic-mono.toml`,
/// its fixed seed 1; 10⁶ collisions in 64 blocks): estimates against theory within
/// their SE, the SE falling with run length, and the cost table following from the
/// longest run by 1/SE². Tolerance: √((4.5·SE)² + δ_th²) with δ_th Henderson's accuracy
/// (PHYSICS.md §5.1), SE from blocking. False-alarm rate: the two z-tests at 4.5 SE plus the
/// theory's accuracy, 7e-6 each; the SE comparison (SE at 64 blocks below SE at 8) fails
/// only if the 8-block estimate is low by more than a factor √8/1.0 ≈ 2.8, < 1e-4.
#[test]
fn accuracy_study_of_the_elastic_gas() {
    let s = granular_edmd::io::scene::Scene::from_file(std::path::Path::new(
        "scenes/elastic-mono.toml",
    ))
    .unwrap();
    let st = granular_edmd::studies::accuracy::study(&s, 1_000_000, 64, None).unwrap();
    assert_eq!(st.series.len(), 3, "Z − 1, ω and the profile");
    for x in &st.series[..2] {
        let p = x.points.last().unwrap();
        let r = x.reference.expect("theory applies to a closed elastic gas");
        let tol = (4.5 * p.se).hypot(x.reference_rel_uncertainty * r.abs());
        assert!(
            (p.estimate - r).abs() < tol,
            "{}: {} against {r} (tolerance {tol})",
            x.name,
            p.estimate
        );
        let first = &x.points[0];
        assert_eq!(first.collisions * 8, p.collisions);
        assert!(p.se < first.se, "{}: SE must fall with run length", x.name);
    }
    // The flat profile is the exact reference of a homogeneous gas.
    let prof = &st.series[2];
    let p = prof.points.last().unwrap();
    assert!(p.rel_error.unwrap() < 4.5 * p.rel_se);
    // Cost table: 1 % → 0.1 % is 100 times the collisions.
    let c: Vec<_> = st
        .costs
        .iter()
        .filter(|c| c.observable == st.series[0].name)
        .collect();
    assert!((c[2].collisions / c[0].collisions - 100.0).abs() < 1e-6);
}

/// The flow-corrected temperature ratio of the cooling checks (`granular_edmd::observe::flow`), on
/// real dynamics where the answer is known: the elastic mixture of the HCS check (74 S +
/// 8 L, l = 40, scene seed 11) is in equilibrium, so T_L/T_S = 1. 1600 snapshots 20 collisions per
/// particle apart (about 40 τ0, beyond the heavy disks' velocity memory of PHYSICS.md
/// §5.2); the mean agrees with 1 within 4.5 SE (false-alarm rate 7e-6). Without the
/// molecular-chaos correction the same peculiar temperatures are biased far beyond that,
/// so the test can fail.
#[test]
fn flow_corrected_temperature_ratio_is_one_in_equilibrium() {
    use granular_edmd::core::engine::{Control, Engine, NoObserver, Stop};
    use granular_edmd::effects::NoBaths;
    use granular_edmd::io::scene::{Checker, Scene};
    use granular_edmd::observe::flow::{FlowFit, snapshot};
    use granular_edmd::observe::stats::mean_se;
    let text = "version = 1\nseed = 11\n[box]\nlx = 40.0\nly = 40.0\n[[species]]\nname = \"s\"\nradius = 1.0\nmass = 1.0\ncount = 74\n[[species]]\nname = \"l\"\nradius = 2.0\nmass = 8.0\ncount = 8\n";
    let s = Scene::from_toml(text, "test").unwrap();
    let sys = granular_edmd::run::build_system(&s, Constant(1.0), NoBaths).unwrap();
    let mut e = Engine::new(sys, Checker::Off);
    let (mut corrected, mut raw) = (vec![], vec![]);
    for k in 1..=1600u64 {
        let stop = Stop {
            collisions: k * 20 * 82 / 2,
            time: None,
        };
        e.run(stop, &mut NoObserver, &mut Control::none()).unwrap();
        let snap = snapshot(&e.sys.p, e.sys.l, e.now);
        let fit = FlowFit::new(&snap.x, &snap.m, e.sys.l, 1).unwrap();
        let t = fit
            .temperatures(&snap.v, &snap.m, &snap.species, 2)
            .unwrap();
        corrected.push(t[1] / t[0]);
        let (tp, _) = fit.peculiar(&snap.v, &snap.m, &snap.species, 2);
        raw.push(tp[1] / tp[0]);
    }
    let c = mean_se(&corrected);
    assert!(
        (c.mean - 1.0).abs() < 4.5 * c.se,
        "corrected T_L/T_S = {} ± {}",
        c.mean,
        c.se
    );
    let r = mean_se(&raw);
    assert!(
        (r.mean - 1.0).abs() > 10.0 * r.se,
        "uncorrected T_L/T_S = {} ± {}",
        r.mean,
        r.se
    );
}

/// The shear-instability checks tell the two boxes apart: the box below L_c fails the
/// growth-rate check of the box above it, and the box above fails the no-growth check.
#[test]
fn shear_checks_tell_a_stable_box_from_an_unstable_one() {
    use granular_edmd::io::scene::Scene;
    use granular_edmd::observe::stats::mean_se;
    use granular_edmd::studies::validate::{
        HCS_STABLE, HCS_UNSTABLE, K_SIGMA, shear_growth, shear_growth_theory,
    };
    let l = Scene::from_toml(HCS_UNSTABLE, "u").unwrap().box_l[0];
    let th = shear_growth_theory(0.9, 0.2, l);
    let stable = mean_se(&shear_growth(HCS_STABLE, 16));
    let tol = ((K_SIGMA * stable.se).powi(2) + (0.3 * th).powi(2)).sqrt();
    assert!(
        (stable.mean - th).abs() > tol,
        "the stable box passes the growth check: {stable:?} vs {th}"
    );
    let unstable = mean_se(&shear_growth(HCS_UNSTABLE, 16));
    assert!(
        unstable.mean - K_SIGMA * unstable.se > 0.0,
        "the unstable box passes the no-growth check: {unstable:?}"
    );
}

/// The spheres' Haff check catches restitution applied twice: replicas cooled with
/// `r² = 0.81` while the theory is told `r = 0.9` miss the slope by far more than the
/// check's tolerance (the slope scales with `1 − r²`).
#[test]
fn the_sphere_haff_check_catches_restitution_applied_twice() {
    use granular_edmd::observe::stats::mean_se;
    use granular_edmd::studies::validate::{cube_for, sphere_cooling_replica, sphere_text};
    use granular_edmd::theory::spheres::{a2_hcs, haff_slope};
    let mono = [(1.0, 1.0, 250usize)];
    let l = cube_for(&mono, 0.2);
    let slopes: Vec<f64> = (0..16)
        .map(|k| {
            let rep =
                sphere_cooling_replica(&sphere_text(&mono, l, None, 9500 + k, ""), 0.81, 2.5, 40.0);
            let pts: Vec<(f64, f64)> = rep
                .iter()
                .filter(|p| p.c >= 5.0)
                .map(|p| (p.c, p.ln_t))
                .collect();
            let n = pts.len() as f64;
            let (mx, my) = (
                pts.iter().map(|p| p.0).sum::<f64>() / n,
                pts.iter().map(|p| p.1).sum::<f64>() / n,
            );
            let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
            let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
            sxy / sxx
        })
        .collect();
    let m = mean_se(&slopes);
    let th = haff_slope(0.9, a2_hcs(0.9, 3.0));
    let dth = (haff_slope(0.9, 1.15 * a2_hcs(0.9, 3.0)) - th).abs();
    let tol = ((4.5 * m.se).powi(2) + dth * dth).sqrt();
    assert!((m.mean - th).abs() > 10.0 * tol, "{m:?} vs {th} ± {tol}");
}

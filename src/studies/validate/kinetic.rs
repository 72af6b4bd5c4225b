//! Kinetic theory of the steady profiles (PHYSICS.md §9): the thermal diffusion of heavy
//! tracers in an elastic gas between two lines of different temperature, measured in a
//! run and predicted by the first-order (heat-flux) theory of
//! [`crate::theory::thermophoresis`]. Without its heat-flux terms the theory
//! gives a twentieth of the measured effect (the check fails: test).

use super::*;
use crate::theory::{compare, steady, tracer};

/// Seed of the thermal-diffusion check (fixed before its data were seen; seed 7 was the
/// design run).
pub const THERMAL_DIFFUSION_SEED: u64 = 8;

/// The thermal-diffusion gas, `scenes/thermal-diffusion.toml`: 3260 small disks (a = 1,
/// m = 1, ν ≈ 0.1) and 40 large ones (a = 2, m = 8) in a 320 × 320 box, elastic, lines
/// at z = 60 (T = 4) and z = 220 (T = 1): a temperature gradient at Kn ≈ 0.025 in the
/// bulk. The check runs it with its own seed and length (warm-up an eighth of it).
pub const THERMAL_DIFFUSION_SCENE: &str = include_str!("../../../scenes/thermal-diffusion.toml");

/// The effective thermal-diffusion factor across the bulk,
/// `α = −Δ ln[(n_L/⟨n_L⟩)/(n_S/⟨n_S⟩)]/Δ ln T_S` between 40 and 120 above the hot
/// line (mirror-averaged), of a run's (or the theory's) profile rows, with its SE.
pub fn thermal_diffusion_factor(
    run: &[crate::observe::ProfileRow],
    theory: &[crate::observe::ProfileRow],
) -> (MeanSe, f64) {
    let pts = compare::bulk_points(run, theory, 320.0, 60.0, &[40.0, 120.0], true);
    let r = compare::pair_ratios(&pts, "small", "large");
    let small: Vec<&compare::Point> = pts.iter().filter(|p| p.species == "small").collect();
    let (seg_a, seg_b) = (r[0].0.1, r[1].0.1);
    let (t_a, t_b) = (small[0].t, small[1].t);
    let dlt = (t_b.v / t_a.v).ln();
    let alpha = -(seg_b.v / seg_a.v).ln() / dlt;
    let se_ln = ((seg_a.se / seg_a.v).powi(2) + (seg_b.se / seg_b.v).powi(2)).sqrt();
    let se_t = ((t_a.se / t_a.v).powi(2) + (t_b.se / t_b.v).powi(2)).sqrt();
    let se = (se_ln / dlt.abs()).hypot(alpha.abs() * se_t / dlt.abs());
    let theory_alpha = -(r[1].0.2 / r[0].0.2).ln() / (small[1].t_theory / small[0].t_theory).ln();
    (MeanSe { mean: alpha, se }, theory_alpha)
}

/// The check (group `kinetic`): one run of `collisions` at `seed` against the theory
/// with its heat-flux terms (the check) and without them (which must fail).
pub fn thermal_diffusion_checks(collisions: u64, seed: u64) -> [Check; 2] {
    let scene =
        Scene::from_toml(THERMAL_DIFFUSION_SCENE, "thermal-diffusion").expect("valid scene");
    let opts = crate::run::RunOptions {
        seed: Some(seed),
        collisions: Some(collisions),
        warmup: Some(collisions / 8),
    };
    let out = crate::run::run_scene(&scene, opts, &mut Control::none())
        .expect("the thermal-diffusion run does not fail");
    let th = steady::scene_theory(&scene, None).expect("the theory takes this scene");
    let sol = th.host.solve(320).expect("the host profile converges");
    let large = th.tracer.as_ref().expect("two species").1;
    [true, false].map(|first_order| {
    let tr = tracer::tracer_profile(&th.host, &sol, &large, first_order);
    let rows = steady::profile_rows(&scene, &th, &sol, Some((&tr.n, &tr.t)));
    let (alpha, alpha_th) = thermal_diffusion_factor(&out.profiles, &rows);
    check(
        "kinetic",
        if first_order {
            "thermal diffusion factor of heavy tracers, elastic"
        } else {
            "thermal diffusion factor, theory without its heat-flux terms"
        },
        alpha,
        alpha_th,
        0.15 * alpha_th.abs(),
        "first-order (Grad–Sonine) tracer balance, theory::thermophoresis, PHYSICS.md §9.2",
        format!(
            "3260 + 40 disks (a 1 and 2, m 1 and 8), ν ≈ 0.1, lines T = 4 and 1, {collisions} collisions, seed {seed}; α = −Δ ln(segregation)/Δ ln T_S between 40 and 120 above the hot line (Kn ≈ 0.025); δ_th = 15 % (first Sonine order for thermal diffusion)"
        ),
    )
    })
}

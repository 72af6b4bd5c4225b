//! Rough disks (PHYSICS.md §7): the two-body rule against its exact identities
//! (proptest), `β = −1` against the smooth rule bit for bit, a rough scene with `β = −1`
//! against the smooth scene bit for bit, the elastic rough gas (energy at round-off,
//! equipartition reached from `ω = 0`), the fast engine against the reference engine, and a restart.
//! The equipartition check uses the final state's 1296 spins and
//! velocities (independent to a good approximation: each `m v_x²`, `I ω²` has relative
//! variance 2), within 4.5 SE (false-alarm rate 7e-6 each); seeds fixed.

use crate::common;

use common::{fast_against_reference, stop_and_resume};
use granular_edmd::core::engine::Control;
use granular_edmd::core::kinematics::{RoughDisk, collide, rough_collide};
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{RunOptions, run_scene};
use proptest::prelude::*;

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

proptest! {
    /// Δg_n = −(1+r) g_n, Δg_t = −(1+β) g_t, linear and angular momentum (about the
    /// origin, contact on the line of centres) conserved, and the energy change of §7.
    #[test]
    fn two_body_identities(
        v1 in prop::array::uniform2(-3.0f64..3.0), v2 in prop::array::uniform2(-3.0f64..3.0),
        w1 in -3.0f64..3.0, w2 in -3.0f64..3.0,
        m1 in 0.2f64..8.0, m2 in 0.2f64..8.0, a1 in 0.3f64..3.0, a2 in 0.3f64..3.0,
        q1 in 0.1f64..0.7, q2 in 0.1f64..0.7, angle in 0.0f64..6.3,
        r in 0.0f64..1.0, beta in -1.0f64..1.0,
    ) {
        let n = [angle.cos(), angle.sin()];
        let sigma = a1 + a2;
        let x1 = [0.3 + sigma * n[0], -0.7 + sigma * n[1]];
        let x2 = [0.3, -0.7];
        let d1 = RoughDisk { v: v1, w: w1, m: m1, a: a1, i: q1 * m1 * a1 * a1 };
        let d2 = RoughDisk { v: v2, w: w2, m: m2, a: a2, i: q2 * m2 * a2 * a2 };
        let o = rough_collide(d1, d2, [sigma * n[0], sigma * n[1]], r, beta);
        prop_assume!(o.vn < -1e-6);
        let t = [-n[1], n[0]];
        let g = |v1: [f64; 2], v2: [f64; 2], w1: f64, w2: f64| {
            let s = a1 * w1 + a2 * w2;
            let gx = [v1[0] - v2[0] - s * t[0], v1[1] - v2[1] - s * t[1]];
            (gx[0] * n[0] + gx[1] * n[1], gx[0] * t[0] + gx[1] * t[1])
        };
        let (gn, gt) = g(v1, v2, w1, w2);
        let (gn2, gt2) = g(o.v1, o.v2, o.w1, o.w2);
        let tol = 1e-11 * (1.0 + gn.abs() + gt.abs());
        prop_assert!((gn2 + r * gn).abs() < tol, "g_n {gn} → {gn2}");
        prop_assert!((gt2 + beta * gt).abs() < tol, "g_t {gt} → {gt2}");
        for k in 0..2 {
            let p0 = m1 * v1[k] + m2 * v2[k];
            let p1 = m1 * o.v1[k] + m2 * o.v2[k];
            prop_assert!((p1 - p0).abs() < 1e-11 * (1.0 + p0.abs() + m1 + m2));
        }
        let l = |v1, v2, w1: f64, w2: f64| {
            m1 * cross(x1, v1) + m2 * cross(x2, v2) + d1.i * w1 + d2.i * w2
        };
        let (l0, l1) = (l(v1, v2, w1, w2), l(o.v1, o.v2, o.w1, o.w2));
        prop_assert!((l1 - l0).abs() < 1e-10 * (1.0 + l0.abs() + m1 + m2), "L {l0} → {l1}");
        let e = |v1: [f64; 2], v2: [f64; 2], w1: f64, w2: f64| {
            0.5 * m1 * (v1[0] * v1[0] + v1[1] * v1[1]) + 0.5 * m2 * (v2[0] * v2[0] + v2[1] * v2[1])
                + 0.5 * d1.i * w1 * w1 + 0.5 * d2.i * w2 * w2
        };
        let mu = m1 * m2 / (m1 + m2);
        let mu_t = 1.0 / (1.0 / m1 + 1.0 / m2 + a1 * a1 / d1.i + a2 * a2 / d2.i);
        let de = -(1.0 - r * r) * mu * gn * gn / 2.0 - (1.0 - beta * beta) * mu_t * gt * gt / 2.0;
        let (e0, e1) = (e(v1, v2, w1, w2), e(o.v1, o.v2, o.w1, o.w2));
        prop_assert!((e1 - e0 - de).abs() < 1e-10 * (1.0 + e0), "ΔE {} against {de}", e1 - e0);
        prop_assert!((o.energy_loss + de).abs() < 1e-10 * (1.0 + e0));
    }

    /// β = −1 is the smooth rule: the same velocities bit for bit, spins untouched.
    #[test]
    fn beta_minus_one_is_the_smooth_rule_bit_for_bit(
        v1 in prop::array::uniform2(-3.0f64..3.0), v2 in prop::array::uniform2(-3.0f64..3.0),
        w1 in -3.0f64..3.0, w2 in -3.0f64..3.0, m1 in 0.2f64..8.0, m2 in 0.2f64..8.0,
        n in prop::array::uniform2(-3.0f64..3.0), r in 0.0f64..1.0,
    ) {
        prop_assume!(n[0].hypot(n[1]) > 1e-3);
        let d1 = RoughDisk { v: v1, w: w1, m: m1, a: 1.0, i: 0.5 * m1 };
        let d2 = RoughDisk { v: v2, w: w2, m: m2, a: 2.0, i: 2.0 * m2 };
        let o = rough_collide(d1, d2, n, r, -1.0);
        let s = collide(v1, v2, m1, m2, n, r);
        prop_assert_eq!(o.v1, s.v1);
        prop_assert_eq!(o.v2, s.v2);
        prop_assert_eq!((o.w1, o.w2), (w1, w2));
    }
}

const GAS: &str = r#"
version = 1
seed = 9
[box]
lx = 80.0
ly = 80.0
[[species]]
name = "small"
radius = 1.0
count = 300
[[species]]
name = "large"
radius = 2.0
count = 30
[collisions]
restitution = 0.9
[baths]
[[baths.line]]
z = 40.0
temperature = 1.0
[run]
warmup_collisions = 20000
collisions = 60000
"#;

fn scene(text: &str) -> Scene {
    Scene::from_toml(text, "rough").unwrap_or_else(|e| panic!("{e}"))
}

/// A rough scene with β = −1 runs the smooth scene's trajectory, bit for bit.
#[test]
fn a_rough_scene_with_beta_minus_one_is_the_smooth_scene() {
    let smooth = run_scene(&scene(GAS), RunOptions::default(), &mut Control::none()).unwrap();
    let rough = run_scene(
        &scene(&format!("{GAS}[rough]\nbeta = -1.0\n")),
        RunOptions::default(),
        &mut Control::none(),
    )
    .unwrap();
    assert_eq!(smooth.final_particles, rough.final_particles);
}

/// A wrong sign of β (the deliberately broken rule) is caught by the two-body identity
/// the proptest above checks: here one case, to show the identity can fail.
#[test]
fn beta_with_the_wrong_sign_breaks_the_tangential_identity() {
    let d1 = RoughDisk {
        v: [1.0, 0.3],
        w: 0.4,
        m: 1.0,
        a: 1.0,
        i: 0.5,
    };
    let d2 = RoughDisk {
        v: [-1.0, 0.0],
        w: -0.2,
        m: 1.0,
        a: 1.0,
        i: 0.5,
    };
    let n = [-2.0, 0.0];
    let beta = 0.5;
    let good = rough_collide(d1, d2, n, 0.9, beta);
    let bad = rough_collide(d1, d2, n, 0.9, -beta);
    // g_t' = −β g_t holds for the right sign only.
    assert!((good.gt * -beta - tangential(&good, d1, d2)).abs() < 1e-12);
    assert!((bad.gt * -beta - tangential(&bad, d1, d2)).abs() > 0.1);
}

fn tangential(
    o: &granular_edmd::core::kinematics::RoughOutcome,
    d1: RoughDisk,
    d2: RoughDisk,
) -> f64 {
    // n = (−1, 0) (from 2 to 1), t = (0, −1).
    let t = [0.0, -1.0];
    (o.v1[0] - o.v2[0]) * t[0] + (o.v1[1] - o.v2[1]) * t[1] - (d1.a * o.w1 + d2.a * o.w2)
}

/// The elastic rough gas (r = β = 1, PHYSICS.md §7): started with ω = 0 it reaches
/// equipartition, ⟨m v_x²⟩ = ⟨m v_z²⟩ = ⟨I ω²⟩, with the energy (translational plus
/// rotational) kept to round-off.
#[test]
fn the_elastic_rough_gas_relaxes_to_equipartition() {
    let s = scene(
        "version = 1\nseed = 4\n[box]\nlx = 140.0\nly = 140.0\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 1296\n\
         [rough]\nbeta = 1.0\nspin = \"zero\"\n[run]\nwarmup_collisions = 0\ncollisions = 400000\n",
    );
    let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    assert!(
        out.summary.energy.relative_residual < 1e-11,
        "{:?}",
        out.summary.energy
    );
    let n = 1296.0;
    let (mut x, mut z) = (0.0, 0.0);
    for q in &out.final_particles {
        x += q.v[0] * q.v[0];
        z += q.v[1] * q.v[1];
    }
    let (tx, tz) = (x / n, z / n);
    let trot = out.summary.rotational_temperature_by_species["disk"];
    // Energy per disk at the start: T = 1 in translation, none in rotation; at
    // equipartition each of the three degrees of freedom holds 2/3.
    let se = (2.0 / n).sqrt() * (2.0 / 3.0);
    for (name, t) in [("m v_x²", tx), ("m v_z²", tz), ("I ω²", trot)] {
        assert!(
            (t - 2.0 / 3.0).abs() < 4.5 * se,
            "⟨{name}⟩ = {t}, equipartition 2/3 ± {se}"
        );
    }
}

/// The fast engine against the reference engine with rough disks (β by pair, the TC
/// model underneath, a bath line), event by event and bit for bit, spins included.
#[test]
fn rough_disks_match_the_reference() {
    let small = GAS
        .replace("lx = 80.0", "lx = 40.0")
        .replace("ly = 80.0", "ly = 40.0")
        .replace("count = 300", "count = 60")
        .replace("count = 30", "count = 6")
        .replace("z = 40.0", "z = 20.0")
        .replace("restitution = 0.9", "restitution = 0.9\ntc = 1e-4");
    let s = scene(&format!(
        "{small}[rough]\nbeta = {{ \"small-small\" = 0.3, \"small-large\" = -0.5, \"large-large\" = 1.0 }}\ninertia = {{ large = 0.4 }}\n"
    ));
    let spec = s.rough.clone().unwrap();
    let spin = granular_edmd::effects::rough::Spin::Thermal {
        temperature: 1.0,
        seed: s.seed,
    };
    let rule = granular_edmd::effects::Rough::with_lines(
        granular_edmd::effects::Tc::new(0.9, 1e-4, s.n()),
        spec.beta,
        vec![0.5, 0.4],
        spin,
        granular_edmd::effects::rough::LineSpin::Thermal { seed: s.seed },
    );
    let lines = granular_edmd::effects::Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        granular_edmd::effects::dynamics_rng(s.seed),
    );
    let fx = granular_edmd::run::Effects {
        rule,
        baths: lines,
        flight: granular_edmd::effects::Ballistic,
        boundary: granular_edmd::effects::Periodic,
    };
    let sys = granular_edmd::run::build_system_with(&s, fx).unwrap();
    let (fast, reference) = fast_against_reference(sys, 10_000);
    assert_eq!(fast.sys.rule.omega(), reference.sys.rule.omega());
}

/// A rough run stopped half-way with a checkpoint and resumed ends in the straight
/// run's state, spins included (they are part of the checkpoint).
#[test]
fn a_rough_run_restarts_bit_identically() {
    let s = scene(&format!("{GAS}[rough]\nbeta = 0.2\n"));
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let rest = stop_and_resume(&s, 30_000, "rough");
    assert_eq!(straight.final_particles, rest.final_particles);
    assert_eq!(
        straight.summary.rotational_temperature_by_species,
        rest.summary.rotational_temperature_by_species
    );
    assert_eq!(
        straight.summary.energy.collision_loss.to_bits(),
        rest.summary.energy.collision_loss.to_bits()
    );
}

/// The dilute rough gas against the Boltzmann equation: a rule with β of the wrong sign
/// (+0.5 run, −0.5 predicted) fails it. The true rule passing the check is the quick
/// suite's own row (`validation::quick_rough`, 48 replicas), not run twice; the wrong
/// sign needs fewer: with 8 replicas (SE about √6 times the quick suite's) the ratio
/// misses by about 0.5, ten times the tolerance.
#[test]
fn boltzmann_check_catches_beta_with_the_wrong_sign() {
    use granular_edmd::studies::validate::{Size, boltzmann_check};
    let size = Size {
        replicas: 8,
        ..Size::quick()
    };
    let bad = boltzmann_check(0.95, 0.5, -0.5, size);
    assert!(!bad.pass, "{bad:?}");
    assert!(
        (bad.measured - bad.theory).abs() > 5.0 * bad.tolerance,
        "the wrong sign must miss by far: {bad:?}"
    );
}

/// The mean-field coefficients against the Monte Carlo average of the rule at one state,
/// and a wrong η (the 3D `2q/(1+q)` denominator missing its factor) caught by it.
#[test]
fn mean_field_rates_match_monte_carlo_and_catch_a_wrong_eta() {
    use granular_edmd::theory::rough::{RoughCooling, monte_carlo_rates};
    let (r, beta, q) = (0.9, 0.2, 0.5);
    let co = RoughCooling::new(r, beta, q);
    let (a, b) = co.rates(1.0, 0.4);
    let (ma, mb) = monte_carlo_rates(r, beta, q, 1.0, 0.4, 200_000, 3);
    // 4.5 SE: false-alarm rate 7e-6 each.
    assert!((ma.mean - a).abs() < 4.5 * ma.se, "{ma:?} vs {a}");
    assert!((mb.mean - b).abs() < 4.5 * mb.se, "{mb:?} vs {b}");
    // η twice as large (q(1+β)/(1+q)) is what a wrong derivation would give.
    let eta = q * (1.0 + beta) / (1.0 + q);
    let wrong_b = eta * eta / q;
    let wrong = -(0.5 * (1.0 - r * r) + eta * (1.0 - eta)) + wrong_b * 0.4;
    assert!((ma.mean - wrong).abs() > 4.5 * ma.se);
}

/// Spins at the bath lines: with β = −1 collisions never touch the spins, so with
/// `line_spin = "thermal"` every spin is the draw of the last line the disk met, and two
/// lines at T = 1.5 leave `⟨I ω²⟩ = 1.5` (1296 independent Gaussians, relative variance
/// 2: 4.5 SE, false-alarm rate 7e-6) with the energy budget closed; with `"keep"` the
/// spins stay at zero.
#[test]
fn bath_lines_redraw_the_spins_at_their_temperature() {
    let text = |line_spin: &str| {
        format!(
            "version = 1\nseed = 8\n[box]\nlx = 160.0\nly = 160.0\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 1296\n\
             [collisions]\nrestitution = 0.9\n[baths]\nreset_distance = 2.0\n[[baths.line]]\nz = 30.0\ntemperature = 1.5\n\
             [[baths.line]]\nz = 110.0\ntemperature = 1.5\n[rough]\nbeta = -1.0\nspin = \"zero\"\nline_spin = \"{line_spin}\"\n\
             [run]\nwarmup_collisions = 0\ncollisions = 300000\n"
        )
    };
    let run = |t: &str| {
        run_scene(
            &scene(&text(t)),
            RunOptions::default(),
            &mut Control::none(),
        )
        .unwrap()
    };
    let out = run("thermal");
    assert!(
        out.summary.energy.relative_residual < 1e-10,
        "{:?}",
        out.summary.energy
    );
    let trot = out.summary.rotational_temperature_by_species["disk"];
    let se = 1.5 * (2.0f64 / 1296.0).sqrt();
    assert!(
        (trot - 1.5).abs() < 4.5 * se,
        "T_rot {trot}, expected 1.5 ± {se}"
    );
    let keep = run("keep");
    assert_eq!(keep.summary.rotational_temperature_by_species["disk"], 0.0);
    // The spins do not feed back with β = −1: same translational history.
    assert_eq!(keep.final_particles, out.final_particles);
}

/// Rough disks between walls under gravity: a wall contact is frictionless (the spin is
/// kept); the energy budget closes with the rotational energy in it, and a run stopped
/// half-way and resumed ends bit for bit where the straight run ends.
#[test]
fn rough_disks_between_walls_keep_the_budget_and_restart() {
    let s = scene(
        "version = 1\nseed = 12\n[box]\nlx = 40.0\nly = 60.0\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 120\n\
         [collisions]\nrestitution = 0.9\n[walls.z]\nlow = { kind = \"thermal\", temperature = 2.0 }\nhigh = { kind = \"hard\", restitution = 0.8 }\n\
         [gravity]\ng = [0.0, -0.05]\n[rough]\nbeta = 0.4\n[run]\nwarmup_collisions = 0\ncollisions = 60000\n",
    );
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    assert!(
        straight.summary.energy.relative_residual < 1e-10,
        "{:?}",
        straight.summary.energy
    );
    assert!(straight.summary.wall_contacts > 0);
    assert!(straight.summary.rot_temperature_by_species["disk"].mean > 0.0);
    let resumed = stop_and_resume(&s, 30_000, "rough-walls");
    assert_eq!(straight.final_particles, resumed.final_particles);
}

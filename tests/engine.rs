//! Engine-level exact properties: determinism, the energy budget, momentum
//! conservation, slab conservation under the reflecting sign rule. All runs use the
//! state checker after every physical event.

use granular_edmd::core::engine::{Control, Engine, NoObserver, Stop};
use granular_edmd::effects::{Constant, Lines, NoBaths, dynamics_rng};
use granular_edmd::io::scene::{Checker, Scene};
use granular_edmd::run::{RunOptions, build_system, run_scene};

fn paper_scene(r: f64, sign: &str, extra: &str) -> Scene {
    let text = format!(
        r#"
version = 1
seed = 42
[box]
lx = 160.0
ly = 160.0
[[species]]
name = "small"
radius = 1.0
count = 1176
[[species]]
name = "large"
radius = 2.0
count = 120
[collisions]
restitution = {r}
[baths]
sign = "{sign}"
[[baths.line]]
z = 30.0
temperature = 3.0
[[baths.line]]
z = 110.0
temperature = 1.0
[run]
checker = "local"
{extra}
"#
    );
    Scene::from_toml(&text, "test").unwrap()
}

fn strip_timing(mut v: serde_json::Value) -> serde_json::Value {
    for k in [
        "wall_seconds",
        "cpu_seconds",
        "collisions_per_cpu_second",
        "collisions_per_second",
        "events_per_second",
        "sampling_seconds",
        "commit",
    ] {
        v.as_object_mut().unwrap().remove(k);
    }
    v
}

#[test]
fn same_scene_and_seed_give_bit_identical_results() {
    let s = paper_scene(
        0.9,
        "random",
        "warmup_collisions = 20000\ncollisions = 60000",
    );
    let a = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let b = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let ja = strip_timing(serde_json::to_value(&a.summary).unwrap());
    let jb = strip_timing(serde_json::to_value(&b.summary).unwrap());
    assert_eq!(ja.to_string(), jb.to_string());
    assert_eq!(a.final_particles, b.final_particles);
    let c = run_scene(
        &s,
        RunOptions {
            seed: Some(43),
            ..Default::default()
        },
        &mut Control::none(),
    )
    .unwrap();
    assert_ne!(a.final_particles, c.final_particles, "the seed must matter");
}

#[test]
fn energy_budget_closes_to_round_off() {
    // The energy budget: bath input − collision loss = ΔE_kin to 1e-9 relative (to the larger of the
    // kinetic energy and the gross energy flux). Exact identity: no statistics.
    for sign in ["random", "minus", "plus"] {
        let s = paper_scene(0.9, sign, "collisions = 150000");
        let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
        let e = out.summary.energy;
        assert!(e.bath_input > 0.0 && e.collision_loss > 0.0);
        assert!(e.relative_residual < 1e-9, "{sign}: {e:?}");
        // The baths both inject and remove energy; the two add up to the net input.
        assert!(
            e.bath_injected > 0.0 && e.bath_removed > 0.0,
            "{sign}: {e:?}"
        );
        let net = e.bath_injected - e.bath_removed;
        assert!(
            (net - e.bath_input).abs() <= 1e-12 * e.bath_injected,
            "{sign}: {e:?}"
        );
    }
}

#[test]
fn momentum_is_conserved_without_baths() {
    let mut s = paper_scene(0.8, "random", "collisions = 200000");
    s.lines.clear();
    let sys = build_system(&s, Constant(0.8), NoBaths).unwrap();
    let p0 = sys.momentum();
    let scale: f64 = sys
        .p
        .iter()
        .map(|q| s.species[q.species as usize].mass * (q.v[0].abs() + q.v[1].abs()))
        .sum();
    let mut eng = Engine::new(sys, Checker::Local);
    eng.run(
        Stop {
            collisions: 200_000,
            time: None,
        },
        &mut NoObserver,
        &mut Control::none(),
    )
    .unwrap();
    let p1 = eng.sys.momentum();
    for k in 0..2 {
        // Round-off: each collision adds ~1e-16 of the momentum scale, random-walk.
        assert!((p1[k] - p0[k]).abs() < 1e-11 * scale, "{p0:?} -> {p1:?}");
    }
    eng.check_all().unwrap();
}

#[test]
fn always_minus_conserves_each_slab() {
    let s = paper_scene(0.9, "minus", "");
    let lines = Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        dynamics_rng(s.seed),
    );
    let sys = build_system(&s, Constant(0.9), lines).unwrap();
    let in_middle = |y: f64| y > 30.0 && y < 110.0;
    let before = sys.p.iter().filter(|q| in_middle(q.x[1])).count();
    let mut eng = Engine::new(sys, Checker::Local);
    for chunk in 1..=10 {
        eng.run(
            Stop {
                collisions: chunk * 20_000,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .unwrap();
        let now = eng.now;
        let count = (0..eng.sys.n())
            .filter(|&i| {
                let y = granular_edmd::core::system::wrap(eng.sys.position_at(i, now)[1], 160.0);
                in_middle(y)
            })
            .count();
        assert_eq!(
            count,
            before,
            "slab population changed after {} collisions",
            chunk * 20_000
        );
    }
    assert!(eng.counts.line_crossings > 1000);
}

/// The lines' own accounts: with no warm-up, the energies the two lines injected add up
/// to the budget's bath input (the same terms, split by line), the hot line (T = 3) gives
/// the gas energy and the cold one (T = 1) takes it, and the power per unit length is the
/// energy over the run time and the box width.
#[test]
fn each_line_books_its_own_power() {
    let s = paper_scene(0.9, "random", "warmup_collisions = 0\ncollisions = 150000");
    let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let lp = &out.summary.line_power;
    assert_eq!(lp.len(), 2);
    let total: f64 = lp.iter().map(|l| l.energy).sum();
    let e = &out.summary.energy;
    assert!(
        (total - e.bath_input).abs() <= 1e-10 * e.bath_injected,
        "{lp:?} vs {e:?}"
    );
    assert_eq!((lp[0].z, lp[0].temperature), (30.0, 3.0));
    assert!(lp[0].energy > 0.0 && lp[1].energy < lp[0].energy, "{lp:?}");
    let dt = out.summary.sim_time;
    for l in lp {
        assert!(
            (l.power_per_length - l.energy / (dt * 160.0)).abs() <= 1e-12 * l.energy.abs() / dt
        );
    }
}

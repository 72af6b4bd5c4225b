//! Numerical hard cases: grazing contacts, round-off overlaps, inelastic
//! collapse, extreme ratios, degenerate states, and random scenes, each run with the
//! state checker after every physical event.

use granular_edmd::core::engine::{Control, Engine, NoObserver, Physical, Stop, StopReason};
use granular_edmd::core::system::{Particle, System};
use granular_edmd::effects::{
    Baths, Constant, Elastic, Lines, NoBaths, PairRule, Tc, dynamics_rng,
};
use granular_edmd::error::RunError;
use granular_edmd::io::scene::{BathLine, Checker, Scene, SignMode};
use granular_edmd::observe::EventLog;
use granular_edmd::run::{RunOptions, run_scene};
use proptest::prelude::*;

fn disk(x: [f64; 2], v: [f64; 2], radius: f64, species: u32) -> Particle {
    Particle {
        x,
        v,
        t: 0.0,
        radius,
        count: 0,
        species,
        mass: 1.0,
    }
}

fn engine<P: PairRule, B: Baths>(
    p: Vec<Particle>,
    l: [f64; 2],
    mass: Vec<f64>,
    rule: P,
    baths: B,
) -> Engine<P, B> {
    Engine::new(System::new(p, l, mass, rule, baths), Checker::Full)
}

fn collisions_of<P: PairRule, B: Baths>(e: &mut Engine<P, B>, max_events: usize) -> Vec<Physical> {
    let mut log = EventLog::default();
    for _ in 0..max_events {
        if e.step(&mut log).is_err() {
            break;
        }
    }
    log.events
}

#[test]
fn grazing_contacts_within_1e12_of_the_contact_distance() {
    // Two unit disks (σ = 2), 10 apart along x, closing at speed 1, impact parameter
    // h = σ ∓ δ. Exact: collision iff h < σ, at t = 10 − √(σ² − h²) (measured from
    // the start; the reference time here is exact in binary).
    for k in 30..=42 {
        let delta = 2f64.powi(-k); // 9e-10 … 2e-13: exactly representable
        for (h, hits) in [(2.0 - delta, true), (2.0 + delta, false)] {
            let p = vec![
                disk([10.0, 20.0], [0.0, 0.0], 1.0, 0),
                disk([20.0, 20.0 + h], [-1.0, 0.0], 1.0, 0),
            ];
            let mut e = engine(p, [40.0, 40.0], vec![1.0], Elastic, NoBaths);
            let ev = collisions_of(&mut e, 200);
            let first = ev.iter().find_map(|x| match x {
                Physical::Collision { t, .. } => Some(*t),
                _ => None,
            });
            if hits {
                let exact = 10.0 - (4.0 - h * h).sqrt();
                let t = first.unwrap_or_else(|| panic!("missed the collision at δ = {delta:e}"));
                // Time error: the √ of a cancelling difference loses digits (§1.2); 1e-9 absolute.
                assert!(
                    (t - exact).abs() < 1e-9,
                    "δ = {delta:e}: t = {t}, exact {exact}"
                );
            } else {
                assert!(
                    first.is_none(),
                    "collision that should not happen at δ = {delta:e}"
                );
            }
        }
    }
}

#[test]
fn round_off_overlaps_collide_now_if_approaching_and_never_if_separating() {
    for rel in [1e-15, 1e-13, 1e-11, 1e-9] {
        let d = 2.0 * (1.0 - rel);
        // Approaching: collide at t = 0, then separate for good.
        let p = vec![
            disk([10.0, 20.0], [0.5, 0.1], 1.0, 0),
            disk([10.0 + d, 20.0], [-0.5, 0.0], 1.0, 0),
        ];
        let mut e = engine(p, [40.0, 40.0], vec![1.0], Constant(0.9), NoBaths);
        let ev = collisions_of(&mut e, 400);
        match ev.first() {
            Some(Physical::Collision { t, .. }) => assert_eq!(*t, 0.0, "rel {rel:e}"),
            other => panic!("rel {rel:e}: first event {other:?}"),
        }
        // Separating: no collision until they meet again through the periodic boundary,
        // 38 apart at relative speed 1, at t = 36.
        let p = vec![
            disk([10.0, 20.0], [-0.5, 0.0], 1.0, 0),
            disk([10.0 + d, 20.0], [0.5, 0.0], 1.0, 0),
        ];
        let mut e = engine(p, [40.0, 40.0], vec![1.0], Constant(0.9), NoBaths);
        let mut log = EventLog::default();
        let mut last = 0.0;
        while e.next_event().1 < 35.0 {
            e.step(&mut log).unwrap();
            assert!(e.now >= last, "time went backwards");
            last = e.now;
        }
        assert!(
            log.events.is_empty(),
            "rel {rel:e}: {:?}",
            log.events.first()
        );
        while log.events.is_empty() {
            e.step(&mut log).unwrap();
        }
        let meet = 38.0 - d;
        assert!(
            matches!(log.events[..], [Physical::Collision { t, .. }] if (t - meet).abs() < 1e-12),
            "{:?}",
            log.events
        );
    }
}

fn collapse_expected<P: PairRule, B: Baths>(mut e: Engine<P, B>, budget: u64) -> RunError {
    let r = e.run(
        Stop {
            collisions: budget,
            time: None,
        },
        &mut NoObserver,
        &mut Control::none(),
    );
    match r {
        Err(err @ RunError::Collapse { .. }) => err,
        other => panic!("expected a collapse error within {budget} collisions, got {other:?}"),
    }
}

fn column(n: usize, seed: u64) -> Vec<Particle> {
    // A 1D-like column: disks on one vertical line, vertical velocities only.
    let mut s = seed;
    (0..n)
        .map(|k| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            disk([10.0, 1.0 + 3.0 * k as f64], [0.0, v], 1.0, 0)
        })
        .collect()
}

#[test]
fn inelastic_collapse_is_an_error_without_tc_and_runs_with_it() {
    // 1D-like column, r = 0.1: collapses (McNamara & Young 1992: 1D collapse below
    // r ≈ 0.07 for three bodies, at larger r for more).
    let err = collapse_expected(
        engine(
            column(30, 1),
            [20.0, 90.0],
            vec![1.0],
            Constant(0.1),
            NoBaths,
        ),
        20_000_000,
    );
    let msg = err.to_string();
    assert!(
        msg.contains("particles involved") && msg.contains("event") && msg.contains("time"),
        "{msg}"
    );
    // With the TC model the same column runs to the collision target with finite energy.
    let mut e = engine(
        column(30, 1),
        [20.0, 90.0],
        vec![1.0],
        Tc::new(0.1, 1e-4, 30),
        NoBaths,
    );
    let r = e
        .run(
            Stop {
                collisions: 200_000,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .unwrap();
    // The column either reaches the target or cools to co-moving rest (then nothing
    // collides any more, and the run says so).
    assert!(
        matches!(r, StopReason::Collisions | StopReason::NoCollisions),
        "{r:?}"
    );
    assert!(
        e.sys.tally.collisions > 10_000,
        "{}",
        e.sys.tally.collisions
    );
    assert!(e.sys.kinetic_energy().is_finite());

    // Dense strongly inelastic gas, ν = 0.5, r = 0.2, no TC: collapse error.
    let text = |tc: &str| {
        format!(
            "version = 1\nseed = 3\n[box]\nlx = 50.0\nly = 50.0\n[[species]]\nname = \"s\"\nradius = 1.0\ncount = 398\n[collisions]\nrestitution = 0.2\n{tc}\n[init]\nplacement = \"lattice\"\n[run]\ncollisions = 20000000\n"
        )
    };
    let s = Scene::from_toml(&text(""), "dense").unwrap();
    let res = run_scene(&s, RunOptions::default(), &mut Control::none());
    assert!(
        matches!(res, Err(RunError::Collapse { .. })),
        "{:?}",
        res.err()
    );
    let s = Scene::from_toml(&text("tc = 1e-4"), "dense").unwrap();
    let out = run_scene(
        &s,
        RunOptions {
            collisions: Some(300_000),
            ..Default::default()
        },
        &mut Control::none(),
    )
    .unwrap();
    assert!(out.summary.energy.r#final.is_finite() && out.summary.energy.relative_residual < 1e-9);
}

fn run_checked(text: &str, collisions: u64) -> granular_edmd::run::RunOutput {
    let s = Scene::from_toml(text, "hard").unwrap();
    let out = run_scene(
        &s,
        RunOptions {
            collisions: Some(collisions),
            ..Default::default()
        },
        &mut Control::none(),
    )
    .unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert!(
        out.summary.energy.relative_residual < 1e-9,
        "{:?}",
        out.summary.energy
    );
    out
}

const BATHS: &str = "[baths]\nsign = \"random\"\n[[baths.line]]\nz = 10.0\ntemperature = T2\n[[baths.line]]\nz = 30.0\ntemperature = 1.0\n";

#[test]
fn extreme_ratios_stay_finite_and_closed() {
    let two = |r1: f64, r2: f64, m2: f64, extra: &str| {
        format!(
            "version = 1\nseed = 9\n[box]\nlx = 40.0\nly = 40.0\n[[species]]\nname = \"a\"\nradius = {r1}\nmass = 1.0\ncount = 40\n[[species]]\nname = \"b\"\nradius = {r2}\nmass = {m2}\ncount = 4\n[collisions]\nrestitution = 0.9\n[run]\nchecker = \"local\"\n{extra}"
        )
    };
    // Temperature ratios 100 and 1e4.
    for t2 in ["100.0", "10000.0"] {
        run_checked(&two(1.0, 2.0, 8.0, &BATHS.replace("T2", t2)), 50_000);
    }
    // Mass ratio 1:1000; size ratio 1:10 (on a two-level grid).
    run_checked(&two(1.0, 1.0, 1000.0, &BATHS.replace("T2", "2.0")), 50_000);
    let out = run_checked(
        &format!(
            "version = 1\nseed = 2\n[box]\nlx = 130.0\nly = 130.0\n[[species]]\nname = \"a\"\nradius = 1.0\ncount = 400\n[[species]]\nname = \"b\"\nradius = 10.0\ncount = 6\n[collisions]\nrestitution = 0.9\n[run]\nchecker = \"local\"\n{}",
            BATHS.replace("T2", "2.0").replace("z = 30.0", "z = 70.0")
        ),
        50_000,
    );
    // A two-level grid: coarse cells no smaller than the largest contact distance (20),
    // fine ones no smaller than the small–small one (2).
    let coarse = out
        .summary
        .coarse_cells
        .expect("size ratio 10 runs on two levels");
    assert!(coarse.cells[0] >= 4 && coarse.cells[0] as f64 * 20.0 <= 130.0);
    assert_eq!(
        out.summary.cells[0],
        coarse.cells[0] * coarse.fine_per_coarse
    );
    assert!(out.summary.cells[0] as f64 * 2.0 <= 130.0);
    // ν = 0.001 (dilute, long flights) and ν = 0.8 (dense, lattice start).
    run_checked(
        "version = 1\n[box]\nlx = 560.0\nly = 560.0\n[[species]]\nname = \"a\"\nradius = 1.0\ncount = 100\n[run]\nchecker = \"local\"\n",
        2_000,
    );
    // 120 disks on a 10 × 12 triangular lattice of spacing 2.13: ν = 0.7996.
    run_checked(
        "version = 1\n[box]\nlx = 21.3\nly = 22.135\n[[species]]\nname = \"a\"\nradius = 1.0\ncount = 120\n[init]\nplacement = \"lattice\"\n[run]\nchecker = \"local\"\n",
        50_000,
    );
}

#[test]
fn degenerate_states() {
    let lines = |sign| {
        Lines::new(
            vec![
                BathLine {
                    z: 10.0,
                    temperature: 1.0,
                    sign,
                },
                BathLine {
                    z: 30.0,
                    temperature: 2.0,
                    sign,
                },
            ],
            40.0,
            2.0,
            dynamics_rng(4),
        )
    };
    // A particle at rest exactly on a bath line, hit by another: reset gives it a speed.
    let p = vec![
        disk([20.0, 10.0], [0.0, 0.0], 1.0, 0),
        disk([20.0, 16.0], [0.0, -1.0], 1.0, 0),
    ];
    let mut e = engine(p, [40.0, 40.0], vec![1.0], Elastic, lines(SignMode::Random));
    let ev = collisions_of(&mut e, 2000);
    assert!(ev.iter().any(|x| matches!(x, Physical::Collision { .. })));
    assert!(ev.iter().any(|x| matches!(x, Physical::Line { .. })));
    e.check_all().unwrap();
    // Particles exactly on cell boundaries, on a line, at 0 and just below l.
    let l = 40.0f64;
    let p = vec![
        disk([0.0, 0.0], [0.3, 0.7], 1.0, 0),
        disk([l.next_down(), 20.0], [0.5, -0.2], 1.0, 0),
        disk([20.0, l.next_down()], [-0.1, 0.9], 1.0, 0),
        disk([l / 3.0, 30.0], [0.0, 1.0], 1.0, 0), // on a line and a cell boundary, moving away
        disk([26.0, 30.0], [0.2, -1.0], 1.0, 0),   // on a line, moving across it
    ];
    let mut e = engine(p, [l, l], vec![1.0], Constant(0.8), lines(SignMode::Minus));
    let ev = collisions_of(&mut e, 5000);
    assert!(!ev.is_empty());
    e.check_all().unwrap();
    // All particles with equal velocities: nothing ever collides; the run says so.
    let p: Vec<Particle> = (0..20)
        .map(|k| {
            disk(
                [2.0 + 3.0 * (k % 10) as f64, 5.0 + 8.0 * (k / 10) as f64],
                [0.3, 0.4],
                1.0,
                0,
            )
        })
        .collect();
    let mut e = Engine::new(
        System::new(p, [40.0, 40.0], vec![1.0], Elastic, NoBaths),
        Checker::Local,
    );
    let r = e
        .run(
            Stop {
                collisions: 10,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .unwrap();
    assert_eq!(r, StopReason::NoCollisions);
    // N = 1 (no collisions, only crossings) and N = 2 through the scene path.
    let one = "version = 1\n[box]\nlx = 10.0\nly = 10.0\n[[species]]\nname = \"a\"\nradius = 1.0\ncount = 1\n[baths]\n[[baths.line]]\nz = 5.0\ntemperature = 1.0\n";
    let s = Scene::from_toml(one, "one").unwrap();
    let o = run_scene(
        &s,
        RunOptions {
            collisions: Some(5),
            ..Default::default()
        },
        &mut Control::none(),
    )
    .unwrap();
    assert_eq!(o.summary.stop_reason, StopReason::NoCollisions);
    assert!(o.summary.event_counts.line_crossings > 0);
    run_checked(&one.replace("count = 1", "count = 2"), 1000);
}

#[derive(Debug, Clone)]
struct RandomScene {
    toml: String,
    baths: bool,
}

fn random_scene() -> impl Strategy<Value = RandomScene> {
    (
        2usize..=60,
        prop::collection::vec((0.5f64..3.0, 0.1f64..10.0), 1..=3),
        0.01f64..0.35,
        0.0f64..=1.0,
        prop::option::of(1e-4f64..1e-2),
        prop::option::of((0usize..3, 0.5f64..5.0, 0usize..3)),
        any::<u64>(),
    )
        .prop_map(|(n, sp, nu, r, tc, baths, seed)| {
            let ns = sp.len();
            let mut body = String::new();
            let mut area = 0.0;
            for (k, (rad, m)) in sp.iter().enumerate() {
                let count = (n / ns).max(1);
                area += count as f64 * std::f64::consts::PI * rad * rad;
                body += &format!("[[species]]\nname = \"s{k}\"\nradius = {rad}\nmass = {m}\ncount = {count}\n");
            }
            let rmax = sp.iter().map(|x| x.0).fold(0.0, f64::max);
            let l = (area / nu).sqrt().max(8.0 * rmax + 1.0);
            // Without TC keep r ≥ 0.3: below that a few disks may collapse for real.
            let r = if tc.is_some() { r } else { 0.3 + 0.7 * r };
            let mut t = format!("version = 1\nseed = {}\n[box]\nlx = {l}\nly = {l}\n{body}[collisions]\nrestitution = {r}\n", seed % 1_000_000);
            if let Some(tc) = tc {
                t += &format!("tc = {tc}\n");
            }
            let has_baths = baths.is_some();
            if let Some((sign, t2, sign2)) = baths {
                let names = ["random", "minus", "plus"];
                t += &format!(
                    "[baths]\nsign = \"{}\"\nreset_distance = {}\n[[baths.line]]\nz = {}\ntemperature = {t2}\n[[baths.line]]\nz = {}\ntemperature = 1.0\nsign = \"{}\"\n",
                    names[sign], rmax, 0.1 * l, 0.6 * l, names[sign2]
                );
            }
            t += "[init]\nplacement = \"random\"\n";
            RandomScene { toml: t, baths: has_baths }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn random_scenes_stay_consistent(rs in random_scene()) {
        let scene = Scene::from_toml(&rs.toml, "random").unwrap();
        let mut scene = scene;
        scene.checker = Checker::Full;
        let lines = Lines::new(scene.lines.clone(), scene.box_l[1], scene.reset_distance, dynamics_rng(scene.seed));
        let sys = granular_edmd::run::build_system(&scene, Constant(scene.restitution), lines).unwrap();
        let (e0, p0) = (sys.kinetic_energy(), sys.momentum());
        let ps: f64 = sys.p.iter().map(|q| sys.mass[q.species as usize] * (q.v[0].abs() + q.v[1].abs())).sum::<f64>().max(1e-300);
        let mut e = Engine::new(sys, Checker::Full);
        let mut log = EventLog::default();
        let mut last = f64::NEG_INFINITY;
        for _ in 0..3000 {
            e.step(&mut log).map_err(|err| TestCaseError::fail(format!("{err}\n{}", rs.toml)))?;
            let t = e.time();
            prop_assert!(t >= last, "time went backwards: {} < {}", t, last);
            last = t;
        }
        let s = &e.sys;
        let residual = (s.kinetic_energy() - e0) - (s.tally.bath_input.value() - s.tally.collision_loss.value());
        let scale = e0.max(s.tally.gross_flux.value()).max(1e-300);
        prop_assert!(residual.abs() <= 1e-9 * scale, "budget residual {}", residual);
        if !rs.baths {
            // Round-off bound relative to the initial momentum scale Σ m|v|.
            let p1 = s.momentum();
            prop_assert!((p1[0] - p0[0]).abs() < 1e-11 * ps && (p1[1] - p0[1]).abs() < 1e-11 * ps);
        }
    }
}

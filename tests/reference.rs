//! The fast engine against the brute-force reference engine, event by event and bit
//! for bit (times and participants), with and without baths, over at least 10⁴ events;
//! one grid for the paper's size ratio 2 and equal disks, a mixture's two-level grid for
//! size ratio 5.

use crate::common;

use common::same_event;
use granular_edmd::core::engine::{Engine, NoObserver};
use granular_edmd::core::reference::Reference;
use granular_edmd::effects::{
    Baths, Constant, Elastic, Lines, NoBaths, PairRule, Tc, dynamics_rng,
};
use granular_edmd::io::scene::{Checker, Scene};
use granular_edmd::observe::EventLog;
use granular_edmd::run::build_system;

fn scene(extra: &str, n_small: usize, n_large: usize, l: f64, seed: u64) -> Scene {
    scene_q(extra, n_small, n_large, 2.0, l, seed)
}

/// Small disks of radius 1 and large ones of radius `rl`.
fn scene_q(extra: &str, n_small: usize, n_large: usize, rl: f64, l: f64, seed: u64) -> Scene {
    let large = if n_large == 0 {
        String::new()
    } else {
        format!("[[species]]\nname = \"large\"\nradius = {rl}\ncount = {n_large}")
    };
    let text = format!(
        r#"
version = 1
seed = {seed}
[box]
lx = {l}
ly = {l}
[[species]]
name = "small"
radius = 1.0
count = {n_small}
{large}
{extra}
"#
    );
    Scene::from_toml(&text, "ref").unwrap()
}

const BATHS: &str = r#"
[collisions]
restitution = 0.9
[baths]
sign = "random"
[[baths.line]]
z = 5.0
temperature = 2.0
[[baths.line]]
z = 17.0
temperature = 1.0
sign = "minus"
"#;

/// `two_level`: whether the scene runs on a mixture's two-level grid.
fn compare<P: PairRule + Clone, B: Baths + Clone>(
    scene: &Scene,
    rule: P,
    baths: B,
    events: usize,
    two_level: bool,
) {
    let sys = build_system(scene, rule, baths).unwrap();
    let mut reference = Reference::new(sys.clone());
    let mut fast = Engine::new(sys, Checker::Local);
    assert_eq!(
        fast.coarse_grid().is_some(),
        two_level,
        "the grid this test means to run"
    );
    // Rebase often so that rebasing is part of what is compared.
    fast.rebase_every = 997;
    reference.rebase_every = 997;
    let mut log = EventLog::default();
    let mut k = 0;
    while log.events.len() < events {
        fast.step(&mut log).unwrap();
        k += 1;
        assert!(k < 100 * events, "fast engine makes no progress");
    }
    for (n, e) in log.events.iter().enumerate() {
        let r = reference
            .step(&mut NoObserver)
            .unwrap()
            .expect("reference ran out of events");
        assert!(
            same_event(e, &r),
            "event {n}: fast engine {e:?}, reference {r:?}"
        );
    }
    assert_eq!(fast.sys.p, reference.sys.p, "final states differ");
    assert_eq!(
        fast.sys.tally.collision_loss.value().to_bits(),
        reference.sys.tally.collision_loss.value().to_bits()
    );
}

#[test]
fn elastic_binary_mixture_matches_reference() {
    let s = scene("", 18, 4, 22.0, 7);
    compare(&s, Elastic, NoBaths, 10_000, false);
}

#[test]
fn elastic_equal_disks_match_reference() {
    // One grid.
    let s = scene("", 24, 0, 20.0, 13);
    compare(&s, Elastic, NoBaths, 10_000, false);
}

#[test]
fn inelastic_with_baths_matches_reference() {
    let s = scene(BATHS, 18, 4, 22.0, 11);
    let lines = Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        dynamics_rng(s.seed),
    );
    compare(&s, Constant(0.9), lines, 10_000, false);
}

#[test]
fn tc_model_with_baths_matches_reference() {
    let s = scene(BATHS, 30, 3, 24.0, 3);
    let lines = Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        dynamics_rng(s.seed),
    );
    compare(&s, Tc::new(0.5, 0.05, s.n()), lines, 10_000, false);
}

#[test]
fn dilute_long_flights_match_reference() {
    // Few disks in a large box: flights cross many cells and wrap the box.
    let s = scene("", 6, 2, 60.0, 5);
    compare(&s, Elastic, NoBaths, 10_000, false);
}

#[test]
fn size_ratio_5_on_two_levels_matches_reference() {
    // Small–small pairs on fine cells, pairs with a large disk on coarse ones.
    let s = scene_q("", 60, 2, 5.0, 44.0, 17);
    compare(&s, Elastic, NoBaths, 10_000, true);
}

#[test]
fn size_ratio_5_on_two_levels_with_baths_matches_reference() {
    let s = scene_q(BATHS, 60, 2, 5.0, 44.0, 19);
    let lines = Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        dynamics_rng(s.seed),
    );
    compare(&s, Constant(0.9), lines, 10_000, true);
}

//! The fast engine against the brute-force reference engine, event by event and bit
//! for bit (times and participants), with and without baths, over at least 10⁴ events.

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
[[species]]
name = "large"
radius = 2.0
count = {n_large}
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

fn compare<P: PairRule + Clone, B: Baths + Clone>(scene: &Scene, rule: P, baths: B, events: usize) {
    let sys = build_system(scene, rule, baths).unwrap();
    let mut reference = Reference::new(sys.clone());
    let mut fast = Engine::new(sys, Checker::Local);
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
    compare(&s, Elastic, NoBaths, 10_000);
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
    compare(&s, Constant(0.9), lines, 10_000);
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
    compare(&s, Tc::new(0.5, 0.05, s.n()), lines, 10_000);
}

#[test]
fn dilute_long_flights_match_reference() {
    // Few disks in a large box: flights cross many cells and wrap the box.
    let s = scene("", 6, 2, 60.0, 5);
    compare(&s, Elastic, NoBaths, 10_000);
}

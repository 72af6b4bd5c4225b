//! The sheared box (Lees–Edwards): the fast engine against the reference engine event
//! by event, and the exact identities of PHYSICS-SHEAR.md §2 to round-off.

use crate::common;

use common::fast_against_reference;
use granular_edmd::effects::{Ballistic, Constant, Elastic, LeesEdwards, NoBaths, PairRule};
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{Effects, build_system_with};

fn gas(n_small: usize, n_large: usize, l: [f64; 2], seed: u64) -> Scene {
    let large = if n_large == 0 {
        String::new()
    } else {
        format!("[[species]]\nname = \"large\"\nradius = 2.0\nmass = 8.0\ncount = {n_large}")
    };
    let text = format!(
        "version = 1\nseed = {seed}\n[box]\nlx = {}\nly = {}\n[[species]]\nname = \"small\"\nradius = 1.0\ncount = {n_small}\n{large}\n",
        l[0], l[1]
    );
    Scene::from_toml(&text, "shear").unwrap()
}

fn sheared<P: PairRule + Clone>(
    s: &Scene,
    rule: P,
    rate: f64,
) -> granular_edmd::core::system::System<P, NoBaths, Ballistic, LeesEdwards> {
    let fx = Effects {
        rule,
        baths: NoBaths,
        flight: Ballistic,
        boundary: LeesEdwards::new(rate, s.box_l, 0.0),
    };
    build_system_with(s, fx).unwrap()
}

/// Elastic equal disks at a strong shear (the rows slide past each other by many box
/// lengths between a disk's events): every event the same as the brute-force engine's.
#[test]
fn sheared_elastic_disks_match_the_reference_engine() {
    let s = gas(24, 0, [40.0, 30.0], 11);
    let (fast, _) = fast_against_reference(sheared(&s, Elastic, 1.0), 10_000);
    assert!(
        fast.sys.tally.crossings > 100,
        "{}",
        fast.sys.tally.crossings
    );
}

/// The paper's mixture, inelastic, sheared: the same, event by event.
#[test]
fn a_sheared_inelastic_mixture_matches_the_reference_engine() {
    let s = gas(30, 6, [30.0, 26.0], 12);
    let (fast, _) = fast_against_reference(sheared(&s, Constant(0.9), 0.2), 10_000);
    assert!(fast.sys.tally.crossings > 100);
}

/// Two disks creeping towards the sliding plane from either side while the rows slide by
/// fifty box lengths: the pair meets an image far from the one nearest at the start,
/// with no other event between to correct a prediction made on the nearest image alone;
/// then they cross the box and meet again through the other row image. Two broken rules
/// fail here (shown when this test was written): the nearest x-image only, and the row
/// image nearest at the prediction only.
#[test]
fn a_pair_across_the_sliding_plane_meets_the_image_the_motion_reaches() {
    use granular_edmd::core::engine::Physical;
    use granular_edmd::core::system::{Particle, System};
    let disk = |x: [f64; 2], v: [f64; 2]| Particle {
        x,
        v,
        t: 0.0,
        radius: 1.0,
        count: 0,
        species: 0,
        mass: 1.0,
    };
    let l = [20.0, 20.0];
    let p = vec![
        disk([5.0, 18.5], [0.0, 0.01]),
        disk([5.3, 1.5], [0.0, -0.01]),
    ];
    let sys = System::with_flight(
        p,
        l,
        vec![1.0],
        Elastic,
        NoBaths,
        Ballistic,
        LeesEdwards::new(1.0, l, 0.0),
    );
    let mut fast = granular_edmd::core::engine::Engine::new(
        sys.clone(),
        granular_edmd::core::engine::Checker::Full,
    );
    let mut log = granular_edmd::observe::EventLog::default();
    fast.step(&mut log).unwrap();
    match log.events[0] {
        Physical::Collision { t, separation, .. } => {
            assert!(t > 40.0, "{t}");
            assert!(separation[1].abs() > 1.0, "{separation:?}");
        }
        ref e => panic!("first event {e:?}"),
    }
    fast_against_reference(sys, 3);
}

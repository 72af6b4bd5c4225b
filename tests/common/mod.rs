//! Helpers shared by the integration tests.
#![allow(dead_code)]

use granular_edmd::core::engine::Physical;

/// A run summary (as JSON) without what is not physics: timing, and the two counts that
/// depend on how predictions were scheduled (a restart predicts afresh, so it has no
/// stale events pending).
pub fn physics_only(mut v: serde_json::Value) -> serde_json::Value {
    let m = v.as_object_mut().unwrap();
    for k in [
        "wall_seconds",
        "cpu_seconds",
        "collisions_per_cpu_second",
        "collisions_per_second",
        "events_per_second",
        "events",
        "sampling_seconds",
    ] {
        m.remove(k);
    }
    let ec = m.get_mut("event_counts").unwrap().as_object_mut().unwrap();
    ec.remove("events");
    ec.remove("stale");
    v
}

/// Whether two physical events are the same, bit for bit: kind, particles, time,
/// impulse and separation.
pub fn same_event(e: &Physical, r: &Physical) -> bool {
    let bits = |a: [f64; 2], b: [f64; 2]| {
        a[0].to_bits() == b[0].to_bits() && a[1].to_bits() == b[1].to_bits()
    };
    match (e, r) {
        (
            Physical::Collision {
                i,
                j,
                t,
                impulse,
                separation,
            },
            Physical::Collision {
                i: a,
                j: b,
                t: tb,
                impulse: ib,
                separation: sb,
            },
        ) => {
            i == a
                && j == b
                && t.to_bits() == tb.to_bits()
                && bits(*impulse, *ib)
                && bits(*separation, *sb)
        }
        (Physical::Line { i, t }, Physical::Line { i: a, t: tb }) => {
            i == a && t.to_bits() == tb.to_bits()
        }
        (
            Physical::Boundary {
                i,
                t,
                impulse,
                wall,
            },
            Physical::Boundary {
                i: a,
                t: tb,
                impulse: ib,
                wall: wb,
            },
        ) => i == a && t.to_bits() == tb.to_bits() && bits(*impulse, *ib) && wall == wb,
        (Physical::Crossing { i, t }, Physical::Crossing { i: a, t: tb }) => {
            i == a && t.to_bits() == tb.to_bits()
        }
        _ => false,
    }
}

/// Runs `s` for `half` production collisions with a checkpoint at the end, then resumes
/// it to the scene's full length; the resumed run's output.
pub fn stop_and_resume(
    s: &granular_edmd::io::scene::Scene,
    half: u64,
    tag: &str,
) -> granular_edmd::run::RunOutput {
    use granular_edmd::run::{Checkpointing, run_scene_checkpointed};
    let dir = std::env::temp_dir().join(format!("edmd-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ck = dir.join("ck.edmd");
    let first = Checkpointing {
        write: Some(ck.clone()),
        every_seconds: 0.0,
        ..Default::default()
    };
    let opts = granular_edmd::run::RunOptions {
        collisions: Some(half),
        ..Default::default()
    };
    run_scene_checkpointed(
        s,
        opts,
        &mut granular_edmd::core::engine::Control::none(),
        &first,
    )
    .unwrap();
    let again = Checkpointing {
        resume: Some(granular_edmd::io::checkpoint::read_file(&ck).unwrap()),
        ..Default::default()
    };
    let out = run_scene_checkpointed(
        s,
        granular_edmd::run::RunOptions::default(),
        &mut granular_edmd::core::engine::Control::none(),
        &again,
    )
    .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// The fast and the reference engine of [`fast_against_reference`].
pub type Both<P, B, F, W> = (
    granular_edmd::core::engine::Engine<P, B, F, W>,
    granular_edmd::core::reference::Reference<P, B, F, W>,
);

/// Runs the fast engine `events` physical events on a copy of `sys` and the reference
/// engine alongside, asserting every event the same bit for bit and the particles equal
/// at the end; returns both engines (for checks of the rule's own state).
pub fn fast_against_reference<P, B, F, W>(
    sys: granular_edmd::core::system::System<P, B, F, W>,
    events: usize,
) -> Both<P, B, F, W>
where
    P: granular_edmd::core::seams::PairRule + Clone,
    B: granular_edmd::core::seams::Baths + Clone,
    F: granular_edmd::core::seams::Flight + Clone,
    W: granular_edmd::core::seams::Boundary + Clone,
{
    use granular_edmd::core::engine::{Checker, Engine, NoObserver};
    let mut reference = granular_edmd::core::reference::Reference::new(sys.clone());
    let mut fast = Engine::new(sys, Checker::Full);
    let mut log = granular_edmd::observe::EventLog::default();
    while log.events.len() < events {
        fast.step(&mut log).unwrap();
    }
    for (k, e) in log.events.iter().enumerate() {
        let r = reference.step(&mut NoObserver).unwrap().expect("an event");
        assert!(same_event(e, &r), "event {k}: fast {e:?}, reference {r:?}");
    }
    assert_eq!(fast.sys.p, reference.sys.p);
    (fast, reference)
}

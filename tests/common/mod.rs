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
        "collisions_per_second",
        "events_per_second",
        "events",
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
        _ => false,
    }
}

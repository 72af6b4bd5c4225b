//! Helpers shared by the integration tests.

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

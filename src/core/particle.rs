//! The particle record.

/// One disk (`D = 2`, the default) or sphere (`D = 3`). Position and velocity are those
/// at the particle's own time `t` (Lubachevsky's delayed states); the last axis is the
/// vertical `z`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct Particle<const D: usize = 2> {
    /// Position at time `t`, each component in `[0, l)`.
    pub x: [f64; D],
    /// Velocity.
    pub v: [f64; D],
    /// The particle's own time.
    pub t: f64,
    /// Radius.
    pub radius: f64,
    /// Number of velocity changes so far (stale-event detection).
    pub count: u32,
    /// Species index.
    pub species: u32,
    /// Mass (the species' mass, or the disk's own in a size distribution).
    pub mass: f64,
}

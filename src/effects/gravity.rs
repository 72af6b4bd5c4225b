//! Uniform gravity: parabolic free flight (PHYSICS.md §6.3), the [`Flight`] seam's
//! field. The work it does is booked at every move, so the energy budget closes in a
//! periodic box too.

use crate::core::kinematics::first_rise;
use crate::core::seams::{Ballistic, Flight};

/// Uniform acceleration `g` (gravity, any direction in the plane; PHYSICS.md §6.3):
/// `x(t) = x0 + v0 t + g t²/2`. Two disks have the same acceleration, so their relative
/// motion stays linear and pair predictions are those of free flight from a common time;
/// only one-particle predictions (cell, line and wall crossings) become quadratics,
/// solved in the cancellation-free form.
#[derive(Clone, Copy, Debug)]
pub struct Gravity {
    /// The acceleration.
    pub g: [f64; 2],
}

impl Flight for Gravity {
    const ACTIVE: bool = true;
    #[inline(always)]
    fn displacement(&self, v: [f64; 2], dt: f64) -> [f64; 2] {
        let h = 0.5 * dt * dt;
        [v[0] * dt + self.g[0] * h, v[1] * dt + self.g[1] * h]
    }
    #[inline(always)]
    fn velocity_after(&self, v: [f64; 2], dt: f64) -> [f64; 2] {
        [v[0] + self.g[0] * dt, v[1] + self.g[1] * dt]
    }
    #[inline]
    fn exit_time(&self, axis: usize, v: f64, below: f64, above: f64) -> (f64, i8) {
        let a = self.g[axis];
        if a == 0.0 {
            return Ballistic.exit_time(axis, v, below, above);
        }
        // Through the top: s − above rises through 0; through the bottom: −s − below.
        let up = first_rise(0.5 * a, v, -above.max(0.0));
        let down = first_rise(-0.5 * a, -v, -below.max(0.0));
        if up <= down {
            if up.is_finite() {
                (up, 1)
            } else {
                (f64::INFINITY, 0)
            }
        } else {
            (down, -1)
        }
    }
    #[inline(always)]
    fn acceleration(&self, axis: usize) -> f64 {
        self.g[axis]
    }
    #[inline(always)]
    fn potential(&self, m: f64, x: [f64; 2]) -> f64 {
        -m * (self.g[0] * x[0] + self.g[1] * x[1])
    }
    #[inline(always)]
    fn work(&self, m: f64, d: [f64; 2]) -> f64 {
        m * (self.g[0] * d[0] + self.g[1] * d[1])
    }
}

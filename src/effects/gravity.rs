//! Uniform gravity: parabolic free flight (PHYSICS.md §6.3), the [`Flight`] seam's
//! field. The work it does is booked at every move, so the energy budget closes in a
//! periodic box too.

use crate::core::kinematics::{dot, first_rise};
use crate::core::seams::{Ballistic, Flight};

/// Uniform acceleration `g` (gravity, any direction; PHYSICS.md §6.3), in `D` dimensions
/// (2 unless named):
/// `x(t) = x0 + v0 t + g t²/2`. Two disks have the same acceleration, so their relative
/// motion stays linear and pair predictions are those of free flight from a common time;
/// only one-particle predictions (cell, line and wall crossings) become quadratics,
/// solved in the cancellation-free form.
#[derive(Clone, Copy, Debug)]
pub struct Gravity<const D: usize = 2> {
    /// The acceleration.
    pub g: [f64; D],
}

impl<const D: usize> Flight<D> for Gravity<D> {
    const ACTIVE: bool = true;
    #[inline(always)]
    fn displacement(&self, v: [f64; D], dt: f64) -> [f64; D] {
        let h = 0.5 * dt * dt;
        std::array::from_fn(|k| v[k] * dt + self.g[k] * h)
    }
    #[inline(always)]
    fn velocity_after(&self, v: [f64; D], dt: f64) -> [f64; D] {
        std::array::from_fn(|k| v[k] + self.g[k] * dt)
    }
    #[inline]
    fn exit_time(&self, axis: usize, v: f64, below: f64, above: f64) -> (f64, i8) {
        let a = self.g[axis];
        if a == 0.0 {
            return <Ballistic as Flight<D>>::exit_time(&Ballistic, axis, v, below, above);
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
    fn potential(&self, m: f64, x: [f64; D]) -> f64 {
        -m * dot(self.g, x)
    }
    #[inline(always)]
    fn work(&self, m: f64, d: [f64; D]) -> f64 {
        m * dot(self.g, d)
    }
}

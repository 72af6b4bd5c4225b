//! Uniform shear flow: the Lees–Edwards boundary (PHYSICS-SHEAR.md §1), the [`Boundary`]
//! seam's sliding images. Flow along x, gradient along z, mean flow `u = γ̇ z x̂`; the image
//! row above the box is shifted by `Δx(t)` and moves at `U = γ̇ l_z`.
//!
//! - The offset is an exact phase: `Δx(t) = (Δx₀ + U t) mod l_x` in the rebased frame, and
//!   a time rebasing by `τ` folds `U τ` into `Δx₀` with one rounding (never an addition per
//!   event, whose roundings would random-walk the phase).
//! - Crossing the plane z = 0 ≡ l_z is an event (the seam's contact): out the top the disk
//!   goes to z = 0 with `x ← x − Δx`, `v_x ← v_x − U`; out the bottom to z = l_z with
//!   `x ← x + Δx`, `v_x ← v_x + U`. The peculiar velocity `V = v − γ̇ z x̂` is unchanged.
//! - A pair sees its partner `s` rows down ([`kinematics::sheared_image`]): separation and relative
//!   velocity shift by `s (Δx, l_z)` and `s (U, 0)`; the relative motion stays linear, so
//!   the collision rule and the stable root are those of the periodic box. The image is
//!   recomputed at every prediction and at the collision, never stored. The geometry is
//!   the core's ([`kinematics::sheared_image`], [`kinematics::flight_flux`]): the engines
//!   call it through the seam's [`Boundary::image_row`].

use crate::core::kinematics;
use crate::core::particle::Particle;
use crate::core::persist::{CheckpointError, Reader, Writer};
use crate::core::seams::{Boundary, BoundaryContact, Flight};

/// The Lees–Edwards boundary: x periodic, z periodic through sliding images.
#[derive(Clone, Copy, Debug)]
pub struct LeesEdwards {
    /// Shear rate `γ̇`.
    rate: f64,
    /// Box sides `(l_x, l_z)`.
    l: [f64; 2],
    /// Image velocity `U = γ̇ l_z`.
    u: f64,
    /// Offset `Δx₀` at time zero of the rebased frame, in `[0, l_x)`.
    phase: f64,
}

impl LeesEdwards {
    /// A sheared box `l` at rate `rate` whose image row is offset by `offset` at time 0.
    pub fn new(rate: f64, l: [f64; 2], offset: f64) -> Self {
        LeesEdwards {
            rate,
            l,
            u: rate * l[1],
            phase: kinematics::wrap(offset, l[0]),
        }
    }

    /// The image row's offset `Δx(t)` in `[0, l_x)` at time `t` of the rebased frame.
    #[inline(always)]
    pub fn offset(&self, t: f64) -> f64 {
        kinematics::wrap(self.phase + self.u * t, self.l[0])
    }

    /// Image velocity `U = γ̇ l_z`.
    pub fn image_velocity(&self) -> f64 {
        self.u
    }
}

/// The crossing map of a disk at `x` with velocity `v` that has reached the sliding plane
/// (moving up: out the top; else out the bottom): its new position on the plane, its
/// new velocity and the side it left by (`+1` top, `−1` bottom). `V = v − γ̇ z x̂` is the
/// same before and after (z = l_z before and 0 after, or the reverse).
#[inline]
pub fn cross_map(
    x: [f64; 2],
    v: [f64; 2],
    l: [f64; 2],
    offset: f64,
    u: f64,
) -> ([f64; 2], [f64; 2], i8) {
    if v[1] > 0.0 {
        (
            [kinematics::wrap(x[0] - offset, l[0]), 0.0],
            [v[0] - u, v[1]],
            1,
        )
    } else {
        (
            [kinematics::wrap(x[0] + offset, l[0]), l[1]],
            [v[0] + u, v[1]],
            -1,
        )
    }
}

impl Boundary for LeesEdwards {
    const CONTACTS: bool = true;
    const SHEAR: bool = true;

    #[inline(always)]
    fn periodic(&self, _axis: usize) -> bool {
        true
    }

    #[inline(always)]
    fn image_row(&self, t: f64) -> (f64, f64) {
        (self.offset(t), self.u)
    }

    #[inline(always)]
    fn shear_rate(&self) -> f64 {
        self.rate
    }

    /// The plain minimum image (the engines take pair images from
    /// [`Boundary::image_row`] instead).
    #[inline(always)]
    fn image_shift(&self, _axis: usize, d: f64, l: f64) -> f64 {
        kinematics::image_shift(d, l)
    }

    /// x wraps; z never needs to: the crossing event keeps it in `[0, l_z]`.
    #[inline(always)]
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        if axis == 0 { kinematics::wrap(x, l) } else { x }
    }

    #[inline(always)]
    fn contact_time<F: Flight>(&self, _i: usize, q: &Particle, flight: &F) -> f64 {
        let z = q.x[1];
        q.t + flight.exit_time(1, q.v[1], z, self.l[1] - z).0
    }

    /// The crossing: position and velocity mapped by [`cross_map`]. The "impulse" is the
    /// jump of the stored velocity times the mass (not a force: no wall is touched).
    #[inline]
    fn contact<F: Flight>(
        &mut self,
        _i: usize,
        mass: f64,
        q: &mut Particle,
        _flight: &F,
    ) -> Option<BoundaryContact> {
        let (x, v, side) = cross_map(q.x, q.v, self.l, self.offset(q.t), self.u);
        let impulse = [mass * (v[0] - q.v[0]), 0.0];
        let energy = kinematics::kinetic_energy(mass, v) - kinematics::kinetic_energy(mass, q.v);
        q.x = x;
        q.v = v;
        Some(BoundaryContact {
            energy,
            impulse,
            wall: if side > 0 { 3 } else { 2 },
        })
    }

    fn rebase(&mut self, offset: f64) {
        self.phase = self.offset(offset);
    }

    fn save(&self, w: &mut Writer) {
        w.tag(b"SHER");
        w.f64(self.rate);
        w.f64(self.phase);
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"SHER")?;
        let rate = r.f64()?;
        if rate != self.rate {
            return Err(CheckpointError::Mismatch(format!(
                "the checkpoint was sheared at rate {rate}, the scene asks for {}",
                self.rate
            )));
        }
        self.phase = r.f64()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::kinematics::{flight_flux, sheared_image};

    #[test]
    fn the_crossing_map_keeps_the_peculiar_velocity() {
        let (l, rate) = ([10.0, 8.0], 0.3);
        let u = rate * l[1];
        for (x, v) in [([2.0, 8.0], [0.7, 1.1]), ([9.5, 0.0], [-0.2, -0.4])] {
            let (y, w, _) = cross_map(x, v, l, 3.25, u);
            // Equal up to the rounding of v_x ± U.
            assert!(((v[0] - rate * x[1]) - (w[0] - rate * y[1])).abs() < 1e-14);
            assert_eq!(v[1], w[1]);
            assert!((0.0..l[0]).contains(&y[0]));
        }
    }

    #[test]
    fn the_offset_slides_at_the_image_velocity_and_survives_rebasing() {
        let mut le = LeesEdwards::new(0.5, [10.0, 4.0], 1.0);
        assert_eq!(le.offset(0.0), 1.0);
        assert!((le.offset(2.0) - 5.0).abs() < 1e-15);
        assert!((le.offset(5.0) - 1.0).abs() < 1e-14);
        let before = le.offset(7.0);
        le.rebase(3.0);
        assert!((le.offset(4.0) - before).abs() < 1e-14);
    }

    #[test]
    fn a_pair_across_the_plane_sees_the_shifted_image() {
        let (l, off, u) = ([10.0, 8.0], 2.0, 0.8);
        // i near the bottom, j near the top: j's image one row down.
        let d = [4.0 - 3.0, 0.5 - 7.8];
        let (s, r, dv) = sheared_image(d, [0.0, 0.0], 0.0, l, off, u);
        assert_eq!(s, 1.0);
        assert!((r[1] - 0.7).abs() < 1e-12);
        // j's image sits at x = 3 − Δx = 1: the row below is shifted back.
        assert!((r[0] - 3.0).abs() < 1e-12);
        assert_eq!(dv, [u, 0.0]);
    }

    #[test]
    fn a_flight_flux_is_the_integral_of_m_vx_vz() {
        let (m, z, v, rate, tau) = (2.0, 1.5, [0.4, -0.3], 0.2, 0.7);
        let steps = 100_000;
        let h = tau / steps as f64;
        let mut s = 0.0;
        for k in 0..steps {
            let t = (k as f64 + 0.5) * h;
            let vx = v[0] - rate * (z + v[1] * t);
            s += m * vx * v[1] * h;
        }
        assert!((flight_flux(m, z, v, rate, tau) - s).abs() < 1e-12);
    }
}

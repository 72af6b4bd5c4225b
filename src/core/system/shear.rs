//! The sheared box's part of the system (Lees–Edwards, PHYSICS-SHEAR.md §1–§2): pair
//! predictions through the sliding images, the reference engine's image helpers, and
//! the peculiar motion the observers and the energy budget use.

use super::{Particle, System, pair_time_core, wrap, xz};
use crate::core::kinematics::{self, kinetic_energy};
use crate::core::seams::{self, Baths, Boundary, Flight, PairRule};
use crate::core::sum::NeumaierSum;

/// The sheared box's helpers the dimension-generic code calls (the observers' peculiar
/// motion, the reference engine's images). They act on the flow axis (the first) and the
/// vertical (the last): the sliding boundary exists in 2D only
/// ([`crate::effects::LeesEdwards`] is a `Boundary<2>`), so in another dimension a
/// sheared path is never taken.
impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    System<P, B, F, W, D>
{
    /// A sheared box: collision time through `s` rows down and `m` box lengths along x
    /// (the reference engine's images); `s (Δx, l_z) + (m l_x, 0)` added to the
    /// separation and `s (U, 0)` to the relative velocity at the pair's reference time.
    pub fn pair_time_sheared_image(&self, i: usize, j: usize, s: f64, m: f64) -> f64 {
        let (d, dv, sigma, tref) = self.pair_at_reference(i, j);
        let (off, u) = self.boundary.image_row(tref);
        let dx = d[0] + s * off + m * self.l[0];
        let dy = d[D - 1] + s * self.l[D - 1];
        pair_time_core(
            [dx, dy],
            [dv[0] + s * u, dv[D - 1]],
            sigma,
            tref,
            f64::INFINITY,
        )
    }

    /// A sheared box: the row shift and the x shift (box lengths) of the nearest image of
    /// the pair `(min(i,j), max(i,j))` at time `now`, for `s` rows down.
    pub fn sheared_image_at(&self, i: usize, j: usize, now: f64) -> (f64, f64) {
        let (d, dv, _, tref) = self.pair_at_reference(i, j);
        let (off, u) = self.boundary.image_row(tref);
        let dn = now - tref;
        let s = kinematics::image_shift(d[D - 1] + dv[D - 1] * dn, self.l[D - 1]);
        let m = kinematics::image_shift(d[0] + s * off + (dv[0] + s * u) * dn, self.l[0]);
        (s, m)
    }

    /// A sheared box: the x shift (box lengths) of the nearest image at `now` of the pair
    /// `(min(i,j), max(i,j))` seen `s` rows down.
    pub fn sheared_x_image_at(&self, i: usize, j: usize, now: f64, s: f64) -> f64 {
        let (d, dv, _, tref) = self.pair_at_reference(i, j);
        let (off, u) = self.boundary.image_row(tref);
        kinematics::image_shift(d[0] + s * off + (dv[0] + s * u) * (now - tref), self.l[0])
    }

    /// The particles carried to time `t` (positions wrapped into the box along x, `t`
    /// their own time), each with its peculiar velocity `V = v − γ̇ z x̂` at `t` in a
    /// sheared box (the lab velocity otherwise), into `out`: what observers of the
    /// peculiar motion sample.
    pub fn peculiar_at(&self, t: f64, out: &mut Vec<Particle<D>>) {
        let rate = self.boundary.shear_rate();
        out.clear();
        out.extend(self.p.iter().map(|q| {
            let mut x = seams::position_at(&self.flight, q, t);
            let mut v = seams::velocity_at(&self.flight, q, t);
            x[0] = wrap(x[0], self.l[0]);
            v[0] -= rate * x[D - 1];
            Particle { x, v, t, ..*q }
        }));
    }

    /// The kinetic energy, its split by species and the momentum of the disks carried to
    /// `t` ([`System::peculiar_at`]: of the peculiar motion in a sheared box, where both
    /// change along every flight).
    pub fn peculiar_totals_at(&self, t: f64) -> (f64, Vec<f64>, [f64; D]) {
        let mut p = Vec::new();
        self.peculiar_at(t, &mut p);
        let mut e = NeumaierSum::default();
        let mut mom = [NeumaierSum::default(); D];
        let mut by = vec![0.0; self.mass.len()];
        for q in &p {
            let k = kinetic_energy(q.mass, q.v);
            e.add(k);
            by[q.species as usize] += k;
            for (m, v) in mom.iter_mut().zip(q.v) {
                m.add(q.mass * v);
            }
        }
        (e.value(), by, mom.map(|m| m.value()))
    }

    /// A sheared box: the work of the shear on the peculiar motion from the start of the
    /// run to `t`, `−γ̇ (K + C)` with the flights still open at `t` included (zero in any
    /// other box).
    pub fn shear_work_at(&self, t: f64) -> f64 {
        if !W::SHEAR {
            return 0.0;
        }
        let rate = self.boundary.shear_rate();
        let mut open = NeumaierSum::default();
        for q in &self.p {
            open.add(kinematics::flight_flux(
                q.mass,
                q.x[D - 1],
                xz(q.v),
                rate,
                t - q.t,
            ));
        }
        self.tally.shear_work(rate) - rate * open.value()
    }
}

impl<P: PairRule, B: Baths, F: Flight, W: Boundary> System<P, B, F, W> {
    /// The start of the shear identities of PHYSICS-SHEAR.md §2, taken at the run's
    /// start (time 0, nothing booked yet): see [`System::shear_identity_residuals`].
    pub fn shear_identity_start(&self) -> ShearIdentityStart {
        let (energy, _, p) = self.peculiar_totals_at(0.0);
        ShearIdentityStart {
            energy,
            momentum_x: p[0],
            momentum_z: p[1],
            height: self.mass_height_at(0.0),
            crossing_mass: self.tally.crossing_mass.value(),
            scale: self
                .p
                .iter()
                .map(|q| q.mass * self.peculiar(q)[0].abs())
                .sum(),
            scale_z: self.p.iter().map(|q| q.mass * q.v[1].abs()).sum(),
        }
    }

    /// `Σ m z` of the disks carried to `t` (heights in the box, not unwrapped).
    fn mass_height_at(&self, t: f64) -> f64 {
        let mut h = NeumaierSum::default();
        for q in &self.p {
            h.add(q.mass * seams::position_at(&self.flight, q, t)[1]);
        }
        h.value()
    }

    /// The relative residuals at `now` (the engine's clock) of the exact identities of
    /// PHYSICS-SHEAR.md §2 since `start`:
    /// - energy: `E_p(t) − E_p(0) = −γ̇ (K + C) − Q`, relative to `E_p + Q`;
    /// - momentum: `Σ m V_x(t) − Σ m V_x(0) = −γ̇ Σ m Δz`, with `Δz` each disk's
    ///   unwrapped rise (`Σ m z(t) − Σ m z(0) + l_z M↑`, `M↑` the net mass carried up
    ///   through the sliding plane), relative to `Σ m |V_x(0)|`. It equals
    ///   `−γ̇ t Σ m v_z` while `Σ m v_z` is conserved; written through the heights it is
    ///   exact per trajectory, whereas `t Σ m v_z(0)` multiplies the round-off walk of
    ///   `Σ m v_z` by `γ̇ t` (1e-10 of the scale after 10⁸ collisions);
    /// - z-momentum: `Σ m v_z(t) − Σ m v_z(0)`, relative to `Σ m |v_z(0)|`.
    ///
    /// Each is round-off in a correct engine.
    pub fn shear_identity_residuals(&self, start: &ShearIdentityStart, now: f64) -> [f64; 3] {
        let (e1, _, p1) = self.peculiar_totals_at(now);
        let q = self.tally.collision_loss.value();
        let w = self.shear_work_at(now);
        let rate = self.boundary.shear_rate();
        let rise = (self.mass_height_at(now) - start.height)
            + self.l[1] * (self.tally.crossing_mass.value() - start.crossing_mass);
        [
            ((e1 - start.energy) - (w - q)).abs() / (start.energy.max(e1) + q),
            ((p1[0] - start.momentum_x) + rate * rise).abs() / start.scale,
            (p1[1] - start.momentum_z).abs() / start.scale_z,
        ]
    }
}

/// What the shear identities compare against ([`System::shear_identity_start`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearIdentityStart {
    /// `E_p(0)`.
    pub energy: f64,
    /// `Σ m V_x(0)`.
    pub momentum_x: f64,
    /// `Σ m v_z(0)` (conserved).
    pub momentum_z: f64,
    /// `Σ m z(0)`.
    pub height: f64,
    /// The net mass carried up through the sliding plane before the start.
    pub crossing_mass: f64,
    /// `Σ m |V_x(0)|`, the momentum residual's scale.
    pub scale: f64,
    /// `Σ m |v_z(0)|`, the z-momentum residual's scale.
    pub scale_z: f64,
}

/// A sheared box: the predicted collision time of `pi` and `q` (infinite if none, or not
/// before `bound`), until one of them has an event. Both disks lie in `0 ≤ z ≤ l_z`, so
/// before either crosses the sliding plane their separation `d_z` stays within `±l_z` and
/// only three row images can come within `σ`: the same row (`s = 0`, moving as in a
/// periodic box, at the x-image nearest `now`) and the rows above and below (`s = ±1`).
/// The nearest row at `now` is not enough: a pair `l_z/2` apart may meet through either.
/// Across the sliding plane the x-images pass at the speed `U`, so the partner may be met
/// through any of them: the images are tried in the order the relative motion reaches
/// them, over the stretch of x it covers while `|d_z| ≤ σ`, and the first contact is the
/// earliest (the x-bands `|d_x + m l_x| ≤ σ` of different images are disjoint, since
/// `l_x > 2σ`).
///
/// Written on the flow and vertical axes (the first and the last): the sliding boundary
/// exists in 2D only ([`crate::effects::LeesEdwards`] is a `Boundary<2>`), so no other
/// dimension reaches this.
#[inline(always)]
pub(super) fn sheared_pair_time<F: Flight<D>, W: Boundary<D>, const D: usize>(
    pi: &Particle<D>,
    q: &Particle<D>,
    l: [f64; D],
    now: f64,
    flight: &F,
    boundary: &W,
    bound: f64,
) -> f64 {
    let tref = pi.t.max(q.t);
    let (xi, vi) = flight.advance(pi.x, pi.v, tref - pi.t);
    let (xj, vj) = flight.advance(q.x, q.v, tref - q.t);
    let (off, u) = boundary.image_row(tref);
    let dn = now - tref;
    let sigma = pi.radius + q.radius;
    let (dx, dz) = (xi[0] - xj[0], xi[D - 1] - xj[D - 1]);
    let (dvx, dvz) = (vi[0] - vj[0], vi[D - 1] - vj[D - 1]);
    let m0 = kinematics::image_shift(dx + dvx * dn, l[0]);
    let same = pair_time_core([dx + m0 * l[0], dz], [dvx, dvz], sigma, tref, bound);
    let mut best = same;
    for rows in [-1.0, 1.0] {
        let t = across_plane(
            dx + rows * off,
            dz + rows * l[D - 1],
            dvx + rows * u,
            dvz,
            sigma,
            tref,
            dn,
            l[0],
        );
        if t < best {
            best = t;
        }
    }
    if best < bound { best } else { f64::INFINITY }
}

/// The first contact of a pair seen through one row image across the sliding plane, at
/// separation `(base + m l_x, dz)` and relative velocity `(dvx, dvz)` at `tref`: the
/// x-images `m` the motion reaches while `|d_z| ≤ σ`, in the order it reaches them (the
/// steps of [`kinematics::sheared_image`], the x-image kept apart, as the reference
/// engine forms each image). Runs without a bound, which would hide a contact behind it.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn across_plane(
    base: f64,
    dz: f64,
    dvx: f64,
    dvz: f64,
    sigma: f64,
    tref: f64,
    dn: f64,
    lx: f64,
) -> f64 {
    // The stretch of time (from `tref`) with |d_z| ≤ σ, and of x it covers.
    let (s0, s1) = if dvz == 0.0 {
        if dz.abs() > sigma {
            return f64::INFINITY;
        }
        (0.0, f64::INFINITY)
    } else {
        let a = (-sigma - dz) / dvz;
        let b = (sigma - dz) / dvz;
        (a.min(b).max(0.0), a.max(b))
    };
    if s1 < 0.0 {
        return f64::INFINITY;
    }
    let m0 = kinematics::image_shift(base + dvx * dn, lx);
    let dx = base + m0 * lx;
    let x0 = dx + dvx * s0;
    // Past the first image ahead, an unbounded stretch adds nothing: with |d_z| ≤ σ for
    // ever, the next image is met for sure.
    let x1 = if s1.is_finite() {
        dx + dvx * s1
    } else {
        x0 + dvx.signum() * 2.0 * lx
    };
    let (lo, hi) = (x0.min(x1) - sigma, x0.max(x1) + sigma);
    // Images m0 + k with −k l_x in [lo, hi], in the order the motion reaches them.
    let k_hi = (-lo / lx).floor();
    let k_lo = (-hi / lx).ceil();
    let count = (k_hi - k_lo) as i64;
    for step in 0..=count {
        let k = if dvx >= 0.0 {
            k_hi - step as f64
        } else {
            k_lo + step as f64
        };
        let t = pair_time_core(
            [base + (m0 + k) * lx, dz],
            [dvx, dvz],
            sigma,
            tref,
            f64::INFINITY,
        );
        if t < f64::INFINITY {
            return t;
        }
    }
    f64::INFINITY
}

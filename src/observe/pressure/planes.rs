//! The planes of the `P_zz(z)` profile: the crossings of each flight (kinetic part) and
//! the planes a wall's force acts across (see the parent module's docs).

use super::Pressure;
use crate::core::seams::{Flight, position_at, velocity_at};
use crate::core::system::Particle;

/// `⌊x⌋` without a libm call (no SSE4.1 rounding on baseline x86-64).
#[inline(always)]
pub(super) fn floor_i64(x: f64) -> i64 {
    let k = x as i64;
    if (k as f64) > x { k - 1 } else { k }
}

impl Pressure {
    /// Books the plane crossings of `q`'s flight from `t0` to `t1` (its stored state
    /// valid over the whole interval): every plane `z_k + m l_z` passed, with
    /// `m |v_z|` at the crossing.
    #[inline]
    pub(super) fn crossings<const D: usize, F: Flight<D>>(
        &mut self,
        q: &Particle<D>,
        flight: &F,
        t0: f64,
        t1: f64,
    ) {
        let z0 = position_at(flight, q, t0)[D - 1];
        let z1 = position_at(flight, q, t1)[D - 1];
        let v0 = velocity_at(flight, q, t0)[D - 1];
        let g = flight.acceleration(D - 1);
        if g == 0.0 {
            let w = q.mass * v0.abs();
            if self.xz.is_some() {
                // A sheared box (straight flights): x-momentum `m V_x` at the plane,
                // carried up or down.
                let (m, vx, rate) = (q.mass * v0.signum(), q.v[0], self.rate);
                self.pass_xz(z0, z1, |z| m * (vx - rate * z));
            }
            self.pass(z0, z1, |_| w);
        } else {
            // `v_z² = v0² + 2 g (z − z0)` along the whole parabola; split at the turn.
            let m = q.mass;
            let speed = move |z: f64| m * (v0 * v0 + 2.0 * g * (z - z0)).max(0.0).sqrt();
            let turn = t0 - v0 / g;
            if turn > t0 && turn < t1 {
                let zt = position_at(flight, q, turn)[D - 1];
                self.pass(z0, zt, speed);
                self.pass(zt, z1, speed);
            } else {
                self.pass(z0, z1, speed);
            }
        }
    }

    /// Books `w(z_plane)` on every plane passed by a monotone stretch from `za` to `zb`
    /// (unwrapped). In units of `dz` shifted by ½ the planes are the integers. A plane
    /// in the lower half of the box counts as lying just above itself, one in the upper
    /// half just below: a flight that ends on a plane and the next one that starts there
    /// count it once, and a disk reversing exactly on a plane next to a wall (a contact
    /// at a plane's height) counts twice, as it would a plane just inside the gas.
    ///
    /// An end within 1e-9 of a plane is taken as on it: an event that puts a disk at a
    /// given height (a wall contact, a line) sets it exactly, while the flight that
    /// brought it there ends a rounding error away, on either side.
    #[inline]
    fn pass(&mut self, za: f64, zb: f64, w: impl Fn(f64) -> f64) {
        let (n, inv) = (self.slices, self.inv_dz);
        pass_planes(&mut self.flux, n, inv, za, zb, w);
    }

    /// As [`Pressure::pass`], into the `P_xz` crossings of a sheared box.
    fn pass_xz(&mut self, za: f64, zb: f64, w: impl Fn(f64) -> f64) {
        let (n, inv) = (self.slices, self.inv_dz);
        if let Some((flux, _)) = self.xz.as_mut() {
            pass_planes(flux, n, inv, za, zb, w);
        }
    }
}

/// The body of [`Pressure::pass`] on the per-plane sums `flux`.
#[inline(always)]
fn pass_planes(
    flux: &mut [f64],
    slices: usize,
    inv_dz: f64,
    za: f64,
    zb: f64,
    w: impl Fn(f64) -> f64,
) {
    {
        let snap = |u: f64| {
            let k = floor_i64(u + 0.5) as f64;
            if (u - k).abs() < 1e-9 { k } else { u }
        };
        let (ua, ub) = (snap(za * inv_dz - 0.5), snap(zb * inv_dz - 0.5));
        let (lo, hi) = if ua < ub {
            (ua, ub)
        } else if ub < ua {
            (ub, ua)
        } else {
            return;
        };
        let (first, last) = (-floor_i64(-lo), floor_i64(hi));
        if first > last {
            return;
        }
        let n = slices as i64;
        let dz = 1.0 / inv_dz;
        // The slot of plane `first` (no integer division: a flight spans few boxes).
        let mut slot = first;
        while slot < 0 {
            slot += n;
        }
        while slot >= n {
            slot -= n;
        }
        for k in first..=last {
            let upper = 2 * slot >= n;
            let kf = k as f64;
            if !((kf == lo && upper) || (kf == hi && !upper)) {
                flux[slot as usize] += w((kf + 0.5) * dz);
            }
            slot += 1;
            if slot == n {
                slot = 0;
            }
        }
    }
}

impl Pressure {
    /// Books a wall's normal impulse `j` on the planes between its face and the centre
    /// of the disk it touches (the force acts across them), `low` for the wall at
    /// `z = 0`: with the crossings counted by [`Pressure::pass`], `P_zz` is the wall
    /// pressure on every plane up to the wall.
    pub(super) fn wall_planes(&mut self, centre: f64, radius: f64, low: bool, j: f64) {
        let uc = centre * self.inv_dz - 0.5;
        let uf = if low {
            uc - radius * self.inv_dz
        } else {
            uc + radius * self.inv_dz
        };
        let (lo, hi) = if low { (uf, uc) } else { (uc, uf) };
        let n = self.slices as i64;
        for k in -floor_i64(-lo)..=floor_i64(hi) {
            let kf = k as f64;
            if k < 0 || k >= n || kf == uf {
                continue;
            }
            // A plane exactly at the centre: its reversal was counted twice as
            // crossings unless the plane lies on the other side of its half.
            let upper = 2 * k >= n;
            if kf == uc && upper != low {
                continue;
            }
            self.planes[k as usize] += j;
        }
    }
}

//! Pure kinematic functions of smooth hard disks in free flight: collision-time
//! prediction, the inelastic collision rule, minimum images and line crossings.
//!
//! Everything here is a pure function of its arguments, so the engines, the tests
//! and the reports call the same code. Formulas: PHYSICS.md §1.

/// Minimum image of a separation `d` in a periodic box of side `l`
/// (PHYSICS.md §1.3): `d - l·round(d/l)`, result in `[-l/2, l/2]`.
#[inline]
pub fn min_image(d: f64, l: f64) -> f64 {
    d + l * image_shift(d, l)
}

/// Integer image shift `k` with `d + k·l` the minimum image of `d`. The common case
/// `|d| ≤ l/2` is decided by a comparison: `f64::round` is a library call on baseline
/// x86-64 and cost 11 % of a run ([`round_half_away`] replaces it where the comparison
/// does not decide, as across a sliding plane, where the offset makes it the rule).
#[inline(always)]
pub fn image_shift(d: f64, l: f64) -> f64 {
    if d.abs() <= 0.5 * l {
        0.0
    } else {
        -round_half_away(d / l)
    }
}

/// `f64::round` (to the nearest integer, halves away from zero) bit for bit, signed zeros
/// and non-finite values included, without the library call that baseline x86-64 makes
/// of it: below 2^52 in magnitude the truncation `t` is one conversion and `x − t` is
/// exact (the fractional part is representable), so comparing it with ±½ decides;
/// from 2^52 on every `f64` is an integer already.
#[inline(always)]
pub fn round_half_away(x: f64) -> f64 {
    // One comparison sends NaN this way too.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(x.abs() < 4_503_599_627_370_496.0) {
        return x.round();
    }
    let t = ((x as i64) as f64).copysign(x);
    let f = x - t;
    if f >= 0.5 {
        t + 1.0
    } else if f <= -0.5 {
        t - 1.0
    } else {
        t
    }
}

/// The sheared image of a pair: from the separation `d = x_i − x_j` and relative velocity
/// `dv` at a reference time where the image row is offset by `offset`, with `dn` the time
/// from there to `now` (where the image is chosen), the shift `s` in rows
/// (`s = −round(d_z(now)/l_z)`), and the separation and relative velocity through that
/// image: `d + s (Δx, l_z)`, `dv + s (U, 0)`, then the minimum image along x at `now`
/// (PHYSICS-SHEAR.md §1, "Pair geometry").
#[inline(always)]
pub fn sheared_image(
    d: [f64; 2],
    dv: [f64; 2],
    dn: f64,
    l: [f64; 2],
    offset: f64,
    u: f64,
) -> (f64, [f64; 2], [f64; 2]) {
    let s = image_shift(d[1] + dv[1] * dn, l[1]);
    let (mut dx, dz) = (d[0], d[1]);
    let (mut dvx, dvz) = (dv[0], dv[1]);
    let dz = if s != 0.0 {
        dx += s * offset;
        dvx += s * u;
        dz + s * l[1]
    } else {
        dz
    };
    dx += l[0] * image_shift(dx + dvx * dn, l[0]);
    (s, [dx, dz], [dvx, dvz])
}

/// The kinetic momentum flux of one straight flight: `∫ m V_x v_z dt` over a flight of
/// `tau` from height `z` with velocity `v`, `m v_z (V_x τ − γ̇ v_z τ²/2)` with
/// `V_x = v_x − γ̇ z` (PHYSICS-SHEAR.md §2: the peculiar energy falls by `γ̇` times it).
#[inline(always)]
pub fn flight_flux(m: f64, z: f64, v: [f64; 2], rate: f64, tau: f64) -> f64 {
    let vx = v[0] - rate * z;
    m * v[1] * (vx * tau - 0.5 * rate * v[1] * tau * tau)
}

/// Time until two disks with relative position `r = r_i − r_j`, relative velocity
/// `v = v_i − v_j` and contact distance `sigma` touch, by the numerically stable rule of
/// Bannerman, Strobl, Formella & Pöschel (Comput. Part. Mech. 1, 191 (2014)):
///
/// with `b = r·v`, `a = v·v`, `c = r·r − σ²`, `D = b² − a c`:
/// - `b ≥ 0` (separating or sliding): no collision (`None`);
/// - `c ≤ 0` and `b < 0` (overlapping by round-off and approaching): collide now (`Some(0)`);
/// - `D < 0`: the paths miss (`None`);
/// - otherwise `t = c / (−b + √D)`, the same root as the textbook `(−b − √D)/a` but free of
///   cancellation for grazing pairs (PHYSICS.md §1.2 table). The result is never negative.
///
/// Generic in the dimension `D` (disks `D = 2`, spheres `D = 3`: the root does not
/// depend on it); the dot products are summed in axis order, so the 2D value is the
/// same to the bit as the written-out `r_x v_x + r_z v_z`.
#[inline]
pub fn contact_time<const D: usize>(r: [f64; D], v: [f64; D], sigma: f64) -> Option<f64> {
    let b = dot(r, v);
    let c = dot(r, r) - sigma * sigma;
    let a = dot(v, v);
    contact_time_from_coefficients(b, a, c)
}

/// `a·b`, summed in axis order: `a₀b₀ + a₁b₁ (+ a₂b₂)`.
#[inline(always)]
pub fn dot<const D: usize>(a: [f64; D], b: [f64; D]) -> f64 {
    let mut s = a[0] * b[0];
    for k in 1..D {
        s += a[k] * b[k];
    }
    s
}

/// The stable root on its own, from the coefficients `(b, a, c)` of
/// `f(t) = a t² + 2 b t + c`, for tests that feed exact coefficients (PHYSICS.md §1.2).
/// Same case analysis as [`contact_time`].
pub fn contact_time_from_coefficients(b: f64, a: f64, c: f64) -> Option<f64> {
    if b >= 0.0 {
        return None;
    }
    if c <= 0.0 {
        return Some(0.0);
    }
    let d = b * b - a * c;
    if d < 0.0 {
        return None;
    }
    Some(c / (-b + d.sqrt()))
}

/// The textbook root `(−b − √D)/a`, kept only so the tests can show what the stable
/// root fixes. Do not use it in an engine.
pub fn contact_time_textbook(b: f64, a: f64, c: f64) -> Option<f64> {
    if b >= 0.0 {
        return None;
    }
    let d = b * b - a * c;
    if d < 0.0 {
        return None;
    }
    Some((-b - d.sqrt()) / a)
}

/// Result of one binary collision (disks `D = 2`, spheres `D = 3`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionOutcome<const D: usize = 2> {
    /// Post-collision velocity of particle 1.
    pub v1: [f64; D],
    /// Post-collision velocity of particle 2.
    pub v2: [f64; D],
    /// Normal relative velocity before the collision, `v_n = (v1 − v2)·n` (negative when approaching).
    pub vn: f64,
    /// Kinetic energy lost, `ΔE = (1 − r²) μ v_n² / 2` (PHYSICS.md §1.1).
    pub energy_loss: f64,
}

/// The inelastic collision rule of the paper, Eq. (1) (PHYSICS.md §1.1; for spheres the
/// same, PHYSICS-3D.md §1):
///
/// `v1' = v1 − (1+r)(μ/m1) v_n n`, `v2' = v2 + (1+r)(μ/m2) v_n n`, `μ = m1 m2/(m1+m2)`,
/// with `n` the unit vector from particle 2 to particle 1 and `v_n = (v1 − v2)·n`.
///
/// `n` need not be normalised: it is divided by its length here. If the pair is not
/// approaching (`v_n ≥ 0`, possible only through round-off at a grazing contact) the
/// velocities are returned unchanged, so that a collision can never pull two disks together.
/// Generic in the dimension; sums in axis order (the 2D result is the written-out one's).
#[inline]
pub fn collide<const D: usize>(
    v1: [f64; D],
    v2: [f64; D],
    m1: f64,
    m2: f64,
    n: [f64; D],
    r: f64,
) -> CollisionOutcome<D> {
    let len = dot(n, n).sqrt();
    let n = n.map(|x| x / len);
    let g: [f64; D] = std::array::from_fn(|k| v1[k] - v2[k]);
    let vn = dot(g, n);
    if vn >= 0.0 || vn.is_nan() {
        return CollisionOutcome {
            v1,
            v2,
            vn,
            energy_loss: 0.0,
        };
    }
    let mu = m1 * m2 / (m1 + m2);
    let j = (1.0 + r) * mu * vn; // impulse along n (negative)
    let d1 = j / m1;
    let d2 = j / m2;
    CollisionOutcome {
        v1: std::array::from_fn(|k| v1[k] - d1 * n[k]),
        v2: std::array::from_fn(|k| v2[k] + d2 * n[k]),
        vn,
        energy_loss: 0.5 * (1.0 - r * r) * mu * vn * vn,
    }
}

/// One side of a rough collision: velocity, angular velocity, mass, radius and moment
/// of inertia of a disk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDisk {
    /// Velocity.
    pub v: [f64; 2],
    /// Angular velocity (counter-clockwise).
    pub w: f64,
    /// Mass.
    pub m: f64,
    /// Radius.
    pub a: f64,
    /// Moment of inertia `I = q m a²`.
    pub i: f64,
}

/// Result of one rough collision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughOutcome {
    /// Post-collision velocity of disk 1.
    pub v1: [f64; 2],
    /// Post-collision velocity of disk 2.
    pub v2: [f64; 2],
    /// Post-collision angular velocity of disk 1.
    pub w1: f64,
    /// Post-collision angular velocity of disk 2.
    pub w2: f64,
    /// Normal relative velocity of the centres before, `(v1 − v2)·n` (negative when
    /// approaching; the same as `g_n`).
    pub vn: f64,
    /// Tangential relative velocity of the contact points before, `g_t`.
    pub gt: f64,
    /// Energy lost, translational and rotational:
    /// `(1 − r²) μ g_n²/2 + (1 − β²) μ_t g_t²/2`.
    pub energy_loss: f64,
}

/// The collision of two rough disks with constant normal and tangential restitution
/// (PHYSICS.md §7): with `n` the unit vector from disk 2 to disk 1, `t = (−n_y, n_x)` and
/// the contact points' relative velocity `g = v1 − v2 − (a1 ω1 + a2 ω2) t`,
/// `g_n' = −r g_n` and `g_t' = −β g_t` by the impulse on disk 1
/// `P = −μ (1 + r) g_n n − μ_t (1 + β) g_t t`, `1/μ = 1/m1 + 1/m2`,
/// `1/μ_t = 1/m1 + 1/m2 + a1²/I1 + a2²/I2`; `v1 += P/m1`, `v2 −= P/m2`,
/// `ω1 −= a1 (P·t)/I1`, `ω2 −= a2 (P·t)/I2`. `β = −1` is the smooth rule: the
/// velocities are those of [`collide`] bit for bit (the normal part is computed in the
/// same order, the tangential part is an exact zero) and the spins are untouched.
#[allow(clippy::too_many_arguments)]
pub fn rough_collide(d1: RoughDisk, d2: RoughDisk, n: [f64; 2], r: f64, beta: f64) -> RoughOutcome {
    let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
    let n = [n[0] / len, n[1] / len];
    let t = [-n[1], n[0]];
    let vn = (d1.v[0] - d2.v[0]) * n[0] + (d1.v[1] - d2.v[1]) * n[1];
    let spin = d1.a * d1.w + d2.a * d2.w;
    let gt = (d1.v[0] - d2.v[0]) * t[0] + (d1.v[1] - d2.v[1]) * t[1] - spin;
    if vn >= 0.0 || vn.is_nan() {
        return RoughOutcome {
            v1: d1.v,
            v2: d2.v,
            w1: d1.w,
            w2: d2.w,
            vn,
            gt,
            energy_loss: 0.0,
        };
    }
    let mu = d1.m * d2.m / (d1.m + d2.m);
    let mu_t = 1.0 / (1.0 / d1.m + 1.0 / d2.m + d1.a * d1.a / d1.i + d2.a * d2.a / d2.i);
    // Normal impulse magnitude (negative) as in `collide`; the tangential one likewise.
    let jn = (1.0 + r) * mu * vn;
    let jt = (1.0 + beta) * mu_t * gt;
    let (n1, n2) = (jn / d1.m, jn / d2.m);
    let (t1, t2) = (jt / d1.m, jt / d2.m);
    // P·t = −jt (the normal part is orthogonal to t).
    RoughOutcome {
        v1: [
            d1.v[0] - n1 * n[0] - t1 * t[0],
            d1.v[1] - n1 * n[1] - t1 * t[1],
        ],
        v2: [
            d2.v[0] + n2 * n[0] + t2 * t[0],
            d2.v[1] + n2 * n[1] + t2 * t[1],
        ],
        w1: d1.w + d1.a * jt / d1.i,
        w2: d2.w + d2.a * jt / d2.i,
        vn,
        gt,
        energy_loss: 0.5 * (1.0 - r * r) * mu * vn * vn
            + 0.5 * (1.0 - beta * beta) * mu_t * gt * gt,
    }
}

/// Kinetic energy `m v²/2` (any dimension).
#[inline]
pub fn kinetic_energy<const D: usize>(m: f64, v: [f64; D]) -> f64 {
    0.5 * m * dot(v, v)
}

/// Time for a point moving with speed `v` along one axis to cover the distance
/// `d ≥ 0` in its direction of motion; infinite when `v` is zero or points away.
#[inline]
pub fn travel_time(d: f64, v: f64) -> f64 {
    if v > 0.0 {
        d.max(0.0) / v
    } else {
        f64::INFINITY
    }
}

/// Heat-bath speed draw, the paper's Eqs. (3)–(4): `v = v̄ √(−ln U)`, `v̄ = √(2T/m)`,
/// `U` uniform on (0, 1]. The speed is Rayleigh distributed with `⟨v²⟩ = 2T/m`, and the
/// injected kinetic energy has mean `T` (PHYSICS.md §4.2).
#[inline]
pub fn bath_speed(temperature: f64, mass: f64, u: f64) -> f64 {
    (2.0 * temperature / mass).sqrt() * (-u.ln()).sqrt()
}

/// Heat-bath speed draw for spheres (PHYSICS-3D.md §4): `v = v̄ √X`, `v̄ = √(2T/m)`,
/// `X = −ln U + g²/2 ~ Gamma(3/2, 1)` from `U` uniform on (0, 1] and `g` standard normal,
/// so that the injected kinetic energy has mean `3T/2`, the flux-weighted share of a 3D
/// Maxwellian at `T`. [`bath_speed`]'s `√(−ln U)` injects only `T` in 3D.
#[inline]
pub fn bath_speed_3d(temperature: f64, mass: f64, u: f64, g: f64) -> f64 {
    (2.0 * temperature / mass).sqrt() * (-u.ln() + 0.5 * g * g).sqrt()
}

/// Cross product `a × b`.
#[inline(always)]
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One side of a collision of rough spheres: velocity, angular velocity, mass, radius
/// and moment of inertia `I = q m a²` (`q = 2/5` for a uniform sphere).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughSphere {
    /// Velocity.
    pub v: [f64; 3],
    /// Angular velocity.
    pub w: [f64; 3],
    /// Mass.
    pub m: f64,
    /// Radius.
    pub a: f64,
    /// Moment of inertia.
    pub i: f64,
}

/// Result of one collision of rough spheres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughSphereOutcome {
    /// Post-collision velocities.
    pub v1: [f64; 3],
    /// Of sphere 2.
    pub v2: [f64; 3],
    /// Post-collision angular velocities.
    pub w1: [f64; 3],
    /// Of sphere 2.
    pub w2: [f64; 3],
    /// `g·n` before (negative when approaching; the centres' `(v1 − v2)·n`).
    pub vn: f64,
    /// The contact points' tangential relative velocity before, `g_t = g − (g·n) n`.
    pub gt: [f64; 3],
    /// Energy lost: `(1 − r²) μ (g·n)²/2 + (1 − β²) μ_t |g_t|²/2`.
    pub energy_loss: f64,
}

/// The collision of two rough spheres with constant normal and tangential restitution
/// (PHYSICS-3D.md §1): with `n` the unit vector from sphere 2 to sphere 1 and the contact
/// points' relative velocity `g = v1 − v2 − (a1 ω1 + a2 ω2) × n`, `g·n → −r g·n` and
/// `g_t → −β g_t` by the impulse on sphere 1 `P = −μ (1 + r)(g·n) n − μ_t (1 + β) g_t`,
/// `1/μ = 1/m1 + 1/m2`, `1/μ_t = 1/m1 + 1/m2 + a1²/I1 + a2²/I2`; `v1 += P/m1`,
/// `v2 −= P/m2`, `ω1,2 −= (a1,2/I1,2) n × P`. Momentum and the angular momentum
/// `Σ (m r × v + I ω)` are conserved. With `n` in the x–y plane and `ω` along z it is the
/// disks' rule ([`rough_collide`], `t = ẑ × n`). `β = −1` gives [`collide`]'s velocities
/// and leaves the spins untouched.
pub fn rough_collide_3d(
    s1: RoughSphere,
    s2: RoughSphere,
    n: [f64; 3],
    r: f64,
    beta: f64,
) -> RoughSphereOutcome {
    let len = dot(n, n).sqrt();
    let n = n.map(|x| x / len);
    let dv: [f64; 3] = std::array::from_fn(|k| s1.v[k] - s2.v[k]);
    let vn = dot(dv, n);
    let spin: [f64; 3] = std::array::from_fn(|k| s1.a * s1.w[k] + s2.a * s2.w[k]);
    let sxn = cross(spin, n);
    let gt: [f64; 3] = std::array::from_fn(|k| dv[k] - sxn[k] - vn * n[k]);
    if vn >= 0.0 || vn.is_nan() {
        return RoughSphereOutcome {
            v1: s1.v,
            v2: s2.v,
            w1: s1.w,
            w2: s2.w,
            vn,
            gt,
            energy_loss: 0.0,
        };
    }
    let mu = s1.m * s2.m / (s1.m + s2.m);
    let mu_t = 1.0 / (1.0 / s1.m + 1.0 / s2.m + s1.a * s1.a / s1.i + s2.a * s2.a / s2.i);
    // Normal impulse magnitude (negative) as in `collide`; the tangential one a vector.
    let jn = (1.0 + r) * mu * vn;
    let kt = (1.0 + beta) * mu_t;
    let jt: [f64; 3] = gt.map(|x| kt * x);
    let (n1, n2) = (jn / s1.m, jn / s2.m);
    // n × P = −n × jt (the normal part has no torque).
    let nxj = cross(n, jt);
    RoughSphereOutcome {
        v1: std::array::from_fn(|k| s1.v[k] - n1 * n[k] - jt[k] / s1.m),
        v2: std::array::from_fn(|k| s2.v[k] + n2 * n[k] + jt[k] / s2.m),
        w1: std::array::from_fn(|k| s1.w[k] + s1.a / s1.i * nxj[k]),
        w2: std::array::from_fn(|k| s2.w[k] + s2.a / s2.i * nxj[k]),
        vn,
        gt,
        energy_loss: 0.5 * (1.0 - r * r) * mu * vn * vn
            + 0.5 * (1.0 - beta * beta) * mu_t * dot(gt, gt),
    }
}

/// Wraps a coordinate into `[0, l)`.
#[inline(always)]
pub fn wrap(x: f64, l: f64) -> f64 {
    if x >= l {
        let y = x - l;
        if y < l { y } else { x.rem_euclid(l) }
    } else if x < 0.0 {
        let y = x + l;
        // `x + l` can round up to `l` for tiny negative `x`.
        if y < l && y >= 0.0 {
            y
        } else if y >= l {
            l.next_down()
        } else {
            x.rem_euclid(l)
        }
    } else {
        x
    }
}

/// First time `t ≥ 0` at which `p(t) = α t² + β t + γ`, with `γ ≤ 0`, reaches zero while
/// rising (∞ if never), without cancellation: of the roots `q/α` and `γ/q`,
/// `q = −(β + sign(β) √(β² − 4αγ))/2`, the one that is wanted never subtracts like terms.
#[inline]
pub fn first_rise(alpha: f64, beta: f64, gamma: f64) -> f64 {
    if gamma == 0.0 {
        // At the boundary: leaving now, or after dipping below and coming back.
        return if beta > 0.0 || (beta == 0.0 && alpha > 0.0) {
            0.0
        } else if beta < 0.0 && alpha > 0.0 {
            -beta / alpha
        } else {
            f64::INFINITY
        };
    }
    if alpha == 0.0 {
        return if beta > 0.0 {
            -gamma / beta
        } else {
            f64::INFINITY
        };
    }
    let disc = beta * beta - 4.0 * alpha * gamma;
    if disc < 0.0 {
        // Only possible for α < 0: p stays below zero.
        return f64::INFINITY;
    }
    let sq = disc.sqrt();
    if alpha > 0.0 {
        // One negative and one positive root.
        if beta >= 0.0 {
            -2.0 * gamma / (beta + sq)
        } else {
            (sq - beta) / (2.0 * alpha)
        }
    } else if beta > 0.0 {
        // Two positive roots: the smaller, 2|γ|/(β + √D).
        -2.0 * gamma / (beta + sq)
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_image_example_from_physics_md() {
        assert_eq!(min_image(150.0, 160.0), -10.0);
        assert_eq!(min_image(-155.0, 160.0), 5.0);
    }

    #[test]
    fn head_on_contact_time() {
        // Two disks 10 apart along x approaching at relative speed 2, sigma 2: t = 4.
        let t = contact_time([-10.0, 0.0], [2.0, 0.0], 2.0).unwrap();
        assert_eq!(t, 4.0);
    }
}

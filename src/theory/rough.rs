//! Homogeneous cooling of rough disks in the Maxwellian (mean-field) approximation,
//! 2D (PHYSICS.md §7).
//!
//! Equal disks of mass `m`, radius `a`, moment of inertia `I = q m a²`, constant normal
//! and tangential restitution `r` and `β`; `η = q(1+β)/(2(1+q))`. With the translational
//! temperature `T_tr = m⟨v_x²⟩` (two degrees of freedom) and the rotational one
//! `T_rot = I⟨ω²⟩` (one), averaging the energy change of one collision over two
//! independent Maxwellians with the collision weight `|g_n|` gives, per collision per
//! particle `C` (`dC = ω_E(T_tr) dt`),
//!
//! ```text
//! dT_tr/dC  = −A T_tr + B T_rot,          A = (1 − r²)/2 + η(1 − η),
//! dT_rot/dC = 2 (B T_tr − Γ T_rot),       B = η²/q,   Γ = (η/q)(1 − η/q).
//! ```
//!
//! This is the structure of Luding, Huthmann, McNamara & Zippelius, PRE 58, 3416
//! (1998) (Huthmann & Zippelius, PRE 56, R6275 (1997) in 3D): a linear system in the
//! collision count, so `T_rot/T_tr` tends to the root `R` of `B R² + (2Γ − A) R − 2B = 0`
//! and both temperatures then fall by the same factor `exp(−(A − B R) C)` (Haff's law in
//! time). The coefficients here are derived for disks (2 translational, 1 rotational
//! degree of freedom) and checked independently by [`monte_carlo_rates`], which averages
//! the engine's own collision rule over Maxwellians. `β = −1` gives `η = 0`: the smooth
//! `(1 − r²)/2` and rotation untouched.

use crate::core::kinematics::{RoughDisk, rough_collide};
use crate::observe::stats::MeanSe;

/// The mean-field coefficients of one `(r, β, q)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughCooling {
    /// `A = (1 − r²)/2 + η(1 − η)`.
    pub a: f64,
    /// `B = η²/q`.
    pub b: f64,
    /// `Γ = (η/q)(1 − η/q)`.
    pub gamma: f64,
}

impl RoughCooling {
    /// Coefficients for normal restitution `r`, tangential `beta` and `I = q m a²`.
    pub fn new(r: f64, beta: f64, q: f64) -> Self {
        let eta = q * (1.0 + beta) / (2.0 * (1.0 + q));
        RoughCooling {
            a: 0.5 * (1.0 - r * r) + eta * (1.0 - eta),
            b: eta * eta / q,
            gamma: eta / q * (1.0 - eta / q),
        }
    }

    /// `(dT_tr/dC, dT_rot/dC)` at `(T_tr, T_rot)`.
    pub fn rates(&self, t_tr: f64, t_rot: f64) -> (f64, f64) {
        (
            -self.a * t_tr + self.b * t_rot,
            2.0 * (self.b * t_tr - self.gamma * t_rot),
        )
    }

    /// The asymptotic `R = T_rot/T_tr`: the positive root of
    /// `B R² + (2Γ − A) R − 2B = 0` (`0` for smooth disks, `B = 0`).
    pub fn ratio(&self) -> f64 {
        let p = self.a - 2.0 * self.gamma;
        if self.b == 0.0 {
            return 0.0;
        }
        // Written without cancellation: R = 4B / (√(p² + 8B²) − p) for p > 0.
        let s = (p * p + 8.0 * self.b * self.b).sqrt();
        if p > 0.0 {
            4.0 * self.b / (s - p).max(f64::MIN_POSITIVE)
        } else {
            (p + s) / (2.0 * self.b)
        }
    }

    /// The late-time cooling rate `−d ln T/dC = A − B R` (both temperatures).
    pub fn decay(&self) -> f64 {
        self.a - self.b * self.ratio()
    }

    /// `(T_tr, T_rot)` after `c` collisions per particle from `(t_tr, t_rot)`: the exact
    /// solution of the linear system, by its two real eigenvalues (the off-diagonal
    /// product `2B²` is never negative).
    pub fn evolve(&self, t_tr: f64, t_rot: f64, c: f64) -> (f64, f64) {
        let (m11, m12, m21, m22) = (-self.a, self.b, 2.0 * self.b, -2.0 * self.gamma);
        let half_tr = 0.5 * (m11 + m22);
        let disc = (0.25 * (m11 - m22).powi(2) + m12 * m21).sqrt();
        let (l1, l2) = (half_tr + disc, half_tr - disc);
        if disc == 0.0 {
            return (t_tr * (m11 * c).exp(), t_rot * (m22 * c).exp());
        }
        // exp(M c) = (e1 (M − l2) − e2 (M − l1)) / (l1 − l2).
        let (e1, e2) = ((l1 * c).exp(), (l2 * c).exp());
        let k = 1.0 / (l1 - l2);
        let p = |mij: f64, diag: bool| {
            let d = if diag { 1.0 } else { 0.0 };
            k * (e1 * (mij - l2 * d) - e2 * (mij - l1 * d))
        };
        (
            p(m11, true) * t_tr + p(m12, false) * t_rot,
            p(m21, false) * t_tr + p(m22, true) * t_rot,
        )
    }
}

/// The rates of [`RoughCooling::rates`] without the formulas: pairs of equal disks
/// (`m = 1`, `a = 1`, `I = q`) with velocities and spins drawn from independent
/// Maxwellians at `(t_tr, t_rot)` and a uniform contact direction, each weighted by its
/// approach speed `max(0, −g_n)` (the Boltzmann collision rate), pushed through
/// [`rough_collide`]. Returns `(dT_tr/dC, dT_rot/dC)` as ratio estimates
/// `Σ w ΔE / Σ w` (halved for the translational temperature, which has two degrees of
/// freedom per disk against one rotational) with their standard errors (delta method).
/// Exact for the Maxwellian approximation up to its sampling error.
pub fn monte_carlo_rates(
    r: f64,
    beta: f64,
    q: f64,
    t_tr: f64,
    t_rot: f64,
    samples: usize,
    seed: u64,
) -> (MeanSe, MeanSe) {
    use crate::core::draw::gaussian;
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (sv, sw_) = (t_tr.sqrt(), (t_rot / q).sqrt());
    let (mut sw, mut sw2) = (0.0, 0.0);
    let mut acc = [[0.0f64; 3]; 2]; // Σ w x, Σ (w x)², Σ w · w x, per rate
    for _ in 0..samples {
        let mut draw = || RoughDisk {
            v: [sv * gaussian(&mut rng), sv * gaussian(&mut rng)],
            w: sw_ * gaussian(&mut rng),
            m: 1.0,
            a: 1.0,
            i: q,
        };
        let (d1, d2) = (draw(), draw());
        let (nx, ny) = (gaussian(&mut rng), gaussian(&mut rng));
        let len = (nx * nx + ny * ny).sqrt();
        let n = [nx / len, ny / len];
        let g = (d1.v[0] - d2.v[0]) * n[0] + (d1.v[1] - d2.v[1]) * n[1];
        let w = (-g).max(0.0);
        sw += w;
        sw2 += w * w;
        if w == 0.0 {
            continue;
        }
        let o = rough_collide(d1, d2, n, r, beta);
        let ke = |v: [f64; 2]| 0.5 * (v[0] * v[0] + v[1] * v[1]);
        let de_tr = ke(o.v1) + ke(o.v2) - ke(d1.v) - ke(d2.v);
        let de_rot = 0.5 * q * (o.w1 * o.w1 + o.w2 * o.w2 - d1.w * d1.w - d2.w * d2.w);
        for (k, x) in [0.5 * de_tr, de_rot].into_iter().enumerate() {
            acc[k][0] += w * x;
            acc[k][1] += (w * x) * (w * x);
            acc[k][2] += w * (w * x);
        }
    }
    let n = samples as f64;
    (
        weighted_ratio(acc[0], sw, sw2, n),
        weighted_ratio(acc[1], sw, sw2, n),
    )
}

/// The ratio estimate `R = ȳ/w̄` of `n` weighted samples `y = w x` and its standard
/// error, from `a = [Σ w x, Σ (w x)², Σ w (w x)]`, `sw = Σ w` and `sw2 = Σ w²`:
/// `Var R ≈ (Var y − 2R Cov(y, w) + R² Var w)/(n w̄²)` (the delta method).
pub(crate) fn weighted_ratio(a: [f64; 3], sw: f64, sw2: f64, n: f64) -> MeanSe {
    let (wm, ym) = (sw / n, a[0] / n);
    let ratio = ym / wm;
    let var_y = a[1] / n - ym * ym;
    let var_w = sw2 / n - wm * wm;
    let cov = a[2] / n - ym * wm;
    let var = (var_y - 2.0 * ratio * cov + ratio * ratio * var_w) / (n * wm * wm);
    MeanSe {
        mean: ratio,
        se: var.max(0.0).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_limit_and_elastic_fixed_point() {
        let s = RoughCooling::new(0.9, -1.0, 0.5);
        assert_eq!((s.b, s.gamma), (0.0, 0.0));
        assert!((s.a - 0.5 * (1.0 - 0.81)).abs() < 1e-15);
        // r = β = 1: equipartition T_rot = T_tr is the fixed point, no cooling.
        let e = RoughCooling::new(1.0, 1.0, 0.5);
        assert!((e.ratio() - 1.0).abs() < 1e-12, "{}", e.ratio());
        assert!(e.decay().abs() < 1e-12);
        let (a, b) = e.rates(1.0, 1.0);
        assert!(a.abs() < 1e-15 && b.abs() < 1e-15);
    }

    #[test]
    fn evolve_solves_the_system() {
        let s = RoughCooling::new(0.8, 0.3, 0.4);
        // Against a fine RK4 integration of the rates.
        let (mut x, mut y) = (1.0, 0.2);
        let h = 1e-3;
        for _ in 0..20_000 {
            (x, y) = crate::theory::rk4_step2(|x, y| s.rates(x, y), x, y, h);
        }
        let (ex, ey) = s.evolve(1.0, 0.2, 20.0);
        assert!((ex / x - 1.0).abs() < 1e-10 && (ey / y - 1.0).abs() < 1e-10);
        // Late times: the ratio tends to R and both decay at A − B R.
        let (a1, b1) = s.evolve(1.0, 0.2, 150.0);
        let (a2, _) = s.evolve(1.0, 0.2, 151.0);
        assert!((b1 / a1 / s.ratio() - 1.0).abs() < 1e-9);
        assert!(((a1 / a2).ln() - s.decay()).abs() < 1e-9);
    }
}

/// One checkpoint of [`boltzmann_dsmc`].
#[derive(Clone, Copy, Debug)]
pub struct DsmcPoint {
    /// Collisions per particle.
    pub c: f64,
    /// `T_tr(C)/T_tr(0)`.
    pub t_tr: f64,
    /// `T_rot/T_tr`.
    pub ratio: f64,
}

/// The homogeneous Boltzmann equation of rough disks solved by direct simulation Monte
/// Carlo (Bird's scheme without space): `n` equal disks (`m = a = 1`, `I = q`) from
/// equipartition at `T = 1`; a candidate pair and a uniform contact direction are
/// accepted with probability `max(0, −g_n)/g_max`, `g_max = 2 max|v|` (a strict bound,
/// so the sampling is exact), and collide by [`rough_collide`]. Molecular chaos holds by
/// construction while the distribution is free to leave the Maxwellian: the exact
/// Boltzmann answer that the mean field approximates. Since the rule is linear in the
/// velocities, all velocities and spins are rescaled to `T_tr = 1` at each checkpoint
/// (the evolution in `C` is unchanged; it keeps `g_max` tight). Checkpoints every whole
/// collision per particle up to `c1`. The total momentum is set to zero at the start.
pub fn boltzmann_dsmc(r: f64, beta: f64, q: f64, n: usize, c1: f64, seed: u64) -> Vec<DsmcPoint> {
    use crate::core::draw::gaussian;
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut d: Vec<RoughDisk> = (0..n)
        .map(|_| RoughDisk {
            v: [gaussian(&mut rng), gaussian(&mut rng)],
            w: gaussian(&mut rng) / q.sqrt(),
            m: 1.0,
            a: 1.0,
            i: q,
        })
        .collect();
    // Zero total momentum: the centre of mass's energy does not cool and would pass for
    // heat late in the run (it did: −10 % in the ratio at n = 2000 before this).
    let mean = |k: usize| d.iter().map(|x| x.v[k]).sum::<f64>() / n as f64;
    let (mx, my) = (mean(0), mean(1));
    for x in &mut d {
        x.v = [x.v[0] - mx, x.v[1] - my];
    }
    let speed = |x: &RoughDisk| (x.v[0] * x.v[0] + x.v[1] * x.v[1]).sqrt();
    let temps = |d: &[RoughDisk]| {
        let tt = d
            .iter()
            .map(|x| 0.5 * (x.v[0] * x.v[0] + x.v[1] * x.v[1]))
            .sum::<f64>();
        let tr = d.iter().map(|x| q * x.w * x.w).sum::<f64>();
        (tt / n as f64, tr / n as f64)
    };
    let (t0, w0) = temps(&d);
    let mut out = vec![DsmcPoint {
        c: 0.0,
        t_tr: 1.0,
        ratio: w0 / t0,
    }];
    let mut scale = t0; // T_tr(C)/T_tr(0) accumulated over the rescalings
    let rescale = |d: &mut [RoughDisk], t: f64| {
        let s = 1.0 / t.sqrt();
        for x in d.iter_mut() {
            x.v = [x.v[0] * s, x.v[1] * s];
            x.w *= s;
        }
    };
    rescale(&mut d, t0);
    let mut gmax = 2.0 * d.iter().map(speed).fold(0.0, f64::max);
    let per_point = n as u64 / 2; // collisions per unit of C
    let mut k = 1.0;
    while k <= c1 + 1e-9 {
        let mut done = 0;
        while done < per_point {
            let i = rng.random_range(0..n);
            let j = rng.random_range(0..n);
            if i == j {
                continue;
            }
            let phi = rng.random::<f64>() * std::f64::consts::TAU;
            let nv = [phi.cos(), phi.sin()];
            let g = (d[i].v[0] - d[j].v[0]) * nv[0] + (d[i].v[1] - d[j].v[1]) * nv[1];
            if g >= 0.0 || rng.random::<f64>() * gmax > -g {
                continue;
            }
            let o = rough_collide(d[i], d[j], nv, r, beta);
            d[i].v = o.v1;
            d[j].v = o.v2;
            d[i].w = o.w1;
            d[j].w = o.w2;
            gmax = gmax.max(2.0 * speed(&d[i])).max(2.0 * speed(&d[j]));
            done += 1;
        }
        let (tt, tr) = temps(&d);
        scale *= tt;
        out.push(DsmcPoint {
            c: k,
            t_tr: scale / t0,
            ratio: tr / tt,
        });
        rescale(&mut d, tt);
        gmax = 2.0 * d.iter().map(speed).fold(0.0, f64::max);
        k += 1.0;
    }
    out
}

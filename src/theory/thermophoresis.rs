//! First-order (heat-flux) collision integrals of a tracer in a host gas, 2D inelastic
//! hard disks: what makes the large disks drift to the cold side beyond the zeroth-order
//! (Enskog, Maxwellian) balance of [`super::tracer`].
//!
//! Both velocity distributions carry their first Sonine heat-flux distortion (Grad's
//! 13-moment form in 2D): host `f = n f_M(v; s)[1 + ε φ_s(v)]`, tracer
//! `f_0 = n_0 f_M(v_0; s_0)[1 + b φ_{s_0}(v_0)]`, `φ_s(v) = (v²/(2s²) − 2) v_z/s`,
//! `s² = T/m`; the kinetic heat fluxes are `q = 2 n m s³ ε` and `q_0 = 2 n_0 m_0 s_0³ b`,
//! and `φ` carries no mass flux. The tracer's momentum and heat-flux moments then obey,
//! to first order in gradients, with the collision rate `n_0 n χ_0 σ̄` of Enskog,
//!
//! - momentum: `∂_z(n_0 T_0) = F^(0) + n_0 n χ_0 σ̄ m_0 s² (p_ε ε + p_b b)`,
//! - heat flux: `∂_z(2 n_0 T_0²/m_0) = n_0 n χ_0 σ̄ m_0 s⁴ (q_ε ε + q_b b)`,
//!
//! (`F^(0)` the zeroth-order Enskog force of [`super::tracer`]); [`Coefficients`] holds
//! the four dimensionless collision integrals, in units of the host's `s`. The host's
//! `ε` follows from its own heat-flux moment, `∂_z(2 n T²/m) = n² χ σ m s⁴ q_self ε`,
//! with `q_self = q_ε + q_b` for a tracer identical to the host ([`q_self`]); for elastic
//! dilute disks `q_self = −2√π`, which is the conductivity `κ0 = (2/σ)√(T/(πm))`
//! (tested). For a tracer identical to the host, `b = ε` and `p_ε + p_b = 0` (momentum
//! conservation): the tracer follows the host exactly, as at zeroth order.
//!
//! Quadrature, deterministic: with `g = v_0 − v`, `v_0 = (s_0²/S²) g + (s_0/S) W`,
//! `S² = s_0² + s²`, `W` a standard 2D normal — Gauss–Hermite in `W` (5 points per axis,
//! exact for the polynomial degrees here), Gauss–Legendre in `|g|` on `[0, 10 S]`, the
//! trapezoid rule in the direction of `g`, Gauss–Legendre in the contact angle over the
//! approaching half. Converged to about 1e-10 (tested against the closed form of `p_ε`).

use std::f64::consts::PI;

/// The four first-order collision integrals (dimensionless; host thermal speed `s = 1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Momentum given to the tracer per unit of the host's heat-flux amplitude `ε`.
    pub p_eps: f64,
    /// … per unit of the tracer's own amplitude `b`.
    pub p_b: f64,
    /// Tracer heat-flux moment production per unit `ε`.
    pub q_eps: f64,
    /// … per unit `b`.
    pub q_b: f64,
}

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton on `P_n`).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    (p0, p1) = (p1, p2);
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Five-point Gauss–Hermite rule for the standard normal (probabilists' `He_5`; nodes
/// `0, ±√(5 ± √10)`, weights `5!/(25 He_4(x)²)`).
fn gauss_hermite5() -> [(f64, f64); 5] {
    let he4 = |x: f64| x.powi(4) - 6.0 * x * x + 3.0;
    let node = |x: f64| (x, 120.0 / (25.0 * he4(x).powi(2)));
    let (a, b) = ((5.0 - 10f64.sqrt()).sqrt(), (5.0 + 10f64.sqrt()).sqrt());
    [node(-b), node(-a), node(0.0), node(a), node(b)]
}

/// The collision integrals for tracer mass `m0_over_m` times the host's, thermal-speed
/// ratio `theta2 = s_0²/s² = (T_0/T)(m/m_0)` and restitution `r`.
pub fn coefficients(m0_over_m: f64, theta2: f64, r: f64) -> Coefficients {
    let s2 = theta2 + 1.0;
    let big_s = s2.sqrt();
    let (a_g, tau) = (theta2 / s2, (theta2 / s2).sqrt());
    let theta = theta2.sqrt();
    let mu = 1.0 / (1.0 + m0_over_m);
    let gh = gauss_hermite5();
    let radial: Vec<(f64, f64)> = gauss_legendre(120)
        .into_iter()
        .map(|(x, w)| (5.0 * big_s * (x + 1.0), 5.0 * big_s * w))
        .collect();
    let contact: Vec<(f64, f64)> = gauss_legendre(24)
        .into_iter()
        .map(|(x, w)| (PI + 0.5 * PI * x, 0.5 * PI * w))
        .collect();
    let n_alpha = 48;
    let mut acc = [0.0f64; 4];
    for &(g, wg) in &radial {
        // Density of g in polar form: |g| e^{−g²/2S²}/(2π S²) d|g| dα.
        let dens = g * (-g * g / (2.0 * s2)).exp() / (2.0 * PI * s2) * wg;
        for ia in 0..n_alpha {
            let alpha = 2.0 * PI * ia as f64 / n_alpha as f64;
            let wa = 2.0 * PI / n_alpha as f64;
            let gv = [g * alpha.cos(), g * alpha.sin()];
            for &(wx, px) in &gh {
                for &(wz, pz) in &gh {
                    let v0 = [a_g * gv[0] + tau * wx, a_g * gv[1] + tau * wz];
                    let v = [v0[0] - gv[0], v0[1] - gv[1]];
                    let phi = (0.5 * (v[0] * v[0] + v[1] * v[1]) - 2.0) * v[1];
                    let v02 = v0[0] * v0[0] + v0[1] * v0[1];
                    let phi0 = (v02 / (2.0 * theta2) - 2.0) * v0[1] / theta;
                    let base = dens * wa * px * pz;
                    for &(psi, wp) in &contact {
                        let gn = g * psi.cos(); // g·σ̂ < 0
                        let ang = alpha + psi;
                        let (sx, sz) = (ang.cos(), ang.sin());
                        let k = -mu * (1.0 + r) * gn;
                        let d = [k * sx, k * sz];
                        let v1 = [v0[0] + d[0], v0[1] + d[1]];
                        let d1 = d[1];
                        let d3 = 0.5 * (v1[0] * v1[0] + v1[1] * v1[1]) * v1[1] - 0.5 * v02 * v0[1];
                        let w = base * wp * (-gn);
                        acc[0] += w * d1 * phi;
                        acc[1] += w * d1 * phi0;
                        acc[2] += w * d3 * phi;
                        acc[3] += w * d3 * phi0;
                    }
                }
            }
        }
    }
    Coefficients {
        p_eps: acc[0],
        p_b: acc[1],
        q_eps: acc[2],
        q_b: acc[3],
    }
}

/// `q_self(r)`: the heat-flux moment production of a gas on itself per unit `ε`.
pub fn q_self(r: f64) -> f64 {
    let c = coefficients(1.0, 1.0, r);
    c.q_eps + c.q_b
}

/// Closed form of `p_ε` (the host's heat flux pushing a Maxwellian tracer), for the
/// test: the force is `(4/3) m_red (1 + r) χ σ̄ n_0 n ⟨|g| (v_z − v_0z) φ(v)⟩`, and the
/// Gaussian average reduces to moments of `|g|` (derived in the module's tests).
pub fn p_eps_closed_form(m0_over_m: f64, theta2: f64, r: f64) -> f64 {
    let s2 = theta2 + 1.0;
    let c = -1.0 / s2;
    let tau2 = theta2 / s2;
    let g5 = 0.5 * (2.0 * s2).powf(2.5) * 3.323_350_970_447_842_6; // ½ ⟨g⁵⟩, Γ(7/2)
    let g3 = 0.5 * (2.0 * s2).powf(1.5) * 1.329_340_388_179_137; // ½ ⟨g³⟩, Γ(5/2)
    let mean = -(c * c * c * g5 / 2.0 + (2.0 * c * tau2 - 2.0 * c) * g3);
    let mred_over_m0 = 1.0 / (1.0 + m0_over_m);
    4.0 / 3.0 * mred_over_m0 * (1.0 + r) * mean
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastic_self_production_is_the_dilute_conductivity() {
        // q = −κ0 ∂T/∂z with κ0 = (2/σ)√(T/(πm)) ⇔ q_self = −2√π.
        let q = q_self(1.0);
        assert!((q / (-2.0 * PI.sqrt()) - 1.0).abs() < 1e-9, "{q}");
    }

    #[test]
    fn identical_disks_conserve_momentum_and_the_force_matches_its_closed_form() {
        for r in [1.0, 0.9, 0.6] {
            let c = coefficients(1.0, 1.0, r);
            assert!((c.p_eps + c.p_b).abs() < 1e-10 * c.p_eps.abs(), "{r} {c:?}");
        }
        for (mr, th2, r) in [(8.0, 1.09 / 8.0, 0.95), (1.0, 1.0, 1.0), (0.5, 3.0, 0.7)] {
            let c = coefficients(mr, th2, r);
            let exact = p_eps_closed_form(mr, th2, r);
            assert!(
                (c.p_eps / exact - 1.0).abs() < 1e-9,
                "{mr} {} {exact}",
                c.p_eps
            );
        }
    }
}

/// The first-order terms of the tracer's balance across one face of the grid, for a
/// tracer of mass `m0` and contact distance `σ̄` in a host of mass `m` and diameter `σ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstOrder {
    /// The collision integrals at the tracer's temperature ratio.
    pub c: Coefficients,
    /// The host's own heat-flux production.
    pub q_self: f64,
    /// Tracer mass.
    pub m0: f64,
    /// Host mass.
    pub m: f64,
    /// Tracer–host contact distance.
    pub sigma_bar: f64,
    /// Host diameter.
    pub sigma: f64,
}

/// Host and tracer state on one face (mid values and differences across it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    /// Host number density.
    pub n: f64,
    /// Host temperature.
    pub t: f64,
    /// Host–host contact value.
    pub chi: f64,
    /// Tracer–host contact value.
    pub chi0: f64,
    /// Tracer temperature.
    pub t0: f64,
    /// Difference of the tracer temperature across the face.
    pub d_t0: f64,
    /// Difference of `2 n T²/m` across the face.
    pub d_host: f64,
}

impl FirstOrder {
    /// At tracer-to-host temperature ratio `gamma` and restitution `r`.
    pub fn new(m0: f64, m: f64, gamma: f64, r: f64, sigma_bar: f64, sigma: f64) -> Self {
        FirstOrder {
            c: coefficients(m0 / m, gamma * m / m0, r),
            q_self: q_self(r),
            m0,
            m,
            sigma_bar,
            sigma,
        }
    }

    /// The increment of `ln(n_0 T_0)` across a face, given its zeroth-order part:
    /// the two moment equations of the module docs solved for it and for `b`,
    /// `Δ ln A = [Δ^(0) + (C_p/A) ε h (p_ε − p_b q_ε/q_b) + β ΔT_0]/(1 − β T_0)`,
    /// `C_p/A = n χ_0 σ̄ m_0 s²/T_0`, `ε h = Δ(2nT²/m)/(n² χ σ m s⁴ q_self)`,
    /// `β = 2 p_b/(m_0 s² q_b)`.
    pub fn step(&self, zeroth: f64, f: &Face) -> f64 {
        let s2 = f.t / self.m;
        let cp = f.n * f.chi0 * self.sigma_bar * self.m0 * s2 / f.t0;
        let eps_h = f.d_host / (f.n * f.n * f.chi * self.sigma * self.m * s2 * s2 * self.q_self);
        let c = &self.c;
        let beta = 2.0 * c.p_b / (self.m0 * s2 * c.q_b);
        (zeroth + cp * eps_h * (c.p_eps - c.p_b * c.q_eps / c.q_b) + beta * f.d_t0)
            / (1.0 - beta * f.t0)
    }
}

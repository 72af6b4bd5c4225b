//! Uniform shear flow in 2D (PHYSICS-SHEAR.md §3): the Navier–Stokes reference scales,
//! the Enskog shear viscosity of disks, the dilute Grad solution of the steady state and
//! the sheet's Enskog Monte Carlo table of the dense steady state. The checks and the
//! reports compare against these functions. Flow along x, gradient along z, `σ = 2a`,
//! `T` the energy per disk of the peculiar motion, `n = N/A`, `φ` the area fraction.

use std::f64::consts::PI;

/// The dilute (Boltzmann, first Sonine) shear viscosity of disks,
/// `η₀ = √(mT/π)/(2σ)` (PHYSICS-SHEAR.md §3.1; Chapman & Cowling in 2D).
pub fn eta0(m: f64, t: f64, sigma: f64) -> f64 {
    (m * t / PI).sqrt() / (2.0 * sigma)
}

/// The reference collision frequency `ν₀ = n T/η₀ = 2√π n σ √(T/m)` (2D, §3.1): the
/// reduced shear rate is `a* = γ̇/ν₀`.
pub fn nu0(n: f64, sigma: f64, t: f64, m: f64) -> f64 {
    2.0 * PI.sqrt() * n * sigma * (t / m).sqrt()
}

/// The second-Sonine factor of the dilute elastic viscosity in 2D, `f_η = 1.022 ± 0.003`
/// (PHYSICS-SHEAR.md §3.1, a Monte Carlo of the sheet), and its stated uncertainty.
pub const SONINE_ETA: (f64, f64) = (1.022, 0.003);

/// Enskog's reduced shear viscosity `η* = η/η₀` of elastic disks at area fraction `φ`
/// with contact value `χ` (PHYSICS-SHEAR.md §3.1 at r = 1, d = 2, `a₂ = 0`):
/// `η_k* = (1 + φχ)/χ`, `η* = η_k* (1 + φχ) + 16 φ² χ/(2π)`, the kinetic part `η_k*`
/// multiplied by `sonine` (1 for the first-Sonine value the sheet tabulates, e.g.
/// 1.0323 at φ = 0.05; [`SONINE_ETA`] for the second-Sonine estimate). The sheet applies
/// the factor "on the kinetic part": here to `η_k*` and the collisional transfer it
/// carries, not to the instantaneous collisional term `γ*`.
pub fn enskog_eta_elastic(phi: f64, chi: f64, sonine: f64) -> f64 {
    let eta_k = (1.0 + phi * chi) / chi;
    let gamma = 16.0 * phi * phi * chi / PI;
    sonine * eta_k * (1.0 + phi * chi) + gamma / 2.0
}

/// The dilute steady state by Grad's method, linear in `P − p 1`, `a₂ = 0`
/// (PHYSICS-SHEAR.md §3.2), at restitution `r` in 2D: `(a*, P_xx/p, P_zz/p, P_xz/p, η*)`.
/// With `β = (1+r)(2d+3−3r)/(4d)` and `ζ* = (d+2)(1−r²)/(4d)`:
/// `a*² = d ζ* β²/(2(β−ζ*))`, `P_xx/p = 1 + (d−1)ζ*/β`, `P_zz/p = 1 − ζ*/β`,
/// `P_xz/p = −a*(1−ζ*/β)/β`, `η* = (1−ζ*/β)/β`.
pub fn grad_dilute(r: f64) -> (f64, f64, f64, f64, f64) {
    let d = 2.0;
    let beta = (1.0 + r) * (2.0 * d + 3.0 - 3.0 * r) / (4.0 * d);
    let zeta = (d + 2.0) * (1.0 - r * r) / (4.0 * d);
    let a = (d * zeta * beta * beta / (2.0 * (beta - zeta))).sqrt();
    let q = 1.0 - zeta / beta;
    (a, 1.0 + (d - 1.0) * zeta / beta, q, -a * q / beta, q / beta)
}

/// One row of the sheet's dilute DSMC table of steady uniform shear flow in 2D
/// (PHYSICS-SHEAR.md §3.2, computed for the sheet): the reduced shear rate
/// `a* = γ̇/ν₀`, `P_xx/p`, `P_xz/p`, `η* = η/η₀` and the cumulant `a₂` at restitution `r`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DiluteUsf {
    /// Restitution.
    pub r: f64,
    /// Reduced shear rate `a* = γ̇/ν₀`.
    pub a_star: f64,
    /// `P_xx/p`.
    pub pxx_p: f64,
    /// `P_xz/p` (negative).
    pub pxz_p: f64,
    /// `η/η₀`.
    pub eta: f64,
    /// Fourth cumulant of the velocity distribution.
    pub a2: f64,
}

/// The dilute DSMC table of PHYSICS-SHEAR.md §3.2 (2D, `P_zz/p = 2 − P_xx/p`).
pub const DILUTE_USF: [DiluteUsf; 4] = [
    dilute(0.95, 0.2302, 1.0491, -0.2147, 0.932, 0.034),
    dilute(0.9, 0.3333, 1.0954, -0.2925, 0.877, 0.073),
    dilute(0.8, 0.4943, 1.1801, -0.3841, 0.777, 0.160),
    dilute(0.7, 0.6301, 1.2572, -0.4374, 0.694, 0.245),
];

const fn dilute(r: f64, a_star: f64, pxx_p: f64, pxz_p: f64, eta: f64, a2: f64) -> DiluteUsf {
    DiluteUsf {
        r,
        a_star,
        pxx_p,
        pxz_p,
        eta,
        a2,
    }
}

/// The DSMC row at restitution `r`, if tabulated.
pub fn dilute_usf(r: f64) -> Option<DiluteUsf> {
    DILUTE_USF.iter().copied().find(|s| (s.r - r).abs() < 1e-9)
}

/// The sheet's stated accuracy of a dilute extrapolation against the DSMC table
/// (PHYSICS-SHEAR.md §4.5): 1 % relative.
pub const DILUTE_USF_ACCURACY: f64 = 0.01;

/// One state of the sheet's dense Enskog table (PHYSICS-SHEAR.md §3.3, Enskog Monte Carlo
/// with Henderson's χ): `T* = T/(m γ̇² σ²)`, `μ = −P_xz/p`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct EnskogUsf {
    /// Area fraction.
    pub phi: f64,
    /// Restitution.
    pub r: f64,
    /// Reduced shear rate `a* = γ̇/ν₀`.
    pub a_star: f64,
    /// Reduced temperature `T* = T/(m γ̇² σ²)`.
    pub t_star: f64,
    /// `p/(nT)`.
    pub z: f64,
    /// `P_xx/p`.
    pub pxx_p: f64,
    /// Friction coefficient `μ = −P_xz/p`.
    pub mu: f64,
    /// `η/η₀`.
    pub eta: f64,
}

/// The dense Enskog USF table of PHYSICS-SHEAR.md §3.3 (2D).
pub const ENSKOG_USF: [EnskogUsf; 7] = [
    usf(0.1, 0.9, 0.349, 40.27, 1.227, 1.078, 0.273, 0.960),
    usf(0.2, 0.9, 0.352, 9.888, 1.554, 1.056, 0.263, 1.159),
    usf(0.3, 0.9, 0.341, 4.690, 2.045, 1.038, 0.261, 1.563),
    usf(0.1, 0.8, 0.523, 17.94, 1.217, 1.149, 0.362, 0.843),
    usf(0.2, 0.8, 0.529, 4.388, 1.536, 1.110, 0.354, 1.029),
    usf(0.3, 0.8, 0.514, 2.063, 2.024, 1.074, 0.355, 1.399),
    usf(0.2, 0.7, 0.687, 2.604, 1.518, 1.162, 0.413, 0.914),
];

#[allow(clippy::too_many_arguments)]
const fn usf(
    phi: f64,
    r: f64,
    a_star: f64,
    t_star: f64,
    z: f64,
    pxx_p: f64,
    mu: f64,
    eta: f64,
) -> EnskogUsf {
    EnskogUsf {
        phi,
        r,
        a_star,
        t_star,
        z,
        pxx_p,
        mu,
        eta,
    }
}

/// The table's state at `(φ, r)`, if tabulated.
pub fn enskog_usf(phi: f64, r: f64) -> Option<EnskogUsf> {
    ENSKOG_USF
        .iter()
        .copied()
        .find(|s| (s.phi - phi).abs() < 1e-9 && (s.r - r).abs() < 1e-9)
}

/// The sheet's stated accuracy of the dense table against a simulation
/// (PHYSICS-SHEAR.md §4.5, a judgement: Enskog neglects velocity correlations):
/// relative, for `a*`, `P_xx/p` and `μ`, and for `T*`.
pub const ENSKOG_USF_ACCURACY: (f64, f64) = (0.03, 0.06);

/// The reduced rheology of one stretch of a sheared run of equal disks (mass `m`,
/// diameter `σ`, `n_disks` in area `area`) at rate `γ̇`, from its pressure tensor:
/// `T = (P^kin_xx + P^kin_zz) A/(2N)`, `p = (P_xx + P_zz)/2`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rheology {
    /// `a* = γ̇/ν₀(T)`.
    pub a_star: f64,
    /// `T* = T/(m γ̇² σ²)`.
    pub t_star: f64,
    /// `p/(nT)`.
    pub z: f64,
    /// `P_xx/p`.
    pub pxx_p: f64,
    /// `P_zz/p`.
    pub pzz_p: f64,
    /// `μ = −P_xz/p`.
    pub mu: f64,
    /// `η/η₀(T)` with `η = −P_xz/γ̇`.
    pub eta: f64,
}

/// [`Rheology`] from the kinetic (`kin`) and total (`tot`) tensors `[xx, zz, xz]`.
pub fn rheology(
    kin: [f64; 3],
    tot: [f64; 3],
    rate: f64,
    n_disks: f64,
    area: f64,
    m: f64,
    sigma: f64,
) -> Rheology {
    let t = (kin[0] + kin[1]) * area / (2.0 * n_disks);
    let n = n_disks / area;
    let p = 0.5 * (tot[0] + tot[1]);
    let eta = -tot[2] / rate;
    Rheology {
        a_star: rate / nu0(n, sigma, t, m),
        t_star: t / (m * rate * rate * sigma * sigma),
        z: p / (n * t),
        pxx_p: tot[0] / p,
        pzz_p: tot[1] / p,
        mu: -tot[2] / p,
        eta: eta / eta0(m, t, sigma),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sheet_s_elastic_enskog_viscosities_and_grad_table() {
        // PHYSICS-SHEAR.md §3.1: 1.0323, 1.0889, 1.3036 at φ = 0.05, 0.1, 0.2.
        for (phi, chi, eta) in [
            (0.05, 1.0838, 1.0323),
            (0.1, 1.1806, 1.0889),
            (0.2, 1.4258, 1.3036),
        ] {
            assert!(
                (enskog_eta_elastic(phi, chi, 1.0) - eta).abs() < 2e-4,
                "{phi}"
            );
        }
        // §3.2, Grad columns at r = 0.9: a* 0.3271, P_xx/p 1.0930, P_xz/p −0.2905, η* 0.888.
        let (a, pxx, pzz, pxz, eta) = grad_dilute(0.9);
        assert!((a - 0.3271).abs() < 2e-4);
        assert!((pxx - 1.0930).abs() < 2e-4);
        assert!((pzz - (2.0 - pxx)).abs() < 1e-12);
        assert!((pxz + 0.2905).abs() < 2e-4);
        assert!((eta - 0.888).abs() < 1e-3);
    }

    #[test]
    fn the_dsmc_table_is_consistent_with_itself() {
        // Dilute: p = nT, so η* = −P_xz/(p a*) in every row (to the table's digits),
        // and the DSMC a* lies above Grad's by 1–6 % (§3.2).
        for row in DILUTE_USF {
            assert!(
                (-row.pxz_p / row.a_star - row.eta).abs() < 1.5e-3,
                "{}",
                row.r
            );
            let grad = grad_dilute(row.r).0;
            assert!(row.a_star > grad && row.a_star < 1.07 * grad, "{}", row.r);
        }
        assert_eq!(dilute_usf(0.8).map(|d| d.a_star), Some(0.4943));
    }
}

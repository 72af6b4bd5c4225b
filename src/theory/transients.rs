//! Self-diffusion and the velocity autocorrelation (PHYSICS.md §10.4).

use super::{Sp, enskog_omega};

/// Initial slope of `ψ(t) = C(t)/C(0)` for a disk of species `i`, from the rates
/// `omega[i][j]` at which one `i` disk collides with `j` disks:
/// `ψ'(0) = −Σ_j ω_ij (2μ_ij/m_i)(1 + r)/2`, `μ_ij = m_i m_j/(m_i + m_j)`.
///
/// Exact in elastic equilibrium with the measured rates (per collision
/// `⟨v_i·Δv_i⟩ = −(1 + r)·2μ_ij T/m_i²`: the flux-weighted `⟨g_n²⟩ = 2T/μ_ij`, the centre
/// of mass independent of the relative velocity); for `r < 1` or a driven state the same
/// under molecular chaos and a Maxwellian. Equal disks: `−ω(1 + r)/2`.
pub fn vacf_initial_slope(masses: &[f64], omega: &[Vec<f64>], i: usize, r: f64) -> f64 {
    vacf_slope_weights(masses, i, r)
        .iter()
        .zip(&omega[i])
        .map(|(w, o)| w * o)
        .sum()
}

/// The weights `w_j = −(2μ_ij/m_i)(1 + r)/2` of [`vacf_initial_slope`], `ψ'(0) = Σ_j w_j ω_ij`
/// (so a measured slope's SE follows from the rates' blocks).
pub fn vacf_slope_weights(masses: &[f64], i: usize, r: f64) -> Vec<f64> {
    let mi = masses[i];
    masses
        .iter()
        .map(|&mj| -2.0 * mj / (mi + mj) * (1.0 + r) / 2.0)
        .collect()
}

/// Enskog self-diffusion of species `i` in the first Sonine approximation, 2D:
/// `D_i = T_i/(m_i λ_i)` with `λ_i = Σ_j (2μ_ij/m_i) ω_ij^E` the elastic decay rate of an
/// exponential VACF and `ω_ij^E` Enskog's rates with the Jenkins–Mancini `χ_ij`
/// ([`enskog_omega`]). For equal disks `λ = ω_E` and `D_E = (1/(2nσχ))√(T/(πm))`
/// [Gass, J. Chem. Phys. 54, 1898 (1971)]; for a mixture it is Blanc's law over the
/// binary coefficients `D_ij = (1/(2nσ_ijχ_ij))√(T/(2πμ_ij))` [D here].
pub fn enskog_self_diffusion(sp: &[Sp], i: usize) -> f64 {
    let mi = sp[i].m;
    let lambda: f64 = (0..sp.len())
        .map(|j| {
            let mu = mi * sp[j].m / (mi + sp[j].m);
            2.0 * mu / mi * enskog_omega(sp, i, j)
        })
        .sum();
    sp[i].t / (mi * lambda)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_disks_reduce_to_gass() {
        // ν = 0.2, a = 1, m = 1, T = 1: D_E = (1/(2nσχ))√(T/(πm)).
        let nu = 0.2;
        let n = nu / std::f64::consts::PI;
        let sp = [Sp {
            a: 1.0,
            m: 1.0,
            n,
            t: 1.0,
        }];
        let chi = super::super::chi(&sp, 0, 0);
        let gass = 1.0 / (2.0 * n * 2.0 * chi) * (1.0 / std::f64::consts::PI).sqrt();
        assert!((enskog_self_diffusion(&sp, 0) / gass - 1.0).abs() < 1e-12);
        let w = enskog_omega(&sp, 0, 0);
        assert!((vacf_initial_slope(&[1.0], &[vec![w]], 0, 1.0) + w).abs() < 1e-12);
        assert!((vacf_initial_slope(&[1.0], &[vec![w]], 0, 0.8) + 0.9 * w).abs() < 1e-12);
    }
}

//! Size distributions (PHYSICS.md §8): Jenkins–Mancini for a continuous distribution of
//! radii, as moments and disk by disk, and equipartition at fixed total momentum.

use super::jm_chi;
use std::f64::consts::PI;

/// Number moments `(⟨a⟩, ⟨a²⟩)` of a list of radii.
pub fn radius_moments(radii: &[f64]) -> (f64, f64) {
    let n = radii.len() as f64;
    (
        radii.iter().sum::<f64>() / n,
        radii.iter().map(|a| a * a).sum::<f64>() / n,
    )
}

/// Compressibility of hard disks with a radius distribution in the Jenkins–Mancini
/// approximation, from its moments (PHYSICS.md §8): `Z = 1 + 2ν g̃`,
/// `g̃ = (1 + A)/(2(1 − ν)) + (9/16) A ν/(1 − ν)²`, `A = ⟨a⟩²/⟨a²⟩`. One size: Henderson.
pub fn jm_z_moments(nu: f64, a1: f64, a2: f64) -> f64 {
    let a = a1 * a1 / a2;
    let g = (1.0 + a) / (2.0 * (1.0 - nu)) + 9.0 / 16.0 * a * nu / (1.0 - nu).powi(2);
    1.0 + 2.0 * nu * g
}

/// The same compressibility summed disk by disk, every disk its own species at equal
/// temperature: `Z = 1 + (π/(2 N A)) Σ_ij σ_ij² χ_ij` (`A` the box area), with the JM
/// `χ_ij` of the list's moments. Equal to [`jm_z_moments`] up to the `1/N` of the
/// self-pair (kept: the sum runs over ordered pairs `i ≠ j` as in a real gas).
pub fn jm_z_disks(radii: &[f64], area: f64) -> f64 {
    let (a1, a2) = radius_moments(radii);
    let nu = radii.iter().map(|a| PI * a * a).sum::<f64>() / area;
    let n = radii.len() as f64;
    let mut s = 0.0;
    for (i, &ai) in radii.iter().enumerate() {
        for (j, &aj) in radii.iter().enumerate() {
            if i != j {
                s += (ai + aj).powi(2) * jm_chi(nu, ai, aj, a1, a2);
            }
        }
    }
    1.0 + PI / (2.0 * n * area) * s
}

/// Enskog collision rate of each disk with all others in equilibrium at temperature `t`
/// (PHYSICS.md §2.4 disk by disk): `ω_i = Σ_{j≠i} (1/A) σ_ij χ_ij √(2π t (1/m_i + 1/m_j))`,
/// JM `χ_ij` from the list's moments.
pub fn enskog_rates_disks(radii: &[f64], masses: &[f64], area: f64, t: f64) -> Vec<f64> {
    let (a1, a2) = radius_moments(radii);
    let nu = radii.iter().map(|a| PI * a * a).sum::<f64>() / area;
    (0..radii.len())
        .map(|i| {
            let mut s = 0.0;
            for j in 0..radii.len() {
                if i != j {
                    let sig = radii[i] + radii[j];
                    s += sig
                        * jm_chi(nu, radii[i], radii[j], a1, a2)
                        * (2.0 * PI * t * (1.0 / masses[i] + 1.0 / masses[j])).sqrt();
                }
            }
            s / area
        })
        .collect()
}

/// Equipartition with the total momentum fixed at zero (exact, microcanonical,
/// PHYSICS.md §8): `⟨m_i v_i²/2⟩ = k_B T (1 − m_i/M)` with `k_B T = E/(N − 1)` in 2D,
/// `M` the total mass. Returns `1 − m_i/M` for each disk.
pub fn fixed_momentum_factors(masses: &[f64]) -> Vec<f64> {
    let total: f64 = masses.iter().sum();
    masses.iter().map(|m| 1.0 - m / total).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_and_disk_sums_agree() {
        // One size: Henderson.
        let nu = 0.2;
        let z = jm_z_moments(nu, 1.0, 1.0);
        assert!((z - super::super::henderson_z(nu)).abs() < 1e-12);
        // A spread: the disk sum tends to the moments as N grows (self-pairs excluded).
        let radii: Vec<f64> = (0..2000).map(|k| 0.5 + (k as f64 + 0.5) / 2000.0).collect();
        let area = radii.iter().map(|a| PI * a * a).sum::<f64>() / 0.2;
        let (a1, a2) = radius_moments(&radii);
        let zm = jm_z_moments(0.2, a1, a2);
        let zd = jm_z_disks(&radii, area);
        assert!(((zd - zm) / (zm - 1.0)).abs() < 2e-3, "{zd} vs {zm}");
    }
}

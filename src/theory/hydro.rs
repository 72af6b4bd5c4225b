//! Navier–Stokes transport of inelastic hard disks, monodisperse, d = 2, for the
//! kinetic theory of the steady profiles (PHYSICS.md §9.1): pressure, cooling rate,
//! thermal conductivity `κ` and the density-gradient coefficient `μ` of the heat flux
//! `q = −κ ∂T/∂z − μ ∂n/∂z`, first Sonine, with the Sonine coefficient `a2` of the
//! homogeneous cooling state ([`super::a2_van_noije_ernst`]) and Henderson's contact
//! value `χ` ([`super::henderson_g`]).
//!
//! Sources: Brey, Dufty, Kim & Santos, PRE 58, 4638 (1998) (dilute); Garzó & Dufty,
//! PRE 59, 5895 (1999) (Enskog); the modified-Sonine collision frequency of
//! Garzó, Santos & Montanero, Physica A 376, 94 (2007). The d = 2 forms are those of the
//! formula sheet, whose transcription is checked here by the elastic limit (Enskog's
//! conductivity of disks, `μ = 0`), the dilute limit and the cooling rate against Haff's
//! law of [`super::haff_slope`].
//!
//! Not here yet: the dense `μ*` (its 2D collisional constant is uncertain, PHYSICS.md
//! §9.1), so [`Transport::mu_star`] is the dilute (Boltzmann) value at every density.

use super::{a2_van_noije_ernst, henderson_g};
use std::f64::consts::PI;

/// The state-independent part of the transport of one gas: restitution `r`, diameter
/// `sigma`, mass `m`, and whether the modified Sonine collision frequency is used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transport {
    /// Normal restitution.
    pub r: f64,
    /// Disk diameter `σ = 2a`.
    pub sigma: f64,
    /// Mass.
    pub m: f64,
    /// `ν_κ*` with the modified Sonine coefficient `(730 − 546 r)/256` (recommended)
    /// instead of the standard `(7 − 3r)/256`.
    pub modified: bool,
}

impl Transport {
    /// Area fraction `φ = π n σ²/4` at number density `n`.
    pub fn phi(&self, n: f64) -> f64 {
        PI * n * self.sigma * self.sigma / 4.0
    }

    /// `a2` of the homogeneous cooling state at this `r`.
    pub fn a2(&self) -> f64 {
        a2_van_noije_ernst(self.r)
    }

    /// Reduced pressure `p* = p/(nT) = 1 + (1 + r) φ χ`.
    pub fn p_star(&self, phi: f64) -> f64 {
        1.0 + (1.0 + self.r) * phi * henderson_g(phi)
    }

    /// Collision frequency unit `ν0 = 2√π n σ √(T/m)`.
    pub fn nu0(&self, n: f64, t: f64) -> f64 {
        2.0 * PI.sqrt() * n * self.sigma * (t / self.m).sqrt()
    }

    /// Conductivity unit `κ0 = (2/σ) √(T/(π m))`, the elastic dilute conductivity.
    pub fn kappa0(&self, t: f64) -> f64 {
        2.0 / self.sigma * (t / (PI * self.m)).sqrt()
    }

    /// Reduced cooling rate `ζ* = ζ/ν0 = χ (1 − r²)(1 + 3a2/16)/2`.
    pub fn zeta_star(&self, phi: f64) -> f64 {
        let r = self.r;
        henderson_g(phi) * (1.0 - r * r) * (1.0 + 3.0 * self.a2() / 16.0) / 2.0
    }

    /// Cooling rate `ζ = ζ* ν0` at density `n` and temperature `t`.
    pub fn zeta(&self, n: f64, t: f64) -> f64 {
        self.zeta_star(self.phi(n)) * self.nu0(n, t)
    }

    /// Reduced collision frequency of the heat flux,
    /// `ν_κ* = χ ((1 + r)/2) [1/2 + (15/8)(1 − r) + c_a a2]`.
    pub fn nu_kappa_star(&self, phi: f64) -> f64 {
        let r = self.r;
        let ca = if self.modified {
            (730.0 - 546.0 * r) / 256.0
        } else {
            (7.0 - 3.0 * r) / 256.0
        };
        henderson_g(phi) * (1.0 + r) / 2.0 * (0.5 + 15.0 / 8.0 * (1.0 - r) + ca * self.a2())
    }

    /// Reduced thermal conductivity `κ* = κ/κ0`, Enskog (Garzó–Dufty):
    /// `κ* = κ_k* [1 + (3/4)(1 + r)φχ] + (2/π)(1 + r) φ² χ (1 + 7a2/16)`,
    /// `κ_k* = ½ {1 + 2a2 + (3/8)φχ(1 + r)²[2r − 1 + a2(1 + r)]}/(ν_κ* − 2ζ*)`.
    /// At `φ = 0` the dilute `½ (1 + 2a2)/(ν_κ* − 2ζ*)` of Brey et al.
    pub fn kappa_star(&self, phi: f64) -> f64 {
        let (r, a2, chi) = (self.r, self.a2(), henderson_g(phi));
        let kk = 0.5
            * (1.0
                + 2.0 * a2
                + 3.0 / 8.0 * phi * chi * (1.0 + r).powi(2) * (2.0 * r - 1.0 + a2 * (1.0 + r)))
            / (self.nu_kappa_star(phi) - 2.0 * self.zeta_star(phi));
        kk * (1.0 + 0.75 * (1.0 + r) * phi * chi)
            + 2.0 / PI * (1.0 + r) * phi * phi * chi * (1.0 + 7.0 * a2 / 16.0)
    }

    /// Reduced density-gradient coefficient `μ* = μ n/(T κ0)`, dilute (Brey et al.):
    /// `μ* = 2 (ζ* κ* + a2/2)/(2ν_κ* − 3ζ*)` with the dilute `ζ*`, `κ*`, `ν_κ*`; zero when
    /// elastic. See the module docs for the dense case.
    pub fn mu_star(&self) -> f64 {
        let (z, k, nk) = (
            self.zeta_star(0.0),
            self.kappa_star(0.0),
            self.nu_kappa_star(0.0),
        );
        2.0 * (z * k + self.a2() / 2.0) / (2.0 * nk - 3.0 * z)
    }

    /// Heat-flux coefficients `(κ, μ)` at density `n` and temperature `t`.
    pub fn heat_flux(&self, n: f64, t: f64) -> (f64, f64) {
        let k0 = self.kappa0(t);
        (
            k0 * self.kappa_star(self.phi(n)),
            t * k0 / n * self.mu_star(),
        )
    }
}

/// The density at pressure `p` and temperature `t` of a gas whose particle covers
/// `measure` (area or volume) and whose reduced pressure is `p_star(φ)`: `p = n T p*(φ)`
/// solved for `φ = n · measure` by 64 bisections in `0 … phi_max`.
pub(crate) fn density_at_pressure(
    p: f64,
    t: f64,
    measure: f64,
    phi_max: f64,
    p_star: impl Fn(f64) -> f64,
) -> f64 {
    let f = |phi: f64| phi / measure * t * p_star(phi) - p;
    let (mut lo, mut hi) = (0.0, phi_max);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi) / measure
}

/// `∂_φ(φ p*)`, by a central difference (p* is smooth in φ).
fn d_phi_p(gas: &Transport, phi: f64) -> f64 {
    let h = 1e-6 * phi.max(1e-3);
    let f = |x: f64| x * gas.p_star(x);
    (f(phi + h) - f((phi - h).max(0.0))) / (phi + h - (phi - h).max(0.0))
}

impl Transport {
    /// Density at pressure `p` and temperature `t`: `p = n T p*(φ)`, solved for `φ` by
    /// bisection in `0 … 0.9`.
    pub fn density(&self, p: f64, t: f64) -> f64 {
        let area = PI * self.sigma * self.sigma / 4.0;
        density_at_pressure(p, t, area, 0.9, |phi| self.p_star(phi))
    }

    /// Effective conductivity at constant pressure, `K = κ0 [κ* − μ* p*/∂_φ(φ p*)]`: with
    /// `p` constant, `∂n/∂z = −(n/T) [p*/∂_φ(φ p*)] ∂T/∂z`, so `q = −K ∂T/∂z`.
    pub fn conductivity_at_constant_p(&self, n: f64, t: f64) -> f64 {
        let phi = self.phi(n);
        self.kappa0(t)
            * (self.kappa_star(phi) - self.mu_star() * self.p_star(phi) / d_phi_p(self, phi))
    }
}

/// What the steady solver ([`super::periodic::PeriodicGas`]) asks of a gas's transport,
/// in any dimension: disks ([`Transport`]) or spheres ([`super::hydro3::Transport3`]).
pub trait Gas: Clone + std::fmt::Debug + PartialEq {
    /// Normal restitution.
    fn restitution(&self) -> f64;
    /// Packing fraction at number density `n`.
    fn packing(&self, n: f64) -> f64;
    /// Reduced pressure `p/(nT)` at packing fraction `phi`.
    fn reduced_pressure(&self, phi: f64) -> f64;
    /// Density at pressure `p` and temperature `t`.
    fn density_at(&self, p: f64, t: f64) -> f64;
    /// Cooling rate `ζ = −d ln T/dt` of the homogeneous gas at density `n` and temperature `t`.
    fn cooling_rate(&self, n: f64, t: f64) -> f64;
    /// Kinetic energy per particle over `T`, `d/2`: the energy balance loses `(d/2) n T ζ`
    /// per unit volume.
    fn heat_capacity(&self) -> f64;
    /// Conductivity at constant pressure `K` (`q = −K dT/dz`).
    fn constant_p_conductivity(&self, n: f64, t: f64) -> f64;
    /// Enskog mean free path at density `n`.
    fn mean_free_path(&self, n: f64) -> f64;
    /// Power a bath line (plane) at `t_line` injects per unit length (area) into the
    /// local state `(n, t)` in the Maxwellian crossing model: crossings at the rate
    /// `2 n √(T/(2π m))`, each replacing the crosser's flux-weighted energy `(d + 1) T/2`
    /// by the line's mean `d T_line/2`.
    fn crossing_power(&self, n: f64, t: f64, t_line: f64) -> f64;
}

impl Gas for Transport {
    fn restitution(&self) -> f64 {
        self.r
    }
    fn packing(&self, n: f64) -> f64 {
        self.phi(n)
    }
    fn reduced_pressure(&self, phi: f64) -> f64 {
        self.p_star(phi)
    }
    fn density_at(&self, p: f64, t: f64) -> f64 {
        self.density(p, t)
    }
    fn cooling_rate(&self, n: f64, t: f64) -> f64 {
        self.zeta(n, t)
    }
    fn heat_capacity(&self) -> f64 {
        1.0
    }
    fn constant_p_conductivity(&self, n: f64, t: f64) -> f64 {
        self.conductivity_at_constant_p(n, t)
    }
    /// `λ = 1/(2√2 n σ χ)`.
    fn mean_free_path(&self, n: f64) -> f64 {
        1.0 / (2.0 * 2f64.sqrt() * n * self.sigma * henderson_g(self.phi(n)))
    }
    /// `2 n √(T/(2π m)) (T_line − 3T/2)`.
    fn crossing_power(&self, n: f64, t: f64, t_line: f64) -> f64 {
        2.0 * n * (t / (2.0 * PI * self.m)).sqrt() * (t_line - 1.5 * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gas(r: f64) -> Transport {
        Transport {
            r,
            sigma: 2.0,
            m: 1.0,
            modified: true,
        }
    }

    #[test]
    fn elastic_limit_is_enskog() {
        let g = gas(1.0);
        assert_eq!(g.a2(), 0.0);
        assert_eq!(g.mu_star(), 0.0);
        assert_eq!(g.zeta_star(0.2), 0.0);
        for phi in [0.0, 0.1, 0.2, 0.4] {
            let chi = henderson_g(phi);
            let enskog = (1.0 + 1.5 * phi * chi).powi(2) / chi + 4.0 / PI * phi * phi * chi;
            assert!((g.kappa_star(phi) - enskog).abs() < 1e-12, "{phi}");
            assert!((g.p_star(phi) - crate::theory::henderson_z(phi)).abs() < 1e-12);
        }
        // The dilute elastic conductivity is the unit.
        assert!((g.kappa_star(0.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn cooling_rate_is_haffs() {
        // ζ per collision: ζ/ω = −d ln T/dC with ω = ω_E (1 − a2/16) the collision
        // frequency of the cooling state (its first Sonine correction).
        for r in [0.99, 0.9, 0.7] {
            let g = gas(r);
            let (n, t) = (0.2 / (PI * 1.0), 1.3);
            let omega = crate::theory::enskog_omega_mono(0.2, 2.0, t, 1.0) * (1.0 - g.a2() / 16.0);
            let slope = crate::theory::haff_slope(r, g.a2());
            assert!((g.zeta(n, t) / omega + slope).abs() < 1e-12, "{r}");
        }
    }

    #[test]
    fn enskog_coefficients_reduce_to_the_boltzmann_ones_when_dilute() {
        // Brey, Dufty, Kim & Santos (first Sonine, d = 2), written out here from the
        // formula sheet: ν_κ* = ((1+r)/2)[½ + (15/8)(1−r) + c_a a2], ζ* = (1−r²)(1+3a2/16)/2,
        // κ* = ½(1+2a2)/(ν_κ* − 2ζ*), μ* = 2(ζ*κ* + a2/2)/(2ν_κ* − 3ζ*).
        for r in [0.99, 0.9, 0.8, 0.6] {
            let g = gas(r);
            let a2 = a2_van_noije_ernst(r);
            let nk =
                (1.0 + r) / 2.0 * (0.5 + 15.0 / 8.0 * (1.0 - r) + (730.0 - 546.0 * r) / 256.0 * a2);
            let z = (1.0 - r * r) * (1.0 + 3.0 * a2 / 16.0) / 2.0;
            let k = 0.5 * (1.0 + 2.0 * a2) / (nk - 2.0 * z);
            let mu = 2.0 * (z * k + a2 / 2.0) / (2.0 * nk - 3.0 * z);
            // The Enskog forms approach them linearly in φ.
            for phi in [1e-4, 1e-6] {
                assert!(
                    (g.kappa_star(phi) / k - 1.0).abs() < 20.0 * phi,
                    "{r} {phi}"
                );
                assert!((g.nu_kappa_star(phi) / nk - 1.0).abs() < 20.0 * phi);
                assert!((g.zeta_star(phi) / z - 1.0).abs() < 20.0 * phi);
            }
            assert!((g.mu_star() / mu - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn dilute_coefficients_near_the_elastic_limit() {
        // Weak inelasticity: κ* → 1, μ* → 0 continuously; μ* > 0 for r < 1.
        let near = gas(0.999);
        assert!((near.kappa_star(0.0) - 1.0).abs() < 0.01);
        assert!(near.mu_star() > 0.0 && near.mu_star() < 0.01);
        // Stronger dissipation raises the conductivity (Brey et al.: κ* grows as r falls).
        assert!(gas(0.8).kappa_star(0.0) > gas(0.9).kappa_star(0.0));
    }
}

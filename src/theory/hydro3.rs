//! Navier–Stokes transport of inelastic hard spheres, monodisperse, d = 3, for the
//! kinetic theory of the steady profiles between bath planes: the Garzó–Dufty
//! coefficients of [`super::spheres::NavierStokes`] (PHYSICS-3D.md §6, first Sonine,
//! the HCS `a2` of [`super::spheres::a2_hcs`], Carnahan–Starling `χ`, the modified
//! Sonine `c_κ`), in units:
//!
//! ```text
//! η0 = (5/(16σ²)) √(mT/π),  κ0 = 15 η0/(4m),  ν0 = (16/5) n σ² √(πT/m),
//! p = n T p*,  ζ = ζ* ν0,  q = −κ0 κ* ∂T/∂z − (T κ0/n) μ* ∂n/∂z.
//! ```
//!
//! Unlike the disks' [`super::hydro::Transport`], whose dense `μ*` is not known, the
//! dense `μ*` is used (the sheet reads it in MFIX's `GT_PDE_GD_99`).

use super::hydro::Gas;
use super::spheres::{NavierStokes, a2_hcs, cs_chi};
use std::f64::consts::PI;

/// Transport of one sphere gas: restitution `r`, diameter `sigma`, mass `m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transport3 {
    /// Normal restitution.
    pub r: f64,
    /// Sphere diameter `σ = 2a`.
    pub sigma: f64,
    /// Mass.
    pub m: f64,
}

impl Transport3 {
    /// The coefficients (modified Sonine `c_κ`, HCS `a2`).
    pub fn coefficients(&self) -> NavierStokes {
        NavierStokes::new(self.r, a2_hcs(self.r, 3.0)).modified()
    }

    /// Volume fraction `φ = (π/6) n σ³`.
    pub fn phi(&self, n: f64) -> f64 {
        PI / 6.0 * n * self.sigma.powi(3)
    }

    /// `ν0 = (16/5) n σ² √(πT/m)`.
    pub fn nu0(&self, n: f64, t: f64) -> f64 {
        16.0 / 5.0 * n * self.sigma * self.sigma * (PI * t / self.m).sqrt()
    }

    /// `κ0 = 15 η0/(4m)`, `η0 = (5/(16σ²)) √(mT/π)`: the elastic dilute conductivity.
    pub fn kappa0(&self, t: f64) -> f64 {
        let eta0 = 5.0 / (16.0 * self.sigma * self.sigma) * (self.m * t / PI).sqrt();
        15.0 * eta0 / (4.0 * self.m)
    }

    /// Heat-flux coefficients `(κ, μ)` at density `n` and temperature `t`.
    pub fn heat_flux(&self, n: f64, t: f64) -> (f64, f64) {
        let (c, phi, k0) = (self.coefficients(), self.phi(n), self.kappa0(t));
        (k0 * c.kappa_star(phi), t * k0 / n * c.mu_star(phi))
    }
}

impl Gas for Transport3 {
    fn restitution(&self) -> f64 {
        self.r
    }
    fn packing(&self, n: f64) -> f64 {
        self.phi(n)
    }
    /// `p* = 1 + 2(1 + r) φ χ`.
    fn reduced_pressure(&self, phi: f64) -> f64 {
        self.coefficients().p_star(phi)
    }
    /// `p = n T p*(φ)` solved for `φ` by bisection in `0 … 0.6`.
    fn density_at(&self, p: f64, t: f64) -> f64 {
        let c = self.coefficients();
        super::hydro::density_at_pressure(p, t, PI / 6.0 * self.sigma.powi(3), 0.6, |phi| {
            c.p_star(phi)
        })
    }
    /// `ζ = ζ* ν0`, `ζ* = (5/12) χ (1 − r²)(1 + 3a2/16)`.
    fn cooling_rate(&self, n: f64, t: f64) -> f64 {
        self.coefficients().zeta_star(self.phi(n)) * self.nu0(n, t)
    }
    fn heat_capacity(&self) -> f64 {
        1.5
    }
    /// `K = κ0 [κ* − μ* p*/∂_φ(φ p*)]`: with `p` constant, `∂n/∂z = −(n/T) [p*/∂_φ(φ
    /// p*)] ∂T/∂z`.
    fn constant_p_conductivity(&self, n: f64, t: f64) -> f64 {
        let (c, phi) = (self.coefficients(), self.phi(n));
        let h = 1e-6 * phi.max(1e-3);
        let f = |x: f64| x * c.p_star(x);
        let lo = (phi - h).max(0.0);
        let d = (f(phi + h) - f(lo)) / (phi + h - lo);
        self.kappa0(t) * (c.kappa_star(phi) - c.mu_star(phi) * c.p_star(phi) / d)
    }
    /// `λ = 1/(√2 π n σ² χ)`.
    fn mean_free_path(&self, n: f64) -> f64 {
        1.0 / (2f64.sqrt() * PI * n * self.sigma * self.sigma * cs_chi(self.phi(n)))
    }
    /// `2 n √(T/(2π m)) (3 T_line/2 − 2T)` (the planes' speed law gives `3T_line/2`,
    /// PHYSICS-3D.md §4).
    fn crossing_power(&self, n: f64, t: f64, t_line: f64) -> f64 {
        2.0 * n * (t / (2.0 * PI * self.m)).sqrt() * (1.5 * t_line - 2.0 * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::spheres::{cs_z, enskog_omega_mono, haff_zeta};

    fn gas(r: f64) -> Transport3 {
        Transport3 {
            r,
            sigma: 2.0,
            m: 1.0,
        }
    }

    #[test]
    fn elastic_limit_is_enskog_and_carnahan_starling() {
        let g = gas(1.0);
        for phi in [0.0, 0.1, 0.2, 0.4] {
            let chi = cs_chi(phi);
            assert!((g.reduced_pressure(phi) - cs_z(phi)).abs() < 1e-12);
            // PHYSICS-3D.md §6: κ* = (1 + 2.4φχ)²/χ + (512/(25π)) φ²χ, μ* = 0.
            let enskog =
                (1.0 + 2.4 * phi * chi).powi(2) / chi + 512.0 / (25.0 * PI) * phi * phi * chi;
            let n = phi / (PI / 6.0 * 8.0);
            if n > 0.0 {
                let (k, mu) = g.heat_flux(n, 1.3);
                assert!((k / g.kappa0(1.3) - enskog).abs() < 1e-12, "{phi}");
                assert_eq!(mu, 0.0);
                assert!((g.constant_p_conductivity(n, 1.3) / k - 1.0).abs() < 1e-12);
                // The density at the pressure it gives.
                let p = n * 1.3 * cs_z(phi);
                assert!((g.density_at(p, 1.3) / n - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn cooling_rate_is_haffs_and_the_table_holds() {
        for r in [0.99, 0.9, 0.7] {
            let (g, phi, t) = (gas(r), 0.2, 1.3);
            let n = phi / (PI / 6.0 * 8.0);
            let a2 = a2_hcs(r, 3.0);
            let zeta = haff_zeta(r, enskog_omega_mono(phi, 2.0, t, 1.0), a2);
            assert!((g.cooling_rate(n, t) / zeta - 1.0).abs() < 1e-12, "{r}");
        }
        // PHYSICS-3D.md §6 at r = 0.9, modified Sonine: κ*, μ* dilute and at φ = 0.2.
        let g = gas(0.9);
        for (phi, kappa, mu) in [(1e-9, 1.09571, 0.12187), (0.2, 2.23591, 0.20748)] {
            let n = phi / (PI / 6.0 * 8.0);
            let (k, m) = g.heat_flux(n, 1.0);
            assert!((k / g.kappa0(1.0) / kappa - 1.0).abs() < 5e-5, "{phi}");
            assert!((m * n / g.kappa0(1.0) / mu - 1.0).abs() < 5e-4, "{phi}");
        }
        // The mean free path: 1/(√2 π n σ² χ); the crossing model injects nothing
        // when the gas is at 3/4 of the plane's temperature.
        assert!(
            (g.mean_free_path(0.01) * 2f64.sqrt() * PI * 0.01 * 4.0 * cs_chi(g.phi(0.01)) - 1.0)
                .abs()
                < 1e-12
        );
        assert_eq!(g.crossing_power(0.01, 0.75, 1.0), 0.0);
    }
}

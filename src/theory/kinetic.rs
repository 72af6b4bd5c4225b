//! Steady, flow-free granular hydrodynamics between two bath lines (PHYSICS.md §9): the
//! kinetic-theory prediction of a monodisperse scene's density and temperature profiles.
//!
//! Constant pressure `p = n T p*(φ)`; energy balance `dq/dz = −n T ζ(n, T)` away from the
//! lines; heat flux `q = −κ dT/dz − μ dn/dz = −K dT/dz` with, at constant pressure,
//! `K = κ0 [κ* − μ* p*/∂_φ(φ p*)]` ([`super::hydro::Transport`]); at each line the flux
//! jumps by the power `W` the line injects per unit length, half into each side. The
//! scenes this solves are symmetric (two lines of one temperature half a box apart, as in
//! the paper's Fig. 2 set-up): each half-slab runs from a midpoint, where `q = 0`, to a
//! line, where `|q| = W/2`; the box holds four. The line's power is either measured
//! ([`Source::Measured`], `line_power` of a run's summary) or modelled from the local
//! state ([`Source::Modelled`]: crossings at the rate `2 n √(T/(2π m))` per unit length,
//! each giving `T_line − 3T/2`, the Maxwellian flux-weighted energy; PHYSICS.md §9). The
//! only inputs are the scene and, when measured, the power.
//!
//! This symmetric shooting solver is the independent check of the general periodic
//! solver [`super::periodic`] that `edmd theory` uses (they agree to 2e-5, tested there).
//!
//! Numerics: RK4 in the distance from the midpoint; the midpoint temperature by
//! bisection for the source condition, the pressure by bisection for the particle
//! number; `n(p, T)` by bisection in `φ`.

use super::henderson_z;
use super::hydro::Transport;
use std::f64::consts::PI;

/// What feeds the gas at a line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// A power per unit length of line, measured in a run.
    Measured(f64),
    /// The Maxwellian crossing model at the line's temperature `T_line`.
    Modelled {
        /// Temperature of the line.
        t_line: f64,
    },
}

/// A symmetric monodisperse scene as the solver takes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineGas {
    /// The gas's transport.
    pub gas: Transport,
    /// Number of disks.
    pub n_disks: f64,
    /// Box width (along the lines).
    pub lx: f64,
    /// Distance from a line to the midpoint between the lines (a quarter of the box height).
    pub half: f64,
    /// The lines' power.
    pub source: Source,
}

/// The solution on a half-slab: distance `s` from the midpoint, density, temperature and
/// heat flux towards the midpoint, at `steps + 1` points.
#[derive(Clone, Debug, PartialEq)]
pub struct HalfSlab {
    /// Distances from the midpoint, `0 … half`.
    pub s: Vec<f64>,
    /// Number density.
    pub n: Vec<f64>,
    /// Temperature (kinetic energy per disk).
    pub t: Vec<f64>,
    /// Heat flux magnitude `∫_0^s n T ζ`.
    pub q: Vec<f64>,
    /// The (constant) pressure.
    pub p: f64,
    /// The power per unit length of each line the solution carries (`2 q` at the line).
    pub power: f64,
}

/// Why the solver gave up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KineticError {
    /// No midpoint temperature meets the source condition.
    #[error("no steady profile meets the line's source condition: {why}")]
    NoProfile {
        /// What failed.
        why: String,
    },
}

impl LineGas {
    /// Density at pressure `p` and temperature `t` ([`Transport::density`]).
    pub fn density(&self, p: f64, t: f64) -> f64 {
        self.gas.density(p, t)
    }

    /// Effective conductivity at constant pressure ([`Transport::conductivity_at_constant_p`]).
    pub fn conductivity(&self, n: f64, t: f64) -> f64 {
        self.gas.conductivity_at_constant_p(n, t)
    }

    /// Integrates from the midpoint (temperature `t_mid`, no flux) to the line at
    /// pressure `p`, in `steps` RK4 steps.
    pub fn integrate(&self, p: f64, t_mid: f64, steps: usize) -> HalfSlab {
        let h = self.half / steps as f64;
        let rhs = |t: f64, q: f64| {
            let n = self.density(p, t);
            (q / self.conductivity(n, t), n * t * self.gas.zeta(n, t))
        };
        let (mut t, mut q) = (t_mid, 0.0);
        let mut out = HalfSlab {
            s: vec![0.0],
            n: vec![self.density(p, t)],
            t: vec![t],
            q: vec![0.0],
            p,
            power: 0.0,
        };
        for k in 0..steps {
            (t, q) = super::rk4_step2(rhs, t, q, h);
            out.s.push((k + 1) as f64 * h);
            out.n.push(self.density(p, t));
            out.t.push(t);
            out.q.push(q);
        }
        out.power = 2.0 * q;
        out
    }

    /// Disks in the box for a half-slab solution: `4 l_x ∫ n ds` (Simpson's rule, as
    /// accurate as the RK4 steps; an odd number of steps drops to the trapezoid).
    pub fn disks(&self, sol: &HalfSlab) -> f64 {
        let k = sol.n.len() - 1;
        let h = self.half / k as f64;
        let integral = if k.is_multiple_of(2) {
            let w = |i: usize| match i {
                0 => 1.0,
                i if i == k => 1.0,
                i if i % 2 == 1 => 4.0,
                _ => 2.0,
            };
            h / 3.0 * sol.n.iter().enumerate().map(|(i, n)| w(i) * n).sum::<f64>()
        } else {
            h * (sol.n.iter().sum::<f64>() - 0.5 * (sol.n[0] + sol.n[k]))
        };
        4.0 * self.lx * integral
    }

    /// How far the line's condition is from met: the solution's power minus the
    /// source's, per unit length.
    fn mismatch(&self, sol: &HalfSlab) -> f64 {
        let last = sol.t.len() - 1;
        let want = match self.source {
            Source::Measured(w) => w,
            Source::Modelled { t_line } => {
                let (n, t) = (sol.n[last], sol.t[last]);
                2.0 * n * (t / (2.0 * PI * self.gas.m)).sqrt() * (t_line - 1.5 * t)
            }
        };
        sol.power - want
    }

    /// The profile with midpoint temperature `t_mid` that holds the scene's disks: the
    /// pressure by a damped secant on `ln N(ln p)` (at a fixed midpoint temperature more
    /// pressure means more disks everywhere).
    fn at_midpoint(&self, t_mid: f64, steps: usize) -> HalfSlab {
        let mean_n = self.n_disks / (4.0 * self.lx * self.half);
        let p0 = mean_n * t_mid * henderson_z(self.gas.phi(mean_n));
        let g = |lp: f64| {
            let sol = self.integrate(lp.exp(), t_mid, steps);
            ((self.disks(&sol) / self.n_disks).ln(), sol)
        };
        let (mut x0, mut x1) = (p0.ln(), p0.ln() + 0.05);
        let (mut f0, _) = g(x0);
        let (mut f1, mut sol) = g(x1);
        for _ in 0..80 {
            if f1.abs() < 1e-14 || f1 == f0 || !f1.is_finite() {
                break;
            }
            // Damped: at most a factor e in p per step.
            let x2 = x1 - (f1 * (x1 - x0) / (f1 - f0)).clamp(-1.0, 1.0);
            let (f2, s2) = g(x2);
            (x0, f0, x1, f1, sol) = (x1, f1, x2, f2, s2);
        }
        sol
    }

    /// Solves for the midpoint temperature whose profile (holding the scene's disks)
    /// meets the line's source condition.
    ///
    /// # Errors
    /// [`KineticError::NoProfile`] when no midpoint temperature in `1e-4 … 1e2` does
    /// (e.g. a measured power the dissipation cannot balance).
    pub fn solve(&self, steps: usize) -> Result<HalfSlab, KineticError> {
        let f = |t: f64| self.mismatch(&self.at_midpoint(t, steps));
        let grid: Vec<f64> = (0..=60)
            .map(|k| 1e-4 * 10f64.powf(k as f64 * 0.1))
            .collect();
        let mut prev = (grid[0], f(grid[0]));
        for &t in &grid[1..] {
            let v = f(t);
            if v.is_finite() && prev.1.is_finite() && v.signum() != prev.1.signum() {
                let (mut lo, mut hi, flo) = (prev.0, t, prev.1);
                for _ in 0..56 {
                    let mid = (lo * hi).sqrt();
                    if f(mid).signum() == flo.signum() {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return Ok(self.at_midpoint((lo * hi).sqrt(), steps));
            }
            prev = (t, v);
        }
        Err(KineticError::NoProfile {
            why: "the power mismatch keeps its sign for midpoint temperatures 1e-4 … 1e2".into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(r: f64, source: Source) -> LineGas {
        LineGas {
            gas: Transport {
                r,
                sigma: 2.0 * 1.12135,
                m: 1.0,
                modified: true,
            },
            n_disks: 1296.0,
            lx: 160.0,
            half: 40.0,
            source,
        }
    }

    #[test]
    fn elastic_gas_is_flat_at_two_thirds_of_the_line() {
        let s = scene(1.0, Source::Modelled { t_line: 1.0 });
        let sol = s.solve(200).unwrap();
        for &t in &sol.t {
            assert!((t - 2.0 / 3.0).abs() < 1e-9, "{t}");
        }
        assert!((s.disks(&sol) / 1296.0 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_solution_holds_the_disks_and_the_power_and_converges() {
        let s = scene(0.95, Source::Modelled { t_line: 1.0 });
        let coarse = s.solve(100).unwrap();
        let fine = s.solve(400).unwrap();
        assert!((s.disks(&fine) / 1296.0 - 1.0).abs() < 1e-9);
        // Colder in the middle, denser there; the flux grows towards the line.
        assert!(fine.t[0] < fine.t[fine.t.len() - 1] && fine.n[0] > fine.n[fine.n.len() - 1]);
        assert!(fine.q.windows(2).all(|w| w[1] >= w[0]));
        // RK4: the midpoint temperature converges as h⁴ (measured 1e-5 between 100 and
        // 400 steps; a second-order error would leave 1e-3).
        assert!(
            (coarse.t[0] / fine.t[0] - 1.0).abs() < 3e-5,
            "{} {}",
            coarse.t[0],
            fine.t[0]
        );
        // A measured power equal to the modelled one gives the same profile.
        let m = scene(0.95, Source::Measured(coarse.power))
            .solve(100)
            .unwrap();
        assert!((m.t[0] / coarse.t[0] - 1.0).abs() < 1e-8);
    }
}

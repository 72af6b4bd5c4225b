//! Large disks as tracers in the steady profile of the small ones: the kinetic-theory
//! prediction of the paper's segregation (PHYSICS.md §9.2), in the tracer limit.
//!
//! The host (the small disks alone, `N_S` of them) is solved by
//! [`super::periodic::PeriodicGas`]; the tracers (species 0: radius `a_0`, mass `m_0`)
//! do not collide with each other and do not change the host. Their steady state has no
//! flux, and their momentum balance — exact as a moment of the Enskog–Lorentz equation —
//! is `∂_z(n_0 T_0) = F_0`, the force density of the host's collisions on them. With
//! both species' velocities locally Maxwellian (temperatures `T_0 = γ T` and `T`, the
//! host at rest) and the host's density, temperature and the contact value `χ_0` taken
//! at the collision partner's position (`r − σ̄ σ̂`, `χ_0` at the midpoint), the force to
//! first order in gradients is, in 2D,
//!
//! `F_0 = −(π/2)(1 + r) σ̄² m_red n_0 [χ_0 (s_0² ∇n + ∇(n s²)) + ½ n (s_0² + s²) ∇χ_0]`,
//!
//! `σ̄ = a_0 + a`, `m_red = m_0 m/(m_0 + m)`, `s_0² = T_0/m_0`, `s² = T/m` (derived here:
//! each collision gives the tracer `m_red (1 + r)(g·σ̂) σ̂`, the rate carries
//! `χ_0 σ̄ |g·σ̂|`, and `⟨(g·σ̂)² Θ(−g·σ̂)⟩ = (s_0² + s²)/2` for two Maxwellians). For a
//! tracer identical to the host this balance *is* the host's constant Enskog pressure
//! `p = nT[1 + (1 + r)φχ]` (tested): the tracer then follows the host.
//!
//! What it leaves out, stated: the first-order (Chapman–Enskog) distortion of both
//! species' distributions — the host's heat-flux part exerts a thermophoretic force
//! on the tracer which the tracer's own heat-flux part cancels exactly for identical
//! disks, so the two are dropped together, as in the first Sonine approximation for the
//! mass flux; and the cooling-state (`ζ`) terms of a Chapman–Enskog expansion about the
//! homogeneous cooling state (Garzó's thermal-diffusion factor, EPL 75, 521 (2006);
//! EPJE 29, 261 (2009)), which have no counterpart in a steady state whose local energy
//! balance is `∇·q = −nTζ`. `γ` is the local homogeneous-cooling ratio of
//! [`super::gd_temperature_ratio`] (Garzó–Dufty, Maxwellian approximation) at the
//! host's local density, and `χ_0` is Jenkins–Mancini's at infinite dilution.
//!
//! Around the periodic box the integrated balance closes: at constant pressure every
//! host quantity is a function of `T` alone, so the increments of `ln(n_0 T_0)` retrace
//! themselves. The discrete sum's round-off (~1e-16) is spread evenly and reported.

use super::periodic::{PeriodicGas, Steady};
use super::thermophoresis::{Face, FirstOrder};
use super::{Sp, gd_temperature_ratio, henderson_g, jm_chi};
use std::f64::consts::PI;

/// A tracer species: radius, mass, number of disks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracer {
    /// Radius.
    pub a: f64,
    /// Mass.
    pub m: f64,
    /// Number of tracer disks (for the normalisation only).
    pub count: f64,
}

/// The tracers' profile on the host's nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct TracerProfile {
    /// Number density of the tracers.
    pub n: Vec<f64>,
    /// Their temperature `T_0 = γ T`.
    pub t: Vec<f64>,
    /// The local temperature ratio `γ = T_0/T`.
    pub gamma: Vec<f64>,
    /// `ln(n_0 T_0)` gained around the period before closing (zero for symmetric scenes).
    pub closure: f64,
}

/// The tracers in the host's steady profile `sol` (see the module docs); with
/// `first_order`, the heat-flux terms of [`super::thermophoresis`] join the balance (their
/// collision integrals at the mean temperature ratio).
pub fn tracer_profile(
    host: &PeriodicGas,
    sol: &Steady,
    tr: &Tracer,
    first_order: bool,
) -> TracerProfile {
    let m = sol.t.len();
    let h = host.ly / m as f64;
    let (a, mh, r) = (host.gas.sigma / 2.0, host.gas.m, host.gas.r);
    let phi: Vec<f64> = sol.n.iter().map(|&n| host.gas.phi(n)).collect();
    let chi0: Vec<f64> = phi.iter().map(|&f| jm_chi(f, tr.a, a, a, a * a)).collect();
    let gamma: Vec<f64> = sol
        .n
        .iter()
        .map(|&n| {
            let sp = [
                Sp {
                    a,
                    m: mh,
                    n,
                    t: 1.0,
                },
                Sp {
                    a: tr.a,
                    m: tr.m,
                    n: 1e-9 * n,
                    t: 1.0,
                },
            ];
            gd_temperature_ratio(&sp, r)
        })
        .collect();
    let t0: Vec<f64> = sol.t.iter().zip(&gamma).map(|(t, g)| g * t).collect();
    let sig = tr.a + a;
    let mred = tr.m * mh / (tr.m + mh);
    let k = PI / 2.0 * (1.0 + r) * sig * sig * mred;
    let fo = first_order.then(|| {
        let g = gamma.iter().sum::<f64>() / m as f64;
        FirstOrder::new(tr.m, mh, g, r, sig, 2.0 * a)
    });
    // Increments of ln(n_0 T_0) across each face i → i+1.
    let steps: Vec<f64> = (0..m)
        .map(|i| {
            let j = (i + 1) % m;
            let mid = |v: &[f64]| 0.5 * (v[i] + v[j]);
            let (n, t, tt0, chi) = (mid(&sol.n), mid(&sol.t), mid(&t0), mid(&chi0));
            let (s0, s) = (tt0 / tr.m, t / mh);
            let d_n = sol.n[j] - sol.n[i];
            let d_ns = sol.n[j] * sol.t[j] / mh - sol.n[i] * sol.t[i] / mh;
            let d_chi = chi0[j] - chi0[i];
            let zeroth = -k / tt0 * (chi * (s0 * d_n + d_ns) + 0.5 * n * (s0 + s) * d_chi);
            match &fo {
                None => zeroth,
                Some(fo) => fo.step(
                    zeroth,
                    &Face {
                        n,
                        t,
                        chi: 0.5 * (henderson_g(phi[i]) + henderson_g(phi[j])),
                        chi0: chi,
                        t0: tt0,
                        d_t0: t0[j] - t0[i],
                        d_host: 2.0 / mh
                            * (sol.n[j] * sol.t[j] * sol.t[j] - sol.n[i] * sol.t[i] * sol.t[i]),
                    },
                ),
            }
        })
        .collect();
    let closure: f64 = steps.iter().sum();
    let mut l = vec![0.0; m];
    for i in 1..m {
        l[i] = l[i - 1] + steps[i - 1] - closure / m as f64;
    }
    let mut n: Vec<f64> = l.iter().zip(&t0).map(|(l, t)| l.exp() / t).collect();
    let total = host.lx * h * n.iter().sum::<f64>();
    n.iter_mut().for_each(|v| *v *= tr.count / total);
    TracerProfile {
        n,
        t: t0,
        gamma,
        closure,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::theory::hydro::Transport;

    /// The paper's small disks alone in its box.
    pub(crate) fn small_disks(r: f64, t1: f64, t2: f64) -> PeriodicGas {
        let gas = Transport {
            r,
            sigma: 2.0,
            m: 1.0,
            modified: true,
        };
        crate::theory::periodic::paper_box_of(gas, 1176.0, t1, t2)
    }

    #[test]
    fn a_tracer_identical_to_the_host_follows_it() {
        // Its balance is the host's constant Enskog pressure: n_0/n constant to O(h²),
        // with unequal lines too (the closure then vanishes as well).
        for (t2, nodes) in [(1.0, 400), (5.0, 400), (5.0, 800)] {
            let host = small_disks(0.9, 1.0, t2);
            let sol = host.solve(nodes).unwrap();
            for first_order in [false, true] {
                let tr = tracer_profile(
                    &host,
                    &sol,
                    &Tracer {
                        a: 1.0,
                        m: 1.0,
                        count: 1176.0,
                    },
                    first_order,
                );
                let worst =
                    tr.n.iter()
                        .zip(&sol.n)
                        .fold(0.0f64, |w, (a, b)| w.max((a / b - 1.0).abs()));
                // Second order: measured up to 6e-6 at 400 nodes (r = 0.9).
                // Second order: measured up to 3.9e-5 at 400 nodes (first order,
                // T2/T1 = 5), a quarter of it at 800.
                assert!(
                    worst < 5e-5 * (400.0 / nodes as f64).powi(2),
                    "{t2} {nodes} {first_order} {worst}"
                );
                assert!(tr.gamma.iter().all(|g| (g - 1.0).abs() < 1e-9));
            }
        }
    }

    #[test]
    fn the_paper_tracer_in_a_symmetric_box_is_symmetric_and_holds_its_count() {
        let host = small_disks(0.95, 1.0, 1.0);
        let sol = host.solve(400).unwrap();
        let tr = tracer_profile(
            &host,
            &sol,
            &Tracer {
                a: 2.0,
                m: 8.0,
                count: 120.0,
            },
            true,
        );
        assert!(tr.closure.abs() < 1e-12, "{}", tr.closure);
        let h = 160.0 / 400.0;
        assert!((160.0 * h * tr.n.iter().sum::<f64>() / 120.0 - 1.0).abs() < 1e-12);
        // Nodes start at the line z = 30; the other line is node 200.
        for k in 1..100 {
            assert!((tr.n[200 + k] / tr.n[200 - k] - 1.0).abs() < 1e-9);
        }
        // Heavier and larger disks are hotter than the host in a cooling state.
        assert!(tr.gamma.iter().all(|&g| g > 1.0));
    }
}

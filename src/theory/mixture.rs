//! The paper's binary mixture between bath lines, beyond the tracer limit (PHYSICS.md
//! §9.2): both species' densities and the mixture's temperature from one steady,
//! flow-free problem, so the large disks' excluded volume and their share of the
//! dissipation act back on the small ones.
//!
//! Equations (S small, L large; `T_L = γ T`, `T` the small disks' temperature):
//! - **momentum of each species**, the Enskog balance of [`super::tracer`] with both
//!   partners: `∂_z(n_i T_i) = Σ_j F_ij`,
//!   `F_ij = −(π/2)(1 + r) σ_ij² m_ij n_i [χ_ij (s_i² ∇n_j + ∇(n_j s_j²)) + ½ n_j (s_i² + s_j²) ∇χ_ij]`
//!   (`σ_ij = a_i + a_j`, `m_ij` the reduced mass, `s_i² = T_i/m_i`, Jenkins–Mancini
//!   `χ_ij` at the local composition). Their sum is the constancy of the mixture's
//!   Enskog pressure `p = Σ n_i T_i + (π/4)(1 + r) Σ_ij n_i n_j σ_ij² χ_ij (m_j T_i + m_i T_j)/(m_i + m_j)`
//!   ([`super::pressure`]), which is imposed instead of the small disks' balance;
//! - **energy of the mixture**: `dq/dz = −Σ_i n_i T_i ζ_i + Σ_j W_j δ(z − z_j)`, the
//!   partial cooling rates of Garzó–Dufty ([`super::gd_zeta`], Maxwellian) times the
//!   monodisperse Sonine factor `1 + 3a2/16`, so that without large disks this is the
//!   cooling of [`super::hydro::Transport::zeta`];
//! - **heat flux** carried by the small disks alone, `q = −κ_S ∂T/∂z − μ_S ∂n_S/∂z` at
//!   their partial density (the large disks' own conduction is left out: they are a
//!   tenth of the disks and slow);
//! - `γ` the local homogeneous-cooling ratio at the local composition
//!   ([`super::gd_temperature_ratio`]).
//!
//! What it leaves out is that of the tracer theory (no first-order distortion of the
//! distributions, no thermal-diffusion ζ terms of a cooling-state expansion) and the
//! large disks' heat conduction. Without large disks it is [`super::periodic`]'s problem;
//! with few it is the tracer theory (both tested).
//!
//! Numerics: the nodes of [`super::periodic`]; unknowns `ln T_i`, `ln n_L,i`, `ln p`;
//! per node the energy balance, per face the large disks' balance (all faces but the
//! last: around the period the balance closes only to the discretisation error, which is
//! reported), the two particle numbers; Newton with a coloured finite-difference Jacobian,
//! started from the tracer solution. `n_S` follows locally from the pressure.

use super::hydro::Transport;
use super::kinetic::{KineticError, Source};
use super::periodic::{PeriodicGas, Steady};
use super::thermophoresis::{Coefficients, coefficients, q_self};

/// The first-order collision integrals of the binary problem: large disks in the small
/// disks' gas, small in the large, and a gas on itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BinaryFirstOrder {
    /// Large as the tracer, small as the host (units of the small disks' `s`).
    pub ls: Coefficients,
    /// Small as the tracer, large as the host (units of the large disks' `s`).
    pub sl: Coefficients,
    /// A gas on itself.
    pub q_self: f64,
}
use super::tracer::{Tracer, tracer_profile};
use super::{Sp, chi, gd_temperature_ratio, gd_zeta, pressure};
use std::f64::consts::PI;

/// The binary problem: the small disks' gas in its box with its lines, and the large.
#[derive(Clone, Debug, PartialEq)]
pub struct Mixture {
    /// The small disks, the box and the lines (the lines feed the mixture).
    pub host: PeriodicGas,
    /// The large disks.
    pub large: Tracer,
    /// Whether the heat-flux (first-order) terms of [`super::thermophoresis`] join the
    /// large disks' balance.
    pub first_order: bool,
}

/// The binary steady profile on the nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct MixtureSteady {
    /// The small disks' profile (`q` the heat flux of the mixture, `p` its pressure).
    pub small: Steady,
    /// Large disks' number density.
    pub n_large: Vec<f64>,
    /// Large disks' temperature `γ T`.
    pub t_large: Vec<f64>,
    /// `ln(n_L T_L)` left unbalanced on the last face (the discretisation's closure).
    pub closure: f64,
}

/// Local state at one node.
#[derive(Clone, Copy, Debug)]
struct Local {
    ns: f64,
    nl: f64,
    t: f64,
    gamma: f64,
}

impl Mixture {
    fn species(&self, l: &Local) -> [Sp; 2] {
        let g = &self.host.gas;
        [
            Sp {
                a: g.sigma / 2.0,
                m: g.m,
                n: l.ns,
                t: l.t,
            },
            Sp {
                a: self.large.a,
                m: self.large.m,
                n: l.nl,
                t: l.gamma * l.t,
            },
        ]
    }

    /// Jenkins–Mancini `χ_ij` at the node's composition ([`super::chi`]).
    fn chi(&self, l: &Local, i: usize, j: usize) -> f64 {
        chi(&self.species(l), i, j)
    }

    /// `γ = T_L/T_S` of the homogeneous cooling state at densities `(ns, nl)`
    /// ([`gd_temperature_ratio`]).
    fn gamma(&self, ns: f64, nl: f64) -> f64 {
        let sp = self.species(&Local {
            ns,
            nl,
            t: 1.0,
            gamma: 1.0,
        });
        gd_temperature_ratio(&sp, self.host.gas.r)
    }

    /// The node's state at temperature `t`, large-disk density `nl`, pressure `p`:
    /// `n_S` by bisection on the pressure, `γ` iterated with it to a fixed point.
    fn local(&self, t: f64, nl: f64, p: f64) -> Local {
        let g = &self.host.gas;
        let (a, b) = (g.sigma / 2.0, self.large.a);
        let ns_max = ((0.85 - PI * b * b * nl) / (PI * a * a)).max(0.0);
        let mut l = Local {
            ns: 0.0,
            nl,
            t,
            gamma: 1.0,
        };
        for _ in 0..30 {
            let gamma = l.gamma;
            let (mut lo, mut hi) = (0.0, ns_max);
            for _ in 0..64 {
                let mid = 0.5 * (lo + hi);
                let trial = Local { ns: mid, ..l };
                if pressure(&self.species(&trial), g.r) > p {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            l.ns = 0.5 * (lo + hi);
            l.gamma = self.gamma(l.ns, nl);
            if (l.gamma / gamma - 1.0).abs() < 1e-15 {
                break;
            }
        }
        l
    }

    /// Cooling of the mixture per unit area, `(1 + 3a2/16) Σ_i n_i T_i ζ_i`.
    fn cooling(&self, l: &Local) -> f64 {
        let sp = self.species(l);
        let r = self.host.gas.r;
        (1.0 + 3.0 * self.host.gas.a2() / 16.0)
            * (0..2)
                .map(|i| sp[i].n * sp[i].t * gd_zeta(&sp, i, r))
                .sum::<f64>()
    }

    /// Increment of `ln(n_L T_L)` across the face between nodes `a` and `b`.
    fn face_step(&self, a: &Local, b: &Local, fo: Option<&BinaryFirstOrder>) -> f64 {
        let r = self.host.gas.r;
        let mid = Local {
            ns: 0.5 * (a.ns + b.ns),
            nl: 0.5 * (a.nl + b.nl),
            t: 0.5 * (a.t + b.t),
            gamma: 0.5 * (a.gamma + b.gamma),
        };
        let (sa, sb, sm) = (self.species(a), self.species(b), self.species(&mid));
        let i = 1;
        let mut force = 0.0;
        for j in 0..2 {
            let sig = sm[i].a + sm[j].a;
            let mred = sm[i].m * sm[j].m / (sm[i].m + sm[j].m);
            let (si, sj) = (sm[i].t / sm[i].m, sm[j].t / sm[j].m);
            let d_n = sb[j].n - sa[j].n;
            let d_ns = sb[j].n * sb[j].t / sb[j].m - sa[j].n * sa[j].t / sa[j].m;
            let d_chi = self.chi(b, i, j) - self.chi(a, i, j);
            force -= PI / 2.0
                * (1.0 + r)
                * sig
                * sig
                * mred
                * (self.chi(&mid, i, j) * (si * d_n + d_ns) + 0.5 * sm[j].n * (si + sj) * d_chi);
        }
        let zeroth = force / sm[i].t;
        let Some(fo) = fo else {
            return zeroth;
        };
        // The three first-order moment equations across the face (module docs of
        // `thermophoresis`, with both partners): unknowns y = Δ ln(n_L T_L) and the
        // heat-flux amplitudes times h, E (small) and B (large).
        let (s, l) = (sm[0], sm[1]);
        let (ss2, sl2) = (s.t / s.m, l.t / l.m);
        let sig_sl = s.a + l.a;
        let (c_ss, c_sl, c_ll) = (
            self.chi(&mid, 0, 0),
            self.chi(&mid, 0, 1),
            self.chi(&mid, 1, 1),
        );
        let big_a = l.n * l.t;
        let rate_sl = s.n * l.n * c_sl * sig_sl;
        let x_e = s.n * s.n * c_ss * 2.0 * s.a * s.m * ss2 * ss2 * fo.q_self
            + rate_sl * s.m * sl2 * sl2 * fo.sl.q_b;
        let x_b = rate_sl * s.m * sl2 * sl2 * fo.sl.q_eps;
        let y_e = rate_sl * l.m * ss2 * ss2 * fo.ls.q_eps / big_a;
        let y_b = (rate_sl * l.m * ss2 * ss2 * fo.ls.q_b
            + l.n * l.n * c_ll * 2.0 * l.a * l.m * sl2 * sl2 * fo.q_self)
            / big_a;
        let z_e = rate_sl * l.m * ss2 * fo.ls.p_eps / big_a;
        let z_b = rate_sl * l.m * ss2 * fo.ls.p_b / big_a;
        let d_s = 2.0 / s.m * (sb[0].n * sb[0].t * sb[0].t - sa[0].n * sa[0].t * sa[0].t);
        let d_tl = sb[1].t - sa[1].t;
        let jac = vec![
            vec![0.0, x_e, x_b],
            vec![2.0 / l.m * l.t, -y_e, -y_b],
            vec![1.0, -z_e, -z_b],
        ];
        let rhs = vec![d_s, -2.0 / l.m * d_tl, zeroth];
        super::periodic::lu_solve(jac, rhs).map_or(f64::NAN, |x| x[0])
    }

    fn unpack(&self, x: &[f64], m: usize) -> Vec<Local> {
        let p = x[2 * m].exp();
        (0..m)
            .map(|k| self.local(x[k].exp(), x[m + k].exp(), p))
            .collect()
    }

    /// Residuals: `m` energy rows (scaled), `m − 1` face rows, `N_S`, `N_L`.
    fn residual(
        &self,
        x: &[f64],
        scale: f64,
        st: &[(usize, f64)],
        fo: Option<&BinaryFirstOrder>,
    ) -> (Vec<f64>, Vec<Local>) {
        let m = (x.len() - 1) / 2;
        let loc = self.unpack(x, m);
        let host = &self.host;
        let h = host.ly / m as f64;
        let g = &host.gas;
        let flux: Vec<f64> = (0..m)
            .map(|i| {
                let (a, b) = (&loc[i], &loc[(i + 1) % m]);
                let (kappa, mu) = g.heat_flux(0.5 * (a.ns + b.ns), 0.5 * (a.t + b.t));
                (kappa * (b.t - a.t) + mu * (b.ns - a.ns)) / h
            })
            .collect();
        let mut r: Vec<f64> = (0..m)
            .map(|i| ((flux[i] - flux[(i + m - 1) % m]) / h - self.cooling(&loc[i])) / scale)
            .collect();
        for (line, &(a, w)) in host.lines.iter().zip(st) {
            let b = (a + 1) % m;
            let power = line_power(self, line.source, &loc[a], &loc[b], w);
            r[a] += power * w / h / scale;
            r[b] += power * (1.0 - w) / h / scale;
        }
        for i in 0..m - 1 {
            let (a, b) = (&loc[i], &loc[i + 1]);
            let l = |s: &Local| (s.nl * s.gamma * s.t).ln();
            r.push(l(b) - l(a) - self.face_step(a, b, fo));
        }
        let count = |f: &dyn Fn(&Local) -> f64| host.lx * h * loc.iter().map(f).sum::<f64>();
        r.push(count(&|s| s.ns) / host.n_disks - 1.0);
        r.push(count(&|s| s.nl) / self.large.count - 1.0);
        (r, loc)
    }

    /// Solves on `nodes` nodes, starting from the tracer solution.
    ///
    /// # Errors
    /// [`KineticError::NoProfile`] when the host or the mixture does not converge.
    pub fn solve(&self, nodes: usize) -> Result<MixtureSteady, KineticError> {
        let m = nodes;
        let start = self.host.solve(m)?;
        let tr = tracer_profile(&self.host, &start, &self.large, self.first_order);
        let packed = (0..m)
            .map(|i| self.host.gas.phi(start.n[i]) + PI * self.large.a * self.large.a * tr.n[i])
            .fold(0.0f64, f64::max);
        if packed > 0.7 {
            return Err(KineticError::NoProfile {
                why: format!(
                    "the tracer solution the mixture starts from packs the coldest region to an area fraction {packed:.2}, beyond the fluid the equations of state describe (the hydrodynamic profile collapses: the gas clusters there)"
                ),
            });
        }
        let fo = self.first_order.then(|| {
            let g = tr.gamma.iter().sum::<f64>() / m as f64;
            let (ms, ml, r) = (self.host.gas.m, self.large.m, self.host.gas.r);
            BinaryFirstOrder {
                ls: coefficients(ml / ms, g * ms / ml, r),
                sl: coefficients(ms / ml, ml / (g * ms), r),
                q_self: q_self(r),
            }
        });
        let fo = fo.as_ref();
        let mut x: Vec<f64> = start.t.iter().map(|t| t.ln()).collect();
        x.extend(tr.n.iter().map(|n| n.ln()));
        // The tracer start ignores the large disks' pressure: raise p by their share.
        let p0 = start.p
            * (1.0
                + self.large.count * 1.2 / self.host.n_disks
                    * (self.large.a / (self.host.gas.sigma / 2.0)).powi(2)
                    * 0.5);
        x.push(p0.ln());
        let st = self.host.stencil(m);
        let mean_n = self.host.n_disks / (self.host.lx * self.host.ly);
        let t0 = start.t.iter().sum::<f64>() / m as f64;
        let g: &Transport = &self.host.gas;
        let scale = g.conductivity_at_constant_p(mean_n, t0) * t0 / (self.host.ly * self.host.ly)
            + mean_n * g.zeta(mean_n, t0) * t0;
        let colours = super::periodic::colour_ring(m);
        let jacobian = |x: &[f64], (r, loc): &(Vec<f64>, Vec<Local>)| {
            let d = 1e-7;
            let n = x.len();
            let hh = self.host.ly / m as f64;
            let mut jac = vec![vec![0.0; n]; n];
            for nodes in &colours {
                for block in [0, m] {
                    let mut xp = x.to_vec();
                    for &k in nodes {
                        xp[block + k] += d;
                    }
                    let (rp, lp) = self.residual(&xp, scale, &st, fo);
                    for &k in nodes {
                        let rows = [(k + m - 1) % m, k, (k + 1) % m, m + (k + m - 1) % m, m + k];
                        for row in rows {
                            if row < 2 * m - 1 {
                                jac[row][block + k] = (rp[row] - r[row]) / d;
                            }
                        }
                        jac[2 * m - 1][block + k] =
                            self.host.lx * hh * (lp[k].ns - loc[k].ns) / self.host.n_disks / d;
                        jac[2 * m][block + k] =
                            self.host.lx * hh * (lp[k].nl - loc[k].nl) / self.large.count / d;
                    }
                }
            }
            let mut xp = x.to_vec();
            xp[2 * m] += d;
            let (rp, _) = self.residual(&xp, scale, &st, fo);
            for (i, row) in jac.iter_mut().enumerate() {
                row[2 * m] = (rp[i] - r[i]) / d;
            }
            jac
        };
        let (x, (_, loc), it) = super::periodic::newton(
            x,
            |x| self.residual(x, scale, &st, fo),
            |e| &e.0,
            jacobian,
            1e-11,
            100,
        )
        .map_err(|why| KineticError::NoProfile {
            why: format!("the mixture: {why}"),
        })?;
        Ok(self.finish(&x, loc, it, fo))
    }

    fn finish(
        &self,
        x: &[f64],
        loc: Vec<Local>,
        iterations: usize,
        fo: Option<&BinaryFirstOrder>,
    ) -> MixtureSteady {
        let m = loc.len();
        let host = &self.host;
        let h = host.ly / m as f64;
        let st = host.stencil(m);
        let flux = |i: usize| {
            let (a, b) = (&loc[i], &loc[(i + 1) % m]);
            let (kappa, mu) = host.gas.heat_flux(0.5 * (a.ns + b.ns), 0.5 * (a.t + b.t));
            -(kappa * (b.t - a.t) + mu * (b.ns - a.ns)) / h
        };
        let powers = host
            .lines
            .iter()
            .zip(&st)
            .map(|(l, &(a, w))| line_power(self, l.source, &loc[a], &loc[(a + 1) % m], w))
            .collect();
        let l = |s: &Local| (s.nl * s.gamma * s.t).ln();
        let closure = l(&loc[0]) - l(&loc[m - 1]) - self.face_step(&loc[m - 1], &loc[0], fo);
        MixtureSteady {
            small: Steady {
                z: (0..m)
                    .map(|i| (host.lines[0].z + i as f64 * h).rem_euclid(host.ly))
                    .collect(),
                n: loc.iter().map(|s| s.ns).collect(),
                t: loc.iter().map(|s| s.t).collect(),
                q: (0..m)
                    .map(|i| 0.5 * (flux(i) + flux((i + m - 1) % m)))
                    .collect(),
                p: x[2 * m].exp(),
                powers,
                iterations,
            },
            n_large: loc.iter().map(|s| s.nl).collect(),
            t_large: loc.iter().map(|s| s.gamma * s.t).collect(),
            closure,
        }
    }
}

/// A line's power into the mixture: measured, or the Maxwellian crossings of both
/// species at the line (interpolated between its two nodes with weight `w` on `a`).
fn line_power(mx: &Mixture, source: Source, a: &Local, b: &Local, w: f64) -> f64 {
    match source {
        Source::Measured(pw) => pw,
        Source::Modelled { t_line } => {
            let mix = |f: &dyn Fn(&Local) -> f64| w * f(a) + (1.0 - w) * f(b);
            let cross =
                |n: f64, t: f64, m: f64| 2.0 * n * (t / (2.0 * PI * m)).sqrt() * (t_line - 1.5 * t);
            cross(mix(&|s| s.ns), mix(&|s| s.t), mx.host.gas.m)
                + cross(mix(&|s| s.nl), mix(&|s| s.gamma * s.t), mx.large.m)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(r: f64, t1: f64, n_large: f64, first_order: bool) -> Mixture {
        Mixture {
            host: crate::theory::tracer::tests::small_disks(r, t1, 1.0),
            large: Tracer {
                a: 2.0,
                m: 8.0,
                count: n_large,
            },
            first_order,
        }
    }

    #[test]
    fn few_large_disks_are_the_tracer_limit() {
        // 0.12 large disks: the small disks' profile is the host's alone, the large
        // disks' shape the tracer's (relative differences of order x_L = 1e-4).
        for first_order in [false, true] {
            let mx = paper(0.95, 1.0, 0.12, first_order);
            let sol = mx.solve(120).unwrap();
            let host = mx.host.solve(120).unwrap();
            let tr = tracer_profile(&mx.host, &host, &mx.large, first_order);
            for i in 0..120 {
                assert!((sol.small.t[i] / host.t[i] - 1.0).abs() < 1e-3, "{i}");
                assert!((sol.n_large[i] / tr.n[i] - 1.0).abs() < 1e-3, "{i}");
            }
        }
    }

    #[test]
    fn a_mixture_of_identical_disks_is_one_gas() {
        // Small and "large" disks alike: no segregation, at zeroth and first order,
        // with unequal lines (the heat is carried by the "small" disks alone, so the
        // profile itself is not the one-species one).
        for (first_order, nodes) in [(false, 120), (false, 240), (true, 120), (true, 240)] {
            let mut mx = paper(0.9, 3.0, 300.0, first_order);
            mx.large = Tracer {
                a: 1.0,
                m: 1.0,
                count: 300.0,
            };
            let sol = mx.solve(nodes).unwrap();
            let x: Vec<f64> = (0..nodes)
                .map(|i| sol.n_large[i] / (sol.small.n[i] + sol.n_large[i]))
                .collect();
            let worst = x
                .iter()
                .fold(0.0f64, |w, v| w.max((v / (300.0 / 1476.0) - 1.0).abs()));
            // Second order: measured 8.0e-4 / 2.0e-4 (zeroth) and 1.3e-3 / 3.3e-4
            // (first order) at 120 / 240 nodes.
            assert!(
                worst < 1.5e-3 * (120.0 / nodes as f64).powi(2),
                "{first_order} {nodes} {worst}"
            );
            assert!(
                sol.small
                    .t
                    .iter()
                    .zip(&sol.t_large)
                    .all(|(a, b)| (a / b - 1.0).abs() < 1e-9)
            );
        }
    }

    #[test]
    fn the_paper_mixture_holds_its_disks_and_its_symmetry() {
        let mx = paper(0.95, 1.0, 120.0, true);
        let sol = mx.solve(120).unwrap();
        let h = 160.0 / 120.0;
        let total = |v: &[f64]| 160.0 * h * v.iter().sum::<f64>();
        assert!((total(&sol.small.n) / 1176.0 - 1.0).abs() < 1e-10);
        assert!((total(&sol.n_large) / 120.0 - 1.0).abs() < 1e-10);
        // Lines on nodes 0 and 60: mirror symmetry about each.
        for k in 1..30 {
            assert!((sol.n_large[60 + k] / sol.n_large[60 - k] - 1.0).abs() < 1e-6);
        }
        // The mixture is colder than the small disks alone at the same modelled lines
        // (the large disks dissipate too).
        let host = mx.host.solve(120).unwrap();
        assert!(sol.small.t[30] < host.t[30]);
    }
}

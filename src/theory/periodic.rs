//! Steady, flow-free hydrodynamics of one gas in a periodic box with bath lines at any
//! heights and temperatures (PHYSICS.md §9): the general solver behind `edmd theory`.
//!
//! The equations are those of [`super::kinetic`] — constant pressure `p = n T p*(φ)`,
//! `dq/dz = −(d/2) n T ζ + Σ_j W_j δ(z − z_j)` (`d/2` = [`Gas::heat_capacity`]: 1 for
//! disks, 3/2 for spheres), `q = −K dT/dz` with the constant-pressure
//! conductivity [`Transport::conductivity_at_constant_p`] — but posed on the whole
//! periodic box instead of a symmetric half-slab, so lines at different temperatures
//! (the paper's Fig. 3) or at uneven spacing are solved too.
//!
//! Numerics: conservative finite differences on `M` periodic nodes `z_i = z_line,0 + i h`
//! (the first line on a node; the others too when their distance is a multiple of `h`,
//! as for the paper's lines half a box apart and `M` even),
//! `[K_{i+½}(T_{i+1} − T_i) − K_{i−½}(T_i − T_{i−1})]/h² = n_i T_i ζ_i − Σ_j W_j w_ij/h`,
//! with each line's power shared between the two nodes around it by linear weights
//! `w_ij` (first order in `h` for a line between nodes: the kink falls inside a cell) and the particle number `l_x h Σ n_i = N` closing the system; unknowns
//! `ln T_i` and `ln p`, Newton's method with a finite-difference Jacobian (three-node
//! stencil, coloured) and backtracking. Second order in `h`: the profile's error falls as
//! `h²` (tested), and on a symmetric scene it matches the RK4 shooting of
//! [`super::kinetic::LineGas`] (tested).

use super::hydro::{Gas, Transport};
use super::kinetic::{KineticError, Source};

/// One bath line: its height and what feeds the gas there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Height of the line.
    pub z: f64,
    /// Its power: measured, or modelled from the local state at its temperature.
    pub source: Source,
}

/// One gas in a periodic box `l_x × l_y` with bath lines across it (disks), or with bath
/// planes across a box of cross-section `l_x l_y` and height `l_z` (spheres: `lx` is then
/// the cross-section's area and `ly` the height).
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicGas<G = Transport> {
    /// The gas's transport.
    pub gas: G,
    /// Number of particles.
    pub n_disks: f64,
    /// Box width along the lines (disks), or the planes' area (spheres).
    pub lx: f64,
    /// Box height (across the lines; the period).
    pub ly: f64,
    /// The lines.
    pub lines: Vec<Line>,
}

/// A steady profile on the nodes `z_i = z_line,0 + i h` (taken modulo the box height).
#[derive(Clone, Debug, PartialEq)]
pub struct Steady {
    /// Node heights.
    pub z: Vec<f64>,
    /// Number density.
    pub n: Vec<f64>,
    /// Temperature (kinetic energy per disk).
    pub t: Vec<f64>,
    /// Heat flux along `+z` (the mean of the fluxes through the node's two faces).
    pub q: Vec<f64>,
    /// The (constant) pressure.
    pub p: f64,
    /// Power per unit length of each line, in the order of the lines.
    pub powers: Vec<f64>,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The state-dependent pieces of one evaluation.
struct Eval {
    r: Vec<f64>,
    n: Vec<f64>,
    powers: Vec<f64>,
}

impl<G: Gas> PeriodicGas<G> {
    /// For each line, the node below it and the weight of that node (the node above
    /// gets the rest).
    pub(crate) fn stencil(&self, m: usize) -> Vec<(usize, f64)> {
        let h = self.ly / m as f64;
        self.lines
            .iter()
            .map(|l| {
                let s = (l.z - self.lines[0].z).rem_euclid(self.ly) / h;
                let a = (s.floor() as usize).min(m - 1);
                (a, 1.0 - (s - a as f64))
            })
            .collect()
    }

    /// Residuals of the node equations (scaled by `scale`) and of the particle number,
    /// at unknowns `x = (ln T_0 … ln T_{M−1}, ln p)`.
    fn eval(&self, x: &[f64], scale: f64, lines: &[(usize, f64)]) -> Eval {
        let m = x.len() - 1;
        let h = self.ly / m as f64;
        let g = &self.gas;
        let c_v = g.heat_capacity();
        let p = x[m].exp();
        let t: Vec<f64> = x[..m].iter().map(|u| u.exp()).collect();
        let n: Vec<f64> = t.iter().map(|&ti| g.density_at(p, ti)).collect();
        // Face conductivities at the mean temperature of the face's two nodes.
        let k_face: Vec<f64> = (0..m)
            .map(|i| {
                let tf = 0.5 * (t[i] + t[(i + 1) % m]);
                g.constant_p_conductivity(g.density_at(p, tf), tf)
            })
            .collect();
        let mut r: Vec<f64> = (0..m)
            .map(|i| {
                let (ip, im) = ((i + 1) % m, (i + m - 1) % m);
                let div = (k_face[i] * (t[ip] - t[i]) - k_face[im] * (t[i] - t[im])) / (h * h);
                (div - c_v * n[i] * t[i] * g.cooling_rate(n[i], t[i])) / scale
            })
            .collect();
        let mut powers = Vec::with_capacity(lines.len());
        for (line, &(a, w)) in self.lines.iter().zip(lines) {
            let b = (a + 1) % m;
            let power = match line.source {
                Source::Measured(pw) => pw,
                Source::Modelled { t_line } => {
                    let (nl, tl) = (w * n[a] + (1.0 - w) * n[b], w * t[a] + (1.0 - w) * t[b]);
                    g.crossing_power(nl, tl, t_line)
                }
            };
            r[a] += power * w / h / scale;
            r[b] += power * (1.0 - w) / h / scale;
            powers.push(power);
        }
        r.push(self.lx * h * n.iter().sum::<f64>() / self.n_disks - 1.0);
        Eval { r, n, powers }
    }

    /// Solves on `nodes` periodic nodes.
    ///
    /// # Errors
    /// [`KineticError::NoProfile`] when the lines' powers cannot be balanced (a measured
    /// power fed to an elastic gas, a negative total) or Newton's method does not converge.
    pub fn solve(&self, nodes: usize) -> Result<Steady, KineticError> {
        let fail = |why: String| Err(KineticError::NoProfile { why });
        if nodes < 12 || self.lines.is_empty() {
            return fail("the solver needs at least 12 nodes and one line".into());
        }
        let m = nodes;
        let g = &self.gas;
        let mean_n = self.n_disks / (self.lx * self.ly);
        // A uniform first guess from the global balance `l_y (d/2) n T ζ = Σ W`.
        let measured: Vec<f64> = self
            .lines
            .iter()
            .filter_map(|l| match l.source {
                Source::Measured(w) => Some(w),
                Source::Modelled { .. } => None,
            })
            .collect();
        let t_lines: Vec<f64> = self
            .lines
            .iter()
            .filter_map(|l| match l.source {
                Source::Modelled { t_line } => Some(t_line),
                Source::Measured(_) => None,
            })
            .collect();
        let zeta1 = g.cooling_rate(mean_n, 1.0);
        let t0 = if t_lines.is_empty() {
            let total: f64 = measured.iter().sum();
            if zeta1 <= 0.0 || total <= 0.0 {
                return fail(format!(
                    "the measured powers (total {total:.3e} per unit length) cannot be balanced by this gas's cooling (r = {})",
                    g.restitution()
                ));
            }
            (total / (self.ly * mean_n * g.heat_capacity() * zeta1)).powf(2.0 / 3.0)
        } else {
            2.0 / 3.0 * t_lines.iter().sum::<f64>() / t_lines.len() as f64
        };
        let p0 = mean_n * t0 * g.reduced_pressure(g.packing(mean_n));
        let mut x: Vec<f64> = vec![t0.ln(); m];
        x.push(p0.ln());
        let k0 = g.constant_p_conductivity(mean_n, t0);
        let scale = k0 * t0 / (self.ly * self.ly) + mean_n * t0 * zeta1 * t0.sqrt();
        let lines = self.stencil(m);
        let colours = colour_ring(m);
        let (x, e, it) = newton(
            x,
            |x| self.eval(x, scale, &lines),
            |e| &e.r,
            |x, e| self.jacobian(x, e, scale, &lines, &colours),
            1e-12,
            200,
        )
        .map_err(|why| KineticError::NoProfile { why })?;
        Ok(self.finish(&x, e, it))
    }

    /// The profile at converged unknowns `x`.
    fn finish(&self, x: &[f64], e: Eval, iterations: usize) -> Steady {
        let m = x.len() - 1;
        let (g, h) = (&self.gas, self.ly / m as f64);
        let t: Vec<f64> = x[..m].iter().map(|u| u.exp()).collect();
        let p = x[m].exp();
        let face = |j: usize| {
            let tf = 0.5 * (t[j] + t[(j + 1) % m]);
            -g.constant_p_conductivity(g.density_at(p, tf), tf) * (t[(j + 1) % m] - t[j]) / h
        };
        let q = (0..m)
            .map(|i| 0.5 * (face(i) + face((i + m - 1) % m)))
            .collect();
        Steady {
            z: (0..m)
                .map(|i| (self.lines[0].z + i as f64 * h).rem_euclid(self.ly))
                .collect(),
            n: e.n,
            t,
            q,
            p,
            powers: e.powers,
            iterations,
        }
    }

    /// Dense Jacobian of [`Self::eval`] by finite differences: nodes of one colour are
    /// at least three apart, so each residual row sees one perturbed node per colour;
    /// the particle-number row is assembled from each node's own density change.
    fn jacobian(
        &self,
        x: &[f64],
        base: &Eval,
        scale: f64,
        lines: &[(usize, f64)],
        colours: &[Vec<usize>],
    ) -> Vec<Vec<f64>> {
        let m = x.len() - 1;
        let h = self.ly / m as f64;
        let mut jac = vec![vec![0.0; m + 1]; m + 1];
        let d = 1e-7;
        for nodes in colours {
            let mut xp = x.to_vec();
            for &k in nodes {
                xp[k] += d;
            }
            let e = self.eval(&xp, scale, lines);
            for &k in nodes {
                for i in [(k + m - 1) % m, k, (k + 1) % m] {
                    jac[i][k] = (e.r[i] - base.r[i]) / d;
                }
                jac[m][k] = self.lx * h * (e.n[k] - base.n[k]) / self.n_disks / d;
            }
        }
        let mut xp = x.to_vec();
        xp[m] += d;
        let e = self.eval(&xp, scale, lines);
        for (i, row) in jac.iter_mut().enumerate() {
            row[m] = (e.r[i] - base.r[i]) / d;
        }
        jac
    }

    /// Knudsen number `λ/L_T` at node `i`: the Enskog mean free path
    /// ([`Gas::mean_free_path`]: `1/(2√2 n σ χ)` for disks, `1/(√2 π n σ² χ)` for
    /// spheres) over the temperature's gradient length `T/|dT/dz|`.
    pub fn knudsen(&self, sol: &Steady, i: usize) -> f64 {
        let m = sol.t.len();
        let h = self.ly / m as f64;
        let dt = (sol.t[(i + 1) % m] - sol.t[(i + m - 1) % m]) / (2.0 * h);
        let n = sol.n[i];
        self.gas.mean_free_path(n) * dt.abs() / sol.t[i]
    }
}

/// Newton's method with backtracking for `r(x) = 0`: `eval` gives the state at `x`,
/// `res` its residuals, `jac` the Jacobian there. Each step is scaled to change no
/// unknown by more than 0.5 and halved until the squared residual falls. Converged when
/// the largest residual is below `tol`, or at the round-off floor: a vanishing step, or a
/// line search with no descent left at a residual below 1e-6 (near 1e-8 for the
/// steepest profiles, r = 0.6). Returns the unknowns, their state and the iterations.
pub(crate) fn newton<E>(
    mut x: Vec<f64>,
    eval: impl Fn(&[f64]) -> E,
    res: impl Fn(&E) -> &[f64],
    jac: impl Fn(&[f64], &E) -> Vec<Vec<f64>>,
    tol: f64,
    max_iter: usize,
) -> Result<(Vec<f64>, E, usize), String> {
    let merit = |e: &E| res(e).iter().map(|v| v * v).sum::<f64>();
    let mut e = eval(&x);
    for it in 0..max_iter {
        let worst = res(&e).iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if worst < tol {
            return Ok((x, e, it));
        }
        let Some(mut dx) = lu_solve(jac(&x, &e), res(&e).iter().map(|v| -v).collect()) else {
            return Err(format!("singular Newton matrix at iteration {it}"));
        };
        let big = dx.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if big < 1e-12 {
            return Ok((x, e, it));
        }
        if big > 0.5 {
            dx.iter_mut().for_each(|v| *v *= 0.5 / big);
        }
        let f0 = merit(&e);
        let mut lambda = 1.0;
        loop {
            let trial: Vec<f64> = x.iter().zip(&dx).map(|(a, d)| a + lambda * d).collect();
            let et = eval(&trial);
            if merit(&et) < f0 {
                (x, e) = (trial, et);
                break;
            }
            if lambda < 1e-6 {
                if worst < 1e-6 {
                    return Ok((x, e, it));
                }
                return Err(format!(
                    "Newton's line search stalled at residual {worst:.3e}"
                ));
            }
            lambda *= 0.5;
        }
    }
    Err(format!(
        "Newton's method did not converge in {max_iter} iterations"
    ))
}

/// `(n, T)` of a steady profile at height `z` (periodic linear interpolation).
pub fn at(sol: &Steady, ly: f64, z: f64) -> (f64, f64) {
    at_nodes(sol.z[0], ly, &sol.n, &sol.t, z)
}

/// `(n, T)` at height `z` from values `n`, `t` on the nodes `z0 + i h` of a period `ly`
/// (periodic linear interpolation).
pub fn at_nodes(z0: f64, ly: f64, n: &[f64], t: &[f64], z: f64) -> (f64, f64) {
    let m = t.len();
    let s = (z - z0).rem_euclid(ly) / (ly / m as f64);
    let i = (s.floor() as usize).min(m - 1);
    let w = s - i as f64;
    let j = (i + 1) % m;
    (n[i] + w * (n[j] - n[i]), t[i] + w * (t[j] - t[i]))
}

/// Greedy colouring of a ring of `m` nodes so that nodes of one colour are at least three
/// apart along the ring.
pub(crate) fn colour_ring(m: usize) -> Vec<Vec<usize>> {
    let mut colour = vec![usize::MAX; m];
    let mut out: Vec<Vec<usize>> = Vec::new();
    for k in 0..m {
        let taken: Vec<usize> = [m - 2, m - 1, 1, 2]
            .iter()
            .map(|o| colour[(k + o) % m])
            .collect();
        let c = (0..).find(|c| !taken.contains(c)).unwrap_or(0);
        colour[k] = c;
        if c == out.len() {
            out.push(Vec::new());
        }
        out[c].push(k);
    }
    out
}

/// Solves `A x = b` by Gaussian elimination with partial pivoting; `None` if singular.
pub(crate) fn lu_solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let piv = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 || !a[piv][c].is_finite() {
            return None;
        }
        a.swap(c, piv);
        b.swap(c, piv);
        let (top, rest) = a.split_at_mut(c + 1);
        let pivot_row = &top[c];
        for (k, row) in rest.iter_mut().enumerate() {
            let f = row[c] / pivot_row[c];
            if f != 0.0 {
                for (x, y) in row[c..].iter_mut().zip(&pivot_row[c..]) {
                    *x -= f * y;
                }
                b[c + 1 + k] -= f * b[c];
            }
        }
    }
    let mut x = vec![0.0; n];
    for c in (0..n).rev() {
        let s: f64 = (c + 1..n).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// The paper's box (160 × 160, lines at z = 30 and 110 with modelled sources at `t1`
/// and `t2`) holding `n_disks` of `gas`: the solver tests' scene.
#[cfg(test)]
pub(crate) fn paper_box_of(gas: Transport, n_disks: f64, t1: f64, t2: f64) -> PeriodicGas {
    PeriodicGas {
        gas,
        n_disks,
        lx: 160.0,
        ly: 160.0,
        lines: vec![
            Line {
                z: 30.0,
                source: Source::Modelled { t_line: t1 },
            },
            Line {
                z: 110.0,
                source: Source::Modelled { t_line: t2 },
            },
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::kinetic::LineGas;

    fn gas(r: f64) -> Transport {
        Transport {
            r,
            sigma: 2.0 * 1.12135,
            m: 1.0,
            modified: true,
        }
    }

    fn paper_box(r: f64, t1: f64, t2: f64) -> PeriodicGas {
        paper_box_of(gas(r), 1296.0, t1, t2)
    }

    #[test]
    fn elastic_gas_is_flat_or_carries_a_constant_flux() {
        // Equal lines: no cooling, no flux, T uniform at 2/3 of the line.
        let sol = paper_box(1.0, 1.0, 1.0).solve(120).unwrap();
        for &t in &sol.t {
            assert!((t - 2.0 / 3.0).abs() < 1e-9, "{t}");
        }
        // Unequal lines: the hot line's power crosses to the cold line, which takes it
        // all; the flux is constant between the lines.
        let sol = paper_box(1.0, 1.0, 3.0).solve(120).unwrap();
        assert!(sol.powers[1] > 0.0);
        assert!((sol.powers[0] + sol.powers[1]).abs() < 1e-10 * sol.powers[1]);
        let half = sol.powers[1] / 2.0;
        for i in (5..55).chain(65..115) {
            let up = if (i as f64) * 160.0 / 120.0 < 80.0 {
                -half
            } else {
                half
            };
            assert!((sol.q[i] / up - 1.0).abs() < 1e-6, "{i} {} {up}", sol.q[i]);
        }
    }

    #[test]
    fn matches_the_symmetric_shooting_and_holds_the_disks() {
        let s = paper_box(0.95, 1.0, 1.0);
        let sol = s.solve(800).unwrap();
        let h = 160.0 / 800.0;
        assert!((s.lx * h * sol.n.iter().sum::<f64>() / 1296.0 - 1.0).abs() < 1e-12);
        let shoot = LineGas {
            gas: gas(0.95),
            n_disks: 1296.0,
            lx: 160.0,
            half: 40.0,
            source: Source::Modelled { t_line: 1.0 },
        }
        .solve(400)
        .unwrap();
        // Nodes start at the line z = 30: the midpoint z = 70 is node 200, the line z = 110
        // node 400 (the shooting's steps 0 and 400 from the midpoint); second-order FD
        // against fourth-order RK4 (its own error at 400 steps below 1e-7): measured
        // 2e-6 at 800 nodes.
        assert!(
            (sol.t[200] / shoot.t[0] - 1.0).abs() < 2e-5,
            "{} {}",
            sol.t[200],
            shoot.t[0]
        );
        assert!((sol.t[400] / shoot.t[400] - 1.0).abs() < 2e-5);
        assert!((sol.p / shoot.p - 1.0).abs() < 2e-5);
        assert!((sol.powers[0] / shoot.power - 1.0).abs() < 1e-4);
        // Symmetric about each line and about each midpoint.
        for k in 1..200 {
            assert!((sol.t[400 + k] / sol.t[400 - k] - 1.0).abs() < 1e-9);
            assert!((sol.t[200 + k] / sol.t[200 - k] - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn error_falls_as_h_squared() {
        // Unequal lines (the paper's Fig. 3, T2/T1 = 5): the coldest temperature at
        // 60, 120, 240 nodes against 960; the error ratio of halving h is ~4.
        let s = paper_box(0.95, 5.0, 1.0);
        let tmin = |m: usize| {
            let sol = s.solve(m).unwrap();
            let (_, t) = at(&sol, 160.0, 110.0);
            (t, sol)
        };
        let (fine, sol) = tmin(960);
        let errs: Vec<f64> = [60, 120, 240]
            .iter()
            .map(|&m| (tmin(m).0 - fine).abs())
            .collect();
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!((3.0..5.5).contains(&ratio), "{errs:?}");
        }
        // The hot line gives, the cold line takes less (or gives back).
        assert!(sol.powers[0] > sol.powers[1]);
    }
}

//! Species temperatures relative to the box's long-wavelength flow.
//!
//! Kinetic theory's temperature is the mean kinetic energy of the *peculiar* velocity,
//! `v − u(r)`, with `u` the local flow velocity. A freely cooling gas in a periodic box
//! holds fluctuating shear flow at the box's longest wavelengths, and that flow cools by
//! viscosity (rate `ν k²`), not at the rate `ζ` of the heat: relative to the heat it
//! grows in time, even in boxes below the shear-instability length. The lab-frame
//! kinetic energy then counts the flow as heat, and `m u²/2` weighs 8× more on the heavy
//! disks of the paper's mixture, so the measured `T_L/T_S` drifts upward and the
//! measured Haff slope flattens (found in the validation runs; REPORT.md).
//!
//! [`FlowFit`] fits `u(r)` as a sum of `K` real Fourier modes (the uniform mode and
//! `cos k·r`, `sin k·r` for the wave vectors with `|n| ≤ n_max`, `k = 2π n/l`), by
//! mass-weighted least squares per velocity component, and returns the species
//! temperatures of what is left. Removing the fit also removes a little heat; for
//! independent velocities (molecular chaos) that part is exact and linear in the true
//! species temperatures, `E[T'_s] = Σ_t A_st T_t` with, per particle `j` of species `s`,
//! `A_st += δ_st (1 − 2 m_j φ_jᵀG⁻¹φ_j) + m_j φ_jᵀ G⁻¹ H_t G⁻¹ φ_j`, where
//! `G = Σ_l m_l φ_l φ_lᵀ` and `H_t = Σ_{l∈t} m_l φ_l φ_lᵀ`. [`FlowFit::temperatures`]
//! inverts it. With the uniform mode alone this is the zero-momentum correction of
//! [`crate::theory::zero_momentum_temperatures`].

use crate::core::system::Particle;
use std::f64::consts::PI;

/// Wave vectors `n = (n_x, n_y)` with `0 < |n| ≤ n_max`, one of each `±n` pair.
pub fn wave_vectors(n_max: u32) -> Vec<[i32; 2]> {
    let m = n_max as i32;
    let mut k = vec![];
    for nx in 0..=m {
        for ny in -m..=m {
            if nx * nx + ny * ny > m * m || (nx == 0 && ny <= 0) {
                continue;
            }
            k.push([nx, ny]);
        }
    }
    k
}

/// A least-squares fit of the flow field to a snapshot (positions and masses); see the
/// module docs.
#[derive(Clone, Debug)]
pub struct FlowFit {
    /// Mode values per particle, `K` each.
    phi: Vec<Vec<f64>>,
    /// `G⁻¹`.
    ginv: Vec<Vec<f64>>,
    k: usize,
}

impl FlowFit {
    /// Fit basis for particles at positions `x` with masses `m` in a periodic box `l`,
    /// modes with `|n| ≤ n_max` (`n_max = 0`: the uniform mode only). Returns `None`
    /// when the modes are not independent over these positions (fewer particles than
    /// modes).
    pub fn new(x: &[[f64; 2]], m: &[f64], l: [f64; 2], n_max: u32) -> Option<Self> {
        let ks = wave_vectors(n_max);
        let k = 1 + 2 * ks.len();
        let phi: Vec<Vec<f64>> = x
            .iter()
            .map(|p| {
                let mut f = Vec::with_capacity(k);
                f.push(1.0);
                for n in &ks {
                    let ph = 2.0 * PI * (n[0] as f64 * p[0] / l[0] + n[1] as f64 * p[1] / l[1]);
                    f.push(ph.cos());
                    f.push(ph.sin());
                }
                f
            })
            .collect();
        let mut g = vec![vec![0.0; k]; k];
        for (f, &mj) in phi.iter().zip(m) {
            for a in 0..k {
                for b in 0..k {
                    g[a][b] += mj * f[a] * f[b];
                }
            }
        }
        let ginv = invert(g)?;
        Some(FlowFit { phi, ginv, k })
    }

    /// Number of fitted modes `K` per velocity component.
    pub fn modes(&self) -> usize {
        self.k
    }

    /// Per species (`species[j] < ns`): the measured peculiar temperature
    /// `T'_s = ⟨m |v − u|²⟩_s / 2` and the independence matrix `A` (module docs).
    pub fn peculiar(
        &self,
        v: &[[f64; 2]],
        m: &[f64],
        species: &[usize],
        ns: usize,
    ) -> (Vec<f64>, Vec<Vec<f64>>) {
        let k = self.k;
        let mut rhs = [vec![0.0; k], vec![0.0; k]];
        let mut h = vec![vec![vec![0.0; k]; k]; ns];
        for ((f, vj), (&mj, &s)) in self.phi.iter().zip(v).zip(m.iter().zip(species)) {
            for a in 0..k {
                rhs[0][a] += mj * f[a] * vj[0];
                rhs[1][a] += mj * f[a] * vj[1];
                for b in 0..k {
                    h[s][a][b] += mj * f[a] * f[b];
                }
            }
        }
        let coef = [matvec(&self.ginv, &rhs[0]), matvec(&self.ginv, &rhs[1])];
        let sand: Vec<Vec<Vec<f64>>> = h
            .iter()
            .map(|ht| matmul(&matmul(&self.ginv, ht), &self.ginv))
            .collect();
        let mut t = vec![0.0; ns];
        let mut a = vec![vec![0.0; ns]; ns];
        let mut cnt = vec![0.0; ns];
        for ((f, vj), (&mj, &s)) in self.phi.iter().zip(v).zip(m.iter().zip(species)) {
            let u = [dot(&coef[0], f), dot(&coef[1], f)];
            t[s] += 0.5 * mj * ((vj[0] - u[0]).powi(2) + (vj[1] - u[1]).powi(2));
            cnt[s] += 1.0;
            a[s][s] += 1.0 - 2.0 * mj * dot(&matvec(&self.ginv, f), f);
            for (tt, st) in sand.iter().enumerate() {
                a[s][tt] += mj * dot(&matvec(st, f), f);
            }
        }
        for s in 0..ns {
            t[s] /= cnt[s];
            for x in &mut a[s] {
                *x /= cnt[s];
            }
        }
        (t, a)
    }

    /// The species temperatures with the fitted flow removed and the heat removed with
    /// it restored under molecular chaos: `T = A⁻¹ T'`. `None` if a species is absent or
    /// `A` is singular.
    pub fn temperatures(
        &self,
        v: &[[f64; 2]],
        m: &[f64],
        species: &[usize],
        ns: usize,
    ) -> Option<Vec<f64>> {
        let (t, a) = self.peculiar(v, m, species, ns);
        if t.iter().any(|x| !x.is_finite()) {
            return None;
        }
        Some(matvec(&invert(a)?, &t))
    }
}

/// The particles as [`FlowFit`] takes them.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// Positions, wrapped into the box.
    pub x: Vec<[f64; 2]>,
    /// Velocities.
    pub v: Vec<[f64; 2]>,
    /// Masses.
    pub m: Vec<f64>,
    /// Species indices.
    pub species: Vec<usize>,
}

/// The particles at time `now` (positions moved there virtually).
pub fn snapshot(p: &[Particle], l: [f64; 2], now: f64) -> Snapshot {
    let x = p
        .iter()
        .map(|q| {
            let dt = now - q.t;
            [
                (q.x[0] + q.v[0] * dt).rem_euclid(l[0]),
                (q.x[1] + q.v[1] * dt).rem_euclid(l[1]),
            ]
        })
        .collect();
    let v = p.iter().map(|q| q.v).collect();
    let m = p.iter().map(|q| q.mass).collect();
    let species = p.iter().map(|q| q.species as usize).collect();
    Snapshot { x, v, m, species }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn matvec(a: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    a.iter().map(|row| dot(row, x)).collect()
}

fn matmul(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = b[0].len();
    a.iter()
        .map(|row| {
            (0..n)
                .map(|j| row.iter().zip(b).map(|(x, bk)| x * bk[j]).sum())
                .collect()
        })
        .collect()
}

/// Gauss–Jordan inverse with partial pivoting; `None` if (numerically) singular.
fn invert(mut a: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |s, x| s.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    let mut b: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let d = a[c][c];
        for j in 0..n {
            a[c][j] /= d;
            b[c][j] /= d;
        }
        for i in 0..n {
            if i != c {
                let f = a[i][c];
                if f != 0.0 {
                    for j in 0..n {
                        a[i][j] -= f * a[c][j];
                        b[i][j] -= f * b[c][j];
                    }
                }
            }
        }
    }
    Some(b)
}

/// Synthetic snapshots for the tests here and in the theory module.
#[cfg(test)]
pub(crate) mod testdata {
    use super::*;
    use rand::RngExt;
    use rand_chacha::ChaCha8Rng;

    pub(crate) fn gauss(rng: &mut ChaCha8Rng) -> f64 {
        let u: f64 = rng.random::<f64>().max(1e-300);
        let w: f64 = rng.random();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * w).cos()
    }

    /// 74 light (m = 1, T = 1) and 8 heavy (m = 8, T = 1.3) disks, uniform positions.
    pub(crate) fn sample(rng: &mut ChaCha8Rng, l: f64) -> Snapshot {
        let (mut x, mut v, mut m, mut s) = (vec![], vec![], vec![], vec![]);
        for j in 0..82 {
            let (mj, tj, sj): (f64, f64, usize) =
                if j < 74 { (1.0, 1.0, 0) } else { (8.0, 1.3, 1) };
            x.push([rng.random::<f64>() * l, rng.random::<f64>() * l]);
            let sd = (tj / mj).sqrt();
            v.push([sd * gauss(rng), sd * gauss(rng)]);
            m.push(mj);
            s.push(sj);
        }
        Snapshot {
            x,
            v,
            m,
            species: s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::testdata::*;
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn wave_vector_counts() {
        assert_eq!(wave_vectors(0).len(), 0);
        assert_eq!(wave_vectors(1), vec![[0, 1], [1, 0]]);
        assert_eq!(wave_vectors(2).len(), 6);
    }

    /// A flow that lies in the span of the modes is removed exactly: adding it to the
    /// velocities changes no temperature (beyond round-off).
    #[test]
    fn a_flow_in_the_modes_is_removed() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let l = 40.0;
        let Snapshot {
            x,
            v,
            m,
            species: s,
        } = sample(&mut rng, l);
        let fit = FlowFit::new(&x, &m, [l, l], 1).expect("independent modes");
        assert_eq!(fit.modes(), 5);
        let t0 = fit.peculiar(&v, &m, &s, 2).0;
        let k = 2.0 * PI / l;
        let w: Vec<[f64; 2]> = v
            .iter()
            .zip(&x)
            .map(|(vj, xj)| {
                [
                    vj[0] + 0.7 * (k * xj[1]).sin() - 0.2,
                    vj[1] + 0.5 * (k * xj[0]).cos() + 0.3 * (k * xj[1]).sin(),
                ]
            })
            .collect();
        let t1 = fit.peculiar(&w, &m, &s, 2).0;
        for (a, b) in t0.iter().zip(&t1) {
            assert!((a - b).abs() < 1e-12 * a, "{a} vs {b}");
        }
        // The lab-frame temperatures do see it.
        let lab = FlowFit::new(&x, &m, [l, l], 0)
            .unwrap()
            .peculiar(&w, &m, &s, 2)
            .0;
        assert!(lab[0] > 1.05 * t1[0]);
    }

    /// Under molecular chaos the inverted temperatures are unbiased: 4000 independent
    /// samples (ChaCha8 seed 7) of the 82-disk mixture with T_S = 1, T_L = 1.3 give both back within
    /// 4.5 standard errors (false-alarm rate 7e-6 each), with 13 modes fitted.
    #[test]
    fn inverted_temperatures_are_unbiased() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut ts = vec![];
        let mut tl = vec![];
        let mut raw_l = vec![];
        for _ in 0..4000 {
            let Snapshot {
                x,
                v,
                m,
                species: s,
            } = sample(&mut rng, 40.0);
            let fit = FlowFit::new(&x, &m, [40.0, 40.0], 2).unwrap();
            let t = fit.temperatures(&v, &m, &s, 2).unwrap();
            ts.push(t[0]);
            tl.push(t[1]);
            raw_l.push(fit.peculiar(&v, &m, &s, 2).0[1]);
        }
        for (x, want) in [(&ts, 1.0), (&tl, 1.3)] {
            let ms = crate::observe::stats::mean_se(x);
            assert!(
                (ms.mean - want).abs() < 4.5 * ms.se,
                "{} ± {} against {want}",
                ms.mean,
                ms.se
            );
        }
        // Without the correction the heavy disks' temperature is biased far beyond that
        // (13 modes remove much of the heat of 8 heavy disks): the check can fail.
        let raw = crate::observe::stats::mean_se(&raw_l);
        assert!(raw.mean < 1.3 - 20.0 * raw.se, "{} ± {}", raw.mean, raw.se);
    }
}

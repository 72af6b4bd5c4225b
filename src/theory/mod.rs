//! The theory layer: the closed forms the validation compares against (PHYSICS.md §2–§4,
//! §6–§8) and the kinetic theory of the profiles with the `edmd theory` solver (§9). The
//! studies, the command line, the tests and the reports call the same functions;
//! `tests/theory.rs` checks them against the reference numbers in PHYSICS.md. It uses
//! the scene and profile types of [`crate::io`] and [`crate::observe`], never a run.

pub mod compare;
pub mod hydro;
pub mod hydro3;
pub mod kinetic;
pub mod mixture;
pub mod periodic;
pub mod rough;
pub mod shear;
pub mod sizes;
pub mod spheres;
pub mod steady;
pub mod thermophoresis;
pub mod tracer;
pub mod transients;

use std::f64::consts::PI;

/// One fourth-order Runge–Kutta step of `dy/dz = f(y)` from `y` over `h`.
pub fn rk4_step(f: impl Fn(f64) -> f64, y: f64, h: f64) -> f64 {
    let k1 = f(y);
    let k2 = f(y + 0.5 * h * k1);
    let k3 = f(y + 0.5 * h * k2);
    let k4 = f(y + h * k3);
    y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

/// One classical RK4 step of the 2-component system `(x, y)' = f(x, y)` with step `h`.
pub fn rk4_step2(f: impl Fn(f64, f64) -> (f64, f64), x: f64, y: f64, h: f64) -> (f64, f64) {
    let k1 = f(x, y);
    let k2 = f(x + 0.5 * h * k1.0, y + 0.5 * h * k1.1);
    let k3 = f(x + 0.5 * h * k2.0, y + 0.5 * h * k2.1);
    let k4 = f(x + h * k3.0, y + h * k3.1);
    (
        x + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
        y + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
    )
}

/// Henderson's equation of state for hard disks, `Z = P/(nT) = (1 + ν²/8)/(1 − ν)²`
/// (Mol. Phys. 30, 971 (1975), Eq. 5). Accurate to about 1e-4 at ν = 0.2; fluid branch.
pub fn henderson_z(nu: f64) -> f64 {
    (1.0 + nu * nu / 8.0) / (1.0 - nu).powi(2)
}

/// Henderson's contact value `g(σ) = (1 − 7ν/16)/(1 − ν)²`, consistent with `Z = 1 + 2νg`.
pub fn henderson_g(nu: f64) -> f64 {
    (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2)
}

/// Ten-term virial series of hard disks (Clisby & McCoy, J. Stat. Phys. 122, 15 (2006)):
/// `Z = 1 + Σ_{k=2..10} (B_k/B_2^{k−1}) (2ν)^{k−1}`.
pub fn virial_z(nu: f64) -> f64 {
    const B: [f64; 9] = [
        1.0, 0.782004, 0.53223180, 0.33355604, 0.1988425, 0.1148728, 0.0649930, 0.0362193,
        0.0199537,
    ];
    1.0 + B
        .iter()
        .enumerate()
        .map(|(k, b)| b * (2.0 * nu).powi(k as i32 + 1))
        .sum::<f64>()
}

/// Size moments of a mixture: `(⟨a⟩, ⟨a²⟩)` as number averages over `(radius, count)`.
pub fn size_moments(species: &[(f64, f64)]) -> (f64, f64) {
    let n: f64 = species.iter().map(|s| s.1).sum();
    let a1 = species.iter().map(|s| s.0 * s.1).sum::<f64>() / n;
    let a2 = species.iter().map(|s| s.0 * s.0 * s.1).sum::<f64>() / n;
    (a1, a2)
}

/// Jenkins–Mancini contact value of species `i`–`j` in 2D (J. Appl. Mech. 54, 27 (1987)):
/// `χ_ij = 1/(1−ν) + (9/16) ν/(1−ν)² z_ij`, `z_ij = 2 a_i a_j ⟨a⟩ / ((a_i + a_j) ⟨a²⟩)`.
/// About 1 % accurate at ν = 0.2 (Luding & Santos 2004); reduces to Henderson for one size.
pub fn jm_chi(nu: f64, ai: f64, aj: f64, a1: f64, a2: f64) -> f64 {
    let z = 2.0 * ai * aj * a1 / ((ai + aj) * a2);
    1.0 / (1.0 - nu) + 9.0 / 16.0 * nu / (1.0 - nu).powi(2) * z
}

/// A species for the mixture formulas: radius, mass, number density, temperature.
#[derive(Clone, Copy, Debug)]
pub struct Sp {
    /// Radius.
    pub a: f64,
    /// Mass.
    pub m: f64,
    /// Number density.
    pub n: f64,
    /// Temperature.
    pub t: f64,
}

/// Area fraction of a set of species.
pub fn area_fraction(sp: &[Sp]) -> f64 {
    sp.iter().map(|s| PI * s.a * s.a * s.n).sum()
}

fn moments(sp: &[Sp]) -> (f64, f64) {
    let v: Vec<(f64, f64)> = sp.iter().map(|s| (s.a, s.n)).collect();
    size_moments(&v)
}

/// Jenkins–Mancini `χ_ij` for a species list.
pub fn chi(sp: &[Sp], i: usize, j: usize) -> f64 {
    let (a1, a2) = moments(sp);
    jm_chi(area_fraction(sp), sp[i].a, sp[j].a, a1, a2)
}

/// Enskog rate at which one particle of species `i` collides with species `j`
/// (PHYSICS.md §2.4): `ω_ij = n_j σ_ij χ_ij √(2π (T_i/m_i + T_j/m_j))`, with JM `χ_ij`.
/// Exact in equilibrium given the true contact value.
pub fn enskog_omega(sp: &[Sp], i: usize, j: usize) -> f64 {
    let sig = sp[i].a + sp[j].a;
    sp[j].n * sig * chi(sp, i, j) * (2.0 * PI * (sp[i].t / sp[i].m + sp[j].t / sp[j].m)).sqrt()
}

/// Monodisperse Enskog collision frequency with Henderson's `g`:
/// `ω_E = (8 ν g/(√π σ)) √(T/m)`.
pub fn enskog_omega_mono(nu: f64, sigma: f64, t: f64, m: f64) -> f64 {
    8.0 * nu * henderson_g(nu) / (PI.sqrt() * sigma) * (t / m).sqrt()
}

/// Pressure of a mixture (PHYSICS.md §2.5), general `r` and temperatures:
/// `P = Σ n_i T_i + (π/4)(1+r) Σ_ij n_i n_j σ_ij² χ_ij (m_j T_i + m_i T_j)/(m_i + m_j)`.
pub fn pressure(sp: &[Sp], r: f64) -> f64 {
    let kin: f64 = sp.iter().map(|s| s.n * s.t).sum();
    let mut coll = 0.0;
    for i in 0..sp.len() {
        for j in 0..sp.len() {
            let sig = sp[i].a + sp[j].a;
            coll += sp[i].n
                * sp[j].n
                * sig
                * sig
                * chi(sp, i, j)
                * (sp[j].m * sp[i].t + sp[i].m * sp[j].t)
                / (sp[i].m + sp[j].m);
        }
    }
    kin + PI / 4.0 * (1.0 + r) * coll
}

/// Exact monodisperse equilibrium identity (PHYSICS.md §2.5):
/// `Z − 1 = (σ ω/4) √(π m/T)`, with `ω` the collision rate per particle.
pub fn z_from_collision_rate(sigma: f64, omega: f64, m: f64, t: f64) -> f64 {
    1.0 + sigma * omega / 4.0 * (PI * m / t).sqrt()
}

/// Sonine coefficient of the 2D homogeneous cooling state, first Sonine approximation
/// (van Noije & Ernst, Granular Matter 1, 57 (1998)):
/// `a2 = 16(1−r)(1−2r²)/(57 − 25r + 30r²(1−r))`. ±15 % at r ≥ 0.9 (PHYSICS.md §3.2).
pub fn a2_van_noije_ernst(r: f64) -> f64 {
    16.0 * (1.0 - r) * (1.0 - 2.0 * r * r) / (57.0 - 25.0 * r + 30.0 * r * r * (1.0 - r))
}

/// Haff's law in collision-count form, 2D monodisperse (PHYSICS.md §3.1):
/// `d ln T/dC = −((1−r²)/2)(1 + 3a2/16)/(1 − a2/16)`, with `C = 2 N_coll/N`.
pub fn haff_slope(r: f64, a2: f64) -> f64 {
    -((1.0 - r * r) / 2.0) * (1.0 + 3.0 * a2 / 16.0) / (1.0 - a2 / 16.0)
}

/// Partial cooling rate of species `i` (Garzó & Dufty, PRE 60, 5706 (1999), 2D,
/// Maxwellian approximation; PHYSICS.md §3.3).
pub fn gd_zeta(sp: &[Sp], i: usize, r: f64) -> f64 {
    let mut z = 0.0;
    for j in 0..sp.len() {
        let sig = sp[i].a + sp[j].a;
        let mu_ji = sp[j].m / (sp[i].m + sp[j].m);
        let th = (sp[i].t / sp[i].m + sp[j].t / sp[j].m).sqrt();
        z += sp[j].n
            * chi(sp, i, j)
            * sig
            * mu_ji
            * (1.0 + r)
            * th
            * (1.0 - mu_ji * (1.0 + r) / 2.0 * (1.0 + sp[i].m * sp[j].t / (sp[j].m * sp[i].t)));
    }
    2.0 * (2.0 * PI).sqrt() * z
}

/// Temperature ratio `γ = T_2/T_1` of a binary mixture in the HCS (`ζ_1 = ζ_2`), by
/// bisection in `ln γ` on `[0.01, 100]`: 64 halvings, below the resolution of an `f64`.
pub fn gd_temperature_ratio(sp: &[Sp; 2], r: f64) -> f64 {
    let f = |g: f64| {
        let mut s = *sp;
        s[0].t = 1.0;
        s[1].t = g;
        gd_zeta(&s, 0, r) - gd_zeta(&s, 1, r)
    };
    let (mut lo, mut hi) = (0.01f64.ln(), 100f64.ln());
    let flo = f(lo.exp()) > 0.0;
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if (f(mid.exp()) > 0.0) == flo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// Kinetic temperatures measured in a finite system whose total momentum is held at
/// zero, given the true species temperatures: with `v_i = u_i − V`, `V = Σ m u/M`,
/// independent `u_i`, `T_i,meas = T_i − 2 m_i T_i/M + m_i Σ_j N_j m_j T_j / M²`
/// (`M` the total mass). Equal temperatures give `T (1 − m_i/M)`. `sp[k].n` is read as
/// the particle count `N_k` here.
pub fn zero_momentum_temperatures(sp: &[Sp]) -> Vec<f64> {
    let m_tot: f64 = sp.iter().map(|s| s.n * s.m).sum();
    let sum: f64 = sp.iter().map(|s| s.n * s.m * s.t).sum();
    sp.iter()
        .map(|s| s.t - 2.0 * s.m * s.t / m_tot + s.m * sum / (m_tot * m_tot))
        .collect()
}

/// Fraction of collisions the TC model makes elastic in a homogeneous gas with collision
/// rate `ω` per particle: `1 − exp(−2 ω t_c)` (Poisson estimate, PHYSICS.md §3.4).
pub fn tc_elastic_fraction(omega: f64, tc: f64) -> f64 {
    1.0 - (-2.0 * omega * tc).exp()
}

/// Ideal gas (no collisions) between two Rayleigh bath lines: the time-averaged kinetic
/// energy per particle is exactly `√(T1 T2)/2` (PHYSICS.md §4.2).
pub fn ideal_gas_bath_energy(t1: f64, t2: f64) -> f64 {
    (t1 * t2).sqrt() / 2.0
}

/// Excess kurtosis of one velocity component in an NVE gas with `D` quadratic degrees of
/// freedom: `−6/(D+2)` (PHYSICS.md §2.1).
pub fn nve_kurtosis_offset(dof: f64) -> f64 {
    -6.0 / (dof + 2.0)
}

/// Offset of the single-particle `a2` estimator with the instantaneous temperature in an
/// NVE gas: `−2/(D+2)` (PHYSICS.md §2.1).
pub fn nve_a2_offset(dof: f64) -> f64 {
    -2.0 / (dof + 2.0)
}

/// Critical shear wavelength of the HCS, monodisperse 2D Enskog (PHYSICS.md §3.4):
/// `k σ = (4ν/√π) √(χ(1−r²)/E_η)`, `E_η = (1+νχ)²/χ + (8/π)ν²χ`; returns `L_c = 2π/k`.
pub fn shear_critical_length(nu: f64, sigma: f64, r: f64) -> f64 {
    let chi = henderson_g(nu);
    let e = (1.0 + nu * chi).powi(2) / chi + 8.0 / PI * nu * nu * chi;
    let k = 4.0 * nu / PI.sqrt() * (chi * (1.0 - r * r) / e).sqrt() / sigma;
    2.0 * PI / k
}

/// The paper's mixture at temperature `t` (PHYSICS.md §0): 1176 S (a = 1, m = 1) and
/// 120 L (a = 2, m = 8) in a 160 × 160 box.
pub fn paper_mixture(t: f64) -> [Sp; 2] {
    let area = 160.0 * 160.0;
    [
        Sp {
            a: 1.0,
            m: 1.0,
            n: 1176.0 / area,
            t,
        },
        Sp {
            a: 2.0,
            m: 8.0,
            n: 120.0 / area,
            t,
        },
    ]
}

/// Hydrostatic density profile of elastic hard disks of radius `a` and mass `m` at
/// temperature `t` under gravity `g` (downwards) between walls at 0 and `l`, in the
/// local-density approximation (PHYSICS.md §6.3): `dP/dz = −m g n` with
/// `P = n T Z(π a² n)` (Henderson), so `dn/dz = −(m g/T) n / (Z + ν Z')`, integrated by
/// RK4 from the floor contact `z = a` up to `l − a` with the contact density chosen so
/// that `∫ n dz = per_length` (disks per unit floor length). Returns `n` at the points
/// `a + k h`, `k = 0 … K`, and `h`.
pub fn hydrostatic_profile(
    per_length: f64,
    a: f64,
    m: f64,
    g: f64,
    t: f64,
    l: f64,
) -> (Vec<f64>, f64) {
    let steps = 4000;
    let h = (l - 2.0 * a) / steps as f64;
    let k = m * g / t;
    let dudn = |n: f64| {
        let nu = PI * a * a * n;
        let e = 1e-7 * nu.max(1e-7);
        let z = henderson_z(nu);
        z + nu * (henderson_z(nu + e) - henderson_z(nu - e)) / (2.0 * e)
    };
    let f = |n: f64| -k * n / dudn(n);
    let integrate = |n0: f64| {
        let mut n = vec![n0];
        let mut y = n0;
        for _ in 0..steps {
            y = rk4_step(f, y, h);
            n.push(y);
        }
        n
    };
    let total = |n: &[f64]| {
        // Trapezoid over the points.
        h * (n.iter().sum::<f64>() - 0.5 * (n[0] + n[n.len() - 1]))
    };
    // Bisection on the contact density, below close packing.
    let (mut lo, mut hi) = (0.0, 0.9 / (PI * a * a));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if total(&integrate(mid)) < per_length {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (integrate(0.5 * (lo + hi)), h)
}

/// Mean energy a sinusoidally vibrating elastic wall gives per contact to disks of mass
/// `m` arriving from a half-Maxwellian stream at temperature `t` (their density at the
/// wall ∝ `exp(−m w²/2T)` in the normal speed `w`), in the dilute, small-amplitude limit
/// of McNamara & Luding, PRE 58, 813 (1998) and Kumaran, JFM 364, 163 (1998): each disk
/// meets the face once, at a phase uniform in time, at the rate `w + u` (`u = U cos θ`,
/// `U = 2π f A` the peak wall speed), and gains `ΔE = 2 m u (u + w)` (PHYSICS.md §6.2).
/// Averaged exactly over `w > max(0, −u)` (closed forms in erfc) and over the phase
/// (midpoint rule, 4096 points); to leading order it is `2 m U²`, independent of `T`.
pub fn vibrating_wall_gain(u_peak: f64, t: f64, m: f64) -> f64 {
    use statrs::function::erf::erfc;
    let s = (t / m).sqrt();
    let k = (2.0 / std::f64::consts::PI).sqrt();
    let j = |c: f64| {
        let e = (-c * c / (2.0 * s * s)).exp();
        let j0 = erfc(c / (s * std::f64::consts::SQRT_2));
        let j1 = k * s * e;
        let j2 = s * s * j0 + k * s * c * e;
        (j0, j1, j2)
    };
    let n = 4096;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..n {
        let theta = 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / n as f64;
        let u = u_peak * theta.cos();
        let (j0, j1, j2) = j((-u).max(0.0));
        num += 2.0 * m * u * (j2 + 2.0 * u * j1 + u * u * j0);
        den += j1 + u * j0;
    }
    num / den
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::flow::testdata::sample;
    use crate::observe::flow::{FlowFit, Snapshot};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// With the uniform mode alone, the independence matrix is the zero-momentum
    /// correction of this module, exactly.
    #[test]
    fn uniform_mode_is_the_zero_momentum_correction() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let Snapshot {
            x,
            v,
            m,
            species: s,
        } = sample(&mut rng, 40.0);
        let fit = FlowFit::new(&x, &m, [40.0, 40.0], 0).unwrap();
        let (_, a) = fit.peculiar(&v, &m, &s, 2);
        let sp = |n: f64, mass: f64, t: f64| Sp {
            a: 1.0,
            m: mass,
            n,
            t,
        };
        for (ts, tl) in [(1.0, 0.0), (0.0, 1.0)] {
            let zm = zero_momentum_temperatures(&[sp(74.0, 1.0, ts), sp(8.0, 8.0, tl)]);
            for sidx in 0..2 {
                let pred = a[sidx][0] * ts + a[sidx][1] * tl;
                assert!((pred - zm[sidx]).abs() < 1e-12, "{pred} vs {}", zm[sidx]);
            }
        }
    }
}

//! The closed forms of hard spheres (d = 3) that the 3D checks compare against
//! (PHYSICS-3D.md §2–§6): the Carnahan–Starling and BMCSL equations of state with their
//! contact values, Enskog collision rates, the exact virial–collision identity, the
//! homogeneous cooling state (Haff, the Sonine coefficient `a2` in any dimension,
//! Garzó–Dufty temperature ratios, the shear instability), bath planes and thermal walls,
//! the rough-sphere mean field and the Navier–Stokes coefficients.
//!
//! Units as in the sheet: `σ = 2a`, `T = m⟨v²⟩/3` (three translational degrees of
//! freedom), `φ = (π/6) n σ³`. [`Sp`] is shared with the 2D formulas; here `n` is a
//! number density per volume. The dimension-independent results (the fixed-momentum
//! temperatures [`crate::theory::zero_momentum_temperatures`], the smooth two-body rule)
//! are not repeated. `tests/spheres.rs` checks every function against the sheet's tables,
//! and the rough-sphere coefficients against a Monte Carlo of the engine's own rule
//! ([`monte_carlo_rates`]); [`boltzmann_dsmc`] is the exact Boltzmann reference for the
//! rough-sphere cooling state.

use crate::core::kinematics::{RoughSphere, rough_collide_3d};
use crate::observe::stats::MeanSe;
use crate::theory::Sp;
use crate::theory::rough::weighted_ratio;
use std::f64::consts::PI;

/// Equation of state and collision frequency of equal hard spheres measured with
/// Smallenburg's event-driven code (PHYSICS-3D.md §2: NVE, N = 4000, about 1.5·10⁷
/// collisions per point): `(φ, Z, SE of Z, ω σ)` with `ω` in units of `√(T/m)/σ·σ`, i.e.
/// `ω σ √(m/T)`. The sheet gives `ω` without an SE; through the exact identity
/// `Z − 1 = (σω/6)√(πm/T)` its SE is `6/√π` times that of `Z`.
pub const EDMD_EQUATION_OF_STATE: [(f64, f64, f64, f64); 4] = [
    (0.2, 2.4094, 0.0004, 4.7701),
    (0.3, 3.9843, 0.0009, 10.101),
    (0.4, 6.9468, 0.0016, 20.127),
    (0.45, 9.4055, 0.0028, 28.442),
];

/// Carnahan–Starling compressibility `Z = P/(nT) = (1 + φ + φ² − φ³)/(1 − φ)³`
/// (J. Chem. Phys. 51, 635 (1969); PHYSICS-3D.md §2). It lies 0.13–0.30 % below the
/// event-driven values of the sheet at φ = 0.2–0.45.
pub fn cs_z(phi: f64) -> f64 {
    (1.0 + phi + phi * phi - phi.powi(3)) / (1.0 - phi).powi(3)
}

/// Carnahan–Starling contact value `χ = (1 − φ/2)/(1 − φ)³`, consistent with
/// `Z = 1 + 4φχ`.
pub fn cs_chi(phi: f64) -> f64 {
    (1.0 - 0.5 * phi) / (1.0 - phi).powi(3)
}

/// `∂ ln χ/∂φ = 3/(1 − φ) − 1/(2 − φ)` of [`cs_chi`].
pub fn cs_dlnchi(phi: f64) -> f64 {
    3.0 / (1.0 - phi) - 1.0 / (2.0 - phi)
}

/// Volume fraction `Σ (4/3) π a³ n` of a set of species.
pub fn volume_fraction(sp: &[Sp]) -> f64 {
    sp.iter().map(|s| 4.0 / 3.0 * PI * s.a.powi(3) * s.n).sum()
}

/// Number density of spheres of diameter `sigma` at volume fraction `phi`:
/// `n = 6φ/(π σ³)`.
pub fn density(phi: f64, sigma: f64) -> f64 {
    6.0 * phi / (PI * sigma.powi(3))
}

/// BMCSL contact value of species `i`–`j` (Mansoori, Carnahan, Starling & Leland,
/// J. Chem. Phys. 54, 1523 (1971), as in MFIX's `G_0`; PHYSICS-3D.md §2):
/// `χ_ij = 1/(1−φ) + 3ξ₂h_ij/(1−φ)² + 2ξ₂²h_ij²/(1−φ)³`, `ξ₂ = (π/6) Σ n_k σ_k²`,
/// `h_ij = σ_iσ_j/(σ_i + σ_j)`. One size gives [`cs_chi`].
pub fn bmcsl_chi(sp: &[Sp], i: usize, j: usize) -> f64 {
    let phi = volume_fraction(sp);
    let xi2: f64 = PI / 6.0 * sp.iter().map(|s| s.n * 4.0 * s.a * s.a).sum::<f64>();
    let (si, sj) = (2.0 * sp[i].a, 2.0 * sp[j].a);
    let h = si * sj / (si + sj);
    let e = 1.0 - phi;
    1.0 / e + 3.0 * xi2 * h / (e * e) + 2.0 * xi2 * xi2 * h * h / (e * e * e)
}

/// Pressure of a sphere mixture with BMCSL contact values (PHYSICS-3D.md §2), general `r`
/// and species temperatures:
/// `P = Σ n_i T_i + (π/3)(1+r) Σ_ij n_i n_j σ_ij³ χ_ij (m_j T_i + m_i T_j)/(m_i + m_j)`,
/// `σ_ij = a_i + a_j`. At `r = 1` and one temperature, `P/(nT)` is the BMCSL equation of
/// state.
pub fn pressure(sp: &[Sp], r: f64) -> f64 {
    let kin: f64 = sp.iter().map(|s| s.n * s.t).sum();
    let mut coll = 0.0;
    for i in 0..sp.len() {
        for j in 0..sp.len() {
            let sig = sp[i].a + sp[j].a;
            coll += sp[i].n
                * sp[j].n
                * sig.powi(3)
                * bmcsl_chi(sp, i, j)
                * (sp[j].m * sp[i].t + sp[i].m * sp[j].t)
                / (sp[i].m + sp[j].m);
        }
    }
    kin + PI / 3.0 * (1.0 + r) * coll
}

/// Enskog rate at which one sphere of species `i` meets species `j` (PHYSICS-3D.md §2):
/// `ω_ij = 2√(2π) n_j σ_ij² χ_ij √(T_i/m_i + T_j/m_j)` with BMCSL `χ_ij`.
pub fn enskog_omega(sp: &[Sp], i: usize, j: usize) -> f64 {
    let sig = sp[i].a + sp[j].a;
    2.0 * (2.0 * PI).sqrt()
        * sp[j].n
        * sig
        * sig
        * bmcsl_chi(sp, i, j)
        * (sp[i].t / sp[i].m + sp[j].t / sp[j].m).sqrt()
}

/// Monodisperse Enskog collision frequency per sphere with the Carnahan–Starling
/// contact value: `ω_E = 4 n σ² χ √(π T/m)`.
pub fn enskog_omega_mono(phi: f64, sigma: f64, t: f64, m: f64) -> f64 {
    4.0 * density(phi, sigma) * sigma * sigma * cs_chi(phi) * (PI * t / m).sqrt()
}

/// Exact monodisperse equilibrium identity of hard spheres (PHYSICS-3D.md §2):
/// `Z − 1 = (σ ω/6) √(π m/T)`, `ω` the measured collision rate per sphere (in `d`
/// dimensions `σω/(2d)`: [`crate::theory::z_from_collision_rate`] is the 2D one).
pub fn z_from_collision_rate(sigma: f64, omega: f64, m: f64, t: f64) -> f64 {
    1.0 + sigma * omega / 6.0 * (PI * m / t).sqrt()
}

/// Sonine coefficient of the homogeneous cooling state in `d` dimensions, first Sonine
/// approximation (van Noije & Ernst, Granular Matter 1, 57 (1998); rederived for d = 2
/// and 3 in PHYSICS-3D.md §3):
/// `a2 = 16(1−r)(1−2r²)/(9 + 24d − r(41 − 8d) + 30r²(1−r))`. At `d = 2` it is
/// [`crate::theory::a2_van_noije_ernst`].
pub fn a2_hcs(r: f64, d: f64) -> f64 {
    16.0 * (1.0 - r) * (1.0 - 2.0 * r * r)
        / (9.0 + 24.0 * d - r * (41.0 - 8.0 * d) + 30.0 * r * r * (1.0 - r))
}

/// Haff cooling rate of monodisperse spheres (PHYSICS-3D.md §3):
/// `ζ = ((1 − r²)/3) ω_E (1 + 3a2/16)`, with `ω_E` the Enskog frequency at the current
/// temperature; `T(t) = T0/(1 + t/t0)²` with `t0 = 2/ζ(T0)`.
pub fn haff_zeta(r: f64, omega_e: f64, a2: f64) -> f64 {
    (1.0 - r * r) / 3.0 * omega_e * (1.0 + 3.0 * a2 / 16.0)
}

/// Haff's law per collision, monodisperse spheres: `d ln T/dC = −((1−r²)/3)(1 +
/// 3a2/16)/(1 − a2/16)`, `C = 2 N_coll/N` (the collision rate is `ω_E(1 − a2/16)`).
pub fn haff_slope(r: f64, a2: f64) -> f64 {
    -((1.0 - r * r) / 3.0) * (1.0 + 3.0 * a2 / 16.0) / (1.0 - a2 / 16.0)
}

/// Partial cooling rate of species `i` of a sphere mixture (Garzó & Dufty, PRE 59, 5895
/// (1999), Maxwellian approximation, as MFIX's `cooling_rate.f`; PHYSICS-3D.md §3):
/// `ζ_i = (8/3)√(2π) Σ_j n_j χ_ij σ_ij² μ_ji (1+r) √(T_i/m_i + T_j/m_j)
/// [1 − μ_ji (1+r)(1 + m_i T_j/(m_j T_i))/2]`, `μ_ji = m_j/(m_i + m_j)`, with the
/// contact values `chi(i, j)` (BMCSL, or 1 for the dilute gas).
pub fn gd_zeta(sp: &[Sp], i: usize, r: f64, chi: impl Fn(usize, usize) -> f64) -> f64 {
    let mut z = 0.0;
    for j in 0..sp.len() {
        let sig = sp[i].a + sp[j].a;
        let mu_ji = sp[j].m / (sp[i].m + sp[j].m);
        let th = (sp[i].t / sp[i].m + sp[j].t / sp[j].m).sqrt();
        z += sp[j].n
            * chi(i, j)
            * sig
            * sig
            * mu_ji
            * (1.0 + r)
            * th
            * (1.0 - mu_ji * (1.0 + r) / 2.0 * (1.0 + sp[i].m * sp[j].t / (sp[j].m * sp[i].t)));
    }
    8.0 / 3.0 * (2.0 * PI).sqrt() * z
}

/// Temperature ratio `γ = T_2/T_1` of a binary sphere mixture in the HCS
/// (`ζ_1 = ζ_2`, [`gd_zeta`]), with BMCSL contact values or, if `dilute`, `χ = 1`; by
/// bisection in `ln γ` on `[0.01, 100]` (64 halvings, below an `f64`'s resolution).
pub fn gd_temperature_ratio(sp: &[Sp; 2], r: f64, dilute: bool) -> f64 {
    let f = |g: f64| {
        let mut s = *sp;
        s[0].t = 1.0;
        s[1].t = g;
        let chi = |i: usize, j: usize| if dilute { 1.0 } else { bmcsl_chi(&s, i, j) };
        gd_zeta(&s, 0, r, chi) - gd_zeta(&s, 1, r, chi)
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

/// Critical length of the shear instability of the monodisperse HCS (PHYSICS-3D.md §3):
/// `(k σ)² = (1152/(15π))(1 − r²) χ φ² (1 + 3a2/16)/η*`, with the Carnahan–Starling `χ`
/// and the Navier–Stokes `η*` of [`NavierStokes`] at `r`; returns `L_c = 2π/k`. A
/// periodic box shorter than `L_c` stays homogeneous. The sheet gives ±10 % (the papers
/// were not read).
pub fn shear_critical_length(phi: f64, sigma: f64, r: f64) -> f64 {
    let a2 = a2_hcs(r, 3.0);
    let eta = NavierStokes::new(r, a2).eta_star(phi);
    let k2 =
        1152.0 / (15.0 * PI) * (1.0 - r * r) * cs_chi(phi) * phi * phi * (1.0 + 3.0 * a2 / 16.0)
            / eta;
    2.0 * PI * sigma / k2.sqrt()
}

/// Ideal gas (no collisions) between two bath planes drawing speeds by the 3D law
/// ([`crate::core::kinematics::bath_speed_3d`]): the time-averaged kinetic energy per
/// particle is exactly `√(T1 T2)` (in `d` dimensions `((d−1)/2) √(T1 T2)`;
/// PHYSICS-3D.md §4).
pub fn ideal_gas_bath_energy(t1: f64, t2: f64) -> f64 {
    (t1 * t2).sqrt()
}

/// Knudsen gas between two thermal walls (normal speed flux-weighted, two tangential
/// Gaussian components): kinetic energy per particle `(3/2) √(T1 T2)`, i.e.
/// `T = √(T1 T2)` (in `d` dimensions `(d/2) √(T1 T2)`; PHYSICS-3D.md §4).
pub fn knudsen_energy(t1: f64, t2: f64) -> f64 {
    1.5 * (t1 * t2).sqrt()
}

/// Local density gradient of an elastic sphere gas in equilibrium under gravity `g`
/// (hydrostatic balance with Carnahan–Starling, PHYSICS-3D.md §4):
/// `dn/dz = −(m g/T) n (1−φ)⁴/(1 + 4φ + 4φ² − 4φ³ + φ⁴)`, `φ = (π/6) n σ³`
/// (barometric `−m g n/T` as `φ → 0`).
pub fn hydrostatic_slope(n: f64, sigma: f64, m: f64, g: f64, t: f64) -> f64 {
    let phi = PI / 6.0 * n * sigma.powi(3);
    let p2 = phi * phi;
    -(m * g / t) * n * (1.0 - phi).powi(4) / (1.0 + 4.0 * phi + 4.0 * p2 - 4.0 * p2 * phi + p2 * p2)
}

/// The density `n(z)` of an elastic sphere gas in hydrostatic balance with the
/// Carnahan–Starling equation of state (local-density approximation,
/// [`hydrostatic_slope`]) at inverse gravity length `k = m g/T`, from `n(z0) = n0`
/// upwards: `steps + 1` values at `z0 + j (z1 − z0)/steps`, by fourth-order Runge–Kutta.
pub fn hydrostatic_profile3(
    n0: f64,
    [z0, z1]: [f64; 2],
    steps: usize,
    sigma: f64,
    k: f64,
) -> Vec<f64> {
    let h = (z1 - z0) / steps as f64;
    let f = |n: f64| hydrostatic_slope(n, sigma, k, 1.0, 1.0);
    let mut out = Vec::with_capacity(steps + 1);
    let mut y = n0;
    out.push(y);
    for _ in 0..steps {
        y = super::rk4_step(f, y, h);
        out.push(y);
    }
    out
}

/// Homogeneous cooling of equal rough spheres in the mean-field (Maxwellian)
/// approximation (PHYSICS-3D.md §5; the structure of Huthmann & Zippelius, PRE 56, R6275
/// (1997)): with `T_tr = m⟨v²⟩/3`, `T_rot = I⟨ω²⟩/3`, `I = q m a²`,
/// `η = q(1+β)/(2(1+q))`,
///
/// ```text
/// dT_tr/dt  = G [−A T_tr^{3/2} + B T_tr^{1/2} T_rot],   A = (1 − r²)/4 + η(1 − η),
/// dT_rot/dt = G [ B T_tr^{3/2} − C T_tr^{1/2} T_rot],   B = η²/q,  C = (η/q)(1 − η/q),
/// ```
///
/// `G = (16/3) n σ² χ √(π/m)`. Per collision per sphere (`dC = ω_E(T_tr) dt`,
/// `G √T_tr = (4/3) ω_E`) the system is linear. 2D has a factor 2 on `dT_rot/dt` (one
/// rotational degree of freedom; [`crate::theory::rough::RoughCooling`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughCooling3 {
    /// `A`.
    pub a: f64,
    /// `B`.
    pub b: f64,
    /// `C`.
    pub c: f64,
}

impl RoughCooling3 {
    /// Coefficients for normal restitution `r`, tangential `beta` and `I = q m a²`.
    pub fn new(r: f64, beta: f64, q: f64) -> Self {
        let eta = q * (1.0 + beta) / (2.0 * (1.0 + q));
        RoughCooling3 {
            a: 0.25 * (1.0 - r * r) + eta * (1.0 - eta),
            b: eta * eta / q,
            c: eta / q * (1.0 - eta / q),
        }
    }

    /// `(dT_tr/dC, dT_rot/dC) = (4/3)(−A T_tr + B T_rot, B T_tr − C T_rot)`.
    pub fn rates(&self, t_tr: f64, t_rot: f64) -> (f64, f64) {
        (
            4.0 / 3.0 * (-self.a * t_tr + self.b * t_rot),
            4.0 / 3.0 * (self.b * t_tr - self.c * t_rot),
        )
    }

    /// The asymptotic `R = T_rot/T_tr = [A − C + √((A − C)² + 4B²)]/(2B)` (`0` for
    /// smooth spheres, `B = 0`), written without cancellation for `A > C`.
    pub fn ratio(&self) -> f64 {
        if self.b == 0.0 {
            return 0.0;
        }
        let p = self.a - self.c;
        let s = (p * p + 4.0 * self.b * self.b).sqrt();
        if p > 0.0 {
            2.0 * self.b / (s - p).max(f64::MIN_POSITIVE)
        } else {
            (p + s) / (2.0 * self.b)
        }
    }

    /// The late-time `ζ_tr/(G √T_tr) = A − B R` (both temperatures then fall at one
    /// rate).
    pub fn decay(&self) -> f64 {
        self.a - self.b * self.ratio()
    }

    /// `(T_tr, T_rot)` after `c` collisions per sphere from `(t_tr, t_rot)`: the exact
    /// solution of the linear system of [`RoughCooling3::rates`], `exp(M c)` by the two
    /// real eigenvalues of the symmetric `M = (4/3)[[−A, B], [B, −C]]`.
    pub fn evolve(&self, t_tr: f64, t_rot: f64, c: f64) -> (f64, f64) {
        let k = 4.0 / 3.0;
        let (m11, m12, m22) = (-k * self.a, k * self.b, -k * self.c);
        let half_tr = 0.5 * (m11 + m22);
        let disc = (0.25 * (m11 - m22).powi(2) + m12 * m12).sqrt();
        if disc == 0.0 {
            return (t_tr * (m11 * c).exp(), t_rot * (m22 * c).exp());
        }
        let (l1, l2) = (half_tr + disc, half_tr - disc);
        // exp(M c) = (e1 (M − l2) − e2 (M − l1)) / (l1 − l2).
        let (e1, e2) = ((l1 * c).exp(), (l2 * c).exp());
        let w = 1.0 / (l1 - l2);
        let p = |mij: f64, d: f64| w * (e1 * (mij - l2 * d) - e2 * (mij - l1 * d));
        (
            p(m11, 1.0) * t_tr + p(m12, 0.0) * t_rot,
            p(m12, 0.0) * t_tr + p(m22, 1.0) * t_rot,
        )
    }
}

/// [`RoughCooling3::rates`] without the formulas: pairs of equal spheres (`m = a = 1`,
/// `I = q`) with velocities and spins from independent Maxwellians at `(t_tr, t_rot)` and
/// a uniform contact direction on the sphere, each weighted by its approach speed
/// `max(0, −(v1 − v2)·n)` (the Boltzmann collision rate), pushed through the engine's
/// [`rough_collide_3d`]. Returns `(dT_tr/dC, dT_rot/dC)`, each `⟨ΔE⟩/3` per collision as
/// a ratio estimate `Σ w ΔE/(3 Σ w)`, with its standard error (delta method).
pub fn monte_carlo_rates(
    r: f64,
    beta: f64,
    q: f64,
    t_tr: f64,
    t_rot: f64,
    samples: usize,
    seed: u64,
) -> (MeanSe, MeanSe) {
    use crate::core::draw::gaussian;
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (sv, sw_) = (t_tr.sqrt(), (t_rot / q).sqrt());
    let (mut sw, mut sw2) = (0.0, 0.0);
    let mut acc = [[0.0f64; 3]; 2]; // Σ y, Σ y², Σ w y with y = w ΔE/3, per rate
    for _ in 0..samples {
        let mut g3 = |s: f64| [0; 3].map(|_| s * gaussian(&mut rng));
        let (v1, w1, v2, w2, n) = (g3(sv), g3(sw_), g3(sv), g3(sw_), g3(1.0));
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = n.map(|x| x / len);
        let gn: f64 = (0..3).map(|k| (v1[k] - v2[k]) * n[k]).sum();
        let w = (-gn).max(0.0);
        sw += w;
        sw2 += w * w;
        if w == 0.0 {
            continue;
        }
        let s = |v, w| RoughSphere {
            v,
            w,
            m: 1.0,
            a: 1.0,
            i: q,
        };
        let o = rough_collide_3d(s(v1, w1), s(v2, w2), n, r, beta);
        let sq = |x: [f64; 3]| 0.5 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        let de_tr = sq(o.v1) + sq(o.v2) - sq(v1) - sq(v2);
        let de_rot = q * (sq(o.w1) + sq(o.w2) - sq(w1) - sq(w2));
        for (k, x) in [de_tr / 3.0, de_rot / 3.0].into_iter().enumerate() {
            acc[k][0] += w * x;
            acc[k][1] += (w * x) * (w * x);
            acc[k][2] += w * (w * x);
        }
    }
    let n = samples as f64;
    (
        weighted_ratio(acc[0], sw, sw2, n),
        weighted_ratio(acc[1], sw, sw2, n),
    )
}

/// Navier–Stokes transport coefficients of monodisperse inelastic hard spheres in the
/// first Sonine approximation (Garzó & Dufty, PRE 59, 5895 (1999), as MFIX's
/// `GT_PDE_GD_99`; PHYSICS-3D.md §6), reduced by `η0 = (5/(16σ²))√(mT/π)`,
/// `κ0 = 15η0/(4m)` and `T κ0/n`, with the Carnahan–Starling `χ`, `c* = 2a2`:
///
/// ```text
/// p* = 1 + 2(1+r)φχ,   ζ* = (5/12) χ (1−r²)(1 + 3a2/16),
/// ν_η* = χ(3−r)(1+r)(1 − a2/32)/4,   η_k* = [1 − (2/5)(1+r)(1−3r)φχ]/(ν_η* − ζ*/2),
/// γ* = (128/(5π)) φ²χ(1+r)(1 − a2/16),   η* = η_k*[1 + (4/5)φχ(1+r)] + (3/5)γ*,
/// ν_κ* = ((1+r)/3) χ [1 + (33/16)(1−r) + c_κ a2],
///   c_κ = (19 − 3r)/512 (standard) or (947 − 579r)/256 (modified Sonine),
/// κ_k* = (2/3)[1 + ½(1+p*)c* + (3/5)φχ(1+r)²(2r − 1 + ((1+r)/2 − 5/(3(1+r)))c*)]
///        /(ν_κ* − 2ζ*),
/// κ* = κ_k*[1 + (6/5)φχ(1+r)] + (256/(25π)) φ²χ(1+r)(1 + 7a2/16),
/// μ_k* = 2[(1 + φ∂lnχ) ζ*κ_k* + (p*/3)(1 + φ∂ln p*) c*
///        − (4/5)φχ(1 + ½φ∂lnχ)(1+r)(r(1−r) + ¼(4/3 + r(1−r))c*)]/(2ν_κ* − 3ζ*),
/// μ* = μ_k*[1 + (6/5)φχ(1+r)],   ∂ = ∂/∂φ.
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavierStokes {
    /// Restitution.
    pub r: f64,
    /// The HCS Sonine coefficient used (`a2_hcs(r, 3)` in the sheet's table).
    pub a2: f64,
    /// The modified Sonine `c_κ` in `ν_κ*` (the standard one otherwise).
    pub modified: bool,
}

impl NavierStokes {
    /// The coefficients at restitution `r` with Sonine coefficient `a2`, standard `c_κ`.
    pub fn new(r: f64, a2: f64) -> Self {
        NavierStokes {
            r,
            a2,
            modified: false,
        }
    }

    /// The same with the modified Sonine `c_κ`.
    pub fn modified(self) -> Self {
        NavierStokes {
            modified: true,
            ..self
        }
    }

    /// `p* = p/(nT) = 1 + 2(1+r)φχ`.
    pub fn p_star(&self, phi: f64) -> f64 {
        1.0 + 2.0 * (1.0 + self.r) * phi * cs_chi(phi)
    }

    /// `ζ* = (5/12) χ (1−r²)(1 + 3a2/16)`: the cooling rate over `n σ² √(πT/m)·16/5`.
    pub fn zeta_star(&self, phi: f64) -> f64 {
        5.0 / 12.0 * cs_chi(phi) * (1.0 - self.r * self.r) * (1.0 + 3.0 * self.a2 / 16.0)
    }

    /// The shear viscosity `η* = η/η0`.
    pub fn eta_star(&self, phi: f64) -> f64 {
        let (r, a2, chi) = (self.r, self.a2, cs_chi(phi));
        let nu = chi * (3.0 - r) * (1.0 + r) * (1.0 - a2 / 32.0) / 4.0;
        let ek = (1.0 - 0.4 * (1.0 + r) * (1.0 - 3.0 * r) * phi * chi)
            / (nu - 0.5 * self.zeta_star(phi));
        let gamma = 128.0 / (5.0 * PI) * phi * phi * chi * (1.0 + r) * (1.0 - a2 / 16.0);
        ek * (1.0 + 0.8 * phi * chi * (1.0 + r)) + 0.6 * gamma
    }

    fn nu_kappa(&self, phi: f64) -> f64 {
        let r = self.r;
        let c_kappa = if self.modified {
            (947.0 - 579.0 * r) / 256.0
        } else {
            (19.0 - 3.0 * r) / 512.0
        };
        (1.0 + r) / 3.0 * cs_chi(phi) * (1.0 + 33.0 / 16.0 * (1.0 - r) + c_kappa * self.a2)
    }

    fn kappa_k(&self, phi: f64) -> f64 {
        let (r, chi, c) = (self.r, cs_chi(phi), 2.0 * self.a2);
        let p = self.p_star(phi);
        let bracket = 1.0
            + 0.5 * (1.0 + p) * c
            + 0.6
                * phi
                * chi
                * (1.0 + r).powi(2)
                * (2.0 * r - 1.0 + ((1.0 + r) / 2.0 - 5.0 / (3.0 * (1.0 + r))) * c);
        2.0 / 3.0 * bracket / (self.nu_kappa(phi) - 2.0 * self.zeta_star(phi))
    }

    /// The thermal conductivity `κ* = κ/κ0`.
    pub fn kappa_star(&self, phi: f64) -> f64 {
        let (r, chi) = (self.r, cs_chi(phi));
        self.kappa_k(phi) * (1.0 + 1.2 * phi * chi * (1.0 + r))
            + 256.0 / (25.0 * PI) * phi * phi * chi * (1.0 + r) * (1.0 + 7.0 * self.a2 / 16.0)
    }

    /// The coefficient `μ* = μ n/(T κ0)` of the density gradient in the heat flux
    /// `q = −κ∇T − μ∇n`.
    pub fn mu_star(&self, phi: f64) -> f64 {
        let (r, chi, c) = (self.r, cs_chi(phi), 2.0 * self.a2);
        let p = self.p_star(phi);
        let dlnchi = cs_dlnchi(phi);
        // ∂p*/∂φ = 2(1+r)(χ + φχ') = 2(1+r)χ(1 + φ ∂lnχ).
        let dlnp = 2.0 * (1.0 + r) * chi * (1.0 + phi * dlnchi) / p;
        let zeta = self.zeta_star(phi);
        let num = (1.0 + phi * dlnchi) * zeta * self.kappa_k(phi)
            + p / 3.0 * (1.0 + phi * dlnp) * c
            - 0.8
                * phi
                * chi
                * (1.0 + 0.5 * phi * dlnchi)
                * (1.0 + r)
                * (r * (1.0 - r) + 0.25 * (4.0 / 3.0 + r * (1.0 - r)) * c);
        let mu_k = 2.0 * num / (2.0 * self.nu_kappa(phi) - 3.0 * zeta);
        mu_k * (1.0 + 1.2 * phi * chi * (1.0 + r))
    }
}

/// The homogeneous Boltzmann equation of rough spheres by direct simulation Monte Carlo
/// (the 3D twin of [`crate::theory::rough::boltzmann_dsmc`]): `n` equal spheres
/// (`m = a = 1`, `I = q`) from equipartition at `T = 1` with zero total momentum; a
/// candidate pair and a contact direction uniform on the sphere are accepted with
/// probability `max(0, −(v_i − v_j)·n)/g_max`, `g_max = 2 max|v|` (a strict bound, so
/// the sampling is exact), and collide by the engine's [`rough_collide_3d`]. Molecular
/// chaos holds by construction, the distribution is free to leave the Maxwellian: the
/// exact Boltzmann answer that [`RoughCooling3`] approximates. Velocities and spins are
/// rescaled to `T_tr = 1` at each checkpoint (the rule is linear, so the evolution in
/// `C` is unchanged); checkpoints every whole collision per sphere up to `c1`.
pub fn boltzmann_dsmc(
    r: f64,
    beta: f64,
    q: f64,
    n: usize,
    c1: f64,
    seed: u64,
) -> Vec<crate::theory::rough::DsmcPoint> {
    use crate::core::draw::gaussian;
    use crate::theory::rough::DsmcPoint;
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut s: Vec<RoughSphere> = (0..n)
        .map(|_| RoughSphere {
            v: [0; 3].map(|_| gaussian(&mut rng)),
            w: [0; 3].map(|_| gaussian(&mut rng) / q.sqrt()),
            m: 1.0,
            a: 1.0,
            i: q,
        })
        .collect();
    for k in 0..3 {
        let mean = s.iter().map(|x| x.v[k]).sum::<f64>() / n as f64;
        s.iter_mut().for_each(|x| x.v[k] -= mean);
    }
    let sq = |x: [f64; 3]| x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    // (T_tr, T_rot) = (m⟨v²⟩/3, I⟨ω²⟩/3).
    let temps = |s: &[RoughSphere]| {
        let tt = s.iter().map(|x| sq(x.v)).sum::<f64>() / (3.0 * n as f64);
        let tr = s.iter().map(|x| q * sq(x.w)).sum::<f64>() / (3.0 * n as f64);
        (tt, tr)
    };
    let rescale = |s: &mut [RoughSphere], t: f64| {
        let f = 1.0 / t.sqrt();
        for x in s.iter_mut() {
            x.v = x.v.map(|c| c * f);
            x.w = x.w.map(|c| c * f);
        }
    };
    let gmax_of = |s: &[RoughSphere]| 2.0 * s.iter().map(|x| sq(x.v)).fold(0.0, f64::max).sqrt();
    let (t0, w0) = temps(&s);
    let mut out = vec![DsmcPoint {
        c: 0.0,
        t_tr: 1.0,
        ratio: w0 / t0,
    }];
    let mut scale = t0;
    rescale(&mut s, t0);
    let mut gmax = gmax_of(&s);
    let per_point = n as u64 / 2;
    let mut k = 1.0;
    while k <= c1 + 1e-9 {
        let mut done = 0;
        while done < per_point {
            let i = rng.random_range(0..n);
            let j = rng.random_range(0..n);
            if i == j {
                continue;
            }
            let e = [0; 3].map(|_| gaussian(&mut rng));
            let len = sq(e).sqrt();
            let nv = e.map(|c| c / len);
            let g: f64 = (0..3).map(|c| (s[i].v[c] - s[j].v[c]) * nv[c]).sum();
            if g >= 0.0 || rng.random::<f64>() * gmax > -g {
                continue;
            }
            let o = rough_collide_3d(s[i], s[j], nv, r, beta);
            (s[i].v, s[j].v, s[i].w, s[j].w) = (o.v1, o.v2, o.w1, o.w2);
            gmax = gmax
                .max(2.0 * sq(s[i].v).sqrt())
                .max(2.0 * sq(s[j].v).sqrt());
            done += 1;
        }
        let (tt, tr) = temps(&s);
        scale *= tt;
        out.push(DsmcPoint {
            c: k,
            t_tr: scale / t0,
            ratio: tr / tt,
        });
        rescale(&mut s, tt);
        gmax = gmax_of(&s);
        k += 1.0;
    }
    out
}

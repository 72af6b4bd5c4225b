//! The theory module reproduces the reference numbers of PHYSICS.md and, for hard spheres,
//! of PHYSICS-3D.md (to the digits given).

use granular_edmd::theory::*;

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn equations_of_state() {
    assert!(near(henderson_z(0.2), 1.570312, 1e-6));
    // PHYSICS.md column "0.20322" is the paper box exactly: ν = 1656π/160².
    let nu = 1656.0 * std::f64::consts::PI / 25600.0;
    assert!(near(henderson_z(nu), 1.583293, 1e-6));
    assert!(near(henderson_g(0.2), 1.425781, 1e-6));
    assert!(near(virial_z(0.2), 1.570365, 1e-6));
    assert!(near(
        1.0 + 2.0 * 0.2 * henderson_g(0.2),
        henderson_z(0.2),
        1e-12
    ));
}

#[test]
fn mixture_contact_values_pressure_and_rates() {
    let sp = paper_mixture(1.0);
    let nu = area_fraction(&sp);
    assert!(near(nu, 0.20322, 1e-5));
    assert!(near(chi(&sp, 0, 0), 1.40902, 1e-5));
    assert!(near(chi(&sp, 0, 1), 1.46034, 1e-5));
    assert!(near(chi(&sp, 1, 1), 1.56298, 1e-5));
    let n: f64 = sp.iter().map(|s| s.n).sum();
    assert!(near(pressure(&sp, 1.0) / n, 1.561710, 1e-6));
    assert!(near(enskog_omega(&sp, 0, 0), 0.458901, 1e-6));
    assert!(near(enskog_omega(&sp, 0, 1), 0.054599, 1e-6));
    assert!(near(enskog_omega(&sp, 1, 0), 0.535068, 1e-6));
    assert!(near(enskog_omega(&sp, 1, 1), 0.036730, 1e-6));
    // Box totals per τ0: S-S 269.83, S-L 64.21, L-L 2.204.
    assert!(near(1176.0 * enskog_omega(&sp, 0, 0) / 2.0, 269.83, 0.01));
    assert!(near(1176.0 * enskog_omega(&sp, 0, 1), 64.21, 0.01));
    // Monodisperse ω_E at ν = 0.2, σ = 2: 0.64353/τ0.
    assert!(near(enskog_omega_mono(0.2, 2.0, 1.0, 1.0), 0.64353, 1e-5));
    // The exact identity with the Enskog rate reproduces Henderson's Z (both use g_H).
    let z = z_from_collision_rate(2.0, enskog_omega_mono(0.2, 2.0, 1.0, 1.0), 1.0, 1.0);
    assert!(near(z, henderson_z(0.2), 1e-12));
}

#[test]
fn cooling_theory() {
    for (r, a2) in [
        (0.99, -0.004721),
        (0.95, -0.018611),
        (0.90, -0.026862),
        (0.80, -0.021939),
        (0.60, 0.038687),
    ] {
        assert!(near(a2_van_noije_ernst(r), a2, 1e-6), "a2({r})");
    }
    // Collisions per particle per e-fold of T (monodisperse, Maxwellian): 100.62 at r = 0.99.
    assert!(near(-1.0 / haff_slope(0.99, 0.0), 100.50, 0.01));
    // With the van Noije–Ernst a2 (PHYSICS.md table): 100.62, 20.61, 10.60, 3.095.
    for (r, c) in [(0.99, 100.62), (0.95, 20.61), (0.90, 10.60), (0.60, 3.095)] {
        assert!(
            near(-1.0 / haff_slope(r, a2_van_noije_ernst(r)), c, 0.006),
            "{r}"
        );
    }
    // Garzó–Dufty γ = T_L/T_S at ν = 0.2032 with JM χ.
    let sp = paper_mixture(1.0);
    for (r, g) in [
        (0.99, 1.01751),
        (0.95, 1.09471),
        (0.90, 1.21019),
        (0.80, 1.52817),
        (0.60, 2.73253),
    ] {
        assert!(
            near(gd_temperature_ratio(&sp, r), g, 2e-5),
            "gamma({r}) = {}",
            gd_temperature_ratio(&sp, r)
        );
    }
    // Shear-mode critical length at ν = 0.2 (Enskog): 188.7, 85.3, 61.1, 33.3 a.
    for (r, l) in [(0.99, 188.7), (0.95, 85.3), (0.90, 61.1), (0.60, 33.3)] {
        assert!(
            near(shear_critical_length(0.2, 2.0, r), l, 0.1),
            "L_c({r}) = {}",
            shear_critical_length(0.2, 2.0, r)
        );
    }
    assert!(near(tc_elastic_fraction(1.0, 1e-4), 2e-4, 1e-7));
    assert!(near(ideal_gas_bath_energy(1.0, 9.0), 1.5, 1e-12));
    assert!(near(nve_kurtosis_offset(2.0 * 1296.0), -0.00231, 1e-5));
}

#[test]
fn zero_momentum_correction() {
    // Equal temperatures: T (1 − m_i/M) exactly.
    let sp = [
        Sp {
            a: 1.0,
            m: 1.0,
            n: 74.0,
            t: 1.0,
        },
        Sp {
            a: 2.0,
            m: 8.0,
            n: 8.0,
            t: 1.0,
        },
    ];
    let t = zero_momentum_temperatures(&sp);
    let m = 74.0 + 64.0;
    assert!(near(t[0], 1.0 - 1.0 / m, 1e-12) && near(t[1], 1.0 - 8.0 / m, 1e-12));
    // Total kinetic energy loses exactly one 2D degree of freedom's worth: T.
    let e: f64 = 74.0 * t[0] + 8.0 * t[1];
    assert!(near(e, 82.0 - 1.0, 1e-12));
}

/// The dilute energy input of a vibrating wall: `2 m U²` per contact to leading order,
/// a function of `U/√(T/m)` times `m U²`, and the closed forms (erfc) against a Monte
/// Carlo of the same single-contact model (phase uniform in time, half-Maxwellian
/// stream, contact rate `w + u`): 4·10⁶ samples, agreement within 5 SE (false-alarm
/// rate 6e-7; seed fixed).
#[test]
fn vibrating_wall_gain_limits_and_monte_carlo() {
    let g = vibrating_wall_gain(1e-3, 1.0, 1.0);
    assert!((g / 2e-6 - 1.0).abs() < 1e-3, "{g}");
    let a = vibrating_wall_gain(0.2, 1.0, 1.0);
    let b = vibrating_wall_gain(0.2 * 2f64.sqrt(), 2.0, 1.0);
    assert!((b / a - 2.0).abs() < 1e-9, "{a} {b}");
    let c = vibrating_wall_gain(0.2 * 0.5, 1.0, 4.0);
    assert!((c / a - 1.0).abs() < 1e-9, "{a} {c}");
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let u_peak = 0.5;
    let (mut num, mut num2, mut den) = (0.0, 0.0, 0.0);
    for _ in 0..4_000_000 {
        let u = u_peak * (2.0 * std::f64::consts::PI * rng.random::<f64>()).cos();
        let (u1, u2): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random());
        let w = ((-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()).abs();
        let rate = (w + u).max(0.0);
        let de = 2.0 * u * (u + w);
        num += rate * de;
        num2 += (rate * de).powi(2);
        den += rate;
    }
    let n = 4e6;
    let mc = num / den;
    // Ratio estimator: SE from the numerator's spread (the denominator's is smaller).
    let se = ((num2 / n - (num / n).powi(2)) / n).sqrt() / (den / n);
    let exact = vibrating_wall_gain(u_peak, 1.0, 1.0);
    assert!(
        (mc - exact).abs() < 5.0 * se,
        "Monte Carlo {mc} ± {se}, closed form {exact}"
    );
}

/// Hard spheres (PHYSICS-3D.md): every function of `theory::spheres` against the sheet's
/// tables, to the digits given.
mod spheres {
    use super::near;
    use granular_edmd::theory::spheres::*;
    use granular_edmd::theory::{Sp, a2_van_noije_ernst};
    use std::f64::consts::PI;

    fn rel(a: f64, b: f64, tol: f64) -> bool {
        (a / b - 1.0).abs() <= tol
    }

    /// The paper's mixture in 3D at volume fraction `phi`: a_L = 2a, m_L = 8m,
    /// N_L/N_S = 120/1176, one temperature.
    fn mixture(phi: f64, t: f64) -> [Sp; 2] {
        let per_small = 4.0 / 3.0 * PI * (1.0 + 120.0 / 1176.0 * 8.0);
        let ns = phi / per_small;
        [
            Sp {
                a: 1.0,
                m: 1.0,
                n: ns,
                t,
            },
            Sp {
                a: 2.0,
                m: 8.0,
                n: ns * 120.0 / 1176.0,
                t,
            },
        ]
    }

    #[test]
    fn carnahan_starling_rates_and_the_collision_identity() {
        // φ, Z_CS, χ_CS, ω_E σ (CS), ω_MD σ, 1 + σ ω_MD √π/6 (PHYSICS-3D.md §2).
        let rows = [
            (0.2, 2.40625, 1.75781, 4.7603, 4.7701, 2.4091),
            (0.3, 3.97376, 2.47813, 10.067, 10.101, 3.9839),
            (0.4, 6.92593, 3.70370, 20.060, 20.127, 6.9456),
            (0.45, 9.38467, 4.65815, 28.383, 28.442, 9.4020),
        ];
        for (phi, z, chi, we, wmd, zid) in rows {
            assert!(near(cs_z(phi), z, 5e-6), "Z at {phi}");
            assert!(near(cs_chi(phi), chi, 5e-6), "χ at {phi}");
            assert!(near(cs_z(phi), 1.0 + 4.0 * phi * cs_chi(phi), 1e-12));
            let sigma = 2.0;
            assert!(rel(
                enskog_omega_mono(phi, sigma, 1.0, 1.0) * sigma,
                we,
                1e-4
            ));
            // ω_MD σ is given to five digits (±0.0005 at 20.127), which moves the
            // identity's value by up to 1.5e-4.
            assert!(near(
                z_from_collision_rate(sigma, wmd / sigma, 1.0, 1.0),
                zid,
                2e-4
            ));
            // ∂lnχ/∂φ against a central difference.
            let h = 1e-6;
            let fd = ((cs_chi(phi + h)).ln() - (cs_chi(phi - h)).ln()) / (2.0 * h);
            assert!(near(cs_dlnchi(phi), fd, 1e-7));
            // One size: BMCSL is Carnahan–Starling, and the pressure its Z.
            let n = density(phi, sigma);
            let one = [Sp {
                a: 1.0,
                m: 1.0,
                n,
                t: 1.0,
            }];
            assert!(near(volume_fraction(&one), phi, 1e-12));
            assert!(near(bmcsl_chi(&one, 0, 0), cs_chi(phi), 1e-12));
            assert!(near(pressure(&one, 1.0) / n, cs_z(phi), 1e-12));
        }
    }

    #[test]
    fn the_paper_mixture_in_3d_bmcsl_contact_values_pressure_and_rates() {
        let sp = mixture(0.2, 1.0);
        assert!(near(volume_fraction(&sp), 0.2, 1e-12));
        for ((i, j), chi) in [((0, 0), 1.63689), ((0, 1), 1.77629), ((1, 1), 2.07074)] {
            assert!(near(bmcsl_chi(&sp, i, j), chi, 5e-6), "χ_{i}{j}");
        }
        let n = sp[0].n + sp[1].n;
        assert!(near(pressure(&sp, 1.0) / n, 2.21213, 5e-6));
        // ω_SS, ω_SL, ω_LS, ω_LL.
        for ((i, j), w) in [
            ((0, 0), 1.22029),
            ((0, 1), 0.22802),
            ((1, 0), 2.23460),
            ((1, 1), 0.22277),
        ] {
            assert!(near(enskog_omega(&sp, i, j), w, 5e-5), "ω_{i}{j}");
        }
    }

    #[test]
    fn cooling_state_a2_haff_and_garzo_dufty() {
        for r in [0.6, 0.8, 0.9, 0.95, 0.99] {
            assert!(near(a2_hcs(r, 2.0), a2_van_noije_ernst(r), 1e-15));
        }
        // r, a2 (3D), t0 and C per e-fold at φ = 0.2, γ dilute and at φ = 0.2 (§3).
        let rows = [
            (0.99, -0.002383, 126.73, 150.8, 1.01085, 1.00943),
            (0.95, -0.009728, 25.90, 30.84, 1.05726, 1.04946),
            (0.9, -0.014560, 13.30, 15.85, 1.12288, 1.10531),
            (0.8, -0.012577, 7.019, 8.36, 1.28589, 1.24068),
            (0.6, 0.023855, 3.921, 4.66, 1.80386, 1.64819),
        ];
        for (r, a2, t0, c, g_dilute, g) in rows {
            let a = a2_hcs(r, 3.0);
            assert!(near(a, a2, 5e-7), "a2 at {r}");
            let zeta = haff_zeta(r, enskog_omega_mono(0.2, 2.0, 1.0, 1.0), a);
            assert!(rel(2.0 / zeta, t0, 5e-4), "t0 at {r}: {}", 2.0 / zeta);
            assert!(rel(-1.0 / haff_slope(r, a), c, 7e-4), "C at {r}");
            let sp = mixture(0.2, 1.0);
            assert!(
                near(gd_temperature_ratio(&sp, r, true), g_dilute, 5e-6),
                "{r}"
            );
            assert!(near(gd_temperature_ratio(&sp, r, false), g, 5e-6), "{r}");
        }
    }

    #[test]
    fn the_shear_instability_length() {
        // L_c/a at φ = 0.1, 0.2, 0.3 and r = 0.99, 0.95, 0.9, 0.8 (§3, to the unit given).
        let table = [
            (0.1, [176.0, 80.0, 57.0, 41.0]),
            (0.2, [98.0, 44.0, 31.0, 22.0]),
            (0.3, [77.0, 34.0, 24.0, 17.0]),
        ];
        for (phi, row) in table {
            for (r, l) in [0.99, 0.95, 0.9, 0.8].into_iter().zip(row) {
                let lc = shear_critical_length(phi, 2.0, r);
                assert!(near(lc, l, 0.5), "L_c at φ = {phi}, r = {r}: {lc}");
            }
        }
    }

    #[test]
    fn navier_stokes_coefficients() {
        // r = 0.9, dilute and φ = 0.2 (§6): p*, ζ*, η*, κ* and μ* (standard / modified).
        let ns = NavierStokes::new(0.9, a2_hcs(0.9, 3.0));
        let rows = [
            (
                0.0,
                1.0,
                0.078951,
                1.04332,
                [1.06849, 1.09571],
                [0.11570, 0.12187],
            ),
            (
                0.2,
                2.33594,
                0.13878,
                1.97813,
                [2.19112, 2.23591],
                [0.19366, 0.20748],
            ),
        ];
        for (phi, p, zeta, eta, kappa, mu) in rows {
            assert!(near(ns.p_star(phi), p, 5e-6));
            assert!(near(ns.zeta_star(phi), zeta, 5e-6));
            assert!(near(ns.eta_star(phi), eta, 5e-6));
            for (k, n) in [ns, ns.modified()].into_iter().enumerate() {
                assert!(near(n.kappa_star(phi), kappa[k], 5e-6), "κ* {phi} {k}");
                assert!(near(n.mu_star(phi), mu[k], 5e-6), "μ* {phi} {k}");
            }
        }
        // The dilute limits and the elastic closed forms of the sheet.
        let d = NavierStokes::new(0.8, a2_hcs(0.8, 3.0));
        let (z, a2) = (d.zeta_star(0.0), d.a2);
        let nu_k = (1.8 / 3.0) * (1.0 + 33.0 / 16.0 * 0.2 + (19.0 - 2.4) / 512.0 * a2);
        assert!(near(
            d.kappa_star(0.0),
            2.0 / 3.0 * (1.0 + 2.0 * a2) / (nu_k - 2.0 * z),
            1e-12
        ));
        let mu = 2.0 * (z * d.kappa_star(0.0) + 2.0 * a2 / 3.0) / (2.0 * nu_k - 3.0 * z);
        assert!(near(d.mu_star(0.0), mu, 1e-12));
        let e = NavierStokes::new(1.0, 0.0);
        for phi in [0.1, 0.3] {
            let chi = cs_chi(phi);
            let eta = (1.0 + 1.6 * phi * chi).powi(2) / chi + 768.0 / (25.0 * PI) * phi * phi * chi;
            let kappa =
                (1.0 + 2.4 * phi * chi).powi(2) / chi + 512.0 / (25.0 * PI) * phi * phi * chi;
            assert!(near(e.eta_star(phi), eta, 1e-12));
            assert!(near(e.kappa_star(phi), kappa, 1e-12));
            assert!(near(e.zeta_star(phi), 0.0, 0.0));
        }
    }

    #[test]
    fn rough_sphere_mean_field_against_the_table_and_a_monte_carlo_of_the_rule() {
        // (r, β, q), R, ζ_tr/(G √T_tr) (§5).
        for ((r, beta, q), ratio, decay) in [
            ((0.9, 0.0, 0.4), 0.57379, 0.14067),
            ((0.9, 0.5, 0.4), 0.86708, 0.11633),
            ((0.95, -0.5, 0.4), 0.21710, 0.08793),
        ] {
            let c = RoughCooling3::new(r, beta, q);
            assert!(near(c.ratio(), ratio, 5e-6));
            assert!(near(c.decay(), decay, 5e-6));
            // At R both temperatures fall at the same rate.
            let (dtr, drot) = c.rates(1.0, ratio);
            assert!(near(drot / ratio, dtr, 1e-4));
        }
        // The exact solution: its derivative is the rates, it tends to R, and for
        // r = β = 1 the difference T_tr − T_rot e-folds in (3/8)(1 + q)²/q collisions.
        for (r, beta) in [(0.9, 0.0), (0.95, -0.5), (0.7, 0.8)] {
            let c = RoughCooling3::new(r, beta, 0.4);
            let (a, b) = c.evolve(1.0, 0.2, 0.7);
            let h = 1e-5;
            let (a1, b1) = c.evolve(1.0, 0.2, 0.7 + h);
            let (a0, b0) = c.evolve(1.0, 0.2, 0.7 - h);
            let (da, db) = c.rates(a, b);
            assert!(near((a1 - a0) / (2.0 * h), da, 1e-7));
            assert!(near((b1 - b0) / (2.0 * h), db, 1e-7));
            let (a, b) = c.evolve(1.0, 0.2, 400.0);
            assert!(near(b / a, c.ratio(), 1e-9));
            assert_eq!(c.evolve(1.0, 0.2, 0.0), (1.0, 0.2));
        }
        let elastic = RoughCooling3::new(1.0, 1.0, 0.4);
        assert!(near(elastic.ratio(), 1.0, 1e-12));
        let tau = 3.0 / 8.0 * 1.4f64.powi(2) / 0.4;
        let (a, b) = elastic.evolve(1.0, 0.0, tau);
        assert!(near(a - b, (-1.0f64).exp(), 1e-12), "{a} {b}");
        assert!(near(a + b, 1.0, 1e-12));
        assert_eq!(RoughCooling3::new(0.9, -1.0, 0.4).ratio(), 0.0);
        // The engine's rough-sphere rule averaged over Maxwellians at (T_tr, T_rot) =
        // (1, 0.3) gives the mean field's rates within 4.5 SE each (false alarm 7e-6
        // per rate, fixed seed); the 2D mean field's factor 2 on the rotational rate
        // misses by far.
        let c = RoughCooling3::new(0.9, 0.0, 0.4);
        let (tr, rot) = monte_carlo_rates(0.9, 0.0, 0.4, 1.0, 0.3, 200_000, 17);
        let (dtr, drot) = c.rates(1.0, 0.3);
        assert!((tr.mean - dtr).abs() < 4.5 * tr.se, "{tr:?} against {dtr}");
        assert!(
            (rot.mean - drot).abs() < 4.5 * rot.se,
            "{rot:?} against {drot}"
        );
        assert!((rot.mean - 2.0 * drot).abs() > 20.0 * rot.se);
    }

    /// The 3D Boltzmann DSMC: energy exactly conserved by the elastic perfectly rough
    /// rule (`T_tr (1 + R)` to round-off, with `R` at equipartition within 4.5 SE of its
    /// finite-n scatter, `√(4/(3n))`), spins untouched by the smooth rule (`T_rot`
    /// constant to round-off), and the smooth gas cooling per collision at Haff's rate
    /// with the 3D a2 (its Sonine error is below 0.1 % of the slope): the mean of 37
    /// per-collision slopes within 4.5 of their SE plus 0.1 % (false alarm about 2e-4,
    /// Student t with 36 degrees of freedom; fixed seeds). The 2D rate `(1 − r²)/2`
    /// misses by far.
    #[test]
    fn the_3d_boltzmann_dsmc_conserves_cools_and_keeps_equipartition() {
        let n = 4000;
        let el = boltzmann_dsmc(1.0, 1.0, 0.4, n, 10.0, 5);
        let e0 = el[0].t_tr * (1.0 + el[0].ratio);
        let bound = 4.5 * (4.0 / (3.0 * n as f64)).sqrt();
        for p in &el {
            assert!(near(p.t_tr * (1.0 + p.ratio), e0, 1e-12 * e0), "{p:?}");
            assert!((p.ratio - 1.0).abs() < bound, "{p:?}");
        }
        let r = 0.9;
        let sm = boltzmann_dsmc(r, -1.0, 0.4, n, 40.0, 6);
        for p in &sm {
            assert!(near(p.t_tr * p.ratio, sm[0].ratio, 1e-12), "{p:?}");
        }
        let slopes: Vec<f64> = sm[3..]
            .windows(2)
            .map(|w| (w[1].t_tr / w[0].t_tr).ln())
            .collect();
        let k = slopes.len() as f64;
        let mean = slopes.iter().sum::<f64>() / k;
        let se = (slopes.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt();
        let haff = haff_slope(r, a2_hcs(r, 3.0));
        assert!(
            (mean - haff).abs() < 4.5 * se + 1e-3 * haff.abs(),
            "{mean} ± {se} against {haff}"
        );
        let two_d = -(1.0 - r * r) / 2.0;
        assert!((mean - two_d).abs() > 20.0 * se);
    }

    #[test]
    fn baths_walls_and_gravity() {
        // The sheet's Monte Carlo of the ideal gas between bath planes and of the
        // Knudsen gas (T1 = 1, T2 = 1, 4, 9), within their last digits' scatter.
        for (t2, bath, knudsen) in [
            (1.0, 0.9998, 1.4978),
            (4.0, 2.0004, 3.0009),
            (9.0, 3.0021, 4.5036),
        ] {
            assert!(rel(ideal_gas_bath_energy(1.0, t2), bath, 2e-3));
            assert!(rel(knudsen_energy(1.0, t2), knudsen, 2e-3));
        }
        // Hydrostatic balance: dP/dz = −m g n with P = n T Z_CS(φ).
        let (sigma, m, g, t) = (2.0, 1.5, 0.03, 0.8);
        for phi in [1e-6, 0.1, 0.3] {
            let n = density(phi, sigma);
            let h = 1e-7 * n;
            let p = |n: f64| n * t * cs_z(PI / 6.0 * n * sigma.powi(3));
            let dpdn = (p(n + h) - p(n - h)) / (2.0 * h);
            assert!(rel(
                hydrostatic_slope(n, sigma, m, g, t),
                -m * g * n / dpdn,
                1e-7
            ));
        }
        // The integrated profile: barometric when dilute, and P(z) + ∫ m g n dz
        // constant when dense (the pressure at the bottom carries the column).
        let k = m * g / t;
        let dilute = hydrostatic_profile3(1e-12, [0.0, 50.0], 500, sigma, k);
        assert!(rel(dilute[500], 1e-12 * (-k * 50.0).exp(), 1e-9));
        let n0 = density(0.35, sigma);
        let dense = hydrostatic_profile3(n0, [0.0, 50.0], 2000, sigma, k);
        let p = |n: f64| n * t * cs_z(PI / 6.0 * n * sigma.powi(3));
        let column: f64 = dense.windows(2).map(|w| 0.5 * (w[0] + w[1]) * 0.025).sum();
        assert!(rel(p(n0) - p(dense[2000]), m * g * column, 1e-6));
    }
}

/// The steady kinetic theory of spheres between bath planes (`edmd theory` on a sphere
/// scene): the solution holds the scene's spheres, the planes' modelled powers balance
/// the gas's energy loss over the box (`(3/2) n T ζ` per unit volume), the profile of two planes of one temperature half a
/// box apart is symmetric about each, and the denser, colder middle is where the heat
/// flux vanishes; a mixture is refused with a sentence.
#[test]
fn the_steady_theory_of_spheres_between_planes() {
    use granular_edmd::io::scene::Scene;
    use granular_edmd::theory::hydro::Gas;
    use granular_edmd::theory::steady::{profile_rows, scene_theory3};
    let s = Scene::from_file(std::path::Path::new("scenes/mono3d-r0.95.toml")).unwrap();
    let th = scene_theory3(&s, None).unwrap();
    let sol = th.host.solve(400).unwrap();
    let m = sol.n.len();
    let h = 160.0 / m as f64;
    let area = 30.0 * 30.0;
    assert!((area * h * sol.n.iter().sum::<f64>() / 5000.0 - 1.0).abs() < 1e-10);
    let cooling: f64 = (0..m)
        .map(|i| 1.5 * sol.n[i] * sol.t[i] * th.host.gas.cooling_rate(sol.n[i], sol.t[i]) * h)
        .sum();
    let input: f64 = sol.powers.iter().sum();
    assert!((cooling / input - 1.0).abs() < 1e-8, "{cooling} {input}");
    // Nodes from the plane at z = 30: the other plane at node m/2; mirror images.
    for k in 1..m / 4 {
        assert!((sol.t[k] / sol.t[m / 2 - k] - 1.0).abs() < 1e-8);
        assert!((sol.t[k] / sol.t[m - k] - 1.0).abs() < 1e-8);
    }
    let (coldest, _) =
        sol.t.iter().enumerate().fold(
            (0, f64::INFINITY),
            |b, (i, &t)| if t < b.1 { (i, t) } else { b },
        );
    assert!(coldest == m / 4 || coldest == 3 * m / 4, "{coldest}");
    assert!(sol.q[m / 4].abs() < 1e-9 * sol.q[m / 8].abs());
    let rows = profile_rows(&s, &th, &sol, None);
    let total: f64 = rows.iter().map(|r| r.mean_count).sum();
    assert!((total / 5000.0 - 1.0).abs() < 2e-3, "{total}");
    let mixture = Scene::from_file(std::path::Path::new("scenes/paper3d-r0.95.toml")).unwrap();
    let why = scene_theory3(&mixture, None).unwrap_err();
    assert!(why.contains("one species"), "{why}");
}

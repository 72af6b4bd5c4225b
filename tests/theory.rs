//! The theory module reproduces the reference numbers of PHYSICS.md (to the digits given).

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

//! Kinematics against closed forms (PHYSICS.md §1.1–§1.3) and property tests of the
//! collision invariants. These are exact identities: tolerances are round-off bounds.

use granular_edmd::core::kinematics::*;
use granular_edmd::core::system::{Particle, System};
use granular_edmd::effects::{Elastic, NoBaths};
use proptest::prelude::*;

/// Round-off bound for identities of a few operations on O(1) numbers.
const EXACT: f64 = 1e-12;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= EXACT * scale.max(1.0)
}

#[test]
fn collision_times_head_on_oblique_grazing_missing_receding() {
    let sigma = 2.0;
    // Head-on: gap 8 closed at speed 2.
    assert_eq!(contact_time([10.0, 0.0], [-2.0, 0.0], sigma), Some(4.0));
    // Oblique, impact parameter h: t = (d − √(σ² − h²))/v.
    for h in [0.0, 0.5, 1.0, 1.5, 1.99] {
        let d = 20.0;
        let t = contact_time([d, h], [-1.0, 0.0], sigma).unwrap();
        let exact = d - (sigma * sigma - h * h).sqrt();
        assert!(close(t, exact, exact), "h = {h}: {t} vs {exact}");
    }
    // Grazing: h = σ exactly touches at t = d/v.
    let t = contact_time([20.0, 2.0], [-1.0, 0.0], sigma).unwrap();
    assert!(close(t, 20.0, 20.0));
    // Missing: h > σ.
    assert_eq!(contact_time([20.0, 2.0 + 1e-9], [-1.0, 0.0], sigma), None);
    // Receding and sliding.
    assert_eq!(contact_time([20.0, 0.0], [1.0, 0.0], sigma), None);
    assert_eq!(contact_time([20.0, 0.0], [0.0, 1.0], sigma), None);
    // Overlapping: approaching collides now, separating never.
    assert_eq!(contact_time([1.9, 0.0], [-1.0, 0.0], sigma), Some(0.0));
    assert_eq!(contact_time([1.9, 0.0], [1.0, 0.0], sigma), None);
}

#[test]
fn stable_root_is_exact_where_the_textbook_root_fails() {
    // PHYSICS.md §1.2 table: c a / b² = 1e-4 … 1e-16, coefficients taken as exact floats.
    // Exact root from the series t = c/(−2b) · (1 + ε/4 + ε²/8 + …), ε = ca/b².
    for eps in [1e-4f64, 1e-8, 1e-12, 1e-16] {
        let (b, a) = (-1.0, 1.0);
        let c: f64 = eps;
        let exact = c / 2.0 * (1.0 + eps / 4.0 + eps * eps / 8.0 + 5.0 * eps.powi(3) / 64.0);
        let stable = contact_time_from_coefficients(b, a, c).unwrap();
        let text = contact_time_textbook(b, a, c).unwrap();
        assert!(((stable - exact) / exact).abs() < 4e-16, "stable at {eps}");
        if eps <= 1e-12 {
            assert!(
                ((text - exact) / exact).abs() > 1e-5,
                "textbook root should fail at {eps}"
            );
        }
    }
}

fn two(x1: [f64; 2], v1: [f64; 2], x2: [f64; 2], v2: [f64; 2], l: f64) -> System<Elastic, NoBaths> {
    let p = |x, v| Particle {
        x,
        v,
        t: 0.0,
        radius: 1.0,
        count: 0,
        species: 0,
        mass: 1.0,
    };
    System::new(
        vec![p(x1, v1), p(x2, v2)],
        [l, l],
        vec![1.0],
        Elastic,
        NoBaths,
    )
}

#[test]
fn collision_across_the_periodic_boundary_and_translated_pairs() {
    // Disks at x = 2 and x = 157 in a box of 160: 5 apart through the boundary,
    // closing at speed 2: contact (distance 2) at t = 1.5.
    let s = two([2.0, 50.0], [-1.0, 0.0], [157.0, 50.0], [1.0, 0.0], 160.0);
    let t = s.pair_time(0, 1, 0.0, f64::INFINITY);
    assert!(close(t, 1.5, 1.5), "{t}");
    // The same pair away from the boundary, translated by a box length minus 100.
    let u = two([102.0, 50.0], [-1.0, 0.0], [97.0, 50.0], [1.0, 0.0], 160.0);
    let tu = u.pair_time(0, 1, 0.0, f64::INFINITY);
    assert!(close(t, tu, 1.5));
    // Relabelling leaves the time unchanged, bit for bit.
    assert_eq!(
        s.pair_time(0, 1, 0.0, f64::INFINITY).to_bits(),
        s.pair_time(1, 0, 0.0, f64::INFINITY).to_bits()
    );
    // Oblique through a corner.
    let c = two([1.0, 1.0], [-1.0, -1.0], [159.0, 159.0], [0.0, 0.0], 160.0);
    let tc = c.pair_time(0, 1, 0.0, f64::INFINITY);
    let exact = (8f64.sqrt() - 2.0) / 2f64.sqrt();
    assert!(close(tc, exact, 1.0), "{tc} vs {exact}");
}

#[test]
fn analytic_two_body_outcomes() {
    // Equal masses, r = 1, head-on: velocities exchanged.
    let o = collide([1.0, 0.0], [-1.0, 0.0], 1.0, 1.0, [-1.0, 0.0], 1.0);
    assert_eq!(o.v1, [-1.0, 0.0]);
    assert_eq!(o.v2, [1.0, 0.0]);
    assert_eq!(o.energy_loss, 0.0);
    // r = 0 head-on, equal masses: both stop (common velocity 0).
    let o = collide([1.0, 0.0], [-1.0, 0.0], 1.0, 1.0, [-1.0, 0.0], 0.0);
    assert!(o.v1[0].abs() < EXACT && o.v2[0].abs() < EXACT);
    assert!(close(o.energy_loss, 1.0, 1.0));
    // A receding pair is left alone.
    let o = collide([-1.0, 0.0], [1.0, 0.0], 1.0, 1.0, [-1.0, 0.0], 0.5);
    assert_eq!(o.v1, [-1.0, 0.0]);
}

fn check_invariants(m1: f64, m2: f64, v1: [f64; 2], v2: [f64; 2], n: [f64; 2], r: f64) {
    let o = collide(v1, v2, m1, m2, n, r);
    let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
    let n = [n[0] / len, n[1] / len];
    let t = [-n[1], n[0]];
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let rel = [v1[0] - v2[0], v1[1] - v2[1]];
    let rel2 = [o.v1[0] - o.v2[0], o.v1[1] - o.v2[1]];
    let vs = (dot(v1, v1) + dot(v2, v2)).sqrt();
    let mscale = m1.max(m2) * vs;
    for k in 0..2 {
        let p0 = m1 * v1[k] + m2 * v2[k];
        let p1 = m1 * o.v1[k] + m2 * o.v2[k];
        assert!(close(p0, p1, mscale), "momentum {p0} vs {p1}");
    }
    let vn = dot(rel, n);
    if vn < 0.0 {
        assert!(close(dot(rel2, n), -r * vn, vs), "normal");
        assert!(close(dot(rel2, t), dot(rel, t), vs), "tangential");
        let e0 = kinetic_energy(m1, v1) + kinetic_energy(m2, v2);
        let e1 = kinetic_energy(m1, o.v1) + kinetic_energy(m2, o.v2);
        let mu = m1 * m2 / (m1 + m2);
        let de = 0.5 * (1.0 - r * r) * mu * vn * vn;
        assert!(close(e0 - e1, de, e0), "energy {} vs {de}", e0 - e1);
        assert!(close(o.energy_loss, de, e0));
    } else {
        assert_eq!((o.v1, o.v2), (v1, v2));
    }
}

#[test]
fn invariants_on_the_named_grid() {
    // PHYSICS.md issue list: masses 1:1, 1:8, 1:1000; r ∈ {0, 0.5, 0.9, 0.99, 1}.
    for (m1, m2) in [(1.0, 1.0), (1.0, 8.0), (1.0, 1000.0)] {
        for r in [0.0, 0.5, 0.9, 0.99, 1.0] {
            check_invariants(m1, m2, [1.0, 0.3], [-0.5, 0.2], [-1.0, 0.1], r);
            check_invariants(m1, m2, [1.0, 0.0], [-1.0, 0.0], [-1.0, 0.0], r);
            check_invariants(m1, m2, [0.0, 1.0], [0.0, 0.0], [-1.0, 0.0], r); // grazing: vn = 0
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]
    #[test]
    fn collision_invariants(
        m1 in 0.001f64..1000.0, m2 in 0.001f64..1000.0,
        v1x in -10.0f64..10.0, v1y in -10.0f64..10.0,
        v2x in -10.0f64..10.0, v2y in -10.0f64..10.0,
        phi in 0.0f64..std::f64::consts::TAU, r in 0.0f64..=1.0,
    ) {
        check_invariants(m1, m2, [v1x, v1y], [v2x, v2y], [phi.cos(), phi.sin()], r);
    }

    #[test]
    fn predicted_contact_is_at_contact_distance(
        x in -20.0f64..20.0, y in -20.0f64..20.0,
        vx in -5.0f64..5.0, vy in -5.0f64..5.0, sigma in 0.1f64..4.0,
    ) {
        prop_assume!(x * x + y * y > sigma * sigma * 1.0001);
        if let Some(t) = contact_time([x, y], [vx, vy], sigma) {
            prop_assert!(t >= 0.0);
            let d = ((x + vx * t).powi(2) + (y + vy * t).powi(2)).sqrt();
            prop_assert!((d - sigma).abs() < 1e-9 * (1.0 + (x.abs() + y.abs()) / sigma), "d = {}", d);
        }
    }
}

#[test]
fn bath_speed_draw_has_the_rayleigh_moments() {
    // v = v̄ √(−ln U): with U on a fine grid, ⟨v²⟩ = 2T/m (exact integral of −ln U over (0,1]).
    let n = 1_000_000;
    let (t, m) = (2.0, 8.0);
    let mean_v2: f64 = (0..n)
        .map(|k| {
            let u = (k as f64 + 0.5) / n as f64;
            bath_speed(t, m, u).powi(2)
        })
        .sum::<f64>()
        / n as f64;
    assert!((mean_v2 - 2.0 * t / m).abs() < 1e-5, "{mean_v2}");
}

/// Exit time of `s(t) = v t + a t²/2` from `[−below, above]` by brute force: march in
/// steps of `h` until the coordinate is outside, then bisect to round-off.
fn exit_brute(a: f64, v: f64, below: f64, above: f64, tmax: f64) -> (f64, i8) {
    let s = |t: f64| v * t + 0.5 * a * t * t;
    let out = |t: f64| s(t) > above || s(t) < -below;
    let h = 1e-3;
    let mut t = 0.0;
    while t < tmax {
        let t1 = t + h;
        if out(t1) {
            let (mut lo, mut hi) = (t, t1);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if out(mid) { hi = mid } else { lo = mid }
            }
            return (hi, if s(hi) > above { 1 } else { -1 });
        }
        t = t1;
    }
    (f64::INFINITY, 0)
}

/// The quadratic exit time under gravity (cell, line and wall crossings) against brute
/// force, on a grid of accelerations (including exactly zero, and along and against the
/// velocity), velocities (including zero) and positions in the interval (including on
/// either edge): same side, same time to 1e-9 (relative) or 1e-9 absolute.
#[test]
fn gravity_exit_times_match_brute_force() {
    use granular_edmd::core::seams::Flight;
    use granular_edmd::effects::Gravity;
    let mut n = 0;
    for &a in &[-3.0, -0.02, 0.0, 0.02, 3.0] {
        for &v in &[-2.0, -0.3, 0.0, 0.3, 2.0] {
            for &(below, above) in &[(0.5, 0.5), (0.0, 1.0), (1.0, 0.0), (0.1, 3.0), (2.0, 0.01)] {
                let f = Gravity { g: [0.0, a] };
                let (t, side) = f.exit_time(1, v, below, above);
                // On an edge, leaving at once (no time to march): compare directly.
                let (tb, sb) = if (above == 0.0 && (v > 0.0 || (v == 0.0 && a > 0.0)))
                    || (below == 0.0 && (v < 0.0 || (v == 0.0 && a < 0.0)))
                {
                    (
                        0.0,
                        if above == 0.0 && (v > 0.0 || (v == 0.0 && a > 0.0)) {
                            1
                        } else {
                            -1
                        },
                    )
                } else {
                    exit_brute(a, v, below, above, 400.0)
                };
                assert_eq!(
                    side, sb,
                    "a {a} v {v} below {below} above {above}: {t} vs {tb}"
                );
                if tb.is_finite() {
                    assert!(
                        (t - tb).abs() <= 1e-9 * tb.max(1.0),
                        "a {a} v {v} below {below} above {above}: {t} vs brute {tb}"
                    );
                } else {
                    assert!(t.is_infinite(), "a {a} v {v}: {t}, brute never leaves");
                }
                n += 1;
            }
        }
    }
    assert_eq!(n, 125);
}

/// Exit times under gravity by the stable form stay exact where the textbook form
/// cancels: a tiny distance against a large speed.
#[test]
fn gravity_exit_time_is_exact_for_a_tiny_gap() {
    use granular_edmd::core::seams::Flight;
    use granular_edmd::effects::Gravity;
    let f = Gravity { g: [0.0, -1.0] };
    // s(t) = 1e8 t − t²/2 reaches 1e-8 at t ≈ 1e-16 (the textbook (−v + √(v² + 2 a d))/a
    // loses every digit).
    let (t, side) = f.exit_time(1, 1e8, 1.0, 1e-8);
    assert_eq!(side, 1);
    assert!((t - 1e-16).abs() <= 1e-28, "{t:e}");
}

/// The inline rounding of the image shifts is `f64::round` bit for bit: halves, signed
/// zeros, the edge of 2^52, non-finite values, and random values at every scale.
#[test]
fn round_half_away_is_f64_round_bit_for_bit() {
    let same = |x: f64| {
        let (a, b) = (round_half_away(x), x.round());
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{x:e}: {a:e} against {b:e}"
        );
    };
    let p52 = 4_503_599_627_370_496.0f64;
    for x in [
        0.0,
        -0.0,
        0.3,
        -0.3,
        0.5,
        -0.5,
        0.49999999999999994,
        -0.49999999999999994,
        1.5,
        -1.5,
        2.5,
        -2.5,
        1e-300,
        -1e-300,
        p52 - 0.5,
        -(p52 - 0.5),
        p52,
        -p52,
        p52 + 1.0,
        1e300,
        f64::MAX,
        f64::MIN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ] {
        same(x);
        same(f64::from_bits(x.to_bits() + 1));
        same(f64::from_bits(x.to_bits().wrapping_sub(1)));
    }
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200_000 {
        let e = rng.random_range(-60..60);
        let x = (rng.random::<f64>() - 0.5) * 2f64.powi(e);
        same(x);
        same(x.trunc() + 0.5);
    }
}

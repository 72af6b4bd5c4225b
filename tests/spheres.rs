//! Hard spheres (PHYSICS-3D.md §1, §4): the dimension-generic contact time and smooth
//! rule in 3D against closed forms, the rough-sphere rule against its exact invariants
//! (proptest), its reduction to the disks' rule in a plane, and the 3D bath-plane speed
//! law against the energy it must inject (with the 2D law shown to fail in 3D).

use granular_edmd::core::kinematics::{
    RoughDisk, RoughSphere, bath_speed, bath_speed_3d, collide, contact_time, cross, dot,
    kinetic_energy, rough_collide, rough_collide_3d,
};
use proptest::prelude::*;

#[test]
fn the_contact_time_of_spheres_head_on_oblique_and_missing() {
    let sigma = 2.0;
    assert_eq!(
        contact_time([10.0, 0.0, 0.0], [-2.0, 0.0, 0.0], sigma),
        Some(4.0)
    );
    // Impact parameter h split over the two transverse axes: t = d − √(σ² − h²) at v = 1.
    for (hy, hz) in [(0.3, 0.4), (1.2, 1.6), (0.0, 1.99)] {
        let h2: f64 = hy * hy + hz * hz;
        let t = contact_time([20.0, hy, hz], [-1.0, 0.0, 0.0], sigma).unwrap();
        let exact = 20.0 - (sigma * sigma - h2).sqrt();
        assert!((t - exact).abs() < 1e-12 * exact, "{t} vs {exact}");
    }
    assert_eq!(
        contact_time([20.0, 1.2, 1.6 + 1e-9], [-1.0, 0.0, 0.0], sigma),
        None
    );
    assert_eq!(contact_time([20.0, 0.0, 0.0], [0.0, 0.0, 1.0], sigma), None);
}

#[test]
fn the_smooth_rule_of_spheres_head_on() {
    // Equal masses, r: head-on along z, v_n = −2, the velocities become ∓ r (PHYSICS-3D.md §1).
    let r = 0.8;
    let o = collide(
        [0.0, 0.0, -1.0],
        [0.0, 0.0, 1.0],
        1.0,
        1.0,
        [0.0, 0.0, 2.0],
        r,
    );
    assert_eq!(o.v1, [0.0, 0.0, r]);
    assert_eq!(o.v2, [0.0, 0.0, -r]);
    assert_eq!(o.vn, -2.0);
    assert!((o.energy_loss - 0.5 * (1.0 - r * r) * 0.5 * 4.0).abs() < 1e-15);
}

fn v3() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-3.0f64..3.0)
}

proptest! {
    /// g·n → −r g·n and g_t → −β g_t; momentum and angular momentum (about the origin,
    /// the contact on the line of centres) conserved; energy lost as §1 states, and as
    /// the outcome books it.
    #[test]
    fn rough_sphere_invariants(
        v1 in v3(), v2 in v3(), w1 in v3(), w2 in v3(),
        m1 in 0.2f64..8.0, m2 in 0.2f64..8.0, a1 in 0.3f64..3.0, a2 in 0.3f64..3.0,
        q1 in 0.1f64..0.7, q2 in 0.1f64..0.7, theta in 0.0f64..std::f64::consts::PI, phi in 0.0f64..std::f64::consts::TAU,
        r in 0.0f64..1.0, beta in -1.0f64..1.0,
    ) {
        let n = [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()];
        let sigma = a1 + a2;
        let x2 = [0.3, -0.7, 0.2];
        let x1: [f64; 3] = std::array::from_fn(|k| x2[k] + sigma * n[k]);
        let s1 = RoughSphere { v: v1, w: w1, m: m1, a: a1, i: q1 * m1 * a1 * a1 };
        let s2 = RoughSphere { v: v2, w: w2, m: m2, a: a2, i: q2 * m2 * a2 * a2 };
        let o = rough_collide_3d(s1, s2, n.map(|x| sigma * x), r, beta);
        prop_assume!(o.vn < -1e-6);
        let g = |v1: [f64; 3], v2: [f64; 3], w1: [f64; 3], w2: [f64; 3]| {
            let spin: [f64; 3] = std::array::from_fn(|k| a1 * w1[k] + a2 * w2[k]);
            let sxn = cross(spin, n);
            let g: [f64; 3] = std::array::from_fn(|k| v1[k] - v2[k] - sxn[k]);
            let gn = dot(g, n);
            (gn, std::array::from_fn::<f64, 3, _>(|k| g[k] - gn * n[k]))
        };
        let (gn, gt) = g(v1, v2, w1, w2);
        let (gn2, gt2) = g(o.v1, o.v2, o.w1, o.w2);
        let scale = 1.0 + gn.abs() + dot(gt, gt).sqrt();
        prop_assert!((gn2 + r * gn).abs() < 1e-11 * scale, "g_n {gn} → {gn2}");
        for k in 0..3 {
            prop_assert!((gt2[k] + beta * gt[k]).abs() < 1e-11 * scale, "g_t {gt:?} → {gt2:?}");
            let p0 = m1 * v1[k] + m2 * v2[k];
            let p1 = m1 * o.v1[k] + m2 * o.v2[k];
            prop_assert!((p1 - p0).abs() < 1e-11 * (1.0 + p0.abs() + m1 + m2));
        }
        let l = |v1: [f64; 3], v2: [f64; 3], w1: [f64; 3], w2: [f64; 3]| -> [f64; 3] {
            let (c1, c2) = (cross(x1, v1), cross(x2, v2));
            std::array::from_fn(|k| m1 * c1[k] + m2 * c2[k] + s1.i * w1[k] + s2.i * w2[k])
        };
        let (l0, l1) = (l(v1, v2, w1, w2), l(o.v1, o.v2, o.w1, o.w2));
        let ls = 1.0 + dot(l0, l0).sqrt() + m1 + m2;
        for k in 0..3 {
            prop_assert!((l1[k] - l0[k]).abs() < 1e-10 * ls, "L {l0:?} → {l1:?}");
        }
        let e = |v1, v2, w1: [f64; 3], w2: [f64; 3]| {
            kinetic_energy(m1, v1) + kinetic_energy(m2, v2)
                + 0.5 * s1.i * dot(w1, w1) + 0.5 * s2.i * dot(w2, w2)
        };
        let mu = m1 * m2 / (m1 + m2);
        let mu_t = 1.0 / (1.0 / m1 + 1.0 / m2 + a1 * a1 / s1.i + a2 * a2 / s2.i);
        let de = -(1.0 - r * r) * mu * gn * gn / 2.0 - (1.0 - beta * beta) * mu_t * dot(gt, gt) / 2.0;
        let (e0, e1) = (e(v1, v2, w1, w2), e(o.v1, o.v2, o.w1, o.w2));
        prop_assert!((e1 - e0 - de).abs() < 1e-10 * (1.0 + e0), "ΔE {} against {de}", e1 - e0);
        prop_assert!((o.energy_loss + de).abs() < 1e-10 * (1.0 + e0));
        // Equal uniform spheres: μ_t = μ q/(1 + q) (§1).
        let eq = |q: f64| 1.0 / (2.0 / m1 + 2.0 / (q * m1));
        prop_assert!((eq(q1) - 0.5 * m1 * q1 / (1.0 + q1)).abs() < 1e-12 * m1);
    }

    /// In a plane (n and v in x–y, ω along z) the sphere rule is the disks' rule.
    #[test]
    fn rough_spheres_in_a_plane_are_rough_disks(
        v1 in prop::array::uniform2(-3.0f64..3.0), v2 in prop::array::uniform2(-3.0f64..3.0),
        w1 in -3.0f64..3.0, w2 in -3.0f64..3.0, m1 in 0.2f64..8.0, m2 in 0.2f64..8.0,
        a1 in 0.3f64..3.0, a2 in 0.3f64..3.0, angle in 0.0f64..6.3,
        r in 0.0f64..1.0, beta in -1.0f64..1.0,
    ) {
        let n = [angle.cos(), angle.sin()];
        let (i1, i2) = (0.5 * m1 * a1 * a1, 0.4 * m2 * a2 * a2);
        let d = rough_collide(
            RoughDisk { v: v1, w: w1, m: m1, a: a1, i: i1 },
            RoughDisk { v: v2, w: w2, m: m2, a: a2, i: i2 },
            n, r, beta,
        );
        let s = rough_collide_3d(
            RoughSphere { v: [v1[0], v1[1], 0.0], w: [0.0, 0.0, w1], m: m1, a: a1, i: i1 },
            RoughSphere { v: [v2[0], v2[1], 0.0], w: [0.0, 0.0, w2], m: m2, a: a2, i: i2 },
            [n[0], n[1], 0.0], r, beta,
        );
        let tol = 1e-12 * (1.0 + v1[0].abs() + v1[1].abs() + v2[0].abs() + v2[1].abs() + w1.abs() + w2.abs()) * (1.0 + a1 + a2);
        for k in 0..2 {
            prop_assert!((s.v1[k] - d.v1[k]).abs() < tol && (s.v2[k] - d.v2[k]).abs() < tol);
        }
        prop_assert!((s.w1[2] - d.w1).abs() < tol * (1.0 + m1 / i1) && (s.w2[2] - d.w2).abs() < tol * (1.0 + m2 / i2));
        prop_assert!(s.v1[2] == 0.0 && s.w1[0] == 0.0 && s.w1[1] == 0.0);
        prop_assert!((s.energy_loss - d.energy_loss).abs() < tol * (1.0 + d.energy_loss) * (m1 + m2));
    }

    /// β = −1: the smooth rule's velocities bit for bit, spins unchanged.
    #[test]
    fn rough_spheres_with_beta_minus_one_are_smooth(
        v1 in v3(), v2 in v3(), w1 in v3(), w2 in v3(), n in v3(),
        m1 in 0.2f64..8.0, m2 in 0.2f64..8.0, r in 0.0f64..1.0,
    ) {
        let s = rough_collide_3d(
            RoughSphere { v: v1, w: w1, m: m1, a: 1.0, i: 0.4 * m1 },
            RoughSphere { v: v2, w: w2, m: m2, a: 1.5, i: 0.4 * m2 * 2.25 },
            n, r, -1.0,
        );
        let c = collide(v1, v2, m1, m2, n, r);
        prop_assert_eq!(s.v1, c.v1);
        prop_assert_eq!(s.v2, c.v2);
        for k in 0..3 {
            prop_assert!(s.w1[k] == w1[k] && s.w2[k] == w2[k]);
        }
    }
}

/// A bath plane must inject, per crossing, the flux-weighted mean energy of a 3D
/// Maxwellian at `T`: `⟨m v²/2⟩ = 3T/2` (PHYSICS-3D.md §4). The 3D law does, within
/// 4.5 SEs of 2·10⁵ draws (false alarm 7e-6, fixed seed); the 2D law `√(−ln U)` reused
/// in 3D injects `T` and fails by more than 100 SEs.
#[test]
fn the_3d_bath_speed_law_injects_three_halves_t_and_the_2d_law_does_not() {
    use granular_edmd::core::draw::{gaussian, uniform_open0};
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    let (t, m, n) = (1.7, 2.5, 200_000);
    let (mut s3, mut q3, mut s2) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        let u = uniform_open0(&mut rng);
        let g = gaussian(&mut rng);
        let e3 = 0.5 * m * bath_speed_3d(t, m, u, g).powi(2);
        s3 += e3;
        q3 += e3 * e3;
        s2 += 0.5 * m * bath_speed(t, m, u).powi(2);
    }
    let nf = n as f64;
    let mean = s3 / nf;
    let se = ((q3 / nf - mean * mean) / nf).sqrt();
    assert!((mean - 1.5 * t).abs() < 4.5 * se, "{mean} ± {se}");
    assert!((s2 / nf - 1.5 * t).abs() > 100.0 * se, "{}", s2 / nf);
}

/// The particle state and its events in 3D (`System<…, 3>`, the code the 2D engine runs
/// with `D = 2`): a pair prediction through the periodic images against the closed-form
/// contact time, the collision's momentum and energy against the smooth rule, flights
/// wrapped on all three axes, and the state checks.
#[test]
fn a_system_of_spheres_predicts_and_processes_its_events() {
    use granular_edmd::core::seams::{NoBaths, Periodic};
    use granular_edmd::core::system::{Particle, System};
    use granular_edmd::effects::Constant;
    let sphere = |x: [f64; 3], v: [f64; 3], species: u32, mass: f64| Particle {
        x,
        v,
        t: 0.0,
        radius: 1.0,
        count: 0,
        species,
        mass,
    };
    let l = [10.0, 12.0, 14.0];
    // 6 apart along x in the box, 4 the short way round through the periodic image, and
    // approaching that way, with an impact parameter on y and z.
    let p = vec![
        sphere([0.5, 3.0, 7.0], [-1.0, 0.2, -0.1], 0, 1.0),
        sphere([6.5, 3.6, 6.2], [1.0, 0.0, 0.3], 1, 3.0),
    ];
    let mut sys: System<_, _, _, Periodic, 3> =
        System::new(p.clone(), l, vec![1.0, 3.0], Constant(0.8), NoBaths);
    // Minimum image of x_0 − x_1: (−6 + 10, −0.6, 0.8) = (4, −0.6, 0.8).
    let r = [4.0, -0.6, 0.8];
    let v = [-2.0, 0.2, -0.4];
    let exact = contact_time(r, v, 2.0).expect("the pair meets");
    let t = sys.pair_time(0, 1, 0.0, f64::INFINITY);
    assert!((t - exact).abs() < 1e-13 * exact, "{t} vs {exact}");
    assert_eq!(sys.image_at(0, 1, 0.0), [1.0, 0.0, 0.0]);
    let before = sys.momentum();
    let e0 = sys.kinetic_energy();
    let (impulse, n) = sys.collide(0, 1, t);
    let after = sys.momentum();
    for k in 0..3 {
        assert!((after[k] - before[k]).abs() < 1e-14, "momentum {k}");
        assert!((n[k] - (r[k] + v[k] * t)).abs() < 1e-12, "separation {k}");
    }
    assert!((dot(n, n).sqrt() - 2.0).abs() < 1e-12);
    let o = collide(p[0].v, p[1].v, 1.0, 3.0, n, 0.8);
    assert_eq!(sys.p[0].v, o.v1);
    assert_eq!(sys.p[1].v, o.v2);
    let expected: [f64; 3] = std::array::from_fn(|k| o.v1[k] - p[0].v[k]);
    assert_eq!(impulse, expected);
    let loss = sys.tally.collision_loss.value();
    assert!((loss - o.energy_loss).abs() < 1e-15 && loss > 0.0);
    assert!((e0 - sys.kinetic_energy() - loss).abs() < 1e-14);
    assert_eq!(
        e0,
        kinetic_energy(1.0, p[0].v) + kinetic_energy(3.0, p[1].v)
    );
    // A long flight wraps every axis into the box.
    sys.advance(0, t + 20.0);
    let x = sys.p[0].x;
    let free: [f64; 3] = std::array::from_fn(|k| p[0].x[k] + p[0].v[k] * t + o.v1[k] * 20.0);
    for k in 0..3 {
        assert!((0.0..l[k]).contains(&x[k]), "axis {k}: {}", x[k]);
        let wound = (free[k] - x[k]) / l[k];
        assert!((wound - wound.round()).abs() < 1e-12, "axis {k}");
    }
    assert_eq!(sys.check_particle(0), None);
    sys.p[1].x[1] = 12.5;
    assert!(sys.check_particle(1).unwrap().contains("outside the box"));
    // An overlap seen through the images: 9 apart along x in a box of 10, 1 the short way.
    let x0 = sys.p[0].x;
    sys.p[1].x = [(x0[0] + 9.0) % l[0], x0[1], x0[2]];
    sys.p[1].t = sys.p[0].t;
    let now = sys.p[0].t;
    assert!(sys.overlap(0, 1, now, 1e-9).unwrap().contains("overlap"));
    sys.p[1].x = [(x0[0] + 5.0) % l[0], x0[1], x0[2]];
    assert_eq!(sys.overlap(0, 1, now, 1e-9), None);
}

/// 27 spheres on a cubic lattice at φ = 0.2 with Maxwellian velocities (fixed seed, zero
/// momentum), in a periodic cube.
pub(super) fn sphere_gas() -> (Vec<granular_edmd::core::system::Particle<3>>, [f64; 3]) {
    granular_edmd::studies::bench::sphere_lattice(3, 0.2, 7)
}

/// The brute-force reference engine in 3D (every pair through its 27 nearest images):
/// 4000 collisions of 27 elastic spheres keep the energy and the momentum to round-off
/// (1e-12 relative) with no overlap at the end and every state check passing, and the
/// state comes back from a checkpoint's body bit for bit; at
/// r = 0.9 the kinetic energy falls by exactly the booked collision loss (1e-12 of it).
#[test]
fn the_reference_engine_runs_spheres_exactly() {
    use granular_edmd::core::engine::NoObserver;
    use granular_edmd::core::reference::Reference;
    use granular_edmd::core::seams::{Ballistic, NoBaths, Periodic};
    use granular_edmd::core::system::System;
    use granular_edmd::effects::{Constant, Elastic};
    let (p, l) = sphere_gas();
    let sys: System<Elastic, NoBaths, Ballistic, Periodic, 3> =
        System::new(p.clone(), l, vec![1.0], Elastic, NoBaths);
    let e0 = sys.kinetic_energy();
    let scale: f64 = p.iter().map(|q| dot(q.v, q.v).sqrt()).sum();
    let mut r = Reference::new(sys);
    while r.sys.tally.collisions < 4000 {
        r.step(&mut NoObserver)
            .unwrap()
            .expect("a gas always has a next event");
    }
    let now = r.now;
    let n = r.sys.n();
    for i in 0..n {
        r.sys.advance(i, now);
        assert_eq!(r.sys.check_particle(i), None);
        for j in i + 1..n {
            assert_eq!(r.sys.overlap(i, j, now, 1e-9), None);
        }
    }
    assert!((r.sys.kinetic_energy() - e0).abs() < 1e-12 * e0);
    for a in r.sys.momentum() {
        assert!(a.abs() < 1e-12 * scale, "{a}");
    }
    assert_eq!(r.sys.tally.grazing, 0);
    // The 3D state through a checkpoint's body: every bit back.
    {
        use granular_edmd::core::persist::{Persist, Reader, Writer};
        let mut w = Writer::default();
        r.sys.save(&mut w);
        let bytes = w.into_bytes();
        let mut back: System<Elastic, NoBaths, Ballistic, Periodic, 3> =
            System::new(p.clone(), l, vec![1.0], Elastic, NoBaths);
        let mut rd = Reader::new(&bytes);
        back.load(&mut rd).unwrap();
        assert!(rd.finished());
        assert_eq!(back.p, r.sys.p);
        assert_eq!(back.tally.collisions, r.sys.tally.collisions);
        assert_eq!(back.time_offset, r.sys.time_offset);
        assert_eq!(back.kinetic_energy(), r.sys.kinetic_energy());
    }

    let sys: System<Constant, NoBaths, Ballistic, Periodic, 3> =
        System::new(p, l, vec![1.0], Constant(0.9), NoBaths);
    let mut r = Reference::new(sys);
    while r.sys.tally.collisions < 4000 {
        r.step(&mut NoObserver).unwrap().unwrap();
    }
    let q = r.sys.tally.collision_loss.value();
    let e = r.sys.kinetic_energy();
    assert!(q > 0.5 * e0, "the gas cools: lost {q} of {e0}");
    assert!((e0 - e - q).abs() < 1e-12 * e0, "{e0} − {e} vs {q}");
}

/// The fast engine in 3D (cells of 3×3×3 blocks, crossings on three axes) against the
/// brute-force reference engine, event by event and bit for bit, on the 27-sphere gas:
/// elastic, then at r = 0.9 on the TC model, with the time rebased every 997 events and
/// the state checker on; and the fast engine's energy and momentum after 2·10⁴
/// collisions of a larger elastic gas (216 spheres) to round-off, every state check
/// passing.
#[test]
fn the_fast_engine_runs_spheres_as_the_reference_engine_does() {
    use granular_edmd::core::engine::{Checker, Engine, NoObserver};
    use granular_edmd::core::reference::Reference;
    use granular_edmd::core::seams::{Ballistic, NoBaths, PairRule, Periodic};
    use granular_edmd::core::system::System;
    use granular_edmd::effects::{Elastic, Tc};
    use granular_edmd::observe::EventLog;
    fn compare<P: PairRule<3> + Clone>(rule: P, events: usize) {
        let (p, l) = sphere_gas();
        let sys: System<P, NoBaths, Ballistic, Periodic, 3> =
            System::new(p, l, vec![1.0], rule, NoBaths);
        let mut reference = Reference::new(sys.clone());
        let mut fast = Engine::new(sys, Checker::Local);
        assert_eq!(fast.cell_grid(), [4, 4, 4]);
        fast.rebase_every = 997;
        reference.rebase_every = 997;
        let mut log = EventLog::<3>::default();
        let mut k = 0;
        while log.events.len() < events {
            fast.step(&mut log).unwrap();
            k += 1;
            assert!(k < 100 * events, "the fast engine makes no progress");
        }
        for (n, e) in log.events.iter().enumerate() {
            let r = reference.step(&mut NoObserver).unwrap().unwrap();
            assert_eq!(*e, r, "event {n}");
        }
        assert_eq!(fast.sys.p, reference.sys.p, "final states differ");
        assert_eq!(
            fast.sys.tally.collision_loss.value().to_bits(),
            reference.sys.tally.collision_loss.value().to_bits()
        );
    }
    compare(Elastic, 3000);
    compare(Tc::new(0.9, 1e-3, 27), 3000);

    // 216 spheres at φ = 0.2 on a 6×6×6 lattice: the bigger grid, crossings and all.
    let (p, l) = granular_edmd::studies::bench::sphere_lattice(6, 0.2, 8);
    let sys: System<Elastic, NoBaths, Ballistic, Periodic, 3> =
        System::new(p, l, vec![1.0], Elastic, NoBaths);
    let e0 = sys.kinetic_energy();
    let mut fast = Engine::new(sys, Checker::Local);
    while fast.sys.tally.collisions < 20_000 {
        fast.step(&mut NoObserver).unwrap();
    }
    fast.check_all().unwrap();
    assert!((fast.sys.kinetic_energy() - e0).abs() < 1e-12 * e0);
    for a in fast.sys.momentum() {
        assert!(a.abs() < 1e-11, "{a}");
    }
    // The cells are exercised: about one crossing per collision here.
    assert!(fast.counts.cell_crossings > 10_000, "{:?}", fast.counts);
}

/// The paper's mixture ratios in 3D between a hot and a cold bath plane (r = 0.8 on the
/// TC model): every kind of saved state of a sphere run (the TC times, the planes' slabs,
/// heights and random stream, the profiles' and the pressure's blocks with the sphere
/// components).
const SPHERE_SCENE: &str = r#"
version = 1
dimension = 3
seed = 5
[box]
lx = 20.0
ly = 20.0
lz = 60.0
[[species]]
name = "small"
radius = 1.0
count = 400
[[species]]
name = "large"
radius = 2.0
count = 40
[collisions]
restitution = 0.8
tc = 1e-4
[[baths.line]]
z = 15.0
temperature = 3.0
[[baths.line]]
z = 45.0
temperature = 1.0
[run]
warmup_collisions = 20_000
collisions = 80_000
sample_interval = 0.5
[profiles]
slices = 12
"#;

/// A sphere scene through `edmd run`'s library path: the summary says `dimension = 3`
/// and gives the full tensor, the energy budget closes to round-off, the profiles lie
/// along z, the large spheres' temperature is the 3D one (`m⟨v²⟩/3`, from the same
/// sums as the time series'), and a run stopped in production and resumed from its
/// checkpoint ends bit for bit where the straight run does.
#[test]
fn a_sphere_scene_runs_checkpoints_and_resumes_bit_identically() {
    use granular_edmd::core::engine::Control;
    use granular_edmd::io::scene::Scene;
    use granular_edmd::run::{RunOptions, run_scene};
    let s = Scene::from_toml(SPHERE_SCENE, "spheres").unwrap();
    assert_eq!((s.dimension, s.sides::<3>()), (3, [20.0, 20.0, 60.0]));
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let sum = &straight.summary;
    assert_eq!(sum.dimension, 3);
    assert_eq!(sum.momentum.len(), 3);
    assert_eq!(sum.cells.len(), 3);
    assert!(sum.volume_fraction.is_some() && sum.area_fraction.is_none());
    assert!(sum.pressure.total.yy.is_some() && sum.pressure.total.yz.is_some());
    assert!(sum.energy.relative_residual < 1e-12, "{:?}", sum.energy);
    assert!(sum.resets > 0 && sum.tc_elastic > 0 && sum.event_counts.line_crossings > 0);
    assert!(straight.final_particles.is_empty());
    assert_eq!(straight.final_spheres.len(), 440);
    assert_eq!(straight.profiles.len(), 2 * 12);
    let (lo, hi) = (straight.profiles[0].z_paper, straight.profiles[11].z_paper);
    assert!((lo - 2.5 / 2.0).abs() < 1e-12 && (hi - 57.5 / 2.0).abs() < 1e-12);

    let resumed = resumed_run(SPHERE_SCENE, "plain");
    let bits = |p: &[granular_edmd::core::system::Particle<3>]| {
        p.iter()
            .flat_map(|q| q.x.iter().chain(&q.v).map(|v| v.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&straight.final_spheres), bits(&resumed.final_spheres));
    assert_eq!(
        straight.timeseries.rows().len(),
        resumed.timeseries.rows().len()
    );
    for (a, b) in straight
        .timeseries
        .rows()
        .iter()
        .zip(resumed.timeseries.rows())
    {
        let bits = |r: &[f64]| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a), bits(b));
    }
    for (a, b) in straight.profiles.iter().zip(&resumed.profiles) {
        assert_eq!(a.density.to_bits(), b.density.to_bits());
        assert_eq!(a.temperature.to_bits(), b.temperature.to_bits());
        assert_eq!(a.p_zz.to_bits(), b.p_zz.to_bits());
    }
    let p = |o: &granular_edmd::run::RunOutput| serde_json::to_string(&o.summary.pressure).unwrap();
    assert_eq!(p(&straight), p(&resumed));
}

/// The scene `text` run to 30 000 collisions with a checkpoint written there, then
/// resumed from that checkpoint to the scene's end.
fn resumed_run(text: &str, tag: &str) -> granular_edmd::run::RunOutput {
    use granular_edmd::core::engine::Control;
    use granular_edmd::io::checkpoint::read_file;
    use granular_edmd::io::scene::Scene;
    use granular_edmd::run::{Checkpointing, RunOptions, run_scene_checkpointed};
    let s = Scene::from_toml(text, "spheres").unwrap();
    let dir = std::env::temp_dir().join(format!("edmd-spheres-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ck.edmd");
    let ck = Checkpointing {
        write: Some(path.clone()),
        every_seconds: f64::INFINITY,
        scene_text: text.into(),
        resume: None,
    };
    let opts = RunOptions {
        seed: None,
        warmup: None,
        collisions: Some(30_000),
    };
    run_scene_checkpointed(&s, opts, &mut Control::none(), &ck).unwrap();
    let (header, body) = read_file(&path).unwrap();
    let ck = Checkpointing {
        resume: Some((header, body)),
        ..Checkpointing::default()
    };
    let resumed =
        run_scene_checkpointed(&s, RunOptions::default(), &mut Control::none(), &ck).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    resumed
}

/// Rough spheres (β = 0.3, q = 2/5 by default) on the same scene: the energy budget
/// closes to round-off with the spins' energy and the planes' spin draws in it, the
/// rotational temperatures are reported per rotational degree of freedom (near the
/// translational ones, as bath planes that thermalize both keep them), and a resumed run
/// ends bit for bit where the straight run does, spins included.
#[test]
fn a_rough_sphere_scene_closes_its_budget_and_resumes_bit_identically() {
    use granular_edmd::core::engine::Control;
    use granular_edmd::io::scene::Scene;
    use granular_edmd::run::{RunOptions, run_scene};
    let text = format!("{SPHERE_SCENE}[rough]\nbeta = 0.3\n");
    let s = Scene::from_toml(&text, "rough-spheres").unwrap();
    assert_eq!(s.rough.as_ref().unwrap().inertia, vec![0.4, 0.4]);
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let sum = &straight.summary;
    assert!(sum.energy.relative_residual < 1e-12, "{:?}", sum.energy);
    let rot = &sum.rot_temperature_by_species;
    let tr = &sum.temperature_by_species;
    for k in ["small", "large"] {
        let (a, b) = (rot[k].mean, tr[k].mean);
        assert!(
            a > 0.5 * b && a < 1.5 * b,
            "{k}: T_rot {a} against T_tr {b}"
        );
    }
    let resumed = resumed_run(&text, "rough");
    let bits = |o: &granular_edmd::run::RunOutput| {
        let p = o.final_spheres.iter();
        p.flat_map(|q| q.x.iter().chain(&q.v).map(|v| v.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&straight), bits(&resumed));
    let j = |o: &granular_edmd::run::RunOutput| {
        serde_json::to_string(&o.summary.rotational_temperature_by_species).unwrap()
    };
    assert_eq!(j(&straight), j(&resumed));
}

/// The fast engine against the reference engine for rough spheres (β = 0.4 between
/// equal spheres, r = 0.9) between two bath planes that redraw the spins: event by
/// event and bit for bit on the 27-sphere gas, spins included, and the energy budget
/// closing with the spins' energy.
#[test]
fn the_fast_engine_matches_the_reference_with_rough_spheres() {
    use granular_edmd::core::seams::{Ballistic, PairRule, Periodic};
    use granular_edmd::core::system::System;
    use granular_edmd::effects::rough::{LineSpin, Spin};
    use granular_edmd::effects::{BathLine, Constant, Lines, Rough, SignMode, dynamics_rng};
    let (p, l) = sphere_gas();
    let planes = [0.25, 0.75].map(|f| BathLine {
        z: f * l[2],
        temperature: 4.0 * f,
        sign: SignMode::Random,
    });
    let lines = Lines::new(planes.to_vec(), l[2], 1.0, dynamics_rng(3));
    let spin = Spin::Thermal {
        temperature: 1.0,
        seed: 6,
    };
    let rule: Rough<Constant, 3> = Rough::with_lines(
        Constant(0.9),
        vec![0.4],
        vec![0.4],
        spin,
        LineSpin::Thermal { seed: 6 },
    );
    let sys: System<_, Lines, Ballistic, Periodic, 3> = System::new(p, l, vec![1.0], rule, lines);
    let e0 = sys.kinetic_energy() + sys.rule.internal_energy();
    let (fast, reference) = fast_against_reference(sys, 3000);
    let t = &fast.sys.tally;
    let e1 = fast.sys.kinetic_energy() + fast.sys.rule.internal_energy();
    let residual = e1 - e0 - t.bath_input.value() + t.collision_loss.value();
    assert!(
        residual.abs() < 1e-12 * t.bath_input.value().abs(),
        "budget {residual}"
    );
    assert!(fast.sys.tally.line_crossings > 100 && fast.sys.tally.resets > 10);
    let w = |r: &Rough<Constant, 3>| r.omega().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(w(&fast.sys.rule), w(&reference.sys.rule));
    assert_eq!(fast.sys.rule.omega().len(), 3 * 27);
    fast.check_all().unwrap();
}

/// The fast engine against the reference engine with two bath planes (r = 0.9): the
/// crossings, the post-collision resets and the 3D speed law's draws, event by event
/// and bit for bit, on the 27-sphere gas.
#[test]
fn the_fast_engine_matches_the_reference_with_bath_planes() {
    use granular_edmd::core::seams::{Ballistic, Periodic};
    use granular_edmd::core::system::System;
    use granular_edmd::effects::{BathLine, Constant, Lines, SignMode, dynamics_rng};
    let (p, l) = sphere_gas();
    let planes = vec![
        BathLine {
            z: 0.25 * l[2],
            temperature: 2.0,
            sign: SignMode::Random,
        },
        BathLine {
            z: 0.75 * l[2],
            temperature: 1.0,
            sign: SignMode::Random,
        },
    ];
    let lines = Lines::new(planes, l[2], 1.0, dynamics_rng(3));
    let sys: System<Constant, Lines, Ballistic, Periodic, 3> =
        System::new(p, l, vec![1.0], Constant(0.9), lines);
    let (fast, reference) = fast_against_reference(sys, 3000);
    assert!(fast.sys.tally.line_crossings > 100 && fast.sys.tally.resets > 10);
    let t = &fast.sys.tally;
    assert_eq!(
        t.bath_input.value().to_bits(),
        reference.sys.tally.bath_input.value().to_bits()
    );
}

/// The fast and the reference engine of one sphere system.
pub(super) type Engines3<P, B, F, W> = (
    granular_edmd::core::engine::Engine<P, B, F, W, 3>,
    granular_edmd::core::reference::Reference<P, B, F, W, 3>,
);

/// Runs the fast engine (local checker on) and the reference engine on copies of `sys`
/// for `events` physical events and asserts that they are the same events, bit for bit,
/// and end in the same state; returns both engines.
pub(super) fn fast_against_reference<P, B, F, W>(
    sys: granular_edmd::core::system::System<P, B, F, W, 3>,
    events: usize,
) -> Engines3<P, B, F, W>
where
    P: granular_edmd::core::seams::PairRule<3> + Clone,
    B: granular_edmd::core::seams::Baths<3> + Clone,
    F: granular_edmd::core::seams::Flight<3>,
    W: granular_edmd::core::seams::Boundary<3>,
{
    use granular_edmd::core::engine::{Checker, Engine, NoObserver};
    use granular_edmd::core::reference::Reference;
    use granular_edmd::observe::EventLog;
    let mut reference = Reference::new(sys.clone());
    let mut fast = Engine::new(sys, Checker::Local);
    let mut log = EventLog::<3>::default();
    while log.events.len() < events {
        fast.step(&mut log).unwrap();
    }
    for (n, e) in log.events.iter().enumerate() {
        let r = reference.step(&mut NoObserver).unwrap().unwrap();
        assert_eq!(*e, r, "event {n}");
    }
    assert_eq!(fast.sys.p, reference.sys.p, "final states differ");
    (fast, reference)
}

//! The pressure a run reports (`summary.json`, `profiles.csv`) against the hard-disk
//! equation of state and the exact equilibrium identities, and shown to catch a
//! deliberately wrong impulse.
//!
//! Scene: 1296 equal elastic disks at ν = 0.2 (`scenes/elastic-mono.toml`), seed 1,
//! 3·10⁶ production collisions (about 2300 sampling intervals of 1 τ, 16–32 blocks).
//! Each statistical assertion passes within 4.5 SE (two-sided false-alarm rate 7e-6);
//! the per-slice comparison is Bonferroni-corrected at 1e-4 over its slices.

use granular_edmd::core::engine::{Checker, Control, Engine, Observer, Physical, Stop};
use granular_edmd::core::seams::Flight;
use granular_edmd::core::system::Particle;
use granular_edmd::effects::{Elastic, NoBaths};
use granular_edmd::io::scene::Scene;
use granular_edmd::observe::Pressure;
use granular_edmd::run::{RunOptions, build_system, run_scene};
use granular_edmd::studies::golden::bonferroni_t;
use granular_edmd::theory;

fn scene() -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/elastic-mono.toml");
    Scene::from_file(&path).expect("scene")
}

/// Henderson's accuracy at ν: its distance from the ten-term virial series (as the
/// validation's equation-of-state check).
fn henderson_accuracy(nu: f64) -> f64 {
    (theory::henderson_z(nu) - theory::virial_z(nu))
        .abs()
        .max(1e-4)
}

#[test]
fn run_pressure_matches_the_equation_of_state_and_is_isotropic() {
    let s = scene();
    let opts = RunOptions {
        collisions: Some(3_000_000),
        ..Default::default()
    };
    let out = run_scene(&s, opts, &mut Control::none()).expect("run");
    let p = &out.summary.pressure;
    let nu = s.area_fraction();
    // Z against Henderson's equation of state.
    let z =
        p.z.expect("no bath lines: one temperature, so Z is reported");
    let zh = theory::henderson_z(nu);
    let tol = ((4.5 * z.se).powi(2) + henderson_accuracy(nu).powi(2)).sqrt();
    assert!(
        (z.mean - zh).abs() <= tol,
        "Z = {} ± {}, Henderson {zh}",
        z.mean,
        z.se
    );
    // Kinetic part (P_xx + P_zz)/2 = E/A = n T: elastic, so the energy is conserved and
    // the identity holds at every sample, to rounding.
    let n = s.n() as f64 / (s.box_l[0] * s.box_l[1]);
    let e = out.summary.energy.r#final / s.n() as f64;
    let kin = 0.5 * (p.kinetic.xx.mean + p.kinetic.zz.mean);
    assert!(
        (kin - n * e).abs() <= 1e-9 * kin,
        "kinetic pressure {kin} against n T = {}",
        n * e
    );
    // The exact equilibrium identity Z − 1 = (σ ω/4) √(π m/T) with the measured
    // collision frequency; the two estimates share the collisions, so their errors are
    // positively correlated and the sum of SEs is a conservative bound.
    let w = out.summary.collision_frequency["disk-disk"];
    let zw = theory::z_from_collision_rate(2.0, w.mean, 1.0, e);
    let zw_se = theory::z_from_collision_rate(2.0, w.mean + w.se, 1.0, e) - zw;
    assert!(
        (z.mean - zw).abs() <= 4.5 * (z.se + zw_se),
        "Z = {} ± {}, from ω: {zw} ± {zw_se}",
        z.mean,
        z.se
    );
    assert_eq!(w, out.summary.collision_frequency["disk-all"]);
    // Isotropy: P_xx = P_zz, P_xz = 0 (the SE of a difference of positively correlated
    // estimates is at most the hypotenuse).
    for (name, t) in [
        ("total", &p.total),
        ("kinetic", &p.kinetic),
        ("collisional", &p.collisional),
    ] {
        let d = t.xx.mean - t.zz.mean;
        assert!(
            d.abs() <= 4.5 * t.xx.se.hypot(t.zz.se),
            "{name}: P_xx − P_zz = {d:e}"
        );
        assert!(
            t.xz.mean.abs() <= 4.5 * t.xz.se,
            "{name}: P_xz = {} ± {}",
            t.xz.mean,
            t.xz.se
        );
    }
    // The parts add up, block by block.
    let sum = p.kinetic.zz.mean + p.collisional.zz.mean;
    assert!((p.total.zz.mean - sum).abs() <= 1e-12 * sum);
    // profiles.csv: P_zz by the method of planes is flat and equals the tensor's P_zz;
    // the species' n T averaged over the slices is the kinetic pressure E/A, at every
    // sample.
    let slices = s.slices;
    let thr = bonferroni_t(1e-4, slices, (p.blocks - 1) as f64);
    for r in &out.profiles {
        let dz = r.p_zz - p.total.zz.mean;
        assert!(
            dz.abs() <= thr * r.p_zz_se.hypot(p.total.zz.se),
            "P_zz at Z = {}: {} ± {}, box {}",
            r.z_paper,
            r.p_zz,
            r.p_zz_se,
            p.total.zz.mean
        );
    }
    let nt: f64 = out.profiles.iter().map(|r| r.n_t).sum::<f64>() / slices as f64;
    assert!(
        (nt - kin).abs() <= 1e-9 * kin,
        "Σ n T / slices = {nt}, kinetic pressure {kin}"
    );
}

/// Feeds a pressure observer every collision with the impulse doubled: the mistake of
/// counting both partners' momentum change for one side.
struct DoubledImpulse(Pressure);

impl Observer for DoubledImpulse {
    fn next_due(&self) -> f64 {
        self.0.next_due()
    }
    fn sample<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        self.0.sample(p, flight, t);
    }
    fn on_physical(&mut self, e: Physical, p: &[Particle]) {
        let e = match e {
            Physical::Collision {
                i,
                j,
                t,
                impulse,
                separation,
            } => Physical::Collision {
                i,
                j,
                t,
                impulse: [2.0 * impulse[0], 2.0 * impulse[1]],
                separation,
            },
            other => other,
        };
        self.0.on_physical(e, p);
    }
    fn rebase(&mut self, offset: f64) {
        self.0.rebase(offset);
    }
}

#[test]
fn the_equation_of_state_check_catches_a_doubled_impulse() {
    let s = scene();
    let mut e = Engine::new(
        build_system(&s, Elastic, NoBaths).expect("placement"),
        Checker::Off,
    );
    e.run(
        Stop {
            collisions: 200_000,
            time: None,
        },
        &mut granular_edmd::core::engine::NoObserver,
        &mut Control::none(),
    )
    .expect("warm-up");
    let new = |t0: f64| Pressure::new(s.box_l, s.slices, vec![1.0], vec![1296], t0, 1.0);
    let (mut good, mut bad) = (new(e.now), DoubledImpulse(new(e.now)));
    e.run(
        Stop {
            collisions: 1_200_000,
            time: None,
        },
        &mut granular_edmd::observe::Both(&mut good, &mut bad),
        &mut Control::none(),
    )
    .expect("run");
    let nu = s.area_fraction();
    let zh = theory::henderson_z(nu);
    let passes = |z: granular_edmd::observe::stats::MeanSe| {
        (z.mean - zh).abs() <= ((4.5 * z.se).powi(2) + henderson_accuracy(nu).powi(2)).sqrt()
    };
    let (zg, zb) = (
        good.summary(true).z.expect("z"),
        bad.0.summary(true).z.expect("z"),
    );
    assert!(passes(zg), "the right impulse passes: {zg:?} against {zh}");
    assert!(
        !passes(zb),
        "a doubled impulse must fail: {zb:?} against {zh}"
    );
    // Z − 1 doubles.
    assert!(((zb.mean - 1.0) / (zg.mean - 1.0) - 2.0).abs() < 1e-9);
}

/// The kinetic `P_zz` a slice's mean density gives, `Σ_{slice} m v_z² / (l_x dz)`
/// sampled at the sampling times: the estimator the method of planes replaced, kept here
/// to show what the wall test catches.
struct SliceKinetic {
    inv_dz: f64,
    lx_dz: f64,
    next: f64,
    sums: Vec<f64>,
    samples: usize,
}

impl Observer for SliceKinetic {
    fn next_due(&self) -> f64 {
        self.next
    }
    fn sample<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        self.next = t + 1.0;
        for q in p {
            let z = granular_edmd::core::seams::position_at(flight, q, t)[1];
            let v = granular_edmd::core::seams::velocity_at(flight, q, t)[1];
            let k = ((z * self.inv_dz) as usize).min(self.sums.len() - 1);
            self.sums[k] += q.mass * v * v / self.lx_dz;
        }
        self.samples += 1;
    }
    fn rebase(&mut self, offset: f64) {
        self.next -= offset;
    }
}

/// Between elastic hard walls at ν = 0.3 nothing but the walls acts on the gas, so
/// `P_zz` is the same on every plane, up to the walls, and equals the pressure on each
/// wall (momentum balance). Two slicings: planes through the contact height of the
/// disks (dz = 2, radius 1) and planes inside the first layer (dz = 2.5). Seed 11,
/// 2·10⁶ production collisions; each plane within a Student-t bound on its SE and the
/// walls', Bonferroni-corrected at 1e-4 over the planes. The slice-density estimator
/// fails the same test at the planes next to the walls.
#[test]
fn pzz_is_the_wall_pressure_on_every_plane_between_hard_walls() {
    use granular_edmd::core::seams::Ballistic;
    use granular_edmd::effects::{Walls, walls_rng};
    use granular_edmd::run::{Effects, build_system_with};
    for slices in [30usize, 24] {
        let text = format!(
            "version = 1\nseed = 11\n[box]\nlx = 60.0\nly = 60.0\n[[species]]\nname = \"d\"\n\
             radius = 1.0\ncount = 344\n[walls.z]\nlow = {{ kind = \"hard\" }}\n\
             high = {{ kind = \"hard\" }}\n[profiles]\nslices = {slices}\n"
        );
        let s = Scene::from_toml(&text, "walls").expect("scene");
        let fx = Effects {
            rule: Elastic,
            baths: NoBaths,
            flight: Ballistic,
            boundary: Walls::new(s.walls, s.box_l, walls_rng(s.seed)),
        };
        let mut e = Engine::new(build_system_with(&s, fx).expect("placement"), Checker::Off);
        let stop = |c| Stop {
            collisions: c,
            time: None,
        };
        e.run(
            stop(200_000),
            &mut granular_edmd::core::engine::NoObserver,
            &mut Control::none(),
        )
        .expect("warm-up");
        let t0 = e.time();
        let mut pr =
            Pressure::new(s.box_l, slices, vec![1.0], vec![344], t0, 1.0).with_walls([false, true]);
        let dz = s.box_l[1] / slices as f64;
        let mut old = SliceKinetic {
            inv_dz: 1.0 / dz,
            lx_dz: s.box_l[0] * dz,
            next: t0,
            sums: vec![0.0; slices],
            samples: 0,
        };
        e.run(
            stop(2_200_000),
            &mut granular_edmd::observe::Both(&mut pr, &mut old),
            &mut Control::none(),
        )
        .expect("run");
        let sum = pr.summary(false);
        assert_eq!(sum.walls.len(), 2);
        let (lo, hi) = (sum.walls[0].pressure, sum.walls[1].pressure);
        let wall = 0.5 * (lo.mean + hi.mean);
        let wall_se = 0.5 * lo.se.hypot(hi.se);
        let thr = bonferroni_t(1e-4, slices, (sum.blocks - 1) as f64);
        let planes = pr.pzz_profile();
        for (k, (p, kin)) in planes.iter().enumerate() {
            assert!(
                (p.mean - wall).abs() <= thr * p.se.hypot(wall_se),
                "dz = {dz}: P_zz at z = {} is {} ± {} (kinetic {}), the walls {wall} ± {wall_se}",
                (k as f64 + 0.5) * dz,
                p.mean,
                p.se,
                kin.mean
            );
        }
        // The slice-density estimator: its kinetic part in the slice touching a wall,
        // with the plane's own collisional part, misses the wall pressure by far.
        let first = old.sums[0] / old.samples as f64 + (planes[0].0.mean - planes[0].1.mean);
        assert!(
            (first - wall).abs() > 0.2 * wall,
            "dz = {dz}: the slice estimator gives {first} next to the wall, the walls {wall}"
        );
    }
}

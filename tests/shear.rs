//! The sheared box (Lees–Edwards): the fast engine against the reference engine event
//! by event, and the exact identities of PHYSICS-SHEAR.md §2 to round-off.

use crate::common;

use common::fast_against_reference;
use granular_edmd::effects::{Ballistic, Constant, Elastic, LeesEdwards, NoBaths, PairRule};
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{Effects, build_system_with};

fn gas(n_small: usize, n_large: usize, l: [f64; 2], seed: u64) -> Scene {
    let large = if n_large == 0 {
        String::new()
    } else {
        format!("[[species]]\nname = \"large\"\nradius = 2.0\nmass = 8.0\ncount = {n_large}")
    };
    let text = format!(
        "version = 1\nseed = {seed}\n[box]\nlx = {}\nly = {}\n[[species]]\nname = \"small\"\nradius = 1.0\ncount = {n_small}\n{large}\n",
        l[0], l[1]
    );
    Scene::from_toml(&text, "shear").unwrap()
}

fn sheared<P: PairRule + Clone>(
    s: &Scene,
    rule: P,
    rate: f64,
) -> granular_edmd::core::system::System<P, NoBaths, Ballistic, LeesEdwards> {
    let fx = Effects {
        rule,
        baths: NoBaths,
        flight: Ballistic,
        boundary: LeesEdwards::new(rate, s.box_l, 0.0),
    };
    build_system_with(s, fx).unwrap()
}

/// Elastic equal disks at a strong shear (the rows slide past each other by many box
/// lengths between a disk's events): every event the same as the brute-force engine's.
#[test]
fn sheared_elastic_disks_match_the_reference_engine() {
    let s = gas(24, 0, [40.0, 30.0], 11);
    let (fast, _) = fast_against_reference(sheared(&s, Elastic, 1.0), 10_000);
    assert!(
        fast.sys.tally.crossings > 100,
        "{}",
        fast.sys.tally.crossings
    );
}

/// The paper's mixture, inelastic, sheared: the same, event by event.
#[test]
fn a_sheared_inelastic_mixture_matches_the_reference_engine() {
    let s = gas(30, 6, [30.0, 26.0], 12);
    let (fast, _) = fast_against_reference(sheared(&s, Constant(0.9), 0.2), 10_000);
    assert!(fast.sys.tally.crossings > 100);
}

/// Rough disks (β by pair) on the TC model, sheared: the same, event by event and bit
/// for bit, spins included (the tangential impulse takes the image's velocity too).
#[test]
fn sheared_rough_disks_on_the_tc_model_match_the_reference_engine() {
    use granular_edmd::effects::{Rough, Tc, rough::Spin};
    let s = gas(30, 6, [30.0, 26.0], 13);
    let rule = Rough::new(
        Tc::new(0.85, 1e-4, s.n()),
        vec![0.4, -0.3, -0.3, 1.0],
        vec![0.5, 0.4],
        Spin::Thermal {
            temperature: 1.0,
            seed: s.seed,
        },
    );
    let (fast, reference) = fast_against_reference(sheared(&s, rule, 0.2), 4_000);
    assert!(
        fast.sys.tally.crossings > 40,
        "{}",
        fast.sys.tally.crossings
    );
    assert_eq!(fast.sys.rule.omega(), reference.sys.rule.omega());
}

/// A continuous size distribution (radii uniform in [0.7, 1.5]), sheared:
/// the same, event by event.
#[test]
fn a_sheared_size_distribution_matches_the_reference_engine() {
    let text = "version = 1\nseed = 14\n[box]\nlx = 30.0\nly = 26.0\n[[species]]\nname = \"poly\"\n\
                radius = { distribution = \"uniform\", min = 0.7, max = 1.5 }\ncount = 40\n";
    let s = Scene::from_toml(text, "shear-poly").unwrap();
    let (fast, _) = fast_against_reference(sheared(&s, Constant(0.9), 0.2), 4_000);
    assert!(
        fast.sys.tally.crossings > 40,
        "{}",
        fast.sys.tally.crossings
    );
}

/// Two disks creeping towards the sliding plane from either side while the rows slide by
/// fifty box lengths: the pair meets an image far from the one nearest at the start,
/// with no other event between to correct a prediction made on the nearest image alone;
/// then they cross the box and meet again through the other row image. Two broken rules
/// fail here (shown when this test was written): the nearest x-image only, and the row
/// image nearest at the prediction only.
#[test]
fn a_pair_across_the_sliding_plane_meets_the_image_the_motion_reaches() {
    use granular_edmd::core::engine::Physical;
    use granular_edmd::core::system::{Particle, System};
    let disk = |x: [f64; 2], v: [f64; 2]| Particle {
        x,
        v,
        t: 0.0,
        radius: 1.0,
        count: 0,
        species: 0,
        mass: 1.0,
    };
    let l = [20.0, 20.0];
    let p = vec![
        disk([5.0, 18.5], [0.0, 0.01]),
        disk([5.3, 1.5], [0.0, -0.01]),
    ];
    let sys = System::with_flight(
        p,
        l,
        vec![1.0],
        Elastic,
        NoBaths,
        Ballistic,
        LeesEdwards::new(1.0, l, 0.0),
    );
    let mut fast = granular_edmd::core::engine::Engine::new(
        sys.clone(),
        granular_edmd::core::engine::Checker::Full,
    );
    let mut log = granular_edmd::observe::EventLog::default();
    fast.step(&mut log).unwrap();
    match log.events[0] {
        Physical::Collision { t, separation, .. } => {
            assert!(t > 40.0, "{t}");
            assert!(separation[1].abs() > 1.0, "{separation:?}");
        }
        ref e => panic!("first event {e:?}"),
    }
    fast_against_reference(sys, 3);
}

/// A deliberately broken Lees–Edwards boundary for the identity checks: `shift_v`
/// false drops the velocity shift at a crossing (positions still mapped); `pair_u`
/// false hides the image velocity `U` from pairs across the plane (predictions and
/// collisions use the unshifted relative velocity).
#[derive(Clone, Copy, Debug)]
struct Broken {
    le: LeesEdwards,
    shift_v: bool,
    pair_u: bool,
}

impl granular_edmd::core::seams::Boundary for Broken {
    const CONTACTS: bool = true;
    const SHEAR: bool = true;
    fn periodic(&self, axis: usize) -> bool {
        self.le.periodic(axis)
    }
    fn image_row(&self, t: f64) -> (f64, f64) {
        let (off, u) = self.le.image_row(t);
        (off, if self.pair_u { u } else { 0.0 })
    }
    fn shear_rate(&self) -> f64 {
        self.le.shear_rate()
    }
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64 {
        self.le.image_shift(axis, d, l)
    }
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        self.le.wrap(axis, x, l)
    }
    fn contact_time<F: granular_edmd::core::seams::Flight>(
        &self,
        i: usize,
        q: &granular_edmd::core::system::Particle,
        flight: &F,
    ) -> f64 {
        self.le.contact_time(i, q, flight)
    }
    fn contact<F: granular_edmd::core::seams::Flight>(
        &mut self,
        i: usize,
        mass: f64,
        q: &mut granular_edmd::core::system::Particle,
        flight: &F,
    ) -> Option<granular_edmd::core::seams::BoundaryContact> {
        let vx = q.v[0];
        let hit = self.le.contact(i, mass, q, flight);
        if !self.shift_v {
            q.v[0] = vx;
        }
        hit
    }
    fn rebase(&mut self, offset: f64) {
        self.le.rebase(offset);
    }
}

/// What the identities of PHYSICS-SHEAR.md §2 leave over after a run: the peculiar
/// energy's change against the shear work and the collision loss, relative to
/// `max(E_p(0), E_p(t)) + Q`, the x-momentum of the peculiar motion against `−γ̇ Σ m Δz`
/// (`Δz` the unwrapped rise), relative to `Σ m |V_x|`, and the change of `Σ m v_z`,
/// relative to `Σ m |v_z|`.
struct Identities {
    energy: f64,
    momentum: f64,
    momentum_z: f64,
    crossings: u64,
    collisions: u64,
}

fn identities<P: PairRule + Clone, W: granular_edmd::core::seams::Boundary + Clone>(
    s: &Scene,
    rule: P,
    boundary: W,
    events: usize,
    rebase_every: u64,
) -> Identities {
    use granular_edmd::core::engine::{Checker, Engine, NoObserver};
    let fx = Effects {
        rule,
        baths: NoBaths,
        flight: Ballistic,
        boundary,
    };
    let sys = build_system_with(s, fx).unwrap();
    let start = sys.shear_identity_start();
    let mut eng = Engine::new(sys, Checker::Off);
    eng.rebase_every = rebase_every;
    for _ in 0..events {
        eng.step(&mut NoObserver).unwrap();
    }
    let [energy, momentum, momentum_z] = eng.sys.shear_identity_residuals(&start, eng.now);
    Identities {
        energy,
        momentum,
        momentum_z,
        crossings: eng.sys.tally.crossings,
        collisions: eng.sys.tally.collisions,
    }
}

/// A gas of 100 disks at area fraction 0.2 in a box of 40 × 40 radii, sheared hard
/// (a* of order 1 at the start), started with net momentum along z so that the
/// momentum identity has a term to test.
fn identity_gas() -> Scene {
    let mut s = gas(100, 0, [39.63, 39.63], 21);
    s.zero_momentum = false;
    s.check().unwrap()
}

/// The peculiar-energy identity `E_p(t) − E_p(0) = −γ̇ (K + C) − Q`, the momentum
/// identity `Σ m V_x(t) − Σ m V_x(0) = −γ̇ Σ m Δz` and `Σ m v_z` close to round-off
/// (relative 1e-11 after 2·10⁵ events; round-off alone is of order 1e-14), elastic and
/// at r = 0.9, with the time rebased every 97 events and every 10 007.
#[test]
fn the_shear_identities_close_to_round_off_with_rebasing() {
    let s = identity_gas();
    for rebase in [97, 10_007] {
        let le = LeesEdwards::new(0.5, s.box_l, 3.0);
        for (name, id) in [
            ("r = 1", identities(&s, Elastic, le, 200_000, rebase)),
            (
                "r = 0.9",
                identities(&s, Constant(0.9), le, 200_000, rebase),
            ),
        ] {
            assert!(
                id.crossings > 1000 && id.collisions > 20_000,
                "{name}: {} crossings, {} collisions",
                id.crossings,
                id.collisions
            );
            eprintln!(
                "{name}, rebase {rebase}: energy {:e}, momentum {:e}, z-momentum {:e}",
                id.energy, id.momentum, id.momentum_z
            );
            assert!(
                id.energy < 1e-11,
                "{name}, rebase {rebase}: energy {:e}",
                id.energy
            );
            assert!(
                id.momentum < 1e-11 && id.momentum_z < 1e-11,
                "{name}, rebase {rebase}: momentum {:e}, z-momentum {:e}",
                id.momentum,
                id.momentum_z
            );
        }
    }
}

/// The identities catch the two broken rules of PHYSICS-SHEAR.md §2: no velocity shift
/// at a crossing, and no image velocity in the cross-boundary pair velocity (each off
/// by far more than 1e-3 after 10⁴ events).
#[test]
fn the_shear_identities_catch_the_broken_rules() {
    let s = identity_gas();
    let le = LeesEdwards::new(0.5, s.box_l, 3.0);
    let no_shift = Broken {
        le,
        shift_v: false,
        pair_u: true,
    };
    let no_u = Broken {
        le,
        shift_v: true,
        pair_u: false,
    };
    let a = identities(&s, Constant(0.9), no_shift, 10_000, 0);
    assert!(
        a.energy > 1e-3 && a.momentum > 1e-3,
        "{} {}",
        a.energy,
        a.momentum
    );
    let b = identities(&s, Constant(0.9), no_u, 10_000, 0);
    eprintln!(
        "no shift: {:e} {:e}; no U: {:e} {:e}",
        a.energy, a.momentum, b.energy, b.momentum
    );
    assert!(b.energy > 1e-3, "{}", b.energy);
    let ok = identities(&s, Constant(0.9), le, 10_000, 0);
    assert!(ok.energy < 1e-12 && ok.momentum < 1e-12);
}

/// The sheared scene, shortened: 160 disks at φ = 0.2, r = 0.9, `collisions` after a
/// warm-up of 50 000.
fn short_shear(collisions: u64) -> Scene {
    let mut s = Scene::from_file(std::path::Path::new("scenes/shear-r0.90.toml")).unwrap();
    s.warmup_collisions = 50_000;
    s.collisions = collisions;
    s.check().unwrap()
}

/// A sheared run stopped half-way with a checkpoint and resumed ends in the straight
/// run's state: the image row's phase is part of the checkpoint.
#[test]
fn a_sheared_run_restarts_bit_identically() {
    use granular_edmd::core::engine::Control;
    use granular_edmd::run::{RunOptions, run_scene};
    let s = short_shear(40_000);
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let rest = common::stop_and_resume(&s, 30_000, "shear");
    assert_eq!(straight.final_particles, rest.final_particles);
    let (a, b) = (
        straight.summary.shear.clone().unwrap(),
        rest.summary.shear.clone().unwrap(),
    );
    assert_eq!(a.offset.to_bits(), b.offset.to_bits());
    assert_eq!(
        straight.summary.energy.shear_work.unwrap().to_bits(),
        rest.summary.energy.shear_work.unwrap().to_bits()
    );
    let (ra, rb) = (straight.timeseries.rows(), rest.timeseries.rows());
    assert_eq!(ra.len(), rb.len());
    for (x, y) in ra.iter().zip(rb) {
        assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
}

/// A sheared run with `[msd]` and `[rdf]` resumed from a checkpoint gives the straight
/// run's rows to the last bit (the peculiar paths and open origins carried).
#[test]
fn a_sheared_run_with_msd_and_rdf_restarts_bit_identically() {
    use granular_edmd::core::engine::Control;
    use granular_edmd::run::{RunOptions, run_scene};
    let mut s = shear_with_structure(false);
    s.warmup_collisions = 5_000;
    s.collisions = 30_000;
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let rest = common::stop_and_resume(&s, 20_000, "shear-msd");
    assert!(straight.msd.len() > 10 && !straight.rdf.is_empty());
    // Debug text: the shortest round-trip digits, so equal text is equal bits (and NaN
    // columns compare equal).
    assert_eq!(format!("{:?}", straight.msd), format!("{:?}", rest.msd));
    assert_eq!(straight.rdf, rest.rdf);
}

/// A homogeneous sheared run (the scene, 2·10⁵ collisions): the budget closes with the
/// shear work to round-off, the mean flow is the imposed `u_x = γ̇ z` in every slice,
/// and `P_xz` and `P_zz` at every plane (method of planes) equal the box's, each within
/// 4.5 of its block SEs (10 slices × 3 checks: false-alarm rate 2e-4 for the run); the
/// time series carries the shear work and closes row by row.
#[test]
fn a_sheared_run_has_the_imposed_flow_and_flat_stresses() {
    use granular_edmd::core::engine::Control;
    use granular_edmd::run::{RunOptions, run_scene};
    let s = short_shear(200_000);
    let rate = s.shear.unwrap().rate;
    let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    assert!(out.summary.energy.relative_residual < 1e-13);
    let res = out.timeseries.column("energy_residual").unwrap();
    let work = out.timeseries.column("shear_work").unwrap();
    let scale = out.summary.energy.collision_loss;
    assert!(res.iter().all(|r| r.abs() < 1e-12 * scale), "{res:?}");
    assert!(work.last().unwrap() > &0.0);
    let p = &out.summary.pressure.total;
    let slice = s.box_l[1] / s.slices as f64;
    for row in &out.profiles {
        let z = row.z_paper * s.z_unit;
        let (u, se) = (row.u_x.unwrap(), row.u_x_se.unwrap());
        assert!((u - rate * z).abs() < 4.5 * se, "u_x {u} ± {se} at z = {z}");
        assert!(((z / slice) - (z / slice).floor() - 0.5).abs() < 1e-9);
        let (xz, xz_se) = (row.p_xz.unwrap(), row.p_xz_se.unwrap());
        assert!(
            (xz - p.xz.mean).abs() < 4.5 * xz_se.hypot(p.xz.se),
            "P_xz {xz} at {z}"
        );
        assert!(
            (row.p_zz - p.zz.mean).abs() < 4.5 * row.p_zz_se.hypot(p.zz.se),
            "P_zz {} at {z}",
            row.p_zz
        );
    }
}

/// The steady-state checks can fail: a run with the restitution applied twice
/// (r = 0.81 in the dynamics) against the table's r = 0.9 state, at the quick suite's
/// length, fails a*, T* and μ (the correct run passing them is the quick suite's own
/// row, `validation::quick_shear`).
#[test]
fn the_steady_shear_checks_catch_restitution_applied_twice() {
    use granular_edmd::studies::validate::{SHEAR_SEED, usf_state_checks};
    let checks = usf_state_checks(0.2, 0.81, 0.9, 160, 200_000, SHEAR_SEED + 1);
    for name in ["a*", "T*", "μ"] {
        let c = checks.iter().find(|c| c.name.contains(name)).unwrap();
        assert!(!c.pass, "{c:?}");
    }
}

/// The sheared scene, shortened, with `[msd]` (lags from 0.02 to 50 time units, about
/// 20 mean free times) and `[rdf]` out to 8 radii beyond contact.
fn shear_with_structure(wrapped: bool) -> Scene {
    let text = std::fs::read_to_string("scenes/shear-r0.90.toml").unwrap()
        + "[msd]\nlag_min = 0.025\nlag_max = 50.0\nper_decade = 20\norigin_interval = 5.0\n\
           [rdf]\nrange = 8.0\nbins = 40\n";
    let mut s = Scene::from_toml(&text, "shear-structure").unwrap();
    s.warmup_collisions = 50_000;
    s.collisions = 200_000;
    let mut s = s.check().unwrap();
    s.msd.as_mut().unwrap().wrapped = wrapped;
    s
}

/// In a sheared box the MSD is the peculiar path `∫ V dt`, so the MSD–VACF identity
/// holds as at rest: at the lags nearest 2.5 and 25 (about one and ten mean free times)
/// within the quadrature allowance and 4.5 joint SEs (false alarm 1.4e-5 for the pair).
/// Missing the plane's jumps (the crossings not unfolded) fails it at the long lag. And
/// g(r) through the sliding images is 1 far from contact (6–8 radii beyond it, within
/// 2 % plus 4.5 SEs): a scan that missed the pairs across the plane would lose a fifth
/// of them there.
#[test]
fn sheared_msd_and_rdf_look_through_the_sliding_images() {
    use granular_edmd::core::engine::Control;
    use granular_edmd::run::{RunOptions, run_scene};
    let identity = |o: &granular_edmd::run::RunOutput, at: f64| {
        let r = o
            .msd
            .iter()
            .skip(1)
            .min_by(|a, b| (a.t / at).ln().abs().total_cmp(&(b.t / at).ln().abs()))
            .unwrap();
        let dev = (r.msd - r.msd_from_vacf).abs();
        (dev, 4.5 * r.identity_se + r.quadrature_bias.abs(), r.t)
    };
    let s = shear_with_structure(false);
    let o = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    for at in [2.5, 25.0] {
        let (dev, tol, t) = identity(&o, at);
        eprintln!("identity at {t:.3}: |MSD − MSD(VACF)| {dev:.4e}, allowed {tol:.4e}");
        assert!(dev <= tol, "identity at τ = {t}: {dev} > {tol}");
    }
    let far: Vec<_> = o.rdf.iter().filter(|r| r.r_minus_sigma > 6.0).collect();
    let g = far.iter().map(|r| r.g).sum::<f64>() / far.len() as f64;
    let se = far.iter().map(|r| r.g_se * r.g_se).sum::<f64>().sqrt() / far.len() as f64;
    eprintln!("g far from contact {g:.4} ± {se:.4}");
    assert!((g - 1.0).abs() < 0.02 + 4.5 * se, "g far {g} ± {se}");
    let bad = run_scene(
        &shear_with_structure(true),
        RunOptions::default(),
        &mut Control::none(),
    )
    .unwrap();
    let (dev, tol, t) = identity(&bad, 25.0);
    eprintln!("crossings not unfolded, at {t:.3}: {dev:.4e} vs {tol:.4e}");
    assert!(dev > tol, "the broken path passes: {dev} ≤ {tol}");
}

/// The elastic viscosity from the heating rate, `η* = Δ√T/Δt · 4σ n √π/(√m γ̇²)` (the
/// exact heating identity of PHYSICS-SHEAR.md §2 with `η ∝ √T`), of 400 elastic disks at
/// φ = 0.1 and a* = 0.04 over 200 collisions per disk, for a boundary and for a broken one
/// that hides the image velocity from pairs across the plane. The correct boundary lands
/// within 60 % of Enskog's η*: 4.5 times the scatter of such a short run, 13 % over seeds
/// 23–27 (η* 1.25, 0.90, 1.07, 0.93, 1.12 against 1.11; false alarm about 1e-5). This is
/// not the validation's check, which runs 16 000 disks. The broken one heats the gas
/// through spurious kicks of order `U = γ̇ l_z` at every cross-plane collision and misses
/// by a factor of more than three (4.3–5.2 on the same seeds).
#[test]
fn the_heating_rate_viscosity_catches_a_hidden_image_velocity() {
    use granular_edmd::core::engine::{Checker, Engine, NoObserver};
    let (n, phi, sigma) = (400usize, 0.1, 2.0);
    let l = (n as f64 * std::f64::consts::PI / phi).sqrt();
    let dens = phi / std::f64::consts::PI;
    let rate = 0.04 * granular_edmd::theory::shear::nu0(dens, sigma, 1.0, 1.0);
    let text = format!(
        "version = 1\nseed = 23\n[box]\nlx = {l}\nly = {l}\n[[species]]\nname = \"d\"\nradius = 1.0\ncount = {n}\n[init]\ntemperature = 1.0\n"
    );
    let s = Scene::from_toml(&text, "heating").unwrap();
    let le = LeesEdwards::new(rate, s.box_l, 0.0);
    fn eta<W: granular_edmd::core::seams::Boundary + Clone>(
        s: &Scene,
        w: W,
        collisions: u64,
        rate: f64,
        dens: f64,
    ) -> f64 {
        let fx = Effects {
            rule: Elastic,
            baths: NoBaths,
            flight: Ballistic,
            boundary: w,
        };
        let sys = build_system_with(s, fx).unwrap();
        let n = sys.n() as f64;
        let mut e = Engine::new(sys, Checker::Off);
        while e.sys.tally.collisions < 10 * n as u64 {
            e.step(&mut NoObserver).unwrap();
        }
        let (e0, _, _) = e.sys.peculiar_totals_at(e.now);
        let t0 = e.time();
        while e.sys.tally.collisions < collisions {
            e.step(&mut NoObserver).unwrap();
        }
        let (e1, _, _) = e.sys.peculiar_totals_at(e.now);
        let slope = ((e1 / n).sqrt() - (e0 / n).sqrt()) / (e.time() - t0);
        slope * 4.0 * 2.0 * dens * std::f64::consts::PI.sqrt() / (rate * rate)
    }
    let theory = granular_edmd::theory::shear::enskog_eta_elastic(
        phi,
        granular_edmd::theory::henderson_g(phi),
        granular_edmd::theory::shear::SONINE_ETA.0,
    );
    let good = eta(&s, le, 100 * n as u64, rate, dens);
    let bad = eta(
        &s,
        Broken {
            le,
            shift_v: true,
            pair_u: false,
        },
        100 * n as u64,
        rate,
        dens,
    );
    eprintln!("η*: {good:.4} (boundary), {bad:.4} (image velocity hidden), Enskog {theory:.4}");
    assert!((good / theory - 1.0).abs() < 0.6, "{good} vs {theory}");
    assert!(
        bad / theory > 3.0 || bad / theory < 1.0 / 3.0,
        "{bad} vs {theory}"
    );
}

//! Walls and gravity (PHYSICS.md §6.1, §6.3): the fast engine against the reference
//! engine with every wall kind and under gravity, the energy budget and a restart between walls, the Knudsen check failing for the
//! half-normal mistake, and the state checker and watchdog on broken walls. The walls'
//! statistical checks (mechanical route, equation of state, Knudsen gas, equipartition)
//! are part of the validation suite and run, shortened, in `tests/validation.rs`.
//!
//! The Knudsen check passes within 4.5 SE (two-sided false-alarm rate 7e-6). Seeds fixed.

use crate::common;

use common::{same_event, stop_and_resume};
use granular_edmd::core::engine::{Control, Engine, NoObserver, Physical, Stop};
use granular_edmd::core::reference::Reference;
use granular_edmd::core::seams::{Ballistic, Boundary, BoundaryContact, Flight};
use granular_edmd::core::system::Particle;
use granular_edmd::effects::Gravity;
use granular_edmd::effects::{
    Constant, Elastic, Lines, NoBaths, PairRule, Walls, dynamics_rng, walls_rng,
};
use granular_edmd::io::scene::{Checker, Scene};
use granular_edmd::observe::{Both, EventLog, Pressure};
use granular_edmd::run::{Effects, RunOptions, build_system_with, run_scene};
use granular_edmd::studies::validate::{
    KNUDSEN_SEED, Size, knudsen_check, knudsen_scene, scene_walls,
};

fn scene(text: &str) -> Scene {
    Scene::from_toml(text, "walls").unwrap_or_else(|e| panic!("{e}"))
}

fn walls_of(s: &Scene) -> Walls {
    Walls::new(s.walls, s.box_l, walls_rng(s.seed))
}

fn compare<P: PairRule + Clone, W: Boundary>(s: &Scene, rule: P, walls: W, events: usize) {
    compare_in(s, rule, Ballistic, walls, events);
}

fn compare_in<P: PairRule + Clone, F: Flight, W: Boundary>(
    s: &Scene,
    rule: P,
    flight: F,
    walls: W,
    events: usize,
) {
    let lines = Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        dynamics_rng(s.seed),
    );
    let fx = Effects {
        rule,
        baths: lines,
        flight,
        boundary: walls,
    };
    let sys = build_system_with(s, fx).unwrap();
    let mut reference = Reference::new(sys.clone());
    let mut fast = Engine::new(sys, Checker::Full);
    fast.rebase_every = 997;
    reference.rebase_every = 997;
    let mut log = EventLog::default();
    while log.events.len() < events {
        if let Err(e) = fast.step(&mut log) {
            for ev in &log.events {
                eprintln!("{ev:?}");
            }
            panic!("{e}");
        }
    }
    let contacts = log
        .events
        .iter()
        .filter(|e| matches!(e, Physical::Boundary { .. }))
        .count();
    assert!(
        contacts > events / 20,
        "only {contacts} wall contacts in {events} events"
    );
    for (n, e) in log.events.iter().enumerate() {
        let r = reference.step(&mut NoObserver).unwrap().expect("an event");
        assert!(same_event(e, &r), "event {n}: fast {e:?}, reference {r:?}");
    }
    assert_eq!(fast.sys.p, reference.sys.p);
    let t = &fast.sys.tally;
    assert_eq!(
        t.boundary_input.value().to_bits(),
        reference.sys.tally.boundary_input.value().to_bits()
    );
}

const MIXTURE: &str = r#"
version = 1
seed = 23
[box]
lx = 40.0
ly = 36.0
[[species]]
name = "small"
radius = 1.0
count = 60
[[species]]
name = "large"
radius = 2.0
count = 8
[collisions]
restitution = 0.9
"#;

/// Hard (r_w = 0.8) floor, thermal ceiling, two bath lines between them (one reflecting),
/// periodic along x: 10⁴ events, bit for bit, full state check after each.
#[test]
fn walls_with_lines_match_the_reference() {
    let s = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"hard\", restitution = 0.8 }}\nhigh = {{ kind = \"thermal\", temperature = 2.0 }}\n\
         [baths]\n[[baths.line]]\nz = 12.0\ntemperature = 3.0\n[[baths.line]]\nz = 24.0\ntemperature = 1.0\nsign = \"minus\"\n"
    ));
    compare(&s, Constant(0.9), walls_of(&s), 10_000);
}

/// Gravity (PHYSICS.md §6.3) on an elastic floor with a thermal ceiling and two bath
/// lines between them: parabolic flights, quadratic cell, line and wall crossings, pair
/// predictions from a common time; and an inclined chute (gravity with a component
/// along the periodic x axis). 10⁴ events each, bit for bit.
#[test]
fn gravity_matches_the_reference() {
    let s = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"thermal\", temperature = 2.0 }}\n\
         [gravity]\ng = [0.0, -0.3]\n[baths]\n[[baths.line]]\nz = 12.0\ntemperature = 3.0\n[[baths.line]]\nz = 24.0\ntemperature = 1.0\n"
    ));
    let g = Gravity {
        g: s.gravity.unwrap(),
    };
    compare_in(&s, Constant(0.9), g, walls_of(&s), 10_000);
    let chute = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.2, -0.3]\n"
    ));
    let g = Gravity {
        g: chute.gravity.unwrap(),
    };
    compare_in(&chute, Constant(0.9), g, walls_of(&chute), 10_000);
}

/// Inelastic disks on an inelastic floor under gravity come to rest after infinitely
/// many bounces in a finite time: without a TC model for walls the watchdog ends the run
/// with an error that names the disk, never a hang.
#[test]
fn an_inelastic_floor_under_gravity_ends_with_the_disk_named() {
    let s = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"hard\", restitution = 0.9 }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.0, -0.3]\n\
         [run]\ncollisions = 10000000\n"
    ));
    let err = run_scene(&s, RunOptions::default(), &mut Control::none())
        .expect_err("the bouncing disks must come to rest and end the run");
    let m = err.to_string();
    assert!(m.contains("disk ") && m.contains("met a wall"), "{m}");
}

/// Under gravity between elastic walls the energy budget (kinetic energy, the work of
/// gravity booked at every move) closes to round-off, the floor carries the weight of
/// the gas (floor minus ceiling pressure = N m g / l_x, in any state), and a restart is
/// bit-identical (the work is part of the state).
#[test]
fn gravity_books_its_work_and_the_floor_carries_the_weight() {
    let s = scene(
        "version = 1\nseed = 4\n[box]\nlx = 60.0\nly = 60.0\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 200\n\
         [walls.z]\nlow = { kind = \"hard\" }\nhigh = { kind = \"hard\" }\n[gravity]\ng = [0.0, -0.05]\n\
         [run]\nwarmup_collisions = 50000\ncollisions = 400000\n[profiles]\nslices = 10\n",
    );
    let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let e = &out.summary.energy;
    assert!(e.field_work > 1.0, "{e:?}");
    assert!(e.relative_residual < 1e-12, "{e:?}");
    let w = &out.summary.pressure.walls;
    let d = granular_edmd::observe::stats::MeanSe {
        mean: w[0].pressure.mean - w[1].pressure.mean,
        se: w[0].pressure.se.hypot(w[1].pressure.se),
    };
    let weight = 200.0 * 0.05 / 60.0;
    // 4.5 SE: two-sided false-alarm rate 7e-6.
    assert!(
        (d.mean - weight).abs() <= 4.5 * d.se,
        "floor − ceiling {d:?}, weight per length {weight}"
    );
    let rest = stop_and_resume(&s, 200_000, "gravity");
    assert_eq!(out.final_particles, rest.final_particles);
    assert_eq!(
        e.field_work.to_bits(),
        rest.summary.energy.field_work.to_bits()
    );
}

/// Walls on both axes (corners): elastic hard walls along x, thermal along z.
#[test]
fn walls_on_both_axes_match_the_reference() {
    let s = scene(&format!(
        "{MIXTURE}[walls.x]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n\
         [walls.z]\nlow = {{ kind = \"thermal\", temperature = 1.0 }}\nhigh = {{ kind = \"thermal\", temperature = 0.5 }}\n"
    ));
    compare(&s, Constant(0.9), walls_of(&s), 10_000);
}

/// A run between walls: its energy budget closes to round-off (bath, wall and collision
/// terms), and a restart from a checkpoint is bit-identical (the walls' random stream
/// is part of the state).
#[test]
fn a_walled_run_closes_its_energy_budget_and_restarts_bit_identically() {
    let s = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"thermal\", temperature = 3.0 }}\nhigh = {{ kind = \"hard\", restitution = 0.7 }}\n\
         [baths]\n[[baths.line]]\nz = 18.0\ntemperature = 2.0\n[run]\nwarmup_collisions = 10000\ncollisions = 60000\n"
    ));
    let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let e = &out.summary.energy;
    assert!(e.wall_input != 0.0 && e.bath_input != 0.0);
    assert!(e.relative_residual < 1e-12, "{e:?}");
    assert_eq!(out.summary.pressure.walls.len(), 2);
    // Stop half-way, checkpoint, resume: the same end state as the straight run.
    let rest = stop_and_resume(&s, 30_000, "walls");
    assert_eq!(out.final_particles, rest.final_particles);
    assert_eq!(
        out.summary.energy.wall_input.to_bits(),
        rest.summary.energy.wall_input.to_bits()
    );
}

/// The Knudsen check of the validation suite (`edmd validate`, and shortened in the
/// quick suite of `tests/validation.rs`, where the correct walls pass it) fails for a
/// thermal wall that draws the normal speed from a half-normal, at the quick length.
#[test]
fn the_knudsen_check_catches_the_half_normal_mistake() {
    let s = knudsen_scene(1.0, 4.0, KNUDSEN_SEED);
    let bad = Tampered::new(scene_walls(&s), Broken::HalfNormal, s.box_l[1], [1.0, 4.0]);
    let c = knudsen_check(1.0, 4.0, bad, Size::quick().knudsen_time, KNUDSEN_SEED);
    assert!(!c.pass, "the half-normal wall must fail: {c:?}");
    let good = knudsen_check(
        1.0,
        4.0,
        scene_walls(&s),
        Size::quick().knudsen_time,
        KNUDSEN_SEED,
    );
    assert!(good.pass, "{good:?}");
    // It leaves the gas below √(T1 T2).
    assert!(c.measured < good.measured);
}

/// How a [`Tampered`] wall is broken.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Broken {
    /// Never predicts a contact: disks pass through.
    Leaky,
    /// Predicts contacts but leaves the velocity as it was: zero-time contacts.
    Sticky,
    /// Thermal walls with a half-normal normal speed.
    HalfNormal,
}

/// Walls broken on purpose, around the crate's own.
#[derive(Clone, Debug)]
struct Tampered {
    inner: Walls,
    broken: Broken,
    ly: f64,
    t: [f64; 2],
    rng: rand_chacha::ChaCha8Rng,
}

impl Tampered {
    fn new(inner: Walls, broken: Broken, ly: f64, t: [f64; 2]) -> Self {
        use rand::SeedableRng;
        Tampered {
            inner,
            broken,
            ly,
            t,
            rng: rand_chacha::ChaCha8Rng::seed_from_u64(9),
        }
    }

    /// A thermal wall that draws the normal speed from a half-normal instead of the
    /// flux-weighted density (the classic mistake), at `t[0]` (floor) and `t[1]`.
    fn half_normal(&mut self, mass: f64, q: &mut Particle) -> BoundaryContact {
        use rand::Rng;
        let ly = self.ly;
        let t = self.t;
        let rng = &mut self.rng;
        let mut u = || 1.0 - (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let g = |a: f64, b: f64| (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos();
        let low = q.v[1] < 0.0;
        let s = (t[usize::from(!low)] / mass).sqrt();
        let (a, b, c, d) = (u(), u(), u(), u());
        let before = q.v;
        q.x[1] = if low { q.radius } else { ly - q.radius };
        let vn = s * g(a, b).abs();
        q.v = [s * g(c, d), if low { vn } else { -vn }];
        let e = |v: [f64; 2]| 0.5 * mass * (v[0] * v[0] + v[1] * v[1]);
        BoundaryContact {
            energy: e(q.v) - e(before),
            impulse: [mass * (q.v[0] - before[0]), mass * (q.v[1] - before[1])],
            wall: if low { 2 } else { 3 },
        }
    }
}

impl Boundary for Tampered {
    const CONTACTS: bool = true;
    fn periodic(&self, axis: usize) -> bool {
        Boundary::<2>::periodic(&self.inner, axis)
    }
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64 {
        Boundary::<2>::image_shift(&self.inner, axis, d, l)
    }
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        Boundary::<2>::wrap(&self.inner, axis, x, l)
    }
    fn contact_time<F: Flight>(&self, i: usize, q: &Particle, flight: &F) -> f64 {
        if self.broken == Broken::Leaky {
            f64::INFINITY
        } else {
            self.inner.contact_time(i, q, flight)
        }
    }
    fn contact<F: Flight>(
        &mut self,
        _i: usize,
        mass: f64,
        q: &mut Particle,
        _flight: &F,
    ) -> Option<BoundaryContact> {
        Some(match self.broken {
            Broken::HalfNormal => self.half_normal(mass, q),
            _ => BoundaryContact::default(),
        })
    }
    fn violation(&self, x: [f64; 2], radius: f64, t: f64, tol: f64) -> Option<String> {
        self.inner.violation(x, radius, t, tol)
    }
}

/// Runs the mixture between tampered hard walls with `checker` until it fails; the
/// error message.
fn tampered_run(broken: Broken, checker: Checker) -> String {
    let s = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n"
    ));
    let fx = Effects {
        rule: Elastic,
        baths: NoBaths,
        flight: Ballistic,
        boundary: Tampered::new(walls_of(&s), broken, s.box_l[1], [1.0, 1.0]),
    };
    let mut e = Engine::new(build_system_with(&s, fx).unwrap(), checker);
    // The pressure observer beside it sees every wall event, as in a run.
    let mut p = Pressure::new(s.box_l, 4, vec![1.0, 8.0], vec![60, 8], 0.0, 1.0);
    e.run(
        Stop {
            collisions: 100_000,
            time: None,
        },
        &mut Both(&mut NoObserver, &mut p),
        &mut Control::none(),
    )
    .expect_err("a tampered wall must end the run")
    .to_string()
}

#[test]
fn the_checker_catches_a_missed_wall_contact_and_the_watchdog_a_sticking_disk() {
    let err = tampered_run(Broken::Leaky, Checker::Local);
    assert!(err.contains("beyond a wall"), "{err}");
    // A wall rule that leaves the disk moving into the wall: zero-time contacts, ended
    // by the watchdog (checker off) with the disk's name, not a hang.
    let err = tampered_run(Broken::Sticky, Checker::Off);
    assert!(
        err.contains("times in a row without time advancing"),
        "{err}"
    );
}

/// The barometric fractions the gravity check compares with: they sum to one over the
/// slices, vanish outside the centres' range, and become uniform as g → 0.
#[test]
fn barometric_fractions_are_normalised() {
    use granular_edmd::studies::validate::barometric_fraction;
    let sum: f64 = (0..20)
        .map(|k| {
            barometric_fraction(
                5.0 * k as f64,
                5.0 * (k + 1) as f64,
                1.0,
                100.0,
                1.0,
                0.05,
                1.0,
            )
        })
        .sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
    assert_eq!(
        barometric_fraction(0.0, 0.9, 1.0, 100.0, 1.0, 0.05, 1.0),
        0.0
    );
    let f = barometric_fraction(10.0, 20.0, 1.0, 100.0, 1.0, 1e-12, 1.0);
    assert!((f - 10.0 / 98.0).abs() < 1e-9, "{f}");
}

/// The barometric check fails for gravity applied twice (the flight's acceleration
/// doubled against the theory's), at the quick length; the right flight passes it.
#[test]
fn the_barometric_check_catches_gravity_applied_twice() {
    use granular_edmd::studies::validate::barometric_checks;
    let t = Size::quick().knudsen_time;
    let good = barometric_checks(Gravity { g: [0.0, -0.05] }, t);
    assert!(good[0].pass, "{:?}", good[0]);
    let bad = barometric_checks(Gravity { g: [0.0, -0.1] }, t);
    assert!(
        !bad[0].pass,
        "gravity applied twice must fail: {:?}",
        bad[0]
    );
}

/// Vibrating walls (PHYSICS.md §6.2): a vibrating inelastic floor under gravity, a
/// faster vibrating ceiling and a bath line between them, and vibrating walls on both
/// axes without gravity; 10⁴ events each, bit for bit, full state check after each
/// (a disk found beyond the face at its current phase is a missed contact).
#[test]
fn vibrating_walls_match_the_reference() {
    let s = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"vibrating\", amplitude = 0.5, frequency = 0.5, restitution = 0.9 }}\n\
         high = {{ kind = \"vibrating\", amplitude = 0.3, frequency = 2.0, phase = 1.0 }}\n\
         [gravity]\ng = [0.0, -0.3]\n[baths]\n[[baths.line]]\nz = 18.0\ntemperature = 2.0\n"
    ));
    let g = Gravity {
        g: s.gravity.unwrap(),
    };
    compare_in(&s, Constant(0.9), g, walls_of(&s), 10_000);
    let both = scene(&format!(
        "{MIXTURE}[walls.x]\nlow = {{ kind = \"vibrating\", amplitude = 1.0, frequency = 0.05 }}\nhigh = {{ kind = \"hard\" }}\n\
         [walls.z]\nlow = {{ kind = \"vibrating\", amplitude = 0.02, frequency = 20.0 }}\nhigh = {{ kind = \"thermal\", temperature = 1.0 }}\n"
    ));
    compare(&both, Constant(0.9), walls_of(&both), 10_000);
}

/// A vibrated bed: the energy the moving floor gives is booked at every contact, so the
/// budget (kinetic energy, the floor's input, gravity's work, the collisional loss)
/// closes to round-off; the floor gives energy on balance; a restart is bit-identical
/// (the face's phase, carried across time rebasing, is part of the state).
#[test]
fn a_vibrated_bed_closes_its_energy_budget_and_restarts_bit_identically() {
    let s = scene(&format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"vibrating\", amplitude = 0.4, frequency = 0.8, phase = 0.3 }}\nhigh = {{ kind = \"hard\" }}\n\
         [gravity]\ng = [0.0, -0.1]\n[run]\nwarmup_collisions = 10000\ncollisions = 60000\n"
    ));
    let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let e = &out.summary.energy;
    assert!(
        e.wall_input > 0.0,
        "the vibrating floor must feed the gas: {e:?}"
    );
    assert!(e.field_work.abs() > 0.0 && e.collision_loss > 0.0, "{e:?}");
    assert!(e.relative_residual < 1e-12, "{e:?}");
    let rest = stop_and_resume(&s, 30_000, "vibrating");
    assert_eq!(out.final_particles, rest.final_particles);
    assert_eq!(
        e.wall_input.to_bits(),
        rest.summary.energy.wall_input.to_bits()
    );
}

/// The TC model applied to wall contacts: the inelastic floor under gravity that ends
/// in the watchdog's error without it (above) runs to its end with it, the contacts it
/// made elastic counted.
#[test]
fn the_tc_model_keeps_disks_on_an_inelastic_floor_hopping() {
    let text = format!(
        "{MIXTURE}[walls.z]\nlow = {{ kind = \"hard\", restitution = 0.9 }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.0, -0.3]\n\
         [run]\ncollisions = 300000\n"
    )
    .replace("restitution = 0.9\n[walls", "restitution = 0.9\ntc = 1e-4\n[walls");
    let s = scene(&text);
    assert_eq!(s.tc, Some(1e-4));
    let out = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    assert!(out.summary.energy.relative_residual < 1e-10);
    assert!(
        out.summary.wall_contacts > 100_000,
        "{}",
        out.summary.wall_contacts
    );
    assert!(out.summary.tc_elastic_walls > 0);
    // The pair rule's TC model alone does not save it: the walls need their own.
    let fx = Effects {
        rule: granular_edmd::effects::Tc::new(0.9, 1e-4, s.n()),
        baths: NoBaths,
        flight: Gravity {
            g: s.gravity.unwrap(),
        },
        boundary: walls_of(&s),
    };
    let mut e = Engine::new(build_system_with(&s, fx).unwrap(), Checker::Off);
    let err = e
        .run(
            Stop {
                collisions: 300_000,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .expect_err("without the walls' TC model the disks come to rest");
    assert!(err.to_string().contains("met a wall"), "{err}");
}

/// A vibrating floor whose rule forgets the wall's speed (a plain reflection at the
/// moving face): the deliberately broken rule.
#[derive(Clone, Debug)]
struct StillRule(Walls);

impl Boundary for StillRule {
    const CONTACTS: bool = true;
    fn periodic(&self, axis: usize) -> bool {
        Boundary::<2>::periodic(&self.0, axis)
    }
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64 {
        Boundary::<2>::image_shift(&self.0, axis, d, l)
    }
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        Boundary::<2>::wrap(&self.0, axis, x, l)
    }
    fn contact_time<F: Flight>(&self, i: usize, q: &Particle, flight: &F) -> f64 {
        self.0.contact_time(i, q, flight)
    }
    fn contact<F: Flight>(
        &mut self,
        i: usize,
        mass: f64,
        q: &mut Particle,
        flight: &F,
    ) -> Option<BoundaryContact> {
        let before = q.v;
        let mut hit = self.0.contact(i, mass, q, flight)?;
        if hit.wall == 2 {
            q.v[1] = -before[1];
            hit.energy = 0.0;
            hit.impulse = [0.0, mass * (q.v[1] - before[1])];
        }
        Some(hit)
    }
    fn violation(&self, x: [f64; 2], radius: f64, t: f64, tol: f64) -> Option<String> {
        self.0.violation(x, radius, t, tol)
    }
}

/// The dilute energy-input check of the validation suite (passing there, and in the
/// quick suite, for the correct rule) fails for a vibrating floor whose rule forgets
/// the wall's speed, at the quick length.
#[test]
fn the_energy_input_check_catches_a_rule_that_forgets_the_wall_speed() {
    use granular_edmd::studies::validate::{
        VIBRATION_SEED, vibrating_input_check, vibrating_input_scene,
    };
    let s = vibrating_input_scene(VIBRATION_SEED);
    let time = Size::quick().knudsen_time;
    let bad = vibrating_input_check(StillRule(scene_walls(&s)), time, VIBRATION_SEED);
    assert!(
        !bad.pass,
        "a rule without the wall speed must fail: {bad:?}"
    );
    let good = vibrating_input_check(scene_walls(&s), time, VIBRATION_SEED);
    assert!(good.pass, "{good:?}");
}

/// One disk in a 20 × 20 box between hard walls along z, with `gravity`, the disk put
/// at `x`, `v`; an engine with the full state check after every event.
fn one_disk(gravity: &str, x: [f64; 2], v: [f64; 2]) -> Engine<Elastic, NoBaths, Gravity, Walls> {
    let s = scene(&format!(
        "version = 1\nseed = 2\n[box]\nlx = 20.0\nly = 20.0\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 1\n\
         [walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = {gravity}\n"
    ));
    let fx = Effects {
        rule: Elastic,
        baths: NoBaths,
        flight: Gravity {
            g: s.gravity.unwrap(),
        },
        boundary: walls_of(&s),
    };
    let mut sys = build_system_with(&s, fx).unwrap();
    sys.p[0].x = x;
    sys.p[0].v = v;
    Engine::new(sys, Checker::Full)
}

/// Hard cases at fixed walls (PHYSICS.md §6.1, §6.3): a disk grazing the floor (at
/// contact, moving along it, no gravity) never touches it; g = 0 exactly is free flight;
/// a very large g (10⁵ times the scenes') keeps an elastic bouncer's energy; a disk at
/// rest on the floor under gravity (a lasting contact) ends the run with an error naming
/// it, never a hang.
#[test]
fn hard_cases_at_fixed_walls() {
    let run = |e: &mut Engine<Elastic, NoBaths, Gravity, Walls>, n: usize| {
        let mut log = EventLog::default();
        for _ in 0..n {
            e.step(&mut log)?;
        }
        Ok::<_, granular_edmd::error::RunError>(log)
    };
    // Grazing: at contact distance, moving along the floor, no field.
    let mut e = one_disk("[0.0, 0.0]", [5.0, 1.0], [1.0, 0.0]);
    let log = run(&mut e, 2000).unwrap();
    assert!(
        !log.events
            .iter()
            .any(|e| matches!(e, Physical::Boundary { .. })),
        "a grazing disk must not touch the floor"
    );
    // Very large g: an elastic bouncer keeps kinetic plus potential energy.
    let mut e = one_disk("[0.0, -2000.0]", [5.0, 10.0], [0.3, 0.0]);
    let e0 = 2000.0 * 10.0 + 0.5 * 0.09;
    run(&mut e, 20_000).unwrap();
    let q = e.sys.p[0];
    let x = granular_edmd::core::seams::position_at(&e.sys.flight, &q, e.now);
    let v = granular_edmd::core::seams::velocity_at(&e.sys.flight, &q, e.now);
    let e1 = 2000.0 * x[1] + 0.5 * (v[0] * v[0] + v[1] * v[1]);
    assert!((e1 / e0 - 1.0).abs() < 1e-9, "{e0} → {e1}");
    // At rest on the floor under gravity.
    let mut e = one_disk("[0.0, -0.5]", [5.0, 1.0], [0.0, 0.0]);
    let err = run(&mut e, 100_000).expect_err("a disk at rest on the floor cannot be held");
    let m = err.to_string();
    assert!(m.contains("disk 0") && m.contains("met a wall"), "{m}");
}

/// The contact theorem of the validation suite (passing there and in the quick suite for
/// elastic walls) fails when the walls take energy (restitution 0.95: the equilibrium the
/// theorem needs is gone, the gas cools at the walls), at the quick length.
#[test]
fn the_contact_theorem_fails_for_walls_that_take_energy() {
    use granular_edmd::studies::validate::contact_theorem_checks_with;
    let c = contact_theorem_checks_with(0.2, Size::quick().wall_collisions / 2, 0.95);
    assert!(
        c.iter().any(|c| !c.pass),
        "inelastic walls must fail the contact theorem: {c:?}"
    );
}

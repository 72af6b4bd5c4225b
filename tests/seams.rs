//! The seams carry effects the core does not know: a boundary and a pair rule defined
//! here, outside the crate, plug into the fast engine and the reference engine without
//! a change to either event loop, and the two agree event by event, bit for bit.

use crate::common;

use common::same_event;
use granular_edmd::core::engine::{Engine, NoObserver, Physical};
use granular_edmd::core::kinematics;
use granular_edmd::core::reference::Reference;
use granular_edmd::core::seams::{Contact, PairOutcome};
use granular_edmd::core::system::{Particle, System};
use granular_edmd::effects::{
    Ballistic, Boundary, BoundaryContact, Constant, Flight, NoBaths, PairRule,
};
use granular_edmd::io::scene::{Checker, Scene};
use granular_edmd::observe::EventLog;
use granular_edmd::run::init::initial_particles;

/// Two elastic flat walls at `y = 0` and `y = ly` (a disk touches one when its centre is
/// a radius away); periodic along x.
#[derive(Clone, Debug)]
struct HardWalls {
    ly: f64,
    /// Normal speed after a contact over the speed before (1: elastic; anything else is a
    /// deliberately broken rule that books no energy).
    gain: f64,
}

impl Boundary for HardWalls {
    const CONTACTS: bool = true;
    fn periodic(&self, axis: usize) -> bool {
        axis == 0
    }
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64 {
        if axis == 0 {
            kinematics::image_shift(d, l)
        } else {
            0.0
        }
    }
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        if axis == 0 { kinematics::wrap(x, l) } else { x }
    }
    fn contact_time<F: Flight>(&self, _i: usize, q: &Particle, flight: &F) -> f64 {
        let (dt, _) = flight.exit_time(1, q.v[1], q.x[1] - q.radius, self.ly - q.radius - q.x[1]);
        q.t + dt
    }
    fn contact<F: Flight>(
        &mut self,
        _i: usize,
        mass: f64,
        q: &mut Particle,
        _flight: &F,
    ) -> Option<BoundaryContact> {
        q.x[1] = if q.v[1] < 0.0 {
            q.radius
        } else {
            self.ly - q.radius
        };
        let impulse = [0.0, -(1.0 + self.gain) * mass * q.v[1]];
        q.v[1] *= -self.gain;
        Some(BoundaryContact {
            energy: 0.0,
            impulse,
            wall: if impulse[1] > 0.0 { 2 } else { 3 },
        })
    }
}

/// Constant restitution through its own `collide`, counting the collisions it was
/// handed: the engine must go through the hook (rough disks will).
#[derive(Clone, Debug)]
struct Counting {
    r: f64,
    handed: u64,
}

impl PairRule for Counting {
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        panic!("the engine must call collide, not restitution");
    }
    fn collide(&mut self, c: &Contact) -> PairOutcome {
        self.handed += 1;
        let o = kinematics::collide(c.va, c.vb, c.ma, c.mb, c.n, self.r);
        PairOutcome {
            v1: o.v1,
            v2: o.v2,
            vn: o.vn,
            energy_loss: o.energy_loss,
            r: self.r,
        }
    }
}

/// 50 small and 6 large disks placed in a periodic 30 × 28 box, then moved up by 1 into
/// a 30 × 30 box between walls: every disk is clear of both walls and of every other.
fn walled(rule_r: f64) -> System<Counting, NoBaths, Ballistic, HardWalls> {
    let text = r#"
version = 1
seed = 17
[box]
lx = 30.0
ly = 28.0
[[species]]
name = "small"
radius = 1.0
count = 50
[[species]]
name = "large"
radius = 2.0
count = 6
"#;
    let scene = Scene::from_toml(text, "walls").unwrap();
    let mut p = initial_particles(&scene).unwrap();
    for q in &mut p {
        q.x[1] += 2.0;
    }
    let mass = scene.species.iter().map(|s| s.mass).collect();
    System::with_flight(
        p,
        [30.0, 32.0],
        mass,
        Counting {
            r: rule_r,
            handed: 0,
        },
        NoBaths,
        Ballistic,
        HardWalls {
            ly: 32.0,
            gain: 1.0,
        },
    )
}

/// Walls and a rule defined in this file: the fast engine (full state check after every
/// event) and the reference engine process the same 10⁴ events, bit for bit; the disks
/// stay between the walls; the rule was handed every collision.
#[test]
fn a_boundary_and_a_pair_rule_from_outside_match_the_reference() {
    let sys = walled(0.95);
    let mut reference = Reference::new(sys.clone());
    let mut fast = Engine::new(sys, Checker::Full);
    fast.rebase_every = 997;
    reference.rebase_every = 997;
    let mut log = EventLog::default();
    while log.events.len() < 10_000 {
        fast.step(&mut log).unwrap();
    }
    let walls = log
        .events
        .iter()
        .filter(|e| matches!(e, Physical::Boundary { .. }))
        .count();
    assert!(walls > 500, "only {walls} wall contacts in 10^4 events");
    for (n, e) in log.events.iter().enumerate() {
        let r = reference.step(&mut NoObserver).unwrap().expect("an event");
        assert!(same_event(e, &r), "event {n}: fast {e:?}, reference {r:?}");
    }
    assert_eq!(fast.sys.p, reference.sys.p);
    assert_eq!(fast.sys.rule.handed, fast.sys.tally.collisions);
    assert_eq!(fast.sys.tally.boundary_contacts as usize, walls);
    for q in &fast.sys.p {
        assert!(q.x[1] >= q.radius && q.x[1] <= 32.0 - q.radius, "{q:?}");
    }
}

/// Relative change of the kinetic energy of elastic disks between the walls over 10⁵
/// collisions.
fn energy_drift(walls: HardWalls) -> f64 {
    let s = walled(1.0);
    let sys = System::with_flight(s.p, s.l, s.mass, Constant(1.0), NoBaths, Ballistic, walls);
    let e0 = sys.kinetic_energy();
    let mut fast = Engine::new(sys, Checker::Local);
    let mut k = 0;
    while fast.sys.tally.collisions < 100_000 {
        fast.step(&mut NoObserver).unwrap();
        k += 1;
        assert!(k < 10_000_000, "no progress");
    }
    assert!(fast.sys.tally.boundary_contacts > 1000);
    (fast.sys.kinetic_energy() - e0).abs() / e0
}

/// Elastic disks between elastic walls keep their kinetic energy to round-off (the walls
/// inject nothing; 1e-11 is far above the round-off walk of 10⁵ collisions, ~1e-14). The
/// same check fails for walls that return 1.001 of the normal speed.
#[test]
fn elastic_walls_keep_the_energy_and_a_broken_wall_is_caught() {
    let good = energy_drift(HardWalls {
        ly: 32.0,
        gain: 1.0,
    });
    assert!(good < 1e-11, "energy drift {good:e} between elastic walls");
    let broken = energy_drift(HardWalls {
        ly: 32.0,
        gain: 1.001,
    });
    assert!(
        broken > 1e-3,
        "a wall that gains energy went unnoticed: {broken:e}"
    );
}

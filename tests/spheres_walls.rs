//! Spheres at walls: the fast engine against the reference engine with walls along x
//! and z under gravity and with walls on all three axes, and the validation's wall
//! checks of spheres failing for broken walls and a wrong field.

use super::spheres::{fast_against_reference, sphere_gas};

/// The fast engine against the reference engine with walls and gravity in 3D: hard walls
/// along x, a hard floor and a thermal ceiling along z (two tangential components
/// drawn), g = (0, 0, −0.1), r = 0.9: event by event and bit for bit on the 27-sphere
/// gas, and the energy budget closing with the walls' input and gravity's work.
#[test]
fn the_fast_engine_matches_the_reference_with_walls_and_gravity() {
    use granular_edmd::core::seams::NoBaths;
    use granular_edmd::core::system::System;
    use granular_edmd::effects::{Constant, Gravity, Wall, WallPair, Walls, walls_rng};
    let (p, l) = sphere_gas();
    let hard = Wall::Hard { restitution: 1.0 };
    let walls = Walls::new(
        [
            Some(WallPair {
                low: hard,
                high: hard,
            }),
            Some(WallPair {
                low: hard,
                high: Wall::Thermal { temperature: 2.0 },
            }),
        ],
        [l[0], l[2]],
        walls_rng(4),
    );
    let g = Gravity {
        g: [0.0, 0.0, -0.1],
    };
    let sys: System<Constant, NoBaths, Gravity<3>, Walls, 3> =
        System::with_flight(p, l, vec![1.0], Constant(0.9), NoBaths, g, walls);
    let (fast, _) = fast_against_reference(sys, 3000);
    assert!(
        fast.sys.tally.boundary_contacts > 100,
        "{}",
        fast.sys.tally.boundary_contacts
    );
    fast.check_all().unwrap();
}

/// The fast engine against the reference engine in a closed box: hard walls along x,
/// thermal walls along y (each contact draws the normal speed flux-weighted and the x
/// and z components Gaussian) and a vibrating floor under a hard ceiling along z,
/// under gravity: event by event and bit for bit on the 27-sphere gas; every wall is met.
#[test]
fn the_fast_engine_matches_the_reference_with_walls_on_all_three_axes() {
    use granular_edmd::core::seams::NoBaths;
    use granular_edmd::core::system::System;
    use granular_edmd::effects::{Constant, Gravity, Wall, WallPair, Walls, walls_rng};
    let (p, l) = sphere_gas();
    let hard = Wall::Hard { restitution: 1.0 };
    let pair = |low, high| Some(WallPair { low, high });
    let floor = Wall::Vibrating {
        amplitude: 0.2,
        frequency: 0.3,
        phase: 0.0,
        restitution: 0.9,
    };
    let walls = Walls::new(
        [pair(hard, hard), pair(floor, hard)],
        [l[0], l[2]],
        walls_rng(4),
    )
    .with_y(
        pair(
            Wall::Thermal { temperature: 1.0 },
            Wall::Thermal { temperature: 3.0 },
        ),
        l[1],
    );
    let g = Gravity {
        g: [0.0, 0.0, -0.1],
    };
    let sys: System<Constant, NoBaths, Gravity<3>, Walls, 3> =
        System::with_flight(p, l, vec![1.0], Constant(0.9), NoBaths, g, walls);
    let (fast, _) = fast_against_reference(sys, 4000);
    assert!(fast.sys.tally.boundary_contacts > 200);
    fast.check_all().unwrap();
    // Every sphere stays inside along y.
    assert!(
        fast.sys
            .p
            .iter()
            .all(|q| q.x[1] >= q.radius - 1e-9 && q.x[1] <= l[1] - q.radius + 1e-9)
    );
}

/// The Knudsen check of spheres fails for the disks' thermal wall carried into 3D (it
/// draws one tangential component and leaves `v_y` as it was), and the barometric
/// check fails for a field 20 % too strong; the correct walls and field pass (the
/// quick validation suite runs them too).
#[test]
fn the_sphere_wall_checks_catch_a_missing_tangential_draw_and_a_wrong_field() {
    use granular_edmd::effects::{Gravity, Walls, walls_rng};
    use granular_edmd::studies::validate::{
        Size, barometric_checks3, knudsen_checks_with, knudsen_scene3,
    };
    let s = knudsen_scene3(1.0, 4.0);
    let walls = Walls::new(s.walls, s.box_l, walls_rng(s.seed));
    let [total, y] = knudsen_checks_with(1.0, 4.0, OneTangent(walls), Size::quick());
    assert!(!y.pass, "{y:?}");
    assert!(y.measured < 0.7, "{y:?}");
    assert!(!total.pass, "{total:?}");
    let wrong = barometric_checks3(
        Gravity {
            g: [0.0, 0.0, -0.06],
        },
        Size::quick().knudsen_time,
    );
    assert!(!wrong[0].pass, "{:?}", wrong[0]);
}

// The boundary seam in three dimensions (the calls below name it to pick `D = 3`).
use granular_edmd::core::seams::Boundary;
/// Walls that keep `v_y` through every contact: the 2D thermal wall's one tangential
/// component, the mistake a 3D port can make.
#[derive(Clone, Debug)]
struct OneTangent(granular_edmd::effects::Walls);

impl Boundary<3> for OneTangent {
    const CONTACTS: bool = true;
    fn periodic(&self, axis: usize) -> bool {
        <granular_edmd::effects::Walls as Boundary<3>>::periodic(&self.0, axis)
    }
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64 {
        <granular_edmd::effects::Walls as Boundary<3>>::image_shift(&self.0, axis, d, l)
    }
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64 {
        <granular_edmd::effects::Walls as Boundary<3>>::wrap(&self.0, axis, x, l)
    }
    fn contact_time<F: granular_edmd::core::seams::Flight<3>>(
        &self,
        i: usize,
        q: &granular_edmd::core::system::Particle<3>,
        flight: &F,
    ) -> f64 {
        <granular_edmd::effects::Walls as Boundary<3>>::contact_time(&self.0, i, q, flight)
    }
    fn contact<F: granular_edmd::core::seams::Flight<3>>(
        &mut self,
        i: usize,
        mass: f64,
        q: &mut granular_edmd::core::system::Particle<3>,
        flight: &F,
    ) -> Option<granular_edmd::core::seams::BoundaryContact<3>> {
        let vy = q.v[1];
        let mut c = <granular_edmd::effects::Walls as Boundary<3>>::contact(
            &mut self.0,
            i,
            mass,
            q,
            flight,
        )?;
        c.energy += 0.5 * mass * (vy * vy - q.v[1] * q.v[1]);
        c.impulse[1] += mass * (vy - q.v[1]);
        q.v[1] = vy;
        Some(c)
    }
    fn violation(&self, x: [f64; 3], radius: f64, t: f64, tol: f64) -> Option<String> {
        <granular_edmd::effects::Walls as Boundary<3>>::violation(&self.0, x, radius, t, tol)
    }
}

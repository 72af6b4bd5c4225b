//! Walls for spheres (PHYSICS-3D.md §4): the Knudsen gas between thermal walls, whose
//! re-emission draws both tangential components.

use super::spheres::{sphere_engine_with, sphere_text};
use super::*;
use crate::core::seams::Boundary;
use crate::effects::{Ballistic, Walls, walls_rng};
use crate::run::Effects;
use crate::theory::spheres as th3;

const G: &str = "spheres";

/// Renewal-reward averages over the flights between the z walls of an ideal gas: each
/// flight from a wall contact to the next has duration `τ = (l_z − 2a)/|v_z|` and
/// energy known when it starts, so `Σ E τ / Σ τ` over the flights that start in the
/// window is exact in expectation (the disks' `FlightEnergy`); here per component,
/// `½ m v_a²`, in 16 groups of spheres (`i mod 16`) for the SE.
struct WallFlights {
    start: f64,
    lz: f64,
    /// Per group: `Σ ½ m v_a² τ` for a = x, y, z, and `Σ τ`.
    sums: Vec<([f64; 3], f64)>,
}

impl crate::core::engine::Observer<3> for WallFlights {
    fn on_physical(
        &mut self,
        e: crate::core::engine::Physical<3>,
        p: &[crate::core::system::Particle<3>],
    ) {
        if let crate::core::engine::Physical::Boundary { i, t, .. } = e
            && t >= self.start
        {
            let q = &p[i];
            let vn = q.v[2].abs();
            if vn > 0.0 {
                let tau = (self.lz - 2.0 * q.radius) / vn;
                let g = &mut self.sums[i % 16];
                for a in 0..3 {
                    g.0[a] += 0.5 * q.mass * q.v[a] * q.v[a] * tau;
                }
                g.1 += tau;
            }
        }
    }
}

/// The Knudsen gas of spheres: 400 spheres without collisions between thermal walls
/// along z at `t1` (floor) and `t2` (ceiling), in a 30 × 30 × 40 box: the kinetic energy
/// per sphere is `(3/2)√(T1 T2)` and each component's share `√(T1 T2)/2`, the tangential
/// ones drawn by both walls (PHYSICS-3D.md §4). Returns the total's check and the y
/// component's (the second tangential component, which a disk's wall does not have).
pub fn knudsen_checks(t1: f64, t2: f64, size: Size) -> [Check; 2] {
    let s = knudsen_scene3(t1, t2);
    knudsen_checks_with(
        t1,
        t2,
        Walls::new(s.walls, s.box_l, walls_rng(s.seed)),
        size,
    )
}

/// The scene of [`knudsen_checks`] (seed 334).
pub fn knudsen_scene3(t1: f64, t2: f64) -> Scene {
    let text = sphere_text(
        &[(1.0, 1.0, 400)],
        30.0,
        Some(40.0),
        334,
        &format!(
            "[walls.z]\nlow = {{ kind = \"thermal\", temperature = {t1} }}\nhigh = {{ kind = \"thermal\", temperature = {t2} }}\n"
        ),
    );
    Scene::from_toml(&text, "knudsen-3d").expect("valid")
}

/// [`knudsen_checks`] with the given walls (the scene's own, or deliberately broken
/// ones).
pub fn knudsen_checks_with<W: Boundary<3>>(t1: f64, t2: f64, walls: W, size: Size) -> [Check; 2] {
    let s = knudsen_scene3(t1, t2);
    let mut e = sphere_engine_with(
        &s,
        Effects {
            rule: Ghost,
            baths: NoBaths,
            flight: Ballistic,
            boundary: walls,
        },
    );
    let stop = |t: f64| Stop {
        collisions: u64::MAX,
        time: Some(t),
    };
    let warm = size.knudsen_time / 10.0;
    e.run(stop(warm), &mut NoObserver, &mut Control::none())
        .expect("ideal gas runs do not fail");
    e.rebase_every = 0;
    let mut obs = WallFlights {
        start: e.now,
        lz: 40.0,
        sums: vec![([0.0; 3], 0.0); 16],
    };
    e.run(
        stop(warm + size.knudsen_time),
        &mut obs,
        &mut Control::none(),
    )
    .expect("ideal gas runs do not fail");
    let root = (t1 * t2).sqrt();
    let total: Vec<f64> = obs
        .sums
        .iter()
        .map(|g| g.0.iter().sum::<f64>() / g.1 / th3::knudsen_energy(t1, t2))
        .collect();
    let y: Vec<f64> = obs
        .sums
        .iter()
        .map(|g| g.0[1] / g.1 / (0.5 * root))
        .collect();
    let note = format!(
        "collisions off, 400 spheres, walls 40 apart, {} wall contacts over {} time units after {warm}; renewal-reward over the flights that start in the window, SE from 16 groups of spheres",
        e.sys.tally.boundary_contacts, size.knudsen_time
    );
    [
        check(
            G,
            &format!(
                "Knudsen gas of spheres, T2/T1 = {}: ⟨E⟩/((3/2)√(T1T2))",
                t2 / t1
            ),
            mean_se(&total),
            1.0,
            0.0,
            "exact for flux-weighted re-emission (PHYSICS-3D.md §4)",
            note.clone(),
        ),
        check(
            G,
            &format!(
                "Knudsen gas of spheres, T2/T1 = {}: ⟨m v_y²⟩/√(T1T2)",
                t2 / t1
            ),
            mean_se(&y),
            1.0,
            0.0,
            "exact: both walls draw the second tangential component (PHYSICS-3D.md §4)",
            note,
        ),
    ]
}

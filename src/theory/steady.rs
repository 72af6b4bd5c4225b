//! A scene's kinetic-theory prediction as `edmd theory` makes it: the scene read into the
//! periodic solver ([`super::periodic`]) and, for the paper's mixture, the larger species
//! as tracers ([`super::tracer`]); the result as a run's profile table.

use super::hydro::{Gas, Transport};
use super::hydro3::Transport3;
use super::kinetic::Source;
use super::periodic::{Line, PeriodicGas, Steady, at, at_nodes};
use super::tracer::Tracer;
use crate::io::scene::Scene;
use crate::observe::ProfileRow;

/// What the theory solves for a scene (disks; `G` = [`Transport3`] for spheres).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneTheory<G = Transport> {
    /// The host gas: the scene's only species, or the smaller of two.
    pub host: PeriodicGas<G>,
    /// Index of the host species in the scene.
    pub host_species: usize,
    /// The larger species of a two-species scene, as tracers: its index and itself.
    pub tracer: Option<(usize, Tracer)>,
}

/// Reads a scene into the solver: a periodic box of smooth disks without gravity, bath
/// lines, one species or two (the larger then taken as tracers in the smaller, PHYSICS.md
/// §9.2). A scene's TC model is not modelled: the theory takes `r` for every collision
/// (the TC model makes only collisions within `t_c` of a disk's last one elastic; the
/// caller says so). `measured` gives each line's power per unit length (in
/// the scene's line order); without it each line is modelled at its temperature.
///
/// # Errors
/// A sentence naming what the scene has that the theory does not take.
pub fn scene_theory(scene: &Scene, measured: Option<&[f64]>) -> Result<SceneTheory, String> {
    if scene.dimension == 3 {
        return Err("a sphere scene (dimension = 3) is read by scene_theory3".into());
    }
    if scene.species.iter().any(|s| !s.radii.is_empty()) {
        return Err(
            "the kinetic theory takes species of one size each (size distributions are not done)"
                .into(),
        );
    }
    if scene.species.len() > 2 {
        return Err(format!(
            "the kinetic theory takes one species or two (a host and tracers), the scene has {}",
            scene.species.len()
        ));
    }
    if scene.lines.is_empty() {
        return Err("the kinetic theory needs at least one bath line".into());
    }
    if scene.walls.iter().any(Option::is_some) || scene.gravity.is_some() || scene.rough.is_some() {
        return Err(
            "the kinetic theory takes a periodic box of smooth disks without gravity".into(),
        );
    }
    let lines = scene_lines(scene, measured)?;
    let host_species =
        if scene.species.len() == 2 && scene.species[1].radius < scene.species[0].radius {
            1
        } else {
            0
        };
    let sp = &scene.species[host_species];
    let tracer = (scene.species.len() == 2).then(|| {
        let k = 1 - host_species;
        let s = &scene.species[k];
        (
            k,
            Tracer {
                a: s.radius,
                m: s.mass,
                count: s.count as f64,
            },
        )
    });
    Ok(SceneTheory {
        host: PeriodicGas {
            gas: Transport {
                r: scene.restitution,
                sigma: 2.0 * sp.radius,
                m: sp.mass,
                modified: true,
            },
            n_disks: sp.count as f64,
            lx: scene.box_l[0],
            ly: scene.box_l[1],
            lines,
        },
        host_species,
        tracer,
    })
}

/// The scene's lines for the solver, each fed by its measured power or modelled at its
/// temperature.
fn scene_lines(scene: &Scene, measured: Option<&[f64]>) -> Result<Vec<Line>, String> {
    if let Some(w) = measured
        && w.len() != scene.lines.len()
    {
        return Err(format!(
            "the run lists {} line powers, the scene has {} lines",
            w.len(),
            scene.lines.len()
        ));
    }
    Ok(scene
        .lines
        .iter()
        .enumerate()
        .map(|(j, l)| Line {
            z: l.z,
            source: match measured {
                Some(w) => Source::Measured(w[j]),
                None => Source::Modelled {
                    t_line: l.temperature,
                },
            },
        })
        .collect())
}

/// Reads a sphere scene (`dimension = 3`) into the solver: a periodic box of smooth
/// spheres of one species and one size, without gravity, with bath planes; the 3D
/// Navier–Stokes transport of [`Transport3`] (PHYSICS-3D.md §6), the planes modelled
/// by the 3D crossing law or fed by `measured` powers per unit area. `lx` of the host
/// is the planes' area `l_x l_y`, `ly` the height `l_z`.
///
/// # Errors
/// A sentence naming what the scene has that the theory does not take.
pub fn scene_theory3(
    scene: &Scene,
    measured: Option<&[f64]>,
) -> Result<SceneTheory<Transport3>, String> {
    if scene.species.len() != 1 || !scene.species[0].radii.is_empty() {
        return Err(
            "the kinetic theory of spheres takes one species of one size (mixtures and size distributions are done for disks only)"
                .into(),
        );
    }
    if scene.lines.is_empty() {
        return Err("the kinetic theory needs at least one bath plane".into());
    }
    if scene.has_walls() || scene.gravity_vector::<3>().is_some() || scene.rough.is_some() {
        return Err(
            "the kinetic theory takes a periodic box of smooth spheres without gravity".into(),
        );
    }
    let lines = scene_lines(scene, measured)?;
    let sp = &scene.species[0];
    let [lx, ly, lz] = scene.sides::<3>();
    Ok(SceneTheory {
        host: PeriodicGas {
            gas: Transport3 {
                r: scene.restitution,
                sigma: 2.0 * sp.radius,
                m: sp.mass,
            },
            n_disks: sp.count as f64,
            lx: lx * ly,
            ly: lz,
            lines,
        },
        host_species: 0,
        tracer: None,
    })
}

/// The solution as a run's profile table: the scene's slices along z for each species in
/// the scene's order, density as the fraction of the species' disks per slice (point
/// values at the slice centres), `n_t = n T`; `p_zz` the solution's constant pressure;
/// SEs zero. `second` gives the other species' density and temperature on the nodes
/// (tracers or the mixture's large disks).
pub fn profile_rows<G: Gas>(
    scene: &Scene,
    th: &SceneTheory<G>,
    sol: &Steady,
    second: Option<(&[f64], &[f64])>,
) -> Vec<ProfileRow> {
    let (ly, slices) = (scene.box_l[1], scene.slices);
    let dz = ly / slices as f64;
    let lx = th.host.lx;
    let row = |k: usize, name: &str, count: f64, n: f64, t: f64| ProfileRow {
        z_paper: (k as f64 + 0.5) * dz / scene.z_unit,
        species: name.to_string(),
        density: n * lx * dz / count,
        density_se: 0.0,
        density_rel: n * lx * dz / count * slices as f64,
        temperature: t,
        temperature_se: 0.0,
        mean_count: n * lx * dz,
        n_t: n * t,
        n_t_se: 0.0,
        p_zz: sol.p,
        p_zz_se: 0.0,
        p_xz: None,
        p_xz_se: None,
        u_x: None,
        u_x_se: None,
        rot_temperature: None,
        rot_temperature_se: None,
    };
    let mut rows = Vec::new();
    for (s, species) in scene.species.iter().enumerate() {
        for k in 0..slices {
            let z = (k as f64 + 0.5) * dz;
            if s == th.host_species {
                let (n, t) = at(sol, ly, z);
                rows.push(row(k, &species.name, th.host.n_disks, n, t));
            } else if let (Some((_, tr)), Some((n2, t2))) = (&th.tracer, second) {
                let (n, t) = at_nodes(sol.z[0], ly, n2, t2, z);
                rows.push(row(k, &species.name, tr.count, n, t));
            }
        }
    }
    rows
}

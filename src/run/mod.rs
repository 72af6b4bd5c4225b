//! A scene compiled to exactly the effects it names, run through warm-up and
//! production, with everything the outputs need.

mod dispatch;
mod finish;
pub mod init;
mod production;

pub use dispatch::{WithEffects, dispatch, dispatch_spheres};
use finish::{EndState, finish};

use crate::core::engine::{Control, Engine, NoObserver, Stop, StopReason};
use crate::core::system::System;
use crate::effects::{Baths, Boundary, Flight, PairRule};
use crate::error::RunError;
use crate::io::checkpoint::CheckpointHeader;
use crate::io::scene::Scene;
use crate::observe::XyzFrames;
use crate::run::init::initial_particles;
pub(crate) use production::new_production;
use production::{
    DiskExtras, Extras, Production, SphereExtras, effective_schedule, production_for,
};
use std::time::Instant;

/// The cells a scene's engine will use: the grid's cells per direction and, for a mixture
/// on a two-level grid, the coarse grid (from the scene's initial radii and `run.grid`, as
/// the engine chooses them; see [`crate::core::mixgrid::plan_with`]).
///
/// # Errors
/// [`RunError`] if the initial state cannot be built.
pub fn grid_plan(
    scene: &Scene,
) -> Result<(Vec<usize>, Option<crate::core::mixgrid::CoarseCells>), RunError> {
    if scene.dimension == 3 {
        let radii: Vec<f64> = crate::run::init::initial_state::<3>(scene)?
            .iter()
            .map(|p| p.radius)
            .collect();
        let g = crate::core::mixgrid::plan_with(scene.sides::<3>(), &radii, scene.grid);
        return Ok((g.fine.nc.to_vec(), None));
    }
    let radii: Vec<f64> = initial_particles(scene)?.iter().map(|p| p.radius).collect();
    let g = crate::core::mixgrid::plan_with(scene.box_l, &radii, scene.grid);
    Ok((
        g.fine.nc.to_vec(),
        g.mix.as_ref().map(crate::core::mixgrid::MixGrid::describe),
    ))
}

/// The crate version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// The git commit the binary was built from (with `-dirty` if the tree had changes).
pub const COMMIT: &str = env!("EDMD_GIT_COMMIT");

/// Overrides of a scene's run section.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions {
    /// Seed instead of the scene's.
    pub seed: Option<u64>,
    /// Production collisions instead of the scene's.
    pub collisions: Option<u64>,
    /// Warm-up collisions instead of the scene's.
    pub warmup: Option<u64>,
}

pub use crate::io::output::{EnergyBudget, RunOutput, RunSummary};

/// Runs a scene. Static dispatch: each combination of pair rule and baths is its own
/// monomorphised engine, so an effect the scene does not name costs nothing.
///
/// # Errors
/// [`RunError`] from the initial state, the state checker or the collapse watchdog.
pub fn run_scene(
    scene: &Scene,
    opts: RunOptions,
    ctl: &mut Control,
) -> Result<RunOutput, RunError> {
    run_scene_checkpointed(scene, opts, ctl, &Checkpointing::default())
}

/// Builds the system of a periodic scene with the given pair rule and baths (free
/// flight, no walls: the scene's own walls, if any, are not used; see
/// [`build_system_with`]).
///
/// # Errors
/// [`RunError::Init`] if the packing cannot be placed.
pub fn build_system<P: PairRule, B: Baths>(
    scene: &Scene,
    rule: P,
    baths: B,
) -> Result<System<P, B>, RunError> {
    let p = initial_particles(scene)?;
    let mass = scene.species.iter().map(|s| s.mass).collect();
    Ok(System::new(p, scene.box_l, mass, rule, baths))
}

/// A scene's effects as static types, one per seam (see [`dispatch`]).
#[derive(Clone, Debug)]
pub struct Effects<P, B, F, W> {
    /// Pair rule.
    pub rule: P,
    /// One-particle events at lines.
    pub baths: B,
    /// Free flight.
    pub flight: F,
    /// Boundary: periodic or walls.
    pub boundary: W,
}

/// Builds the system of a scene with every seam named.
///
/// # Errors
/// [`RunError::Init`] if the packing cannot be placed.
pub fn build_system_with<P: PairRule, B: Baths, F: Flight, W: Boundary>(
    scene: &Scene,
    fx: Effects<P, B, F, W>,
) -> Result<System<P, B, F, W>, RunError> {
    build_state_with::<2, P, B, F, W>(scene, fx)
}

/// [`build_system_with`] in the scene's dimension `D` (2 for disks, 3 for spheres).
///
/// # Errors
/// [`RunError::Init`] if the packing cannot be placed.
pub fn build_state_with<
    const D: usize,
    P: PairRule<D>,
    B: Baths<D>,
    F: Flight<D>,
    W: Boundary<D>,
>(
    scene: &Scene,
    fx: Effects<P, B, F, W>,
) -> Result<System<P, B, F, W, D>, RunError> {
    let p = crate::run::init::initial_state::<D>(scene)?;
    let mass = scene.species.iter().map(|s| s.mass).collect();
    Ok(System::with_flight(
        p,
        scene.sides::<D>(),
        mass,
        fx.rule,
        fx.baths,
        fx.flight,
        fx.boundary,
    ))
}

/// Names of the effects of a scene, as compiled.
pub fn effect_names(scene: &Scene) -> Vec<String> {
    let mut e = vec![];
    if scene.dimension == 3 {
        e.push("hard spheres (dimension 3)".into());
    }
    if !scene.collisions_enabled {
        e.push("no collisions (ideal gas)".into());
    } else if scene.restitution < 1.0 {
        e.push(format!("restitution r = {}", scene.restitution));
        if let Some(tc) = scene.tc {
            e.push(format!("TC model t_c = {tc}"));
        }
    } else {
        e.push("elastic".into());
    }
    if let Some(r) = &scene.rough {
        let b = r.beta.iter().fold(f64::NAN, |a, &x| {
            if a.is_nan() || a == x {
                x
            } else {
                f64::INFINITY
            }
        });
        e.push(if b.is_finite() {
            format!(
                "rough {} β = {b}",
                if scene.dimension == 3 {
                    "spheres"
                } else {
                    "disks"
                }
            )
        } else {
            format!(
                "rough {}, β by pair",
                if scene.dimension == 3 {
                    "spheres"
                } else {
                    "disks"
                }
            )
        });
    }
    if let Some(sh) = &scene.shear {
        e.push(format!("Lees–Edwards shear γ̇ = {}", sh.rate));
    }
    if let Some(r) = &scene.rough
        && !r.line_spin
    {
        e.push("lines keep the spins".into());
    }
    let mut families: Vec<&str> = vec![];
    for s in scene.species.iter().filter(|s| !s.radii.is_empty()) {
        if !families.contains(&s.family.as_str()) {
            families.push(&s.family);
        }
    }
    for f in families {
        let classes: Vec<&crate::io::scene::Species> =
            scene.species.iter().filter(|s| s.family == f).collect();
        let lo = classes
            .iter()
            .map(|s| s.min_radius())
            .fold(f64::INFINITY, f64::min);
        let hi = classes.iter().map(|s| s.radius).fold(0.0, f64::max);
        e.push(format!(
            "size distribution `{f}`: radii {lo:.4}…{hi:.4} in {} class{}",
            classes.len(),
            if classes.len() == 1 { "" } else { "es" }
        ));
    }
    if !scene.lines.is_empty() {
        e.push(format!(
            "{} bath {}, reset distance {}",
            scene.lines.len(),
            if scene.dimension == 3 {
                "planes (3D speed law)"
            } else {
                "lines"
            },
            scene.reset_distance
        ));
    }
    let walled = [
        ("x", &scene.walls[0]),
        ("y", &scene.walls_y),
        ("z", &scene.walls[1]),
    ];
    for (axis, w) in walled {
        if let Some(p) = w {
            let one = |w: &crate::effects::Wall| match *w {
                crate::effects::Wall::Hard { restitution } => format!("hard r_w = {restitution}"),
                crate::effects::Wall::Thermal { temperature } => {
                    format!("thermal T_w = {temperature}")
                }
                crate::effects::Wall::Vibrating {
                    amplitude,
                    frequency,
                    phase,
                    restitution,
                } => format!(
                    "vibrating A = {amplitude}, f = {frequency}, φ = {phase}, r_w = {restitution}"
                ),
            };
            e.push(format!(
                "{axis} walls: {} (low), {} (high)",
                one(&p.low),
                one(&p.high)
            ));
        }
    }
    if let Some(g) = scene.gravity {
        e.push(match scene.gravity_y {
            Some(y) => format!("gravity g = ({}, {y}, {})", g[0], g[1]),
            None => format!("gravity g = ({}, {})", g[0], g[1]),
        });
    }
    e.push(format!("profiles ({} slices)", scene.slices));
    if scene.checker != crate::io::scene::Checker::Off {
        e.push(format!("checker {:?}", scene.checker).to_lowercase());
    }
    e
}

/// Checkpointing of a run: where and how often to write, and what to resume from.
#[derive(Clone, Debug, Default)]
pub struct Checkpointing {
    /// Write a checkpoint to this file (atomically) every `every_seconds` of wall time,
    /// when the run is interrupted, and at its end.
    pub write: Option<std::path::PathBuf>,
    /// Wall seconds between checkpoints (0: after every chunk of 2¹⁸ collisions).
    pub every_seconds: f64,
    /// The scene file's text, stored in the checkpoint so that it can be resumed alone.
    pub scene_text: String,
    /// Resume from this checkpoint (header and body from [`crate::io::checkpoint::read_file`]).
    pub resume: Option<(CheckpointHeader, Vec<u8>)>,
}

/// Collisions between two looks at the wall clock when checkpointing.
const CHUNK: u64 = 1 << 18;

/// Runs a scene with checkpoints, or resumes one. A resumed run continues bit-identically
/// to the run that wrote the checkpoint (see [`crate::io::checkpoint`]); the summary's event
/// counts differ only in `events` and `stale` (fresh predictions after the restart).
///
/// # Errors
/// [`RunError`] as [`run_scene`]; [`RunError::Checkpoint`] if the checkpoint does not fit
/// the scene or cannot be written.
pub fn run_scene_checkpointed(
    scene: &Scene,
    opts: RunOptions,
    ctl: &mut Control,
    ck: &Checkpointing,
) -> Result<RunOutput, RunError> {
    run_scene_full(scene, opts, ctl, ck, None)
}

/// [`run_scene_checkpointed`] with extended XYZ frames written to `xyz.0` every `xyz.1`
/// of simulated time during production (an observer beside the profiles; absent, it is
/// not compiled into the loop).
///
/// # Errors
/// As [`run_scene_checkpointed`]; [`RunError::Output`] if the frames cannot be written.
pub fn run_scene_full(
    scene: &Scene,
    opts: RunOptions,
    ctl: &mut Control,
    ck: &Checkpointing,
    xyz: Option<&(std::path::PathBuf, f64)>,
) -> Result<RunOutput, RunError> {
    let scene = apply_options(scene, opts);
    struct Go<'a, 'b, 'c> {
        ctl: &'a mut Control<'b>,
        ck: &'a Checkpointing,
        xyz: Option<&'c (std::path::PathBuf, f64)>,
    }
    impl WithEffects for Go<'_, '_, '_> {
        type Output = Result<RunOutput, RunError>;
        fn with<P: PairRule, B: Baths, F: Flight, W: Boundary>(
            self,
            scene: &Scene,
            fx: Effects<P, B, F, W>,
        ) -> Self::Output {
            go::<2, DiskExtras, P, B, F, W>(scene, fx, self.ctl, self.ck, self.xyz)
        }
    }
    impl WithEffects<3> for Go<'_, '_, '_> {
        type Output = Result<RunOutput, RunError>;
        fn with<P: PairRule<3>, B: Baths<3>, F: Flight<3>, W: Boundary<3>>(
            self,
            scene: &Scene,
            fx: Effects<P, B, F, W>,
        ) -> Self::Output {
            go::<3, SphereExtras, P, B, F, W>(scene, fx, self.ctl, self.ck, self.xyz)
        }
    }
    let go = Go { ctl, ck, xyz };
    if scene.dimension == 3 {
        dispatch_spheres(&scene, go)
    } else {
        dispatch(&scene, go)
    }
}

fn apply_options(scene: &Scene, opts: RunOptions) -> Scene {
    let mut scene = scene.clone();
    if let Some(s) = opts.seed {
        scene.seed = s;
    }
    if let Some(c) = opts.collisions {
        scene.collisions = c;
    }
    if let Some(w) = opts.warmup {
        scene.warmup_collisions = w;
    }
    scene
}

const PHASE_WARMUP: u64 = 0;
const PHASE_PRODUCTION: u64 = 1;

#[allow(clippy::too_many_arguments)]
fn write_checkpoint<
    const D: usize,
    X: Extras<D>,
    P: PairRule<D>,
    B: Baths<D>,
    F: Flight<D>,
    W: Boundary<D>,
>(
    path: &std::path::Path,
    scene: &Scene,
    text: &str,
    eng: &Engine<P, B, F, W, D>,
    prod: &mut Production<D, X>,
    phase: u64,
    e0: f64,
    (wall, cpu): (f64, f64),
    reason: &str,
) -> Result<(), RunError>
where
    crate::core::cells::Cells<D>: crate::core::cells::Neighbourhood,
{
    use crate::io::checkpoint::{Persist, Writer};
    let mut w = Writer::default();
    w.tag(b"RUN1");
    w.f64(e0);
    w.u64(phase);
    eng.save(&mut w);
    if phase == PHASE_PRODUCTION {
        prod.save(&mut w);
        match prod.xyz.as_mut() {
            Some(x) => {
                // The frames must be on disk before a checkpoint claims them.
                x.sync().map_err(RunError::Output)?;
                w.u64(1);
                x.save(&mut w);
            }
            None => w.u64(0),
        }
    }
    let done = eng.sys.tally.collisions;
    write_checkpoint_file(
        path,
        scene,
        text,
        w.into_bytes(),
        phase,
        done,
        eng.time(),
        (wall, cpu),
        reason,
    )
}

/// The checkpoint file around a body: its header, written atomically.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn write_checkpoint_file(
    path: &std::path::Path,
    scene: &Scene,
    text: &str,
    body: Vec<u8>,
    phase: u64,
    collisions_done: u64,
    sim_time: f64,
    (wall, cpu): (f64, f64),
    reason: &str,
) -> Result<(), RunError> {
    use crate::io::checkpoint::encode;
    let header = CheckpointHeader {
        version: VERSION.into(),
        commit: COMMIT.into(),
        scene: scene.name.clone(),
        scene_text: text.to_string(),
        seed: scene.seed,
        warmup_collisions: scene.warmup_collisions,
        collisions: scene.collisions,
        phase: if phase == PHASE_WARMUP {
            "warmup"
        } else {
            "production"
        }
        .into(),
        collisions_done,
        sim_time,
        wall_seconds: wall,
        cpu_seconds: cpu,
        reason: reason.into(),
    };
    crate::io::output::write_atomic(path, &encode(&header, &body))
        .map_err(|e| RunError::Checkpoint(format!("cannot write {}: {e}", path.display())))
}

/// The XYZ frames of a run that asks for them, from `start` in the engine's frame.
#[inline(never)]
fn new_xyz(
    scene: &Scene,
    names: &[String],
    xyz_opt: Option<&(std::path::PathBuf, f64)>,
    start: f64,
    offset: f64,
) -> Result<Option<XyzFrames>, RunError> {
    xyz_opt
        .map(|(path, dt)| {
            XyzFrames::create(
                path,
                *dt,
                start,
                offset,
                names.to_vec(),
                scene.box_l,
                format!(
                    "edmd_version={VERSION} edmd_commit={COMMIT} scene={:?} seed={}",
                    scene.name, scene.seed
                ),
            )
            .map(|x| match scene.box_y {
                Some(ly) => x.with_depth(ly),
                None => x,
            })
            .map_err(|e| RunError::Output(format!("{}: {e}", path.display())))
        })
        .transpose()
}

/// The production observer of a resumed run, read from the checkpoint (with its
/// frames, if the run writes them).
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn load_production<const D: usize, X: Extras<D>>(
    scene: &Scene,
    names: &[String],
    xyz_opt: Option<&(std::path::PathBuf, f64)>,
    r: &mut crate::io::checkpoint::Reader,
    now: f64,
    offset: f64,
    e0: f64,
) -> Result<Production<D, X>, RunError> {
    use crate::io::checkpoint::Persist;
    let bad = |e: crate::io::checkpoint::CheckpointError| RunError::Checkpoint(e.to_string());
    let mut prod = production_for(scene, now, 0, e0);
    prod.load(r).map_err(bad)?;
    let has_xyz = r.u64().map_err(bad)? != 0;
    let mut xyz = new_xyz(scene, names, xyz_opt, now, offset)?;
    match (has_xyz, xyz.as_mut()) {
        (true, Some(x)) => x.load(r).map_err(bad)?,
        (true, None) => {
            // Frames were written before; this segment writes none.
            XyzFrames::skip_saved(r).map_err(bad)?;
        }
        (false, _) => {}
    }
    prod.set_xyz(xyz);
    Ok(prod)
}

/// Checks that a checkpoint was read to its end and fits the run; returns the wall
/// and CPU time it had already taken.
#[inline(never)]
fn resumed_wall(
    r: &crate::io::checkpoint::Reader,
    header: &CheckpointHeader,
    phase: u64,
    scene: &Scene,
) -> Result<(f64, f64), RunError> {
    if !r.finished() {
        return Err(RunError::Checkpoint(
            "the checkpoint holds more state than this scene uses (other effects?)".into(),
        ));
    }
    if phase == PHASE_PRODUCTION && header.warmup_collisions != scene.warmup_collisions {
        return Err(RunError::Checkpoint(format!(
            "the checkpoint's production started after {} warm-up collisions, the run asks for {}",
            header.warmup_collisions, scene.warmup_collisions
        )));
    }
    Ok((header.wall_seconds, header.cpu_seconds))
}

fn go<const D: usize, X: Extras<D>, P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
    scene: &Scene,
    fx: Effects<P, B, F, W>,
    ctl: &mut Control,
    ck: &Checkpointing,
    xyz_opt: Option<&(std::path::PathBuf, f64)>,
) -> Result<RunOutput, RunError>
where
    crate::core::cells::Cells<D>: crate::core::cells::Neighbourhood,
{
    let sys = build_state_with::<D, P, B, F, W>(scene, fx)?;
    let mut e0 = sys.kinetic_energy() + sys.rule.internal_energy();
    let mut eng = Engine::with_grid(sys, scene.checker, scene.grid);
    let mut phase = PHASE_WARMUP;
    let mut prod: Production<D, X> = production_for(scene, 0.0, 0, e0);
    let names: Vec<String> = scene.species.iter().map(|s| s.name.clone()).collect();
    let (mut wall_before, mut cpu_before) = (0.0, 0.0);
    if let Some((header, body)) = &ck.resume {
        use crate::io::checkpoint::Reader;
        let bad = |e: crate::io::checkpoint::CheckpointError| RunError::Checkpoint(e.to_string());
        let mut r = Reader::new(body);
        r.tag(b"RUN1").map_err(bad)?;
        e0 = r.f64().map_err(bad)?;
        phase = r.u64().map_err(bad)?;
        eng.load(&mut r).map_err(bad)?;
        if phase == PHASE_PRODUCTION {
            let offset = eng.sys.time_offset;
            prod = load_production(scene, &names, xyz_opt, &mut r, eng.now, offset, e0)?;
        }
        (wall_before, cpu_before) = resumed_wall(&r, header, phase, scene)?;
    }
    let start = Instant::now();
    let cpu_start = crate::core::cpu::thread_seconds();
    let spent = || {
        (
            wall_before + start.elapsed().as_secs_f64(),
            cpu_before + crate::core::cpu::thread_seconds() - cpu_start,
        )
    };
    let mut last_ck = Instant::now();
    // Writes a checkpoint if the run keeps them (no-op otherwise).
    let save = |eng: &Engine<P, B, F, W, D>,
                prod: &mut Production<D, X>,
                phase: u64,
                why: &str|
     -> Result<(), RunError> {
        match &ck.write {
            Some(path) => write_checkpoint(
                path,
                scene,
                &ck.scene_text,
                eng,
                prod,
                phase,
                e0,
                spent(),
                why,
            ),
            None => Ok(()),
        }
    };
    let chunked = ck.write.is_some();
    // The collision count that ends the run: the scene's collisions after its warm-up,
    // or fewer if it asks to stop after so many collisions per particle.
    let full = scene.warmup_collisions.saturating_add(scene.collisions);
    let per_particle = scene
        .stop_collisions_per_particle
        .map(|c| (c * scene.n() as f64 / 2.0).ceil().min(u64::MAX as f64) as u64);
    let total = per_particle.map_or(full, |c| c.min(full));
    let mut reason;
    loop {
        let done = eng.sys.tally.collisions;
        if phase == PHASE_WARMUP && done >= scene.warmup_collisions {
            if done >= total {
                // Nothing to sample (a warm-up-only run): stay in the warm-up phase, so
                // that a checkpoint of it can be resumed with a longer warm-up.
                reason = StopReason::Collisions;
                break;
            }
            phase = PHASE_PRODUCTION;
            eng.sys.baths.mark(eng.now + eng.sys.time_offset);
            prod = production_for(scene, eng.now, done, e0);
            prod.set_xyz(new_xyz(
                scene,
                &names,
                xyz_opt,
                eng.now,
                eng.sys.time_offset,
            )?);
        }
        let target = if phase == PHASE_WARMUP {
            scene.warmup_collisions.min(total)
        } else {
            total
        };
        let stop = Stop {
            collisions: if chunked {
                target.min(done.saturating_add(CHUNK))
            } else {
                target
            },
            time: scene.stop_time,
        };
        reason = if phase == PHASE_WARMUP {
            eng.run(stop, &mut NoObserver, ctl)?
        } else {
            eng.run(stop, &mut prod, ctl)?
        };
        if reason != StopReason::Collisions {
            break;
        }
        if ck.write.is_some()
            && eng.sys.tally.collisions < target
            && last_ck.elapsed().as_secs_f64() >= ck.every_seconds
        {
            save(&eng, &mut prod, phase, "interval")?;
            last_ck = Instant::now();
        }
        if eng.sys.tally.collisions >= total {
            break;
        }
    }
    if phase == PHASE_PRODUCTION && reason != StopReason::Interrupted {
        // A run that ends on a scheduled collision instant records it.
        eng.sample_due(&mut prod);
    }
    reason = match reason {
        StopReason::Observer => StopReason::Temperature,
        StopReason::Collisions
            if per_particle.is_some_and(|c| c <= full && eng.sys.tally.collisions >= c) =>
        {
            StopReason::CollisionsPerParticle
        }
        r => r,
    };
    let why = if reason == StopReason::Interrupted {
        "interrupt"
    } else {
        "end"
    };
    save(&eng, &mut prod, phase, why)?;
    if let Some(x) = prod.xyz.as_mut() {
        x.finish().map_err(RunError::Output)?;
    }
    let (wall, cpu) = spent();
    if scene.checker != crate::io::scene::Checker::Off {
        eng.check_all()?;
    }
    let sys = &eng.sys;
    let now = eng.now;
    // A sheared box: the peculiar energy and momentum change along every flight, so
    // they are taken with every disk carried to `now`.
    let (e1, ke_by_species, momentum) = if W::SHEAR {
        let (e, by, m) = sys.peculiar_totals_at(now);
        (e + sys.rule.internal_energy(), by, m)
    } else {
        (
            sys.kinetic_energy() + sys.rule.internal_energy(),
            sys.kinetic_energy_by_species(),
            sys.momentum(),
        )
    };
    let end = EndState {
        shear: W::SHEAR.then(|| (sys.shear_work_at(now), sys.boundary.image_row(now).0)),
        e1,
        tally: sys.tally.clone(),
        counts: eng.counts,
        sim_time: eng.time(),
        tc_elastic: sys.rule.elastic_overrides(),
        rotational_energy: sys.rule.rotational_energy_by_species(),
        tc_elastic_walls: sys.boundary.elastic_overrides(),
        kinetic_energy: ke_by_species,
        line_energies: sys.baths.line_energies(),
        line_dt_end: eng.now + sys.time_offset,
        momentum,
        cells: eng.cell_grid(),
        coarse_cells: eng.coarse_grid(),
        bytes_per_particle: eng.bytes_per_particle(),
        final_particles: (0..sys.n())
            .map(|i| {
                let mut q = sys.p[i];
                let x = sys.position_at(i, now);
                q.x = std::array::from_fn(|k| crate::core::system::wrap(x[k], sys.l[k]));
                q.t = now;
                q
            })
            .collect(),
    };
    Ok(finish(scene, &names, end, prod, reason, e0, (wall, cpu)))
}

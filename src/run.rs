//! A scene compiled to exactly the effects it names, run through warm-up and
//! production, with everything the outputs need.

use crate::engine::{Control, Engine, EventCounts, NoObserver, Stop, StopReason};
use crate::error::RunError;
use crate::init::initial_particles;
use crate::observe::{ProfileRow, Profiles};
use crate::physics::{Baths, Constant, Elastic, Lines, NoBaths, PairRule, Tc, dynamics_rng};
use crate::scene::Scene;
use crate::stats::MeanSe;
use crate::system::{Particle, System};
use serde::Serialize;
use std::time::Instant;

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

/// Energy budget of a run: `ΔE_kin = bath input − collision loss` (PHYSICS.md §1.1).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct EnergyBudget {
    /// Kinetic energy at the start.
    pub initial: f64,
    /// Kinetic energy at the end.
    pub r#final: f64,
    /// Energy injected by the baths, net (`bath_injected − bath_removed`).
    pub bath_input: f64,
    /// Total gain of the bath events that raised a particle's energy.
    pub bath_injected: f64,
    /// Total loss of the bath events that lowered it.
    pub bath_removed: f64,
    /// Energy lost in collisions.
    pub collision_loss: f64,
    /// `final − initial − (bath_input − collision_loss)`.
    pub residual: f64,
    /// `|residual| / max(initial, final, Σ|ΔE|)`.
    pub relative_residual: f64,
}

/// Everything a run produces.
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// Scene name.
    pub scene: String,
    /// Seed used.
    pub seed: u64,
    /// Crate version.
    pub version: String,
    /// Git commit.
    pub commit: String,
    /// Random number generator.
    pub rng: String,
    /// Number of disks.
    pub n: usize,
    /// Area fraction.
    pub area_fraction: f64,
    /// Effects the scene compiled to.
    pub effects: Vec<String>,
    /// Warm-up collisions.
    pub warmup_collisions: u64,
    /// All collisions (warm-up and production).
    pub collisions: u64,
    /// All events (all kinds, warm-up and production).
    pub events: u64,
    /// Events by kind.
    pub event_counts: EventCounts,
    /// Grazing contacts left unchanged.
    pub grazing: u64,
    /// Post-collision bath resets.
    pub resets: u64,
    /// Collisions the TC model made elastic.
    pub tc_elastic: u64,
    /// Collisions per species pair, keyed `a-b`.
    pub pair_collisions: std::collections::BTreeMap<String, u64>,
    /// Simulated time (absolute).
    pub sim_time: f64,
    /// Wall-clock seconds of warm-up and production.
    pub wall_seconds: f64,
    /// Collisions per wall second.
    pub collisions_per_second: f64,
    /// Events per wall second.
    pub events_per_second: f64,
    /// Energy budget.
    pub energy: EnergyBudget,
    /// Final kinetic energy per species.
    pub kinetic_energy_by_species: std::collections::BTreeMap<String, f64>,
    /// Time-averaged temperature `m⟨v²⟩/2` per species over the production samples.
    pub temperature_by_species: std::collections::BTreeMap<String, MeanSe>,
    /// Final total momentum.
    pub momentum: [f64; 2],
    /// Profile samples used.
    pub profile_samples: usize,
    /// Clustering index (variance of the local area fraction on a 16×16 grid over its
    /// squared mean), time average with block SE.
    pub clustering: MeanSe,
    /// Cells per direction.
    pub cells: [usize; 2],
    /// Engine bytes per particle.
    pub bytes_per_particle: f64,
    /// Why the run stopped.
    pub stop_reason: StopReason,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The summary.
    pub summary: RunSummary,
    /// Profile rows.
    pub profiles: Vec<ProfileRow>,
    /// Final positions at the end time (wrapped into the box), with radius and species.
    pub final_particles: Vec<Particle>,
}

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
    let n = scene.n();
    let r = scene.restitution;
    if scene.lines.is_empty() {
        match (r < 1.0, scene.tc) {
            (false, _) => go(&scene, Elastic, NoBaths, ctl),
            (true, None) => go(&scene, Constant(r), NoBaths, ctl),
            (true, Some(tc)) => go(&scene, Tc::new(r, tc, n), NoBaths, ctl),
        }
    } else {
        let lines = Lines::new(
            scene.lines.clone(),
            scene.box_l[1],
            scene.reset_distance,
            dynamics_rng(scene.seed),
        );
        match (r < 1.0, scene.tc) {
            (false, _) => go(&scene, Elastic, lines, ctl),
            (true, None) => go(&scene, Constant(r), lines, ctl),
            (true, Some(tc)) => go(&scene, Tc::new(r, tc, n), lines, ctl),
        }
    }
}

/// Builds the system of a scene with the given effects.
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

/// Names of the effects of a scene, as compiled.
pub fn effect_names(scene: &Scene) -> Vec<String> {
    let mut e = vec![];
    if scene.restitution < 1.0 {
        e.push(format!("restitution r = {}", scene.restitution));
        if let Some(tc) = scene.tc {
            e.push(format!("TC model t_c = {tc}"));
        }
    } else {
        e.push("elastic".into());
    }
    if !scene.lines.is_empty() {
        e.push(format!(
            "{} bath lines, reset distance {}",
            scene.lines.len(),
            scene.reset_distance
        ));
    }
    e.push(format!("profiles ({} slices)", scene.slices));
    if scene.checker != crate::scene::Checker::Off {
        e.push(format!("checker {:?}", scene.checker).to_lowercase());
    }
    e
}

fn go<P: PairRule, B: Baths>(
    scene: &Scene,
    rule: P,
    baths: B,
    ctl: &mut Control,
) -> Result<RunOutput, RunError> {
    let sys = build_system(scene, rule, baths)?;
    let e0 = sys.kinetic_energy();
    let mut eng = Engine::new(sys, scene.checker);
    let start = Instant::now();
    let mut reason = eng.run(
        Stop {
            collisions: scene.warmup_collisions,
            time: None,
        },
        &mut NoObserver,
        ctl,
    )?;
    let names: Vec<String> = scene.species.iter().map(|s| s.name.clone()).collect();
    let mut prof = Profiles::new(
        scene.slices,
        scene.box_l[1],
        scene.species.iter().map(|s| s.mass).collect(),
        scene.species.iter().map(|s| s.count).collect(),
        eng.now,
        scene.sample_interval,
    )
    .with_geometry(
        scene.box_l[0],
        scene.species.iter().map(|s| s.radius).collect(),
        16,
    );
    if reason == StopReason::Collisions {
        reason = eng.run(
            Stop {
                collisions: scene.warmup_collisions + scene.collisions,
                time: None,
            },
            &mut prof,
            ctl,
        )?;
    }
    let wall = start.elapsed().as_secs_f64();
    if scene.checker != crate::scene::Checker::Off {
        eng.check_all()?;
    }
    let sys = &eng.sys;
    let e1 = sys.kinetic_energy();
    let t = &sys.tally;
    let bath = t.bath_input.value();
    let loss = t.collision_loss.value();
    let residual = (e1 - e0) - (bath - loss);
    let scale = e0.max(e1).max(t.gross_flux.value()).max(f64::MIN_POSITIVE);
    let ns = scene.species.len();
    let mut pair = std::collections::BTreeMap::new();
    for a in 0..ns {
        for b in a..ns {
            pair.insert(
                format!("{}-{}", names[a], names[b]),
                t.pair_collisions[a * ns + b],
            );
        }
    }
    let ke = sys.kinetic_energy_by_species();
    let temps = prof.species_temperature();
    let now = eng.now;
    let final_particles = (0..sys.n())
        .map(|i| {
            let mut q = sys.p[i];
            let x = sys.position_at(i, now);
            q.x = [
                crate::system::wrap(x[0], sys.l[0]),
                crate::system::wrap(x[1], sys.l[1]),
            ];
            q.t = now;
            q
        })
        .collect();
    let summary = RunSummary {
        scene: scene.name.clone(),
        seed: scene.seed,
        version: VERSION.into(),
        commit: COMMIT.into(),
        rng: "ChaCha8 (rand_chacha 0.10): stream 0 initial state, stream 1 dynamics".into(),
        n: scene.n(),
        area_fraction: scene.area_fraction(),
        effects: effect_names(scene),
        warmup_collisions: scene.warmup_collisions,
        collisions: t.collisions,
        events: eng.counts.events,
        event_counts: eng.counts,
        grazing: t.grazing,
        resets: t.resets,
        tc_elastic: sys.rule.elastic_overrides(),
        pair_collisions: pair,
        sim_time: eng.time(),
        wall_seconds: wall,
        collisions_per_second: t.collisions as f64 / wall,
        events_per_second: eng.counts.events as f64 / wall,
        energy: EnergyBudget {
            initial: e0,
            r#final: e1,
            bath_input: bath,
            bath_injected: t.bath_injected.value(),
            bath_removed: t.bath_removed.value(),
            collision_loss: loss,
            residual,
            relative_residual: residual.abs() / scale,
        },
        kinetic_energy_by_species: names.iter().cloned().zip(ke).collect(),
        temperature_by_species: names.iter().cloned().zip(temps).collect(),
        momentum: sys.momentum(),
        profile_samples: prof.samples(),
        clustering: prof.clustering(),
        cells: eng.cell_grid(),
        bytes_per_particle: eng.bytes_per_particle(),
        stop_reason: reason,
    };
    Ok(RunOutput {
        profiles: prof.table(&names, scene.z_unit),
        summary,
        final_particles,
    })
}

//! The end of a run: the engine's final state ([`EndState`]) and the summary and tables
//! built from it, compiled once for every effect combination.

use super::*;

/// What the end of a run needs of its engine, taken out of the typed engine so that
/// [`finish`] is compiled once, not once per effect combination.
pub(super) struct EndState<const D: usize> {
    pub(super) e1: f64,
    pub(super) tally: crate::core::system::Tally,
    pub(super) counts: crate::core::engine::EventCounts,
    pub(super) sim_time: f64,
    pub(super) tc_elastic: u64,
    pub(super) rotational_energy: Vec<f64>,
    pub(super) tc_elastic_walls: u64,
    pub(super) kinetic_energy: Vec<f64>,
    pub(super) line_energies: (Vec<f64>, f64),
    pub(super) line_dt_end: f64,
    pub(super) momentum: [f64; D],
    pub(super) cells: [usize; D],
    pub(super) coarse_cells: Option<crate::core::mixgrid::CoarseCells>,
    pub(super) bytes_per_particle: f64,
    pub(super) final_particles: Vec<crate::core::system::Particle<D>>,
    /// A sheared box: the shear work to the end and the image row's offset there.
    pub(super) shear: Option<(f64, f64)>,
}

/// The summary and tables of a finished run.
#[inline(never)]
pub(super) fn finish<const D: usize, X: Extras<D>>(
    scene: &Scene,
    names: &[String],
    end: EndState<D>,
    prod: Production<D, X>,
    reason: StopReason,
    e0: f64,
    (wall, cpu): (f64, f64),
) -> RunOutput {
    let e1 = end.e1;
    let t = &end.tally;
    let bath = t.bath_input.value();
    let loss = t.collision_loss.value();
    let wall_in = t.boundary_input.value();
    let field = t.field_work.value();
    let shear_work = end.shear.map(|(w, _)| w);
    let residual = match shear_work {
        Some(w) => (e1 - e0) - (bath + wall_in + field + w - loss),
        None => (e1 - e0) - (bath + wall_in + field - loss),
    };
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
    let disks = prod.extras.disks();
    let ke = end.kinetic_energy;
    let temps = prod.prof.species_temperature();
    let freq = prod.press.frequencies();
    let mut collision_frequency = std::collections::BTreeMap::new();
    for a in 0..ns {
        for b in 0..ns {
            collision_frequency.insert(format!("{}-{}", names[a], names[b]), freq[a][b]);
        }
        let all = prod.press.frequency_with_all(a);
        collision_frequency.insert(format!("{}-all", names[a]), all);
    }
    let summary = RunSummary {
        scene: scene.name.clone(),
        seed: scene.seed,
        version: VERSION.into(),
        commit: COMMIT.into(),
        rng: "ChaCha8 (rand_chacha 0.10): stream 0 initial state, stream 1 dynamics".into(),
        dimension: D,
        n: scene.n(),
        area_fraction: (D == 2).then(|| scene.area_fraction()),
        volume_fraction: (D == 3).then(|| scene.packing_fraction()),
        effects: effect_names(scene),
        warmup_collisions: scene.warmup_collisions,
        collisions: t.collisions,
        events: end.counts.events,
        event_counts: end.counts,
        grazing: t.grazing,
        resets: t.resets,
        tc_elastic: end.tc_elastic,
        rotational_temperature_by_species: names
            .iter()
            .cloned()
            .zip(end.rotational_energy)
            .zip(&scene.species)
            .map(|((name, e), s)| {
                // Per rotational degree of freedom: one for a disk, three for a sphere.
                let dof = crate::effects::rough::spin_components(D) as f64;
                (name, 2.0 * e / (dof * s.count.max(1) as f64))
            })
            .collect(),
        wall_contacts: t.boundary_contacts,
        tc_elastic_walls: end.tc_elastic_walls,
        pair_collisions: pair,
        collision_frequency,
        pressure: prod
            .press
            .summary(scene.lines.is_empty() && !scene.has_walls()),
        sim_time: end.sim_time,
        wall_seconds: wall,
        collisions_per_second: t.collisions as f64 / wall,
        events_per_second: end.counts.events as f64 / wall,
        cpu_seconds: cpu,
        collisions_per_cpu_second: t.collisions as f64 / cpu,
        energy: EnergyBudget {
            initial: e0,
            r#final: e1,
            bath_input: bath,
            bath_injected: t.bath_injected.value(),
            bath_removed: t.bath_removed.value(),
            wall_input: wall_in,
            field_work: field,
            shear_work,
            collision_loss: loss,
            residual,
            relative_residual: residual.abs() / scale,
        },
        kinetic_energy_by_species: names.iter().cloned().zip(ke).collect(),
        temperature_by_species: names.iter().cloned().zip(temps).collect(),
        line_power: {
            let (e, t0) = end.line_energies;
            let dt = end.line_dt_end - t0;
            scene
                .lines
                .iter()
                .zip(e)
                .map(|(l, e)| crate::io::output::LinePower {
                    z: l.z,
                    temperature: l.temperature,
                    energy: e,
                    power_per_length: e / (dt * scene.cross_section()),
                })
                .collect()
        },
        rot_temperature_by_species: prod
            .prof
            .species_rot_temperature()
            .map(|t| names.iter().cloned().zip(t).collect())
            .unwrap_or_default(),
        momentum: end.momentum.to_vec(),
        profile_samples: prod.prof.samples(),
        clustering: prod.prof.clustering(),
        cells: end.cells.to_vec(),
        coarse_cells: end.coarse_cells,
        bytes_per_particle: end.bytes_per_particle,
        stop_reason: reason,
        schedule: effective_schedule(scene),
        timeseries_rows: prod.series.rows().len(),
        sampling_seconds: prod.sampling.as_secs_f64(),
        rdf_contact: disks
            .and_then(|d| d.rdf.as_ref())
            .map(|g| g.contacts(names))
            .unwrap_or_default(),
        velocity_a2: disks
            .and_then(|d| d.velocities.as_ref())
            .map(|v| names.iter().cloned().zip(v.a2()).collect())
            .unwrap_or_default(),
        velocity_a2_by_slice: disks
            .and_then(|d| d.velocities.as_ref())
            .map(|v| v.slice_a2(names))
            .unwrap_or_default(),
        msd: std::collections::BTreeMap::new(),
        shear: end
            .shear
            .map(|(_, offset)| shear_summary(scene, &prod.press, offset, t.crossings)),
    };
    let (msd_rows, msd_summary) = production::msd_outputs(scene, disks, &prod.press, names);
    let mut summary = summary;
    summary.msd = msd_summary;
    let mut profiles = prod.prof.table(names, scene.z_unit);
    crate::observe::attach_pzz(&mut profiles, &prod.press);
    let rdf = disks
        .and_then(|d| d.rdf.as_ref())
        .map(|g| g.table(names))
        .unwrap_or_default();
    let velocities = disks
        .and_then(|d| d.velocities.as_ref())
        .map(|v| v.table(names))
        .unwrap_or_default();
    let (final_particles, final_spheres) = X::final_state(end.final_particles);
    RunOutput {
        profiles,
        summary,
        final_particles,
        final_spheres,
        rdf,
        velocities,
        msd: msd_rows,
        timeseries: prod.series,
    }
}

/// The `shear` block of `summary.json`: per block of the pressure tensor, the
/// temperature and (equal disks) the reduced rheology of [`crate::theory::shear`].
fn shear_summary(
    scene: &Scene,
    press: &crate::observe::Pressure,
    offset: f64,
    crossings: u64,
) -> crate::io::output::ShearSummary {
    use crate::observe::stats::mean_se;
    let sh = scene.shear.expect("a sheared scene");
    let [lx, lz] = scene.box_l;
    let (n, area) = (scene.n() as f64, lx * lz);
    let blocks = press.block_tensors();
    let temps: Vec<f64> = blocks
        .iter()
        .map(|(k, _)| (k[0] + k[1]) * area / (2.0 * n))
        .collect();
    let equal = scene.species.len() == 1 && scene.species[0].radii.is_empty();
    let reduced = (equal && !blocks.is_empty()).then(|| {
        let s = &scene.species[0];
        let per: Vec<crate::theory::shear::Rheology> = blocks
            .iter()
            .map(|&(k, tot)| {
                crate::theory::shear::rheology(k, tot, sh.rate, n, area, s.mass, 2.0 * s.radius)
            })
            .collect();
        let f = |g: fn(&crate::theory::shear::Rheology) -> f64| {
            mean_se(&per.iter().map(g).collect::<Vec<_>>())
        };
        crate::io::output::ReducedRheology {
            a_star: f(|r| r.a_star),
            t_star: f(|r| r.t_star),
            z: f(|r| r.z),
            pxx_p: f(|r| r.pxx_p),
            pzz_p: f(|r| r.pzz_p),
            mu: f(|r| r.mu),
            eta: f(|r| r.eta),
        }
    });
    crate::io::output::ShearSummary {
        rate: sh.rate,
        offset,
        image_velocity: sh.rate * lz,
        crossings,
        temperature: mean_se(&temps),
        reduced,
    }
}

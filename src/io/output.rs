//! Output files, each written to a temporary file in the same folder and renamed into
//! place, so an interrupted run never leaves a half-written file; and the data they
//! hold ([`RunOutput`]).

use crate::core::engine::{EventCounts, StopReason};
use crate::core::system::Particle;
use crate::io::scene::Scene;
use crate::observe::ProfileRow;
use crate::observe::stats::MeanSe;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Energy budget of a run: `ΔE_kin = bath input + wall input + work of gravity − collision loss`
/// (PHYSICS.md §1.1, §6).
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
    /// Energy given by the walls, net (zero in a periodic box).
    pub wall_input: f64,
    /// Work done by gravity over all flights (zero without it): the kinetic energy it
    /// gave, minus the potential energy's change.
    pub field_work: f64,
    /// Energy lost in collisions.
    pub collision_loss: f64,
    /// A sheared box: the work of the shear on the peculiar motion, `−γ̇ (K + C)`
    /// (PHYSICS-SHEAR.md §2), a term of the budget (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_work: Option<f64>,
    /// `final − initial − (bath_input + wall_input + field_work [+ shear_work] −
    /// collision_loss)`.
    pub residual: f64,
    /// `|residual| / max(initial, final, Σ|ΔE|)`.
    pub relative_residual: f64,
}

/// What `summary.json` reports of a sheared box (PHYSICS-SHEAR.md): the imposed flow,
/// the temperature of the peculiar motion and, for equal disks, the reduced rheology of
/// §3 with block standard errors.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct ShearSummary {
    /// Shear rate `γ̇`.
    pub rate: f64,
    /// The image row's offset `Δx` at the end of the run.
    pub offset: f64,
    /// The image row's velocity `U = γ̇ l_z`.
    pub image_velocity: f64,
    /// Crossings of the sliding plane.
    pub crossings: u64,
    /// Temperature of the peculiar motion, `(P^kin_xx + P^kin_zz) A/(2N)`.
    pub temperature: MeanSe,
    /// Equal disks: `a* = γ̇/ν₀`, `T*`, `p/(nT)`, `P_xx/p`, `P_zz/p`, `μ = −P_xz/p` and
    /// `η/η₀`, each the mean over blocks of the block's own value (absent for mixtures
    /// and size distributions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduced: Option<ReducedRheology>,
}

/// The reduced rheology of a sheared run of equal disks (see [`ShearSummary`]).
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct ReducedRheology {
    /// `a* = γ̇/ν₀(T)`, `ν₀ = 2√π n σ √(T/m)`.
    pub a_star: MeanSe,
    /// `T* = T/(m γ̇² σ²)`.
    pub t_star: MeanSe,
    /// `p/(nT)`, `p = (P_xx + P_zz)/2`.
    pub z: MeanSe,
    /// `P_xx/p`.
    pub pxx_p: MeanSe,
    /// `P_zz/p`.
    pub pzz_p: MeanSe,
    /// `μ = −P_xz/p`.
    pub mu: MeanSe,
    /// `η/η₀`, `η = −P_xz/γ̇`, `η₀ = √(mT/π)/(2σ)`.
    pub eta: MeanSe,
}

/// Everything a run produces: the data behind `summary.json`.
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
    /// 2 (disks) or 3 (spheres).
    pub dimension: usize,
    /// Number of particles.
    pub n: usize,
    /// Area fraction (disks).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_fraction: Option<f64>,
    /// Volume fraction (spheres).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volume_fraction: Option<f64>,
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
    /// Rough particles: the rotational temperature per rotational degree of freedom by
    /// species at the end of the run, `⟨I ω²⟩` for disks, `⟨I |ω|²⟩/3` for spheres
    /// (empty for smooth particles).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub rotational_temperature_by_species: std::collections::BTreeMap<String, f64>,
    /// Wall contacts (warm-up and production; zero in a periodic box).
    pub wall_contacts: u64,
    /// Wall contacts the TC model made elastic.
    pub tc_elastic_walls: u64,
    /// Collisions per species pair, keyed `a-b` (warm-up and production).
    pub pair_collisions: std::collections::BTreeMap<String, u64>,
    /// Collision frequency over the production samples: `a-b` is how often one disk of
    /// species `a` meets a disk of species `b` per unit time, `a-all` with any disk
    /// (a collision of two `a`-disks counts for both); block SE.
    pub collision_frequency: std::collections::BTreeMap<String, MeanSe>,
    /// Pressure tensor over the production samples, kinetic and collisional parts, with
    /// block SE, and `Z = P A/(N T)` where one temperature applies (no bath lines).
    pub pressure: crate::observe::PressureSummary,
    /// Simulated time (absolute).
    pub sim_time: f64,
    /// Wall-clock seconds of warm-up and production.
    pub wall_seconds: f64,
    /// Collisions per wall second.
    pub collisions_per_second: f64,
    /// Events per wall second.
    pub events_per_second: f64,
    /// CPU seconds of the run's thread, warm-up and production (all segments of a
    /// resumed run whose checkpoints recorded it).
    pub cpu_seconds: f64,
    /// Collisions per CPU second (steadier than the wall-clock rate on a shared host).
    pub collisions_per_cpu_second: f64,
    /// Energy budget.
    pub energy: EnergyBudget,
    /// Final kinetic energy per species.
    pub kinetic_energy_by_species: std::collections::BTreeMap<String, f64>,
    /// Time-averaged temperature `m⟨v²⟩/2` per species over the production samples.
    pub temperature_by_species: std::collections::BTreeMap<String, MeanSe>,
    /// Each bath line's power per unit length over production, `ΔE_j/(Δt l_x)` (the
    /// energy its resets injected, translation and spin), with its height and temperature
    /// (empty without lines).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub line_power: Vec<LinePower>,
    /// Rough particles: time-averaged rotational temperature (`I⟨ω²⟩` for disks,
    /// `I⟨|ω|²⟩/3` for spheres) by species, with its block SE (empty for smooth ones).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub rot_temperature_by_species: std::collections::BTreeMap<String, MeanSe>,
    /// Final total momentum (one component per axis, the vertical last).
    pub momentum: Vec<f64>,
    /// Profile samples used.
    pub profile_samples: usize,
    /// Clustering index (variance of the local area fraction on a 16×16 grid over its
    /// squared mean), time average with block SE.
    pub clustering: MeanSe,
    /// Cells per direction, the vertical last (for a mixture on a two-level grid, the
    /// fine grid of the small particles).
    pub cells: Vec<usize>,
    /// A mixture's two-level grid: coarse cells per direction, fine cells per coarse cell
    /// and the radius above which a particle is large (absent with one grid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coarse_cells: Option<crate::core::mixgrid::CoarseCells>,
    /// Engine bytes per particle.
    pub bytes_per_particle: f64,
    /// Why the run stopped: `collisions`, `collisions_per_particle`, `time`,
    /// `temperature`, `interrupted`, `no_events` or `no_collisions`.
    pub stop_reason: StopReason,
    /// When the production samples were taken (`run.sample_interval`,
    /// `run.sample_every_collisions` or `run.sample_log_collisions`).
    pub schedule: crate::observe::schedule::Schedule,
    /// Rows of `timeseries.csv`.
    pub timeseries_rows: usize,
    /// Wall seconds spent taking samples (profiles, pressure, rows, frames).
    pub sampling_seconds: f64,
    /// With `[rdf]`: per species pair the contact value `g(σ⁺)` extrapolated from
    /// `rdf.csv` (block SE, and the extrapolation's bias allowance).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rdf_contact: Vec<crate::observe::rdf::RdfContact>,
    /// With `[velocities]`: per species the Sonine coefficient `a2` averaged over the
    /// samples, with its block SE.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub velocity_a2: std::collections::BTreeMap<String, MeanSe>,
    /// With `[velocities] per_slice`: per slice and species the pooled `a2`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub velocity_a2_by_slice: Vec<crate::observe::velocities::SliceA2>,
    /// With `[msd]`: per species the diffusion summary (see [`MsdSummary`]).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub msd: std::collections::BTreeMap<String, MsdSummary>,
    /// A sheared box: the imposed flow and its rheology (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear: Option<ShearSummary>,
}

/// Self-diffusion of one species from `msd.csv`'s observer (PHYSICS.md §10.4).
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct MsdSummary {
    /// Origins whose lags were all taken.
    pub origins: u64,
    /// `m⟨v²⟩/2` at the origins, with its block SE.
    pub temperature: MeanSe,
    /// The initial slope `ψ'(0)` of `ψ = C(t)/C(0)`: a line through `(ψ − 1)/t` over the
    /// first decade of lags, with its block SE.
    pub vacf_slope: MeanSe,
    /// The quadratic's value minus the line's (bias allowance of `vacf_slope`).
    pub vacf_slope_bias: f64,
    /// Lags the line was fitted through (those of the first decade).
    pub vacf_slope_lags: usize,
    /// `−Σ_j ω_ij (2μ_ij/m_i)(1 + r)/2` from the run's measured collision rates and the
    /// scene's restitution (smooth disks of constant `r`; exact in elastic
    /// equilibrium), with its SE; absent otherwise.
    pub vacf_slope_from_collisions: Option<MeanSe>,
    /// Enskog's `D_E` (first Sonine approximation, box-mean density, `temperature`).
    pub diffusion_enskog: f64,
    /// `D(t)/D_E` at the longest lag, with its block SE.
    pub d_over_enskog_at_lag_max: MeanSe,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The summary.
    pub summary: RunSummary,
    /// Profile rows.
    pub profiles: Vec<ProfileRow>,
    /// Final positions at the end time (wrapped into the box), with radius and species
    /// (disks; empty for spheres).
    pub final_particles: Vec<Particle>,
    /// The same for spheres (empty for disks).
    pub final_spheres: Vec<Particle<3>>,
    /// The rows of `timeseries.csv`.
    pub timeseries: crate::observe::series::TimeSeries,
    /// The rows of `rdf.csv` (empty without `[rdf]`).
    pub rdf: Vec<crate::observe::rdf::RdfRow>,
    /// The rows of `velocities.csv` (empty without `[velocities]`).
    pub velocities: Vec<crate::observe::velocities::VelocityRow>,
    /// The rows of `msd.csv` (empty without `[msd]`).
    pub msd: Vec<crate::observe::msd::MsdRow>,
}

/// `timeseries.csv`: a provenance comment line (`#`), the column names, one row per
/// scheduled instant (columns as [`crate::observe::series`] documents them).
pub fn timeseries_csv(out: &RunOutput) -> Vec<u8> {
    let mut buf = provenance_line(&out.summary);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(out.timeseries.columns())
        .expect("writing to memory cannot fail");
    for r in out.timeseries.rows() {
        w.write_record(r.iter().map(|x| format!("{x:e}")))
            .expect("writing to memory cannot fail");
    }
    buf.extend(w.into_inner().expect("in-memory CSV writer"));
    buf
}

/// Writes `bytes` to `path` atomically (temporary file + rename).
///
/// # Errors
/// Any I/O error, with the path in the message.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let res = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if res.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    res.map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display())))
}

/// The profile table as CSV (columns as [`ProfileRow`]).
pub fn profiles_csv(rows: &[ProfileRow]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)
            .expect("serialising a profile row to memory cannot fail");
    }
    w.into_inner().expect("in-memory CSV writer")
}

/// A snapshot of the disks to scale (like the paper's Fig. 1): small disks dark, larger
/// species lighter, bath lines marked in red. `z` points up. Spheres are drawn as their
/// projection on the x–z plane, the far ones (large `y`) first and paler, so that the
/// near ones cover them.
pub fn snapshot_svg(scene: &Scene, out: &RunOutput) -> String {
    let [lx, ly] = scene.box_l;
    let depth = scene.box_y;
    let scale = 640.0 / lx.max(ly);
    let (w, h) = (lx * scale, ly * scale);
    let ns = scene.species.len();
    let mut order: Vec<usize> = (0..ns).collect();
    order.sort_by(|&a, &b| scene.species[a].radius.total_cmp(&scene.species[b].radius));
    let shade = |s: usize| {
        let rank = order.iter().position(|&k| k == s).unwrap_or(0);
        if ns == 1 {
            "#202020".to_string()
        } else {
            let g = 32 + (rank * 160) / (ns - 1);
            format!("#{g:02x}{g:02x}{g:02x}")
        }
    };
    let mut s = String::new();
    s.push_str(&format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.2} {h:.2}\">\n"
    ));
    s.push_str(&format!(
        "<!-- scene {} seed {} collisions {} commit {} -->\n",
        out.summary.scene, out.summary.seed, out.summary.collisions, out.summary.commit
    ));
    s.push_str(&format!(
        "<rect width=\"{w:.2}\" height=\"{h:.2}\" fill=\"white\" stroke=\"black\"/>\n"
    ));
    // (x, z, radius, species, paleness in [0, 1)): disks as they are, spheres far first.
    let mut shapes: Vec<(f64, f64, f64, u32, f64)> = out
        .final_particles
        .iter()
        .map(|q| (q.x[0], q.x[1], q.radius, q.species, 0.0))
        .collect();
    if let Some(dy) = depth {
        let mut s3: Vec<&Particle<3>> = out.final_spheres.iter().collect();
        s3.sort_by(|a, b| b.x[1].total_cmp(&a.x[1]));
        shapes.extend(
            s3.iter()
                .map(|q| (q.x[0], q.x[2], q.radius, q.species, 0.6 * q.x[1] / dy)),
        );
    }
    let pale = |fill: &str, f: f64| -> String {
        if f <= 0.0 {
            return fill.to_string();
        }
        let g = u8::from_str_radix(&fill[1..3], 16).unwrap_or(32) as f64;
        let g = (g + f * (255.0 - g)) as u8;
        format!("#{g:02x}{g:02x}{g:02x}")
    };
    for &(qx, qz, radius, species, f) in &shapes {
        let r = radius * scale;
        let fill = pale(&shade(species as usize), f);
        // Periodic images for disks that straddle an edge.
        for ox in [-lx, 0.0, lx] {
            for oy in [-ly, 0.0, ly] {
                let x = qx + ox;
                let y = qz + oy;
                if x + radius < 0.0 || x - radius > lx || y + radius < 0.0 || y - radius > ly {
                    continue;
                }
                s.push_str(&format!(
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{r:.2}\" fill=\"{fill}\" stroke=\"#000\" stroke-width=\"0.4\"/>\n",
                    x * scale,
                    (ly - y) * scale
                ));
            }
        }
    }
    for l in &scene.lines {
        let y = (ly - l.z) * scale;
        s.push_str(&format!(
            "<line x1=\"0\" y1=\"{y:.2}\" x2=\"{w:.2}\" y2=\"{y:.2}\" stroke=\"#d00\" stroke-width=\"1.5\" stroke-dasharray=\"6 3\"/>\n"
        ));
    }
    s.push_str("</svg>\n");
    s
}

/// The power one bath line injects (see [`RunSummary::line_power`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinePower {
    /// Height of the line.
    pub z: f64,
    /// Its temperature.
    pub temperature: f64,
    /// Energy injected during production.
    pub energy: f64,
    /// Energy per unit time and unit length of line.
    pub power_per_length: f64,
}

/// One row of `species.csv`.
#[derive(serde::Serialize)]
struct SpeciesRow<'a> {
    species: &'a str,
    count: usize,
    radius: f64,
    mass: f64,
    radius_min: f64,
    radius_mean: f64,
    radius_max: f64,
    radius_sd: f64,
    class_low: f64,
    class_high: f64,
    temperature: f64,
    temperature_se: f64,
    final_kinetic_energy: f64,
}

/// `species.csv`: one row per species or size class (count, radius — the largest of
/// a distribution —, mean mass, the radii's min, mean, max and standard deviation, the
/// class edges (NaN outside a size class), time-averaged temperature with its block SE,
/// final kinetic energy).
pub fn species_csv(scene: &Scene, out: &RunOutput) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for s in &scene.species {
        let t = out.summary.temperature_by_species.get(&s.name);
        let radii: Vec<f64> = (0..s.count).map(|j| s.radius_of(j)).collect();
        let n = radii.len().max(1) as f64;
        let mean = radii.iter().sum::<f64>() / n;
        let sd = (radii.iter().map(|a| (a - mean) * (a - mean)).sum::<f64>() / n).sqrt();
        let [lo, hi] = s.class_range.unwrap_or([f64::NAN; 2]);
        w.serialize(SpeciesRow {
            species: &s.name,
            count: s.count,
            radius: s.radius,
            mass: s.mass,
            radius_min: s.min_radius(),
            radius_mean: mean,
            radius_max: s.radius,
            radius_sd: sd,
            class_low: lo,
            class_high: hi,
            temperature: t.map_or(f64::NAN, |t| t.mean),
            temperature_se: t.map_or(f64::NAN, |t| t.se),
            final_kinetic_energy: out
                .summary
                .kinetic_energy_by_species
                .get(&s.name)
                .copied()
                .unwrap_or(f64::NAN),
        })
        .expect("serialising a species row to memory cannot fail");
    }
    w.into_inner().expect("in-memory CSV writer")
}

/// The `#` comment line that opens the observers' CSV files: version, commit, scene and
/// seed (CSV readers skip it with `comment = '#'`; `edmd plot` does).
fn provenance_line(s: &RunSummary) -> Vec<u8> {
    format!(
        "# granular-edmd {} commit {} scene {:?} seed {}\n",
        s.version, s.commit, s.scene, s.seed
    )
    .into_bytes()
}

/// Rows as CSV after the provenance line, one column per field.
fn rows_csv<T: Serialize>(s: &RunSummary, rows: &[T]) -> std::io::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(provenance_line(s));
    for r in rows {
        w.serialize(r).map_err(std::io::Error::other)?;
    }
    w.into_inner()
        .map_err(|e| std::io::Error::other(e.to_string()))
}

/// `profiles.json`: the profile rows with the run's provenance.
pub fn profiles_json(out: &RunOutput) -> Vec<u8> {
    let s = &out.summary;
    let v = serde_json::json!({
        "schema": "granular-edmd profiles v1: rows as in profiles.csv (README, Output files)",
        "scene": s.scene, "seed": s.seed, "version": s.version, "commit": s.commit,
        "collisions": s.collisions, "profile_samples": s.profile_samples,
        "rows": out.profiles,
    });
    serde_json::to_vec_pretty(&v).expect("profile rows serialise")
}

/// Writes `summary.json`, `profiles.csv`, `timeseries.csv`, `profiles.json`,
/// `species.csv`, `snapshot.svg` and the named observers' `rdf.csv`, `velocities.csv`,
/// `msd.csv` into `dir`, each atomically; `summary.json` last, so its presence
/// means the set is complete.
///
/// # Errors
/// Any I/O error, naming the file.
pub fn write_outputs(dir: &Path, scene: &Scene, out: &RunOutput) -> std::io::Result<()> {
    let json = serde_json::to_vec_pretty(&out.summary).map_err(std::io::Error::other)?;
    write_atomic(&dir.join("profiles.csv"), &profiles_csv(&out.profiles))?;
    write_atomic(&dir.join("timeseries.csv"), &timeseries_csv(out))?;
    let s = &out.summary;
    if !out.velocities.is_empty() {
        write_atomic(&dir.join("velocities.csv"), &rows_csv(s, &out.velocities)?)?;
    }
    if !out.rdf.is_empty() {
        write_atomic(&dir.join("rdf.csv"), &rows_csv(s, &out.rdf)?)?;
    }
    if !out.msd.is_empty() {
        write_atomic(&dir.join("msd.csv"), &rows_csv(s, &out.msd)?)?;
    }
    write_atomic(&dir.join("profiles.json"), &profiles_json(out))?;
    write_atomic(&dir.join("species.csv"), &species_csv(scene, out))?;
    write_atomic(
        &dir.join("snapshot.svg"),
        snapshot_svg(scene, out).as_bytes(),
    )?;
    write_atomic(&dir.join("summary.json"), &json)?;
    Ok(())
}

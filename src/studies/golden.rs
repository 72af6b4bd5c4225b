//! Golden profiles: reference density and temperature profiles of the paper's nine
//! cases, stored with their provenance, and the statistical comparison of fresh runs
//! (other seeds, usually shorter) against them.

use crate::core::engine::Control;
use crate::io::scene::Scene;
use crate::observe::ProfileRow;
use crate::observe::stats::MeanSe;
use crate::run::{RunOptions, RunSummary, run_scene};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};
use std::path::Path;

/// The nine cases: Fig. 2 (T2/T1 = 1) and Fig. 3 (r = 0.99), by scene file stem.
pub const CASES: [&str; 9] = [
    "fig2-r1.00",
    "fig2-r0.95",
    "fig2-r0.90",
    "fig2-r0.60",
    "fig3-t1",
    "fig3-t2",
    "fig3-t3",
    "fig3-t5",
    "fig3-t9",
];

/// Seed of the golden runs (fresh comparison runs use other seeds).
pub const GOLDEN_SEED: u64 = 1;

/// A stored golden case.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GoldenFile {
    /// Case name (scene file stem).
    pub case: String,
    /// Crate version, commit, seed, collisions, RNG, wall time.
    pub provenance: Provenance,
    /// The scene text the run used.
    pub scene_toml: String,
    /// Profiles.
    pub profiles: Vec<ProfileRow>,
    /// Clustering index.
    pub clustering: MeanSe,
    /// Time-averaged temperature per species.
    pub temperature_by_species: std::collections::BTreeMap<String, MeanSe>,
}

/// Where a golden file came from.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Provenance {
    /// Crate version.
    pub version: String,
    /// Git commit.
    pub commit: String,
    /// Scene file.
    pub scene: String,
    /// Seed.
    pub seed: u64,
    /// Warm-up collisions.
    pub warmup_collisions: u64,
    /// All collisions.
    pub collisions: u64,
    /// Random number generator.
    pub rng: String,
    /// Profile samples.
    pub samples: usize,
    /// Wall seconds of the run.
    pub wall_seconds: f64,
    /// The command that made it.
    pub command: String,
}

impl GoldenFile {
    /// Builds a golden file from a finished run.
    pub fn from_run(
        case: &str,
        scene_toml: String,
        s: &RunSummary,
        rows: Vec<ProfileRow>,
        command: &str,
    ) -> Self {
        GoldenFile {
            case: case.into(),
            provenance: Provenance {
                version: s.version.clone(),
                commit: s.commit.clone(),
                scene: format!("scenes/{case}.toml"),
                seed: s.seed,
                warmup_collisions: s.warmup_collisions,
                collisions: s.collisions,
                rng: s.rng.clone(),
                samples: s.profile_samples,
                wall_seconds: s.wall_seconds,
                command: command.into(),
            },
            scene_toml,
            profiles: rows,
            clustering: s.clustering,
            temperature_by_species: s.temperature_by_species.clone(),
        }
    }

    /// Reads `dir/CASE.json`.
    ///
    /// # Errors
    /// I/O or JSON errors, naming the file.
    pub fn load(dir: &Path, case: &str) -> Result<Self, String> {
        let p = dir.join(format!("{case}.json"));
        let t = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        serde_json::from_str(&t).map_err(|e| format!("{}: {e}", p.display()))
    }
}

/// Runs one case of the golden set from `scenes_dir`.
///
/// # Errors
/// Scene or run errors as text.
pub fn run_case(
    scenes_dir: &Path,
    case: &str,
    opts: RunOptions,
    ctl: &mut Control,
) -> Result<(String, crate::run::RunOutput), String> {
    let path = scenes_dir.join(format!("{case}.toml"));
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let scene = Scene::from_toml(&text, case).map_err(|e| format!("{}: {e}", path.display()))?;
    let out = run_scene(&scene, opts, ctl).map_err(|e| format!("{case}: {e}"))?;
    Ok((text, out))
}

/// Comparison of a fresh profile set with a golden one.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// Case.
    pub case: String,
    /// Quantity compared (`density` or `temperature`).
    pub quantity: String,
    /// Slices compared.
    pub compared: usize,
    /// Largest `|z|`, `z = (fresh − golden)/√(se_f² + se_g²)`.
    pub max_abs_z: f64,
    /// Where it is (species and Z).
    pub worst: String,
    /// `Σ z²` over the slices.
    pub chi2: f64,
    /// Threshold on `|z|`.
    pub threshold: f64,
    /// Whether `max |z|` is within the threshold.
    pub pass: bool,
}

/// Threshold on the largest `|z|` of `m` comparisons at family-wise false-alarm rate
/// `alpha` (Bonferroni, valid under any correlation between slices), with Student-t
/// tails of `dof` degrees of freedom for the block-estimated standard errors.
pub fn bonferroni_t(alpha: f64, m: usize, dof: f64) -> f64 {
    let t = StudentsT::new(0.0, 1.0, dof).expect("dof > 0");
    t.inverse_cdf(1.0 - alpha / (2.0 * m as f64))
}

/// Compares `fresh` with `golden` for one quantity; slices whose golden value has no
/// finite SE are skipped.
pub fn compare(
    case: &str,
    quantity: &str,
    golden: &[ProfileRow],
    fresh: &[ProfileRow],
    threshold: f64,
) -> Comparison {
    let mut max = 0.0f64;
    let mut worst = String::new();
    let mut chi2 = 0.0;
    let mut n = 0;
    for (g, f) in golden.iter().zip(fresh) {
        let (gv, gs, fv, fs) = match quantity {
            "density" => (g.density, g.density_se, f.density, f.density_se),
            _ => (
                g.temperature,
                g.temperature_se,
                f.temperature,
                f.temperature_se,
            ),
        };
        let s = (gs * gs + fs * fs).sqrt();
        if !(s.is_finite() && s > 0.0 && gv.is_finite() && fv.is_finite()) {
            continue;
        }
        let z = (fv - gv) / s;
        chi2 += z * z;
        n += 1;
        if z.abs() > max {
            max = z.abs();
            worst = format!("{} at Z = {}", g.species, g.z_paper);
        }
    }
    Comparison {
        case: case.into(),
        quantity: quantity.into(),
        compared: n,
        max_abs_z: max,
        worst,
        chi2,
        threshold,
        pass: max <= threshold,
    }
}

/// Whether a paper case has the exact half-box symmetry `Z → Z + 40` (the two lines
/// swap): the T2/T1 = 1 cases, `fig2-*` and `fig3-t1`.
pub fn has_half_box_symmetry(case: &str) -> bool {
    case.starts_with("fig2-") || case == "fig3-t1"
}

/// The profiles a regression compares. For the T2/T1 = 1 cases (`fig2-*`, `fig3-t1`) the
/// profile is averaged over the half-box shift `Z → Z + 40`, an exact symmetry there (the
/// two lines swap): large disks avoid the lines and cross between the two equivalent
/// slabs only rarely, so a short run's slab imbalance is not covered by its block errors.
/// Measured: at r = 0.60 the golden run keeps its cluster in one slab for all 3e8
/// collisions (ρ_S/⟨ρ_S⟩ 3.39 at Z = 35 against 0.34 at Z = 75; unsymmetrised max |z| =
/// 13.7 against a 3e6 run); at r = 0.90 a 3e6 run reached |z| = 7.55 at a peak. The
/// paper's mirror-symmetry claim is tested on the raw golden profiles. The temperature
/// of a slice pair is weighted by the two slices' densities (the temperature of the disks
/// in both): the plain mean of the two temperatures weighs a dilute hot slice as much as a
/// dense cold one and so depends on how the cluster splits between the slabs. At r = 0.60
/// it read 0.16 for the golden run near a line and 0.06–0.08 for runs of 2·10⁶ + 2·10⁶
/// collisions, χ²/n ≈ 19 over the profile and a largest |z| of 7.1–8.4 on six seeds
/// against the threshold 8.6; weighted, three of those runs give χ²/n ≈ 4.8 and |z| ≤ 5.6.
/// χ²/n stays above 1 there: at r = 0.60 a short run's block errors do not cover all its
/// slow fluctuations.
pub fn comparable(case: &str, rows: &[ProfileRow]) -> Vec<ProfileRow> {
    let symmetric = has_half_box_symmetry(case);
    let n = rows.len() / 2;
    if !symmetric || !n.is_multiple_of(2) {
        return rows.to_vec();
    }
    let mut out = rows.to_vec();
    for sp in 0..2 {
        for z in 0..n {
            let (a, b) = (&rows[sp * n + z], &rows[sp * n + (z + n / 2) % n]);
            let o = &mut out[sp * n + z];
            o.density = 0.5 * (a.density + b.density);
            o.density_se = 0.5 * a.density_se.hypot(b.density_se);
            o.density_rel = 0.5 * (a.density_rel + b.density_rel);
            // The temperature of the two slices together: weighted by their counts
            // (Σ energy / Σ count), not the plain mean of two ratios, which depends on
            // how a cluster splits between the slabs (see above).
            // Two empty slices give NaN, as their temperatures are; `compare` skips it.
            let (wa, wb) = (a.density, b.density);
            o.temperature = (wa * a.temperature + wb * b.temperature) / (wa + wb);
            o.temperature_se = (wa * a.temperature_se).hypot(wb * b.temperature_se) / (wa + wb);
        }
    }
    out
}

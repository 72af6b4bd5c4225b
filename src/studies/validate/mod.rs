//! The statistical validation suite (PHYSICS.md §1–§6). Each check reports
//! its measured value, standard error, theory value with source, tolerance, z-score
//! and verdict. `quick` runs shortened versions for `cargo test`.
//!
//! Tolerance policy (PHYSICS.md §5.1): pass if `|x − x_th| ≤ √((k·SE)² + δ_th²)`, with
//! `δ_th` the theory's stated accuracy and `k = K_SIGMA = 4.5`: a two-sided false-alarm
//! rate of 7e-6 per check, under 2e-4 for the whole suite of about 30 checks.

use crate::core::engine::{Control, Engine, NoObserver, Stop};
use crate::effects::{Baths, Constant, Elastic, Ghost, Lines, NoBaths, PairRule, Tc, dynamics_rng};
use crate::io::scene::{Checker, Scene};
use crate::observe::stats::{MeanSe, mean_se};
use crate::run::build_system;
use crate::theory;
use serde::Serialize;

mod baths;
mod cooling;
mod equilibrium;
mod kinetic;
mod long_runs;
mod rough;
mod shear;
mod sizes;
mod spheres;
mod spheres_gravity;
mod spheres_hcs;
mod spheres_rough;
mod spheres_walls;
mod structure;
mod transients;
mod wall_contacts;
mod walls;

use baths::bath_checks;
pub use baths::pzz_check;
use cooling::cooling_checks;
pub use cooling::{
    COOLING_ESTIMATOR_NOTE, COOLING_FLOW_MODES, CoolingPoint, HCS_BOX, HCS_MIXTURE, cooling_series,
    haff_check, hcs_mixture, tc_fraction_in_cooling,
};
use equilibrium::equilibrium_checks;
pub use equilibrium::{KS_CRIT_1E4, ks_exp};
pub use kinetic::{
    THERMAL_DIFFUSION_SCENE, THERMAL_DIFFUSION_SEED, thermal_diffusion_checks,
    thermal_diffusion_factor,
};
use long_runs::long_run_checks;
pub use rough::{
    DILUTE_N, DILUTE_NU, ROUGH_CASES, ROUGH_DESIGN_NOTE, ROUGH_Q, ROUGH_R, ROUGH_RATES_CASE,
    boltzmann_check, rough_checks, rough_cooling_curves, rough_cooling_curves_seeded,
    rough_shear_length, settle,
};
pub use shear::{
    SHEAR_SEED, USF_STATES, VISCOSITY_SEED, shear_checks, usf_scene, usf_state_checks,
};
pub use sizes::{EQUIPARTITION_SEED, POLY_SEED, equipartition_scene, poly_scene, size_checks};
pub use spheres::{
    SphereEngine, bath_plane_check, cube_for, ks_gamma32, sphere_checks, sphere_engine,
    sphere_long_run_checks, sphere_text,
};
pub use spheres_gravity::{
    barometric_checks3, contact_theorem_checks3, hydrostatic_check3, sphere_wall_checks,
};
pub use spheres_hcs::{
    SpherePoint, sphere_cooling_checks, sphere_cooling_replica, sphere_cooling_replica_with,
};
pub use spheres_rough::{
    DENSE_SPHERES, DILUTE_SPHERES, ROUGH_SPHERE_Q, ROUGH_SPHERE_STATES, boltzmann_check3,
    rough_sphere_checks, rough_sphere_curves, rough_sphere_shear_length, settle3,
};
pub use spheres_walls::{knudsen_checks, knudsen_checks_with, knudsen_scene3};
pub use structure::{STRUCTURE_SEED, contact_routes, msd_checks, rdf_scene};
pub use transients::{
    HCS_STABLE, HCS_UNSTABLE, KNUDSEN_SCENE, SHEAR_WINDOW, TRANSIENT_SEED, TRANSIENTS_NOTE,
    haff_from_scene, shear_growth, shear_growth_theory, shear_runs,
};
pub use wall_contacts::{
    CONTACT_SEED, VIBRATION_SEED, VIBRATION_SPEED, contact_theorem_checks,
    contact_theorem_checks_with, vibrating_input_check, vibrating_input_scene,
};
pub use walls::{
    KNUDSEN_SEED, barometric_checks, barometric_fraction, gravity_checks, hard_wall_checks,
    hydrostatic_check, hydrostatic_check_seeded, ideal_energy, knudsen_check, knudsen_scene,
    scene_walls, thermal_equipartition_checks,
};

/// Number of standard errors a statistical check may be off (see the module docs).
pub const K_SIGMA: f64 = 4.5;

/// One validation check.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// Group (file name under `validation/`).
    pub group: String,
    /// What is checked.
    pub name: String,
    /// Measured value.
    pub measured: f64,
    /// Its standard error (0 for exact identities).
    pub se: f64,
    /// Theory value.
    pub theory: f64,
    /// Source of the theory value.
    pub source: String,
    /// Allowed `|measured − theory|`.
    pub tolerance: f64,
    /// `(measured − theory)/SE` (0 when SE is 0).
    pub z: f64,
    /// Verdict.
    pub pass: bool,
    /// Remarks: run length, what limits the check.
    pub note: String,
    /// What was found about this check's range of validity while building it: shown in
    /// the report when the check fails (engine, estimator or theory at fault).
    pub diagnosis: String,
}

fn check(
    group: &str,
    name: &str,
    m: MeanSe,
    theory: f64,
    delta_th: f64,
    source: &str,
    note: String,
) -> Check {
    let tol = ((K_SIGMA * m.se).powi(2) + delta_th * delta_th).sqrt();
    Check {
        group: group.into(),
        name: name.into(),
        measured: m.mean,
        se: m.se,
        theory,
        source: source.into(),
        tolerance: tol,
        z: if m.se > 0.0 {
            (m.mean - theory) / m.se
        } else {
            0.0
        },
        pass: (m.mean - theory).abs() <= tol && m.mean.is_finite(),
        note,
        diagnosis: String::new(),
    }
}

/// A check that passes when `measured ≤ tolerance`: a largest |z| against a
/// Bonferroni threshold, or a round-off error against its bound (no SE, no theory
/// value).
fn bound(
    group: &str,
    name: &str,
    measured: f64,
    tolerance: f64,
    source: &str,
    note: String,
) -> Check {
    Check {
        group: group.into(),
        name: name.into(),
        measured,
        se: 0.0,
        theory: 0.0,
        source: source.into(),
        tolerance,
        z: 0.0,
        pass: measured <= tolerance,
        note,
        diagnosis: String::new(),
    }
}

/// A quantity against collisions per particle, its mean over seeds with SE, and the
/// theory's value.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SeedCurve {
    /// Legend label.
    pub label: String,
    /// Collisions per particle.
    pub c: Vec<f64>,
    /// Mean over the seeds.
    pub mean: Vec<f64>,
    /// Its SE.
    pub se: Vec<f64>,
    /// The theory's value.
    pub theory: f64,
}

/// Raw data kept for plots.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Raw {
    /// Reduced energies `m v²/(2T)` of the elastic monodisperse gas at ν = 0.2 (pooled snapshots).
    pub reduced_energy: Vec<f64>,
    /// Velocity components `v_x √(m/T)` of the same gas.
    pub velocity_component: Vec<f64>,
    /// `(ν, Z measured, SE)` of the monodisperse equation-of-state runs.
    pub eos: Vec<(f64, f64, f64)>,
    /// `(r, C, ⟨ln T⟩, SE)` of the cooling runs.
    pub haff: Vec<(f64, f64, f64, f64)>,
    /// `(r, γ measured, SE, γ Garzó–Dufty)`.
    pub gamma: Vec<(f64, f64, f64, f64)>,
    /// `(r, C, γ relative to the flow, SE, γ lab frame, SE)` of the same runs.
    pub gamma_curve: Vec<(f64, f64, f64, f64, f64, f64)>,
    /// The cooling scenes of the transients group: label and `[C, ⟨ln T⟩, ⟨ln(E_shear/T)⟩]`.
    pub hcs_scenes: Vec<(String, [Vec<f64>; 3])>,
    /// The paper mixture's rdf in equilibrium (structure group; species renamed small,
    /// large) and the contact values from its collision rates, `(pair, g, SE)`.
    pub structure_rdf: Vec<crate::observe::rdf::RdfRow>,
    /// Contact values from the collision rates of the same run, `(pair, g, SE)`.
    pub structure_rate_contacts: Vec<(String, f64, f64)>,
    /// Velocity distributions: the paper mixture in equilibrium (structure group) and
    /// the stable cooling scene in its cooling state (transients group), species
    /// labelled with the state.
    pub velocities: Vec<crate::observe::velocities::VelocityRow>,
    /// MSD tables of the structure runs, species labelled with the state.
    pub msd: Vec<crate::observe::msd::MsdRow>,
    /// `a2` against C of the cooling scenes (mean over seeds), theory: the van
    /// Noije–Ernst value plus the scene's finite-N offset.
    pub hcs_a2: Vec<SeedCurve>,
    /// `T_L/T_S` against C of the mixture cooling scene (relative to the flow), theory:
    /// Garzó–Dufty.
    pub hcs_ratio: Option<SeedCurve>,
    /// The thermal-diffusion run against the theory without its heat-flux terms (a
    /// deliberately incomplete theory: it must fail).
    pub thermal_diffusion_without_heat_flux: Option<Check>,
}

impl Raw {
    /// Appends another run's raw data (groups run side by side each fill their own;
    /// merged in [`GROUPS`] order they equal one sequential run's).
    pub fn merge(&mut self, other: Raw) {
        let Raw {
            reduced_energy,
            velocity_component,
            eos,
            haff,
            gamma,
            gamma_curve,
            hcs_scenes,
            structure_rdf,
            structure_rate_contacts,
            velocities,
            msd,
            hcs_a2,
            hcs_ratio,
            thermal_diffusion_without_heat_flux,
        } = other;
        self.reduced_energy.extend(reduced_energy);
        self.velocity_component.extend(velocity_component);
        self.eos.extend(eos);
        self.haff.extend(haff);
        self.gamma.extend(gamma);
        self.gamma_curve.extend(gamma_curve);
        self.hcs_scenes.extend(hcs_scenes);
        self.structure_rdf.extend(structure_rdf);
        self.structure_rate_contacts.extend(structure_rate_contacts);
        self.velocities.extend(velocities);
        self.msd.extend(msd);
        self.hcs_a2.extend(hcs_a2);
        self.hcs_ratio = hcs_ratio.or(self.hcs_ratio.take());
        self.thermal_diffusion_without_heat_flux =
            thermal_diffusion_without_heat_flux.or(self.thermal_diffusion_without_heat_flux.take());
    }
}

/// Sizes of the runs.
#[derive(Clone, Copy, Debug)]
pub struct Size {
    /// Equilibrium blocks.
    pub blocks: usize,
    /// Collisions per particle per block.
    pub block_cpp: f64,
    /// Cooling replicas.
    pub replicas: usize,
    /// Ideal-gas run time.
    pub ideal_time: f64,
    /// Collisions of the long elastic run.
    pub long_collisions: u64,
    /// Collisions of the hard-wall run (half of them for the thermal-wall mixture).
    pub wall_collisions: u64,
    /// Run time of the Knudsen gas.
    pub knudsen_time: f64,
    /// Collisions of the thermal-diffusion run.
    pub kinetic_collisions: u64,
    /// Collisions of each radial-distribution run.
    pub structure_collisions: u64,
    /// Collisions of each inelastic shear state.
    pub shear_collisions: u64,
    /// Disks of each elastic viscosity run (500 collisions per disk each: the shear
    /// heats the gas and `a*` falls as it does, so precision comes from more disks).
    pub viscosity_disks: usize,
    /// Collisions of each long sheared identity run (four of them).
    pub shear_long_collisions: u64,
}

impl Size {
    /// Full-length runs for `edmd validate`.
    pub fn full() -> Self {
        Size {
            blocks: 100,
            block_cpp: 50.0,
            replicas: 400,
            ideal_time: 60_000.0,
            long_collisions: 100_000_000,
            wall_collisions: 20_000_000,
            knudsen_time: 40_000.0,
            kinetic_collisions: 40_000_000,
            structure_collisions: 20_000_000,
            shear_collisions: 4_000_000,
            viscosity_disks: 16_000,
            shear_long_collisions: 100_000_000,
        }
    }
    /// Shortened runs for `cargo test`: each tolerance follows from the run's own SE,
    /// so a shorter run is as strict in its false-alarm rate and less sensitive.
    pub fn quick() -> Self {
        Size {
            blocks: 40,
            block_cpp: 10.0,
            replicas: 48,
            ideal_time: 6_000.0,
            long_collisions: 1_000_000,
            wall_collisions: 1_500_000,
            knudsen_time: 2_000.0,
            kinetic_collisions: 6_000_000,
            structure_collisions: 500_000,
            shear_collisions: 200_000,
            viscosity_disks: 1_000,
            shear_long_collisions: 100_000,
        }
    }
}

fn scene_text(species: &[(f64, f64, usize)], l: f64, seed: u64, extra: &str) -> String {
    let mut t = format!("version = 1\nseed = {seed}\n[box]\nlx = {l}\nly = {l}\n");
    for (k, (a, m, n)) in species.iter().enumerate() {
        t += &format!("[[species]]\nname = \"s{k}\"\nradius = {a}\nmass = {m}\ncount = {n}\n");
    }
    t + extra
}

fn box_for(species: &[(f64, f64, usize)], nu: f64) -> f64 {
    let area: f64 = species
        .iter()
        .map(|(a, _, n)| std::f64::consts::PI * a * a * *n as f64)
        .sum();
    (area / nu).sqrt()
}

fn engine_for<P: PairRule, B: Baths>(text: &str, rule: P, baths: B) -> Engine<P, B> {
    let s = Scene::from_toml(text, "validate").expect("validation scenes are valid");
    Engine::new(
        build_system(&s, rule, baths).expect("placement"),
        Checker::Off,
    )
}

fn run_to<P: PairRule, B: Baths, F: crate::core::seams::Flight, W: crate::core::seams::Boundary>(
    e: &mut Engine<P, B, F, W>,
    collisions: u64,
) {
    let stop = Stop {
        collisions,
        time: None,
    };
    run_stop(e, stop, crate::core::engine::StopReason::Collisions);
}

/// Runs `e` to `stop`, which must end the run for the reason `want`.
fn run_stop<
    P: PairRule,
    B: Baths,
    F: crate::core::seams::Flight,
    W: crate::core::seams::Boundary,
>(
    e: &mut Engine<P, B, F, W>,
    stop: Stop,
    want: crate::core::engine::StopReason,
) {
    let why = e
        .run(stop, &mut NoObserver, &mut Control::none())
        .expect("validation runs do not fail");
    assert_eq!(why, want, "validation run ended early");
}

/// Collision rates per particle of species `i` with species `j` over an interval of
/// length `dt`, from the pair counts (upper triangle, row-major) before and after it and
/// the number of particles by species: a collision within a species counts for both.
fn pair_rates(before: &[u64], after: &[u64], counts: &[f64], dt: f64) -> Vec<Vec<f64>> {
    let ns = counts.len();
    (0..ns)
        .map(|i| {
            (0..ns)
                .map(|j| {
                    let (a, b) = if i <= j { (i, j) } else { (j, i) };
                    let c = (after[a * ns + b] - before[a * ns + b]) as f64;
                    let per = if i == j { 2.0 * c } else { c };
                    per / (counts[i] * dt)
                })
                .collect()
        })
        .collect()
}

/// Runs `e` for `collisions` more collisions; returns the pair counts before, the virial
/// accumulated and the time elapsed (one block of the equilibrium checks).
fn virial_block<P: PairRule, B: Baths>(
    e: &mut Engine<P, B>,
    collisions: u64,
) -> (Vec<u64>, f64, f64) {
    let (c0, v0, t0) = (
        e.sys.tally.pair_collisions.clone(),
        e.sys.tally.virial.value(),
        e.time(),
    );
    let target = e.sys.tally.collisions + collisions;
    run_to(e, target);
    (c0, e.sys.tally.virial.value() - v0, e.time() - t0)
}

/// The check groups, in the order the suite runs and reports them.
pub const GROUPS: [&str; 13] = [
    "equilibrium",
    "structure",
    "cooling",
    "transients",
    "baths",
    "long-run",
    "walls",
    "rough",
    "sizes",
    "shear",
    "kinetic",
    "spheres",
    "rough-spheres",
];

/// The checks of one group (a name of [`GROUPS`]); raw data for the plots go to `raw`.
/// `None` for an unknown name.
pub fn run_group(group: &str, size: Size, raw: &mut Raw) -> Option<Vec<Check>> {
    Some(match group {
        "equilibrium" => equilibrium_checks(size, raw),
        "structure" => structure::structure_checks(size, raw),
        "cooling" => cooling_checks(size, raw),
        "transients" => transients::transient_checks(size, raw),
        "baths" => bath_checks(size),
        "long-run" => {
            let mut v = long_run_checks(size);
            v.extend(long_runs::gravity_long_run_checks(size.long_collisions));
            v.extend(long_runs::shear_long_run_checks(size.shear_long_collisions));
            v
        }
        "walls" => walls::wall_checks(size),
        "rough" => rough_checks(size),
        "sizes" => sizes::size_checks(size),
        "shear" => shear_checks(size),
        "kinetic" => {
            let [td, without] =
                thermal_diffusion_checks(size.kinetic_collisions, THERMAL_DIFFUSION_SEED);
            raw.thermal_diffusion_without_heat_flux = Some(without);
            vec![td]
        }
        "spheres" => sphere_checks(size),
        "rough-spheres" => rough_sphere_checks(size),
        _ => return None,
    })
}

/// All checks, grouped; with raw data for the plots.
pub fn run_all(size: Size) -> (Vec<Check>, Raw) {
    let mut raw = Raw::default();
    let mut all = vec![];
    for g in GROUPS {
        all.extend(run_group(g, size, &mut raw).expect("a known group"));
    }
    (all, raw)
}

/// A markdown table of checks.
pub fn table(checks: &[Check]) -> String {
    let mut s = String::from(
        "| group | check | measured | SE | theory | tolerance | z | pass | source | notes |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in checks {
        s += &format!(
            "| {} | {} | {:.6} | {:.2e} | {:.6} | {:.2e} | {:.2} | {} | {} | {} |\n",
            c.group,
            c.name,
            c.measured,
            c.se,
            c.theory,
            c.tolerance,
            c.z,
            if c.pass { "yes" } else { "**NO**" },
            c.source,
            c.note
        );
    }
    s
}

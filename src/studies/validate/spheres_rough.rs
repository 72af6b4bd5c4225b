//! Rough spheres (PHYSICS-3D.md §1, §5): the mean-field rates of their homogeneous
//! cooling against a Monte Carlo average of the engine's collision rule, the elastic
//! perfectly rough gas (`r = β = 1`) relaxing to and holding equipartition over six
//! degrees of freedom, and the HCS ratio `T_rot/T_tr` of a dilute gas against the
//! homogeneous Boltzmann equation solved by DSMC ([`th3::boltzmann_dsmc`]), and of a
//! denser one against the mean field ([`RoughCooling3`]).
//!
//! Temperatures are those of the whole box, `T_tr = Σ m v²/(3(N − 1))` (zero total
//! momentum) and `T_rot = Σ I |ω|²/(3N)` (the spins carry no such constraint).

use super::spheres::{cube_for, run3, sphere_engine, sphere_text};
use super::spheres_hcs::{SpherePoint, sphere_cooling_replica_with};
use super::*;
use crate::effects::rough::{Rough, Spin};
use crate::theory::spheres::{self as th3, RoughCooling3};

const G: &str = "rough-spheres";
/// Reduced moment of inertia of the rough-sphere checks (the uniform sphere).
pub const ROUGH_SPHERE_Q: f64 = 0.4;
/// `(r, β)` of the HCS ratio checks: the three states tabulated in PHYSICS-3D.md §5.
pub const ROUGH_SPHERE_STATES: [(f64, f64); 3] = [(0.9, 0.0), (0.9, 0.5), (0.95, -0.5)];
/// Volume fraction and size of the dilute rough gas held against the Boltzmann equation.
pub const DILUTE_SPHERES: (usize, f64) = (400, 0.002);
/// Spheres and volume fraction of the denser gas held against the mean field.
pub const DENSE_SPHERES: (usize, f64) = (400, 0.05);
/// Seed of the equilibrium run of the elastic perfectly rough gas.
pub const ROUGH_SPHERE_SEED: u64 = 350;

/// Collisions per sphere from equipartition after which the mean-field ratio is within
/// 1 % of its asymptote (whole numbers; from the theory alone).
pub fn settle3(co: &RoughCooling3) -> f64 {
    super::rough::settle_with(co.ratio(), |c| co.evolve(1.0, 1.0, c))
}

/// `L_c` of the rough-sphere gas `(r, β)` at volume fraction `phi` (unit radii): the
/// smooth formula at the effective restitution of the same late cooling rate per
/// collision, `1 − r_eff² = 4 (A − B R)`.
pub fn rough_sphere_shear_length(r: f64, beta: f64, phi: f64) -> f64 {
    let co = RoughCooling3::new(r, beta, ROUGH_SPHERE_Q);
    let r_eff = (1.0 - 4.0 * co.decay()).max(0.0).sqrt();
    th3::shear_critical_length(phi, 2.0, r_eff)
}

/// Freely cooling rough spheres (`r`, `beta`, `n` equal spheres at volume fraction
/// `phi`), spins at `spin_temperature` (`0`: at rest), replicas seeded `first_seed + k`,
/// checkpoints every `dc` collisions per sphere up to `c1`.
#[allow(clippy::too_many_arguments)]
pub fn rough_sphere_curves(
    r: f64,
    beta: f64,
    n: usize,
    phi: f64,
    spin_temperature: f64,
    replicas: usize,
    dc: f64,
    c1: f64,
    first_seed: u64,
) -> Vec<Vec<SpherePoint>> {
    let mono = [(1.0, 1.0, n)];
    let l = cube_for(&mono, phi);
    (0..replicas)
        .map(|k| {
            let seed = first_seed + k as u64;
            let spin = if spin_temperature > 0.0 {
                Spin::Thermal {
                    temperature: spin_temperature,
                    seed,
                }
            } else {
                Spin::Zero
            };
            let rule: Rough<Constant, 3> =
                Rough::new(Constant(r), vec![beta], vec![ROUGH_SPHERE_Q], spin);
            let text = sphere_text(&mono, l, None, seed, "");
            sphere_cooling_replica_with(&text, rule, dc, c1)
        })
        .collect()
}

/// Mean of the late `T_rot/T_tr` of each replica over the checkpoints at or after `c0`.
fn late_ratios(curves: &[Vec<SpherePoint>], c0: f64) -> Vec<f64> {
    curves
        .iter()
        .map(|rep| {
            let late: Vec<f64> = rep
                .iter()
                .filter(|p| p.c >= c0 - 1e-9)
                .map(|p| p.t_rot / p.t)
                .collect();
            late.iter().sum::<f64>() / late.len() as f64
        })
        .collect()
}

/// The rough-sphere checks (group `rough-spheres`).
pub fn rough_sphere_checks(size: Size) -> Vec<Check> {
    let mut out = vec![rates_check(size)];
    out.extend(equipartition_checks(size));
    for &(r, beta) in &ROUGH_SPHERE_STATES {
        out.push(boltzmann_check3(r, beta, beta, size));
    }
    for &(r, beta) in &ROUGH_SPHERE_STATES {
        out.push(mean_field_check3(r, beta, size));
    }
    out
}

/// The mean-field rates `dT_tr/dC`, `dT_rot/dC` against the engine's rule averaged over
/// Maxwellians ([`th3::monte_carlo_rates`], `replicas × 1000` weighted pairs at each of
/// four states): the largest |z| of the 8 against 4.5 (false-alarm rate 6e-5 for all 8).
fn rates_check(size: Size) -> Check {
    let samples = size.replicas * 1000;
    let states = [
        (0.9, 0.0, 1.0, 1.0),
        (0.95, 0.5, 1.0, 0.2),
        (0.7, -0.6, 1.0, 3.0),
        (0.9, 1.0, 2.0, 0.5),
    ];
    let mut zmax: f64 = 0.0;
    for (k, &(r, beta, tt, tr)) in states.iter().enumerate() {
        let (a, b) = RoughCooling3::new(r, beta, ROUGH_SPHERE_Q).rates(tt, tr);
        let (ma, mb) =
            th3::monte_carlo_rates(r, beta, ROUGH_SPHERE_Q, tt, tr, samples, 190 + k as u64);
        zmax = zmax
            .max(((ma.mean - a) / ma.se).abs())
            .max(((mb.mean - b) / mb.se).abs());
    }
    bound(
        G,
        "mean-field rates against Monte Carlo, spheres, largest |z|",
        zmax,
        K_SIGMA,
        "the rough-sphere rule averaged over Maxwellians, PHYSICS-3D.md §5",
        format!(
            "dT_tr/dC and dT_rot/dC at 4 states (r, β, T_tr, T_rot) = {states:?}, q = {ROUGH_SPHERE_Q}, {samples} weighted pairs each"
        ),
    )
}

/// The elastic perfectly rough gas (`r = β = 1`, q = 2/5, 500 spheres, φ = 0.2):
/// from spins at rest, `T_rot/T_tr` after one and two collisions per sphere against
/// the mean-field relaxation (`T_tr − T_rot` e-folds in `(3/8)(1 + q)²/q` collisions;
/// exact for any zero-mean isotropic spin distribution while the velocities are
/// Maxwellian, δ_th = 1 % for their departure), replicas seeded 7100 on; then one run
/// (seed [`ROUGH_SPHERE_SEED`]) after 40 collisions per sphere: `T_rot/T_tr` and each
/// component `⟨I ω_k²⟩/T_tr` at 1 (equipartition over `3(N − 1) + 3N` quadratic degrees
/// of freedom, exact), means of `size.blocks` blocks of `size.block_cpp` collisions
/// per sphere, one snapshot per collision per sphere.
fn equipartition_checks(size: Size) -> Vec<Check> {
    let (n, phi) = (500, 0.2);
    let co = RoughCooling3::new(1.0, 1.0, ROUGH_SPHERE_Q);
    let replicas = (size.replicas / 4).max(12);
    let curves = rough_sphere_curves(1.0, 1.0, n, phi, 0.0, replicas, 0.5, 2.0, 7100);
    let mut out = vec![];
    for c in [1.0, 2.0] {
        let k = (c / 0.5) as usize;
        let v: Vec<f64> = curves
            .iter()
            .map(|rep| {
                let (t0, p) = (rep[0].t, &rep[k]);
                let (a, b) = co.evolve(t0, 0.0, p.c);
                (p.t_rot / p.t) / (b / a)
            })
            .collect();
        out.push(check(
            G,
            &format!("T_rot/T_tr at C = {c} from ω = 0 over mean field, r = β = 1"),
            mean_se(&v),
            1.0,
            0.01,
            "mean-field relaxation, (3/8)(1 + q)²/q collisions per e-fold (PHYSICS-3D.md §5)",
            format!(
                "N = {n}, φ = {phi}, q = {ROUGH_SPHERE_Q}, {replicas} replicas (seeds 7100 on) from translational equilibrium at T = 1 and ω = 0; δ_th = 1 % (velocities near Maxwellian)"
            ),
        ));
    }
    // Equilibrium: one long run, blocks of snapshots.
    let mono = [(1.0, 1.0, n)];
    let l = cube_for(&mono, phi);
    let text = sphere_text(&mono, l, None, ROUGH_SPHERE_SEED, "");
    let s = Scene::from_toml(&text, "rough-equipartition").expect("valid");
    let rule: Rough<Elastic, 3> = Rough::new(Elastic, vec![1.0], vec![ROUGH_SPHERE_Q], Spin::Zero);
    let mut e = sphere_engine(&s, rule, NoBaths);
    let per_cpp = n as u64 / 2;
    run3(&mut e, 40 * per_cpp);
    let snaps = size.block_cpp as usize;
    let (mut ratio, mut comp) = (vec![], [vec![], vec![], vec![]]);
    for _ in 0..size.blocks {
        let (mut r, mut c) = (0.0, [0.0; 3]);
        for _ in 0..snaps {
            let target = e.sys.tally.collisions + per_cpp;
            run3(&mut e, target);
            let tt = 2.0 * e.sys.kinetic_energy() / (3.0 * (n as f64 - 1.0));
            let w = e.sys.rule.omega();
            let i = e.sys.rule.inertia();
            let mut by = [0.0; 3];
            for (j, wk) in w.iter().enumerate() {
                by[j % 3] += i[j / 3] * wk * wk;
            }
            let by = by.map(|x| x / n as f64);
            r += by.iter().sum::<f64>() / 3.0 / tt;
            for k in 0..3 {
                c[k] += by[k] / tt;
            }
        }
        ratio.push(r / snaps as f64);
        for k in 0..3 {
            comp[k].push(c[k] / snaps as f64);
        }
    }
    let note = format!(
        "N = {n}, φ = {phi}, q = {ROUGH_SPHERE_Q}, seed {ROUGH_SPHERE_SEED}, ω = 0 at start, 40 collisions per sphere of relaxation, {} blocks of {} collisions per sphere",
        size.blocks, size.block_cpp
    );
    out.push(check(
        G,
        "T_rot/T_tr at equilibrium, r = β = 1",
        mean_se(&ratio),
        1.0,
        0.0,
        "equipartition over six degrees of freedom (PHYSICS-3D.md §5), exact",
        note.clone(),
    ));
    let zmax = comp
        .iter()
        .map(|v| {
            let m = mean_se(v);
            ((m.mean - 1.0) / m.se).abs()
        })
        .fold(0.0, f64::max);
    out.push(bound(
        G,
        "⟨I ω_k²⟩/T_tr at equilibrium, r = β = 1, largest |z| of x, y, z",
        zmax,
        K_SIGMA,
        "equipartition over six degrees of freedom (PHYSICS-3D.md §5), exact",
        note,
    ));
    out
}

/// The late `T_rot/T_tr` of the dilute rough-sphere gas ([`DILUTE_SPHERES`], rule
/// `(r, beta_engine)`, `replicas/4` replicas, seeds 7200 on) against the homogeneous
/// Boltzmann equation for `(r, beta_theory)` by [`th3::boltzmann_dsmc`] (four runs of
/// `250 × replicas/4` particles, seeds 21–24), over the same window. No approximation beyond
/// molecular chaos and the dilute limit: δ_th = 0.5 % for the density of the engine's
/// gas. `beta_engine ≠ beta_theory` shows the check failing on a wrong rule.
pub fn boltzmann_check3(r: f64, beta_engine: f64, beta_theory: f64, size: Size) -> Check {
    let co = RoughCooling3::new(r, beta_theory, ROUGH_SPHERE_Q);
    let c0 = settle3(&co);
    let c1 = c0 + 20.0;
    let (n, phi) = DILUTE_SPHERES;
    let replicas = (size.replicas / 4).max(12);
    let curves = rough_sphere_curves(r, beta_engine, n, phi, 1.0, replicas, 1.0, c1, 7200);
    let m = mean_se(&late_ratios(&curves, c0));
    let np = 250 * replicas;
    let dsmc: Vec<f64> = (21..25)
        .map(|seed| {
            let late: Vec<f64> = th3::boltzmann_dsmc(r, beta_theory, ROUGH_SPHERE_Q, np, c1, seed)
                .into_iter()
                .filter(|p| p.c >= c0)
                .map(|p| p.ratio)
                .collect();
            late.iter().sum::<f64>() / late.len() as f64
        })
        .collect();
    let d = mean_se(&dsmc);
    // Both sides are noisy: the tolerance takes both standard errors.
    let combined = MeanSe {
        mean: m.mean,
        se: (m.se * m.se + d.se * d.se).sqrt(),
    };
    check(
        G,
        &format!("T_rot/T_tr dilute against Boltzmann, spheres, r = {r}, β = {beta_theory}"),
        combined,
        d.mean,
        0.005 * d.mean,
        "homogeneous Boltzmann equation by DSMC (PHYSICS-3D.md §5)",
        format!(
            "engine: r = {r}, β = {beta_engine}, q = {ROUGH_SPHERE_Q}, N = {n}, φ = {phi}, {replicas} replicas, SE {:.1e}; DSMC: 4 × {np} particles, SE {:.1e}; window C = {c0}…{c1}; mean field {:.4} (Boltzmann/mean field = {:.4})",
            m.se,
            d.se,
            co.ratio(),
            d.mean / co.ratio()
        ),
    )
}

/// The late `T_rot/T_tr` of [`DENSE_SPHERES`] (below `L_c`, `replicas/4` replicas, seeds
/// 7300 on) against the mean field from each replica's own initial temperatures,
/// averaged over the same checkpoints. δ_th = 5 %: the Maxwellian mean field is itself
/// 1.7–4.3 % above the exact solution of the Boltzmann equation at these three states
/// (DSMC of 12 000 spheres, seeds 1–6, `examples/rough_hcs.rs -- dsmc3`; as for disks,
/// where it is about 4 % high at β ≤ 0), plus about 1 % for dense-gas correlations.
/// Fixed from those theory runs and the design runs of the engine on seeds 9000+
/// (40 replicas: 0.5518, 0.8539, 0.2138 against the mean field's 0.5738, 0.8671,
/// 0.2171) before the suite's seeds were run.
fn mean_field_check3(r: f64, beta: f64, size: Size) -> Check {
    let co = RoughCooling3::new(r, beta, ROUGH_SPHERE_Q);
    let c0 = settle3(&co);
    let c1 = c0 + 20.0;
    let (n, phi) = DENSE_SPHERES;
    let replicas = (size.replicas / 4).max(12);
    let curves = rough_sphere_curves(r, beta, n, phi, 1.0, replicas, 1.0, c1, 7300);
    let ratio = late_ratios(&curves, c0);
    let th: Vec<f64> = curves
        .iter()
        .map(|rep| {
            let (t0, w0) = (rep[0].t, rep[0].t_rot);
            let late: Vec<f64> = rep
                .iter()
                .filter(|p| p.c >= c0 - 1e-9)
                .map(|p| {
                    let (a, b) = co.evolve(t0, w0, p.c);
                    b / a
                })
                .collect();
            late.iter().sum::<f64>() / late.len() as f64
        })
        .collect();
    let th = th.iter().sum::<f64>() / th.len() as f64;
    let l = cube_for(&[(1.0, 1.0, n)], phi);
    check(
        G,
        &format!("T_rot/T_tr in the HCS, spheres, r = {r}, β = {beta}"),
        mean_se(&ratio),
        th,
        0.05 * th,
        "3D mean field (PHYSICS-3D.md §5)",
        format!(
            "N = {n}, φ = {phi}, l = {l:.1} ({:.2} L_c), q = {ROUGH_SPHERE_Q}, {replicas} replicas from equipartition; window C = {c0}…{c1}; asymptote R = {:.4}; δ_th = 5 % (the Maxwellian mean field is 1.7–4.3 % above Boltzmann here)",
            l / rough_sphere_shear_length(r, beta, phi),
            co.ratio()
        ),
    )
}

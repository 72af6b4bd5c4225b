//! The statistical validation suite (issue 3, PHYSICS.md §1–§5). Each check reports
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
use crate::studies::theory;
use serde::Serialize;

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
        }
    }
    /// Shortened runs for `cargo test`.
    pub fn quick() -> Self {
        Size {
            blocks: 40,
            block_cpp: 10.0,
            replicas: 48,
            ideal_time: 12_000.0,
            long_collisions: 1_000_000,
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

fn run_to<P: PairRule, B: Baths>(e: &mut Engine<P, B>, collisions: u64) {
    let why = e
        .run(
            Stop {
                collisions,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .expect("validation runs do not fail");
    assert_eq!(
        why,
        crate::core::engine::StopReason::Collisions,
        "validation run ended early"
    );
}

/// Equilibrium measurements of an elastic gas without baths.
struct Equilibrium {
    t: f64,
    z_excess: Vec<f64>,
    omega: Vec<Vec<Vec<f64>>>,
    tx_minus_ty: Vec<f64>,
    tl_over_ts: Vec<f64>,
    reduced: Vec<Vec<f64>>,
    vx: Vec<f64>,
    collisions: u64,
}

#[allow(clippy::needless_range_loop)]
fn equilibrium(species: &[(f64, f64, usize)], nu: f64, seed: u64, size: Size) -> Equilibrium {
    let l = box_for(species, nu);
    let placement = if nu > 0.45 {
        "[init]\nplacement = \"lattice\"\n"
    } else {
        ""
    };
    let mut e = engine_for(&scene_text(species, l, seed, placement), Elastic, NoBaths);
    let n: usize = species.iter().map(|s| s.2).sum();
    let ns = species.len();
    run_to(&mut e, 50 * n as u64);
    let t = e.sys.kinetic_energy() / (n as f64 - 1.0);
    let per_block = (size.block_cpp * n as f64 / 2.0) as u64;
    let mut out = Equilibrium {
        t,
        z_excess: vec![],
        omega: vec![vec![vec![]; ns]; ns],
        tx_minus_ty: vec![],
        tl_over_ts: vec![],
        reduced: vec![vec![]; ns],
        vx: vec![],
        collisions: 0,
    };
    for _ in 0..size.blocks {
        let (c0, v0, t0) = (
            e.sys.tally.pair_collisions.clone(),
            e.sys.tally.virial.value(),
            e.time(),
        );
        let target = e.sys.tally.collisions + per_block;
        run_to(&mut e, target);
        let dt = e.time() - t0;
        out.z_excess
            .push((e.sys.tally.virial.value() - v0) / (2.0 * n as f64 * t * dt));
        for i in 0..ns {
            for j in 0..ns {
                let (a, b) = if i <= j { (i, j) } else { (j, i) };
                let c = (e.sys.tally.pair_collisions[a * ns + b] - c0[a * ns + b]) as f64;
                let per = if i == j { 2.0 * c } else { c };
                out.omega[i][j].push(per / (species[i].2 as f64 * dt));
            }
        }
        let (mut ex, mut ey) = (0.0, 0.0);
        let mut ke = vec![0.0; ns];
        for q in &e.sys.p {
            let s = q.species as usize;
            let m = e.sys.mass[s];
            ex += m * q.v[0] * q.v[0];
            ey += m * q.v[1] * q.v[1];
            let x = 0.5 * m * (q.v[0] * q.v[0] + q.v[1] * q.v[1]) / t;
            ke[s] += x * t;
            out.reduced[s].push(x);
            if s == 0 {
                out.vx.push(q.v[0] * (m / t).sqrt());
            }
        }
        out.tx_minus_ty.push((ex - ey) / n as f64);
        if ns == 2 {
            out.tl_over_ts
                .push((ke[1] / species[1].2 as f64) / (ke[0] / species[0].2 as f64));
        }
    }
    out.collisions = e.sys.tally.collisions;
    out
}

/// Kolmogorov–Smirnov statistic `√n · sup |F_n − F|` of `x` against Exp(1).
pub fn ks_exp(x: &[f64]) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    let mut d = 0.0f64;
    for (k, &xi) in v.iter().enumerate() {
        let f = 1.0 - (-xi).exp();
        d = d
            .max((f - k as f64 / n).abs())
            .max(((k + 1) as f64 / n - f).abs());
    }
    d * n.sqrt()
}

/// Asymptotic Kolmogorov critical value of `√n·D` at two-sided level 1e-4.
pub const KS_CRIT_1E4: f64 = 2.226;

fn equilibrium_checks(size: Size, raw: &mut Raw) -> Vec<Check> {
    let g = "equilibrium";
    let mut out = vec![];
    let mono = [(1.0, 1.0, 1296usize)];
    for (k, nu) in [0.1, 0.2, 0.4].into_iter().enumerate() {
        let eq = equilibrium(&mono, nu, 100 + k as u64, size);
        let note = format!(
            "N = 1296, {} collisions, {} blocks",
            eq.collisions,
            eq.z_excess.len()
        );
        let zx = mean_se(&eq.z_excess);
        let zh = theory::henderson_z(nu);
        // Henderson's accuracy: its distance from the ten-term virial series (3e-5 relative at 0.2).
        let dth = (zh - theory::virial_z(nu)).abs().max(1e-4);
        raw.eos.push((nu, 1.0 + zx.mean, zx.se));
        out.push(check(
            g,
            &format!("Z − 1, monodisperse, ν = {nu}"),
            zx,
            zh - 1.0,
            dth,
            "Henderson (1975) Eq. 5",
            note.clone(),
        ));
        let om = mean_se(&eq.omega[0][0]);
        let oe = theory::enskog_omega_mono(nu, 2.0, eq.t, 1.0);
        let dg = (theory::henderson_g(nu) - (theory::virial_z(nu) - 1.0) / (2.0 * nu)).abs()
            / theory::henderson_g(nu);
        out.push(check(
            g,
            &format!("collision rate per particle, ν = {nu}"),
            om,
            oe,
            oe * dg.max(1e-4),
            "Enskog with Henderson g(σ)",
            note.clone(),
        ));
        // Exact identity: pressure against collision rate, block by block.
        let d: Vec<f64> = eq
            .z_excess
            .iter()
            .zip(&eq.omega[0][0])
            .map(|(z, w)| z - (theory::z_from_collision_rate(2.0, *w, 1.0, eq.t) - 1.0))
            .collect();
        out.push(check(
            g,
            &format!("Z − 1 − (σω/4)√(πm/T), ν = {nu}"),
            mean_se(&d),
            0.0,
            0.0,
            "exact identity, PHYSICS.md §2.5",
            note.clone(),
        ));
        if nu == 0.2 {
            let ks = ks_exp(&eq.reduced[0]);
            out.push(Check {
        diagnosis: String::new(),
                group: g.into(),
                name: "KS √n·D of m v²/(2T) against Exp(1), ν = 0.2".into(),
                measured: ks,
                se: 0.0,
                theory: 0.0,
                source: "2D Maxwell: reduced energy is Exp(1) (T from the conserved energy)".into(),
                tolerance: KS_CRIT_1E4,
                z: 0.0,
                pass: ks <= KS_CRIT_1E4,
                note: format!("{} energies from {} snapshots {} collisions per particle apart; critical value at α = 1e-4", eq.reduced[0].len(), eq.z_excess.len(), size.block_cpp),
            });
            let txy = mean_se(&eq.tx_minus_ty);
            out.push(check(
                g,
                "T_x − T_y, ν = 0.2",
                txy,
                0.0,
                0.0,
                "equipartition",
                note.clone(),
            ));
            raw.reduced_energy = eq.reduced[0].clone();
            raw.velocity_component = eq.vx.clone();
        }
    }
    // The paper's mixture, elastic, no baths.
    let mix = [(1.0, 1.0, 1176usize), (2.0, 8.0, 120usize)];
    let nu = 1656.0 * std::f64::consts::PI / 25600.0;
    let eq = equilibrium(&mix, nu, 200, size);
    let note = format!(
        "paper mixture, {} collisions, {} blocks",
        eq.collisions,
        eq.z_excess.len()
    );
    let sp = theory::paper_mixture(eq.t);
    let ntot = 1296.0;
    let zjm = theory::pressure(&sp, 1.0) / (sp[0].n + sp[1].n) / eq.t;
    // JM χ about 1 % (PHYSICS.md §5.1), on the collisional part.
    out.push(check(
        g,
        "Z − 1, paper mixture",
        mean_se(&eq.z_excess),
        zjm - 1.0,
        0.01 * (zjm - 1.0),
        "Jenkins–Mancini χ_ij (1987)",
        note.clone(),
    ));
    let names = ["S", "L"];
    for i in 0..2 {
        for j in 0..2 {
            let th = theory::enskog_omega(&sp, i, j);
            out.push(check(
                g,
                &format!(
                    "ω_{}{} (collisions of one {} with {})",
                    names[i], names[j], names[i], names[j]
                ),
                mean_se(&eq.omega[i][j]),
                th,
                0.01 * th,
                "Enskog with JM χ_ij",
                note.clone(),
            ));
        }
    }
    let _ = ntot;
    out.push(check(
        g,
        "T_L/T_S, elastic mixture",
        mean_se(&eq.tl_over_ts),
        1.0,
        0.0,
        "equipartition",
        note.clone(),
    ));
    for (s, name) in [(0, "small"), (1, "large")] {
        let ks = ks_exp(&eq.reduced[s]);
        out.push(Check {
            diagnosis: String::new(),
            group: g.into(),
            name: format!("KS √n·D of m v²/(2T) against Exp(1), {name} disks"),
            measured: ks,
            se: 0.0,
            theory: 0.0,
            source: "2D Maxwell".into(),
            tolerance: KS_CRIT_1E4,
            z: 0.0,
            pass: ks <= KS_CRIT_1E4,
            note: format!("{} energies", eq.reduced[s].len()),
        });
    }
    out
}

/// What the validation section says about the cooling checks' temperature estimator
/// (numbers from `examples/flow_modes.rs`, with the commands to repeat them).
pub const COOLING_ESTIMATOR_NOTE: &str = "### Cooling: temperatures relative to the flow

The two r = 0.9 cooling checks used to fail (T_L/T_S 1.267 ± 0.013 against 1.141, Haff slope 0.9923 of \
theory). Their temperatures were lab-frame kinetic energies, and a freely cooling periodic box holds shear \
flow at its longest wavelengths that decays by viscosity, not at the cooling rate of the heat: relative to the \
heat it grows, also below the shear-instability length L_c, and m u²/2 weighs 8× more on the heavy disks. \
The estimator was at fault, not the engine or the theory: kinetic theory's temperature is that of the velocity \
relative to the local flow. The checks now fit the flow as the uniform mode plus the box's four longest waves \
(K = 5 per component, mass-weighted least squares, `src/flow.rs`), take the temperatures of what is left, and \
undo the heat removed with the fit under molecular chaos (exact for independent velocities; tested on \
independent samples and on the elastic mixture, where T_L/T_S = 1 comes back and the uncorrected ratio is 0.78). \
Windows, seeds and tolerances are those the checks had before.

What decided it (`cargo run --release --example flow_modes -- gamma 74 8 40 400 0.9`, other seeds than the \
suite's): in the l = 40 box of the check, T_L/T_S in the lab frame (zero-momentum corrected) rises from 1.18 at \
C = 2 to 1.33 at C = 30; with K = 5 modes removed it stays between 1.20 and 1.26 from C = 4 on, with 13 modes \
near 1.21 (Garzó–Dufty 1.2105). The Haff slope (`-- haff 100 400 0.9 5 40`) goes from 0.9940 of theory (K = 1) \
to 0.9966 (5), 0.9969 (13) and 0.9978 (29). In the full paper box, l = 160 > L_c, removing 29 modes lowers the ratio \
at C = 30 from 1.57 to 1.33 but does not stop the drift (`-- gamma 1176 120 160 24 0.9`): there the shear \
instability and clusters take over, as PHYSICS.md §3.4 says.

What remains: with K = 5 both r = 0.9 checks pass, but at z ≈ 3.5, and the figure of T_L/T_S against C shows the \
flow-corrected ratio still rising slowly at r = 0.9 and 0.95. Over C = 15…40 it lies about 4 % above \
Garzó–Dufty at r = 0.9 (the stated accuracy is 2 %; the rest of the tolerance is statistical), the Haff slope \
0.5 % below. Shorter-wavelength flow (13 or 29 modes move both closer) and velocity correlations, the late-time \
caution of PHYSICS.md §3.3, are the likely rest. K = 5 was chosen on the diagnostic seeds, before the suite's \
seeds were run with it.
";

/// The T_L/T_S check's mixture, `(radius, mass, count)`: the paper's in 1/16 of its area.
pub const HCS_MIXTURE: [(f64, f64, usize); 2] = [(1.0, 1.0, 74), (2.0, 8.0, 8)];
/// Side of the T_L/T_S check's box (below the shear-instability length at r ≥ 0.9).
pub const HCS_BOX: f64 = 40.0;

/// [`HCS_MIXTURE`] in [`HCS_BOX`] as the theory module takes it (number densities, T = 1).
pub fn hcs_mixture() -> [theory::Sp; 2] {
    let area = HCS_BOX * HCS_BOX;
    HCS_MIXTURE.map(|(a, m, n)| theory::Sp {
        a,
        m,
        n: n as f64 / area,
        t: 1.0,
    })
}

/// Flow modes removed from the cooling temperatures: `|n| ≤ 1`, the uniform mode and the
/// four longest waves of the box (`K = 5` per component; [`crate::observe::flow`]).
pub const COOLING_FLOW_MODES: u32 = 1;

/// One checkpoint of a free-cooling replica.
#[derive(Clone, Copy, Debug)]
pub struct CoolingPoint {
    /// Collisions per particle.
    pub c: f64,
    /// `ln T`, `T` relative to the flow ([`COOLING_FLOW_MODES`]).
    pub ln_t: f64,
    /// Snapshot `a2` (lab frame).
    pub a2: f64,
    /// `T_2/T_1` relative to the flow (mixtures; NaN otherwise).
    pub gamma: f64,
    /// `ln T` with only the uniform mode removed (zero total momentum): the lab frame.
    pub ln_t_lab: f64,
    /// `T_2/T_1` in the lab frame, zero-momentum corrected.
    pub gamma_lab: f64,
}

/// One free-cooling replica, checkpoints every `dc` collisions per particle up to `c_max`.
fn cooling_replica<P: PairRule>(text: &str, rule: P, dc: f64, c_max: f64) -> Vec<CoolingPoint> {
    let mut e = engine_for(text, rule, NoBaths);
    let n = e.sys.n();
    let ns = e.sys.mass.len();
    let counts: Vec<f64> = (0..ns)
        .map(|s| e.sys.p.iter().filter(|q| q.species as usize == s).count() as f64)
        .collect();
    let mut out = vec![];
    let mut c = 0.0;
    while c <= c_max + 1e-9 {
        run_to(&mut e, (c * n as f64 / 2.0).round() as u64);
        // Temperatures relative to the box's longest-wavelength flow (crate::observe::flow): the
        // lab-frame kinetic energy also holds the shear flow, which cools more slowly
        // than the heat and made T_L/T_S drift and the Haff slope flatten.
        let crate::observe::flow::Snapshot {
            x,
            v,
            m,
            species: sp,
        } = crate::observe::flow::snapshot(&e.sys.p, &e.sys.mass, e.sys.l, e.now);
        let temps = |modes: u32| {
            crate::observe::flow::FlowFit::new(&x, &m, e.sys.l, modes)
                .and_then(|f| f.temperatures(&v, &m, &sp, ns))
                .unwrap_or_else(|| vec![f64::NAN; ns])
        };
        let mean_t =
            |ts: &[f64]| ts.iter().zip(&counts).map(|(t, c)| t * c).sum::<f64>() / n as f64;
        let ratio = |ts: &[f64]| if ns == 2 { ts[1] / ts[0] } else { f64::NAN };
        let (ts, lab) = (temps(COOLING_FLOW_MODES), temps(0));
        let v2: Vec<f64> = e
            .sys
            .p
            .iter()
            .map(|q| q.v[0] * q.v[0] + q.v[1] * q.v[1])
            .collect();
        let m2 = v2.iter().sum::<f64>() / n as f64;
        let m4 = v2.iter().map(|x| x * x).sum::<f64>() / n as f64;
        out.push(CoolingPoint {
            c,
            ln_t: mean_t(&ts).ln(),
            a2: m4 / (2.0 * m2 * m2) - 1.0,
            gamma: ratio(&ts),
            ln_t_lab: mean_t(&lab).ln(),
            gamma_lab: ratio(&lab),
        });
        c += dc;
    }
    out
}

fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

/// Cooling curves: per replica, the checkpoints.
type Curves = Vec<Vec<CoolingPoint>>;

/// Free cooling of `replicas` monodisperse systems of `n` disks at ν = 0.2 under `rule`:
/// per replica the Haff slope `d ln T/dC` fitted over `C ∈ [c0, c1]` and the mean
/// snapshot `a2` there, plus the curves.
pub fn cooling_series<P: PairRule + Clone>(
    rule: &P,
    n: usize,
    replicas: usize,
    c0: f64,
    c1: f64,
    dc: f64,
) -> (Vec<f64>, Vec<f64>, Curves) {
    let mono = [(1.0, 1.0, n)];
    let l = box_for(&mono, 0.2);
    let mut slopes = vec![];
    let mut a2s = vec![];
    let mut curves: Curves = vec![];
    for k in 0..replicas {
        let rep = cooling_replica(
            &scene_text(&mono, l, 1000 + k as u64, ""),
            rule.clone(),
            dc,
            c1,
        );
        let pts: Vec<(f64, f64)> = rep
            .iter()
            .filter(|p| p.c >= c0)
            .map(|p| (p.c, p.ln_t))
            .collect();
        slopes.push(slope(&pts));
        let a: Vec<f64> = rep.iter().filter(|p| p.c >= c0).map(|p| p.a2).collect();
        a2s.push(a.iter().sum::<f64>() / a.len() as f64);
        curves.push(rep);
    }
    (slopes, a2s, curves)
}

/// The Haff check of a rule that claims restitution `r` (as in the suite).
pub fn haff_check<P: PairRule + Clone>(
    rule: &P,
    r: f64,
    n: usize,
    replicas: usize,
    c0: f64,
    c1: f64,
    dc: f64,
) -> Check {
    let (slopes, _, _) = cooling_series(rule, n, replicas, c0, c1, dc);
    let a2th = theory::a2_van_noije_ernst(r);
    let sth = theory::haff_slope(r, a2th);
    let dth = (theory::haff_slope(r, 1.15 * a2th) - sth).abs();
    check(
        "cooling",
        &format!("Haff d ln T/dC, r = {r}"),
        mean_se(&slopes),
        sth,
        dth,
        "Haff with van Noije–Ernst a2",
        format!("N = {n}, {replicas} replicas"),
    )
}

fn cooling_checks(size: Size, raw: &mut Raw) -> Vec<Check> {
    let g = "cooling";
    let mut out = vec![];
    // Monodisperse, ν = 0.2, N = 400, 196, 100 for r = 0.99, 0.95, 0.9 (l = 0.42, 0.65,
    // 0.65 L_c; PHYSICS.md §3.4). The slope depends on the box, measured while choosing
    // (ratio measured/theory): r = 0.99: N = 100 1.0063, N = 400 0.9993, N = 2400 0.9958;
    // r = 0.9: N = 30 1.024, N = 100 0.994, N = 196 0.987. Small boxes show finite-N
    // effects; boxes approaching L_c hold flow fluctuations that do not cool like heat.
    // r = 0.9 has no box free of both at the 0.5 % level.
    for (r, n, c0, c1, dc) in [
        (0.99, 400usize, 10.0, 200.0, 10.0),
        (0.95, 196, 5.0, 60.0, 5.0),
        (0.9, 100, 5.0, 40.0, 2.5),
    ] {
        let mono = [(1.0, 1.0, n)];
        let l = box_for(&mono, 0.2);
        let replicas = (size.replicas * 100 / n).max(16);
        let (slopes, a2s, curves) = cooling_series(&Constant(r), n, replicas, c0, c1, dc);
        let lab: Vec<f64> = curves
            .iter()
            .map(|rep| {
                let pts: Vec<(f64, f64)> = rep
                    .iter()
                    .filter(|p| p.c >= c0)
                    .map(|p| (p.c, p.ln_t_lab))
                    .collect();
                slope(&pts)
            })
            .collect();
        let lab = mean_se(&lab);
        let a2th = theory::a2_van_noije_ernst(r);
        let lc = theory::shear_critical_length(0.2, 2.0, r);
        let note = format!(
            "N = {n}, l = {l:.1} = {:.2} L_c, {replicas} replicas, fit over C = {c0}…{c1}",
            l / lc
        );
        // Theory accuracy: a2 ±15 % enters the slope through (1 + 3a2/16)/(1 − a2/16).
        let sth = theory::haff_slope(r, a2th);
        let dth = (theory::haff_slope(r, 1.15 * a2th) - sth).abs();
        out.push(check(
            g,
            &format!("Haff d ln T/dC, r = {r}"),
            mean_se(&slopes),
            sth,
            dth,
            "Haff with van Noije–Ernst a2, PHYSICS.md §3.1",
            format!(
                "{note}; T relative to the flow (K = 5); lab frame: {:.6} ± {:.1e}",
                lab.mean, lab.se
            ),
        ));
        if let Some(c) = out.last_mut() {
            c.diagnosis = "Not yet explained with the flow removed. Before, in the lab frame, measured/theory at r = 0.9 \
                fell with the box and the fit window (N = 100: 0.992 over C = 5…40; N = 1296: 0.954), also below L_c: \
                the box's shear flow cools more slowly than the heat. Removing the longest flow modes takes out part of \
                this; what remains would point at velocity correlations beyond the Enskog closure."
                .into();
        }
        if r <= 0.95 {
            let off = theory::nve_a2_offset(2.0 * n as f64 - 2.0);
            let m = mean_se(&a2s);
            let m = MeanSe {
                mean: m.mean - off,
                se: m.se,
            };
            out.push(check(
                g,
                &format!("Sonine a2, r = {r}"),
                m,
                a2th,
                0.15 * a2th.abs(),
                "van Noije & Ernst (1998), first Sonine",
                format!("{note}; finite-N offset {off:.4} removed"),
            ));
        }
        for idx in 0..curves[0].len() {
            let v: Vec<f64> = curves.iter().map(|c| c[idx].ln_t).collect();
            let m = mean_se(&v);
            raw.haff.push((r, curves[0][idx].c, m.mean, m.se));
        }
    }
    // T_L/T_S of the paper's mixture in a box of 1/16 the area (l = 40, 74 S + 8 L, below
    // L_c). Measured relative to the box's longest flow modes and mapped back to the
    // true ratio under molecular chaos (crate::observe::flow; with the uniform mode alone this is
    // the zero-momentum correction the check used before). The lab-frame ratio drifted
    // upward with C (1.14 at C = 5 to 1.28 at C = 28, against 1.141 corrected GD): the
    // box's shear flow, counted as heat and 8× more for the heavy disks.
    let mix = HCS_MIXTURE;
    let lm = HCS_BOX;
    for (r, tol) in [(0.95, 0.01), (0.9, 0.02)] {
        let mut gs = vec![];
        let mut gl = vec![];
        let mut curves: Curves = vec![];
        for k in 0..size.replicas {
            let rep = cooling_replica(
                &scene_text(&mix, lm, 5000 + k as u64, ""),
                Constant(r),
                5.0,
                40.0,
            );
            let late: Vec<&CoolingPoint> = rep.iter().filter(|p| p.c >= 15.0).collect();
            gs.push(late.iter().map(|p| p.gamma).sum::<f64>() / late.len() as f64);
            gl.push(late.iter().map(|p| p.gamma_lab).sum::<f64>() / late.len() as f64);
            curves.push(rep);
        }
        for idx in 0..curves[0].len() {
            let f: Vec<f64> = curves.iter().map(|c| c[idx].gamma).collect();
            let l: Vec<f64> = curves.iter().map(|c| c[idx].gamma_lab).collect();
            let (f, l) = (mean_se(&f), mean_se(&l));
            raw.gamma_curve
                .push((r, curves[0][idx].c, f.mean, f.se, l.mean, l.se));
        }
        let gd = theory::gd_temperature_ratio(&hcs_mixture(), r);
        let m = mean_se(&gs);
        let lab = mean_se(&gl);
        raw.gamma.push((r, m.mean, m.se, gd));
        out.push(check(
            g,
            &format!("T_L/T_S in the HCS, r = {r}"),
            m,
            gd,
            tol * gd,
            "Garzó & Dufty (1999), JM χ, PHYSICS.md §3.3",
            format!(
                "74 S + 8 L, l = 40, {} replicas, C = 15…40; flow modes |n| ≤ {COOLING_FLOW_MODES} removed (K = 5), \
                 molecular-chaos correction; lab frame with zero-momentum correction: {:.4} ± {:.4}",
                size.replicas, lab.mean, lab.se
            ),
        ));
        if let Some(c) = out.last_mut() {
            c.diagnosis = "Not yet explained with the flow removed. The lab-frame ratio (in the notes) drifts upward \
                with C because the box's shear flow is counted as heat (8× more for the heavy disks); see the figure of \
                T_L/T_S against C. A remaining deviation would point at the theory (Maxwellian Garzó–Dufty; Dahl et al. \
                2002 found the Enskog ratio poor at larger inelasticity in 3D) or at velocity correlations at scales \
                shorter than the removed modes."
                .into();
        }
    }
    // TC model: fraction of collisions made elastic in an elastic equilibrium gas.
    let mono = [(1.0, 1.0, 1296usize)];
    let l = box_for(&mono, 0.2);
    let tc = 1.0e-3 / theory::enskog_omega_mono(0.2, 2.0, 1.0, 1.0);
    let mut e = engine_for(
        &scene_text(&mono, l, 77, ""),
        Tc::new(1.0, tc, 1296),
        NoBaths,
    );
    run_to(&mut e, 20_000);
    let mut fr = vec![];
    let mut om = vec![];
    let blocks = size.blocks.min(50);
    for _ in 0..blocks {
        let (o0, c0, t0) = (
            e.sys.rule.elastic_overrides(),
            e.sys.tally.collisions,
            e.time(),
        );
        run_to(&mut e, c0 + (size.block_cpp * 1296.0) as u64);
        let dc = (e.sys.tally.collisions - c0) as f64;
        fr.push((e.sys.rule.elastic_overrides() - o0) as f64 / dc);
        om.push(2.0 * dc / (1296.0 * (e.time() - t0)));
    }
    let omega = mean_se(&om).mean;
    let th = theory::tc_elastic_fraction(omega, tc);
    out.push(check(g, "TC elastic fraction, ω t_c = 1e-3", mean_se(&fr), th, 0.05 * th, "Poisson estimate 1 − exp(−2ωt_c), PHYSICS.md §3.4", format!("elastic gas ν = 0.2, N = 1296, measured ω = {omega:.4}; δ_th = 5 % (recollisions are not Poisson)")));
    out
}

/// Renewal-reward estimate of the long-run time average of a particle's kinetic energy
/// in the ideal gas: `Σ E_k τ_k / Σ τ_k` over complete flights (line to line) that start
/// inside the window `[start, stop)`, each followed to its end. A fixed-window time
/// average would be biased: flight times ∝ 1/v have infinite variance for Rayleigh
/// speeds, and a window cuts off exactly the long, slow, low-energy flights. Flights still
/// open when the run ends are dropped. Dropping them removes slow flights, most of all
/// for particles flying nearly parallel to the lines (all their flights are long, and
/// they weigh ∝ 1/|sin θ|), so only particles with `|sin θ| > 0.3` are used: the flight
/// direction is kept for ever, so this selects on the initial state only, and each
/// particle's own average has the same expectation whatever its direction.
struct RenewalEnergy {
    start: f64,
    stop: f64,
    use_it: Vec<bool>,
    open: Vec<Option<(f64, f64)>>,
    reward: Vec<f64>,
    length: Vec<f64>,
}

impl RenewalEnergy {
    fn new(p: &[crate::core::system::Particle], start: f64, stop: f64) -> Self {
        RenewalEnergy {
            start,
            stop,
            use_it: p
                .iter()
                .map(|q| q.v[1].abs() > 0.3 * q.v[0].hypot(q.v[1]))
                .collect(),
            open: vec![None; p.len()],
            reward: vec![],
            length: vec![],
        }
    }
    /// Ratio estimate with its delta-method SE, and the number of flights.
    fn average(&self) -> (MeanSe, usize) {
        let sr: f64 = self.reward.iter().sum();
        let st: f64 = self.length.iter().sum();
        let r = sr / st;
        let var: f64 = self
            .reward
            .iter()
            .zip(&self.length)
            .map(|(a, b)| (a - r * b).powi(2))
            .sum();
        (
            MeanSe {
                mean: r,
                se: var.sqrt() / st,
            },
            self.reward.len(),
        )
    }
}

impl crate::core::engine::Observer for RenewalEnergy {
    fn on_physical(
        &mut self,
        e: crate::core::engine::Physical,
        p: &[crate::core::system::Particle],
    ) {
        if let crate::core::engine::Physical::Line { i, t } = e {
            if let Some((t0, e0)) = self.open[i].take() {
                self.reward.push(e0 * (t - t0));
                self.length.push(t - t0);
            }
            if t >= self.start && t < self.stop && self.use_it[i] {
                let v = p[i].v;
                self.open[i] = Some((t, 0.5 * (v[0] * v[0] + v[1] * v[1])));
            }
        }
    }
}

/// `P_zz(z)` by the method of planes (PHYSICS.md §2.5), at `n` planes `z_k = (k + ½) dz`:
/// kinetic part `⟨Σ_{bin k} m v_z²⟩/(l_x dz)` from samples in the bin around each plane,
/// collisional part `Σ |J_z| / (l_x t)` over the collisions whose centre line crosses the
/// plane. Accumulated in time blocks for the standard errors.
struct Pzz {
    n: usize,
    lx: f64,
    ly: f64,
    mass: Vec<f64>,
    next: f64,
    interval: f64,
    block_len: f64,
    block_start: f64,
    kin: Vec<f64>,
    samples: f64,
    coll: Vec<f64>,
    blocks: Vec<Vec<f64>>,
}

impl Pzz {
    fn new(
        n: usize,
        lx: f64,
        ly: f64,
        mass: Vec<f64>,
        start: f64,
        interval: f64,
        block_len: f64,
    ) -> Self {
        Pzz {
            n,
            lx,
            ly,
            mass,
            next: start,
            interval,
            block_len,
            block_start: start,
            kin: vec![0.0; n],
            samples: 0.0,
            coll: vec![0.0; n],
            blocks: vec![],
        }
    }
    fn close_block(&mut self, t: f64) {
        let dz = self.ly / self.n as f64;
        let dt = t - self.block_start;
        let p: Vec<f64> = (0..self.n)
            .map(|k| self.kin[k] / (self.samples * self.lx * dz) + self.coll[k] / (self.lx * dt))
            .collect();
        self.blocks.push(p);
        self.kin.iter_mut().for_each(|x| *x = 0.0);
        self.coll.iter_mut().for_each(|x| *x = 0.0);
        self.samples = 0.0;
        self.block_start = t;
    }
}

impl crate::core::engine::Observer for Pzz {
    fn next_due(&self) -> f64 {
        self.next
    }
    fn sample(&mut self, p: &[crate::core::system::Particle], t: f64) {
        if t - self.block_start >= self.block_len && self.samples > 0.0 {
            self.close_block(t);
        }
        let dz = self.ly / self.n as f64;
        for q in p {
            let y = crate::core::system::wrap(q.x[1] + q.v[1] * (t - q.t), self.ly);
            let k = ((y / dz) as usize).min(self.n - 1);
            self.kin[k] += self.mass[q.species as usize] * q.v[1] * q.v[1];
        }
        self.samples += 1.0;
        self.next = t + self.interval;
    }
    fn on_physical(
        &mut self,
        e: crate::core::engine::Physical,
        p: &[crate::core::system::Particle],
    ) {
        if let crate::core::engine::Physical::Collision { i, j, impulse, .. } = e {
            let (ya, yb) = (p[i].x[1], p[j].x[1]);
            let d = crate::core::kinematics::min_image(ya - yb, self.ly);
            let (lo, hi) = if d >= 0.0 { (yb, yb + d) } else { (yb + d, yb) };
            let dz = self.ly / self.n as f64;
            // Planes z_k = (k + ½) dz with lo < z_k + m·ly < hi for some integer m.
            let mut k = ((lo / dz - 0.5).floor() + 1.0) as i64;
            while (k as f64 + 0.5) * dz < hi {
                let kk = k.rem_euclid(self.n as i64) as usize;
                self.coll[kk] += impulse[1].abs();
                k += 1;
            }
        }
    }
    fn rebase(&mut self, offset: f64) {
        self.next -= offset;
        self.block_start -= offset;
    }
}

/// The paper's mixture at r = 0.9 between a hot (T2/T1 = 3) and a cold line, with the
/// given sign rule and seed: the scene of the bath checks, and its engine.
fn paper_bath_engine(sign: &str, seed: u64) -> (Scene, Engine<Constant, Lines>) {
    let text = format!(
        "{}[collisions]\nrestitution = 0.9\n[baths]\nsign = \"{sign}\"\n[[baths.line]]\nz = 30.0\ntemperature = 3.0\n[[baths.line]]\nz = 110.0\ntemperature = 1.0\n",
        scene_text(&[(1.0, 1.0, 1176), (2.0, 8.0, 120)], 160.0, seed, "")
    );
    let s = Scene::from_toml(&text, "baths").expect("valid");
    let lines = Lines::new(s.lines.clone(), 160.0, s.reset_distance, dynamics_rng(seed));
    let e = Engine::new(
        build_system(&s, Constant(0.9), lines).expect("placement"),
        Checker::Off,
    );
    (s, e)
}

/// The P_zz(z) check on its own (also used to inspect the profile).
pub fn pzz_check(size: Size) -> Check {
    let (s, mut e) = paper_bath_engine("random", 51);
    run_to(&mut e, 2_000_000);
    let coll = (size.blocks as f64 * size.block_cpp * 648.0 * 4.0) as u64;
    let t0 = e.now;
    // Block length from a short probe of the collision rate: about 20 blocks.
    let rate = {
        let (c0, s0) = (e.sys.tally.collisions, e.time());
        run_to(&mut e, c0 + 100_000);
        100_000.0 / (e.time() - s0)
    };
    let mut obs = Pzz::new(
        40,
        160.0,
        160.0,
        e.sys.mass.clone(),
        e.now.max(t0),
        1.0,
        coll as f64 / rate / 20.0,
    );
    let target = e.sys.tally.collisions + coll;
    e.run(
        Stop {
            collisions: target,
            time: None,
        },
        &mut obs,
        &mut Control::none(),
    )
    .unwrap();
    let nb = obs.blocks.len();
    let all: Vec<MeanSe> = (0..40)
        .map(|k| mean_se(&obs.blocks.iter().map(|b| b[k]).collect::<Vec<_>>()))
        .collect();
    // Momentum balance makes P_zz constant only outside the bath layers, where crossing
    // and post-collision resets act as a body force on the particles. Planes whose kinetic
    // bin (±dz/2) overlaps |z − z_line| < reset distance are left out: at full length
    // those two planes (on the lines) stood 6σ and 11σ above the mean, all others within
    // ±2.5σ.
    let dz = 4.0;
    let inside = |k: usize| {
        let z = (k as f64 + 0.5) * dz;
        [30.0, 110.0]
            .iter()
            .any(|zl: &f64| (z - zl).abs() < s.reset_distance + dz / 2.0)
    };
    let excluded: Vec<String> = (0..40)
        .filter(|&k| inside(k))
        .map(|k| format!("Z = {}", (k as f64 + 0.5) * dz / 2.0))
        .collect();
    let planes: Vec<MeanSe> = (0..40).filter(|&k| !inside(k)).map(|k| all[k]).collect();
    let np = planes.len();
    let mean = planes.iter().map(|m| m.mean).sum::<f64>() / np as f64;
    let worst = planes
        .iter()
        .map(|m| ((m.mean - mean) / m.se).abs())
        .fold(0.0, f64::max);
    let dev_in: Vec<String> = (0..40)
        .filter(|&k| inside(k))
        .map(|k| format!("{:+.1}σ", (all[k].mean - mean) / all[k].se))
        .collect();
    let spread = planes.iter().map(|m| m.mean).fold(f64::MIN, f64::max)
        / planes.iter().map(|m| m.mean).fold(f64::MAX, f64::min)
        - 1.0;
    let thr = crate::studies::golden::bonferroni_t(1e-4, np, (nb.max(3) - 1) as f64);
    Check {
        diagnosis: String::new(),
        group: "baths".into(),
        name: "P_zz(z) flat (method of planes): largest |z| of a plane against the mean".into(),
        measured: worst,
        se: 0.0,
        theory: 0.0,
        source: "momentum balance with mirror symmetry about each line, PHYSICS.md §4.2".into(),
        tolerance: thr,
        z: 0.0,
        pass: worst <= thr,
        note: format!(
            "paper mixture, r = 0.9, T2/T1 = 3, {np} of 40 planes, {nb} blocks, {coll} collisions; mean P_zz = {mean:.5}, (max − min)/min = {:.2} %; \
             left out (bath layers, body force): {} at {}; threshold: Bonferroni at 1e-4 over {np} planes, Student t",
            100.0 * spread,
            excluded.join(", "),
            dev_in.join(", ")
        ),
    }
}

fn bath_checks(size: Size) -> Vec<Check> {
    let g = "baths";
    let mut out = vec![];
    for t2 in [1.0, 4.0, 9.0] {
        let text = scene_text(
            &[(1.0, 1.0, 1296)],
            160.0,
            31,
            &format!(
                "[baths]\n[[baths.line]]\nz = 30.0\ntemperature = {t2}\n[[baths.line]]\nz = 110.0\ntemperature = 1.0\n"
            ),
        );
        let s = Scene::from_toml(&text, "ideal").unwrap();
        let lines = Lines::new(s.lines.clone(), 160.0, 0.0, dynamics_rng(31));
        let mut e = Engine::new(build_system(&s, Ghost, lines).unwrap(), Checker::Off);
        let warm = size.ideal_time / 10.0;
        let why = e
            .run(
                Stop {
                    collisions: u64::MAX,
                    time: Some(warm),
                },
                &mut NoObserver,
                &mut Control::none(),
            )
            .unwrap();
        assert_eq!(
            why,
            crate::core::engine::StopReason::Time,
            "ideal-gas warm-up ended early"
        );
        // No rebasing, so that event times stay absolute for the observer.
        e.rebase_every = 0;
        let mut obs = RenewalEnergy::new(&e.sys.p, warm, warm + size.ideal_time);
        let why = e
            .run(
                Stop {
                    collisions: u64::MAX,
                    time: Some(warm + 4.0 * size.ideal_time),
                },
                &mut obs,
                &mut Control::none(),
            )
            .unwrap();
        assert_eq!(
            why,
            crate::core::engine::StopReason::Time,
            "ideal-gas run ended early"
        );
        let (m, flights) = obs.average();
        let th = theory::ideal_gas_bath_energy(1.0, t2);
        out.push(check(
            g,
            &format!("ideal gas ⟨E⟩ per particle, T2/T1 = {t2}"),
            m,
            th,
            0.01 * th,
            "exact time average √(T1T2)/2, PHYSICS.md §4.2",
            format!("collisions off, 1296 particles; renewal-reward over the {flights} complete flights that start in a window of {} time units, particles with |sin θ| > 0.3; δ_th = 1 % for flights still open 3 windows later", size.ideal_time),
        ));
    }
    out.push(pzz_check(size));
    // "Always −": each slab keeps its particles; energy budget closes.
    let (_, mut e) = paper_bath_engine("minus", 41);
    let inside = |e: &Engine<Constant, Lines>| {
        (0..e.sys.n()).filter(|&i| e.sys.baths.slab(i) == 0).count() as f64
    };
    let n0 = inside(&e);
    let e0 = e.sys.kinetic_energy();
    run_to(&mut e, (size.blocks as f64 * size.block_cpp * 648.0) as u64);
    let n1 = inside(&e);
    let coll = e.sys.tally.collisions;
    out.push(Check {
        diagnosis: String::new(),
        group: g.into(),
        name: "\"always −\": change of the particle count between the lines".into(),
        measured: n1 - n0,
        se: 0.0,
        theory: 0.0,
        source: "exact (the paper; PHYSICS.md §4.2)".into(),
        tolerance: 0.0,
        z: 0.0,
        pass: n1 == n0,
        note: format!(
            "paper mixture, r = 0.9, T2/T1 = 3, {coll} collisions, {} line crossings",
            e.sys.tally.line_crossings
        ),
    });
    let t = &e.sys.tally;
    let res = (e.sys.kinetic_energy() - e0) - (t.bath_input.value() - t.collision_loss.value());
    let rel = res.abs() / t.gross_flux.value();
    out.push(Check {
        diagnosis: String::new(),
        group: g.into(),
        name: "energy budget |ΔE − (in − loss)| / Σ|ΔE|".into(),
        measured: rel,
        se: 0.0,
        theory: 0.0,
        source: "exact identity, PHYSICS.md §1.1".into(),
        tolerance: 1e-9,
        z: 0.0,
        pass: rel <= 1e-9,
        note: format!("same run; gross flux {:.4e}", t.gross_flux.value()),
    });
    out
}

/// A long elastic run without baths (issue 5, case 6): energy and momentum must stay at
/// round-off, no overlap at the end, time rebasing all along.
///
/// Bound: each collision changes the kinetic energy by a rounding error of a few ulps of
/// the pair's energy, with random sign; over `n` collisions the relative error of the
/// total grows like `ε √(n/N)·O(10)`, `ε = 1.1e-16`: about 3e-13 for `n = 1e8`, `N =
/// 1296`. We allow 1e-10 (energy) and 1e-10 of `Σ m|v|` (momentum), which a systematic
/// error of one ulp per collision (1e-16 · 1e8 = 1e-8) would exceed.
fn long_run_checks(size: Size) -> Vec<Check> {
    let g = "long-run";
    let text = scene_text(
        &[(1.0, 1.0, 1296)],
        box_for(&[(1.0, 1.0, 1296)], 0.2),
        61,
        "",
    );
    let mut e = engine_for(&text, Elastic, NoBaths);
    let e0 = e.sys.kinetic_energy();
    let p0 = e.sys.momentum();
    let scale: f64 = e.sys.p.iter().map(|q| q.v[0].abs() + q.v[1].abs()).sum();
    let start = std::time::Instant::now();
    run_to(&mut e, size.long_collisions);
    let secs = start.elapsed().as_secs_f64();
    let de = (e.sys.kinetic_energy() - e0).abs() / e0;
    let p1 = e.sys.momentum();
    let dp = (p1[0] - p0[0]).abs().max((p1[1] - p0[1]).abs()) / scale;
    let overlaps = e.check_all().err().map(|x| x.to_string());
    let note = format!(
        "N = 1296, ν = 0.2, {} collisions, {} rebasings, simulated time {:.4e}, {secs:.0} s",
        e.sys.tally.collisions,
        e.counts.rebases,
        e.time()
    );
    let exact = |name: &str, m: f64, tol: f64, src: &str| Check {
        diagnosis: String::new(),
        group: g.into(),
        name: name.into(),
        measured: m,
        se: 0.0,
        theory: 0.0,
        source: src.into(),
        tolerance: tol,
        z: 0.0,
        pass: m <= tol,
        note: note.clone(),
    };
    let state_ok = overlaps.is_none();
    vec![
        exact(
            "relative energy error |E − E0|/E0",
            de,
            1e-10,
            "energy conservation; round-off bound in the module docs",
        ),
        exact(
            "momentum drift / Σ|v|",
            dp,
            1e-10,
            "momentum conservation; round-off bound",
        ),
        Check {
            pass: state_ok,
            measured: if state_ok { 0.0 } else { 1.0 },
            note: overlaps.unwrap_or_else(|| note.clone()),
            ..exact(
                "state check at the end (overlaps, finiteness, cells, events in the past)",
                0.0,
                0.0,
                "exact",
            )
        },
    ]
}

/// All checks, grouped; with raw data for the plots.
pub fn run_all(size: Size) -> (Vec<Check>, Raw) {
    let mut raw = Raw::default();
    let mut all = equilibrium_checks(size, &mut raw);
    all.extend(cooling_checks(size, &mut raw));
    all.extend(bath_checks(size));
    all.extend(long_run_checks(size));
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

/// Fraction of collisions the TC model makes elastic in the free-cooling protocol of
/// [`cooling_series`] (same seeds), up to `c1` collisions per particle.
pub fn tc_fraction_in_cooling(r: f64, tc: f64, n: usize, c1: f64, replicas: usize) -> f64 {
    let mono = [(1.0, 1.0, n)];
    let l = box_for(&mono, 0.2);
    let (mut over, mut all) = (0u64, 0u64);
    for k in 0..replicas {
        let mut e = engine_for(
            &scene_text(&mono, l, 1000 + k as u64, ""),
            Tc::new(r, tc, n),
            NoBaths,
        );
        run_to(&mut e, (c1 * n as f64 / 2.0).round() as u64);
        over += e.sys.rule.elastic_overrides();
        all += e.sys.tally.collisions;
    }
    over as f64 / all.max(1) as f64
}

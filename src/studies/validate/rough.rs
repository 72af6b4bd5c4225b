//! Rough disks (PHYSICS.md §7): the mean-field coefficients of their homogeneous
//! cooling against a Monte Carlo average of the engine's collision rule, and freely
//! cooling rough gases against the mean-field solution ([`theory::rough`]).

use super::cooling::{CoolingPoint, cooling_replica, slope};
use super::*;
use crate::effects::rough::{Rough, Spin};
use theory::rough::{RoughCooling, boltzmann_dsmc, monte_carlo_rates};

/// What the report says of the rough HCS checks' design.
pub const ROUGH_DESIGN_NOTE: &str = "### Rough disks: where the mean field is held

The HCS ratio checks T_rot/T_tr at β = −0.5 and 0 failed by design, not by physics: they ran N = 64 disks at \
ν = 0.2, the largest box that stays below the shear length L_c there, and at that size the ratio sits 5–8 % \
above the mean field (β = 0 on diagnostic seeds: 0.409 at N = 64, 0.396 at N = 196), more than the \
Maxwellian approximation's 3 %. The ratio checks at β = −0.5, 0 and 0.5 now run N = 400 disks at ν = 0.05 \
(l = 159, 0.72–0.84 L_c), chosen on diagnostic seeds 9000+ (`cargo run --release --example rough_hcs -- engine \
0.95 BETA 400 0.05 400`: 0.1780, 0.3889, 0.6980 against the mean field's 0.1791, 0.3983, 0.7094, with lab and \
flow-removed frames within 1 % of each other) before the suite's seeds were run. β = 1 (long L_c) stays at \
N = 196, ν = 0.2, and the decay-rate and early-time checks at β = 0 keep their small dense box. The exact \
comparison is the dilute one: the engine at ν = 0.002 against the homogeneous Boltzmann equation solved by \
DSMC, which also shows that the Maxwellian mean field itself is about 4 % high at β ≤ 0.
";

/// Normal restitution of the rough cooling checks (the paper's r = 0.95).
pub const ROUGH_R: f64 = 0.95;
/// `(β, N, ν)` of the rough HCS ratio checks. The mean field (Maxwellian, homogeneous,
/// molecular chaos) is held where those hold: boxes well below the shear length `L_c`
/// (estimated from the rough gas's cooling rate per collision, `1 − r_eff² = 2 (A − B R)`
/// in [`theory::shear_critical_length`]; the note of each check gives `l/L_c`) and large
/// enough that the finite-size shift is below the stated 3 %. At ν = 0.2 only N ≈ 64 fits
/// below `L_c` for β ≤ 0.5, and there the ratio sits 4–8 % above the mean field (finite
/// size and dense-gas correlations); at ν = 0.05, N = 400 (l = 159, `l/L_c` = 0.72–0.84,
/// lab and flow-removed ratios within 1 % of each other: homogeneous) it is within 3 %. Fixed on diagnostic seeds 9000+ (`examples/rough_hcs.rs -- engine`)
/// before the suite's seeds were run. β = 1 has a long `L_c` and stays at ν = 0.2.
pub const ROUGH_CASES: [(f64, usize, f64); 4] = [
    (-0.5, 400, 0.05),
    (0.0, 400, 0.05),
    (0.5, 400, 0.05),
    (1.0, 196, 0.2),
];
/// `(β, N, ν)` of the decay-rate and early-time checks (unchanged: they test the mean
/// field's rates, which hold in the small dense box).
pub const ROUGH_RATES_CASE: (f64, usize, f64) = (0.0, 64, 0.2);
/// Area fraction and size of the dilute rough gas held against the Boltzmann equation.
pub const DILUTE_NU: f64 = 0.002;
/// Disks of the dilute rough gas.
pub const DILUTE_N: usize = 400;
/// Reduced moment of inertia (uniform disks).
pub const ROUGH_Q: f64 = 0.5;

/// Collisions per particle from equipartition after which the mean-field ratio
/// `T_rot/T_tr` is within 1 % of its asymptote (whole numbers; from the theory alone).
pub fn settle(co: &RoughCooling) -> f64 {
    settle_with(co.ratio(), |c| co.evolve(1.0, 1.0, c))
}

/// The first whole number of collisions per particle `c` at which `evolve(c)`, the
/// mean-field `(T_tr, T_rot)` from equipartition, has its ratio within 1 % of the
/// asymptote `ratio` (400 if none): disks and spheres alike.
pub(super) fn settle_with(ratio: f64, evolve: impl Fn(f64) -> (f64, f64)) -> f64 {
    (1..400)
        .map(f64::from)
        .find(|&c| {
            let (a, b) = evolve(c);
            (b / a / ratio - 1.0).abs() < 0.01
        })
        .unwrap_or(400.0)
}

/// Freely cooling rough disks (`r`, `beta`, `N = n`, area fraction `nu`) from
/// equipartition (spins thermal at the initial temperature), replicas with seeds
/// `7000 + k`, checkpoints every collision per particle up to `c1`.
pub fn rough_cooling_curves(
    r: f64,
    beta: f64,
    n: usize,
    nu: f64,
    replicas: usize,
    c1: f64,
) -> Vec<Vec<CoolingPoint>> {
    rough_cooling_curves_seeded(r, beta, n, nu, replicas, c1, 7000)
}

/// `L_c` of the rough gas (`r`, `beta`) at area fraction `nu` for unit radii: the smooth
/// formula at the effective restitution of the same cooling rate per collision.
pub fn rough_shear_length(r: f64, beta: f64, nu: f64) -> f64 {
    let co = RoughCooling::new(r, beta, ROUGH_Q);
    let r_eff = (1.0 - 2.0 * co.decay()).max(0.0).sqrt();
    theory::shear_critical_length(nu, 2.0, r_eff)
}

/// [`rough_cooling_curves`] at area fraction `nu` with seeds `first_seed + k`.
pub fn rough_cooling_curves_seeded(
    r: f64,
    beta: f64,
    n: usize,
    nu: f64,
    replicas: usize,
    c1: f64,
    first_seed: u64,
) -> Vec<Vec<CoolingPoint>> {
    let mono = [(1.0, 1.0, n)];
    let l = box_for(&mono, nu);
    (0..replicas)
        .map(|k| {
            let seed = first_seed + k as u64;
            let rule = Rough::new(
                Constant(r),
                vec![beta],
                vec![ROUGH_Q],
                Spin::Thermal {
                    temperature: 1.0,
                    seed,
                },
            );
            cooling_replica(&scene_text(&mono, l, seed, ""), rule, 1.0, c1)
        })
        .collect()
}

/// The rough-disk checks (group `rough`).
pub fn rough_checks(size: Size) -> Vec<Check> {
    let g = "rough";
    let mut out = vec![];
    // The coefficients: 4 · 10⁵ (full) collision samples at each of four states, both rates;
    // the largest |z| of the 8 against 4.5 (false-alarm rate 6e-5 for all 8).
    let samples = size.replicas * 1000;
    let mut zmax: f64 = 0.0;
    let states = [
        (0.95, 0.0, 1.0, 1.0),
        (0.95, 0.5, 1.0, 0.2),
        (0.7, -0.6, 1.0, 3.0),
        (0.9, 1.0, 2.0, 0.5),
    ];
    for (k, &(r, beta, tt, tr)) in states.iter().enumerate() {
        let co = RoughCooling::new(r, beta, ROUGH_Q);
        let (a, b) = co.rates(tt, tr);
        let (ma, mb) = monte_carlo_rates(r, beta, ROUGH_Q, tt, tr, samples, 90 + k as u64);
        zmax = zmax
            .max(((ma.mean - a) / ma.se).abs())
            .max(((mb.mean - b) / mb.se).abs());
    }
    out.push(bound(
        g,
        "mean-field rates against Monte Carlo, largest |z|",
        zmax,
        K_SIGMA,
        "the collision rule averaged over Maxwellians, PHYSICS.md §7",
        format!(
            "dT_tr/dC and dT_rot/dC at 4 states (r, β, T_tr, T_rot) = {states:?}, {samples} weighted pairs each"
        ),
    ));
    for &(beta, _, _) in &ROUGH_CASES[..3] {
        out.push(boltzmann_check(ROUGH_R, beta, beta, size));
    }
    let cases =
        ROUGH_CASES
            .iter()
            .map(|&c| (c, true, false))
            .chain([(ROUGH_RATES_CASE, false, true)]);
    for ((beta, n, nu), ratio_check, rate_checks) in cases {
        let co = RoughCooling::new(ROUGH_R, beta, ROUGH_Q);
        let c0 = settle(&co);
        let c1 = c0 + 20.0;
        let curves = rough_cooling_curves(ROUGH_R, beta, n, nu, size.replicas, c1);
        let l = box_for(&[(1.0, 1.0, n)], nu);
        let note = format!(
            "r = {ROUGH_R}, q = {ROUGH_Q}, N = {n}, l = {l:.1} ({:.2} L_c), ν = {nu}, {} replicas from equipartition; window C = {c0}…{c1}; T_tr relative to the flow (K = 5)",
            l / rough_shear_length(ROUGH_R, beta, nu),
            size.replicas
        );
        // Per replica: the measured late ratio and the mean-field curve from that
        // replica's own initial temperatures, averaged over the same checkpoints.
        let mut ratio = vec![];
        let mut ratio_th = vec![];
        let mut decay = vec![];
        let mut early = (vec![], vec![]);
        for rep in &curves {
            let (t0, w0) = (rep[0].t, rep[0].t_rot);
            let late: Vec<&CoolingPoint> = rep.iter().filter(|p| p.c >= c0 - 1e-9).collect();
            let k = late.len() as f64;
            ratio.push(late.iter().map(|p| p.t_rot / p.t).sum::<f64>() / k);
            ratio_th.push(
                late.iter()
                    .map(|p| {
                        let (a, b) = co.evolve(t0, w0, p.c);
                        b / a
                    })
                    .sum::<f64>()
                    / k,
            );
            decay.push(-slope(
                &late.iter().map(|p| (p.c, p.ln_t)).collect::<Vec<_>>(),
            ));
            let p2 = &rep[2];
            let (a, b) = co.evolve(t0, w0, p2.c);
            early.0.push(p2.t / a);
            early.1.push(p2.t_rot / b);
        }
        let th = ratio_th.iter().sum::<f64>() / ratio_th.len() as f64;
        if ratio_check {
            out.push(check(
                g,
                &format!("T_rot/T_tr in the HCS, β = {beta}"),
                mean_se(&ratio),
                th,
                0.03 * th,
                "2D mean field (Luding et al. 1998 form), PHYSICS.md §7",
                format!(
                    "{note}; asymptote R = {:.4}; δ_th = 3 % (Maxwellian approximation)",
                    co.ratio()
                ),
            ));
            if let Some(c) = out.last_mut() {
                c.diagnosis = "Redesigned after failing by design at N = 64, ν = 0.2 (β = −0.5: 0.193 against 0.1796, \
                β = 0: 0.415 against 0.399, the suite's seeds): there the box that stays below L_c holds so few \
                disks that the finite-size shift (β = 0, diagnostic seeds: 0.409 at N = 64, 0.396 at N = 196) and \
                dense-gas correlations exceed the mean field's 3 %. Moved to ν = 0.05, N = 400 on diagnostic seeds \
                9000+ (0.1780, 0.3889, 0.6980 for β = −0.5, 0, 0.5, lab and flow-removed frames within 1 %) before \
                the suite's seeds were run. The mean field is not the exact dilute answer: the rows 'dilute \
                against Boltzmann' (DSMC) find it 4 % high at β ≤ 0, and that comparison is the exact one."
                .into();
            }
        }
        if rate_checks {
            out.push(check(
                g,
                "−d ln T_tr/dC, late, β = 0",
                mean_se(&decay),
                co.decay(),
                0.03 * co.decay(),
                "2D mean field A − B R, PHYSICS.md §7",
                format!("{note}; δ_th = 3 % (velocity correlations and non-Gaussian tails, as a2 for smooth disks)"),
            ));
            for (name, v) in [("T_tr", &early.0), ("T_rot", &early.1)] {
                out.push(check(
                    g,
                    &format!("{name} at C = 2 over mean field, β = 0"),
                    mean_se(v),
                    1.0,
                    0.01,
                    "2D mean field from each replica's initial state, PHYSICS.md §7",
                    format!("{note}; δ_th = 1 % (the state is near Maxwellian so early)"),
                ));
            }
        }
    }
    out
}

/// The late `T_rot/T_tr` of the dilute rough gas ([`DILUTE_N`] disks at ν = [`DILUTE_NU`],
/// rule `(r, beta_engine)`, the suite's seeds) against the exact solution of the
/// homogeneous Boltzmann equation for `(r, beta_theory)` by [`boltzmann_dsmc`] (four
/// runs of `250 × replicas` particles, seeds 11–14), over the same window. No
/// approximation beyond molecular chaos and the dilute limit: `δ_th` = 0.5 % for the
/// density and size of the engine's gas. `beta_engine ≠ beta_theory` shows the check
/// failing on a wrong rule.
pub fn boltzmann_check(r: f64, beta_engine: f64, beta_theory: f64, size: Size) -> Check {
    let co = RoughCooling::new(r, beta_theory, ROUGH_Q);
    let c0 = settle(&co);
    let c1 = c0 + 20.0;
    let curves =
        rough_cooling_curves_seeded(r, beta_engine, DILUTE_N, DILUTE_NU, size.replicas, c1, 7000);
    let ratio: Vec<f64> = curves
        .iter()
        .map(|rep| {
            let late: Vec<&CoolingPoint> = rep.iter().filter(|p| p.c >= c0 - 1e-9).collect();
            late.iter().map(|p| p.t_rot / p.t).sum::<f64>() / late.len() as f64
        })
        .collect();
    let n = 250 * size.replicas;
    let dsmc: Vec<f64> = (11..15)
        .map(|seed| {
            let late: Vec<f64> = boltzmann_dsmc(r, beta_theory, ROUGH_Q, n, c1, seed)
                .into_iter()
                .filter(|p| p.c >= c0)
                .map(|p| p.ratio)
                .collect();
            late.iter().sum::<f64>() / late.len() as f64
        })
        .collect();
    let d = mean_se(&dsmc);
    let m = mean_se(&ratio);
    // Both sides are noisy: the tolerance takes both standard errors.
    let combined = MeanSe {
        mean: m.mean,
        se: (m.se * m.se + d.se * d.se).sqrt(),
    };
    let mut c = check(
        "rough",
        &format!("T_rot/T_tr dilute against Boltzmann, β = {beta_theory}"),
        combined,
        d.mean,
        0.005 * d.mean,
        "homogeneous Boltzmann equation by DSMC, PHYSICS.md §7",
        format!(
            "engine: r = {r}, β = {beta_engine}, N = {DILUTE_N}, ν = {DILUTE_NU}, {} replicas, SE {:.1e}; DSMC: 4 × {n} particles, SE {:.1e}; window C = {c0}…{c1}; mean field {:.4} (Boltzmann/mean field = {:.4})",
            size.replicas,
            m.se,
            d.se,
            co.ratio(),
            d.mean / co.ratio()
        ),
    );
    c.diagnosis = "Added after the mean-field ratio checks failed at full length: designed on seeds 9000+ (engine) \
        and 1–2 (DSMC), its verdicts are from the suite's fresh seeds."
        .into();
    c
}

//! Uniform shear flow (PHYSICS-SHEAR.md §3–§4): the inelastic steady state against the
//! sheet's Enskog table, and the elastic shear viscosity against Enskog's η* of disks,
//! each from `edmd run` on a generated scene ([`crate::run::run_scene`]) and its
//! `summary.json` `shear` block.
//!
//! Inelastic (r = 0.9, 0.8 at φ = 0.1, 0.2): a box of about 50 × 50 radii (80 or 160
//! disks), small enough to stay homogeneous (§3.4: banding sets in near φ ≈ 0.25–0.3);
//! the monitors are the mean flow and the density by slice, each checked flat within
//! its SEs. Tolerances: `a*`, `P_xx/p` and `μ` 3 %, `T*` 6 % of the table (the sheet's
//! judgement of Enskog's accuracy), plus 4.5 block SEs.
//!
//! Elastic (φ = 0.05, 0.1, 0.2): disks heated by the shear from `T = 1` at `a* = 0.04`
//! for 500 collisions per disk. `a*` falls as the gas heats (`ln √T` grows by about
//! `η* a*²/2` per `1/ν₀`, so `a* ∝ 1/√T` ends near 0.025): `a* ≤ 0.05` throughout, the
//! Burnett correction (`≈ 1.5 a*²`) stays below 0.3 %, and a longer run would only
//! add blocks of weaker signal, so the precision comes from the number of disks. `η/η₀` per block from
//! `−P_xz/γ̇` at the block's own temperature, and from the heating rate: exactly
//! `dT/dt = η γ̇²/n` (2D), so `√T` grows linearly at the slope
//! `η* √m γ̇²/(4σ n √π)`, fitted in eight stretches of the run. Theory: Enskog's η*
//! with Henderson's χ and the second-Sonine factor 1.022 ± 0.003 on its kinetic part;
//! tolerance 3 % (§4.4) plus 4.5 SEs.

use super::*;
use crate::io::output::ReducedRheology;
use crate::run::{RunOptions, run_scene};
use theory::shear::{
    DILUTE_USF_ACCURACY, ENSKOG_USF_ACCURACY, SONINE_ETA, dilute_usf, enskog_eta_elastic,
    enskog_usf,
};

/// Seed of the inelastic steady states (fixed before their data were seen).
pub const SHEAR_SEED: u64 = 410;
/// Seed of the elastic viscosity runs.
pub const VISCOSITY_SEED: u64 = 420;
/// Seed of the dilute runs extrapolated to `φ → 0`.
pub const DILUTE_SEED: u64 = 440;

/// The dilute extrapolation: restitutions, and the area fractions run at each.
pub const DILUTE_RS: [f64; 2] = [0.9, 0.8];
/// Area fractions of the dilute runs (800 disks each).
pub const DILUTE_PHIS: [f64; 3] = [0.01, 0.02, 0.04];

/// The inelastic steady states checked: `(φ, r, disks)`, box side from `φ`.
pub const USF_STATES: [(f64, f64, usize); 4] = [
    (0.1, 0.9, 80),
    (0.2, 0.9, 160),
    (0.1, 0.8, 80),
    (0.2, 0.8, 160),
];

/// A sheared scene of `n` equal disks (a = 1, m = 1) at area fraction `phi`.
#[allow(clippy::too_many_arguments)]
pub fn usf_scene(
    phi: f64,
    r: f64,
    n: usize,
    rate: f64,
    t0: f64,
    seed: u64,
    warmup: u64,
    collisions: u64,
    interval: f64,
) -> String {
    let l = (n as f64 * std::f64::consts::PI / phi).sqrt();
    format!(
        "version = 1\nseed = {seed}\n[box]\nlx = {l}\nly = {l}\n[[species]]\nname = \"disk\"\n\
         radius = 1.0\nmass = 1.0\ncount = {n}\n[collisions]\nrestitution = {r}\n\
         [shear]\nrate = {rate}\n[init]\ntemperature = {t0}\n[run]\nwarmup_collisions = {warmup}\n\
         collisions = {collisions}\nsample_interval = {interval}\n[profiles]\nslices = 10\n"
    )
}

fn run_text(text: &str) -> crate::run::RunOutput {
    let s = Scene::from_toml(text, "shear").expect("validation scenes are valid");
    run_scene(&s, RunOptions::default(), &mut Control::none()).expect("validation runs")
}

/// The reduced rheology of a run of equal disks (its `summary.json` `shear.reduced`).
fn reduced(o: &crate::run::RunOutput) -> ReducedRheology {
    o.summary
        .shear
        .as_ref()
        .and_then(|s| s.reduced.clone())
        .expect("equal disks")
}

/// The homogeneity monitors of a sheared run at rate `rate`: the largest
/// `|u_x − γ̇ z|/SE` and `|n(z) − n|/SE` over its profile slices (10 of them).
fn monitors(o: &crate::run::RunOutput, rate: f64) -> (f64, f64) {
    let z_flow = largest_z(&o.profiles, |p| {
        (
            p.u_x.unwrap_or(f64::NAN),
            p.u_x_se.unwrap_or(f64::NAN),
            rate * p.z_paper * 2.0,
        )
    });
    (
        z_flow,
        largest_z(&o.profiles, |p| (p.density, p.density_se, 0.1)),
    )
}

/// Largest `|x − x₀|/SE` over the profile rows, with `x₀` the expected value.
fn largest_z(
    rows: &[crate::observe::ProfileRow],
    f: impl Fn(&crate::observe::ProfileRow) -> (f64, f64, f64),
) -> f64 {
    rows.iter()
        .map(|r| {
            let (x, se, want) = f(r);
            ((x - want) / se).abs()
        })
        .fold(0.0, f64::max)
}

/// The shear-flow checks (group `shear`).
pub fn shear_checks(size: Size) -> Vec<Check> {
    let g = "shear";
    let mut out = vec![];
    for (k, &(phi, r, n)) in USF_STATES.iter().enumerate() {
        out.extend(usf_state_checks(
            phi,
            r,
            r,
            n,
            size.shear_collisions,
            SHEAR_SEED + k as u64,
        ));
    }
    for (k, &r) in DILUTE_RS.iter().enumerate() {
        out.extend(dilute_usf_checks(
            r,
            r,
            800,
            size.shear_collisions,
            DILUTE_SEED + 10 * k as u64,
        ));
    }
    // Elastic viscosity.
    let (fe, fe_err) = SONINE_ETA;
    for (k, phi) in [0.05, 0.1, 0.2].into_iter().enumerate() {
        let n = size.viscosity_disks;
        let (sigma, mass) = (2.0, 1.0);
        let dens = phi / std::f64::consts::PI;
        let rate = 0.04 * theory::shear::nu0(dens, sigma, 1.0, mass);
        let collisions = 250 * n as u64;
        let interval = 0.5 / theory::shear::nu0(dens, sigma, 1.0, mass);
        let seed = VISCOSITY_SEED + k as u64;
        let text = usf_scene(
            phi,
            1.0,
            n,
            rate,
            1.0,
            seed,
            5 * n as u64,
            collisions,
            interval,
        );
        let o = run_text(&text);
        let red = reduced(&o);
        let chi = theory::henderson_g(phi);
        let th = enskog_eta_elastic(phi, chi, fe);
        let delta = (0.03f64.hypot(fe_err / fe)) * th;
        let src = "Enskog η* (Henderson χ) × 1.022 on the kinetic part, PHYSICS-SHEAR.md §3.1";
        let a_end = red.a_star.mean;
        let note = format!(
            "{n} disks, φ = {phi}, γ̇ = {rate:.4} (a* 0.04 at the start, {a_end:.3} on average), {collisions} collisions (seed {seed})"
        );
        out.push(check(
            g,
            &format!("elastic η/η₀ from −P_xz/γ̇, φ = {phi}"),
            red.eta,
            th,
            delta,
            src,
            note.clone(),
        ));
        // The heating rate: √T against time, slope per stretch.
        let time = o.timeseries.column("time").expect("time");
        let temp = o.timeseries.column("temperature").expect("temperature");
        let stretches = 8;
        let len = time.len() / stretches;
        let slopes: Vec<f64> = (0..stretches)
            .map(|s| {
                let (t, y): (Vec<f64>, Vec<f64>) = (s * len..(s + 1) * len)
                    .map(|i| (time[i], temp[i].sqrt()))
                    .unzip();
                let (tm, ym) = (
                    t.iter().sum::<f64>() / len as f64,
                    y.iter().sum::<f64>() / len as f64,
                );
                let sxy: f64 = t.iter().zip(&y).map(|(a, b)| (a - tm) * (b - ym)).sum();
                let sxx: f64 = t.iter().map(|a| (a - tm) * (a - tm)).sum();
                // η* = slope · 4σ n √π / (√m γ̇²).
                sxy / sxx * 4.0 * sigma * dens * std::f64::consts::PI.sqrt()
                    / (mass.sqrt() * rate * rate)
            })
            .collect();
        out.push(check(
            g,
            &format!("elastic η/η₀ from the heating rate d√T/dt, φ = {phi}"),
            mean_se(&slopes),
            th,
            delta,
            src,
            note,
        ));
    }
    out
}

/// The checks of one inelastic steady state: a run at restitution `r_run` against the
/// table's state at `(phi, r_table)` (the same `r` in the suite; another one shows that
/// the checks can fail: a run at `r = 0.81`, the restitution applied twice, fails the
/// `r = 0.9` row).
pub fn usf_state_checks(
    phi: f64,
    r_run: f64,
    r_table: f64,
    n: usize,
    collisions: u64,
    seed: u64,
) -> Vec<Check> {
    let g = "shear";
    let mut out = vec![];
    let m = |x: &crate::observe::stats::MeanSe| *x;
    let r = r_table;
    let th = enskog_usf(phi, r).expect("a tabulated state");
    // T from the table at γ̇ = 0.1 (m = 1, σ = 2): the run starts near its state.
    let rate = 0.1;
    let t0 = th.t_star * rate * rate * 4.0;
    let interval = 2.0 / (rate * 10.0);
    let text = usf_scene(
        phi,
        r_run,
        n,
        rate,
        t0,
        seed,
        200 * n as u64,
        collisions,
        interval,
    );
    let o = run_text(&text);
    let red = reduced(&o);
    let note = format!(
        "{n} disks, φ = {phi}, r = {r_run}, γ̇ = {rate}, {collisions} collisions after {} (seed {seed})",
        200 * n
    );
    let src = "Enskog Monte Carlo, PHYSICS-SHEAR.md §3.3";
    let (acc, acc_t) = ENSKOG_USF_ACCURACY;
    let state = format!("φ = {phi}, r = {r}");
    out.push(check(
        g,
        &format!("USF a* = γ̇/ν₀, {state}"),
        m(&red.a_star),
        th.a_star,
        acc * th.a_star,
        src,
        note.clone(),
    ));
    out.push(check(
        g,
        &format!("USF T* = T/(mγ̇²σ²), {state}"),
        m(&red.t_star),
        th.t_star,
        acc_t * th.t_star,
        src,
        note.clone(),
    ));
    out.push(check(
        g,
        &format!("USF P_xx/p, {state}"),
        m(&red.pxx_p),
        th.pxx_p,
        acc * th.pxx_p,
        src,
        note.clone(),
    ));
    out.push(check(
        g,
        &format!("USF μ = −P_xz/p, {state}"),
        m(&red.mu),
        th.mu,
        acc * th.mu,
        src,
        note.clone(),
    ));
    // Homogeneity monitors: 10 slices each, Bonferroni 4.5 SE per slice at 1e-4
    // for the pair.
    let (z_flow, z_dens) = monitors(&o, rate);
    out.push(bound(
        g,
        &format!(
            "USF homogeneous: largest |u_x − γ̇z|/SE and |n(z) − n|/SE over 10 slices, {state}"
        ),
        z_flow.max(z_dens),
        K_SIGMA,
        "u_x = γ̇ z, n uniform (PHYSICS-SHEAR.md §3.4)",
        format!("{note}; u_x {z_flow:.2}, n {z_dens:.2}"),
    ));
    out
}

/// Weighted least-squares line `y = c₀ + c₁ x` through points with standard errors:
/// the intercept `c₀` with its SE, `√(S_xx/(S S_xx − S_x²))`, weights `1/SE²`.
pub fn intercept(x: &[f64], y: &[MeanSe]) -> MeanSe {
    let (mut s, mut sx, mut sxx, mut sy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&x, y) in x.iter().zip(y) {
        let w = 1.0 / (y.se * y.se);
        s += w;
        sx += w * x;
        sxx += w * x * x;
        sy += w * y.mean;
        sxy += w * x * y.mean;
    }
    let det = s * sxx - sx * sx;
    MeanSe {
        mean: (sxx * sy - sx * sxy) / det,
        se: (sxx / det).sqrt(),
    }
}

/// The dilute limit of steady shear flow (PHYSICS-SHEAR.md §3.2, §4.5): runs of `n`
/// disks at restitution `r_run` and the area fractions [`DILUTE_PHIS`], each quantity
/// extrapolated linearly to `φ → 0` (weighted by its block SEs) and checked against the
/// DSMC row at `r_table` within the sheet's 1 % plus 4.5 SEs of the intercept.
///
/// Why these runs: 800 disks in every run, so that the `O(1/N)` finite-number effects
/// are the same at each `φ` (and below 0.1 %); boxes of 4.5, 6.3 and 9 mean free paths,
/// homogeneous (the monitors are checked); the steady state reached from the DSMC
/// temperature in 50 collisions per disk. Curvature: the Enskog table's `a*(φ)` bends
/// by about `−0.6 φ²` (between φ = 0.1 and 0.2), which biases a line through
/// φ = 0.01–0.04 at `φ = 0` by about 0.1 %, well inside the 1 %. The homogeneity
/// monitors: 10 slices × 2 profiles × 3 runs, each within 4.5 SEs (false alarm about
/// 4e-4 for the bound).
pub fn dilute_usf_checks(
    r_run: f64,
    r_table: f64,
    n: usize,
    collisions: u64,
    seed: u64,
) -> Vec<Check> {
    let g = "shear";
    let th = dilute_usf(r_table).expect("a tabulated restitution");
    let (sigma, mass) = (2.0, 1.0);
    let mut reds = vec![];
    let mut worst: f64 = 0.0;
    for (k, &phi) in DILUTE_PHIS.iter().enumerate() {
        let dens = phi / std::f64::consts::PI;
        // At T = 1 the DSMC a* fixes γ̇ = a* ν₀(T = 1): the run starts near its state.
        let rate = th.a_star * theory::shear::nu0(dens, sigma, 1.0, mass);
        let interval = 2.0 / theory::shear::nu0(dens, sigma, 1.0, mass);
        let text = usf_scene(
            phi,
            r_run,
            n,
            rate,
            1.0,
            seed + k as u64,
            50 * n as u64,
            collisions,
            interval,
        );
        let o = run_text(&text);
        let (z_flow, z_dens) = monitors(&o, rate);
        worst = worst.max(z_flow).max(z_dens);
        reds.push(reduced(&o));
    }
    let note = format!(
        "{n} disks at φ = {:?}, r = {r_run}, {collisions} collisions each after {} (seeds {seed}–{}); linear fit to φ → 0",
        DILUTE_PHIS,
        50 * n,
        seed + DILUTE_PHIS.len() as u64 - 1
    );
    let src = "DSMC, PHYSICS-SHEAR.md §3.2";
    let r = r_table;
    let x = DILUTE_PHIS;
    let fit = |f: &dyn Fn(&ReducedRheology) -> MeanSe| -> MeanSe {
        intercept(&x, &reds.iter().map(f).collect::<Vec<_>>())
    };
    let acc = DILUTE_USF_ACCURACY;
    let mut out = vec![];
    for (name, m, want) in [
        ("a* = γ̇/ν₀", fit(&|d| d.a_star), th.a_star),
        ("P_xx/p", fit(&|d| d.pxx_p), th.pxx_p),
        ("μ = −P_xz/p", fit(&|d| d.mu), -th.pxz_p),
        ("η/η₀", fit(&|d| d.eta), th.eta),
    ] {
        out.push(check(
            g,
            &format!("dilute USF {name} at φ → 0, r = {r}"),
            m,
            want,
            acc * want.abs(),
            src,
            note.clone(),
        ));
    }
    out.push(bound(
        g,
        &format!("dilute USF homogeneous: largest |u_x − γ̇z|/SE and |n(z) − n|/SE, r = {r}"),
        worst,
        K_SIGMA,
        "u_x = γ̇ z, n uniform (PHYSICS-SHEAR.md §3.4)",
        note,
    ));
    out
}

//! Transients from a scene (PHYSICS.md §10): the checks run `edmd run`'s own path
//! ([`crate::run::run_scene`]) on scene files and read its time series and summary, so
//! what they test is what a user gets.
//!
//! - Haff's law and the Sonine a2 of the cooling state from `timeseries.csv`, on the
//!   states and windows of the `cooling` group's checks (same tolerance policy).
//! - The shear instability: the longest shear waves' energy relative to the heat grows in
//!   a box above `L_c` at the linear rate and does not grow below it (§3.4, §10.6).
//! - A Knudsen gas (collisions off) between thermal walls: `⟨E⟩ = √(T1 T2)` (§6.1).
//! - The energy budget closes row by row.

use super::*;
use crate::run::{RunOptions, run_scene};

const G: &str = "transients";

/// The stable cooling scene (`scenes/hcs-r0.90-stable.toml`).
pub const HCS_STABLE: &str = include_str!("../../../scenes/hcs-r0.90-stable.toml");
/// The unstable cooling scene (`scenes/hcs-r0.90-unstable.toml`).
pub const HCS_UNSTABLE: &str = include_str!("../../../scenes/hcs-r0.90-unstable.toml");
/// The Knudsen scene (`scenes/knudsen.toml`).
pub const KNUDSEN_SCENE: &str = include_str!("../../../scenes/knudsen.toml");

/// First seed of the replicas of these checks (other seeds than the `cooling` group's).
pub const TRANSIENT_SEED: u64 = 7000;

/// Window of the shear-growth fit, in collisions per particle: after the growing wave
/// has risen above the noise (a few e-folds) and before it saturates (`E/T ~ N/4`).
/// Fixed from the linear estimate before any run.
pub const SHEAR_WINDOW: (f64, f64) = (25.0, 55.0);

/// The time series of one run of scene text `text` with seed `seed` and the run's
/// stop at `c_stop` collisions per particle; `(columns, rows)`.
fn series(text: &str, seed: u64, c_stop: f64) -> crate::observe::series::TimeSeries {
    let mut s = Scene::from_toml(text, "transient").expect("committed scenes are valid");
    s.seed = seed;
    s.stop_collisions_per_particle = Some(c_stop);
    run_scene(&s, RunOptions::default(), &mut Control::none())
        .expect("cooling runs do not fail")
        .timeseries
}

/// Least-squares slope of `y` on `x` over the rows with `x` in `[x0, x1]`.
fn window_slope(x: &[f64], y: &[f64], x0: f64, x1: f64) -> f64 {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(c, _)| (x0..=x1).contains(*c))
        .map(|(&c, &v)| (c, v))
        .collect();
    super::cooling::slope(&pts)
}

/// Haff's slope and the mean `a2` over `[c0, c1]` from the time series of `replicas`
/// runs of an HCS scene of `n` disks at ν = 0.2 and restitution `r`.
pub fn haff_from_scene(
    r: f64,
    n: usize,
    replicas: usize,
    (c0, c1): (f64, f64),
) -> (Vec<f64>, Vec<f64>) {
    let l = box_for(&[(1.0, 1.0, n)], 0.2);
    let text = scene_text(
        &[(1.0, 1.0, n)],
        l,
        1,
        &format!(
            "[collisions]\nrestitution = {r}\n[run]\nsample_every_collisions = 0.5\n[timeseries]\nflow_modes = {COOLING_FLOW_MODES}\n[profiles]\nslices = 4\n"
        ),
    );
    let mut slopes = vec![];
    let mut a2s = vec![];
    for k in 0..replicas {
        let ts = series(&text, TRANSIENT_SEED + k as u64, c1);
        let c = ts.column("collisions_per_particle").expect("column");
        let t = ts.column("temperature_flow_removed").expect("column");
        let a2 = ts.column("a2").expect("column");
        let ln_t: Vec<f64> = t.iter().map(|x| x.ln()).collect();
        slopes.push(window_slope(&c, &ln_t, c0, c1));
        let w: Vec<f64> = c
            .iter()
            .zip(&a2)
            .filter(|(c, _)| (c0..=c1).contains(*c))
            .map(|(_, &a)| a)
            .collect();
        a2s.push(w.iter().sum::<f64>() / w.len() as f64);
    }
    (slopes, a2s)
}

/// Per replica, the growth rate `d ln(E_shear/T)/dC` over [`SHEAR_WINDOW`] in scene
/// `text` (T relative to the flow).
pub fn shear_growth(text: &str, replicas: usize) -> Vec<f64> {
    shear_runs(text, replicas).0
}

/// [`shear_growth`] with the curves averaged over the replicas: `(C, ⟨ln T⟩,
/// ⟨ln(E_shear/T)⟩)` at each row (the collision schedule gives every replica the same
/// instants).
pub fn shear_runs(text: &str, replicas: usize) -> (Vec<f64>, [Vec<f64>; 3]) {
    let mut rates = vec![];
    let mut sums: Option<[Vec<f64>; 3]> = None;
    for k in 0..replicas {
        let ts = series(text, TRANSIENT_SEED + 100 + k as u64, SHEAR_WINDOW.1);
        let c = ts.column("collisions_per_particle").expect("column");
        let t = ts.column("temperature_flow_removed").expect("column");
        let e = ts.column("shear_energy").expect("column");
        let y: Vec<f64> = e.iter().zip(&t).map(|(e, t)| (e / t).ln()).collect();
        rates.push(window_slope(&c, &y, SHEAR_WINDOW.0, SHEAR_WINDOW.1));
        let ln_t: Vec<f64> = t.iter().map(|x| x.ln()).collect();
        let s = sums.get_or_insert_with(|| [c.clone(), vec![0.0; c.len()], vec![0.0; c.len()]]);
        for (i, (a, b)) in ln_t.iter().zip(&y).enumerate().take(s[0].len()) {
            s[1][i] += a / replicas as f64;
            s[2][i] += b / replicas as f64;
        }
    }
    (rates, sums.unwrap_or_default())
}

/// The linear growth rate of `E_shear/T` per collision per particle in a cooling box
/// of side `l` (PHYSICS.md §3.4): the reduced amplitude `u/√T` grows at
/// `(ζ/2)(1 − (k/k⊥)²)` per unit time, `k = 2π/l`, so the energy ratio at
/// `(ζ/ω)(1 − (L_c/l)²)` per collision per particle, `ζ/ω` Haff's slope.
pub fn shear_growth_theory(r: f64, nu: f64, l: f64) -> f64 {
    let lc = theory::shear_critical_length(nu, 2.0, r);
    let a2 = theory::a2_van_noije_ernst(r);
    -theory::haff_slope(r, a2) * (1.0 - (lc / l).powi(2))
}

/// The checks of the group.
pub(super) fn transient_checks(size: Size, raw: &mut Raw) -> Vec<Check> {
    let mut out = vec![];
    // Haff and a2 on the cooling group's states (monodisperse, ν = 0.2) and windows.
    for (r, n, c0, c1) in [(0.95, 196usize, 5.0, 60.0), (0.9, 100, 5.0, 40.0)] {
        let replicas = (size.replicas * 100 / n).max(16);
        let (slopes, a2s) = haff_from_scene(r, n, replicas, (c0, c1));
        let a2th = theory::a2_van_noije_ernst(r);
        let sth = theory::haff_slope(r, a2th);
        let dth = (theory::haff_slope(r, 1.15 * a2th) - sth).abs();
        let note = format!(
            "`edmd run` of an HCS scene, timeseries.csv rows every 0.5 collisions per particle: N = {n}, ν = 0.2, {replicas} seeds, fit over C = {c0}…{c1}, T relative to the flow (flow_modes = {COOLING_FLOW_MODES})"
        );
        out.push(check(
            G,
            &format!("Haff d ln T/dC from a scene, r = {r}"),
            mean_se(&slopes),
            sth,
            dth,
            "Haff with van Noije–Ernst a2, PHYSICS.md §3.1, §10.1",
            note.clone(),
        ));
        // As the cooling group: the snapshot a2 of N disks at fixed energy carries the
        // microcanonical offset of 2N − 2 velocity components, removed.
        let off = theory::nve_a2_offset(2.0 * n as f64 - 2.0);
        let m = mean_se(&a2s);
        out.push(check(
            G,
            &format!("a2 from a scene, r = {r}"),
            MeanSe {
                mean: m.mean - off,
                se: m.se,
            },
            a2th,
            0.15 * a2th.abs(),
            "van Noije–Ernst ±15 %, PHYSICS.md §3.2",
            format!("{note}; finite-N offset {off:.4} removed"),
        ));
    }
    // The shear instability on either side of L_c, from the committed scenes.
    let replicas = (size.replicas / 3).max(16);
    for (text, name) in [(HCS_UNSTABLE, "above"), (HCS_STABLE, "below")] {
        let s = Scene::from_toml(text, "hcs").expect("committed scenes are valid");
        let l = s.box_l[0];
        let lc = theory::shear_critical_length(0.2, 2.0, s.restitution);
        let (rates, curves) = shear_runs(text, replicas);
        raw.hcs_scenes.push((
            format!("{} (l = {:.2} L_c), mean of {replicas}", s.name, l / lc),
            curves,
        ));
        let th = shear_growth_theory(s.restitution, 0.2, l);
        let note = format!(
            "`{}`: N = {}, l = {l} = {:.2} L_c, {replicas} seeds, fit of ln(E_shear/T) over C = {}…{}",
            s.name,
            s.n(),
            l / lc,
            SHEAR_WINDOW.0,
            SHEAR_WINDOW.1
        );
        if name == "above" {
            // Stated accuracy of the linear estimate: ±30 % (PHYSICS.md §10.6).
            out.push(check(
                G,
                "shear-mode growth rate above L_c, d ln(E_shear/T)/dC",
                mean_se(&rates),
                th,
                0.3 * th.abs(),
                "linear shear instability, PHYSICS.md §3.4 (±30 %)",
                note,
            ));
        } else {
            // Below L_c an excess decays (theory rate < 0) down to the noise floor,
            // which follows T: the rate must not be positive.
            let m = mean_se(&rates);
            let mut c = bound(
                G,
                "shear-mode growth below L_c: rate − 4.5 SE ≤ 0 (no growth)",
                m.mean - K_SIGMA * m.se,
                0.0,
                "linear shear instability, PHYSICS.md §3.4",
                format!(
                    "{note}; rate {:.4} ± {:.4} (an excess would decay at {th:.3})",
                    m.mean, m.se
                ),
            );
            c.theory = th;
            c.se = m.se;
            out.push(c);
        }
    }
    // The Knudsen gas from its scene.
    let mut s = Scene::from_toml(KNUDSEN_SCENE, "knudsen").expect("committed scenes are valid");
    s.stop_time = Some(size.knudsen_time);
    s.seed = TRANSIENT_SEED;
    let o = run_scene(&s, RunOptions::default(), &mut Control::none()).expect("runs");
    let [w1, w2] = [0, 1].map(|k| match s.walls[1].map(|p| [p.low, p.high][k]) {
        Some(crate::effects::Wall::Thermal { temperature }) => temperature,
        _ => f64::NAN,
    });
    let e = o.summary.temperature_by_species["disk"];
    let root = (w1 * w2).sqrt();
    out.push(check(
        G,
        "Knudsen gas from a scene: ⟨E⟩/√(T1 T2)",
        MeanSe {
            mean: e.mean / root,
            se: e.se / root,
        },
        1.0,
        0.0,
        "exact for flux-weighted re-emission (PHYSICS.md §6.1, §10.5)",
        format!(
            "`edmd run scenes/knudsen.toml` (collisions.enabled = false) to t = {}: time average of the kinetic energy per disk, block SE; T1 = {w1}, T2 = {w2}",
            size.knudsen_time
        ),
    ));
    // The energy budget, row by row, in the Knudsen run (walls) and a cooling run.
    let ts = series(HCS_UNSTABLE, TRANSIENT_SEED, 20.0);
    for (what, t) in [
        ("Knudsen gas (thermal walls)", &o.timeseries),
        ("cooling", &ts),
    ] {
        let res = t.column("energy_residual").expect("column");
        let e = t.column("energy").expect("column");
        let scale = e.iter().fold(0.0f64, |a, &x| a.max(x.abs()));
        let worst = res.iter().fold(0.0f64, |a, &x| a.max(x.abs())) / scale;
        out.push(bound(
            G,
            &format!("energy budget row by row, {what}: max |residual|/E"),
            worst,
            1e-9,
            "exact: E(t) − E(0) = bath + walls + field − loss",
            format!("{} rows of timeseries.csv", res.len()),
        ));
    }
    out
}

/// What the validation section says about the transients group (with the commands).
pub const TRANSIENTS_NOTE: &str = "### Homogeneous cooling from a scene

The `transients` checks run `edmd run`'s own path on scene files and read `timeseries.csv`: what they test is \
what a user gets. One run of each, with its figure:

```sh
edmd run scenes/hcs-r0.90-stable.toml --out out/hcs-stable      # 100 disks, l = 0.65 L_c, to C = 60
edmd run scenes/hcs-r0.90-unstable.toml --out out/hcs-unstable  # 900 disks, l = 1.95 L_c, to C = 100
edmd plot out/hcs-stable/timeseries.csv out/hcs-unstable/timeseries.csv --haff 0.9 --out out/plot/hcs.svg
edmd run scenes/knudsen.toml --out out/knudsen                  # collisions off, thermal walls at 1 and 4
```

Samples are in collision units (every 0.5 collisions per particle; a cooling scene samples every collision per \
particle by default), so a run costs the same per collision at every temperature: the stable scene cools from \
T = 1 to 3.5·10⁻³ in 3000 collisions. Haff's slope and a2 come from the time series of 204 (r = 0.95) and 400 \
(r = 0.9) seeds on the cooling group's states and windows, with its finite-N offset of a2 (the first run of \
these checks left that offset out and gave a2 −0.0345 and −0.0239, both about 28 % beyond theory; with it, \
re-run on fresh seeds 17000+, −0.0243 and −0.0189 against −0.0269 and −0.0186). Below L_c the energy of the \
two longest shear waves stays at its noise level relative to the heat; above it it grows at the linear rate \
((1 − r²)/2)(1 − (L_c/l)²) per collision per particle, 0.069 at l = 1.95 L_c (PHYSICS.md §3.4; measured 0.064 \
over C = 25…55, a window fixed from the linear estimate before any run), and levels off near C = 90 as shear \
flow and clusters take over. Not yet here: the radial distribution function, velocity distributions and \
MSD/VACF observers, and their checks.
";

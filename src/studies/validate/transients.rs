//! Transients from a scene (PHYSICS.md §10): the checks run `edmd run`'s own path
//! ([`crate::run::run_scene`]) on scene files and read its time series and summary, so
//! what they test is what a user gets.
//!
//! - Haff's law and the Sonine a2 of the cooling state from `timeseries.csv`, on the
//!   states and windows of the `cooling` group's checks (same tolerance policy).
//! - The shear instability: the longest shear waves' energy relative to the heat grows in
//!   a box above `L_c` at the linear rate and does not grow below it (§3.4, §10.6).
//! - `T_L/T_S` of the paper's mixture from its cooling scene, on the `cooling` group's
//!   state, window and tolerance (Garzó–Dufty, §3.3).
//! - A Knudsen gas (collisions off) between thermal walls: `⟨E⟩ = √(T1 T2)` (§6.1).
//! - The energy budget closes row by row.

use super::*;
use crate::run::{RunOptions, run_scene};

const G: &str = "transients";

/// The stable cooling scene (`scenes/hcs-r0.90-stable.toml`).
pub const HCS_STABLE: &str = include_str!("../../../scenes/hcs-r0.90-stable.toml");
/// The unstable cooling scene (`scenes/hcs-r0.90-unstable.toml`).
pub const HCS_UNSTABLE: &str = include_str!("../../../scenes/hcs-r0.90-unstable.toml");
/// The mixture cooling scene (`scenes/hcs-mixture-r0.90.toml`).
pub const HCS_MIXTURE_SCENE: &str = include_str!("../../../scenes/hcs-mixture-r0.90.toml");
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
    let (rates, curves, _) = shear_runs_a2(text, replicas);
    (rates, curves)
}

/// [`shear_runs`] with `a2` at each row: its mean over the replicas and SE.
fn shear_runs_a2(text: &str, replicas: usize) -> (Vec<f64>, [Vec<f64>; 3], Vec<MeanSe>) {
    let mut rates = vec![];
    let mut sums: Option<[Vec<f64>; 3]> = None;
    let mut a2s: Vec<Vec<f64>> = vec![];
    for k in 0..replicas {
        let ts = series(text, TRANSIENT_SEED + 100 + k as u64, SHEAR_WINDOW.1);
        let c = ts.column("collisions_per_particle").expect("column");
        let t = ts.column("temperature_flow_removed").expect("column");
        let e = ts.column("shear_energy").expect("column");
        a2s.push(ts.column("a2").expect("column"));
        let y: Vec<f64> = e.iter().zip(&t).map(|(e, t)| (e / t).ln()).collect();
        rates.push(window_slope(&c, &y, SHEAR_WINDOW.0, SHEAR_WINDOW.1));
        let ln_t: Vec<f64> = t.iter().map(|x| x.ln()).collect();
        let s = sums.get_or_insert_with(|| [c.clone(), vec![0.0; c.len()], vec![0.0; c.len()]]);
        for (i, (a, b)) in ln_t.iter().zip(&y).enumerate().take(s[0].len()) {
            s[1][i] += a / replicas as f64;
            s[2][i] += b / replicas as f64;
        }
    }
    let rows = a2s.iter().map(Vec::len).min().unwrap_or(0);
    let a2 = (0..rows)
        .map(|i| mean_se(&a2s.iter().map(|a| a[i]).collect::<Vec<_>>()))
        .collect();
    (rates, sums.unwrap_or_default(), a2)
}

/// `T_L/T_S` relative to the flow from `replicas` runs of the mixture cooling scene:
/// per replica the mean over rows with `C ≥ c0`, and per row its mean over the replicas
/// with SE.
fn mixture_ratio(replicas: usize, c0: f64) -> (Vec<f64>, Vec<f64>, Vec<MeanSe>) {
    let mut late = vec![];
    let mut per_row: Vec<Vec<f64>> = vec![];
    let mut cs = vec![];
    for k in 0..replicas {
        let ts = series(HCS_MIXTURE_SCENE, TRANSIENT_SEED + 1000 + k as u64, 40.0);
        let c = ts.column("collisions_per_particle").expect("column");
        let ts_s = ts.column("temperature_flow_removed_small").expect("column");
        let ts_l = ts.column("temperature_flow_removed_large").expect("column");
        let g: Vec<f64> = ts_l.iter().zip(&ts_s).map(|(l, s)| l / s).collect();
        let w: Vec<f64> = c
            .iter()
            .zip(&g)
            .filter(|(c, _)| **c >= c0)
            .map(|(_, &x)| x)
            .collect();
        late.push(w.iter().sum::<f64>() / w.len() as f64);
        per_row.push(g);
        cs = c;
    }
    let rows = per_row.iter().map(Vec::len).min().unwrap_or(0);
    cs.truncate(rows);
    let curve = (0..rows)
        .map(|i| mean_se(&per_row.iter().map(|a| a[i]).collect::<Vec<_>>()))
        .collect();
    (late, cs, curve)
}

/// Reduced-speed densities of the stable cooling scene in its cooling state (after a
/// warm-up of 5 collisions per particle), averaged over `replicas` seeds (SE over seeds).
fn hcs_velocities(replicas: usize) -> Vec<crate::observe::velocities::VelocityRow> {
    let mut tables = vec![];
    for k in 0..replicas {
        let mut s = Scene::from_toml(HCS_STABLE, "hcs").expect("committed scenes are valid");
        s.seed = TRANSIENT_SEED + 2000 + k as u64;
        s.warmup_collisions = 5 * s.n() as u64 / 2;
        s.velocities = Some(crate::io::scene::VelocitySpec {
            bins: 40,
            c_max: 4.0,
            per_slice: false,
        });
        let o = run_scene(&s, RunOptions::default(), &mut Control::none())
            .expect("cooling runs do not fail");
        tables.push(o.velocities);
    }
    let Some(first) = tables.first() else {
        return vec![];
    };
    (0..first.len())
        .map(|i| {
            let m = mean_se(&tables.iter().map(|t| t[i].f).collect::<Vec<_>>());
            let mut r = first[i].clone();
            r.species = "cooling state, r = 0.9".into();
            r.f = m.mean;
            r.f_se = m.se;
            r
        })
        .collect()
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
        let (rates, curves, a2) = shear_runs_a2(text, replicas);
        let off = theory::nve_a2_offset(2.0 * s.n() as f64 - 2.0);
        raw.hcs_a2.push(SeedCurve {
            label: s.name.clone(),
            c: curves[0][..a2.len()].to_vec(),
            mean: a2.iter().map(|m| m.mean).collect(),
            se: a2.iter().map(|m| m.se).collect(),
            theory: theory::a2_van_noije_ernst(s.restitution) + off,
        });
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
    // T_L/T_S of the mixture from its scene: the cooling group's state (74 S + 8 L,
    // l = 40), window (C ≥ 15 to 40), estimator and tolerance (2 % at r = 0.9), fresh seeds.
    let ms = Scene::from_toml(HCS_MIXTURE_SCENE, "hcs").expect("committed scenes are valid");
    let area = ms.box_l[0] * ms.box_l[1];
    let sp: Vec<theory::Sp> = ms
        .species
        .iter()
        .map(|x| theory::Sp {
            a: x.radius,
            m: x.mass,
            n: x.count as f64 / area,
            t: 1.0,
        })
        .collect();
    let gd = theory::gd_temperature_ratio(&[sp[0], sp[1]], ms.restitution);
    let (late, cs, curve) = mixture_ratio(size.replicas, 15.0);
    raw.hcs_ratio = Some(SeedCurve {
        label: ms.name.clone(),
        c: cs,
        mean: curve.iter().map(|m| m.mean).collect(),
        se: curve.iter().map(|m| m.se).collect(),
        theory: gd,
    });
    out.push(check(
        G,
        &format!("T_L/T_S from a scene, r = {}", ms.restitution),
        mean_se(&late),
        gd,
        0.02 * gd,
        "Garzó & Dufty (1999), JM χ, PHYSICS.md §3.3",
        format!(
            "`edmd run scenes/{}.toml`: {} S + {} L, l = {}, {} seeds, mean over rows C = 15…40 of T_L/T_S relative to the flow (flow_modes = 1)",
            ms.name,
            ms.species[0].count,
            ms.species[1].count,
            ms.box_l[0],
            size.replicas
        ),
    ));
    raw.velocities
        .extend(hcs_velocities((size.replicas / 3).max(16)));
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

/// What the validation section says about the transients group and the structure
/// group's observers (with the commands).
pub const TRANSIENTS_NOTE: &str = "### Homogeneous cooling from a scene

The `transients` checks run `edmd run`'s own path on scene files and read `timeseries.csv`: what they test is \
what a user gets. One run of each, with its figure:

```sh
edmd run scenes/hcs-r0.90-stable.toml --out out/hcs-stable      # 100 disks, l = 0.65 L_c, to C = 60
edmd run scenes/hcs-r0.90-unstable.toml --out out/hcs-unstable  # 900 disks, l = 1.95 L_c, to C = 100
edmd plot out/hcs-stable/timeseries.csv out/hcs-unstable/timeseries.csv --haff 0.9 --out out/plot/hcs.svg
edmd run scenes/hcs-mixture-r0.90.toml --out out/hcs-mixture    # 74 S + 8 L, l = 40, to C = 40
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
flow and clusters take over. T_L/T_S of the paper's mixture comes from its own scene, `hcs-mixture-r0.90` (the \
cooling group's state, window C = 15…40, estimator and 2 % tolerance, other seeds: 8000+), so the \
non-equipartition a user measures is the one the cooling group checks.

The radial distribution function, the velocity distributions and the MSD/VACF are checked in the `structure` \
group on three elastic equilibrium runs (1296 equal disks at ν = 0.1 and 0.3, the paper's mixture at \
ν = 0.2032; seed 61), each with `[rdf]`, `[velocities]` and `[msd]` (20 lags per decade from 0.01 to 20 \
Enskog mean free times τ_E, an origin every 2 τ_E). The contact value g(σ⁺) comes three ways: extrapolated \
from `rdf.csv`, from the measured collision rate per pair, and (one equation for all pairs) from the measured \
virial pressure. The MSD is checked three ways, each exact in elastic equilibrium: the ballistic limit at the \
first lag (MSD/(C(0)t²) = 1 + ψ'(0)t/3), the MSD–VACF identity MSD(t) = 2∫(t − s)C(s)ds at τ_E and 10 τ_E \
(both estimators from the same origins, the SE of their difference over blocks of origins; allowance: the \
quadrature's cubic − quadratic interpolation), and the initial slope ψ'(0) of the VACF against \
−Σ_j ω_ij (2μ_ij/m_i) from the measured pair rates (PHYSICS.md §10.4). With wrapped positions (every boundary \
crossing missed) the ballistic limit and the identity fail (`tests/transients.rs`). The windows, lags and \
tolerances were fixed before the first run; the quick run's z of the mixture's small-disk slope was −2.9 and \
the full run's 0.6. D(t)/D_E is reported in the figure, not asserted: in 2D D(t) grows like ln t (the \
long-time tail). The figures below (g(r) with the rate-route contact values, f(c) in equilibrium and in the \
cooling state, the MSD with D(t)/D_E, a2(C) and T_L/T_S(C) from the scenes) are drawn from these runs; for one \
run of a scene, `edmd plot RUN/rdf.csv`, `RUN/velocities.csv` and `RUN/msd.csv` draw the same figures.
";

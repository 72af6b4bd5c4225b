//! The paper's claims (PHYSICS.md §4.1) as checks on the golden profiles, the
//! segregation and clustering table, and the paper's Figs. 1–3.

use crate::observe::ProfileRow;
use crate::studies::golden::{CASES, GoldenFile, bonferroni_t};
use plotters::prelude::*;
use rand::{Rng, SeedableRng};
use serde::Serialize;
use std::path::Path;

/// Rows of one species, in slice order.
pub fn species<'a>(rows: &'a [ProfileRow], name: &str) -> Vec<&'a ProfileRow> {
    rows.iter().filter(|r| r.species == name).collect()
}

/// Relative amplitude of Fourier mode `k` of a periodic profile: `|Σ f(z) e^{−2πikz/n}| / Σ f`.
pub fn mode(f: &[f64], k: usize) -> f64 {
    let n = f.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (z, v) in f.iter().enumerate() {
        let ph = 2.0 * std::f64::consts::PI * k as f64 * (z as f64 + 0.5) / n;
        re += v * ph.cos();
        im -= v * ph.sin();
    }
    (re * re + im * im).sqrt() / f.iter().sum::<f64>()
}

/// Segregation measure: the amplitude `√(A1² + A2²)` of the first two Fourier modes of the
/// composition profile `q(Z) = ρ_L(Z)/ρ_S(Z)`. Zero for a mixed system whatever the
/// overall density variation; mode 2 is the `l/2` period of two equal lines, mode 1 the
/// asymmetry of unequal ones.
pub fn segregation(small: &[f64], large: &[f64]) -> f64 {
    let q: Vec<f64> = small.iter().zip(large).map(|(s, l)| l / s).collect();
    mode(&q, 1).hypot(mode(&q, 2))
}

/// Standard error of a statistic of profiles by parametric resampling: each slice value
/// redrawn from a Gaussian with its SE (slices taken as independent, which they nearly
/// are at these sampling lengths), 400 draws, fixed seed.
pub fn resampled_se(
    rows_s: &[&ProfileRow],
    rows_l: &[&ProfileRow],
    f: impl Fn(&[f64], &[f64]) -> f64,
) -> f64 {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let mut g = || {
        let u1 = 1.0 - (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let u2 = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let vals: Vec<f64> = (0..400)
        .map(|_| {
            let s: Vec<f64> = rows_s
                .iter()
                .map(|r| r.density + r.density_se * g())
                .collect();
            let l: Vec<f64> = rows_l
                .iter()
                .map(|r| r.density + r.density_se * g())
                .collect();
            f(&s, &l)
        })
        .collect();
    crate::observe::stats::mean_se(&vals).se * (vals.len() as f64).sqrt()
}

/// One row of the segregation table.
#[derive(Clone, Debug, Serialize)]
pub struct SegRow {
    /// Case.
    pub case: String,
    /// Restitution.
    pub r: f64,
    /// T2/T1.
    pub t_ratio: f64,
    /// Segregation `S` and its SE.
    pub segregation: f64,
    /// SE of `S`.
    pub segregation_se: f64,
    /// Relative density amplitude of the small disks (modes 1, 2).
    pub small_amplitude: f64,
    /// Relative density amplitude of the large disks.
    pub large_amplitude: f64,
    /// Z of the large-disk density maximum.
    pub large_max_z: f64,
    /// Large-disk density maximum (`density_rel`).
    pub large_max: f64,
    /// Clustering index and SE.
    pub clustering: f64,
    /// SE of the clustering index.
    pub clustering_se: f64,
    /// τ_S next to the hot line (mean of the two slices at Z = 15) and its SE.
    pub tau_s_hot_line: f64,
    /// SE of `tau_s_hot_line`.
    pub tau_s_hot_line_se: f64,
}

fn params(case: &str) -> (f64, f64) {
    match case {
        "fig2-r1.00" => (1.0, 1.0),
        "fig2-r0.95" => (0.95, 1.0),
        "fig2-r0.90" => (0.9, 1.0),
        "fig2-r0.60" => (0.6, 1.0),
        c => (
            0.99,
            c.trim_start_matches("fig3-t").parse().unwrap_or(f64::NAN),
        ),
    }
}

/// The segregation table of the golden cases.
pub fn table(goldens: &[GoldenFile]) -> Vec<SegRow> {
    goldens
        .iter()
        .map(|g| {
            let s = species(&g.profiles, "small");
            let l = species(&g.profiles, "large");
            let ds: Vec<f64> = s.iter().map(|r| r.density).collect();
            let dl: Vec<f64> = l.iter().map(|r| r.density).collect();
            let (kmax, max) = l.iter().enumerate().fold((0, f64::MIN), |a, (k, r)| {
                if r.density_rel > a.1 {
                    (k, r.density_rel)
                } else {
                    a
                }
            });
            let (r, t) = params(&g.case);
            let hot = (s[14].temperature + s[15].temperature) / 2.0;
            let hot_se = (s[14].temperature_se.hypot(s[15].temperature_se)) / 2.0;
            SegRow {
                case: g.case.clone(),
                r,
                t_ratio: t,
                segregation: segregation(&ds, &dl),
                segregation_se: resampled_se(&s, &l, segregation),
                small_amplitude: mode(&ds, 1).hypot(mode(&ds, 2)),
                large_amplitude: mode(&dl, 1).hypot(mode(&dl, 2)),
                large_max_z: l[kmax].z_paper,
                large_max: max,
                clustering: g.clustering.mean,
                clustering_se: g.clustering.se,
                tau_s_hot_line: hot,
                tau_s_hot_line_se: hot_se,
            }
        })
        .collect()
}

/// One of the paper's claims, checked.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// The claim in words.
    pub claim: String,
    /// Whether the golden data bear it out.
    pub holds: bool,
    /// The numbers behind the verdict.
    pub detail: String,
}

fn seg<'a>(t: &'a [SegRow], case: &str) -> &'a SegRow {
    t.iter()
        .find(|r| r.case == case)
        .expect("all nine cases present")
}

/// `a < b` by more than `k` combined standard errors.
fn less(a: f64, sa: f64, b: f64, sb: f64, k: f64) -> bool {
    b - a > k * sa.hypot(sb)
}

/// Checks the paper's claims on the golden data (all nine cases must be present).
pub fn claims(goldens: &[GoldenFile]) -> Vec<Claim> {
    let t = table(goldens);
    let mut out = vec![];
    // 1. Peaks of ρ_L at the midpoints between the lines (Z = 35, 75) for T2 = T1, r < 1.
    let cases = ["fig3-t1", "fig2-r0.95", "fig2-r0.90", "fig2-r0.60"];
    let z: Vec<f64> = cases.iter().map(|c| seg(&t, c).large_max_z).collect();
    out.push(Claim {
        claim: "T2/T1 = 1, r < 1: the large-disk density peaks at a midpoint between the lines (Z = 35 or 75, ±3)".into(),
        holds: z.iter().all(|z| (z - 35.0).abs() <= 3.0 || (z - 75.0).abs() <= 3.0),
        detail: format!("maxima at Z = {z:?} for r = 0.99, 0.95, 0.90, 0.60"),
    });
    // 2. Mirror symmetry about each line (not asked of the clustered r = 0.60).
    let mut worst = 0.0f64;
    let mut m = 0;
    for g in goldens.iter().filter(|g| {
        ["fig2-r1.00", "fig3-t1", "fig2-r0.95", "fig2-r0.90"].contains(&g.case.as_str())
    }) {
        for sp in ["small", "large"] {
            let rows = species(&g.profiles, sp);
            for line in [15usize, 55] {
                for d in 0..20 {
                    let (a, b) = (rows[line + d], rows[(line + 80 - 1 - d) % 80]);
                    let z = (a.density - b.density) / a.density_se.hypot(b.density_se);
                    worst = worst.max(z.abs());
                    m += 1;
                }
            }
        }
    }
    let thr = bonferroni_t(1e-3, m, 15.0);
    out.push(Claim {
        claim: "T2/T1 = 1: the density profiles are mirror-symmetric about each line (r = 1.0, 0.99, 0.95, 0.90)".into(),
        holds: worst <= thr,
        detail: format!("largest |z| of ρ(Z_line + d) − ρ(Z_line − d) over {m} pairs: {worst:.2} (family-wise 1e-3 threshold {thr:.2})"),
    });
    // 3. Small disks vary less than large.
    let ok = cases
        .iter()
        .all(|c| seg(&t, c).small_amplitude < seg(&t, c).large_amplitude);
    out.push(Claim {
        claim: "The small disks form a background fluid: their density varies less than the large disks'".into(),
        holds: ok,
        detail: cases.iter().map(|c| format!("{c}: {:.3} < {:.3}", seg(&t, c).small_amplitude, seg(&t, c).large_amplitude)).collect::<Vec<_>>().join("; "),
    });
    // 4. Segregation grows as r falls from 1.0 to 0.90.
    let order = ["fig2-r1.00", "fig3-t1", "fig2-r0.95", "fig2-r0.90"];
    let grows = order.windows(2).all(|w| {
        let (a, b) = (seg(&t, w[0]), seg(&t, w[1]));
        less(
            a.segregation,
            a.segregation_se,
            b.segregation,
            b.segregation_se,
            3.0,
        )
    });
    out.push(Claim {
        claim:
            "Segregation S grows as r falls: 1.0 < 0.99 < 0.95 < 0.90 (each step by more than 3 SE)"
                .into(),
        holds: grows,
        detail: order
            .iter()
            .map(|c| {
                format!(
                    "{c}: {:.3} ± {:.3}",
                    seg(&t, c).segregation,
                    seg(&t, c).segregation_se
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
    });
    let r1 = seg(&t, "fig2-r1.00");
    let r9 = seg(&t, "fig2-r0.90");
    out.push(Claim {
        claim: "r = 1.0 is nearly unsegregated: S is below a tenth of its value at r = 0.90".into(),
        holds: r1.segregation < 0.1 * r9.segregation,
        detail: format!("S(1.0) = {:.3} ± {:.3}, S(0.90) = {:.3}; the residue is a thin layer at the lines, where post-collision resets act", r1.segregation, r1.segregation_se, r9.segregation),
    });
    let r6 = seg(&t, "fig2-r0.60");
    out.push(Claim {
        claim: "r = 0.60: slice-averaged segregation is weaker than at 0.90, and the system clusters".into(),
        holds: less(r6.segregation, r6.segregation_se, r9.segregation, r9.segregation_se, 3.0) && r6.clustering > 2.0 * r9.clustering,
        detail: format!("S = {:.3} ± {:.3} against {:.3} ± {:.3}; clustering index {:.3} against {:.3} (r = 1.0: {:.3})", r6.segregation, r6.segregation_se, r9.segregation, r9.segregation_se, r6.clustering, r9.clustering, r1.clustering),
    });
    // 5. Fig. 3: the maximum moves towards the cold line and grows.
    let f3 = ["fig3-t1", "fig3-t2", "fig3-t3", "fig3-t5", "fig3-t9"];
    let dist: Vec<f64> = f3
        .iter()
        .map(|c| (seg(&t, c).large_max_z - 55.0).abs())
        .collect();
    let peak: Vec<f64> = f3.iter().map(|c| seg(&t, c).large_max).collect();
    out.push(Claim {
        claim: "r = 0.99: as T2/T1 grows (1, 2, 3, 5, 9), the large-disk maximum moves towards the cold line (Z = 55) and grows".into(),
        holds: dist.windows(2).all(|w| w[1] <= w[0]) && peak.windows(2).all(|w| w[1] > w[0]),
        detail: format!("distance of the maximum from Z = 55: {dist:?}; maximum ρ_L/⟨ρ_L⟩: {:?}", peak.iter().map(|p| (p * 100.0).round() / 100.0).collect::<Vec<_>>()),
    });
    let sg: Vec<&SegRow> = f3.iter().map(|c| seg(&t, c)).collect();
    out.push(Claim {
        claim: "r = 0.99: segregation grows with the temperature ratio".into(),
        holds: sg.windows(2).all(|w| {
            less(
                w[0].segregation,
                w[0].segregation_se,
                w[1].segregation,
                w[1].segregation_se,
                3.0,
            )
        }),
        detail: sg
            .iter()
            .map(|r| {
                format!(
                    "{}: {:.3} ± {:.3}",
                    r.t_ratio, r.segregation, r.segregation_se
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
    });
    // 6. The temperature at a line is not the bath temperature.
    let all_off = t
        .iter()
        .all(|r| (r.tau_s_hot_line - r.t_ratio).abs() > 10.0 * r.tau_s_hot_line_se);
    out.push(Claim {
        claim:
            "The temperature at a line is not the bath temperature (τ_S at the hot line against T2)"
                .into(),
        holds: all_off,
        detail: t
            .iter()
            .map(|r| format!("{}: {:.3} vs {}", r.case, r.tau_s_hot_line, r.t_ratio))
            .collect::<Vec<_>>()
            .join("; "),
    });
    out
}

/// Loads all nine golden files from `dir`.
///
/// # Errors
/// The first file that cannot be read.
pub fn load_all(dir: &Path) -> Result<Vec<GoldenFile>, String> {
    CASES.iter().map(|c| GoldenFile::load(dir, c)).collect()
}

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// Figs. 2 and 3 of the paper from golden files: density (relative to the mean) and
/// temperature profiles of both species.
///
/// # Errors
/// Any plotting error.
pub fn profile_figure(
    goldens: &[&GoldenFile],
    labels: &[String],
    title: &str,
    path: &Path,
) -> Res<()> {
    let series: Vec<(String, Vec<ProfileRow>)> = goldens
        .iter()
        .zip(labels)
        .map(|(g, l)| (l.clone(), g.profiles.clone()))
        .collect();
    profiles_figure(&series, title, &[15.0, 55.0], path)
}

/// A figure like the paper's Figs. 2–3 from any profile tables: one column per species,
/// density `ρ/⟨ρ⟩` on top, temperature `m⟨v²⟩/2` below, one curve per series, the
/// periodic end point repeated, vertical marks at `lines` (bath lines, in `Z` units).
/// SVG only: text is left to the viewer, so no system font is needed.
///
/// # Errors
/// Any plotting error, or tables without rows.
pub fn profiles_figure(
    series: &[(String, Vec<ProfileRow>)],
    title: &str,
    lines: &[f64],
    path: &Path,
) -> Res<()> {
    let mut names: Vec<String> = Vec::new();
    for (_, rows) in series {
        for r in rows {
            if !names.contains(&r.species) {
                names.push(r.species.clone());
            }
        }
    }
    if names.is_empty() {
        return Err("no profile rows to plot".into());
    }
    let first = series
        .iter()
        .flat_map(|s| s.1.first())
        .next()
        .ok_or("no profile rows to plot")?;
    let zmax = series
        .iter()
        .flat_map(|s| s.1.iter().map(|r| r.z_paper))
        .fold(0.0, f64::max)
        + first.z_paper;
    let ncol = names.len();
    let root = SVGBackend::new(path, (500 * ncol as u32, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 20))?;
    let panels = root.split_evenly((2, ncol));
    let colors = [RED, BLUE, GREEN, MAGENTA, BLACK, CYAN];
    for (pi, p) in panels.iter().enumerate() {
        let (qty, sp) = (pi / ncol, &names[pi % ncol]);
        let curves: Vec<Vec<(f64, f64)>> = series
            .iter()
            .map(|(_, rows)| {
                let mut v: Vec<(f64, f64)> = species(rows, sp)
                    .iter()
                    .map(|r| {
                        (
                            r.z_paper,
                            if qty == 0 {
                                r.density_rel
                            } else {
                                r.temperature
                            },
                        )
                    })
                    .filter(|x| x.1.is_finite())
                    .collect();
                // Z = 0 and Z = zmax are the same point (periodic).
                if let Some(f) = v.first().copied() {
                    v.push((f.0 + zmax, f.1));
                }
                v
            })
            .collect();
        let ymax = curves.iter().flatten().map(|x| x.1).fold(0.0, f64::max) * 1.05;
        let ymax = if ymax > 0.0 { ymax } else { 1.0 };
        let ylab = if qty == 0 {
            "ρ / ⟨ρ⟩"
        } else {
            "τ = m⟨v²⟩/2"
        };
        let mut c = ChartBuilder::on(p)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .caption(format!("{sp} disks"), ("sans-serif", 15))
            .build_cartesian_2d(0.0..zmax, 0.0..ymax)?;
        c.configure_mesh()
            .x_desc("Z = z/(2a)")
            .y_desc(ylab)
            .draw()?;
        for (k, s) in curves.iter().enumerate() {
            let col = colors[k % colors.len()];
            c.draw_series(LineSeries::new(s.iter().copied(), col.stroke_width(2)))?
                .label(series[k].0.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
        }
        for &zl in lines {
            c.draw_series(LineSeries::new(vec![(zl, 0.0), (zl, ymax)], BLACK.mix(0.3)))?;
        }
        c.configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// The segregation measure of [`segregation`] for profiles with species
/// named `small` and `large`; `None` otherwise.
pub fn segregation_of(rows: &[crate::observe::ProfileRow]) -> Option<f64> {
    let s: Vec<f64> = species(rows, "small").iter().map(|r| r.density).collect();
    let l: Vec<f64> = species(rows, "large").iter().map(|r| r.density).collect();
    (!s.is_empty() && s.len() == l.len()).then(|| segregation(&s, &l))
}

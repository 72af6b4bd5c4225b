//! Figures for REPORT.md, as SVG drawn with plotters (text as SVG text: no system fonts).

pub mod observers;

use crate::studies::validate::Raw;
use plotters::prelude::*;
use std::path::Path;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// Writes the validation figures into `dir`; returns `(file name, caption)` pairs.
///
/// # Errors
/// Drawing or I/O errors.
pub fn validation_plots(raw: &Raw, dir: &Path) -> Res<Vec<(String, String)>> {
    let mut out = vec![];
    if !raw.reduced_energy.is_empty() {
        let f = "energy-distribution.svg";
        energy_histogram(&raw.reduced_energy, &dir.join(f))?;
        out.push((f.into(), "Elastic gas, ν = 0.2: distribution of the reduced energy m v²/(2T) (points) against Exp(1) (line), log scale".into()));
    }
    if !raw.eos.is_empty() {
        let f = "equation-of-state.svg";
        eos(&raw.eos, &dir.join(f))?;
        out.push((f.into(), "Pressure from the collisional virial (points, ±2 SE) against Henderson's equation of state (line)".into()));
    }
    if !raw.haff.is_empty() {
        let f = "haff.svg";
        haff(&raw.haff, &dir.join(f))?;
        out.push((f.into(), "Free cooling: ⟨ln T⟩ against collisions per particle C (points) and Haff's law with the van Noije–Ernst a2 (lines)".into()));
    }
    if !raw.hcs_scenes.is_empty() {
        let f = "hcs-scenes.svg";
        let curves: Vec<SeriesCurve> = raw
            .hcs_scenes
            .iter()
            .map(|(label, [c, t, e])| SeriesCurve {
                label: label.clone(),
                c: c.clone(),
                ln_t: t.clone(),
                ln_shear: Some(e.clone()),
            })
            .collect();
        timeseries_figure(
            &curves,
            Some(0.9),
            "free cooling from a scene, r = 0.9",
            &dir.join(f),
        )?;
        out.push((f.into(), "Free cooling from the scenes hcs-r0.90-stable and hcs-r0.90-unstable (timeseries.csv, mean over seeds): ln T relative to the flow against collisions per particle with Haff's law (left), and the energy of the two longest shear waves relative to T (right), flat below L_c and growing above it".into()));
    }
    if !raw.hcs_a2.is_empty() || raw.hcs_ratio.is_some() {
        let f = "hcs-a2-ratio.svg";
        cooling_observables(&raw.hcs_a2, raw.hcs_ratio.as_ref(), &dir.join(f))?;
        out.push((f.into(), "Cooling states from scenes (timeseries.csv, mean over seeds, ±2 SE): a2 against C for hcs-r0.90-stable and -unstable with van Noije–Ernst plus each box's finite-N offset (left, dashed levels); T_L/T_S relative to the flow for hcs-mixture-r0.90 with Garzó–Dufty (right)".into()));
    }
    if !raw.structure_rdf.is_empty() {
        let f = "rdf-mixture.svg";
        observers::rdf_figure(
            &raw.structure_rdf,
            &raw.structure_rate_contacts,
            "paper mixture in equilibrium, ν = 0.2: g(r)",
            &dir.join(f),
        )?;
        out.push((f.into(), "Radial distribution functions of the paper's mixture in elastic equilibrium (structure group, rdf.csv: lines, ±2 SE bars) against the distance beyond each pair's contact, and the contact values from the measured collision rates (squares at r = σ)".into()));
    }
    if !raw.velocities.is_empty() {
        let f = "velocities.svg";
        observers::velocity_figure(
            &raw.velocities,
            None,
            "reduced-speed distributions",
            &dir.join(f),
        )?;
        out.push((f.into(), "f(c), c = |v|/√(2T/m), on a log scale against the 2D Maxwellian (line): the paper's mixture in equilibrium (structure group) and the stable cooling scene in its cooling state (after C = 5, mean over seeds); velocities.csv".into()));
    }
    if !raw.msd.is_empty() {
        let f = "msd.svg";
        observers::msd_figure(
            &raw.msd,
            "mean squared displacement in equilibrium",
            &dir.join(f),
        )?;
        out.push((f.into(), "MSD against lag (log–log) with the ballistic line C(0)t² and the Enskog line 4D_E t (left), and D(t)/D_E (right), for equal disks at ν = 0.3 and the paper's mixture (structure group, msd.csv)".into()));
    }
    if !raw.gamma.is_empty() {
        let f = "temperature-ratio.svg";
        gamma(&raw.gamma, &dir.join(f))?;
        out.push((f.into(), "T_L/T_S of the paper's mixture in the homogeneous cooling state (74 S + 8 L, l = 40, C = 15…40), relative to the flow: measured (points, ±2 SE) and Garzó–Dufty (line)".into()));
    }
    if !raw.gamma_curve.is_empty() {
        let f = "temperature-ratio-vs-c.svg";
        gamma_curve(&raw.gamma_curve, &dir.join(f))?;
        out.push((f.into(), "T_L/T_S against collisions per particle C, same runs: lab frame with the zero-momentum correction (open) and relative to the box's longest flow modes (filled), ±2 SE; Garzó–Dufty (lines)".into()));
    }
    Ok(out)
}

fn energy_histogram(x: &[f64], path: &Path) -> Res<()> {
    let bins = 40;
    let xmax = 8.0;
    let w = xmax / bins as f64;
    let mut h = vec![0usize; bins];
    for &v in x {
        let k = (v / w) as usize;
        if k < bins {
            h[k] += 1;
        }
    }
    let n = x.len() as f64;
    let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption("reduced energy x = m v²/(2T)", ("sans-serif", 18))
        .build_cartesian_2d(0.0..xmax, (1e-4f64..1.2f64).log_scale())?;
    c.configure_mesh().x_desc("x").y_desc("density").draw()?;
    c.draw_series(LineSeries::new(
        (0..=80).map(|k| {
            let xx = k as f64 * xmax / 80.0;
            (xx, (-xx).exp())
        }),
        &RED,
    ))?
    .label("Exp(1)")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    c.draw_series(h.iter().enumerate().filter(|(_, c)| **c > 0).map(|(k, c)| {
        Circle::new(
            ((k as f64 + 0.5) * w, *c as f64 / (n * w)),
            3,
            BLUE.filled(),
        )
    }))?
    .label("measured")
    .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.filled()));
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

fn eos(p: &[(f64, f64, f64)], path: &Path) -> Res<()> {
    let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption("equation of state of hard disks", ("sans-serif", 18))
        .build_cartesian_2d(0.0..0.5, 1.0..4.0)?;
    c.configure_mesh()
        .x_desc("area fraction ν")
        .y_desc("Z = P/(nT)")
        .draw()?;
    c.draw_series(LineSeries::new(
        (0..=50).map(|k| {
            let nu = k as f64 * 0.01;
            (nu, crate::theory::henderson_z(nu))
        }),
        &RED,
    ))?
    .label("Henderson")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    c.draw_series(
        p.iter()
            .map(|(nu, z, _)| Circle::new((*nu, *z), 4, BLUE.filled())),
    )?
    .label("ED virial")
    .legend(|(x, y)| Circle::new((x + 10, y), 4, BLUE.filled()));
    c.draw_series(p.iter().map(|(nu, z, se)| {
        PathElement::new(vec![(*nu, z - 2.0 * se), (*nu, z + 2.0 * se)], BLUE)
    }))?;
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

fn haff(p: &[(f64, f64, f64, f64)], path: &Path) -> Res<()> {
    let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let cmax = p.iter().map(|x| x.1).fold(0.0, f64::max);
    let ymin = p.iter().map(|x| x.2).fold(0.0, f64::min) - 0.2;
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption("Haff's law, collision-count form", ("sans-serif", 18))
        .build_cartesian_2d(0.0..cmax, ymin..0.2)?;
    c.configure_mesh()
        .x_desc("collisions per particle C")
        .y_desc("⟨ln T⟩")
        .draw()?;
    let colors = [RED, BLUE, GREEN];
    let mut rs: Vec<f64> = p.iter().map(|x| x.0).collect();
    rs.dedup();
    for (k, r) in rs.iter().enumerate() {
        let col = colors[k % 3];
        let pts: Vec<_> = p.iter().filter(|x| x.0 == *r).collect();
        // Theory line through the measured point at the start of the fit window.
        let s = crate::theory::haff_slope(*r, crate::theory::a2_van_noije_ernst(*r));
        let (c0, y0) = (pts[1].1, pts[1].2);
        c.draw_series(LineSeries::new(
            pts.iter().map(|x| (x.1, y0 + s * (x.1 - c0))),
            col,
        ))?
        .label(format!("r = {r}"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
        c.draw_series(pts.iter().map(|x| Circle::new((x.1, x.2), 3, col.filled())))?;
    }
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

/// a2 against C of cooling scenes with their theory levels (left), and `T_L/T_S`
/// against C with Garzó–Dufty (right).
fn cooling_observables(
    a2: &[crate::studies::validate::SeedCurve],
    ratio: Option<&crate::studies::validate::SeedCurve>,
    path: &Path,
) -> Res<()> {
    let root = SVGBackend::new(path, (1100, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((1, 2));
    let colors = [BLUE, RED, GREEN, MAGENTA];
    let cmax = a2
        .iter()
        .flat_map(|x| x.c.iter().copied())
        .fold(1.0, f64::max);
    let (lo, hi) = a2
        .iter()
        .flat_map(|x| {
            x.mean
                .iter()
                .zip(&x.se)
                .skip(4)
                .flat_map(|(m, s)| [m - 2.0 * s, m + 2.0 * s])
        })
        .filter(|v| v.is_finite())
        .fold((-0.05f64, 0.02f64), |(a, b), v| (a.min(v), b.max(v)));
    let mut c = ChartBuilder::on(&panels[0])
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption(
            "Sonine a2 in the cooling state, r = 0.9",
            ("sans-serif", 16),
        )
        .build_cartesian_2d(0.0..cmax, lo..hi)?;
    c.configure_mesh()
        .x_desc("collisions per particle C")
        .y_desc("a2")
        .draw()?;
    for (k, curve) in a2.iter().enumerate() {
        let (label, cs, m, se, th) = (
            &curve.label,
            &curve.c,
            &curve.mean,
            &curve.se,
            &curve.theory,
        );
        let col = colors[k % colors.len()];
        c.draw_series(LineSeries::new(
            cs.iter().zip(m).map(|(&a, &b)| (a, b)),
            col,
        ))?
        .label(label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
        c.draw_series(cs.iter().zip(m).zip(se).step_by(8).map(|((&a, &b), &s)| {
            PathElement::new(vec![(a, b - 2.0 * s), (a, b + 2.0 * s)], col)
        }))?;
        c.draw_series((0..40).filter(|i| i % 2 == 0).map(|i| {
            let x0 = cmax * i as f64 / 40.0;
            PathElement::new(vec![(x0, *th), (x0 + cmax / 40.0, *th)], col)
        }))?;
    }
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    if let Some(curve) = ratio {
        let (cs, m, se, gd) = (&curve.c, &curve.mean, &curve.se, &curve.theory);
        let (lo, hi) = m
            .iter()
            .zip(se)
            .skip(2)
            .flat_map(|(m, s)| [m - 2.0 * s, m + 2.0 * s])
            .filter(|v| v.is_finite())
            .fold((*gd - 0.05, *gd + 0.05), |(a, b), v| (a.min(v), b.max(v)));
        let xmax = cs.iter().copied().fold(1.0, f64::max);
        let mut d = ChartBuilder::on(&panels[1])
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .caption("T_L/T_S, paper mixture, r = 0.9", ("sans-serif", 16))
            .build_cartesian_2d(0.0..xmax, lo..hi)?;
        d.configure_mesh()
            .x_desc("collisions per particle C")
            .y_desc("T_L/T_S relative to the flow")
            .draw()?;
        d.draw_series(LineSeries::new([(0.0, *gd), (xmax, *gd)], RED))?
            .label("Garzó–Dufty")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        d.draw_series(
            cs.iter()
                .zip(m)
                .skip(1)
                .map(|(&a, &b)| Circle::new((a, b), 2, BLUE.filled())),
        )?
        .label("hcs-mixture-r0.90")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.filled()));
        d.draw_series(
            cs.iter()
                .zip(m)
                .zip(se)
                .skip(1)
                .step_by(4)
                .map(|((&a, &b), &s)| {
                    PathElement::new(vec![(a, b - 2.0 * s), (a, b + 2.0 * s)], BLUE)
                }),
        )?;
        d.configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

fn gamma(p: &[(f64, f64, f64, f64)], path: &Path) -> Res<()> {
    let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption("non-equipartition in the HCS", ("sans-serif", 18))
        .build_cartesian_2d(0.85..1.0, 0.9..1.35)?;
    c.configure_mesh()
        .x_desc("restitution r")
        .y_desc("T_L/T_S")
        .draw()?;
    let sp = crate::studies::validate::hcs_mixture();
    c.draw_series(LineSeries::new(
        (0..=30).map(|k| {
            let r = 0.85 + k as f64 * 0.005;
            (r, crate::theory::gd_temperature_ratio(&sp, r))
        }),
        &RED,
    ))?
    .label("Garzó–Dufty")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    c.draw_series(p.iter().map(|x| Circle::new((x.0, x.1), 4, BLUE.filled())))?
        .label("ED")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLUE.filled()));
    c.draw_series(
        p.iter()
            .map(|x| PathElement::new(vec![(x.0, x.1 - 2.0 * x.2), (x.0, x.1 + 2.0 * x.2)], BLUE)),
    )?;
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

/// Collisions per second against N for the equal-disk systems (log–log).
///
/// # Errors
/// Drawing or I/O errors.
pub fn scaling_plot(rows: &[crate::studies::bench::BenchResult], path: &Path) -> Res<()> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.name.starts_with("equal disks, elastic, ν = 0.2"))
        .map(|r| (r.n as f64, r.collisions_per_cpu_second))
        .collect();
    let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .caption("throughput against system size", ("sans-serif", 18))
        .build_cartesian_2d((500f64..2e6f64).log_scale(), (1e5f64..3e6f64).log_scale())?;
    c.configure_mesh()
        .x_desc("N")
        .y_desc("collisions per CPU second")
        .draw()?;
    c.draw_series(LineSeries::new(pts.iter().copied(), &BLUE))?;
    c.draw_series(pts.iter().map(|p| Circle::new(*p, 4, BLUE.filled())))?;
    root.present()?;
    Ok(())
}

/// Relative SE (line) and relative error against the reference (points) of each
/// observable of the accuracy studies against CPU seconds (`by_cpu`) or collisions,
/// log–log, with the `1/√t` line through the longest run's SE.
///
/// # Errors
/// Drawing or I/O errors.
pub fn accuracy_plot(
    studies: &[crate::studies::accuracy::Study],
    by_cpu: bool,
    path: &Path,
) -> Res<()> {
    let panels: Vec<(String, &crate::studies::accuracy::Series)> = studies
        .iter()
        .flat_map(|s| {
            s.series
                .iter()
                .map(move |x| (format!("{}: {}", s.scene, x.name), x))
        })
        .collect();
    let cols = 2usize;
    let rows = panels.len().div_ceil(cols);
    let root = SVGBackend::new(path, (1000, 330 * rows as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((rows, cols));
    for ((title, s), area) in panels.iter().zip(areas.iter()) {
        let xy = |p: &crate::studies::accuracy::Point| {
            if by_cpu {
                p.cpu_seconds
            } else {
                p.collisions as f64
            }
        };
        let xs: Vec<f64> = s.points.iter().map(xy).collect();
        let mut ys: Vec<f64> = s.points.iter().map(|p| p.rel_se).collect();
        ys.extend(s.points.iter().filter_map(|p| p.rel_error));
        ys.push(s.reference_rel_uncertainty);
        let ys: Vec<f64> = ys
            .into_iter()
            .filter(|y| *y > 0.0 && y.is_finite())
            .collect();
        if xs.is_empty() || ys.is_empty() {
            continue;
        }
        let (x0, x1) = (xs[0] / 1.5, xs[xs.len() - 1] * 1.5);
        let y0 = ys.iter().copied().fold(f64::INFINITY, f64::min) / 2.0;
        let y1 = ys.iter().copied().fold(0.0, f64::max) * 2.0;
        let mut c = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .caption(title.clone(), ("sans-serif", 13))
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
        c.configure_mesh()
            .x_desc(if by_cpu { "CPU seconds" } else { "collisions" })
            .y_desc("relative SE / error")
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .light_line_style(WHITE)
            .draw()?;
        let se: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|p| (xy(p), p.rel_se))
            .filter(|p| p.1 > 0.0)
            .collect();
        c.draw_series(LineSeries::new(se.iter().copied(), BLUE.stroke_width(2)))?
            .label("standard error")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        if let Some(&(xl, yl)) = se.last() {
            let line: Vec<(f64, f64)> = [x0, x1]
                .iter()
                .map(|&x| (x, yl * (xl / x).sqrt()))
                .collect();
            c.draw_series(LineSeries::new(line, BLACK.mix(0.4)))?
                .label("∝ 1/√t")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.4)));
        }
        let err: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter_map(|p| p.rel_error.map(|e| (xy(p), e)))
            .filter(|p| p.1 > 0.0)
            .collect();
        if !err.is_empty() {
            c.draw_series(err.iter().map(|p| Circle::new(*p, 4, RED.filled())))?
                .label("|error| against the reference")
                .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
        }
        if s.reference_rel_uncertainty > 0.0 {
            let u = s.reference_rel_uncertainty;
            c.draw_series(LineSeries::new(vec![(x0, u), (x1, u)], RED.mix(0.4)))?
                .label("reference's own uncertainty")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.mix(0.4)));
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .label_font(("sans-serif", 11))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// A blocking plot: the SE estimate against the block size (samples), log–log in the
/// block size; the plateau is the true SE, its rise from the first point measures the
/// correlation time.
///
/// # Errors
/// Drawing or I/O errors.
pub fn blocking_plot(b: &crate::studies::accuracy::Blocking, path: &Path) -> Res<()> {
    let pts: Vec<(f64, f64)> = b
        .levels
        .iter()
        .map(|l| (l.block_size as f64 * b.interval, l.se))
        .collect();
    let ymax = pts.iter().map(|p| p.1).fold(0.0, f64::max) * 1.2;
    let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .caption(
            format!("blocking: {} (τ = {:.2})", b.observable, b.correlation_time),
            ("sans-serif", 15),
        )
        .build_cartesian_2d(
            (pts[0].0 / 1.5..pts[pts.len() - 1].0 * 1.5).log_scale(),
            0.0..ymax,
        )?;
    c.configure_mesh()
        .x_desc("block length (simulated time)")
        .y_desc("SE estimate of the mean")
        .x_label_formatter(&|x| format!("{x:.3}"))
        .light_line_style(WHITE)
        .draw()?;
    c.draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(2)))?;
    c.draw_series(pts.iter().map(|p| Circle::new(*p, 4, BLUE.filled())))?;
    root.present()?;
    Ok(())
}

fn gamma_curve(p: &[(f64, f64, f64, f64, f64, f64)], path: &Path) -> Res<()> {
    let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let cmax = p.iter().map(|x| x.1).fold(0.0, f64::max) + 2.0;
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption(
            "T_L/T_S in the HCS: the flow counted as heat",
            ("sans-serif", 18),
        )
        .build_cartesian_2d(0.0..cmax, 0.95..1.45)?;
    c.configure_mesh()
        .x_desc("collisions per particle C")
        .y_desc("T_L/T_S")
        .draw()?;
    let sp = crate::studies::validate::hcs_mixture();
    let mut rs: Vec<f64> = p.iter().map(|x| x.0).collect();
    rs.dedup();
    for (k, &r) in rs.iter().enumerate() {
        let col = if k == 0 { BLUE } else { RED };
        let gd = crate::theory::gd_temperature_ratio(&sp, r);
        c.draw_series(LineSeries::new([(0.0, gd), (cmax, gd)], col))?
            .label(format!("r = {r}: Garzó–Dufty"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
        let pts: Vec<_> = p.iter().filter(|x| x.0 == r && x.1 > 0.0).collect();
        c.draw_series(pts.iter().map(|x| Circle::new((x.1, x.2), 4, col.filled())))?
            .label(format!("r = {r}: relative to the flow"))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
        c.draw_series(pts.iter().map(|x| Circle::new((x.1 + 0.4, x.4), 4, col)))?
            .label(format!("r = {r}: lab frame"))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, col));
        c.draw_series(pts.iter().flat_map(|x| {
            [
                PathElement::new(vec![(x.1, x.2 - 2.0 * x.3), (x.1, x.2 + 2.0 * x.3)], col),
                PathElement::new(
                    vec![(x.1 + 0.4, x.4 - 2.0 * x.5), (x.1 + 0.4, x.4 + 2.0 * x.5)],
                    col,
                ),
            ]
        }))?;
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

/// One run's time series as [`timeseries_figure`] draws it.
#[derive(Clone, Debug)]
pub struct SeriesCurve {
    /// Legend label.
    pub label: String,
    /// Collisions per particle of each row.
    pub c: Vec<f64>,
    /// `ln T`: relative to the flow where the series has it, else lab frame.
    pub ln_t: Vec<f64>,
    /// `ln(E_shear/T)` where the series has the shear-wave energy.
    pub ln_shear: Option<Vec<f64>>,
}

/// Time series against collisions per particle: `ln T` with Haff's line for restitution
/// `haff` (through each curve's first row), and, where present, `ln(E_shear/T)`.
///
/// # Errors
/// Drawing or I/O errors.
pub fn timeseries_figure(
    curves: &[SeriesCurve],
    haff: Option<f64>,
    title: &str,
    path: &Path,
) -> Res<()> {
    let shear = curves.iter().any(|c| c.ln_shear.is_some());
    let root = SVGBackend::new(path, (if shear { 1100 } else { 640 }, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 18))?;
    let panels = if shear {
        root.split_evenly((1, 2))
    } else {
        vec![root.clone()]
    };
    let finite = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|x| x.is_finite())
            .collect::<Vec<_>>()
    };
    let cmax = curves
        .iter()
        .flat_map(|c| c.c.iter().copied())
        .fold(0.0, f64::max)
        .max(1e-9);
    let all_t: Vec<f64> = curves.iter().flat_map(|c| finite(&c.ln_t)).collect();
    let (ylo, yhi) = (
        all_t.iter().copied().fold(f64::INFINITY, f64::min) - 0.2,
        all_t.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 0.2,
    );
    let colors = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];
    let mut c = ChartBuilder::on(&panels[0])
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..cmax, ylo..yhi)?;
    c.configure_mesh()
        .x_desc("collisions per particle C")
        .y_desc("ln T")
        .draw()?;
    for (k, cu) in curves.iter().enumerate() {
        let col = colors[k % colors.len()];
        let pts: Vec<(f64, f64)> =
            cu.c.iter()
                .zip(&cu.ln_t)
                .filter(|p| p.1.is_finite())
                .map(|(&a, &b)| (a, b))
                .collect();
        c.draw_series(pts.iter().map(|&p| Circle::new(p, 2, col.filled())))?
            .label(cu.label.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, col.filled()));
        if let (Some(r), Some(&(c0, y0))) = (haff, pts.first()) {
            let s = crate::theory::haff_slope(r, crate::theory::a2_van_noije_ernst(r));
            c.draw_series(LineSeries::new(
                [(c0, y0), (cmax, y0 + s * (cmax - c0))],
                col,
            ))?;
        }
    }
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    if shear {
        let all_s: Vec<f64> = curves
            .iter()
            .filter_map(|c| c.ln_shear.as_deref())
            .flat_map(finite)
            .collect();
        let (slo, shi) = (
            all_s.iter().copied().fold(f64::INFINITY, f64::min) - 0.5,
            all_s.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 0.5,
        );
        let mut c = ChartBuilder::on(&panels[1])
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..cmax, slo..shi)?;
        c.configure_mesh()
            .x_desc("collisions per particle C")
            .y_desc("ln(E_shear / T)")
            .draw()?;
        for (k, cu) in curves.iter().enumerate() {
            let col = colors[k % colors.len()];
            if let Some(s) = &cu.ln_shear {
                c.draw_series(LineSeries::new(
                    cu.c.iter()
                        .zip(s)
                        .filter(|p| p.1.is_finite())
                        .map(|(&a, &b)| (a, b)),
                    col,
                ))?
                .label(cu.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
            }
        }
        c.configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

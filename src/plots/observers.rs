//! Figures of the optional observers' files (`edmd plot`): `rdf.csv` as g(r) per
//! species pair, `velocities.csv` as f(c) on a log scale against the Maxwellian,
//! `msd.csv` as the MSD on log–log axes with its ballistic and Enskog lines beside
//! `D(t)/D_E`.

use super::Res;
use crate::observe::msd::MsdRow;
use crate::observe::rdf::RdfRow;
use crate::observe::velocities::VelocityRow;
use plotters::prelude::*;
use std::path::Path;

const COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// Distinct values of `key` over `rows`, in order of first appearance.
fn groups<T>(rows: &[T], key: impl Fn(&T) -> String) -> Vec<String> {
    let mut out: Vec<String> = vec![];
    for r in rows {
        let k = key(r);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
}

/// `g` against `r − σ` per species pair (each pair's own contact distance at 0), with
/// ±2 SE bars and the line `g = 1`; `marks` (pair, value, SE) are contact values from
/// another route, drawn at `r = σ` as open squares with ±2 SE bars.
///
/// # Errors
/// Drawing or I/O errors, or no rows.
pub fn rdf_figure(
    rows: &[RdfRow],
    marks: &[(String, f64, f64)],
    title: &str,
    path: &Path,
) -> Res<()> {
    if rows.is_empty() {
        return Err("rdf.csv has no rows".into());
    }
    let root = SVGBackend::new(path, (680, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let (_, xmax) = range(rows.iter().map(|r| r.r_minus_sigma));
    let (ymin, ymax) = range(
        rows.iter()
            .flat_map(|r| [r.g - 2.0 * r.g_se, r.g + 2.0 * r.g_se])
            .chain(marks.iter().map(|m| m.1 + 2.0 * m.2)),
    );
    let ylo = (ymin.min(1.0) - 0.1).max(0.0);
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption(title, ("sans-serif", 18))
        .build_cartesian_2d(-0.03 * xmax..xmax * 1.02, ylo..ymax * 1.05)?;
    c.configure_mesh()
        .x_desc("r − σ_ij (small radii)")
        .y_desc("g_ij(r)")
        .draw()?;
    c.draw_series(LineSeries::new(
        [(-0.03 * xmax, 1.0), (xmax * 1.02, 1.0)],
        BLACK,
    ))?;
    for (k, pair) in groups(rows, |r| r.pair.clone()).iter().enumerate() {
        let col = COLORS[k % COLORS.len()];
        let pts: Vec<&RdfRow> = rows.iter().filter(|r| &r.pair == pair).collect();
        c.draw_series(LineSeries::new(
            pts.iter().map(|r| (r.r_minus_sigma, r.g)),
            col,
        ))?
        .label(pair.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
        c.draw_series(pts.iter().map(|r| {
            PathElement::new(
                vec![
                    (r.r_minus_sigma, r.g - 2.0 * r.g_se),
                    (r.r_minus_sigma, r.g + 2.0 * r.g_se),
                ],
                col,
            )
        }))?;
        for m in marks.iter().filter(|m| &m.0 == pair) {
            let dx = xmax * 0.01;
            c.draw_series([
                Rectangle::new([(-dx, m.1 - 0.03), (dx, m.1 + 0.03)], col),
                Rectangle::new(
                    [(-dx / 4.0, m.1 - 2.0 * m.2), (dx / 4.0, m.1 + 2.0 * m.2)],
                    col,
                ),
            ])?
            .label(format!("{pair}: from the collision rate"))
            .legend(move |(x, y)| Rectangle::new([(x + 6, y - 4), (x + 14, y + 4)], col));
        }
    }
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

/// `f(c)` per species on a log scale (points, ±2 SE bars) against the 2D Maxwellian
/// `2c e^{−c²}` (line); the rows of one slice (`slice`) or of the whole box (`None`).
///
/// # Errors
/// Drawing or I/O errors, or no rows for the choice.
pub fn velocity_figure(
    rows: &[VelocityRow],
    slice: Option<usize>,
    title: &str,
    path: &Path,
) -> Res<()> {
    let rows: Vec<&VelocityRow> = rows.iter().filter(|r| r.slice == slice).collect();
    if rows.is_empty() {
        return Err(match slice {
            Some(s) => format!("velocities.csv has no rows for slice {s}").into(),
            None => "velocities.csv has no whole-box rows".into(),
        });
    }
    let root = SVGBackend::new(path, (680, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let (_, cmax) = range(rows.iter().map(|r| r.c));
    let positive = rows.iter().map(|r| r.f).filter(|&f| f > 0.0);
    let (flo, fhi) = range(positive);
    let (flo, fhi) = if flo.is_finite() {
        (flo / 2.0, fhi.max(0.9) * 2.0)
    } else {
        (1e-6, 1.0)
    };
    let mut c = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .caption(title, ("sans-serif", 18))
        .build_cartesian_2d(0.0..cmax * 1.02, (flo..fhi).log_scale())?;
    c.configure_mesh()
        .x_desc("c = |v| / √(2T/m)")
        .y_desc("f(c)")
        .draw()?;
    c.draw_series(LineSeries::new(
        (1..=200).map(|k| {
            let x = cmax * 1.02 * k as f64 / 200.0;
            (x, (2.0 * x * (-x * x).exp()).max(flo))
        }),
        BLACK,
    ))?
    .label("2c e^(−c²)")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    for (k, sp) in groups(&rows, |r| r.species.clone()).iter().enumerate() {
        let col = COLORS[k % COLORS.len()];
        let pts: Vec<&&VelocityRow> = rows
            .iter()
            .filter(|r| &r.species == sp && r.f > 0.0)
            .collect();
        c.draw_series(pts.iter().map(|r| Circle::new((r.c, r.f), 2, col.filled())))?
            .label(sp.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, col.filled()));
        c.draw_series(pts.iter().map(|r| {
            PathElement::new(
                vec![
                    (r.c, (r.f - 2.0 * r.f_se).max(flo)),
                    (r.c, r.f + 2.0 * r.f_se),
                ],
                col,
            )
        }))?;
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

/// Left: the MSD per species on log–log axes (points) with the ballistic line `C(0)t²`
/// (dashed-looking thin line) and the Enskog line `4 D_E t`; right: `D(t)/D_E` against
/// `t` on a log axis with ±2 SE bars.
///
/// # Errors
/// Drawing or I/O errors, or no rows.
pub fn msd_figure(rows: &[MsdRow], title: &str, path: &Path) -> Res<()> {
    let rows: Vec<&MsdRow> = rows.iter().filter(|r| r.t > 0.0).collect();
    if rows.is_empty() {
        return Err("msd.csv has no rows at positive lags".into());
    }
    let root = SVGBackend::new(path, (1100, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 18))?;
    let panels = root.split_evenly((1, 2));
    let (tlo, thi) = range(rows.iter().map(|r| r.t));
    let (mlo, mhi) = range(rows.iter().map(|r| r.msd).filter(|&m| m > 0.0));
    let species = groups(&rows, |r| r.species.clone());
    let mut c = ChartBuilder::on(&panels[0])
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (tlo / 1.3..thi * 1.3).log_scale(),
            (mlo / 3.0..mhi * 3.0).log_scale(),
        )?;
    c.configure_mesh()
        .x_desc("lag t")
        .y_desc("⟨Δr²(t)⟩")
        .draw()?;
    for (k, sp) in species.iter().enumerate() {
        let col = COLORS[k % COLORS.len()];
        let pts: Vec<&&MsdRow> = rows.iter().filter(|r| &r.species == sp).collect();
        c.draw_series(
            pts.iter()
                .filter(|r| r.msd > 0.0)
                .map(|r| Circle::new((r.t, r.msd), 2, col.filled())),
        )?
        .label(format!("{sp}: MSD"))
        .legend(move |(x, y)| Circle::new((x + 10, y), 3, col.filled()));
        let clip = |v: f64| v.clamp(mlo / 3.0, mhi * 3.0);
        c.draw_series(LineSeries::new(
            pts.iter().map(|r| (r.t, clip(r.ballistic))),
            col.mix(0.4),
        ))?
        .label(format!("{sp}: ballistic C(0)t²"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.mix(0.4)));
        if pts.iter().any(|r| r.enskog.is_finite()) {
            c.draw_series(LineSeries::new(
                pts.iter()
                    .filter(|r| r.enskog.is_finite())
                    .map(|r| (r.t, clip(r.enskog))),
                col,
            ))?
            .label(format!("{sp}: Enskog 4D_E t"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
        }
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    let (dlo, dhi) = range(rows.iter().flat_map(|r| {
        [
            r.d_over_enskog - 2.0 * r.d_over_enskog_se,
            r.d_over_enskog + 2.0 * r.d_over_enskog_se,
        ]
    }));
    let (dlo, dhi) = if dlo.is_finite() {
        (dlo.min(0.9) - 0.05, dhi.max(1.1) + 0.05)
    } else {
        (0.0, 2.0)
    };
    let mut d = ChartBuilder::on(&panels[1])
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((tlo / 1.3..thi * 1.3).log_scale(), dlo..dhi)?;
    d.configure_mesh()
        .x_desc("lag t")
        .y_desc("D(t)/D_E,  D(t) = ⟨Δr²⟩/(4t)")
        .draw()?;
    d.draw_series(LineSeries::new([(tlo / 1.3, 1.0), (thi * 1.3, 1.0)], BLACK))?;
    for (k, sp) in species.iter().enumerate() {
        let col = COLORS[k % COLORS.len()];
        let pts: Vec<&&MsdRow> = rows
            .iter()
            .filter(|r| &r.species == sp && r.d_over_enskog.is_finite())
            .collect();
        d.draw_series(LineSeries::new(
            pts.iter().map(|r| (r.t, r.d_over_enskog)),
            col,
        ))?
        .label(sp.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
        d.draw_series(pts.iter().map(|r| {
            PathElement::new(
                vec![
                    (r.t, r.d_over_enskog - 2.0 * r.d_over_enskog_se),
                    (r.t, r.d_over_enskog + 2.0 * r.d_over_enskog_se),
                ],
                col,
            )
        }))?;
    }
    d.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

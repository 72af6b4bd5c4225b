//! `edmd plot`: profiles.csv files (single runs, or a sweep's merged profiles.csv) into a
//! figure like the paper's Figs. 2–3; timeseries.csv files into `ln T` (and the shear-wave
//! energy) against collisions per particle; one rdf.csv, velocities.csv or msd.csv into
//! g(r), f(c) or the MSD with D(t)/D_E.

use crate::ExitError;
use granular_edmd::observe::ProfileRow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options of `edmd plot`.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// profiles.csv of runs, or the merged profiles.csv of a sweep (`edmd merge`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Output figure (.svg).
    #[arg(long, default_value = "out/plot/profiles.svg")]
    pub out: PathBuf,
    /// Title.
    #[arg(long, default_value = "density and temperature profiles")]
    pub title: String,
    /// Bath-line positions to mark, in the profile's Z units (e.g. 15,55 for the paper).
    #[arg(long, value_delimiter = ',')]
    pub lines: Vec<f64>,
    /// Merged input: one curve per task instead of the mean over replicas.
    #[arg(long)]
    pub per_task: bool,
    /// Merged input: only tasks whose scene column contains this text (repeatable).
    #[arg(long)]
    pub scene: Vec<String>,
    /// Time series: draw Haff's law for this restitution (with the van Noije–Ernst a2)
    /// through each curve's first row.
    #[arg(long)]
    pub haff: Option<f64>,
    /// velocities.csv: the histograms of this profile slice (with `[velocities]
    /// per_slice`) instead of the whole box.
    #[arg(long)]
    pub slice: Option<usize>,
}

/// What an observer's CSV file holds, from its header (after the provenance comment).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Timeseries,
    Rdf,
    Velocities,
    Msd,
    Profiles,
}

fn kind(path: &Path) -> Kind {
    let head = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .and_then(|mut r| r.headers().cloned());
    let Ok(h) = head else {
        return Kind::Profiles;
    };
    let has = |n: &str| h.iter().any(|c| c == n);
    if has("collisions_per_particle") {
        Kind::Timeseries
    } else if has("r_minus_sigma") {
        Kind::Rdf
    } else if has("maxwell") {
        Kind::Velocities
    } else if has("d_over_enskog") {
        Kind::Msd
    } else {
        Kind::Profiles
    }
}

fn read_rows<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, String> {
    let mut rd = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    rd.deserialize()
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// One observer file (rdf, velocities, msd) into its figure.
fn plot_observer(a: &PlotArgs, k: Kind) -> Result<(), ExitError> {
    let usage = |m: String| ExitError::Usage(m);
    if a.files.len() != 1 {
        return Err(usage(format!(
            "an rdf.csv, velocities.csv or msd.csv is plotted alone: {} files given",
            a.files.len()
        )));
    }
    if a.slice.is_some() && k != Kind::Velocities {
        return Err(usage("--slice applies to velocities.csv only".into()));
    }
    let f = &a.files[0];
    let default_title = a.title == "density and temperature profiles";
    let title = |t: &str| {
        if default_title {
            t.to_string()
        } else {
            a.title.clone()
        }
    };
    if let Some(d) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d)
            .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", d.display())))?;
    }
    use granular_edmd::plots::observers as ob;
    let res = match k {
        Kind::Rdf => ob::rdf_figure(
            &read_rows(f).map_err(usage)?,
            &[],
            &title("radial distribution function"),
            &a.out,
        ),
        Kind::Velocities => ob::velocity_figure(
            &read_rows(f).map_err(usage)?,
            a.slice,
            &title(&match a.slice {
                Some(s) => format!("velocity distribution, slice {s}"),
                None => "velocity distribution".into(),
            }),
            &a.out,
        ),
        _ => ob::msd_figure(
            &read_rows(f).map_err(usage)?,
            &title("mean squared displacement"),
            &a.out,
        ),
    };
    res.map_err(|e| ExitError::Failure(anyhow::anyhow!("{}: {e}", a.out.display())))?;
    println!("{} written to {}", f.display(), a.out.display());
    Ok(())
}

/// One timeseries.csv as a curve: `ln T` (relative to the flow where present) and
/// `ln(E_shear/T)`.
fn read_timeseries(path: &Path) -> Result<granular_edmd::plots::SeriesCurve, String> {
    let err = |e: csv::Error| format!("{}: {e}", path.display());
    let mut rd = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(err)?;
    let head: Vec<String> = rd
        .headers()
        .map_err(err)?
        .iter()
        .map(String::from)
        .collect();
    let idx = |n: &str| head.iter().position(|h| h == n);
    let c_col = idx("collisions_per_particle").ok_or("no collisions_per_particle")?;
    let t_col = idx("temperature_flow_removed")
        .or_else(|| idx("temperature"))
        .ok_or_else(|| format!("{}: no temperature column", path.display()))?;
    let s_col = idx("shear_energy");
    let (mut c, mut lt, mut ls) = (vec![], vec![], vec![]);
    for rec in rd.records() {
        let rec = rec.map_err(err)?;
        let num = |k: usize| -> Result<f64, String> {
            rec[k]
                .parse::<f64>()
                .map_err(|e| format!("{}: `{}`: {e}", path.display(), &rec[k]))
        };
        c.push(num(c_col)?);
        let t = num(t_col)?;
        lt.push(t.ln());
        if let Some(k) = s_col {
            ls.push((num(k)? / t).ln());
        }
    }
    let label = path
        .parent()
        .and_then(|p| p.file_name())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    Ok(granular_edmd::plots::SeriesCurve {
        label,
        c,
        ln_t: lt,
        ln_shear: s_col.map(|_| ls),
    })
}

type Series = (String, Vec<ProfileRow>);

fn read_plain(path: &Path) -> Result<Vec<ProfileRow>, String> {
    let mut rd = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    rd.deserialize()
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// A merged profiles.csv: curves keyed by scene and grid parameters (replicas averaged:
/// mean of the replicas, SE `√(Σ se²)/n`), or by task.
fn read_merged(path: &Path, per_task: bool, filter: &[String]) -> Result<Vec<Series>, String> {
    let mut rd = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let head: Vec<String> = rd
        .headers()
        .map_err(|e| format!("{}: {e}", path.display()))?
        .iter()
        .map(String::from)
        .collect();
    let col = |name: &str| {
        head.iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("{}: no column `{name}`", path.display()))
    };
    let (c_task, c_scene, c_rep, c_z) = (
        col("task")?,
        col("scene")?,
        col("replica")?,
        col("z_paper")?,
    );
    let params: Vec<usize> = (c_scene + 1..c_rep).collect();
    let prow_cols: Vec<usize> = (c_z..head.len()).collect();
    // key -> (replicas seen, rows by (species, z index))
    let mut groups: BTreeMap<(String, String), Vec<Vec<ProfileRow>>> = BTreeMap::new();
    let mut order: Vec<(String, String)> = Vec::new();
    let mut last_task = String::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| format!("{}: {e}", path.display()))?;
        let scene = rec[c_scene].to_string();
        if !filter.is_empty() && !filter.iter().any(|f| scene.contains(f.as_str())) {
            continue;
        }
        let stem = Path::new(&scene)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or(scene.clone());
        let ptxt: Vec<String> = params
            .iter()
            .map(|&k| format!("{} = {}", head[k], &rec[k]))
            .collect();
        let mut label = stem;
        if !ptxt.is_empty() {
            label = format!("{label} ({})", ptxt.join(", "));
        }
        let key = if per_task {
            (
                format!("{:>8}", &rec[c_task]),
                format!("task {}: {label}", &rec[c_task]),
            )
        } else {
            (String::new(), label)
        };
        let row: ProfileRow =
            csv::StringRecord::from(prow_cols.iter().map(|&k| &rec[k]).collect::<Vec<_>>())
                .deserialize(Some(&csv::StringRecord::from(
                    prow_cols
                        .iter()
                        .map(|&k| head[k].as_str())
                        .collect::<Vec<_>>(),
                )))
                .map_err(|e| format!("{}: {e}", path.display()))?;
        let g = groups.entry(key.clone()).or_insert_with(|| {
            order.push(key.clone());
            Vec::new()
        });
        if rec[c_task] != *last_task {
            g.push(Vec::new());
            last_task = rec[c_task].to_string();
        }
        g.last_mut().expect("pushed above").push(row);
    }
    let mut out = Vec::new();
    for key in order {
        let reps = &groups[&key];
        let n = reps.len() as f64;
        let mut mean = reps[0].clone();
        for (k, r) in mean.iter_mut().enumerate() {
            let at = |f: fn(&ProfileRow) -> f64| reps.iter().map(|x| f(&x[k])).sum::<f64>() / n;
            let se = |f: fn(&ProfileRow) -> f64| {
                reps.iter().map(|x| f(&x[k]).powi(2)).sum::<f64>().sqrt() / n
            };
            r.density = at(|x| x.density);
            r.density_rel = at(|x| x.density_rel);
            r.temperature = at(|x| x.temperature);
            r.mean_count = at(|x| x.mean_count);
            r.density_se = se(|x| x.density_se);
            r.temperature_se = se(|x| x.temperature_se);
        }
        let label = if per_task || reps.len() == 1 {
            key.1.clone()
        } else {
            format!("{}, mean of {}", key.1, reps.len())
        };
        out.push((label, mean));
    }
    Ok(out)
}

pub fn cmd_plot(a: PlotArgs) -> Result<(), ExitError> {
    let usage = |m: String| ExitError::Usage(m);
    if a.out.extension().and_then(|e| e.to_str()) != Some("svg") {
        return Err(usage(format!(
            "--out {}: edmd writes SVG (no system fonts needed); name the file .svg and convert it if you need PNG (e.g. rsvg-convert)",
            a.out.display()
        )));
    }
    for z in &a.lines {
        if !z.is_finite() {
            return Err(usage(format!("--lines: {z} is not a position")));
        }
    }
    let kinds: Vec<Kind> = a.files.iter().map(|f| kind(f)).collect();
    if let Some(&k) = kinds
        .iter()
        .find(|k| matches!(k, Kind::Rdf | Kind::Velocities | Kind::Msd))
    {
        return plot_observer(&a, k);
    }
    if a.slice.is_some() {
        return Err(usage("--slice applies to velocities.csv only".into()));
    }
    if kinds.contains(&Kind::Timeseries) {
        let curves = a
            .files
            .iter()
            .map(|f| read_timeseries(f))
            .collect::<Result<Vec<_>, _>>()
            .map_err(usage)?;
        if let Some(d) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(d)
                .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", d.display())))?;
        }
        let title = if a.title == "density and temperature profiles" {
            "time series".to_string()
        } else {
            a.title.clone()
        };
        granular_edmd::plots::timeseries_figure(&curves, a.haff, &title, &a.out)
            .map_err(|e| ExitError::Failure(anyhow::anyhow!("{}: {e}", a.out.display())))?;
        println!(
            "{} time series written to {}",
            curves.len(),
            a.out.display()
        );
        return Ok(());
    }
    let mut series: Vec<Series> = Vec::new();
    for f in &a.files {
        let head = csv::Reader::from_path(f)
            .and_then(|mut r| r.headers().cloned())
            .map_err(|e| usage(format!("{}: {e}", f.display())))?;
        if head.iter().any(|h| h == "task") {
            series.extend(read_merged(f, a.per_task, &a.scene).map_err(usage)?);
        } else {
            let label = f
                .parent()
                .and_then(|p| p.file_name())
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| f.display().to_string());
            series.push((label, read_plain(f).map_err(usage)?));
        }
    }
    if series.is_empty() {
        return Err(usage(
            "no profiles to plot (did --scene match nothing?)".into(),
        ));
    }
    if let Some(d) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d)
            .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", d.display())))?;
    }
    granular_edmd::studies::paper::profiles_figure(&series, &a.title, &a.lines, &a.out)
        .map_err(|e| ExitError::Failure(anyhow::anyhow!("{}: {e}", a.out.display())))?;
    println!("{} curves written to {}", series.len(), a.out.display());
    Ok(())
}

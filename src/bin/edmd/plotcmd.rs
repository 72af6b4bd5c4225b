//! `edmd plot`: profiles.csv files (single runs, or a sweep's merged profiles.csv) into a
//! figure like the paper's Figs. 2–3.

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

//! Merging finished task folders into one CSV per observable.

use super::plan::*;
use super::task::TaskRecord;
use std::path::{Path, PathBuf};

/// What [`merge`] wrote.
#[derive(Clone, Debug, Default)]
pub struct MergeReport {
    /// Tasks merged.
    pub tasks: usize,
    /// Partial (unfinished) task folders left out.
    pub partial: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn read_json(p: &Path) -> Result<serde_json::Value, String> {
    let b = std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?;
    serde_json::from_slice(&b).map_err(|e| format!("{}: {e}", p.display()))
}

/// Collects the finished task folders under `root` into one CSV per observable in `out`:
/// `profiles.csv` (every profile row with its task's parameters), `summary.csv` (one row
/// per task: run scalars, per-species temperatures, the segregation measure),
/// `temperatures.csv` (one row per task and species) and `pair_collisions.csv`. The
/// schemas are in README.md ("Output files").
///
/// # Errors
/// A message naming the folder or file that cannot be read, or tasks of two sweeps.
pub fn merge(root: &Path, out: &Path) -> Result<MergeReport, String> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root)
        .map_err(|e| format!("{}: {e}", root.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    let mut rep = MergeReport::default();
    let mut recs = Vec::new();
    for d in &dirs {
        let name = d
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        if !name.starts_with("task-") {
            continue;
        }
        if name.ends_with(".partial") {
            rep.partial += 1;
            continue;
        }
        let rec: TaskRecord = serde_json::from_value(read_json(&d.join("task.json"))?)
            .map_err(|e| format!("{}: {e}", d.join("task.json").display()))?;
        let summary = read_json(&d.join("summary.json"))?;
        let mut rd = csv::Reader::from_path(d.join("profiles.csv"))
            .map_err(|e| format!("{}: {e}", d.join("profiles.csv").display()))?;
        let rows: Vec<crate::observe::ProfileRow> = rd
            .deserialize()
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}: {e}", d.join("profiles.csv").display()))?;
        recs.push((rec, summary, rows));
    }
    if recs.is_empty() {
        return Err(format!(
            "{} holds no finished task folders (task-NNNNN)",
            root.display()
        ));
    }
    let sweep = recs[0].0.sweep.clone();
    if let Some(r) = recs.iter().find(|r| r.0.sweep != sweep) {
        return Err(format!(
            "{} holds tasks of two sweeps (`{sweep}` and `{}`)",
            root.display(),
            r.0.sweep
        ));
    }
    recs.sort_by_key(|r| r.0.task.task);
    let pnames: Vec<String> = recs[0].0.task.params.iter().map(|p| p.0.clone()).collect();
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let key_head = || {
        let mut h = vec!["task".to_string(), "scene".into()];
        h.extend(pnames.iter().cloned());
        h.extend(["replica".into(), "seed".into()]);
        h
    };
    let key = |t: &Task| {
        let mut v = vec![t.task.to_string(), t.scene.clone()];
        v.extend(t.params.iter().map(|p| fmt_num(p.1)));
        v.extend([t.replica.to_string(), t.seed.to_string()]);
        v
    };
    let f = |x: f64| format!("{x}");
    let mut write = |name: &str, w: csv::Writer<Vec<u8>>| -> Result<(), String> {
        let p = out.join(name);
        let bytes = w.into_inner().map_err(|e| e.to_string())?;
        crate::io::output::write_atomic(&p, &bytes).map_err(|e| e.to_string())?;
        rep.files.push(p);
        Ok(())
    };
    // profiles.csv
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h = key_head();
    h.extend(
        [
            "z_paper",
            "species",
            "density",
            "density_se",
            "density_rel",
            "temperature",
            "temperature_se",
            "mean_count",
            "n_t",
            "n_t_se",
            "p_zz",
            "p_zz_se",
        ]
        .map(String::from),
    );
    w.write_record(&h).map_err(|e| e.to_string())?;
    for (rec, _, rows) in &recs {
        for r in rows {
            let mut v = key(&rec.task);
            v.extend([
                f(r.z_paper),
                r.species.clone(),
                f(r.density),
                f(r.density_se),
                f(r.density_rel),
                f(r.temperature),
                f(r.temperature_se),
                f(r.mean_count),
                f(r.n_t),
                f(r.n_t_se),
                f(r.p_zz),
                f(r.p_zz_se),
            ]);
            w.write_record(&v).map_err(|e| e.to_string())?;
        }
    }
    write("profiles.csv", w)?;
    // temperatures.csv and pair_collisions.csv
    let mut wt = csv::Writer::from_writer(Vec::new());
    let mut h = key_head();
    h.extend(
        [
            "species",
            "temperature",
            "temperature_se",
            "final_kinetic_energy",
        ]
        .map(String::from),
    );
    wt.write_record(&h).map_err(|e| e.to_string())?;
    let mut wp = csv::Writer::from_writer(Vec::new());
    let mut h = key_head();
    h.extend(["pair", "collisions"].map(String::from));
    wp.write_record(&h).map_err(|e| e.to_string())?;
    for (rec, s, _) in &recs {
        if let Some(temps) = s["temperature_by_species"].as_object() {
            for (sp, t) in temps {
                let mut v = key(&rec.task);
                v.extend([
                    sp.clone(),
                    t["mean"].to_string(),
                    t["se"].to_string(),
                    s["kinetic_energy_by_species"][sp].to_string(),
                ]);
                wt.write_record(&v).map_err(|e| e.to_string())?;
            }
        }
        if let Some(pc) = s["pair_collisions"].as_object() {
            for (pair, c) in pc {
                let mut v = key(&rec.task);
                v.extend([pair.clone(), c.to_string()]);
                wp.write_record(&v).map_err(|e| e.to_string())?;
            }
        }
    }
    write("temperatures.csv", wt)?;
    write("pair_collisions.csv", wp)?;
    // summary.csv
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h = key_head();
    h.extend(
        [
            "hash",
            "n",
            "area_fraction",
            "volume_fraction",
            "collisions",
            "events",
            "sim_time",
            "wall_seconds",
            "collisions_per_second",
            "cpu_seconds",
            "collisions_per_cpu_second",
            "energy_relative_residual",
            "clustering",
            "clustering_se",
            "segregation",
            "stop_reason",
            "version",
            "commit",
        ]
        .map(String::from),
    );
    w.write_record(&h).map_err(|e| e.to_string())?;
    for (rec, s, rows) in &recs {
        let mut v = key(&rec.task);
        let seg = crate::studies::paper::segregation_of(rows)
            .map(f)
            .unwrap_or_default();
        let g = |k: &str| s[k].to_string().trim_matches('"').to_string();
        v.extend([
            rec.task.hash.clone(),
            g("n"),
            g("area_fraction"),
            g("volume_fraction"),
            g("collisions"),
            g("events"),
            g("sim_time"),
            g("wall_seconds"),
            g("collisions_per_second"),
            g("cpu_seconds"),
            g("collisions_per_cpu_second"),
            s["energy"]["relative_residual"].to_string(),
            s["clustering"]["mean"].to_string(),
            s["clustering"]["se"].to_string(),
            seg,
            g("stop_reason"),
            g("version"),
            g("commit"),
        ]);
        w.write_record(&v).map_err(|e| e.to_string())?;
    }
    write("summary.csv", w)?;
    rep.tasks = recs.len();
    Ok(rep)
}

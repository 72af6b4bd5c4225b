//! The sweep file: grid, tasks, seeds, and the scene text of each task.

use crate::error::SceneError;
use crate::io::scene::Scene;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Parameters a grid can vary, in their canonical order.
pub const PARAMS: [&str; 6] = [
    "restitution",
    "temperature_ratio",
    "tc",
    "n",
    "collisions",
    "warmup",
];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweepFile {
    version: u32,
    sweep: RawSweep,
    grid: Option<toml::Table>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    name: Option<String>,
    scenes: Vec<String>,
    base_seed: Option<u64>,
    replicas: Option<u64>,
}

/// The scene key each named parameter writes (`temperature_ratio` and `n` write several).
const NAMED_KEYS: [(&str, &str); 4] = [
    ("restitution", "collisions.restitution"),
    ("tc", "collisions.tc"),
    ("collisions", "run.collisions"),
    ("warmup", "run.warmup_collisions"),
];

/// The grid's axes: the named parameters of [`PARAMS`] and any scene key by its dotted
/// path (`rough.beta = [0, 0.5]`, `"baths.line.0.temperature" = [2, 3]`, an array's
/// elements by index), each a list of numbers. Named axes come first, in [`PARAMS`]
/// order, then the paths in sorted order.
fn grid_axes(g: &toml::Table) -> Result<Vec<(String, Vec<f64>)>, SceneError> {
    fn leaves(
        prefix: &str,
        t: &toml::Table,
        out: &mut Vec<(String, toml::Value)>,
    ) -> Result<(), SceneError> {
        for (k, v) in t {
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(sub) => leaves(&path, sub, out)?,
                _ => out.push((path, v.clone())),
            }
        }
        Ok(())
    }
    let mut all = Vec::new();
    leaves("", g, &mut all)?;
    let mut named = Vec::new();
    let mut paths = Vec::new();
    for (path, v) in all {
        let f = format!("grid.{path}");
        let list = v.as_array().ok_or_else(|| {
            SceneError::field(&f, "a list of values, e.g. [0.9, 0.8] (one task per value)")
        })?;
        if list.is_empty() {
            return Err(SceneError::field(
                f,
                "an empty list would make no tasks; remove the key instead",
            ));
        }
        let mut vals = Vec::with_capacity(list.len());
        for (k, x) in list.iter().enumerate() {
            let x = num(x).ok_or_else(|| {
                SceneError::field(format!("{f}[{k}]"), format!("must be a number, got {x}"))
            })?;
            vals.push(x);
        }
        if PARAMS.contains(&path.as_str()) {
            named.push((path, vals));
        } else {
            if let Some((name, _)) = NAMED_KEYS.iter().find(|(_, key)| *key == path)
                && g.get(*name).is_some_and(toml::Value::is_array)
            {
                return Err(SceneError::field(
                    f,
                    format!("the same scene key as grid.{name}: give one of them"),
                ));
            }
            paths.push((path, vals));
        }
    }
    named.sort_by_key(|(n, _)| PARAMS.iter().position(|p| p == n));
    paths.sort_by(|a, b| a.0.cmp(&b.0));
    named.extend(paths);
    Ok(named)
}

/// A validated sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// Name (defaults to the file stem).
    pub name: String,
    /// Scene files, resolved against the sweep file's folder.
    pub scenes: Vec<PathBuf>,
    /// Scene files as written in the sweep file (used in the task list).
    pub scene_names: Vec<String>,
    /// Base seed of the seed derivation.
    pub base_seed: u64,
    /// Runs per grid point.
    pub replicas: u64,
    /// Varied parameters and their values, in [`PARAMS`] order.
    pub grid: Vec<(String, Vec<f64>)>,
    /// The scene texts, read once.
    texts: Vec<String>,
}

/// One task of a sweep.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Task {
    /// Task index, from 0.
    pub task: usize,
    /// Scene file, as written in the sweep file.
    pub scene: String,
    /// Parameter values of the grid, in [`PARAMS`] order.
    pub params: Vec<(String, f64)>,
    /// Replica index.
    pub replica: u64,
    /// Derived seed.
    pub seed: u64,
    /// FNV-1a 64 of the task's scene text after the parameters were applied and of the
    /// seed: two tasks with the same hash run the same simulation.
    pub hash: String,
}

/// Seed of task `k`: the first 64-bit word of ChaCha8 seeded by `base` on stream `k`.
pub fn derive_seed(base: u64, k: usize) -> u64 {
    let mut r = ChaCha8Rng::seed_from_u64(base);
    r.set_stream(k as u64);
    r.next_u64()
}

/// Whether a TOML text is a sweep file (has a `[sweep]` table).
pub fn is_sweep(text: &str) -> bool {
    text.parse::<toml::Table>()
        .map(|t| t.contains_key("sweep"))
        .unwrap_or(false)
}

impl Sweep {
    /// Reads and validates a sweep file, and every scene it names.
    ///
    /// # Errors
    /// [`SceneError`] naming the field (`sweep.scenes[1]`, `grid.restitution[0]`, …).
    pub fn from_file(path: &Path) -> Result<Sweep, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Parse(format!("cannot read {}: {e}", path.display())))?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into());
        let base = path.parent().unwrap_or(Path::new("."));
        Sweep::from_toml(&text, &stem, base)
    }

    /// Parses a sweep; scene paths are resolved against `base`.
    ///
    /// # Errors
    /// As [`Sweep::from_file`].
    pub fn from_toml(text: &str, default_name: &str, base: &Path) -> Result<Sweep, SceneError> {
        let raw: RawSweepFile =
            toml::from_str(text).map_err(|e| crate::io::scene::toml_error(text, &e))?;
        if raw.version != 1 {
            return Err(SceneError::field(
                "version",
                format!(
                    "this build reads sweep version 1, the file says {}",
                    raw.version
                ),
            ));
        }
        if raw.sweep.scenes.is_empty() {
            return Err(SceneError::field(
                "sweep.scenes",
                "name at least one scene file",
            ));
        }
        let replicas = raw.sweep.replicas.unwrap_or(1);
        if replicas == 0 {
            return Err(SceneError::field("sweep.replicas", "must be at least 1"));
        }
        let grid = grid_axes(&raw.grid.unwrap_or_default())?;
        for (name, v) in &grid {
            for (k, x) in v.iter().enumerate() {
                let f = format!("grid.{name}[{k}]");
                if !x.is_finite() {
                    return Err(SceneError::field(f, format!("must be finite, got {x}")));
                }
                let integral = matches!(name.as_str(), "n" | "collisions" | "warmup");
                if integral && (x.fract() != 0.0 || *x < 0.0 || *x > 1e15) {
                    return Err(SceneError::field(
                        f,
                        format!("must be a whole number ≥ 0, got {x}"),
                    ));
                }
                if name == "n" && *x < 1.0 {
                    return Err(SceneError::field(f, "must be at least 1"));
                }
            }
        }
        let mut scenes = Vec::new();
        let mut texts = Vec::new();
        for (k, s) in raw.sweep.scenes.iter().enumerate() {
            let p = base.join(s);
            let t = std::fs::read_to_string(&p).map_err(|e| {
                SceneError::field(
                    format!("sweep.scenes[{k}]"),
                    format!("cannot read {}: {e}", p.display()),
                )
            })?;
            Scene::from_toml(&t, "scene").map_err(|e| {
                SceneError::field(
                    format!("sweep.scenes[{k}]"),
                    format!("{}: {e}", p.display()),
                )
            })?;
            scenes.push(p);
            texts.push(t);
        }
        let sw = Sweep {
            name: raw.sweep.name.unwrap_or_else(|| default_name.to_string()),
            scenes,
            scene_names: raw.sweep.scenes,
            base_seed: raw.sweep.base_seed.unwrap_or(1),
            replicas,
            grid,
            texts,
        };
        // Every task's scene must validate: report the first that does not, by task.
        for t in sw.tasks() {
            sw.task_scene(&t)?;
        }
        Ok(sw)
    }

    /// Number of tasks.
    pub fn len(&self) -> usize {
        self.scenes.len()
            * self.grid.iter().map(|g| g.1.len()).product::<usize>()
            * self.replicas as usize
    }

    /// Whether the sweep has no tasks (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The task list, in index order.
    pub fn tasks(&self) -> Vec<Task> {
        let mut out = Vec::with_capacity(self.len());
        let mut k = 0;
        for (si, sname) in self.scene_names.iter().enumerate() {
            let mut combos: Vec<Vec<(String, f64)>> = vec![vec![]];
            for (name, vals) in &self.grid {
                combos = combos
                    .into_iter()
                    .flat_map(|c| {
                        vals.iter().map(move |v| {
                            let mut c = c.clone();
                            c.push((name.clone(), *v));
                            c
                        })
                    })
                    .collect();
            }
            for params in combos {
                for replica in 0..self.replicas {
                    let seed = derive_seed(self.base_seed, k);
                    let text = apply(&self.texts[si], &params).unwrap_or_default();
                    let hash = format!(
                        "{:016x}",
                        crate::io::checkpoint::fnv1a(format!("{text}\u{0}{seed}").as_bytes())
                    );
                    out.push(Task {
                        task: k,
                        scene: sname.clone(),
                        params: params.clone(),
                        replica,
                        seed,
                        hash,
                    });
                    k += 1;
                }
            }
        }
        out
    }

    /// The scene of a task and its text (the scene file with the task's parameters
    /// written in), with the task's seed.
    ///
    /// # Errors
    /// [`SceneError`] naming the task and the field, if the parameters make it invalid.
    pub fn task_scene(&self, t: &Task) -> Result<(Scene, String), SceneError> {
        let si = self
            .scene_names
            .iter()
            .position(|s| *s == t.scene)
            .ok_or_else(|| SceneError::field("sweep.scenes", format!("no scene `{}`", t.scene)))?;
        let wrap = |e: SceneError| {
            SceneError::field(
                format!("task {}", t.task),
                format!("{} with {}: {e}", t.scene, params_text(&t.params)),
            )
        };
        let text = apply(&self.texts[si], &t.params).map_err(wrap)?;
        let stem = self.scenes[si]
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut scene = Scene::from_toml(&text, &stem).map_err(wrap)?;
        scene.seed = t.seed;
        Ok((scene, text))
    }

    /// The task list as CSV: `task, scene, <grid parameters…>, replica, seed, hash`.
    pub fn plan_csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut head = vec!["task".to_string(), "scene".into()];
        head.extend(self.grid.iter().map(|g| g.0.clone()));
        head.extend(["replica".into(), "seed".into(), "hash".into()]);
        w.write_record(&head).expect("in-memory CSV");
        for t in self.tasks() {
            let mut rec = vec![t.task.to_string(), t.scene.clone()];
            rec.extend(t.params.iter().map(|p| fmt_num(p.1)));
            rec.extend([t.replica.to_string(), t.seed.to_string(), t.hash.clone()]);
            w.write_record(&rec).expect("in-memory CSV");
        }
        w.into_inner().expect("in-memory CSV")
    }
}

/// A number as written in CSV and scene text: integers without a fraction.
pub fn fmt_num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

/// `restitution = 0.9, n = 1296`.
pub fn params_text(p: &[(String, f64)]) -> String {
    if p.is_empty() {
        return "no grid parameters".into();
    }
    p.iter()
        .map(|(k, v)| format!("{k} = {}", fmt_num(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn table_mut<'a>(t: &'a mut toml::Table, key: &str) -> &'a mut toml::Table {
    t.entry(key.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
        .expect("a table (checked by the scene's validation before)")
}

/// Writes grid parameters into a scene text; the result is validated by the caller.
fn apply(text: &str, params: &[(String, f64)]) -> Result<String, SceneError> {
    if params.is_empty() {
        return Ok(text.to_string());
    }
    let mut t: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| SceneError::Parse(e.message().to_string()))?;
    for (k, v) in params {
        match k.as_str() {
            "restitution" => {
                table_mut(&mut t, "collisions").insert("restitution".into(), (*v).into());
            }
            "tc" => {
                table_mut(&mut t, "collisions").insert("tc".into(), (*v).into());
            }
            "collisions" => {
                table_mut(&mut t, "run").insert("collisions".into(), (*v as i64).into());
            }
            "warmup" => {
                table_mut(&mut t, "run").insert("warmup_collisions".into(), (*v as i64).into());
            }
            "temperature_ratio" => {
                let lines = t
                    .get_mut("baths")
                    .and_then(|b| b.get_mut("line"))
                    .and_then(|l| l.as_array_mut())
                    .filter(|l| l.len() >= 2)
                    .ok_or_else(|| {
                        SceneError::field(
                            "grid.temperature_ratio",
                            "needs a scene with at least two bath lines (T2 is the first, T1 the second)",
                        )
                    })?;
                let t1 = lines[1]
                    .get("temperature")
                    .and_then(num)
                    .ok_or_else(|| SceneError::field("baths.line[1].temperature", "missing"))?;
                lines[0]
                    .as_table_mut()
                    .expect("a line is a table")
                    .insert("temperature".into(), (v * t1).into());
            }
            "n" => scale_n(&mut t, *v as u64)?,
            path => set_path(&mut t, path, *v)?,
        }
    }
    Ok(toml::to_string(&t).expect("a TOML table serialises"))
}

/// Writes `v` at the dotted `path` of a scene (tables created as needed, array elements
/// by index); an integer where the scene has an integer, else a float.
fn set_path(t: &mut toml::Table, path: &str, v: f64) -> Result<(), SceneError> {
    let f = || format!("grid.{path}");
    let parts: Vec<&str> = path.split('.').collect();
    let (last, inner) = parts.split_last().expect("split gives one part at least");
    let mut cur: &mut toml::Value = t
        .entry(parts[0].to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if inner.is_empty() {
        // A top-level key: `cur` is the value itself.
        *cur = value_like(cur, v).ok_or_else(|| {
            SceneError::field(f(), format!("the scene's value is an integer, got {v}"))
        })?;
        return Ok(());
    }
    for part in &inner[1..] {
        cur = step(cur, part).ok_or_else(|| SceneError::field(f(), no_such(part)))?;
    }
    match cur {
        toml::Value::Table(tab) => {
            let slot = tab.entry(last.to_string()).or_insert(toml::Value::Float(v));
            *slot = value_like(slot, v).ok_or_else(|| {
                SceneError::field(f(), format!("the scene's value is an integer, got {v}"))
            })?;
        }
        toml::Value::Array(a) => {
            let slot = last
                .parse::<usize>()
                .ok()
                .and_then(|k| a.get_mut(k))
                .ok_or_else(|| SceneError::field(f(), no_such(last)))?;
            *slot = value_like(slot, v).ok_or_else(|| {
                SceneError::field(f(), format!("the scene's value is an integer, got {v}"))
            })?;
        }
        _ => return Err(SceneError::field(f(), no_such(last))),
    }
    Ok(())
}

/// One step of a dotted path: a table's key (created if missing) or an array's index.
fn step<'a>(cur: &'a mut toml::Value, part: &str) -> Option<&'a mut toml::Value> {
    match cur {
        toml::Value::Table(tab) => Some(
            tab.entry(part.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new())),
        ),
        toml::Value::Array(a) => part.parse::<usize>().ok().and_then(|k| a.get_mut(k)),
        _ => None,
    }
}

fn no_such(part: &str) -> String {
    format!("the scene has no `{part}` here (an array's elements are named by index: 0, 1, …)")
}

/// `v` as the scene writes the value it replaces: an integer for an integer (if `v` is
/// whole), else a float.
fn value_like(old: &toml::Value, v: f64) -> Option<toml::Value> {
    match old {
        toml::Value::Integer(_) => {
            (v.fract() == 0.0 && v.abs() < 9e15).then_some(toml::Value::Integer(v as i64))
        }
        _ => Some(toml::Value::Float(v)),
    }
}

fn num(v: &toml::Value) -> Option<f64> {
    v.as_float().or(v.as_integer().map(|i| i as f64))
}

/// Scales a scene to `n` disks: counts in proportion (largest remainder), box sides and
/// line heights by `√(n/N₀)`, so the area fraction and the geometry stay (up to the
/// rounding of the counts).
fn scale_n(t: &mut toml::Table, n: u64) -> Result<(), SceneError> {
    let species = t
        .get_mut("species")
        .and_then(|s| s.as_array_mut())
        .ok_or_else(|| SceneError::field("species", "missing"))?;
    let counts: Vec<f64> = species
        .iter()
        .map(|s| s.get("count").and_then(num).unwrap_or(0.0))
        .collect();
    let n0: f64 = counts.iter().sum();
    if n < counts.len() as u64 {
        return Err(SceneError::field(
            "grid.n",
            format!("{n} disks cannot hold {} species", counts.len()),
        ));
    }
    let ratio = n as f64 / n0;
    let exact: Vec<f64> = counts.iter().map(|c| c * ratio).collect();
    let mut new: Vec<u64> = exact.iter().map(|x| (x.floor() as u64).max(1)).collect();
    let mut order: Vec<usize> = (0..new.len()).collect();
    order.sort_by(|&a, &b| (exact[b] - exact[b].floor()).total_cmp(&(exact[a] - exact[a].floor())));
    let mut k = 0;
    while new.iter().sum::<u64>() < n {
        new[order[k % order.len()]] += 1;
        k += 1;
    }
    for (s, c) in species.iter_mut().zip(&new) {
        s.as_table_mut()
            .expect("a species is a table")
            .insert("count".into(), (*c as i64).into());
    }
    let f = ratio.sqrt();
    let bx = table_mut(t, "box");
    for key in ["lx", "ly"] {
        if let Some(l) = bx.get(key).and_then(num) {
            bx.insert(key.into(), (l * f).into());
        }
    }
    if let Some(lines) = t
        .get_mut("baths")
        .and_then(|b| b.get_mut("line"))
        .and_then(|l| l.as_array_mut())
    {
        for l in lines {
            let l = l.as_table_mut().expect("a line is a table");
            if let Some(z) = l.get("z").and_then(num) {
                l.insert("z".into(), (z * f).into());
            }
        }
    }
    Ok(())
}

/// Which tasks a shard `m/n` runs: every `n`-th task from `m` (0 ≤ m < n).
///
/// # Errors
/// A message naming `--shard` if the text is not `m/n` with `0 ≤ m < n`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard `{s}`: expected m/n with 0 ≤ m < n, e.g. 0/4");
    let (a, b) = s.split_once('/').ok_or_else(bad)?;
    let m: usize = a.trim().parse().map_err(|_| bad())?;
    let n: usize = b.trim().parse().map_err(|_| bad())?;
    if n == 0 || m >= n {
        return Err(bad());
    }
    Ok((m, n))
}

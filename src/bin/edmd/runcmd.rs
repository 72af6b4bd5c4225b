//! `edmd run` (a scene, a checkpoint, or tasks of a sweep), `edmd sweep`, `edmd merge`,
//! and the progress display (a bar on a terminal, log lines in batch jobs).

use crate::ExitError;
use anyhow::anyhow;
use granular_edmd::core::engine::{Control, StopReason};
use granular_edmd::io::output::write_outputs;
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{Checkpointing, RunOptions};
use granular_edmd::sweep::{Sweep, TaskOutcome, is_sweep, parse_shard, run_task};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Options of `edmd run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scene file or sweep file (TOML). Not needed with --resume.
    #[arg(required_unless_present = "resume")]
    pub scene: Option<PathBuf>,
    /// Output folder (a sweep: the root of the task folders; default out/NAME, NAME the sweep's name).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Seed (overrides the scene's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Production collisions (overrides the scene's; with --resume, extends the run).
    #[arg(long)]
    pub collisions: Option<u64>,
    /// Warm-up collisions (overrides the scene's).
    #[arg(long)]
    pub warmup: Option<u64>,
    /// Overwrite outputs that already exist.
    #[arg(long)]
    pub force: bool,
    /// Continue the run saved in this checkpoint (bit-identical to a run that never stopped).
    #[arg(long, conflicts_with_all = ["scene", "seed", "warmup", "task", "shard"])]
    pub resume: Option<PathBuf>,
    /// Wall seconds between checkpoints (OUT/checkpoint.edmd; also written at Ctrl-C and at the end).
    #[arg(long, default_value_t = 600.0)]
    pub checkpoint_every: f64,
    /// Write no checkpoint.
    #[arg(long)]
    pub no_checkpoint: bool,
    /// Extended XYZ frames (OVITO) every this much simulated time, into OUT/frames.xyz.
    #[arg(long)]
    pub xyz_every: Option<f64>,
    /// Sweep task to run (default: $SLURM_ARRAY_TASK_ID).
    #[arg(long, conflicts_with = "shard")]
    pub task: Option<usize>,
    /// Run every n-th task of a sweep starting at m (0 ≤ m < n), one after the other.
    #[arg(long)]
    pub shard: Option<String>,
    /// Seconds between progress log lines when stderr is not a terminal.
    #[arg(long, default_value_t = 60.0)]
    pub log_every: f64,
}

/// Progress of a run: an indicatif bar on a terminal, `tracing` log lines otherwise.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    label: String,
    total: u64,
    start: Instant,
    last: Instant,
    every: f64,
    /// Collisions at the first report (a resumed run starts above zero).
    first: Option<u64>,
}

impl Progress {
    pub fn new(label: &str, total: u64, every: f64, allow_bar: bool) -> Self {
        let bar = (allow_bar && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(total);
            // A run that ends by time or temperature has no collision total.
            let template = if total == 0 {
                "{msg} {pos} collisions  {per_sec}"
            } else {
                "{msg} {bar:40} {pos}/{len} collisions  {per_sec}  eta {eta}"
            };
            b.set_style(
                indicatif::ProgressStyle::with_template(template).expect("static template"),
            );
            b.set_message(label.to_string());
            b
        });
        Progress {
            bar,
            label: label.into(),
            total,
            start: Instant::now(),
            last: Instant::now(),
            every,
            first: None,
        }
    }

    pub fn update(&mut self, done: u64) {
        if self.first.is_none() {
            // The first call comes 2^16 events into the segment; close enough to its start.
            self.first = Some(done);
            self.start = Instant::now();
        }
        if let Some(b) = &self.bar {
            b.set_position(done);
            return;
        }
        if self.last.elapsed().as_secs_f64() < self.every {
            return;
        }
        self.last = Instant::now();
        let secs = self.start.elapsed().as_secs_f64();
        let first = self.first.unwrap_or(0);
        let rate = done.saturating_sub(first) as f64 / secs.max(1e-9);
        if self.total == 0 {
            tracing::info!("{}: {done} collisions, {rate:.3e} collisions/s", self.label);
            return;
        }
        let left = if rate > 0.0 {
            format!(
                "about {:.0} s left",
                self.total.saturating_sub(done) as f64 / rate
            )
        } else {
            "time left not known yet".to_string()
        };
        tracing::info!(
            "{}: {done}/{} collisions ({:.1} %), {rate:.3e} collisions/s, {left}",
            self.label,
            self.total,
            100.0 * done as f64 / self.total.max(1) as f64
        );
    }

    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

fn interrupt_flag() -> Arc<AtomicBool> {
    let f = Arc::new(AtomicBool::new(false));
    let g = f.clone();
    let _ = ctrlc::set_handler(move || g.store(true, Ordering::Relaxed));
    f
}

fn usage(e: impl std::fmt::Display) -> ExitError {
    ExitError::Usage(e.to_string())
}

pub fn cmd_run(a: RunArgs) -> Result<(), ExitError> {
    if a.checkpoint_every.is_nan() || a.checkpoint_every < 0.0 {
        return Err(usage(format!(
            "--checkpoint-every: must be a number of seconds ≥ 0, got {}",
            a.checkpoint_every
        )));
    }
    if let Some(x) = a.xyz_every
        && !(x.is_finite() && x > 0.0)
    {
        return Err(usage(format!(
            "--xyz-every: must be a simulated time > 0, got {x}"
        )));
    }
    if let Some(ck) = &a.resume {
        return resume(&a, ck);
    }
    let path = a
        .scene
        .clone()
        .expect("clap requires a scene without --resume");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| usage(format!("{}: cannot read: {e}", path.display())))?;
    if is_sweep(&text) {
        return run_sweep_tasks(&a, &path);
    }
    if a.task.is_some() || a.shard.is_some() {
        return Err(usage(format!(
            "{} is a scene, not a sweep file: --task and --shard apply to sweeps (a file with a [sweep] table)",
            path.display()
        )));
    }
    let scene = crate::load_scene(&path)?;
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out"));
    crate::prepare_out(&out, a.force).map_err(|e| ExitError::Usage(format!("{e:#}")))?;
    let opts = RunOptions {
        seed: a.seed,
        collisions: a.collisions,
        warmup: a.warmup,
    };
    let ck = Checkpointing {
        write: (!a.no_checkpoint).then(|| out.join("checkpoint.edmd")),
        every_seconds: a.checkpoint_every,
        scene_text: text,
        resume: None,
    };
    execute(&scene, opts, &ck, &out, &a)
}

fn execute(
    scene: &Scene,
    opts: RunOptions,
    ck: &Checkpointing,
    out: &Path,
    a: &RunArgs,
) -> Result<(), ExitError> {
    let interrupted = interrupt_flag();
    // The collision total the progress shows; 0 when the run ends otherwise (time,
    // temperature) and only a collisions-per-particle stop bounds it.
    let total = {
        let full = opts
            .warmup
            .unwrap_or(scene.warmup_collisions)
            .saturating_add(opts.collisions.unwrap_or(scene.collisions));
        let per_particle = scene
            .stop_collisions_per_particle
            .map(|c| (c * scene.n() as f64 / 2.0).ceil() as u64);
        let t = per_particle.map_or(full, |c| c.min(full));
        if t == u64::MAX { 0 } else { t }
    };
    let mut prog = Progress::new(&scene.name, total, a.log_every, true);
    let mut cb = |c: u64| prog.update(c);
    let mut ctl = Control {
        interrupt: Some(&interrupted),
        progress: Some(&mut cb),
    };
    let xyz = a.xyz_every.map(|dt| (out.join("frames.xyz"), dt));
    let result = granular_edmd::run::run_scene_full(scene, opts, &mut ctl, ck, xyz.as_ref())
        .map_err(|e| ExitError::Failure(e.into()))?;
    prog.finish();
    write_outputs(out, scene, &result)
        .map_err(|e| ExitError::Failure(anyhow::Error::new(e).context("writing outputs")))?;
    let s = &result.summary;
    if s.stop_reason == StopReason::Interrupted {
        eprintln!(
            "interrupted after {} collisions; the outputs in {} cover the run up to then{}",
            s.collisions,
            out.display(),
            if ck.write.is_some() {
                format!(
                    "; continue it with `edmd run --resume {}`",
                    out.join("checkpoint.edmd").display()
                )
            } else {
                String::new()
            }
        );
    }
    println!(
        "{}: {} collisions, {} events in {:.2} s ({:.3e} collisions/s, {:.3e} events/s); ended by {}; energy budget residual {:.2e}; outputs in {}",
        s.scene,
        s.collisions,
        s.events,
        s.wall_seconds,
        s.collisions_per_second,
        s.events_per_second,
        stop_words(s),
        s.energy.relative_residual,
        out.display()
    );
    if s.wall_seconds > 1.0 && s.sampling_seconds > 0.5 * s.wall_seconds {
        eprintln!(
            "warning: taking the {} samples cost {:.1} s of the run's {:.1} s, more than the collisions; sample less often: raise {}{}",
            s.timeseries_rows,
            s.sampling_seconds,
            s.wall_seconds,
            s.schedule.key(),
            if s.schedule.in_collisions() {
                " (more collisions per particle between samples)"
            } else {
                ", or sample in collision units with run.sample_every_collisions"
            }
        );
    }
    Ok(())
}

fn resume(a: &RunArgs, path: &Path) -> Result<(), ExitError> {
    let (header, body) = granular_edmd::io::checkpoint::read_file(path).map_err(usage)?;
    let scene = Scene::from_toml(&header.scene_text, &header.scene)
        .map_err(|e| usage(format!("{}: the scene stored in it: {e}", path.display())))?;
    if let Some(c) = a.collisions
        && header.warmup_collisions + c < header.collisions_done
    {
        return Err(usage(format!(
            "--collisions {c}: the checkpoint already has {} collisions ({} of them warm-up)",
            header.collisions_done, header.warmup_collisions
        )));
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| path.parent().unwrap_or(Path::new(".")).to_path_buf());
    std::fs::create_dir_all(&out).map_err(|e| usage(format!("{}: {e}", out.display())))?;
    eprintln!(
        "resuming {} (seed {}) at {} collisions, time {:.6e}, written by edmd {} at commit {}",
        header.scene,
        header.seed,
        header.collisions_done,
        header.sim_time,
        header.version,
        header.commit
    );
    let opts = RunOptions {
        seed: Some(header.seed),
        collisions: Some(a.collisions.unwrap_or(header.collisions)),
        warmup: Some(header.warmup_collisions),
    };
    let ck = Checkpointing {
        write: (!a.no_checkpoint).then(|| out.join("checkpoint.edmd")),
        every_seconds: a.checkpoint_every,
        scene_text: header.scene_text.clone(),
        resume: Some((header, body)),
    };
    execute(&scene, opts, &ck, &out, a)
}

fn load_sweep(path: &Path) -> Result<Sweep, ExitError> {
    Sweep::from_file(path).map_err(|e| usage(format!("{}: {e}", path.display())))
}

fn sweep_root(a: &Option<PathBuf>, sw: &Sweep) -> PathBuf {
    a.clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&sw.name))
}

fn run_sweep_tasks(a: &RunArgs, path: &Path) -> Result<(), ExitError> {
    if a.seed.is_some() || a.collisions.is_some() || a.warmup.is_some() || a.xyz_every.is_some() {
        return Err(usage(
            "--seed, --collisions, --warmup and --xyz-every do not apply to sweep tasks: seeds come from the sweep's base_seed, lengths from its scenes and grid",
        ));
    }
    let sw = load_sweep(path)?;
    let tasks = sw.tasks();
    let chosen: Vec<usize> = if let Some(s) = &a.shard {
        let (m, n) = parse_shard(s).map_err(usage)?;
        (m..tasks.len()).step_by(n).collect()
    } else {
        let k = match a.task {
            Some(k) => k,
            None => match std::env::var("SLURM_ARRAY_TASK_ID") {
                Ok(v) => v.trim().parse().map_err(|_| {
                    usage(format!("SLURM_ARRAY_TASK_ID = `{v}` is not a task index"))
                })?,
                Err(_) => {
                    return Err(usage(format!(
                        "{} is a sweep of {} tasks: say --task N (0 to {}), --shard m/n, or set SLURM_ARRAY_TASK_ID; `edmd sweep run` runs them all",
                        path.display(),
                        tasks.len(),
                        tasks.len() - 1
                    )));
                }
            },
        };
        if k >= tasks.len() {
            return Err(usage(granular_edmd::sweep::SweepError::NoTask(
                k,
                tasks.len(),
            )));
        }
        vec![k]
    };
    let root = sweep_root(&a.out, &sw);
    std::fs::create_dir_all(&root).map_err(|e| usage(format!("{}: {e}", root.display())))?;
    let flag = interrupt_flag();
    for k in chosen {
        let t = &tasks[k];
        let started = Instant::now();
        let mut prog = Progress::new(
            &format!("{} task {k}", sw.name),
            task_total(&sw, t),
            a.log_every,
            true,
        );
        let mut cb = |c: u64| prog.update(c);
        let mut ctl = Control {
            interrupt: Some(&flag),
            progress: Some(&mut cb),
        };
        let outcome = run_task(&sw, t, &root, &mut ctl, a.checkpoint_every)
            .map_err(|e| ExitError::Failure(anyhow!(e)))?;
        report_task(&sw, t.task, outcome, started);
        if outcome == TaskOutcome::Interrupted {
            return Err(ExitError::Failure(anyhow!(
                "interrupted in task {k}; run the same command again to resume it"
            )));
        }
    }
    Ok(())
}

/// Collisions a task will run (warm-up and production), for its progress display.
fn task_total(sw: &Sweep, t: &granular_edmd::sweep::Task) -> u64 {
    sw.task_scene(t)
        .map(|(s, _)| s.warmup_collisions + s.collisions)
        .unwrap_or(0)
}

fn report_task(sw: &Sweep, k: usize, outcome: TaskOutcome, started: Instant) {
    let what = match outcome {
        TaskOutcome::Skipped => "already done, skipped",
        TaskOutcome::Done => "done",
        TaskOutcome::Resumed => "resumed from its checkpoint and done",
        TaskOutcome::Interrupted => "interrupted (checkpoint written)",
        TaskOutcome::Busy => "being run by another process, left to it",
    };
    tracing::info!(
        "{} task {k} (of {}): {what} in {:.1} s",
        sw.name,
        sw.len(),
        started.elapsed().as_secs_f64()
    );
}

/// `edmd sweep …`
#[derive(clap::Subcommand)]
pub enum SweepCmd {
    /// Expand a sweep file into its task list (CSV: task, scene, parameters, replica, seed, hash).
    Plan {
        /// Sweep file.
        sweep: PathBuf,
        /// Write the CSV here instead of standard output.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Run every task of a sweep, K at a time; finished tasks are skipped, interrupted ones resumed.
    Run {
        /// Sweep file.
        sweep: PathBuf,
        /// Tasks in parallel.
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Root of the task folders (default out/NAME, NAME the sweep's name).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Wall seconds between checkpoints of each task.
        #[arg(long, default_value_t = 600.0)]
        checkpoint_every: f64,
        /// Seconds between progress log lines of each task.
        #[arg(long, default_value_t = 60.0)]
        log_every: f64,
    },
}

pub fn cmd_sweep(c: SweepCmd) -> Result<(), ExitError> {
    match c {
        SweepCmd::Plan { sweep, csv } => {
            let sw = load_sweep(&sweep)?;
            let bytes = sw.plan_csv();
            match csv {
                Some(p) => granular_edmd::io::output::write_atomic(&p, &bytes)
                    .map_err(|e| ExitError::Failure(e.into()))?,
                None => {
                    use std::io::Write;
                    std::io::stdout()
                        .write_all(&bytes)
                        .map_err(|e| ExitError::Failure(e.into()))?;
                }
            }
            Ok(())
        }
        SweepCmd::Run {
            sweep,
            jobs,
            out,
            checkpoint_every,
            log_every,
        } => {
            if jobs == 0 {
                return Err(usage("--jobs: must be at least 1"));
            }
            let sw = load_sweep(&sweep)?;
            let root = sweep_root(&out, &sw);
            std::fs::create_dir_all(&root)
                .map_err(|e| usage(format!("{}: {e}", root.display())))?;
            let tasks = sw.tasks();
            let flag = interrupt_flag();
            let results = crate::parallel(&tasks, jobs, |k, t| {
                if flag.load(Ordering::Relaxed) {
                    return None;
                }
                let started = Instant::now();
                // Log lines only: several tasks share the terminal.
                let mut prog = Progress::new(
                    &format!("{} task {k}", sw.name),
                    task_total(&sw, t),
                    log_every,
                    false,
                );
                let mut cb = |c: u64| prog.update(c);
                let mut ctl = Control {
                    interrupt: Some(&flag),
                    progress: Some(&mut cb),
                };
                let r = run_task(&sw, t, &root, &mut ctl, checkpoint_every);
                match &r {
                    Ok(o) => report_task(&sw, k, *o, started),
                    Err(e) => tracing::error!("{e}"),
                }
                Some(r)
            });
            let interrupted = results
                .iter()
                .any(|r| matches!(r, None | Some(Ok(TaskOutcome::Interrupted))));
            let failures: Vec<_> = results
                .into_iter()
                .flatten()
                .filter_map(Result::err)
                .collect();
            if !failures.is_empty() {
                return Err(ExitError::Failure(anyhow!(
                    "{} of {} tasks failed (first: {})",
                    failures.len(),
                    tasks.len(),
                    failures[0]
                )));
            }
            if interrupted || flag.load(Ordering::Relaxed) {
                return Err(ExitError::Failure(anyhow!(
                    "interrupted; run the same command again to resume"
                )));
            }
            println!(
                "{}: {} tasks in {}; merge them with `edmd merge {}`",
                sw.name,
                tasks.len(),
                root.display(),
                root.display()
            );
            Ok(())
        }
    }
}

pub fn cmd_merge(
    root: &Path,
    out: Option<&Path>,
    report: Option<&Path>,
    figures: &[String],
) -> Result<(), ExitError> {
    let out = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| root.join("merged"));
    let rep = granular_edmd::sweep::merge(root, &out).map_err(usage)?;
    println!(
        "merged {} tasks{} into {}",
        rep.tasks,
        if rep.partial > 0 {
            format!(" ({} unfinished left out)", rep.partial)
        } else {
            String::new()
        },
        rep.files
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    if let Some(rep) = report {
        let body = sweep_report(root, &out, figures).map_err(usage)?;
        crate::update_report(rep, "sweep", &body).map_err(ExitError::Failure)?;
        println!("sweep section of {} updated", rep.display());
    }
    Ok(())
}

/// The sweep section of REPORT.md: one row per task from the merged summary and
/// temperatures, the commits the tasks ran on, and the figures with their commands.
fn sweep_report(root: &Path, merged: &Path, figures: &[String]) -> Result<String, String> {
    let read = |f: &str| -> Result<Vec<csv::StringRecord>, String> {
        let p = merged.join(f);
        let mut r = csv::Reader::from_path(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        r.records()
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}: {e}", p.display()))
    };
    let head = |f: &str| -> Result<Vec<String>, String> {
        let p = merged.join(f);
        let mut r = csv::Reader::from_path(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        Ok(r.headers()
            .map_err(|e| e.to_string())?
            .iter()
            .map(String::from)
            .collect())
    };
    let sh = head("summary.csv")?;
    let col = |name: &str| {
        sh.iter()
            .position(|h| h == name)
            .ok_or(format!("no column {name}"))
    };
    let rows = read("summary.csv")?;
    let temps = read("temperatures.csv")?;
    let th = head("temperatures.csv")?;
    let (t_task, t_sp, t_t, t_se) = (
        th.iter().position(|h| h == "task").unwrap_or(0),
        th.iter().position(|h| h == "species").unwrap_or(0),
        th.iter().position(|h| h == "temperature").unwrap_or(0),
        th.iter().position(|h| h == "temperature_se").unwrap_or(0),
    );
    let temp = |task: &str, sp: &str| {
        temps
            .iter()
            .find(|r| &r[t_task] == task && &r[t_sp] == sp)
            .map(|r| {
                let t: f64 = r[t_t].parse().unwrap_or(f64::NAN);
                let se: f64 = r[t_se].parse().unwrap_or(f64::NAN);
                format!("{t:.4} ± {se:.4}")
            })
            .unwrap_or_default()
    };
    let (c_task, c_scene, c_rep, c_seed) =
        (col("task")?, col("scene")?, col("replica")?, col("seed")?);
    let (c_col, c_wall, c_cps, c_res, c_seg, c_clu, c_commit) = (
        col("collisions")?,
        col("wall_seconds")?,
        col("collisions_per_second")?,
        col("energy_relative_residual")?,
        col("segregation")?,
        col("clustering")?,
        col("commit")?,
    );
    let num = |r: &csv::StringRecord, c: usize| r[c].parse::<f64>().unwrap_or(f64::NAN);
    let mut s = String::from("## A sweep: the paper's nine cases, two seeds each\n\n");
    s.push_str(
        "Run with `edmd sweep run scenes/sweeps/paper.toml --jobs 2` (the same tasks run \
         unchanged as a Slurm array, `scenes/sweeps/paper.slurm`, or through GNU parallel; \
         README.md), merged with `edmd merge out/paper`, figures by `edmd plot` from the merged \
         profiles.\n\n",
    );
    s.push_str(&format!(
        "{} tasks from `{}` (merged CSVs in `{}`). One row per task: T of each species is \
         the time average over the production samples with its block SE; S is the \
         segregation measure of the paper section (Fourier modes 1–2 of ρ_L/ρ_S).\n\n",
        rows.len(),
        root.display(),
        merged.display()
    ));
    s.push_str("| task | scene | replica | seed | collisions | wall s | collisions/s | energy residual | T small | T large | S | clustering |
|---|---|---|---|---|---|---|---|---|---|---|---|
");
    let mut wall = 0.0;
    let mut commits = std::collections::BTreeSet::new();
    for r in &rows {
        wall += num(r, c_wall);
        commits.insert(r[c_commit].to_string());
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.1} | {:.3e} | {:.1e} | {} | {} | {:.3} | {:.3} |
",
            &r[c_task],
            &r[c_scene],
            &r[c_rep],
            &r[c_seed],
            &r[c_col],
            num(r, c_wall),
            num(r, c_cps),
            num(r, c_res),
            temp(&r[c_task], "small"),
            temp(&r[c_task], "large"),
            num(r, c_seg),
            num(r, c_clu),
        ));
    }
    s.push_str(&format!(
        "
CPU time of all tasks: {wall:.0} s. The tasks ran on commit(s) {}.
",
        commits
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    for f in figures {
        let (path, cmd) = f
            .split_once('=')
            .ok_or(format!("--figure `{f}`: expected PATH=COMMAND"))?;
        s.push_str(&format!(
            "
![{path}]({path})

*Made by `{cmd}`.*
"
        ));
    }
    s.push_str(&format!(
        "
{}
",
        crate::provenance_line(&format!("edmd merge {} --report", root.display()))
    ));
    Ok(s)
}

/// What ended a run, in words for the one-line report.
fn stop_words(s: &granular_edmd::run::RunSummary) -> String {
    match s.stop_reason {
        StopReason::Collisions => "the collision count".into(),
        StopReason::CollisionsPerParticle => {
            "the collisions per particle (run.stop_collisions_per_particle)".into()
        }
        StopReason::Time => format!("the time (run.stop_time), t = {:.6e}", s.sim_time),
        StopReason::Temperature => "the temperature (run.stop_temperature)".into(),
        StopReason::Interrupted => "an interrupt".into(),
        StopReason::NoEvents => "no events left".into(),
        StopReason::NoCollisions => "no collisions for a long time".into(),
        StopReason::Observer => "an observer".into(),
    }
}

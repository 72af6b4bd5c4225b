//! `edmd`: command-line front end of granular-edmd.

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use granular_edmd::core::engine::Control;
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{RunOptions, run_scene};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

mod accuracycmd;
mod benchcmd;
mod goldencmd;
mod plotcmd;
mod reportcmd;
mod runcmd;
mod theorycmd;
mod validatecmd;

use benchcmd::cmd_bench;
use goldencmd::cmd_golden;
use reportcmd::cmd_report;
use validatecmd::cmd_validate;

/// Log lines (`tracing`) on stderr: plain text without colours when stderr is not a
/// terminal (batch jobs); the level from `EDMD_LOG` (error, warn, info, debug; default info).
fn init_logging() {
    let level = match std::env::var("EDMD_LOG").as_deref() {
        Ok("error") => tracing::Level::ERROR,
        Ok("warn") => tracing::Level::WARN,
        Ok("debug") => tracing::Level::DEBUG,
        _ => tracing::Level::INFO,
    };
    let _ = tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .with_max_level(level)
        .with_target(false)
        .try_init();
}

#[derive(Parser)]
#[command(
    name = "edmd",
    version,
    about = "Event-driven simulation of granular hard disks"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a scene (or tasks of a sweep, or resume a checkpoint) and write summary.json,
    /// profiles.csv, profiles.json, species.csv, snapshot.svg and a checkpoint.
    Run(runcmd::RunArgs),
    /// Sweeps: expand a grid into tasks, run them.
    Sweep {
        #[command(subcommand)]
        cmd: runcmd::SweepCmd,
    },
    /// Collect a sweep's task folders into one CSV per observable.
    Merge {
        /// Root of the task folders.
        root: PathBuf,
        /// Folder for the merged CSVs (default ROOT/merged).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write a table of the tasks into this report (REPORT.md if no file is given;
        /// the part between the sweep markers).
        #[arg(long, num_args = 0..=1, default_missing_value = "REPORT.md")]
        report: Option<PathBuf>,
        /// Figures (made by `edmd plot`) to show in the report section, as PATH=COMMAND.
        #[arg(long)]
        figure: Vec<String>,
    },
    /// Plot profiles (profiles.csv of runs, or a merged profiles.csv) like the paper's figures, time series (timeseries.csv) against collisions per particle, or one observer file: rdf.csv as g(r), velocities.csv as f(c) against the Maxwellian, msd.csv as the MSD with D(t)/D_E.
    Plot(plotcmd::PlotArgs),
    /// Kinetic theory of a scene's steady profiles between its bath lines (one species, or
    /// the paper's two; spheres: one species between bath planes): profiles.csv in a
    /// run's columns and theory.json into out/theory/NAME.
    Theory(theorycmd::TheoryArgs),
    /// What accuracy costs in time: error and SE against run length, slices, sampling, checker, TC.
    Accuracy(accuracycmd::AccuracyArgs),
    /// Golden profiles of the paper's nine cases: rebuild them, or check fresh runs against them.
    Golden {
        /// Rebuild the golden files (long: tens of minutes), into out/golden (with
        /// --report: into the folder of the golden files).
        #[arg(long, conflicts_with = "check")]
        regenerate: bool,
        /// With --regenerate: replace the committed golden files (--dir).
        #[arg(long, requires = "regenerate")]
        report: bool,
        /// Compare fresh runs (other seeds) with golden/*.json.
        #[arg(long)]
        check: bool,
        /// Production collisions per case (default: 120e6 regenerate, 20e6 check).
        #[arg(long)]
        collisions: Option<u64>,
        /// Warm-up collisions per case (default: each scene's run.warmup_collisions).
        #[arg(long)]
        warmup: Option<u64>,
        /// Parallel runs.
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Only these cases (comma separated scene stems).
        #[arg(long, value_delimiter = ',')]
        cases: Vec<String>,
        /// Folder of the golden files.
        #[arg(long, default_value = "golden")]
        dir: PathBuf,
    },
    /// Run the validation suite: raw results, plots and a report section into out/validate/
    /// (with --report: validation/ and the validation section of REPORT.md).
    Validate {
        /// Shortened runs (as in `cargo test`).
        #[arg(long)]
        quick: bool,
        /// Run only these check groups (comma-separated: equilibrium, structure,
        /// cooling, transients, baths, long-run, walls, rough, sizes, shear, kinetic, spheres,
        /// rough-spheres); not with
        /// --report, whose section holds every group.
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// Folder for the raw results and plots (default out/validate; with --report, validation).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Update the validation section of this report (REPORT.md if no file is given);
        /// without it the section goes to report.md in the output folder.
        #[arg(long, num_args = 0..=1, default_missing_value = "REPORT.md")]
        report: Option<PathBuf>,
        /// Check groups run side by side (each group's runs are seeded on their own, so
        /// the results do not depend on it).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
    },
    /// Figures 1–3, the segregation table and the paper's claims from golden/*.json, into
    /// out/report/ (with --report: figures/ and REPORT.md).
    Report {
        /// Folder of the golden files.
        #[arg(long, default_value = "golden")]
        golden: PathBuf,
        /// Folder for the figures (default out/report; with --report, figures).
        #[arg(long)]
        figures: Option<PathBuf>,
        /// Update the paper and main-job sections of this report (REPORT.md if no file is
        /// given); without it they go to report.md in the figures folder.
        #[arg(long, num_args = 0..=1, default_missing_value = "REPORT.md")]
        report: Option<PathBuf>,
        /// Warm-up collisions of the Fig. 1 snapshot runs.
        #[arg(long, default_value_t = 3_000_000)]
        snapshot_collisions: u64,
        /// Production collisions of the main-job run (default: the scene's).
        #[arg(long)]
        run_collisions: Option<u64>,
    },
    /// Events per second: a scene, or the standard systems (the performance targets) and the cost of each effect.
    Bench {
        /// A scene to time instead of the standard systems.
        scene: Option<PathBuf>,
        /// Replace the scene's particle counts by this total (equal disks only).
        #[arg(long)]
        n: Option<usize>,
        /// Timed collisions (scene mode).
        #[arg(long, default_value_t = 5_000_000)]
        collisions: u64,
        /// Largest N of the standard systems.
        #[arg(long, default_value_t = 1_000_000)]
        max_n: usize,
        /// Time only the standard systems of equal spheres (no effect table; not with
        /// --report or a scene).
        #[arg(long)]
        spheres: bool,
        /// Scale of the timed collisions of the standard systems.
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// Interleaved rounds of the standard systems and of the effect table (the median
        /// round by CPU rate is reported, with every round's rate).
        #[arg(long, default_value_t = 3)]
        rounds: usize,
        /// The scene's cells (scene mode): auto (the scene's run.grid), one (one grid sized
        /// by the largest contact distance) or two (a mixture's two-level grid wherever the
        /// radii allow it).
        #[arg(long)]
        grid: Option<String>,
        /// JSON output (default out/bench/bench.json; with --report, validation/bench.json).
        #[arg(long)]
        json: Option<PathBuf>,
        /// Update the performance section of this report (REPORT.md if no file is given;
        /// standard mode only); without it the section goes to report.md beside the JSON.
        #[arg(long, num_args = 0..=1, default_missing_value = "REPORT.md")]
        report: Option<PathBuf>,
    },
    /// Validate a scene file and print what it compiles to (or a sweep file and its tasks).
    Check {
        /// Scene file (TOML).
        scene: PathBuf,
    },
}

fn prepare_out(dir: &Path, force: bool) -> Result<()> {
    if dir.join("summary.json").exists() && !force {
        bail!(
            "{} already holds a run (summary.json exists); use --force to overwrite it or choose another --out",
            dir.display()
        );
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output folder {}", dir.display()))?;
    let probe = dir.join(".edmd-write-test");
    std::fs::write(&probe, b"")
        .with_context(|| format!("output folder {} is not writable", dir.display()))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

/// `edmd check`: a scene (what it compiles to) or a sweep (its tasks, each validated).
fn cmd_check(path: &Path) -> Result<(), ExitError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ExitError::Usage(format!("{}: cannot read: {e}", path.display())))?;
    if granular_edmd::sweep::is_sweep(&text) {
        let sw = granular_edmd::sweep::Sweep::from_file(path)
            .map_err(|e| ExitError::Usage(format!("{}: {e}", path.display())))?;
        println!(
            "sweep {}: {} tasks ({} scenes × {} × {} replicas), base seed {}; every task's scene is valid",
            sw.name,
            sw.len(),
            sw.scenes.len(),
            if sw.grid.is_empty() {
                "no grid".to_string()
            } else {
                sw.grid
                    .iter()
                    .map(|(k, v)| format!("{} {k}", v.len()))
                    .collect::<Vec<_>>()
                    .join(" × ")
            },
            sw.replicas,
            sw.base_seed
        );
        return Ok(());
    }
    let s = load_scene(path)?;
    let (what, fraction) = if s.dimension == 3 {
        ("spheres", "volume")
    } else {
        ("disks", "area")
    };
    println!(
        "{}: {} {what}, {fraction} fraction {:.4}, effects: {}",
        s.name,
        s.n(),
        s.packing_fraction(),
        granular_edmd::run::effect_names(&s).join(", ")
    );
    let (cells, coarse) =
        granular_edmd::run::grid_plan(&s).map_err(|e| ExitError::Failure(e.into()))?;
    let grid = cells
        .iter()
        .map(|c| c.to_string())
        .collect::<Vec<_>>()
        .join("×");
    match coarse {
        None => println!("cells: one grid of {grid}"),
        Some(c) => println!(
            "cells: two levels, {}×{} coarse cells for pairs with a particle of radius above {}, {}×{} fine ones for the rest",
            c.cells[0], c.cells[1], c.split_radius, cells[0], cells[1]
        ),
    }
    Ok(())
}

fn load_scene(path: &Path) -> Result<Scene, ExitError> {
    Scene::from_file(path).map_err(|e| ExitError::Usage(format!("{}: {e}", path.display())))
}

enum ExitError {
    Usage(String),
    Failure(anyhow::Error),
}

impl From<anyhow::Error> for ExitError {
    fn from(e: anyhow::Error) -> Self {
        ExitError::Failure(e)
    }
}

fn main() {
    let cli = Cli::parse();
    init_logging();
    let res = match cli.cmd {
        Cmd::Run(a) => runcmd::cmd_run(a),
        Cmd::Sweep { cmd } => runcmd::cmd_sweep(cmd),
        Cmd::Merge {
            root,
            out,
            report,
            figure,
        } => runcmd::cmd_merge(&root, out.as_deref(), report.as_deref(), &figure),
        Cmd::Plot(a) => plotcmd::cmd_plot(a),
        Cmd::Theory(a) => theorycmd::cmd_theory(a).map_err(ExitError::from),
        Cmd::Accuracy(a) => accuracycmd::cmd_accuracy(a),
        Cmd::Golden {
            regenerate,
            report,
            check,
            collisions,
            warmup,
            jobs,
            cases,
            dir,
        } => {
            let out = if report {
                dir.clone()
            } else {
                Path::new("out").join("golden")
            };
            cmd_golden(
                regenerate,
                check,
                (collisions, warmup),
                jobs,
                cases,
                &dir,
                &out,
            )
        }
        Cmd::Validate {
            quick,
            only,
            out,
            report,
            jobs,
        } => {
            let committed = report.is_some();
            let out = out_dir(out, committed, "validation", "validate");
            let report = report_path(report, &out);
            cmd_validate(quick, &only, &out, &report, committed, jobs)
        }
        Cmd::Bench {
            scene,
            n,
            collisions,
            max_n,
            spheres,
            scale,
            rounds,
            grid,
            json,
            report,
        } => {
            let committed = report.is_some();
            let json = json.unwrap_or_else(|| {
                out_dir(None, committed, "validation", "bench").join("bench.json")
            });
            let report = report_path(report, json.parent().unwrap_or(Path::new("")));
            cmd_bench(
                scene.as_deref(),
                n,
                collisions,
                max_n,
                spheres,
                scale,
                rounds,
                grid.as_deref(),
                &json,
                &report,
                committed,
            )
        }
        Cmd::Report {
            golden,
            figures,
            report,
            snapshot_collisions,
            run_collisions,
        } => {
            let committed = report.is_some();
            let figures = out_dir(figures, committed, "figures", "report");
            let report = report_path(report, &figures);
            cmd_report(
                &golden,
                &figures,
                &report,
                (snapshot_collisions, run_collisions),
                committed,
            )
        }
        Cmd::Check { scene } => cmd_check(&scene),
    };
    match res {
        Ok(()) => {}
        Err(ExitError::Usage(m)) => {
            eprintln!("error: {m}");
            std::process::exit(2);
        }
        Err(ExitError::Failure(e)) => {
            eprintln!("error: {e:#}");
            std::process::exit(1);
        }
    }
}

/// Runs `f` on every item, `jobs` at a time on scoped threads; results in item order.
fn parallel<I: Sync, T: Send>(
    items: &[I],
    jobs: usize,
    f: impl Fn(usize, &I) -> T + Sync,
) -> Vec<T> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1) {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= items.len() {
                        break;
                    }
                    let r = f(k, &items[k]);
                    results.lock().expect("no poisoned lock").push((k, r));
                }
            });
        }
    });
    let mut r = results.into_inner().expect("no poisoned lock");
    r.sort_by_key(|x| x.0);
    r.into_iter().map(|x| x.1).collect()
}

/// Replaces the text between `<!-- NAME:begin -->` and `<!-- NAME:end -->` in `report`
/// (appending the section if absent), atomically.
fn update_report(report: &Path, name: &str, body: &str) -> Result<()> {
    let begin = format!("<!-- {name}:begin -->");
    let end = format!("<!-- {name}:end -->");
    let old =
        std::fs::read_to_string(report).unwrap_or_else(|_| "# granular-edmd report\n\n".into());
    let section = format!("{begin}\n{body}\n{end}");
    let new = match (old.find(&begin), old.find(&end)) {
        (Some(a), Some(b)) if b > a => format!("{}{}{}", &old[..a], section, &old[b + end.len()..]),
        _ => format!("{}\n{}\n", old.trim_end(), section),
    };
    granular_edmd::io::output::write_atomic(report, new.as_bytes())?;
    Ok(())
}

/// Where a command writes its files: `--out` if given; with `--report` the committed
/// folder the report cites (`committed`); otherwise `out/<command>`, so that a command
/// run on a clone leaves every tracked file as it was.
fn out_dir(out: Option<PathBuf>, report: bool, committed: &str, command: &str) -> PathBuf {
    out.unwrap_or_else(|| {
        if report {
            PathBuf::from(committed)
        } else {
            Path::new("out").join(command)
        }
    })
}

/// The report a command writes its section into: the one `--report` names, otherwise
/// `report.md` in the command's output folder.
fn report_path(report: Option<PathBuf>, out: &Path) -> PathBuf {
    report.unwrap_or_else(|| out.join("report.md"))
}

/// `target` as a link from a file in `report`'s folder (both relative to the same
/// working folder, or `target` absolute).
fn link(report: &Path, target: &Path) -> String {
    use std::path::Component;
    let base = report.parent().unwrap_or(Path::new(""));
    if target.is_absolute() || base.is_absolute() {
        return target.display().to_string();
    }
    let norm = |p: &Path| -> Vec<std::ffi::OsString> {
        p.components()
            .filter(|c| !matches!(c, Component::CurDir))
            .map(|c| c.as_os_str().to_os_string())
            .collect()
    };
    let (b, t) = (norm(base), norm(target));
    if b.iter().any(|c| c == "..") {
        return target.display().to_string();
    }
    let common = b.iter().zip(&t).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out.display().to_string()
}

fn provenance_line(cmd: &str) -> String {
    format!(
        "Made by `{cmd}` with edmd {} at commit `{}`.",
        granular_edmd::run::VERSION,
        granular_edmd::run::COMMIT
    )
}

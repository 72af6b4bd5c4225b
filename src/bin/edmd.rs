//! `edmd`: command-line front end of granular-edmd.

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use granular_edmd::engine::{Control, StopReason};
use granular_edmd::output::write_outputs;
use granular_edmd::run::{RunOptions, run_scene};
use granular_edmd::scene::Scene;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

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
    /// Run a scene and write summary.json, profiles.csv and snapshot.svg.
    Run {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Seed (overrides the scene's).
        #[arg(long)]
        seed: Option<u64>,
        /// Production collisions (overrides the scene's).
        #[arg(long)]
        collisions: Option<u64>,
        /// Warm-up collisions (overrides the scene's).
        #[arg(long)]
        warmup: Option<u64>,
        /// Overwrite outputs that already exist.
        #[arg(long)]
        force: bool,
    },
    /// Validate a scene file and print what it compiles to.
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
    let res = match cli.cmd {
        Cmd::Run {
            scene,
            out,
            seed,
            collisions,
            warmup,
            force,
        } => cmd_run(&scene, &out, seed, collisions, warmup, force),
        Cmd::Check { scene } => load_scene(&scene).map(|s| {
            println!(
                "{}: {} disks, area fraction {:.4}, effects: {}",
                s.name,
                s.n(),
                s.area_fraction(),
                granular_edmd::run::effect_names(&s).join(", ")
            );
        }),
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

fn cmd_run(
    scene_path: &Path,
    out: &Path,
    seed: Option<u64>,
    collisions: Option<u64>,
    warmup: Option<u64>,
    force: bool,
) -> Result<(), ExitError> {
    let scene = load_scene(scene_path)?;
    prepare_out(out, force).map_err(|e| ExitError::Usage(format!("{e:#}")))?;
    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let f = interrupted.clone();
        let _ = ctrlc::set_handler(move || f.store(true, Ordering::Relaxed));
    }
    let total = warmup.unwrap_or(scene.warmup_collisions) + collisions.unwrap_or(scene.collisions);
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} collisions  {per_sec}  eta {eta}",
            )
            .expect("static template"),
        );
        Some(b)
    } else {
        None
    };
    let mut progress = |c: u64| {
        if let Some(b) = &bar {
            b.set_position(c);
        }
    };
    let mut ctl = Control {
        interrupt: Some(&interrupted),
        progress: Some(&mut progress),
    };
    let opts = RunOptions {
        seed,
        collisions,
        warmup,
    };
    let result = run_scene(&scene, opts, &mut ctl).map_err(|e| ExitError::Failure(e.into()))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    write_outputs(out, &scene, &result)
        .map_err(|e| ExitError::Failure(anyhow::Error::new(e).context("writing outputs")))?;
    let s = &result.summary;
    if s.stop_reason == StopReason::Interrupted {
        eprintln!(
            "interrupted after {} collisions; the outputs in {} cover the run up to then",
            s.collisions,
            out.display()
        );
    }
    println!(
        "{}: {} collisions, {} events in {:.2} s ({:.3e} collisions/s, {:.3e} events/s); energy budget residual {:.2e}; outputs in {}",
        s.scene,
        s.collisions,
        s.events,
        s.wall_seconds,
        s.collisions_per_second,
        s.events_per_second,
        s.energy.relative_residual,
        out.display()
    );
    Ok(())
}

//! Sweeps: a grid of scenes and parameters expanded into a deterministic task list, run
//! one task at a time (a Slurm array, GNU parallel, `--shard`, or threads), each into its
//! own output folder, then merged into one CSV per observable.
//!
//! # Sweep file (TOML)
//! ```toml
//! version = 1
//! [sweep]
//! name = "paper"                       # names the output folder by default
//! scenes = ["../scenes/fig2-r1.00.toml", "../scenes/fig2-r0.95.toml"]  # relative to this file
//! base_seed = 1000
//! replicas = 2                         # independent runs per grid point
//! [grid]                               # optional; every list multiplies the task count
//! restitution = [0.95, 0.9]            # collisions.restitution
//! temperature_ratio = [1.0, 3.0]       # T2/T1: the first line's temperature over the second's
//! tc = [1e-5]                          # collisions.tc
//! n = [1296, 5184]                     # total disks; counts, box and line heights scaled, ν kept
//! collisions = [1e7]                   # run.collisions
//! warmup = [1e6]                       # run.warmup_collisions
//! rough.beta = [0.0, 0.5]              # any scene key by its dotted path
//! "baths.line.0.temperature" = [2.0]   # an array's elements by index
//! ```
//! Tasks are the product `scenes × grid (the named parameters in the order written above,
//! then the dotted paths in sorted order) × replicas`, the last factor varying fastest. A
//! path writes an integer where the scene has one, else a float; tables it names are
//! created, so a mistyped key is refused by the scene's own check, naming the task. Task `k` gets the seed `derive_seed(base_seed, k)`: the
//! first word of ChaCha8 seeded by `base_seed` on stream `k`. Seeds depend on the task
//! index only, never on how tasks are distributed.

mod merge;
mod plan;
mod task;

pub use merge::{MergeReport, merge};
pub use plan::{PARAMS, Sweep, Task, derive_seed, fmt_num, is_sweep, params_text, parse_shard};
pub use task::{SweepError, TaskOutcome, TaskRecord, run_task, task_dir};

//! Running one task: its folder, its lock, skip and resume.

use super::plan::*;
use crate::error::SceneError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Folder of task `k` under the sweep's output root.
pub fn task_dir(root: &Path, k: usize) -> PathBuf {
    root.join(format!("task-{k:05}"))
}

/// A sweep task that could not be run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The sweep or a task's scene is not valid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The run failed.
    #[error("task {task}: {source}")]
    Run {
        /// Task index.
        task: usize,
        /// The failure.
        source: crate::error::RunError,
    },
    /// Output could not be written, or the folder holds something else.
    #[error("task {task}: {what}")]
    Output {
        /// Task index.
        task: usize,
        /// What went wrong.
        what: String,
    },
    /// A task index outside the sweep.
    #[error("task {0} does not exist: the sweep has {1} tasks (0 to {max})", max = .1.saturating_sub(1))]
    NoTask(usize, usize),
}

/// What happened to a task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskOutcome {
    /// Its output existed (same hash): nothing was run.
    Skipped,
    /// Run to the end and moved into place.
    Done,
    /// Resumed from the checkpoint of an earlier, interrupted attempt and run to the end.
    Resumed,
    /// Interrupted: the partial folder holds outputs so far and a checkpoint.
    Interrupted,
    /// Another live process holds the task's lock (`task-NNNNN.lock`): left to it.
    Busy,
}

/// An exclusive claim on a task: `task-NNNNN.lock` created with `create_new`, holding
/// `host pid`. Removed on drop. A lock left by a process that no longer runs on this
/// host (a crash, `kill -9`) is taken over; one from another host is respected.
struct TaskLock(PathBuf);

fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown".into())
}

impl TaskLock {
    fn acquire(path: PathBuf) -> std::io::Result<Option<TaskLock>> {
        use std::io::Write;
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    writeln!(f, "{} {}", host(), std::process::id())?;
                    return Ok(Some(TaskLock(path)));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    let mut it = text.split_whitespace();
                    let (h, pid) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
                    let alive = Path::new("/proc").join(pid).exists() && !pid.is_empty();
                    if h == host() && !alive {
                        // Stale: its process is gone. Take it over.
                        let _ = std::fs::remove_file(&path);
                        continue;
                    }
                    return Ok(None);
                }
                Err(e) => return Err(e),
            }
        }
        Ok(None)
    }
}

impl Drop for TaskLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// The record of a task written next to its outputs (`task.json`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct TaskRecord {
    /// Sweep name.
    pub sweep: String,
    /// Base seed.
    pub base_seed: u64,
    /// The task.
    #[serde(flatten)]
    pub task: Task,
}

/// Runs task `t` of `sw` into `root/task-NNNNN/`. Work happens in `task-NNNNN.partial/`
/// (outputs and a checkpoint every `checkpoint_every` wall seconds), renamed into place
/// at the end, so a finished folder is always complete. A task whose folder exists with
/// the same hash is skipped; a partial folder with a checkpoint is resumed; a task another
/// live process is running (its lock file) is left to it.
///
/// # Errors
/// [`SweepError`] naming the task.
pub fn run_task(
    sw: &Sweep,
    t: &Task,
    root: &Path,
    ctl: &mut crate::core::engine::Control,
    checkpoint_every: f64,
) -> Result<TaskOutcome, SweepError> {
    use crate::run::{Checkpointing, RunOptions, run_scene_checkpointed};
    let out_err = |what: String| SweepError::Output { task: t.task, what };
    let done = task_dir(root, t.task);
    let record = TaskRecord {
        sweep: sw.name.clone(),
        base_seed: sw.base_seed,
        task: t.clone(),
    };
    if done.join("summary.json").exists() {
        let old: TaskRecord = std::fs::read(done.join("task.json"))
            .ok()
            .and_then(|b| serde_json::from_slice(&b).ok())
            .ok_or_else(|| {
                out_err(format!(
                    "{} holds a run without a readable task.json; move it away",
                    done.display()
                ))
            })?;
        if old.task.hash != t.hash {
            return Err(out_err(format!(
                "{} holds another task (hash {} of {}, this is {}): choose another --out",
                done.display(),
                old.task.hash,
                old.sweep,
                t.hash
            )));
        }
        return Ok(TaskOutcome::Skipped);
    }
    let (scene, text) = sw.task_scene(t)?;
    std::fs::create_dir_all(root)
        .map_err(|e| out_err(format!("cannot create {}: {e}", root.display())))?;
    let Some(_lock) = TaskLock::acquire(root.join(format!("task-{:05}.lock", t.task)))
        .map_err(|e| out_err(format!("cannot lock the task in {}: {e}", root.display())))?
    else {
        return Ok(TaskOutcome::Busy);
    };
    if done.join("summary.json").exists() {
        // Finished by another process while this one waited for nothing.
        return Ok(TaskOutcome::Skipped);
    }
    let work = root.join(format!("task-{:05}.partial", t.task));
    std::fs::create_dir_all(&work)
        .map_err(|e| out_err(format!("cannot create {}: {e}", work.display())))?;
    let ck_path = work.join("checkpoint.edmd");
    let mut resume = None;
    if ck_path.exists()
        && let Ok((h, body)) = crate::io::checkpoint::read_file(&ck_path)
        && h.scene_text == text
        && h.seed == t.seed
    {
        resume = Some((h, body));
    }
    let resumed = resume.is_some();
    let ck = Checkpointing {
        write: Some(ck_path),
        every_seconds: checkpoint_every,
        scene_text: text,
        resume,
    };
    let out =
        run_scene_checkpointed(&scene, RunOptions::default(), ctl, &ck).map_err(|source| {
            SweepError::Run {
                task: t.task,
                source,
            }
        })?;
    crate::io::output::write_outputs(&work, &scene, &out)
        .map_err(|e| out_err(format!("writing outputs: {e}")))?;
    let json = serde_json::to_vec_pretty(&record).expect("a task record serialises");
    crate::io::output::write_atomic(&work.join("task.json"), &json)
        .map_err(|e| out_err(e.to_string()))?;
    if out.summary.stop_reason == crate::core::engine::StopReason::Interrupted {
        return Ok(TaskOutcome::Interrupted);
    }
    std::fs::rename(&work, &done).map_err(|e| {
        out_err(format!(
            "cannot move {} to {}: {e}",
            work.display(),
            done.display()
        ))
    })?;
    Ok(if resumed {
        TaskOutcome::Resumed
    } else {
        TaskOutcome::Done
    })
}

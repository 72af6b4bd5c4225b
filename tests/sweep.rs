//! Sweeps: the task list is deterministic, results do not depend on how the
//! tasks are distributed (threads, shards, a Slurm array, GNU parallel), finished tasks
//! are skipped, interrupted ones resume bit-identically, and merge/plot read the result.

use crate::common;

use granular_edmd::core::engine::Control;
use granular_edmd::sweep::{Sweep, TaskOutcome, derive_seed, run_task, task_dir};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::AtomicBool;

const SWEEP: &str = "tests/sweeps/small.toml";

fn edmd(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_edmd"));
    c.args(args).env_remove("SLURM_ARRAY_TASK_ID");
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().expect("run edmd");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "edmd {args:?} panicked: {err}");
    out
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("edmd-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// What must agree between two runs of the same task: the profiles and species tables
/// byte for byte, and the summary without timing and scheduling counts.
fn fingerprint(dir: &Path) -> (String, String, serde_json::Value) {
    let s = common::physics_only(
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap(),
    );
    (
        std::fs::read_to_string(dir.join("profiles.csv")).unwrap(),
        std::fs::read_to_string(dir.join("species.csv")).unwrap(),
        s,
    )
}

#[test]
fn plan_is_deterministic_and_seeds_follow_the_task_index() {
    let sw = Sweep::from_file(Path::new(SWEEP)).unwrap();
    assert_eq!(sw.len(), 8);
    let a = ok(&edmd(&["sweep", "plan", SWEEP], &[]));
    let b = ok(&edmd(&["sweep", "plan", SWEEP], &[]));
    assert_eq!(a, b);
    let lines: Vec<&str> = a.lines().collect();
    assert_eq!(
        lines[0],
        "task,scene,restitution,temperature_ratio,replica,seed,hash"
    );
    assert_eq!(lines.len(), 9);
    let tasks = sw.tasks();
    let mut hashes = std::collections::BTreeSet::new();
    for (k, t) in tasks.iter().enumerate() {
        assert_eq!(t.task, k);
        assert_eq!(t.seed, derive_seed(99, k));
        assert!(lines[k + 1].ends_with(&format!(",{},{}", t.seed, t.hash)));
        hashes.insert(t.hash.clone());
    }
    assert_eq!(hashes.len(), 8, "every task is a different simulation");
    let c = ok(&edmd(&["check", SWEEP], &[]));
    assert!(c.contains("8 tasks") && c.contains("2 restitution"), "{c}");
    // The grid reaches the scene: task 6 is r = 0.8, T2/T1 = 3 (T1 = 1 in the scene).
    let (s, _) = sw.task_scene(&tasks[6]).unwrap();
    assert_eq!(s.restitution, 0.8);
    assert_eq!(s.lines[0].temperature, 3.0);
    assert_eq!(s.lines[1].temperature, 1.0);
    assert_eq!(s.seed, tasks[6].seed);
}

#[test]
fn bad_sweeps_name_the_field() {
    let d = tmp("bad");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy("tests/sweeps/bath-pair.toml", d.join("bath-pair.toml")).unwrap();
    std::fs::copy("tests/scenes/good/minimal.toml", d.join("minimal.toml")).unwrap();
    let cases: [(&str, &str); 7] = [
        ("[sweep]\nscenes = [\"bath-pair.toml\"]\n", "version"),
        (
            "version = 1\n[sweep]\nscenes = [\"missing.toml\"]\n",
            "sweep.scenes[0]",
        ),
        ("version = 1\n[sweep]\nscenes = []\n", "sweep.scenes"),
        (
            "version = 1\n[sweep]\nscenes = [\"bath-pair.toml\"]\n[grid]\nrestitution = []\n",
            "grid.restitution",
        ),
        (
            "version = 1\n[sweep]\nscenes = [\"bath-pair.toml\"]\n[grid]\nrestitution = [0.9, 1.5]\n",
            "collisions.restitution",
        ),
        (
            "version = 1\n[sweep]\nscenes = [\"minimal.toml\"]\n[grid]\ntemperature_ratio = [2.0]\n",
            "grid.temperature_ratio",
        ),
        (
            "version = 1\n[sweep]\nscenes = [\"bath-pair.toml\"]\nseeds = 3\n",
            "seeds",
        ),
    ];
    for (k, (text, field)) in cases.iter().enumerate() {
        let p = d.join(format!("bad{k}.toml"));
        std::fs::write(&p, text).unwrap();
        let o = edmd(&["sweep", "plan", p.to_str().unwrap()], &[]);
        assert_eq!(o.status.code(), Some(2), "case {k}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "case {k}: `{field}` not in {err}");
    }
    // A task index outside the sweep, a shard that is not m/n, no task at all.
    for (args, what) in [
        (vec!["run", SWEEP, "--task", "8"], "does not exist"),
        (vec!["run", SWEEP, "--shard", "2/2"], "--shard"),
        (vec!["run", SWEEP], "SLURM_ARRAY_TASK_ID"),
        (vec!["run", SWEEP, "--seed", "3", "--task", "0"], "--seed"),
    ] {
        let o = edmd(&args, &[]);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(what), "{args:?}: `{what}` not in {err}");
    }
}

#[test]
fn results_do_not_depend_on_how_tasks_are_distributed() {
    let root = tmp("dist");
    let a = root.join("threads");
    let b = root.join("shards");
    let c = root.join("slurm");
    ok(&edmd(
        &[
            "sweep",
            "run",
            SWEEP,
            "--jobs",
            "2",
            "--out",
            a.to_str().unwrap(),
        ],
        &[],
    ));
    for m in 0..3 {
        ok(&edmd(
            &[
                "run",
                SWEEP,
                "--shard",
                &format!("{m}/3"),
                "--out",
                b.to_str().unwrap(),
            ],
            &[],
        ));
    }
    for k in [2, 7] {
        ok(&edmd(
            &["run", SWEEP, "--out", c.to_str().unwrap()],
            &[("SLURM_ARRAY_TASK_ID", &k.to_string())],
        ));
    }
    for k in 0..8 {
        let fa = fingerprint(&task_dir(&a, k));
        assert_eq!(
            fa,
            fingerprint(&task_dir(&b, k)),
            "task {k}: threads vs shards"
        );
        if k == 2 || k == 7 {
            assert_eq!(
                fa,
                fingerprint(&task_dir(&c, k)),
                "task {k}: threads vs slurm"
            );
        }
    }
    // Different tasks are different runs.
    assert_ne!(
        fingerprint(&task_dir(&a, 0)).0,
        fingerprint(&task_dir(&a, 1)).0
    );
    // A re-run skips every finished task.
    let o = edmd(
        &[
            "sweep",
            "run",
            SWEEP,
            "--jobs",
            "2",
            "--out",
            a.to_str().unwrap(),
        ],
        &[],
    );
    ok(&o);
    assert_eq!(
        String::from_utf8_lossy(&o.stderr)
            .matches("already done, skipped")
            .count(),
        8
    );
    // Merge: one CSV per observable, a row per task (and per species, slice, pair).
    ok(&edmd(&["merge", a.to_str().unwrap()], &[]));
    let merged = a.join("merged");
    let count = |f: &str| {
        csv::Reader::from_path(merged.join(f))
            .unwrap()
            .records()
            .count()
    };
    assert_eq!(count("summary.csv"), 8);
    assert_eq!(count("profiles.csv"), 8 * 2 * 20);
    assert_eq!(count("temperatures.csv"), 8 * 2);
    assert_eq!(count("pair_collisions.csv"), 8 * 3);
    // Plot the merged profiles: replicas averaged, one curve per grid point.
    let svg = root.join("fig.svg");
    let o = ok(&edmd(
        &[
            "plot",
            merged.join("profiles.csv").to_str().unwrap(),
            "--lines",
            "5,17.5",
            "--out",
            svg.to_str().unwrap(),
        ],
        &[],
    ));
    assert!(o.contains("4 curves"), "{o}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("bath-pair (restitution = 0.8, temperature_ratio = 3), mean of 2"));
    assert!(text.contains("large disks"));
    let o = edmd(&["plot", "x.csv", "--out", "fig.png"], &[]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn gnu_parallel_runs_the_sweep_with_the_same_results() {
    let have = Command::new("parallel")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !have {
        // .ci/run installs GNU parallel and sets EDMD_REQUIRE_PARALLEL: in CI this fails.
        assert!(
            std::env::var("EDMD_REQUIRE_PARALLEL").is_err(),
            "GNU parallel is required here but not installed"
        );
        eprintln!("GNU parallel is not installed: test skipped (it runs in CI)");
        return;
    }
    let root = tmp("parallel");
    let p = root.join("gnu");
    let t = root.join("threads");
    std::fs::create_dir_all(&root).unwrap();
    // The README's line: task indices from the plan, two jobs at a time.
    let exe = env!("CARGO_BIN_EXE_edmd");
    let script = format!(
        "{exe} sweep plan {SWEEP} | tail -n +2 | cut -d, -f1 | \
         parallel --halt now,fail=1 -j 2 {exe} run {SWEEP} --task {{}} --out {}",
        p.display()
    );
    let o = Command::new("bash")
        .arg("-c")
        .arg(&script)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    ok(&edmd(
        &[
            "sweep",
            "run",
            SWEEP,
            "--jobs",
            "2",
            "--out",
            t.to_str().unwrap(),
        ],
        &[],
    ));
    for k in 0..8 {
        assert_eq!(
            fingerprint(&task_dir(&p, k)),
            fingerprint(&task_dir(&t, k)),
            "task {k}"
        );
    }
}

#[test]
fn an_interrupted_task_resumes_bit_identically() {
    let sw = Sweep::from_file(Path::new(SWEEP)).unwrap();
    let t = &sw.tasks()[5];
    let root = tmp("resume");
    let straight = root.join("straight");
    assert_eq!(
        run_task(&sw, t, &straight, &mut Control::none(), 600.0).unwrap(),
        TaskOutcome::Done
    );
    let broken = root.join("broken");
    // The flag is seen after 2^16 events, inside the run (it has about 85 000 events).
    let flag = AtomicBool::new(true);
    let mut ctl = Control {
        interrupt: Some(&flag),
        progress: None,
    };
    assert_eq!(
        run_task(&sw, t, &broken, &mut ctl, 600.0).unwrap(),
        TaskOutcome::Interrupted
    );
    assert!(!task_dir(&broken, 5).exists());
    assert!(broken.join("task-00005.partial/checkpoint.edmd").exists());
    assert_eq!(
        run_task(&sw, t, &broken, &mut Control::none(), 600.0).unwrap(),
        TaskOutcome::Resumed
    );
    assert_eq!(
        fingerprint(&task_dir(&straight, 5)),
        fingerprint(&task_dir(&broken, 5))
    );
    assert_eq!(
        run_task(&sw, t, &broken, &mut Control::none(), 600.0).unwrap(),
        TaskOutcome::Skipped
    );
    // Another task's folder is not taken for this one.
    std::fs::rename(task_dir(&broken, 5), task_dir(&broken, 4)).unwrap();
    let e = run_task(&sw, &sw.tasks()[4], &broken, &mut Control::none(), 600.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("holds another task"), "{e}");
}

#[test]
fn a_task_locked_by_a_live_process_is_left_to_it_a_stale_lock_is_taken_over() {
    let sw = Sweep::from_file(Path::new(SWEEP)).unwrap();
    let t = &sw.tasks()[1];
    let root = tmp("lock");
    std::fs::create_dir_all(&root).unwrap();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap()
        .trim()
        .to_string();
    let lock = root.join("task-00001.lock");
    // This test process is alive: the task is busy.
    std::fs::write(&lock, format!("{host} {}\n", std::process::id())).unwrap();
    assert_eq!(
        run_task(&sw, t, &root, &mut Control::none(), 600.0).unwrap(),
        TaskOutcome::Busy
    );
    assert!(!task_dir(&root, 1).exists());
    // A process id that cannot exist: a stale lock, taken over; removed at the end.
    std::fs::write(&lock, format!("{host} 4999999\n")).unwrap();
    assert_eq!(
        run_task(&sw, t, &root, &mut Control::none(), 600.0).unwrap(),
        TaskOutcome::Done
    );
    assert!(task_dir(&root, 1).join("summary.json").exists());
    assert!(!lock.exists());
}

#[test]
fn the_n_parameter_scales_counts_box_and_lines_at_fixed_area_fraction() {
    let text = "version = 1\n[sweep]\nscenes = [\"bath-pair.toml\"]\n[grid]\nn = [130, 520, 1000]\ntemperature_ratio = [2.0]\n";
    let sw = Sweep::from_toml(text, "n", Path::new("tests/sweeps")).unwrap();
    let base = granular_edmd::io::scene::Scene::from_file(Path::new("tests/sweeps/bath-pair.toml"))
        .unwrap();
    for t in sw.tasks() {
        let (s, _) = sw.task_scene(&t).unwrap();
        let n = t.params.iter().find(|p| p.0 == "n").unwrap().1 as usize;
        assert_eq!(s.n(), n);
        // Counts in proportion (largest remainder), box and lines by √(n/N₀).
        let f = (n as f64 / base.n() as f64).sqrt();
        assert!((s.box_l[0] / base.box_l[0] - f).abs() < 1e-12);
        assert!((s.lines[1].z / base.lines[1].z - f).abs() < 1e-12);
        assert!(
            (s.area_fraction() / base.area_fraction() - 1.0).abs() < 0.02,
            "{}",
            s.area_fraction()
        );
        assert_eq!(s.lines[0].temperature, 2.0 * s.lines[1].temperature);
    }
}

#[test]
fn any_scene_key_is_a_grid_axis_by_its_dotted_path() {
    // A table's key (restitution), an array element by index (the first line's
    // temperature), an integer key kept an integer (run.collisions) and a key the scene
    // does not have yet (init.temperature).
    let text = r#"
version = 1
[sweep]
scenes = ["bath-pair.toml"]
[grid]
collisions.restitution = [0.9, 0.7]
"baths.line.0.temperature" = [2.0, 4.0]
run.collisions = [20000]
init.temperature = [1.5]
"#;
    let sw = Sweep::from_toml(text, "paths", Path::new("tests/sweeps")).unwrap();
    assert_eq!(sw.len(), 4);
    let names: Vec<&str> = sw.grid.iter().map(|g| g.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "baths.line.0.temperature",
            "collisions.restitution",
            "init.temperature",
            "run.collisions"
        ]
    );
    let tasks = sw.tasks();
    let (scene, written) = sw.task_scene(&tasks[3]).unwrap();
    assert_eq!(scene.restitution, 0.7);
    assert_eq!(scene.lines[0].temperature, 4.0);
    assert_eq!(scene.lines[1].temperature, 1.0);
    assert_eq!(scene.collisions, 20_000);
    assert_eq!(scene.init_temperature, 1.5);
    assert!(written.contains("collisions = 20000"), "{written}");
    // The named parameters and the paths give the same scenes.
    let named =
        "version = 1\n[sweep]\nscenes = [\"bath-pair.toml\"]\n[grid]\nrestitution = [0.7]\n";
    let path = "version = 1\n[sweep]\nscenes = [\"bath-pair.toml\"]\n[grid]\ncollisions.restitution = [0.7]\n";
    let scene_of = |t: &str| {
        let sw = Sweep::from_toml(t, "x", Path::new("tests/sweeps")).unwrap();
        let task = &sw.tasks()[0];
        sw.task_scene(task).unwrap().1
    };
    assert_eq!(scene_of(named), scene_of(path));
    // Bad paths name the grid key.
    for (grid, what) in [
        (
            "\"baths.line.5.temperature\" = [2.0]",
            "grid.baths.line.5.temperature",
        ),
        ("collisions.restitutio = [0.9]", "restitutio"),
        (
            "collisions.restitution = 0.9",
            "grid.collisions.restitution",
        ),
        (
            "collisions.restitution = [\"a\"]",
            "grid.collisions.restitution[0]",
        ),
        ("run.collisions = [2.5]", "grid.run.collisions"),
        (
            "restitution = [0.9]\ncollisions.restitution = [0.8]",
            "the same scene key as grid.restitution",
        ),
    ] {
        let t = format!("version = 1\n[sweep]\nscenes = [\"bath-pair.toml\"]\n[grid]\n{grid}\n");
        let e = Sweep::from_toml(&t, "bad", Path::new("tests/sweeps"))
            .expect_err(grid)
            .to_string();
        assert!(e.contains(what), "{grid}: `{what}` not in {e}");
    }
}

//! The `edmd` binary: outputs, usage errors (exit code 2), refusing to overwrite,
//! Ctrl-C, and no panic anywhere.

use std::path::PathBuf;
use std::process::{Command, Output};

fn edmd(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_edmd"))
        .args(args)
        .output()
        .expect("run edmd");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "edmd {args:?} panicked: {err}");
    out
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("edmd-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const SMALL: &str = "tests/scenes/good/minimal.toml";

#[test]
fn run_writes_the_three_files_with_provenance() {
    let d = tmp("run");
    let o = edmd(&[
        "run",
        "scenes/fig2-r0.95.toml",
        "--out",
        d.to_str().unwrap(),
        "--warmup",
        "2000",
        "--collisions",
        "20000",
        "--seed",
        "5",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Nothing of the progress bar in a pipe.
    assert!(
        o.stderr.is_empty(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    for k in [
        "scene",
        "seed",
        "version",
        "commit",
        "collisions",
        "events",
        "event_counts",
        "wall_seconds",
        "collisions_per_second",
        "events_per_second",
        "energy",
    ] {
        assert!(s.get(k).is_some(), "summary.json lacks {k}");
    }
    assert_eq!(s["seed"], 5);
    assert_eq!(s["collisions"], 22000);
    // The time series: provenance, then the columns, one row per sample.
    let ts = std::fs::read_to_string(d.join("timeseries.csv")).unwrap();
    let mut lines = ts.lines();
    let first = lines.next().unwrap();
    assert!(
        first.starts_with("# granular-edmd ") && first.contains("seed 5"),
        "{first}"
    );
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("time,collisions_per_particle,energy,temperature,")
    );
    assert_eq!(lines.count() as u64, s["timeseries_rows"].as_u64().unwrap());
    let csv = std::fs::read_to_string(d.join("profiles.csv")).unwrap();
    assert!(
        csv.starts_with("z_paper,species,density,density_se,temperature,temperature_se")
            || csv
                .lines()
                .next()
                .unwrap()
                .split(',')
                .take(2)
                .eq(["z_paper", "species"])
    );
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for c in [
        "z_paper",
        "species",
        "density",
        "density_se",
        "temperature",
        "temperature_se",
    ] {
        assert!(header.contains(&c), "profiles.csv lacks column {c}");
    }
    assert_eq!(csv.lines().count(), 1 + 2 * 80);
    let svg = std::fs::read_to_string(d.join("snapshot.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<line").count(), 2, "two bath lines marked");
}

#[test]
fn existing_output_is_refused_without_force() {
    let d = tmp("exists");
    let ds = d.to_str().unwrap();
    assert!(
        edmd(&["run", SMALL, "--out", ds, "--collisions", "100"])
            .status
            .success()
    );
    let o = edmd(&["run", SMALL, "--out", ds, "--collisions", "100"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("use --force"));
    assert!(
        edmd(&["run", SMALL, "--out", ds, "--collisions", "100", "--force"])
            .status
            .success()
    );
}

#[test]
fn usage_errors_exit_with_code_2() {
    let cases: &[&[&str]] = &[
        &["run", SMALL, "--bogus"],
        &["run", SMALL, "--seed", "abc"],
        &["run", SMALL, "--collisions", "-5"],
        &["run", "no/such/scene.toml"],
        &["frobnicate"],
        &["run", "tests/scenes/bad/radius-zero.toml"],
    ];
    for args in cases {
        let o = edmd(args);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!o.stderr.is_empty());
    }
}

#[test]
fn unwritable_output_folder_is_a_clear_error() {
    // A folder below a regular file cannot be created, even by root.
    let f = tmp("file");
    std::fs::write(&f, b"x").unwrap();
    let out = f.join("sub");
    let o = edmd(&["run", SMALL, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot create output folder"));
}

#[test]
fn every_bad_scene_is_an_error_not_a_panic() {
    for entry in std::fs::read_dir("tests/scenes/bad").unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let d = tmp("bad");
            let o = edmd(&["run", p.to_str().unwrap(), "--out", d.to_str().unwrap()]);
            assert!(!o.status.success(), "{} ran", p.display());
        }
    }
}

#[test]
fn ctrl_c_stops_cleanly_and_leaves_complete_outputs() {
    let d = tmp("sigint");
    let child = Command::new(env!("CARGO_BIN_EXE_edmd"))
        .args([
            "run",
            "scenes/fig2-r0.95.toml",
            "--out",
            d.to_str().unwrap(),
            "--collisions",
            "1000000000",
            "--xyz-every",
            "50",
            "--warmup",
            "0",
        ])
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["stop_reason"], "interrupted");
    // No temporary files left behind.
    for e in std::fs::read_dir(&d).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp"), "left {name}");
    }
    // The checkpoint written at Ctrl-C resumes; the run is extended to a few more
    // collisions (it had 1e9 to go) and the frames continue in the same file.
    let (h, _) = granular_edmd::io::checkpoint::read_file(&d.join("checkpoint.edmd")).unwrap();
    assert_eq!(h.reason, "interrupt");
    let frames_before = std::fs::read_to_string(d.join("frames.xyz"))
        .unwrap()
        .lines()
        .count();
    let extra = h.collisions_done + 200_000 - h.warmup_collisions;
    let o = edmd(&[
        "run",
        "--resume",
        d.join("checkpoint.edmd").to_str().unwrap(),
        "--collisions",
        &extra.to_string(),
        "--xyz-every",
        "50",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("resuming fig2-r0.95"));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["stop_reason"], "collisions");
    assert_eq!(s["collisions"], h.collisions_done + 200_000);
    let frames_after = std::fs::read_to_string(d.join("frames.xyz"))
        .unwrap()
        .lines()
        .count();
    assert!(frames_after > frames_before && frames_after.is_multiple_of(1298));
    // A file that is not a checkpoint is a usage error.
    let o = edmd(&["run", "--resume", "Cargo.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not an edmd checkpoint"));
}

#[test]
fn accuracy_runs_for_any_scene_and_writes_its_figures() {
    let d = tmp("accuracy");
    let o = edmd(&[
        "accuracy",
        SMALL,
        "--collisions",
        "40000",
        "--micro",
        "16",
        "--quick",
        "--out",
        d.to_str().unwrap(),
        "--figures",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = String::from_utf8_lossy(&o.stdout);
    assert!(
        md.contains("Cost to reach a relative standard error"),
        "{md}"
    );
    assert!(md.contains("**Slices**") && md.contains("**State checker**"));
    for f in [
        "accuracy-minimal.json",
        "accuracy-minimal-cpu.svg",
        "accuracy-minimal-collisions.svg",
        "accuracy-minimal-blocking.svg",
    ] {
        assert!(d.join(f).exists(), "{f} missing");
    }
    let o = edmd(&[
        "accuracy",
        SMALL,
        "--collisions",
        "10",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// `edmd theory`: a monodisperse line scene gives profiles.csv in a run's columns (the
/// disks all there) and theory.json; with `--source-from` it takes a run's measured line
/// power; the paper's mixture gives both species (the large disks as tracers); a size
/// distribution is refused with a sentence naming why.
#[test]
fn theory_writes_profiles_from_the_model_or_a_run() {
    let d = tmp("theory");
    let scene = "scenes/mono-lines-r0.95.toml";
    let o = edmd(&[
        "theory",
        scene,
        "--out",
        d.join("model").to_str().unwrap(),
        "--nodes",
        "200",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rd = csv::Reader::from_path(d.join("model/profiles.csv")).unwrap();
    let rows: Vec<granular_edmd::observe::ProfileRow> =
        rd.deserialize().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 80);
    let total: f64 = rows.iter().map(|r| r.mean_count).sum();
    assert!((total / 1296.0 - 1.0).abs() < 2e-3, "{total}");
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("model/theory.json")).unwrap())
            .unwrap();
    assert!(info["commit"].is_string() && info["quarter_points"].as_array().unwrap().len() == 2);
    // Modelled line powers are said to be modelled, on stdout and per line.
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("modelled"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let lines = info["line_powers"].as_array().unwrap();
    assert_eq!(lines.len(), 2);
    assert!(lines.iter().all(|l| l["source"] == "modelled"), "{lines:?}");
    // A short run of the same scene, then the theory from its measured power.
    let run = d.join("run");
    let o = edmd(&[
        "run",
        scene,
        "--out",
        run.to_str().unwrap(),
        "--warmup",
        "20000",
        "--collisions",
        "50000",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = edmd(&[
        "theory",
        scene,
        "--out",
        d.join("measured").to_str().unwrap(),
        "--nodes",
        "200",
        "--source-from",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("measured/theory.json")).unwrap())
            .unwrap();
    assert!(info["source"].as_str().unwrap().starts_with("measured"));
    assert!(String::from_utf8_lossy(&o.stdout).contains("measured in"));
    assert!(
        info["line_powers"]
            .as_array()
            .unwrap()
            .iter()
            .all(|l| l["source"] == "measured")
    );
    let o = edmd(&[
        "theory",
        "scenes/fig2-r0.95.toml",
        "--out",
        d.join("mix").to_str().unwrap(),
        "--nodes",
        "200",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rd = csv::Reader::from_path(d.join("mix/profiles.csv")).unwrap();
    let rows: Vec<granular_edmd::observe::ProfileRow> =
        rd.deserialize().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 160);
    for (name, count) in [("small", 1176.0), ("large", 120.0)] {
        let total: f64 = rows
            .iter()
            .filter(|r| r.species == name)
            .map(|r| r.mean_count)
            .sum();
        assert!((total / count - 1.0).abs() < 2e-3, "{name} {total}");
    }
    let o = edmd(&[
        "theory",
        "scenes/polydisperse.toml",
        "--out",
        d.join("poly").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("size distributions"));
    let _ = std::fs::remove_dir_all(&d);
}

/// A cooling scene from the command line: it ends where it says, its time series plots
/// with Haff's line.
#[test]
fn a_cooling_scene_runs_and_its_time_series_plots() {
    let d = tmp("cooling");
    let o = edmd(&[
        "run",
        "scenes/hcs-r0.90-stable.toml",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.contains("ended by the collisions per particle"),
        "{line}"
    );
    let svg = d.join("hcs.svg");
    let o = edmd(&[
        "plot",
        d.join("timeseries.csv").to_str().unwrap(),
        "--haff",
        "0.9",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("ln(E_shear / T)") && text.matches("<circle").count() > 100);
    std::fs::remove_dir_all(&d).ok();
}

/// An equilibrium scene naming the three observers: each file opens with the
/// provenance line and plots (g(r), f(c) of the box and of a slice, the MSD); a flag
/// that does not apply is a usage error.
#[test]
fn the_observers_files_plot() {
    let d = tmp("observers");
    std::fs::create_dir_all(&d).unwrap();
    let scene = d.join("eq.toml");
    std::fs::write(
        &scene,
        "version = 1\nname = \"observers\"\nseed = 2\n[box]\nlx = 40.0\nly = 40.0\n[[species]]\nname = \"d\"\nradius = 1.0\ncount = 100\n[run]\ncollisions = 30000\n[profiles]\nslices = 4\n[rdf]\nrange = 4.0\nbins = 20\n[velocities]\nper_slice = true\n[msd]\nlag_max = 20.0\n",
    )
    .unwrap();
    let out = d.join("run");
    let o = edmd(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (file, extra, want) in [
        ("rdf.csv", vec![], "g_ij(r)"),
        ("velocities.csv", vec![], "2c e^(−c²)"),
        ("velocities.csv", vec!["--slice", "3"], "slice 3"),
        ("msd.csv", vec![], "D(t)/D_E"),
    ] {
        let csv = out.join(file);
        let text = std::fs::read_to_string(&csv).unwrap();
        assert!(text.starts_with("# granular-edmd "), "{file}: {text:.80}");
        let svg = d.join(format!("{file}-{}.svg", extra.len()));
        let mut args = vec![
            "plot",
            csv.to_str().unwrap(),
            "--out",
            svg.to_str().unwrap(),
        ];
        args.extend(extra.iter().copied());
        let o = edmd(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let s = std::fs::read_to_string(&svg).unwrap();
        assert!(s.contains(want), "{file}: no `{want}`");
        assert!(s.matches("<polyline").count() > 10, "{file}: too few lines");
    }
    let o = edmd(&[
        "plot",
        out.join("msd.csv").to_str().unwrap(),
        "--slice",
        "1",
        "--out",
        d.join("x.svg").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--slice applies to velocities.csv"));
    std::fs::remove_dir_all(&d).ok();
}

/// `edmd validate --help` names every check group.
#[test]
fn validate_help_names_every_group() {
    let o = edmd(&["validate", "--help"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for g in granular_edmd::studies::validate::GROUPS {
        assert!(text.contains(g), "--only help does not name {g}");
    }
}

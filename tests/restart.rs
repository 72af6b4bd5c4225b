//! Restart from a checkpoint continues bit-identically to a run that never stopped.
//! Exact comparisons: every particle's position, velocity and time, the
//! energy budget's compensated sums, the profiles and their block errors.

use crate::common;

use granular_edmd::core::engine::{Control, StopReason};
use granular_edmd::io::checkpoint::read_file;
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{Checkpointing, RunOptions, RunOutput, run_scene, run_scene_checkpointed};
use std::sync::atomic::AtomicBool;

/// The paper's mixture with both bath lines (random sign), r = 0.8 with the TC model,
/// so that every kind of saved state is exercised: particles, the TC times, the bath
/// slabs and heights, the random stream's position, the profiles' blocks, the
/// rebasing schedule (every 200 N = 259 200 events).
const SCENE: &str = r#"
version = 1
seed = 7
[box]
lx = 160.0
ly = 160.0
[[species]]
name = "small"
radius = 1.0
count = 1176
[[species]]
name = "large"
radius = 2.0
count = 120
[collisions]
restitution = 0.8
tc = 1e-4
[baths]
sign = "random"
[[baths.line]]
z = 30.0
temperature = 3.0
[[baths.line]]
z = 110.0
temperature = 1.0
[run]
warmup_collisions = 200_000
collisions = 600_000
sample_interval = 0.5
[profiles]
slices = 40
"#;

fn scene() -> Scene {
    Scene::from_toml(SCENE, "restart").unwrap()
}

fn physics_of(o: &RunOutput) -> serde_json::Value {
    common::physics_only(serde_json::to_value(&o.summary).unwrap())
}

fn assert_identical(a: &RunOutput, b: &RunOutput) {
    assert_eq!(physics_of(a), physics_of(b));
    let (ra, rb) = (a.timeseries.rows(), b.timeseries.rows());
    assert_eq!(ra.len(), rb.len(), "timeseries rows");
    for (x, y) in ra.iter().zip(rb) {
        let bits = |r: &[f64]| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(x), bits(y), "timeseries row {x:?} vs {y:?}");
    }
    assert_eq!(a.final_particles.len(), b.final_particles.len());
    for (p, q) in a.final_particles.iter().zip(&b.final_particles) {
        for k in 0..2 {
            assert_eq!(p.x[k].to_bits(), q.x[k].to_bits());
            assert_eq!(p.v[k].to_bits(), q.v[k].to_bits());
        }
        assert_eq!(p.count, q.count);
    }
    assert_eq!(a.profiles.len(), b.profiles.len());
    for (r, s) in a.profiles.iter().zip(&b.profiles) {
        for (x, y) in [
            (r.density, s.density),
            (r.density_se, s.density_se),
            (r.temperature, s.temperature),
            (r.temperature_se, s.temperature_se),
        ] {
            assert_eq!(x.to_bits(), y.to_bits(), "profile row {r:?} vs {s:?}");
        }
    }
}

fn resume(path: &std::path::Path, collisions: Option<u64>) -> RunOutput {
    let (header, body) = read_file(path).unwrap();
    let s = Scene::from_toml(&header.scene_text, "restart").unwrap();
    let ck = Checkpointing {
        resume: Some((header.clone(), body)),
        ..Checkpointing::default()
    };
    let opts = RunOptions {
        seed: Some(header.seed),
        warmup: Some(header.warmup_collisions),
        collisions: collisions.or(Some(header.collisions)),
    };
    run_scene_checkpointed(&s, opts, &mut Control::none(), &ck).unwrap()
}

#[test]
fn restart_in_production_and_in_warmup_is_bit_identical() {
    let s = scene();
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    assert_eq!(straight.summary.stop_reason, StopReason::Collisions);
    assert!(straight.summary.event_counts.rebases >= 2);
    assert!(straight.summary.tc_elastic > 0 && straight.summary.resets > 0);
    let dir = tempdir("restart");
    for stop_at in [350_000u64, 120_000] {
        // Stop early (production, then warm-up), write the end-of-run checkpoint, resume
        // to the full length in a fresh process state.
        let path = dir.join(format!("ck-{stop_at}.edmd"));
        let ck = Checkpointing {
            write: Some(path.clone()),
            every_seconds: f64::INFINITY,
            scene_text: SCENE.into(),
            resume: None,
        };
        let (warmup, prod) = if stop_at > 200_000 {
            (None, Some(stop_at - 200_000))
        } else {
            (Some(stop_at), Some(0))
        };
        let first = run_scene_checkpointed(
            &s,
            RunOptions {
                seed: None,
                warmup,
                collisions: prod,
            },
            &mut Control::none(),
            &ck,
        )
        .unwrap();
        assert_eq!(first.summary.collisions, stop_at);
        let (h, _) = read_file(&path).unwrap();
        assert_eq!(h.collisions_done, stop_at);
        let resumed = if stop_at > 200_000 {
            resume(&path, Some(600_000))
        } else {
            // A warm-up checkpoint: resume with the scene's own targets.
            let (header, body) = read_file(&path).unwrap();
            let ck = Checkpointing {
                resume: Some((header, body)),
                ..Checkpointing::default()
            };
            run_scene_checkpointed(&s, RunOptions::default(), &mut Control::none(), &ck).unwrap()
        };
        assert_identical(&straight, &resumed);
    }
}

#[test]
fn interrupt_writes_a_checkpoint_that_resumes_bit_identically() {
    let s = scene();
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    let dir = tempdir("interrupt");
    let path = dir.join("ck.edmd");
    let ck = Checkpointing {
        write: Some(path.clone()),
        every_seconds: 0.0,
        scene_text: SCENE.into(),
        resume: None,
    };
    // The flag is seen at the engine's first look (after 2^16 events): an interrupt in
    // the middle of a chunk, not at a collision target.
    let flag = AtomicBool::new(true);
    let mut ctl = Control {
        interrupt: Some(&flag),
        progress: None,
    };
    let first = run_scene_checkpointed(&s, RunOptions::default(), &mut ctl, &ck).unwrap();
    assert_eq!(first.summary.stop_reason, StopReason::Interrupted);
    let (h, _) = read_file(&path).unwrap();
    assert_eq!(h.reason, "interrupt");
    assert!(h.collisions_done > 0 && h.collisions_done < 200_000);
    let resumed = resume(&path, None);
    assert_identical(&straight, &resumed);
}

#[test]
fn broken_checkpoints_are_refused_with_a_reason() {
    let s = scene();
    let dir = tempdir("broken");
    let path = dir.join("ck.edmd");
    let ck = Checkpointing {
        write: Some(path.clone()),
        every_seconds: f64::INFINITY,
        scene_text: SCENE.into(),
        resume: None,
    };
    run_scene_checkpointed(
        &s,
        RunOptions {
            seed: None,
            warmup: Some(1000),
            collisions: Some(1000),
        },
        &mut Control::none(),
        &ck,
    )
    .unwrap();
    let bytes = std::fs::read(&path).unwrap();
    // Truncated.
    let cut = dir.join("cut.edmd");
    std::fs::write(&cut, &bytes[..bytes.len() - 100]).unwrap();
    let e = read_file(&cut).unwrap_err().to_string();
    assert!(e.contains("truncated") || e.contains("checksum"), "{e}");
    // One flipped bit in the body.
    let mut flipped = bytes.clone();
    let k = bytes.len() - 500;
    flipped[k] ^= 1;
    let f = dir.join("flip.edmd");
    std::fs::write(&f, &flipped).unwrap();
    let e = read_file(&f).unwrap_err().to_string();
    assert!(e.contains("checksum"), "{e}");
    // Not a checkpoint.
    let e = read_file(std::path::Path::new("Cargo.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("not an edmd checkpoint"), "{e}");
    // A checkpoint resumed with another scene (elastic, no TC: other effects).
    let (header, body) = read_file(&path).unwrap();
    let other = Scene::from_toml(
        &SCENE.replace("restitution = 0.8\ntc = 1e-4", "restitution = 1.0"),
        "x",
    )
    .unwrap();
    let ck = Checkpointing {
        resume: Some((header, body)),
        ..Checkpointing::default()
    };
    let e = run_scene_checkpointed(&other, RunOptions::default(), &mut Control::none(), &ck)
        .unwrap_err()
        .to_string();
    assert!(e.contains("checkpoint"), "{e}");
}

fn tempdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("edmd-restart-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn xyz_frames_are_extended_xyz_and_continue_across_a_restart() {
    use granular_edmd::run::run_scene_full;
    let s = scene();
    let dir = tempdir("xyz");
    let straight_path = dir.join("straight.xyz");
    let dt = 20.0;
    let straight = run_scene_full(
        &s,
        RunOptions::default(),
        &mut Control::none(),
        &Checkpointing::default(),
        Some(&(straight_path.clone(), dt)),
    )
    .unwrap();
    let text = std::fs::read_to_string(&straight_path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let n = 1296;
    assert!(lines.len().is_multiple_of(n + 2));
    let frames = lines.len() / (n + 2);
    assert!(frames >= 3, "{frames} frames");
    let mut last_time = f64::NEG_INFINITY;
    for f in 0..frames {
        let head = &lines[f * (n + 2)..f * (n + 2) + 2];
        assert_eq!(head[0], "1296");
        assert!(head[1].starts_with("Lattice=\"160 0 0 0 160 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3 Time="));
        assert!(head[1].contains("edmd_commit=") && head[1].contains("seed=7"));
        let t: f64 = head[1]
            .split("Time=")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        if f > 0 {
            assert!(
                (t - last_time - dt).abs() < 1e-9 * t,
                "frame spacing {}",
                t - last_time
            );
        }
        last_time = t;
        for l in &lines[f * (n + 2) + 2..(f + 1) * (n + 2)] {
            let c: Vec<&str> = l.split(' ').collect();
            assert_eq!(c.len(), 8, "{l}");
            assert!(c[0] == "small" || c[0] == "large");
            let x: f64 = c[1].parse().unwrap();
            let y: f64 = c[2].parse().unwrap();
            assert!((0.0..160.0).contains(&x) && (0.0..160.0).contains(&y));
            let r: f64 = c[4].parse().unwrap();
            assert_eq!(r, if c[0] == "small" { 1.0 } else { 2.0 });
        }
    }
    // Stop at 500 000 collisions with a checkpoint, resume with frames to the end: the
    // frames file is byte-identical to the straight run's.
    let resumed_path = dir.join("resumed.xyz");
    let ck_path = dir.join("ck.edmd");
    let ck = Checkpointing {
        write: Some(ck_path.clone()),
        every_seconds: f64::INFINITY,
        scene_text: SCENE.into(),
        resume: None,
    };
    run_scene_full(
        &s,
        RunOptions {
            collisions: Some(300_000),
            ..RunOptions::default()
        },
        &mut Control::none(),
        &ck,
        Some(&(resumed_path.clone(), dt)),
    )
    .unwrap();
    let (header, body) = read_file(&ck_path).unwrap();
    let ck = Checkpointing {
        resume: Some((header, body)),
        ..Checkpointing::default()
    };
    let resumed = run_scene_full(
        &s,
        RunOptions::default(),
        &mut Control::none(),
        &ck,
        Some(&(resumed_path.clone(), dt)),
    )
    .unwrap();
    assert_identical(&straight, &resumed);
    assert_eq!(
        std::fs::read(&straight_path).unwrap(),
        std::fs::read(&resumed_path).unwrap()
    );
}

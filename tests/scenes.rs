//! The scene corpus: every file in `tests/scenes/bad/` states (first line `# expect: …`,
//! or a `NAME.expect` file beside it) the message it must produce; every file in
//! `tests/scenes/good/` must load and run. `RUN:` marks errors that only a run finds.

use granular_edmd::core::engine::Control;
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{RunOptions, run_scene};
use std::path::Path;

fn expected(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    if let Some(first) = text.lines().next()
        && let Some(e) = first.strip_prefix("# expect: ")
    {
        return e.trim().to_string();
    }
    std::fs::read_to_string(path.with_extension("expect"))
        .unwrap_or_else(|_| panic!("{} states no expected message", path.display()))
        .trim()
        .to_string()
}

#[test]
fn every_bad_scene_gives_its_message() {
    let mut n = 0;
    for entry in std::fs::read_dir("tests/scenes/bad").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        n += 1;
        let want = expected(&path);
        let msg = match Scene::from_file(&path) {
            Err(e) => e.to_string(),
            Ok(scene) => {
                let want = want
                    .strip_prefix("RUN: ")
                    .unwrap_or_else(|| panic!("{} loaded but should not", path.display()));
                let err = run_scene(&scene, RunOptions::default(), &mut Control::none())
                    .err()
                    .unwrap_or_else(|| panic!("{} ran but should not", path.display()));
                assert!(
                    err.to_string().contains(want),
                    "{}: got {err}",
                    path.display()
                );
                continue;
            }
        };
        assert!(
            msg.contains(&want),
            "{}: expected a message containing {want:?}, got {msg:?}",
            path.display()
        );
    }
    assert!(n >= 30, "corpus has only {n} bad scenes");
}

#[test]
fn every_good_scene_loads_and_runs() {
    for entry in std::fs::read_dir("tests/scenes/good").unwrap() {
        let path = entry.unwrap().path();
        let scene = Scene::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let out = run_scene(
            &scene,
            RunOptions {
                collisions: Some(2000),
                ..Default::default()
            },
            &mut Control::none(),
        )
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(out.summary.energy.relative_residual < 1e-9);
    }
}

#[test]
fn the_shipped_scenes_load() {
    for entry in std::fs::read_dir("scenes").unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            continue;
        }
        Scene::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    // The sweeps shipped with them expand into valid tasks.
    for entry in std::fs::read_dir("scenes/sweeps").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        granular_edmd::sweep::Sweep::from_file(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    let s = Scene::from_file(Path::new("scenes/fig2-r0.95.toml")).unwrap();
    assert_eq!(s.n(), 1296);
    assert!((s.area_fraction() - 0.20322).abs() < 1e-5);
    assert_eq!(s.reset_distance, 2.0);
    assert_eq!(s.species[1].mass, 8.0);
}

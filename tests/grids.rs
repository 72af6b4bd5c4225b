//! A mixture's two-level grid (small–small pairs on fine cells, pairs with a large disk on
//! coarse ones) against one grid sized by the largest contact distance: the same physical
//! events bit for bit, on the paper's mixture with the large disks of radius 4 (30 of
//! them, the same area), elastic and driven, with the state checker on. Which scenes get
//! two levels. (The brute-force reference match of `tests/reference.rs` covers both grids
//! too.)

use granular_edmd::core::engine::{Control, Engine, NoObserver, Stop};
use granular_edmd::effects::{Baths, Constant, Elastic, Lines, NoBaths, PairRule, dynamics_rng};
use granular_edmd::io::scene::{Checker, Scene};
use granular_edmd::run::build_system;

fn paper(extra: &str) -> Scene {
    let text = format!(
        r#"
version = 1
seed = 9
[box]
lx = 160.0
ly = 160.0
[[species]]
name = "small"
radius = 1.0
count = 1176
[[species]]
name = "large"
radius = 4.0
count = 30
{extra}
"#
    );
    Scene::from_toml(&text, "grids").unwrap()
}

/// Runs both engines to `collisions` and compares their states bit for bit.
fn same_physics<P: PairRule + Clone, B: Baths + Clone>(
    scene: &Scene,
    rule: P,
    baths: B,
    collisions: u64,
) {
    let sys = build_system(scene, rule, baths).unwrap();
    let mut two = Engine::new(sys.clone(), Checker::Local);
    let mut one = Engine::new_one_grid(sys, Checker::Local);
    let m = two.coarse_grid().expect("size ratio 4 runs on two levels");
    assert_eq!(
        (m.cells, m.fine_per_coarse, m.split_radius),
        ([19, 19], 4, 1.0)
    );
    assert_eq!(two.cell_grid(), [76, 76]);
    assert!(one.coarse_grid().is_none());
    let stop = Stop {
        collisions,
        time: None,
    };
    for e in [&mut two, &mut one] {
        e.run(stop, &mut NoObserver, &mut Control::none()).unwrap();
    }
    assert_eq!(two.counts.collisions, one.counts.collisions);
    assert_eq!(two.counts.line_crossings, one.counts.line_crossings);
    assert_eq!(
        two.sys.p, one.sys.p,
        "states differ after {collisions} collisions"
    );
    assert_eq!(two.now.to_bits(), one.now.to_bits());
    assert_eq!(
        two.sys.tally.collision_loss.value().to_bits(),
        one.sys.tally.collision_loss.value().to_bits()
    );
    // The small disks cross four times as many (a quarter as wide) cells.
    assert!(two.counts.cell_crossings > one.counts.cell_crossings);
}

#[test]
fn two_level_grid_gives_the_one_grid_physics_elastic() {
    same_physics(&paper(""), Elastic, NoBaths, 150_000);
}

#[test]
fn two_level_grid_gives_the_one_grid_physics_driven() {
    let s = paper(
        r#"
[collisions]
restitution = 0.9
[baths]
sign = "random"
[[baths.line]]
z = 30.0
temperature = 3.0
[[baths.line]]
z = 110.0
temperature = 1.0
"#,
    );
    let lines = Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        dynamics_rng(s.seed),
    );
    same_physics(&s, Constant(0.9), lines, 150_000);
}

#[test]
fn which_scenes_get_two_levels() {
    let engine = |path: &str| {
        let s = Scene::from_file(std::path::Path::new(path)).unwrap();
        let sys = build_system(&s, Elastic, NoBaths).unwrap();
        Engine::new(sys, Checker::Off)
    };
    // Size ratio 2 (the paper's mixture) and a size distribution: one grid, measured
    // faster there (REPORT.md, "A two-level grid for mixtures").
    for p in [
        "scenes/fig2-r0.95.toml",
        "scenes/polydisperse.toml",
        "scenes/elastic-mono.toml",
    ] {
        assert!(engine(p).coarse_grid().is_none(), "{p}");
    }
    let big = paper("");
    let sys = build_system(&big, Elastic, NoBaths).unwrap();
    let coarse = Engine::new(sys, Checker::Off).coarse_grid();
    assert!(coarse.is_some());
    // What `edmd check` reports is what the engine takes.
    let (cells, plan) = granular_edmd::run::grid_plan(&big).unwrap();
    assert_eq!((cells, plan), (vec![76, 76], coarse));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_edmd"))
        .args(["check", "scenes/fig2-r0.95.toml"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("cells: one grid of 39×39"), "{text}");
}

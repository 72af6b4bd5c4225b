//! Golden profiles as a statistical regression, the paper's claims on the golden data,
//! and a bit-for-bit snapshot of a short run.
//!
//! Regression: each of the nine cases is rerun shortened (2e6 warm-up, 2e6 production
//! collisions) with a seed other than the golden one, and every slice of density and
//! temperature of both species must agree within the Bonferroni threshold for a
//! family-wise false-alarm rate of 1e-3 over all 2880 comparisons, with Student-t tails
//! for the block-estimated errors of both runs (z uses √(se_fresh² + se_golden²)).

use granular_edmd::core::engine::Control;
use granular_edmd::run::RunOptions;
use granular_edmd::studies::golden::{CASES, GoldenFile, bonferroni_t, compare, run_case};
use std::path::Path;

fn regression(k: usize) {
    let case = CASES[k];
    let golden = GoldenFile::load(Path::new("golden"), case).unwrap();
    let opts = RunOptions {
        seed: Some(500 + k as u64),
        collisions: Some(2_000_000),
        warmup: Some(2_000_000),
    };
    let (_, out) = run_case(Path::new("scenes"), case, opts, &mut Control::none()).unwrap();
    let m = 2 * 2 * CASES.len() * 80;
    let thr = bonferroni_t(1e-3, m, 15.0);
    // Symmetrised for the T2/T1 = 1 cases (see `golden::comparable`).
    let g = granular_edmd::studies::golden::comparable(case, &golden.profiles);
    let f = granular_edmd::studies::golden::comparable(case, &out.profiles);
    for q in ["density", "temperature"] {
        let c = compare(case, q, &g, &f, thr);
        assert_eq!(c.compared, 160, "{case} {q}: slices compared");
        assert!(
            c.pass,
            "{case} {q}: max |z| = {:.2} at {} > {:.2}",
            c.max_abs_z, c.worst, thr
        );
    }
}

macro_rules! regressions {
    ($($name:ident = $k:expr),*) => { $( #[test] fn $name() { regression($k); } )* };
}
regressions!(
    fig2_r100 = 0,
    fig2_r095 = 1,
    fig2_r090 = 2,
    fig2_r060 = 3,
    fig3_t1 = 4,
    fig3_t2 = 5,
    fig3_t3 = 6,
    fig3_t5 = 7,
    fig3_t9 = 8
);

#[test]
fn golden_files_have_provenance_and_precision() {
    for case in CASES {
        let g = GoldenFile::load(Path::new("golden"), case).unwrap();
        let p = &g.provenance;
        assert!(
            p.commit.len() >= 40 && p.version == env!("CARGO_PKG_VERSION"),
            "{case}: {p:?}"
        );
        assert!(
            p.collisions >= 100_000_000 && p.rng.contains("ChaCha8"),
            "{case}"
        );
        assert_eq!(p.scene, format!("scenes/{case}.toml"));
        assert_eq!(g.profiles.len(), 160);
    }
}

#[test]
fn the_papers_claims_hold_on_the_golden_data() {
    let goldens = granular_edmd::studies::paper::load_all(Path::new("golden")).unwrap();
    for c in granular_edmd::studies::paper::claims(&goldens) {
        assert!(c.holds, "{}: {}", c.claim, c.detail);
    }
}

#[test]
fn short_run_is_pinned_bit_for_bit() {
    let scene =
        granular_edmd::io::scene::Scene::from_file(Path::new("scenes/fig2-r0.95.toml")).unwrap();
    let out = granular_edmd::run::run_scene(
        &scene,
        RunOptions {
            seed: Some(3),
            collisions: Some(20_000),
            warmup: Some(5_000),
        },
        &mut Control::none(),
    )
    .unwrap();
    let s = &out.summary;
    // Everything but timing and commit; floats are printed to round-trip exactly.
    let pinned = serde_json::json!({
        "collisions": s.collisions, "events": s.event_counts, "resets": s.resets,
        "pair_collisions": s.pair_collisions, "sim_time": s.sim_time, "energy": s.energy,
        "momentum": s.momentum, "first_particle": format!("{:?}", out.final_particles[0]),
        "last_particle": format!("{:?}", out.final_particles[out.final_particles.len() - 1]),
    });
    insta::assert_json_snapshot!("fig2_r095_seed3_25k", pinned);
}

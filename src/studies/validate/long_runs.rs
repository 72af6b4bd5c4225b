//! Long runs: energy and momentum at round-off over many collisions.

use super::*;

/// A long elastic run without baths: energy and momentum must stay at
/// round-off, no overlap at the end, time rebasing all along.
///
/// Bound: each collision changes the kinetic energy by a rounding error of a few ulps of
/// the pair's energy, with random sign; over `n` collisions the relative error of the
/// total grows like `ε √(n/N)·O(10)`, `ε = 1.1e-16`: about 3e-13 for `n = 1e8`, `N =
/// 1296`. We allow 1e-10 (energy) and 1e-10 of `Σ m|v|` (momentum), which a systematic
/// error of one ulp per collision (1e-16 · 1e8 = 1e-8) would exceed.
pub(super) fn long_run_checks(size: Size) -> Vec<Check> {
    let g = "long-run";
    let text = scene_text(
        &[(1.0, 1.0, 1296)],
        box_for(&[(1.0, 1.0, 1296)], 0.2),
        61,
        "",
    );
    let mut e = engine_for(&text, Elastic, NoBaths);
    let e0 = e.sys.kinetic_energy();
    let p0 = e.sys.momentum();
    let scale: f64 = e.sys.p.iter().map(|q| q.v[0].abs() + q.v[1].abs()).sum();
    let start = std::time::Instant::now();
    run_to(&mut e, size.long_collisions);
    let secs = start.elapsed().as_secs_f64();
    let de = (e.sys.kinetic_energy() - e0).abs() / e0;
    let p1 = e.sys.momentum();
    let dp = (p1[0] - p0[0]).abs().max((p1[1] - p0[1]).abs()) / scale;
    let overlaps = e.check_all().err().map(|x| x.to_string());
    let note = format!(
        "N = 1296, ν = 0.2, {} collisions, {} rebasings, simulated time {:.4e}, {secs:.0} s",
        e.sys.tally.collisions,
        e.counts.rebases,
        e.time()
    );
    let exact = |name: &str, m: f64, tol: f64, src: &str| Check {
        diagnosis: String::new(),
        group: g.into(),
        name: name.into(),
        measured: m,
        se: 0.0,
        theory: 0.0,
        source: src.into(),
        tolerance: tol,
        z: 0.0,
        pass: m <= tol,
        note: note.clone(),
    };
    let state_ok = overlaps.is_none();
    vec![
        exact(
            "relative energy error |E − E0|/E0",
            de,
            1e-10,
            "energy conservation; round-off bound in the module docs",
        ),
        exact(
            "momentum drift / Σ|v|",
            dp,
            1e-10,
            "momentum conservation; round-off bound",
        ),
        Check {
            pass: state_ok,
            measured: if state_ok { 0.0 } else { 1.0 },
            note: overlaps.unwrap_or_else(|| note.clone()),
            ..exact(
                "state check at the end (overlaps, finiteness, cells, events in the past)",
                0.0,
                0.0,
                "exact",
            )
        },
    ]
}

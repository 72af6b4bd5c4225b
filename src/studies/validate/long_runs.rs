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
    let exact = |name: &str, m: f64, tol: f64, src: &str| bound(g, name, m, tol, src, note.clone());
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

/// Total energy `Σ (m v²/2 − m g·x)` of a system, every particle taken at time `now`.
fn total_energy<P: PairRule, B: Baths, W: crate::core::seams::Boundary>(
    e: &Engine<P, B, crate::effects::Gravity, W>,
) -> f64 {
    use crate::core::seams::Flight;
    let mut s = crate::core::sum::NeumaierSum::default();
    for i in 0..e.sys.n() {
        let m = e.sys.mass[e.sys.p[i].species as usize];
        let v = e.sys.velocity_at(i, e.now);
        s.add(0.5 * m * (v[0] * v[0] + v[1] * v[1]));
        s.add(e.sys.flight.potential(m, e.sys.position_at(i, e.now)));
    }
    s.value()
}

/// A long elastic run under gravity between hard walls (the hydrostatic scene's gas:
/// 1296 disks, g = 0.02, 160 × 254.5): kinetic plus potential energy, recomputed from
/// the positions and velocities at one time, stays at round-off, and the booked work of
/// gravity matches the kinetic energy's change; time rebasing all along.
///
/// Bound: as for the elastic run, plus the work booked at each move (a few ulps of
/// `m g·d` per move, random sign); we allow 1e-10 of the total energy, which one ulp per
/// collision of systematic error would exceed.
pub(super) fn gravity_long_run_checks(collisions: u64) -> Vec<Check> {
    let g = "long-run";
    let s = Scene::from_toml(
        include_str!("../../../scenes/gravity-floor.toml"),
        "gravity-floor",
    )
    .expect("the shipped scene is valid");
    let fx = crate::run::Effects {
        rule: Elastic,
        baths: NoBaths,
        flight: crate::effects::Gravity {
            g: s.gravity.expect("the scene has gravity"),
        },
        boundary: crate::effects::Walls::new(s.walls, s.box_l, crate::effects::walls_rng(s.seed)),
    };
    let mut e = Engine::new(
        crate::run::build_system_with(&s, fx).expect("placement"),
        Checker::Off,
    );
    let e0 = total_energy(&e);
    let k0 = e.sys.kinetic_energy();
    let start = std::time::Instant::now();
    run_to(&mut e, collisions);
    let secs = start.elapsed().as_secs_f64();
    let e1 = total_energy(&e);
    let de = (e1 - e0).abs() / e0.abs().max(e1.abs());
    let work = e.sys.tally.field_work.value();
    let dk = ((e.sys.kinetic_energy() - k0) - work).abs() / e0.abs().max(e1.abs());
    let note = format!(
        "scenes/gravity-floor.toml: N = 1296, g = 0.02, hard walls, {} collisions, {} rebasings, {} wall contacts, work of gravity {work:.4}, {secs:.0} s; errors {de:.1e} (total energy), {dk:.1e} (work)",
        e.sys.tally.collisions, e.counts.rebases, e.sys.tally.boundary_contacts
    );
    let exact = |name: &str, m: f64| {
        bound(
            g,
            name,
            m,
            1e-10,
            "energy conservation under gravity (PHYSICS.md §6.3); round-off bound in the module docs",
            note.clone(),
        )
    };
    vec![
        exact(
            "under gravity: relative error of kinetic + potential energy",
            de,
        ),
        exact(
            "under gravity: kinetic energy change minus the booked work, relative",
            dk,
        ),
    ]
}

/// One long sheared run: the relative residuals of the peculiar-energy identity
/// `E_p(t) − E_p(0) = −γ̇ (K + C) − Q`, of the momentum identity
/// `Σ m V_x(t) − Σ m V_x(0) = −γ̇ Σ m Δz` (`Δz` the unwrapped rise of each disk) and of
/// the conservation of `Σ m v_z` (PHYSICS-SHEAR.md §2), with the state check.
struct ShearIdentity {
    energy: f64,
    momentum: f64,
    momentum_z: f64,
    state: Option<String>,
    note: String,
}

fn shear_identity_run<P: PairRule>(rule: P, r: f64, rebase: u64, collisions: u64) -> ShearIdentity {
    let (n, phi, rate) = (400, 0.2, 0.2);
    // A small common z-velocity `VZ` on top of zero total momentum, so that the momentum
    // identity has a steady term besides the crossings: `Σ m V_x` then changes by about
    // `−γ̇ t N m VZ`, which the whole gas carries as a drift along x growing like `γ̇ t VZ`. It must stay slow: with
    // the initial momentum of random velocities (`VZ ~ √(T/N) = 0.1`) the drift of an
    // inelastic gas outgrew its thermal speed within 10⁶ collisions, the cell crossings
    // per collision grew with it (90 after 10⁶, 190 after 5·10⁶ in a box of 160), and a
    // run of 10⁸ collisions would not end. At `VZ = 1e-6` the drift stays near 0.1 over
    // 10⁸ collisions at r = 0.9 (t ≈ 6·10⁵) and the term is about a tenth of
    // `Σ m |V_x|`, ten orders above the bound.
    const VZ: f64 = 1e-6;
    let text = super::shear::usf_scene(phi, r, n, rate, 4.0, 430, 0, collisions, 1.0);
    let s = Scene::from_toml(&text, "shear-identity").expect("validation scenes are valid");
    let sh = s.shear.expect("a sheared scene");
    let fx = crate::run::Effects {
        rule,
        baths: NoBaths,
        flight: crate::effects::Ballistic,
        boundary: crate::effects::LeesEdwards::new(sh.rate, s.box_l, sh.offset),
    };
    let mut sys = crate::run::build_system_with(&s, fx).expect("placement");
    sys.p.iter_mut().for_each(|q| q.v[1] += VZ);
    let start0 = sys.shear_identity_start();
    let mut e = Engine::new(sys, Checker::Off);
    if rebase > 0 {
        e.rebase_every = rebase;
    }
    let every = e.rebase_every;
    let start = std::time::Instant::now();
    run_to(&mut e, collisions);
    let secs = start.elapsed().as_secs_f64();
    let [energy, momentum, momentum_z] = e.sys.shear_identity_residuals(&start0, e.now);
    let note = format!(
        "N = {n}, φ = {phi}, r = {r}, γ̇ = {rate}, common v_z {VZ:e}, {} collisions, {} crossings, rebasing every {every} events ({} rebasings), simulated time {:.4e}, {secs:.0} s; residuals {energy:.1e} (energy), {momentum:.1e} (momentum), {momentum_z:.1e} (z-momentum)",
        e.sys.tally.collisions,
        e.sys.tally.crossings,
        e.counts.rebases,
        e.time()
    );
    ShearIdentity {
        energy,
        momentum,
        momentum_z,
        state: e.check_all().err().map(|x| x.to_string()),
        note,
    }
}

/// Long sheared runs (Lees–Edwards, PHYSICS-SHEAR.md §4.1–§4.2): elastic and at
/// r = 0.9, each with the time rebased at the engine's default interval and every 97
/// events, the identities of §2 within 1e-10 of `E_p + Q` (energy), of `Σ m|V_x|`
/// (momentum) and of `Σ m|v_z|` (z-momentum). Round-off alone grows like `ε √(n/N)·O(10)`: about 5e-13 for `n = 1e8`,
/// `N = 400`; a systematic error of one ulp per collision or per crossing would exceed
/// the bound, and each broken rule of §2 misses it by ten orders of magnitude
/// (tests/shear.rs).
pub(super) fn shear_long_run_checks(collisions: u64) -> Vec<Check> {
    let g = "long-run";
    let mut out = vec![];
    for (r, label) in [(1.0, "r = 1"), (0.9, "r = 0.9")] {
        for rebase in [0, 97] {
            let id = if r == 1.0 {
                shear_identity_run(Elastic, r, rebase, collisions)
            } else {
                shear_identity_run(Constant(r), r, rebase, collisions)
            };
            let every = if rebase == 0 { "default" } else { "97" };
            let src = "PHYSICS-SHEAR.md §2, exact per trajectory; round-off bound in the docs";
            out.push(bound(
                g,
                &format!("sheared, {label}, rebasing {every}: peculiar-energy identity, relative"),
                id.energy,
                1e-10,
                src,
                id.note.clone(),
            ));
            out.push(bound(
                g,
                &format!("sheared, {label}, rebasing {every}: momentum identity, relative"),
                id.momentum,
                1e-10,
                src,
                id.note.clone(),
            ));
            out.push(bound(
                g,
                &format!("sheared, {label}, rebasing {every}: Σ m v_z conserved, relative"),
                id.momentum_z,
                1e-10,
                src,
                id.note.clone(),
            ));
            let ok = id.state.is_none();
            out.push(Check {
                pass: ok,
                measured: if ok { 0.0 } else { 1.0 },
                note: id.state.unwrap_or_else(|| id.note.clone()),
                ..bound(
                    g,
                    &format!("sheared, {label}, rebasing {every}: state check at the end"),
                    0.0,
                    0.0,
                    "exact",
                    String::new(),
                )
            });
        }
    }
    out
}

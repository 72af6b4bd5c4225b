//! Throughput measurements for `edmd bench` and the criterion benches: the systems of
//! the performance targets, each warmed up, then timed over a fixed number of collisions.

use crate::core::cells::{Cells, Neighbourhood};
use crate::core::engine::{Control, Engine, EventCounts, NoObserver, Observer, Stop};
use crate::core::mixgrid::GridChoice;
use crate::effects::{
    Baths, Boundary, Constant, Elastic, Flight, Lines, NoBaths, PairRule, Tc, dynamics_rng,
};
use crate::io::scene::{Checker, Scene};
use crate::observe::Profiles;
use crate::run::build_system;
use serde::Serialize;
use std::time::Instant;

/// One measured system.
#[derive(Clone, Debug, Serialize)]
pub struct BenchResult {
    /// What was run.
    pub name: String,
    /// Particles.
    pub n: usize,
    /// Timed collisions.
    pub collisions: u64,
    /// Wall seconds of the timed part.
    pub seconds: f64,
    /// Process CPU seconds of the timed part.
    pub cpu_seconds: f64,
    /// Collisions per wall second.
    pub collisions_per_second: f64,
    /// Events per wall second (all kinds).
    pub events_per_second: f64,
    /// Collisions per CPU second.
    pub collisions_per_cpu_second: f64,
    /// Events per CPU second (all kinds).
    pub events_per_cpu_second: f64,
    /// Collisions per CPU second of every round, in the order they ran (one entry for a
    /// single run); this result is the median round.
    pub rounds_cpu: Vec<f64>,
    /// Collisions per wall second of the same rounds.
    pub rounds_wall: Vec<f64>,
    /// Event counts of the timed part.
    pub counts: EventCounts,
    /// Engine bytes per particle.
    pub bytes_per_particle: f64,
}

/// `scenes/fig2-r0.95.toml`, the paper's Fig. 2 scene at r = 0.95.
const FIG2_SCENE: &str = include_str!("../../scenes/fig2-r0.95.toml");

/// Scene text of `n` equal disks at area fraction `nu`.
pub fn mono_scene(n: usize, nu: f64, seed: u64) -> String {
    let l = (n as f64 * std::f64::consts::PI / nu).sqrt();
    let place = if nu > 0.45 {
        "[init]\nplacement = \"lattice\"\n"
    } else {
        ""
    };
    format!(
        "version = 1\nseed = {seed}\n[box]\nlx = {l}\nly = {l}\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = {n}\n{place}"
    )
}

/// Scene text of the paper's mixture with optional restitution and baths.
pub fn paper_scene(r: f64, baths: bool, tc: Option<f64>) -> String {
    let mut t = String::from(
        "version = 1\nseed = 1\n[box]\nlx = 160.0\nly = 160.0\n[[species]]\nname = \"small\"\nradius = 1.0\ncount = 1176\n[[species]]\nname = \"large\"\nradius = 2.0\ncount = 120\n",
    );
    t += &format!("[collisions]\nrestitution = {r}\n");
    if let Some(tc) = tc {
        t += &format!("tc = {tc}\n");
    }
    if baths {
        t += "[baths]\n[[baths.line]]\nz = 30.0\ntemperature = 1.0\n[[baths.line]]\nz = 110.0\ntemperature = 1.0\n";
    }
    t
}

/// Warms an engine up for `warm` collisions, then times `timed` more with observer `obs`.
pub fn time_engine<
    P: PairRule<D>,
    B: Baths<D>,
    F: Flight<D>,
    W: Boundary<D>,
    O: Observer<D>,
    const D: usize,
>(
    name: &str,
    e: &mut Engine<P, B, F, W, D>,
    warm: u64,
    timed: u64,
    obs: &mut O,
) -> BenchResult
where
    Cells<D>: Neighbourhood,
{
    let stop = |c| Stop {
        collisions: c,
        time: None,
    };
    e.run(stop(warm), &mut NoObserver, &mut Control::none())
        .expect("bench warm-up");
    let c0 = e.counts;
    let cpu0 = crate::core::cpu::process_seconds();
    let start = Instant::now();
    e.run(stop(warm + timed), obs, &mut Control::none())
        .expect("bench run");
    let secs = start.elapsed().as_secs_f64();
    let cpu = crate::core::cpu::process_seconds() - cpu0;
    let c1 = e.counts;
    let d = EventCounts {
        events: c1.events - c0.events,
        collisions: c1.collisions - c0.collisions,
        cell_crossings: c1.cell_crossings - c0.cell_crossings,
        line_crossings: c1.line_crossings - c0.line_crossings,
        stale: c1.stale - c0.stale,
        rebases: c1.rebases - c0.rebases,
    };
    BenchResult {
        name: name.into(),
        n: e.sys.n(),
        collisions: d.collisions,
        seconds: secs,
        cpu_seconds: cpu,
        collisions_per_second: d.collisions as f64 / secs,
        events_per_second: d.events as f64 / secs,
        collisions_per_cpu_second: d.collisions as f64 / cpu,
        events_per_cpu_second: d.events as f64 / cpu,
        rounds_cpu: vec![d.collisions as f64 / cpu],
        rounds_wall: vec![d.collisions as f64 / secs],
        counts: d,
        bytes_per_particle: e.bytes_per_particle(),
    }
}

/// The elastic engine of scene text `t` after `warm` collisions (for observers that
/// start with the timed part).
fn warmed(t: &str, warm: u64) -> Engine<Elastic, NoBaths> {
    let mut e = engine(t, Elastic, NoBaths);
    e.run(
        Stop {
            collisions: warm,
            time: None,
        },
        &mut NoObserver,
        &mut Control::none(),
    )
    .expect("bench warm-up");
    e
}

/// Builds an engine for a scene text with explicit effects.
pub fn engine<P: PairRule, B: Baths>(text: &str, rule: P, baths: B) -> Engine<P, B> {
    let s = Scene::from_toml(text, "bench").expect("bench scenes are valid");
    Engine::new(
        build_system(&s, rule, baths).expect("placement"),
        Checker::Off,
    )
}

fn lines_for(text: &str) -> Lines {
    let s = Scene::from_toml(text, "bench").expect("valid");
    Lines::new(
        s.lines.clone(),
        s.box_l[1],
        s.reset_distance,
        dynamics_rng(s.seed),
    )
}

/// For each configuration, the median of `rounds` (by collisions per CPU second), with
/// every round's rates in [`BenchResult::rounds_cpu`] and [`BenchResult::rounds_wall`].
/// `rounds[k][i]` is configuration `i` in round `k`.
pub fn median_rounds(rounds: &[Vec<BenchResult>]) -> Vec<BenchResult> {
    let Some(first) = rounds.first() else {
        return vec![];
    };
    (0..first.len())
        .map(|i| {
            let mut v: Vec<&BenchResult> = rounds.iter().map(|r| &r[i]).collect();
            let cpu: Vec<f64> = v.iter().map(|r| r.collisions_per_cpu_second).collect();
            let wall: Vec<f64> = v.iter().map(|r| r.collisions_per_second).collect();
            v.sort_by(|a, b| {
                a.collisions_per_cpu_second
                    .total_cmp(&b.collisions_per_cpu_second)
            });
            let mut m = v[v.len() / 2].clone();
            m.rounds_cpu = cpu;
            m.rounds_wall = wall;
            m
        })
        .collect()
}

/// Largest over configurations of (fastest round / slowest round − 1), in CPU rates.
pub fn round_spread(rows: &[BenchResult]) -> f64 {
    rows.iter()
        .map(|r| {
            let lo = r.rounds_cpu.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = r.rounds_cpu.iter().copied().fold(0.0, f64::max);
            hi / lo - 1.0
        })
        .fold(0.0, f64::max)
}

/// The name of the standard row that times `scenes/fig2-r0.95.toml` with `edmd run`'s
/// production observer.
pub const FIG2_ROW: &str =
    "scenes/fig2-r0.95.toml: baths, r = 0.95, edmd run's production observer";

/// The standard systems of the performance targets, each measured in `rounds`
/// interleaved rounds (every system once per round, so that a slow spell of the machine
/// hits all of them alike); the median round of each is kept. `scale` multiplies the
/// timed collisions (1.0 for `edmd bench`; smaller for a quick look).
pub fn standard(scale: f64, max_n: usize, rounds: usize) -> Vec<BenchResult> {
    let all: Vec<Vec<BenchResult>> = (0..rounds.max(1))
        .map(|_| standard_once(scale, max_n))
        .collect();
    median_rounds(&all)
}

fn standard_once(scale: f64, max_n: usize) -> Vec<BenchResult> {
    let k = |c: f64| (c * scale).max(1000.0) as u64;
    // Warm-ups shrink with the timed part (unchanged at scale 1).
    let w = |c: f64| (c * scale.min(1.0)).max(1000.0) as u64;
    let mut out = vec![];
    let t = paper_scene(0.95, true, None);
    out.push(time_engine(
        "paper mixture, baths, r = 0.95",
        &mut engine(&t, Constant(0.95), lines_for(&t)),
        w(5e5),
        k(5e6),
        &mut NoObserver,
    ));
    let t = paper_scene(1.0, false, None);
    out.push(time_engine(
        "paper mixture, elastic, no baths",
        &mut engine(&t, Elastic, NoBaths),
        w(5e5),
        k(5e6),
        &mut NoObserver,
    ));
    // Size ratio 6: the paper's large-disk area in 13 disks of radius 6, elastic, on the
    // two-level grid the engine takes for it and on one grid.
    let t = "version = 1\nseed = 1\n[box]\nlx = 160.0\nly = 160.0\n[[species]]\nname = \"small\"\nradius = 1.0\ncount = 1176\n[[species]]\nname = \"large\"\nradius = 6.0\nmass = 36.0\ncount = 13\n";
    for (name, grid) in [
        (
            "mixture, size ratio 6, elastic: two-level grid",
            GridChoice::Auto,
        ),
        ("the same on one grid", GridChoice::One),
    ] {
        let s = Scene::from_toml(t, "bench").expect("valid");
        let sys = build_system(&s, Elastic, NoBaths).expect("placement");
        let mut e = Engine::with_grid(sys, Checker::Off, grid);
        out.push(time_engine(name, &mut e, w(5e5), k(5e6), &mut NoObserver));
    }
    {
        let t = FIG2_SCENE;
        let s = Scene::from_toml(t, "bench").expect("valid");
        let mut e = engine(t, Constant(s.restitution), lines_for(t));
        let warm = w(5e5);
        e.run(
            Stop {
                collisions: warm,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .expect("bench warm-up");
        let e0 = e.sys.kinetic_energy();
        let mut prod = crate::run::new_production(&s, e.now, e.sys.tally.collisions, e0);
        out.push(time_engine(FIG2_ROW, &mut e, warm, k(5e6), &mut prod));
    }
    for n in [1296usize, 1_000, 10_000, 100_000, 1_000_000] {
        if n > max_n {
            continue;
        }
        let t = mono_scene(n, 0.2, 1);
        out.push(time_engine(
            &format!("equal disks, elastic, ν = 0.2, N = {n}"),
            &mut engine(&t, Elastic, NoBaths),
            w(2.0 * n as f64),
            k(5e6f64.max(5.0 * n as f64)),
            &mut NoObserver,
        ));
    }
    for nu in [0.05, 0.5] {
        let t = mono_scene(10_000, nu, 1);
        out.push(time_engine(
            &format!("equal disks, elastic, ν = {nu}, N = 10000"),
            &mut engine(&t, Elastic, NoBaths),
            w(2e4),
            k(5e6),
            &mut NoObserver,
        ));
    }
    out.extend(spheres_once(scale, max_n));
    out
}

/// The standard systems of equal spheres alone (`edmd bench --spheres`), in `rounds`
/// interleaved rounds, the median round of each kept.
pub fn spheres(scale: f64, max_n: usize, rounds: usize) -> Vec<BenchResult> {
    let all: Vec<Vec<BenchResult>> = (0..rounds.max(1))
        .map(|_| spheres_once(scale, max_n))
        .collect();
    median_rounds(&all)
}

/// Equal elastic spheres in a periodic cube: 4096 at φ = 0.2 and 0.4, 103 823 at 0.2.
fn spheres_once(scale: f64, max_n: usize) -> Vec<BenchResult> {
    let k = |c: f64| (c * scale).max(1000.0) as u64;
    let w = |c: f64| (c * scale.min(1.0)).max(1000.0) as u64;
    let mut out = vec![];
    for (side, phi) in [(16usize, 0.2), (16, 0.4), (47, 0.2)] {
        let n = side * side * side;
        if n > max_n {
            continue;
        }
        let (p, l) = sphere_lattice(side, phi, 1);
        let sys = crate::core::system::System::new(p, l, vec![1.0], Elastic, NoBaths);
        out.push(time_engine(
            &format!("equal spheres, elastic, φ = {phi}, N = {n}"),
            &mut Engine::new(sys, Checker::Off),
            w(2.0 * n as f64),
            k(5e6f64.max(5.0 * n as f64)),
            &mut NoObserver,
        ));
    }
    out
}

/// `side³` equal spheres (radius 1, mass 1) on a simple cubic lattice in a periodic cube
/// at volume fraction `phi`, with Maxwellian velocities at `T = 1` (seeded; zero total
/// momentum): the 3D bench systems, run after a warm-up of two collisions per sphere
/// that melts the lattice.
pub fn sphere_lattice(
    side: usize,
    phi: f64,
    seed: u64,
) -> (Vec<crate::core::system::Particle<3>>, [f64; 3]) {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = side * side * side;
    let l = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI / phi).cbrt();
    let w = l / side as f64;
    let mut p: Vec<crate::core::system::Particle<3>> = (0..n)
        .map(|k| crate::core::system::Particle {
            x: [
                ((k % side) as f64 + 0.5) * w,
                ((k / side % side) as f64 + 0.5) * w,
                ((k / (side * side)) as f64 + 0.5) * w,
            ],
            v: std::array::from_fn(|_| crate::core::draw::gaussian(&mut rng)),
            t: 0.0,
            radius: 1.0,
            count: 0,
            species: 0,
            mass: 1.0,
        })
        .collect();
    let mean: [f64; 3] = std::array::from_fn(|a| p.iter().map(|q| q.v[a]).sum::<f64>() / n as f64);
    for q in &mut p {
        q.v = std::array::from_fn(|a| q.v[a] - mean[a]);
    }
    (p, [l; 3])
}

/// The cost of each effect alone on the paper's mixture, measured in one run:
/// the bare elastic scene, then with one effect added. Each configuration is timed
/// `rounds` times, round robin (so that a slow spell of the machine hits all of them
/// alike), and the median round (by CPU rate) is kept.
pub fn effects(scale: f64, rounds: usize) -> Vec<BenchResult> {
    let all: Vec<Vec<BenchResult>> = (0..rounds.max(1)).map(|_| effects_once(scale)).collect();
    median_rounds(&all)
}

fn effects_once(scale: f64) -> Vec<BenchResult> {
    let k = (3e6 * scale).max(1000.0) as u64;
    // The warm-up shrinks with the timed part (unchanged at scale 1).
    let warm = (5e5 * scale.min(1.0)).max(1000.0) as u64;
    let mut out = vec![];
    let t = paper_scene(1.0, false, None);
    out.push(time_engine(
        "bare: elastic, no baths, no observer",
        &mut engine(&t, Elastic, NoBaths),
        warm,
        k,
        &mut NoObserver,
    ));
    out.push(time_engine(
        "+ restitution r = 0.999999 (Constant rule; r < 1 code path, same dynamics)",
        &mut engine(&t, Constant(0.999999), NoBaths),
        warm,
        k,
        &mut NoObserver,
    ));
    out.push(time_engine(
        "+ r = 0.999999 TC model, t_c = 1e-5",
        &mut engine(&t, Tc::new(0.999999, 1e-5, 1296), NoBaths),
        warm,
        k,
        &mut NoObserver,
    ));
    let tw = paper_scene(1.0, false, None)
        + "[walls.z]\nlow = { kind = \"hard\" }\nhigh = { kind = \"hard\" }\n";
    let sw = Scene::from_toml(&tw, "bench").expect("valid");
    let walls = crate::effects::Walls::new(sw.walls, sw.box_l, crate::effects::walls_rng(1));
    let fx = crate::run::Effects {
        rule: Elastic,
        baths: NoBaths,
        flight: crate::effects::Ballistic,
        boundary: walls,
    };
    out.push(time_engine(
        "+ elastic hard walls along z (wall contacts instead of periodic images)",
        &mut Engine::new(
            crate::run::build_system_with(&sw, fx).expect("placement"),
            Checker::Off,
        ),
        warm,
        k,
        &mut NoObserver,
    ));
    let fx = crate::run::Effects {
        rule: Elastic,
        baths: NoBaths,
        flight: crate::effects::Gravity { g: [0.0, -0.02] },
        boundary: crate::effects::Walls::new(sw.walls, sw.box_l, crate::effects::walls_rng(1)),
    };
    out.push(time_engine(
        "+ gravity g = 0.02 on the hard walls above (parabolic flights, quadratic crossings)",
        &mut Engine::new(
            crate::run::build_system_with(&sw, fx).expect("placement"),
            Checker::Off,
        ),
        warm,
        k,
        &mut NoObserver,
    ));
    let tv = paper_scene(1.0, false, None)
        + "[walls.z]\nlow = { kind = \"vibrating\", amplitude = 0.005, frequency = 1.0 }\nhigh = { kind = \"hard\" }\n";
    let sv = Scene::from_toml(&tv, "bench").expect("valid");
    let fx = crate::run::Effects {
        rule: Elastic,
        baths: NoBaths,
        flight: crate::effects::Gravity { g: [0.0, -0.02] },
        boundary: crate::effects::Walls::new(sv.walls, sv.box_l, crate::effects::walls_rng(1)),
    };
    out.push(time_engine(
        "+ the floor above vibrating (A = 0.005, f = 1: peak speed 0.03, the same gas; the contact search)",
        &mut Engine::new(
            crate::run::build_system_with(&sv, fx).expect("placement"),
            Checker::Off,
        ),
        warm,
        k,
        &mut NoObserver,
    ));
    out.push(time_engine(
        "+ rough disks, r = β = 1 (elastic rough gas: tangential impulse, spins kept by the rule)",
        &mut engine(
            &t,
            crate::effects::Rough::new(
                Elastic,
                vec![1.0; 4],
                vec![0.5, 0.5],
                crate::effects::rough::Spin::Thermal {
                    temperature: 1.0,
                    seed: 1,
                },
            ),
            NoBaths,
        ),
        warm,
        k,
        &mut NoObserver,
    ));
    let tp = t.replace(
        "[[species]]\nname = \"small\"\nradius = 1.0\ncount = 1176\n[[species]]\nname = \"large\"\nradius = 2.0\ncount = 120\n",
        "[[species]]\nname = \"grains\"\nradius = { distribution = \"uniform\", min = 0.7, max = 1.512 }\ncount = 1296\nclasses = [0.7, 0.9, 1.1, 1.3, 1.512]\n",
    );
    out.push(time_engine(
        "size distribution instead of two sizes (radii uniform in [0.7, 1.512], m = a³, 4 classes; the same ν; cells sized by the largest pair)",
        &mut engine(&tp, Elastic, NoBaths),
        warm,
        k,
        &mut NoObserver,
    ));
    // A sheared box: γ̇ = 0.002 heats the elastic gas by under 1 % over the timed part
    // (a* ≈ 0.01), so the cost is the boundary's (whole-row scans across the sliding
    // plane, crossing events, the sheared image in predictions), not a hotter gas.
    let ts = t.clone() + "[shear]\nrate = 0.002\n";
    let ss = Scene::from_toml(&ts, "bench").expect("valid");
    let fx = crate::run::Effects {
        rule: Elastic,
        baths: NoBaths,
        flight: crate::effects::Ballistic,
        boundary: crate::effects::LeesEdwards::new(0.002, ss.box_l, 0.0),
    };
    out.push(time_engine(
        "+ Lees–Edwards shear γ̇ = 0.002 (sliding images along z: crossing events, whole-row scans across the plane)",
        &mut Engine::new(
            crate::run::build_system_with(&ss, fx).expect("placement"),
            Checker::Off,
        ),
        warm,
        k,
        &mut NoObserver,
    ));
    let tb = paper_scene(1.0, true, None);
    out.push(time_engine(
        "+ two bath lines",
        &mut engine(&tb, Elastic, lines_for(&tb)),
        warm,
        k,
        &mut NoObserver,
    ));
    let mut prof = Profiles::new(80, 160.0, vec![1.0, 8.0], vec![1176, 120], 0.0, 1.0)
        .with_geometry(160.0, 16);
    let mut e = engine(&t, Elastic, NoBaths);
    let r = time_engine("+ profile sampling every 1 τ0", &mut e, warm, k, &mut prof);
    out.push(r);
    let mut press = crate::observe::Pressure::new(
        [160.0, 160.0],
        80,
        vec![1.0, 8.0],
        vec![1176, 120],
        0.0,
        1.0,
    );
    let mut e = engine(&t, Elastic, NoBaths);
    let r = time_engine(
        "+ pressure tensor, P_zz planes, collision frequencies (every collision; sampled every 1 τ0)",
        &mut e,
        warm,
        k,
        &mut press,
    );
    out.push(r);
    let dir = std::env::temp_dir().join(format!("edmd-bench-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("frames.xyz");
    // Frames from the start of the timed part (the warm-up moves the clock).
    let mut e = warmed(&t, warm);
    if let Ok(mut x) = crate::observe::XyzFrames::create(
        &path,
        100.0,
        e.now,
        e.sys.time_offset,
        vec!["small".into(), "large".into()],
        [160.0, 160.0],
        String::new(),
    ) {
        let r = time_engine(
            "+ XYZ frames every 100 τ0 (snapshot output)",
            &mut e,
            warm,
            k,
            &mut x,
        );
        let _ = x.finish();
        out.push(r);
    }
    let _ = std::fs::remove_dir_all(&dir);
    // The production observer of `edmd run` (profiles, pressure and a time-series row
    // every 1 τ0), then the same with each optional observer named.
    for extra in 0..4 {
        let mut s = Scene::from_toml(&t, "bench").expect("valid");
        let name = match extra {
            0 => {
                "+ edmd run's production observer: profiles, pressure, a timeseries.csv row (every 1 τ0)"
            }
            1 => {
                s.rdf = Some(crate::io::scene::RdfSpec {
                    range: 2.0,
                    bins: 50,
                });
                "+ the same with [rdf] (50 bins over 2 small radii beyond contact, every 1 τ0)"
            }
            2 => {
                s.velocities = Some(crate::io::scene::VelocitySpec {
                    bins: 60,
                    c_max: 4.0,
                    per_slice: true,
                });
                "+ the same with [velocities] per_slice (60 bins, every 1 τ0)"
            }
            _ => {
                s.msd = Some(crate::io::scene::MsdSpec {
                    lag_min: 0.04,
                    lag_max: 40.0,
                    per_decade: 10,
                    origin_interval: 4.0,
                    wrapped: false,
                });
                "+ the same with [msd] (lags 0.04…40 τ0, 10 per decade, an origin every 4 τ0)"
            }
        };
        let mut e = warmed(&t, warm);
        let e0 = e.sys.kinetic_energy();
        let mut prod = crate::run::new_production(&s, e.now, e.sys.tally.collisions, e0);
        out.push(time_engine(name, &mut e, warm, k, &mut prod));
    }
    out.push(time_engine(
        "general build: every effect compiled in, chosen at run time (enum dispatch), all off",
        &mut engine(&t, DynRule::Elastic, DynBaths(None)),
        warm,
        k,
        &mut NoObserver,
    ));
    out
}

/// The counterfactual of static dispatch: a pair rule chosen at run time. The engine
/// built with it carries every rule and tests which one applies at every collision.
#[derive(Clone, Debug)]
pub enum DynRule {
    /// `r = 1`.
    Elastic,
    /// Constant `r`.
    Constant(f64),
    /// TC model.
    Tc(Tc),
}

impl PairRule for DynRule {
    #[inline]
    fn restitution(&mut self, i: usize, j: usize, t: f64) -> f64 {
        match self {
            DynRule::Elastic => 1.0,
            DynRule::Constant(r) => *r,
            DynRule::Tc(tc) => PairRule::<2>::restitution(tc, i, j, t),
        }
    }
    fn rebase(&mut self, offset: f64) {
        if let DynRule::Tc(tc) = self {
            PairRule::<2>::rebase(tc, offset);
        }
    }
}

/// Bath lines chosen at run time: every one-particle hook tests whether there are lines.
#[derive(Clone, Debug)]
pub struct DynBaths(pub Option<Lines>);

impl Baths for DynBaths {
    const ACTIVE: bool = true;
    fn init(&mut self, y: &[f64]) {
        if let Some(l) = &mut self.0 {
            l.init(y);
        }
    }
    #[inline]
    fn on_move(&mut self, i: usize, dy: f64) {
        if let Some(l) = &mut self.0 {
            l.on_move(i, dy);
        }
    }
    #[inline]
    fn crossing_time<F: Flight>(&self, i: usize, t: f64, v: [f64; 2], flight: &F) -> f64 {
        match &self.0 {
            Some(l) => l.crossing_time(i, t, v, flight),
            None => f64::INFINITY,
        }
    }
    fn cross(&mut self, i: usize, mass: f64, y: &mut f64, v: &mut [f64; 2]) -> f64 {
        match &mut self.0 {
            Some(l) => l.cross(i, mass, y, v),
            None => 0.0,
        }
    }
    #[inline]
    fn after_collision(&mut self, i: usize, mass: f64, v: &mut [f64; 2]) -> Option<f64> {
        match &mut self.0 {
            Some(l) => l.after_collision(i, mass, v),
            None => None,
        }
    }
    fn slab(&self, i: usize) -> usize {
        self.0.as_ref().map_or(0, |l| l.slab(i))
    }
    fn last_temperature(&self) -> f64 {
        self.0.as_ref().map_or(0.0, |l| l.last_temperature())
    }
    #[inline]
    fn book(&mut self, de: f64) {
        if let Some(l) = &mut self.0 {
            l.book(de);
        }
    }
}

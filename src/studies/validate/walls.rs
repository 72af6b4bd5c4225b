//! Wall and gravity checks (PHYSICS.md §6.1, §6.3): the mechanical route and the
//! equation of state between hard walls, the Knudsen gas between thermal walls,
//! equipartition between thermal walls at one temperature, the barometric law above a
//! thermal floor, and the floor carrying the weight of a gas.

use super::*;
use crate::core::seams::{Ballistic, Boundary};
use crate::effects::{Walls, walls_rng};
use crate::io::scene::{Wall, WallPair};
use crate::run::{Effects, RunOptions, build_system_with, run_scene};

pub(super) const G: &str = "walls";

/// Seed of the suite's Knudsen-gas runs.
pub const KNUDSEN_SEED: u64 = 5;

/// A validation run of `s` with `collisions` production collisions.
pub(super) fn run_for(s: &Scene, collisions: u64) -> crate::run::RunOutput {
    run_scene(
        s,
        RunOptions {
            collisions: Some(collisions),
            ..Default::default()
        },
        &mut Control::none(),
    )
    .expect("validation runs do not fail")
}

/// Elastic gas between hard walls: 1296 disks at ν = 0.2 (the equilibrium scene with
/// walls along z), `collisions` collisions after 2·10⁵. Three checks: the two walls feel
/// the same pressure; `P_zz(z)` by the method of planes equals it at every plane, up to
/// the walls (mechanical route, exact in any state: crossings and forces through each
/// plane, the walls' included; Bonferroni at 1e-4); and it
/// equals Henderson's equation of state at the bulk density of the middle half of the
/// box (the walls adsorb a layer, so the mean density is not the bulk one).
pub fn hard_wall_checks(collisions: u64) -> Vec<Check> {
    let l = box_for(&[(1.0, 1.0, 1296)], 0.2);
    let text = scene_text(
        &[(1.0, 1.0, 1296)],
        l,
        61,
        "[walls.z]\nlow = { kind = \"hard\" }\nhigh = { kind = \"hard\" }\n[run]\nwarmup_collisions = 200000\n[profiles]\nslices = 40\n",
    );
    let s = Scene::from_toml(&text, "hard-walls").expect("valid");
    let out = run_for(&s, collisions);
    let p = &out.summary.pressure;
    let (lo, hi) = (p.walls[0].pressure, p.walls[1].pressure);
    let note = format!(
        "1296 elastic disks, ν = 0.2, hard walls along z (l = {l:.2}), periodic along x, {collisions} collisions, {} blocks",
        p.blocks
    );
    let mut out_checks = vec![check(
        G,
        "floor minus ceiling pressure (hard walls, equilibrium)",
        MeanSe {
            mean: lo.mean - hi.mean,
            se: lo.se.hypot(hi.se),
        },
        0.0,
        0.0,
        "momentum balance (PHYSICS.md §6.1)",
        format!("{note}; floor {:.6}, ceiling {:.6}", lo.mean, hi.mean),
    )];
    let w = MeanSe {
        mean: 0.5 * (lo.mean + hi.mean),
        se: 0.5 * lo.se.hypot(hi.se),
    };
    let ly = s.box_l[1];
    let dz = ly / s.slices as f64;
    let inner: Vec<_> = out.profiles.iter().collect();
    let thr = crate::studies::golden::bonferroni_t(1e-4, inner.len(), (p.blocks - 1) as f64);
    let worst = inner
        .iter()
        .map(|r| ((r.p_zz - w.mean) / r.p_zz_se.hypot(w.se)).abs())
        .fold(0.0, f64::max);
    out_checks.push(bound(
        G,
        "P_zz(z) (method of planes) against the wall pressure: largest |z| of a plane",
        worst,
        thr,
        "mechanical route, PHYSICS.md §6.1",
        format!(
            "{note}; all {} planes, the walls' neighbours included; wall pressure {:.6} ± {:.1e}; threshold Bonferroni at 1e-4, Student t",
            inner.len(),
            w.mean,
            w.se
        ),
    ));
    let mid: Vec<_> = out
        .profiles
        .iter()
        .filter(|r| {
            let z = r.z_paper * s.z_unit;
            z > ly / 4.0 && z < 3.0 * ly / 4.0
        })
        .collect();
    let per = s.n() as f64 / (s.box_l[0] * dz * mid.len() as f64);
    let n_b = mid.iter().map(|r| r.density).sum::<f64>() * per;
    // The slices' density errors are positively correlated (a fixed N): summed.
    let n_se = mid.iter().map(|r| r.density_se).sum::<f64>() * per;
    let nu_b = n_b * std::f64::consts::PI;
    let t = out.summary.energy.r#final / s.n() as f64;
    let zh = theory::henderson_z(nu_b);
    // dP/dn = T d(nZ)/dn: numerically, from Henderson.
    let h = 1e-6;
    let dpdn = t
        * ((n_b + h) * theory::henderson_z((n_b + h) * std::f64::consts::PI)
            - (n_b - h) * theory::henderson_z((n_b - h) * std::f64::consts::PI))
        / (2.0 * h);
    let ratio = MeanSe {
        mean: w.mean / (n_b * t * zh),
        se: (w.se / w.mean).hypot(dpdn * n_se / (n_b * t * zh)) * w.mean / (n_b * t * zh),
    };
    let dth = (zh - theory::virial_z(nu_b)).abs().max(1e-4) / zh;
    out_checks.push(check(
        G,
        "wall pressure over Henderson's P at the bulk density",
        ratio,
        1.0,
        dth,
        "Henderson (PHYSICS.md §2.2) at the density of the middle half",
        format!("{note}; bulk ν = {nu_b:.5}, T = {t:.6}"),
    ));
    out_checks
}

/// Renewal-reward estimate of the long-run time average of a disk's kinetic energy in
/// the Knudsen gas: every flight starts at a wall and, without collisions, its duration
/// `τ = (l_z − 2a)/|v_z|` and energy `E` are known at the moment it starts, so
/// `Σ E τ / Σ τ` over the flights that start in the window is exact in expectation: no
/// flight is cut off at the end, and the initial state (whose slowest disks would keep
/// their start energy for the whole run) never enters. Disks are independent, so the
/// SE comes from 16 groups of disks (`i mod 16`).
struct FlightEnergy {
    start: f64,
    ly: f64,
    mass: f64,
    sums: Vec<(f64, f64)>,
}

impl crate::core::engine::Observer for FlightEnergy {
    fn on_physical(
        &mut self,
        e: crate::core::engine::Physical,
        p: &[crate::core::system::Particle],
    ) {
        if let crate::core::engine::Physical::Boundary { i, t, .. } = e
            && t >= self.start
        {
            let q = &p[i];
            let vn = q.v[1].abs();
            if vn > 0.0 {
                let tau = (self.ly - 2.0 * q.radius) / vn;
                let en = 0.5 * self.mass * (q.v[0] * q.v[0] + q.v[1] * q.v[1]);
                let g = &mut self.sums[i % 16];
                g.0 += en * tau;
                g.1 += tau;
            }
        }
    }
}

/// Runs the disks of `s` without collisions under `flight` between `walls` for `warm`,
/// then for `time` more with the observer `make(now)` builds; returns the observer.
fn ideal_run<F: crate::core::seams::Flight, W: Boundary, O: crate::core::engine::Observer>(
    s: &Scene,
    flight: F,
    walls: W,
    warm: f64,
    time: f64,
    make: impl FnOnce(f64) -> O,
) -> O {
    try_ideal_run(s, flight, walls, warm, time, make).expect("ideal gas runs do not fail")
}

/// [`ideal_run`], returning the run's error (a deliberately broken wall may end it).
pub(super) fn try_ideal_run<
    F: crate::core::seams::Flight,
    W: Boundary,
    O: crate::core::engine::Observer,
>(
    s: &Scene,
    flight: F,
    walls: W,
    warm: f64,
    time: f64,
    make: impl FnOnce(f64) -> O,
) -> Result<O, crate::error::RunError> {
    let fx = Effects {
        rule: Ghost,
        baths: NoBaths,
        flight,
        boundary: walls,
    };
    let mut e = Engine::new(build_system_with(s, fx).expect("placement"), Checker::Off);
    let stop = |t| Stop {
        collisions: u64::MAX,
        time: Some(t),
    };
    e.run(stop(warm), &mut NoObserver, &mut Control::none())?;
    let mut obs = make(e.now);
    e.run(stop(warm + time), &mut obs, &mut Control::none())?;
    Ok(obs)
}

/// Time-average kinetic energy per disk (2D: the temperature) of disks without
/// collisions between the walls `walls`, from the flights that start within `time`
/// after `warm` (see `FlightEnergy`), with its SE over 16 groups of disks.
pub fn ideal_energy<W: Boundary>(s: &Scene, walls: W, warm: f64, time: f64) -> MeanSe {
    let obs = ideal_run(s, Ballistic, walls, warm, time, |now| FlightEnergy {
        start: now,
        ly: s.box_l[1],
        mass: s.species[0].mass,
        sums: vec![(0.0, 0.0); 16],
    });
    let ratios: Vec<f64> = obs.sums.iter().map(|g| g.0 / g.1).collect();
    mean_se(&ratios)
}

/// The Knudsen-gas scene: 400 disks without collisions in a 100 × 40 box between thermal
/// walls at `t1` (floor) and `t2` (ceiling); the suite's seed is 5.
pub fn knudsen_scene(t1: f64, t2: f64, seed: u64) -> Scene {
    let text = format!(
        "version = 1\nseed = {seed}\n[box]\nlx = 100.0\nly = 40.0\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 400\n\
         [walls.z]\nlow = {{ kind = \"thermal\", temperature = {t1} }}\nhigh = {{ kind = \"thermal\", temperature = {t2} }}\n[profiles]\nslices = 10\n"
    );
    Scene::from_toml(&text, "knudsen").expect("valid")
}

/// The Knudsen check with the given walls (the scene's own, or a deliberately broken
/// kind): `⟨E⟩ = √(T1 T2)` per disk, from the flights that start within `time` after
/// `time/10` (renewal-reward, `FlightEnergy`).
pub fn knudsen_check<W: Boundary>(t1: f64, t2: f64, walls: W, time: f64, seed: u64) -> Check {
    let s = knudsen_scene(t1, t2, seed);
    let m = ideal_energy(&s, walls, time / 10.0, time);
    check(
        G,
        &format!(
            "Knudsen gas between thermal walls, T2/T1 = {}: ⟨E⟩/√(T1 T2)",
            t2 / t1
        ),
        MeanSe {
            mean: m.mean / (t1 * t2).sqrt(),
            se: m.se / (t1 * t2).sqrt(),
        },
        1.0,
        0.0,
        "exact for flux-weighted re-emission (PHYSICS.md §6.1)",
        format!(
            "400 disks, collisions off, 100 × 40, flights starting within {time} τ after {} τ (renewal-reward, SE over 16 groups of disks), T1 = {t1}, T2 = {t2}",
            time / 10.0
        ),
    )
}

/// The walls of a scene as its run uses them.
pub fn scene_walls(s: &Scene) -> Walls {
    Walls::new(s.walls, s.box_l, walls_rng(s.seed))
}

/// Thermal walls at one temperature with elastic collisions (300 + 30 disks, mass ratio
/// 8): each species at the wall temperature.
pub fn thermal_equipartition_checks(collisions: u64) -> Vec<Check> {
    let tw = 1.5;
    let wall = Wall::Thermal { temperature: tw };
    let text = scene_text(
        &[(1.0, 1.0, 300), (2.0, 8.0, 30)],
        80.0,
        8,
        "[run]\nwarmup_collisions = 200000\n[profiles]\nslices = 20\n",
    );
    let mut s = Scene::from_toml(&text, "thermal-walls").expect("valid");
    s.walls[1] = Some(WallPair {
        low: wall,
        high: wall,
    });
    let s = s.check().expect("valid");
    let out = run_for(&s, collisions);
    out.summary
        .temperature_by_species
        .iter()
        .map(|(name, t)| {
            check(
                G,
                &format!("species {name} between thermal walls at T_w: T/T_w"),
                MeanSe {
                    mean: t.mean / tw,
                    se: t.se / tw,
                },
                1.0,
                0.0,
                "canonical equilibrium at the wall temperature (PHYSICS.md §6.1)",
                format!(
                    "300 + 30 elastic disks (radii 1, 2; masses 1, 8), 80 × 80, thermal walls along z at {tw}, {collisions} collisions"
                ),
            )
        })
        .collect()
}

pub(super) fn wall_checks(size: Size) -> Vec<Check> {
    let mut out = hard_wall_checks(size.wall_collisions);
    for (t1, t2) in [(1.0, 4.0), (1.0, 9.0)] {
        let s = knudsen_scene(t1, t2, KNUDSEN_SEED);
        out.push(knudsen_check(
            t1,
            t2,
            scene_walls(&s),
            size.knudsen_time,
            KNUDSEN_SEED,
        ));
    }
    out.extend(thermal_equipartition_checks(size.wall_collisions / 2));
    out.extend(gravity_checks(size.knudsen_time, size.wall_collisions / 4));
    out.push(hydrostatic_check(size.wall_collisions));
    for nu in [0.2, 0.4] {
        out.extend(super::wall_contacts::contact_theorem_checks(
            nu,
            size.wall_collisions / 2,
        ));
    }
    out.push(super::wall_contacts::vibrating_input_check_of_scene(
        size.knudsen_time,
    ));
    out
}

/// Fraction of disks of mass `m` at temperature `t` under gravity `g > 0` (downwards)
/// whose centres lie in `[z0, z1]`, the centres confined to `[a, l − a]`: the barometric
/// law `n(z) ∝ exp(−m g z/T)` (PHYSICS.md §6.3) integrated exactly.
pub fn barometric_fraction(z0: f64, z1: f64, a: f64, l: f64, m: f64, g: f64, t: f64) -> f64 {
    let k = m * g / t;
    let (lo, hi) = (z0.max(a), z1.min(l - a));
    if hi <= lo {
        return 0.0;
    }
    // ∫ e^{−k z} over [lo, hi] relative to [a, l − a], written without cancellation.
    let part = (-k * (lo - a)).exp() * (-(-k * (hi - lo)).exp_m1());
    let whole = -(-k * (l - 2.0 * a)).exp_m1();
    part / whole
}

/// The barometric checks' scan of ideal-gas profile rows (unit radius and mass, `z`
/// slices of width `dz` in a box of height `l`, field `g`, floor at `tw`): the largest
/// |z| of a slice's share of the particles against [`barometric_fraction`], the largest
/// |z| of a slice's temperature against `tw` where it holds at least 5 particles on
/// average, and how many slices that was. Disks and spheres alike.
pub(super) fn barometric_scan(
    rows: &[crate::observe::ProfileRow],
    dz: f64,
    l: f64,
    g: f64,
    tw: f64,
) -> (f64, f64, usize) {
    let mut worst_d: f64 = 0.0;
    let mut worst_t: f64 = 0.0;
    let mut nt = 0;
    for (k, r) in rows.iter().enumerate() {
        let want = barometric_fraction(k as f64 * dz, (k + 1) as f64 * dz, 1.0, l, 1.0, g, tw);
        if r.density_se > 0.0 {
            worst_d = worst_d.max(((r.density - want) / r.density_se).abs());
        }
        if r.mean_count >= 5.0 && r.temperature_se > 0.0 {
            worst_t = worst_t.max(((r.temperature - tw) / r.temperature_se).abs());
            nt += 1;
        }
    }
    (worst_d, worst_t, nt)
}

/// Barometric law: 500 disks without collisions above a thermal floor at `T = 1` under
/// `g = 0.05` (gravity length 20), a hard elastic ceiling 100 up: every slice's share of
/// the disks against the exact integral, and every slice's temperature against the
/// floor's (the Maxwell–Boltzmann state is isothermal), Bonferroni at 1e-4 over the
/// slices (temperatures where a slice holds at least 5 disks on average); and, with
/// elastic collisions between hard walls, the floor carrying the weight:
/// floor − ceiling pressure = N m g / l_x (mechanical route, in any state).
pub fn gravity_checks(time: f64, collisions: u64) -> Vec<Check> {
    let g = 0.05;
    let mut out = barometric_checks(crate::effects::Gravity { g: [0.0, -g] }, time);
    out.push(weight_check(g, collisions));
    out
}

/// The barometric checks of [`gravity_checks`] with the given flight (the scene's
/// gravity, or a deliberately wrong one): theory at g = 0.05.
pub fn barometric_checks<F: crate::core::seams::Flight>(flight: F, time: f64) -> Vec<Check> {
    let (g, tw, ly) = (0.05, 1.0, 100.0);
    let text = format!(
        "version = 1\nseed = 12\n[box]\nlx = 100.0\nly = {ly}\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 500\n\
         [walls.z]\nlow = {{ kind = \"thermal\", temperature = {tw} }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.0, -{g}]\n[profiles]\nslices = 20\n"
    );
    let s = Scene::from_toml(&text, "barometric").expect("valid");
    let warm = time / 10.0;
    let prof = ideal_run(&s, flight, scene_walls(&s), warm, time, |now| {
        crate::observe::Profiles::new(20, ly, vec![1.0], vec![500], now, 1.0)
    });
    let rows = prof.table(&["disk".to_string()], 1.0);
    let dz = ly / 20.0;
    // Profiles keep 16 to 32 blocks: 15 degrees of freedom is the conservative choice.
    let thr = crate::studies::golden::bonferroni_t(1e-4, 20, 15.0);
    let (worst_d, worst_t, nt) = barometric_scan(&rows, dz, ly, g, tw);
    let note = format!(
        "500 disks, collisions off, 100 × {ly}, thermal floor T = {tw}, hard ceiling, g = {g} (gravity length {}), {time} τ after {warm} τ, 20 slices",
        tw / g
    );
    let src = "Maxwell–Boltzmann in a uniform field, PHYSICS.md §6.3";
    let mut iso = bound(
        G,
        "isothermal under gravity, T(z) = T_floor: largest |z| of a slice",
        worst_t,
        thr,
        src,
        format!("{note}; {nt} slices with ≥ 5 disks on average"),
    );
    iso.pass &= nt >= 8;
    vec![
        bound(
            G,
            "barometric law n(z) ∝ exp(−m g z/T): largest |z| of a slice",
            worst_d,
            thr,
            src,
            format!("{note}; threshold Bonferroni at 1e-4 over 20 slices"),
        ),
        iso,
    ]
}

/// The weight on the floor: with elastic collisions between hard walls under `g`, the
/// floor's minus the ceiling's pressure is `N m g / l_x`.
fn weight_check(g: f64, collisions: u64) -> Check {
    let text = format!(
        "version = 1\nseed = 13\n[box]\nlx = 60.0\nly = 60.0\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 200\n\
         [walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.0, -{g}]\n\
         [run]\nwarmup_collisions = 50000\n[profiles]\nslices = 10\n"
    );
    let s = Scene::from_toml(&text, "weight").expect("valid");
    let run = run_for(&s, collisions);
    let w = &run.summary.pressure.walls;
    check(
        G,
        "floor minus ceiling pressure over the weight N m g / l_x (elastic gas under gravity)",
        MeanSe {
            mean: (w[0].pressure.mean - w[1].pressure.mean) / (200.0 * g / 60.0),
            se: w[0].pressure.se.hypot(w[1].pressure.se) / (200.0 * g / 60.0),
        },
        1.0,
        0.0,
        "momentum balance (PHYSICS.md §6.1)",
        format!(
            "200 elastic disks, 60 × 60, hard walls, g = {g}, {collisions} collisions; energy budget residual {:.1e}",
            run.summary.energy.relative_residual
        ),
    )
}

/// Hydrostatic balance of the elastic gas of `scenes/gravity-floor.toml` (1296 disks,
/// g = 0.02, hard walls, seed 1, its warm-up) against the local-density integration
/// with Henderson's equation of state at the run's temperature
/// ([`theory::hydrostatic_profile`]): every slice whose centre is at least 5σ above the
/// floor and that holds at least 5 disks on average, Bonferroni at 1e-4 over them, with
/// a theory accuracy of 0.5 % of n (the local-density approximation's gradient
/// corrections, of order (σ/ℓ_g)² ≈ 5e-4 at the gravity length ℓ_g = T/(m g) ≈ 90,
/// times an unknown coefficient; Henderson's own 1e-4).
pub fn hydrostatic_check(collisions: u64) -> Check {
    hydrostatic_check_seeded(collisions, None)
}

/// [`hydrostatic_check`] with another seed (to re-test the check on fresh seeds).
pub fn hydrostatic_check_seeded(collisions: u64, seed: Option<u64>) -> Check {
    let mut s = Scene::from_toml(
        include_str!("../../../scenes/gravity-floor.toml"),
        "gravity-floor",
    )
    .expect("the shipped scene is valid");
    if let Some(seed) = seed {
        s.seed = seed;
    }
    let out = run_for(&s, collisions);
    let t = out.summary.temperature_by_species["disk"].mean;
    let g = -s.gravity.expect("gravity")[1];
    let (lx, ly) = (s.box_l[0], s.box_l[1]);
    let n_tot = s.n() as f64;
    let (prof, h) = theory::hydrostatic_profile(n_tot / lx, 1.0, 1.0, g, t, ly);
    let dz = ly / s.slices as f64;
    // Slice average of the theory over [z0, z1] ∩ [a, l − a].
    let avg = |z0: f64, z1: f64| {
        let (lo, hi) = (z0.max(1.0), z1.min(ly - 1.0));
        let (i0, i1) = (
            ((lo - 1.0) / h) as usize,
            (((hi - 1.0) / h) as usize).min(prof.len() - 1),
        );
        let seg = &prof[i0..=i1];
        seg.iter().sum::<f64>() / seg.len() as f64 * (hi - lo) / (z1 - z0)
    };
    let mut cmp = vec![];
    for (k, r) in out.profiles.iter().enumerate() {
        let zc = (k as f64 + 0.5) * dz;
        if zc >= 11.0 && r.mean_count >= 5.0 {
            let per = n_tot / (lx * dz);
            let n = r.density * per;
            let se = r.density_se * per;
            let nt = avg(k as f64 * dz, (k + 1) as f64 * dz);
            cmp.push((zc, n, se, nt));
        }
    }
    let thr = crate::studies::golden::bonferroni_t(1e-4, cmp.len().max(1), 15.0);
    let delta = 0.005;
    let worst = cmp
        .iter()
        .map(|&(_, n, se, nt)| (n - nt).abs() / ((thr * se).powi(2) + (delta * nt).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let (zw, nw, sew, ntw) = cmp
        .iter()
        .copied()
        .max_by(|a, b| {
            ((a.1 - a.3) / a.2)
                .abs()
                .total_cmp(&((b.1 - b.3) / b.2).abs())
        })
        .unwrap_or((0.0, 0.0, 0.0, 0.0));
    let mut c = bound(
        G,
        "hydrostatic profile against Henderson's local-density integration: largest |n − n_th|/tolerance of a slice",
        worst,
        1.0,
        "dP/dz = −m g n, P = n T Z(ν) (PHYSICS.md §6.3)",
        format!(
            "scenes/gravity-floor.toml, {collisions} collisions, T = {t:.5}; {} slices from z = 11 up with ≥ 5 disks; per slice √((t·SE)² + (0.005 n)²), t Bonferroni at 1e-4; largest |z| {:.2} at z = {zw:.1} (n = {nw:.5} ± {sew:.1e}, theory {ntw:.5})",
            cmp.len(),
            ((nw - ntw) / sew).abs()
        ),
    );
    c.pass &= cmp.len() >= 20;
    c
}

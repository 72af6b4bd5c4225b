//! Checks of hard spheres (d = 3; PHYSICS-3D.md §2, §4): the equation of state against
//! event-driven reference values and Carnahan–Starling, the exact virial–collision
//! identity, Enskog and BMCSL collision rates, Maxwell's energy distribution,
//! equipartition over the axes and the fixed-momentum temperatures, the ideal gas between
//! bath planes (with the disks' speed law shown to fail), the energy budget with bath
//! planes, and a long elastic run at round-off.
//!
//! Every sphere run goes through the same scene files and `run::build_state_with` as
//! `edmd run` does with `dimension = 3`.

use super::baths::RenewalEnergy;
use super::*;
use crate::core::engine::StopReason;
use crate::core::seams::{Boundary, Flight};
use crate::effects::{Ballistic, Periodic};
use crate::run::Effects;
use crate::theory::Sp;
use crate::theory::spheres as th3;
use std::f64::consts::PI;

const G: &str = "spheres";

/// A sphere engine: periodic box, free flight.
pub type SphereEngine<P, B> = Engine<P, B, Ballistic, Periodic, 3>;

/// The text of a sphere scene: `species` as (radius, mass, count) in a cube of side `l`,
/// or in a box `l × l × lz` if `lz` is given.
pub fn sphere_text(
    species: &[(f64, f64, usize)],
    l: f64,
    lz: Option<f64>,
    seed: u64,
    extra: &str,
) -> String {
    let mut t = format!(
        "version = 1\ndimension = 3\nseed = {seed}\n[box]\nlx = {l}\nly = {l}\nlz = {}\n",
        lz.unwrap_or(l)
    );
    for (k, (a, m, n)) in species.iter().enumerate() {
        t += &format!("[[species]]\nname = \"s{k}\"\nradius = {a}\nmass = {m}\ncount = {n}\n");
    }
    t + extra
}

/// Side of the cube that holds `species` at volume fraction `phi`.
pub fn cube_for(species: &[(f64, f64, usize)], phi: f64) -> f64 {
    let v: f64 = species
        .iter()
        .map(|(a, _, n)| 4.0 / 3.0 * PI * a * a * a * *n as f64)
        .sum();
    (v / phi).cbrt()
}

/// The engine of a sphere scene with the given pair rule and baths.
pub fn sphere_engine<P: PairRule<3>, B: Baths<3>>(
    s: &Scene,
    rule: P,
    baths: B,
) -> SphereEngine<P, B> {
    sphere_engine_with(
        s,
        Effects {
            rule,
            baths,
            flight: Ballistic,
            boundary: Periodic,
        },
    )
}

/// The engine of a sphere scene with every seam named.
pub fn sphere_engine_with<P: PairRule<3>, B: Baths<3>, F: Flight<3>, W: Boundary<3>>(
    s: &Scene,
    fx: Effects<P, B, F, W>,
) -> Engine<P, B, F, W, 3> {
    Engine::new(
        crate::run::build_state_with::<3, P, B, F, W>(s, fx).expect("placement"),
        Checker::Off,
    )
}

pub(super) fn run3<P: PairRule<3>, B: Baths<3>>(e: &mut SphereEngine<P, B>, collisions: u64) {
    let why = e
        .run(
            Stop {
                collisions,
                time: None,
            },
            &mut NoObserver,
            &mut Control::none(),
        )
        .expect("validation runs do not fail");
    assert_eq!(why, StopReason::Collisions, "validation run ended early");
}

/// Equilibrium measurements of an elastic sphere gas, one value per block.
struct Equilibrium3 {
    /// `T = 2E/(3(N − 1))` (zero momentum).
    t: f64,
    n: f64,
    volume: f64,
    z_excess: Vec<f64>,
    omega: Vec<Vec<Vec<f64>>>,
    /// `Σ m v_a²/N` per axis at each block's end.
    axis_t: Vec<[f64; 3]>,
    /// `m⟨v²⟩/3` per species at each block's end.
    species_t: Vec<Vec<f64>>,
    /// `m v²/(2T)` of the first species, pooled over the blocks' ends.
    reduced: Vec<f64>,
    collisions: u64,
}

fn equilibrium3(species: &[(f64, f64, usize)], phi: f64, seed: u64, size: Size) -> Equilibrium3 {
    let l = cube_for(species, phi);
    // Random sequential placement jams near φ = 0.38; a simple cubic lattice melts in
    // the warm-up.
    let placement = if phi > 0.3 {
        "[init]\nplacement = \"lattice\"\n"
    } else {
        ""
    };
    let s = Scene::from_toml(&sphere_text(species, l, None, seed, placement), "validate")
        .expect("validation scenes are valid");
    equilibrium_of(&s, size).1
}

/// [`equilibrium3`] of a sphere scene (species as the scene gives them: the size classes
/// of a distribution), with its engine at the end.
fn equilibrium_of(s: &Scene, size: Size) -> (SphereEngine<Elastic, NoBaths>, Equilibrium3) {
    let mut e = sphere_engine(s, Elastic, NoBaths);
    let n = s.n();
    let ns = s.species.len();
    run3(&mut e, 50 * n as u64);
    let t = 2.0 * e.sys.kinetic_energy() / (3.0 * (n as f64 - 1.0));
    let per_block = (size.block_cpp * n as f64 / 2.0) as u64;
    let counts: Vec<f64> = s.species.iter().map(|s| s.count as f64).collect();
    let mut out = Equilibrium3 {
        t,
        n: n as f64,
        volume: s.box_measure(),
        z_excess: vec![],
        omega: vec![vec![vec![]; ns]; ns],
        axis_t: vec![],
        species_t: vec![vec![]; ns],
        reduced: vec![],
        collisions: 0,
    };
    for _ in 0..size.blocks {
        let (c0, v0, t0) = (
            e.sys.tally.pair_collisions.clone(),
            e.sys.tally.virial.value(),
            e.time(),
        );
        let target = e.sys.tally.collisions + per_block;
        run3(&mut e, target);
        let (dv, dt) = (e.sys.tally.virial.value() - v0, e.time() - t0);
        // P V = N T + Σ r·J/(3 Δt): Z − 1 = Σ r·J/(3 N T Δt).
        out.z_excess.push(dv / (3.0 * n as f64 * t * dt));
        let rates = pair_rates(&c0, &e.sys.tally.pair_collisions, &counts, dt);
        for (i, row) in rates.iter().enumerate() {
            for (j, &w) in row.iter().enumerate() {
                out.omega[i][j].push(w);
            }
        }
        let mut axis = [0.0; 3];
        let mut ke = vec![0.0; ns];
        for q in &e.sys.p {
            let k = q.species as usize;
            // The sphere's own mass (a size class holds many).
            let m = q.mass;
            for (a, v) in axis.iter_mut().zip(q.v) {
                *a += m * v * v;
            }
            let v2 = crate::core::kinematics::dot(q.v, q.v);
            ke[k] += m * v2 / 3.0;
            if k == 0 {
                out.reduced.push(0.5 * m * v2 / t);
            }
        }
        out.axis_t.push(axis.map(|a| a / n as f64));
        for k in 0..ns {
            out.species_t[k].push(ke[k] / counts[k]);
        }
    }
    out.collisions = e.sys.tally.collisions;
    (e, out)
}

/// Kolmogorov–Smirnov statistic `√n · sup |F_n − F|` of `x` against Gamma(3/2, 1), the
/// law of `m v²/(2T)` for a Maxwellian in 3D: `F(x) = erf(√x) − 2√(x/π) e^{−x}`.
pub fn ks_gamma32(x: &[f64]) -> f64 {
    super::equilibrium::ks_statistic(x, |xi| {
        statrs::function::erf::erf(xi.sqrt()) - 2.0 * (xi / PI).sqrt() * (-xi).exp()
    })
}

fn scaled(m: MeanSe, f: f64) -> MeanSe {
    MeanSe {
        mean: m.mean * f,
        se: m.se * f,
    }
}

/// The sphere checks of `edmd validate` (shortened by `size` for `cargo test`).
pub fn sphere_checks(size: Size) -> Vec<Check> {
    let mut out = equation_of_state_checks(size);
    out.extend(mixture_checks(size));
    out.extend(polydisperse_checks(size));
    out.push(fixed_momentum_check(size));
    for t2 in [4.0, 9.0] {
        let mut c = bath_plane_check(t2, false, size);
        if t2 == 4.0 {
            let wrong = bath_plane_check(t2, true, size);
            c.note += &format!(
                "; the disks' law √(−ln U) in 3D gives {:.4} ± {:.4} ({:.0} SE off: that check fails)",
                wrong.measured,
                wrong.se,
                (wrong.measured - wrong.theory).abs() / wrong.se
            );
        }
        out.push(c);
    }
    out.push(bath_budget_check(size));
    for t2 in [4.0, 9.0] {
        out.extend(super::spheres_walls::knudsen_checks(1.0, t2, size));
    }
    out.extend(super::spheres_gravity::sphere_wall_checks(size));
    out.extend(super::spheres_hcs::sphere_cooling_checks(
        size,
        SPHERE_COOLING_SEED,
    ));
    out.extend(sphere_long_run_checks(size.long_collisions));
    out
}

/// The first seed of the sphere cooling replicas (designed on seeds 9000 on, at full
/// length and quick; these were run after).
pub const SPHERE_COOLING_SEED: u64 = 7000;

/// Equal spheres at φ = 0.2, 0.3, 0.4: Z against the event-driven values and
/// Carnahan–Starling, the virial–collision identity, the collision frequency against
/// the event-driven values and Enskog, equipartition over the axes, and (φ = 0.2)
/// Maxwell's energy distribution.
fn equation_of_state_checks(size: Size) -> Vec<Check> {
    let mut out = vec![];
    let mono = [(1.0, 1.0, 4000usize)];
    let sigma = 2.0;
    for (k, &(phi, z_md, z_md_se, omega_sigma_md)) in
        th3::EDMD_EQUATION_OF_STATE[..3].iter().enumerate()
    {
        let eq = equilibrium3(&mono, phi, 300 + k as u64, size);
        let note = format!(
            "N = 4000, {} collisions, {} blocks of {} collisions per sphere",
            eq.collisions,
            eq.z_excess.len(),
            size.block_cpp
        );
        let zx = mean_se(&eq.z_excess);
        out.push(check(
            G,
            &format!("Z − 1, equal spheres, φ = {phi}, against event-driven MD"),
            zx,
            z_md - 1.0,
            K_SIGMA * z_md_se,
            "Smallenburg's EDMD, N = 4000 (PHYSICS-3D.md §2); δ_th = 4.5 × its SE",
            note.clone(),
        ));
        let zcs = th3::cs_z(phi);
        out.push(check(
            G,
            &format!("Z − 1, equal spheres, φ = {phi}, against Carnahan–Starling"),
            zx,
            zcs - 1.0,
            0.004 * zcs,
            "Carnahan–Starling (1969); δ_th = 0.4 % of Z (CS lies 0.13–0.30 % below MD)",
            note.clone(),
        ));
        let w = &eq.omega[0][0];
        let ident: Vec<f64> = eq
            .z_excess
            .iter()
            .zip(w)
            .map(|(z, &om)| z - (th3::z_from_collision_rate(sigma, om, 1.0, eq.t) - 1.0))
            .collect();
        out.push(check(
            G,
            &format!("virial − collision identity (Z − 1) − (σω/6)√(πm/T), φ = {phi}"),
            mean_se(&ident),
            0.0,
            0.0,
            "exact in expectation (PHYSICS-3D.md §2)",
            note.clone(),
        ));
        let om = mean_se(w);
        // ω σ √(m/T) of the reference; its SE through the identity, 6/√π that of Z.
        let om_md = omega_sigma_md / sigma * eq.t.sqrt();
        let om_md_se = 6.0 / PI.sqrt() * z_md_se / sigma * eq.t.sqrt();
        out.push(check(
            G,
            &format!("collision frequency ω, φ = {phi}, against event-driven MD"),
            om,
            om_md,
            K_SIGMA * om_md_se,
            "Smallenburg's EDMD (PHYSICS-3D.md §2); δ_th = 4.5 × its SE via the identity",
            note.clone(),
        ));
        let oe = th3::enskog_omega_mono(phi, sigma, eq.t, 1.0);
        out.push(check(
            G,
            &format!("collision frequency ω, φ = {phi}, against Enskog"),
            om,
            oe,
            0.005 * oe,
            "Enskog with the CS contact value; δ_th = 0.5 % (MD lies 0.2–0.34 % above)",
            note.clone(),
        ));
        for (a, name) in [(0, "x"), (1, "y")] {
            let d: Vec<f64> = eq.axis_t.iter().map(|t| t[a] - t[2]).collect();
            out.push(check(
                G,
                &format!("equipartition T_{name} − T_z, φ = {phi}"),
                mean_se(&d),
                0.0,
                0.0,
                "exact",
                note.clone(),
            ));
        }
        if k == 0 {
            let ks = ks_gamma32(&eq.reduced);
            out.push(bound(
                G,
                "KS √n·D of m v²/(2T) against Gamma(3/2, 1), φ = 0.2",
                ks,
                KS_CRIT_1E4,
                "Maxwell (PHYSICS-3D.md §2); two-sided level 1e-4",
                format!(
                    "{} energies from {} snapshots {} collisions per sphere apart",
                    eq.reduced.len(),
                    eq.z_excess.len(),
                    size.block_cpp
                ),
            ));
        }
    }
    out
}

/// The paper's mixture in 3D (size ratio 2, mass ratio 8, 1176 + 120 spheres) at
/// φ = 0.2: Z against BMCSL, the four pair rates against Enskog with BMCSL contact
/// values.
fn mixture_checks(size: Size) -> Vec<Check> {
    let species = [(1.0, 1.0, 1176usize), (2.0, 8.0, 120)];
    let eq = equilibrium3(&species, 0.2, 320, size);
    let note = format!(
        "1176 + 120 spheres, φ = 0.2, {} collisions, {} blocks",
        eq.collisions,
        eq.z_excess.len()
    );
    let sp: Vec<Sp> = species
        .iter()
        .map(|&(a, m, c)| Sp {
            a,
            m,
            n: c as f64 / eq.volume,
            t: eq.t,
        })
        .collect();
    let n_tot: f64 = sp.iter().map(|s| s.n).sum();
    let z_bmcsl = th3::pressure(&sp, 1.0) / (n_tot * eq.t);
    let mut out = vec![check(
        G,
        "Z − 1, paper mixture in 3D, φ = 0.2, against BMCSL",
        mean_se(&eq.z_excess),
        z_bmcsl - 1.0,
        0.004 * z_bmcsl,
        "BMCSL (Mansoori et al. 1971); δ_th = 0.4 % of Z, as for CS",
        note.clone(),
    )];
    let names = ["S", "L"];
    for i in 0..2 {
        for j in 0..2 {
            let w = th3::enskog_omega(&sp, i, j);
            out.push(check(
                G,
                &format!("pair rate ω_{}{}, paper mixture in 3D", names[i], names[j]),
                mean_se(&eq.omega[i][j]),
                w,
                0.005 * w,
                "Enskog with BMCSL contact values (PHYSICS-3D.md §2); δ_th = 0.5 %",
                note.clone(),
            ));
        }
    }
    let _ = eq.n;
    out
}

/// Polydisperse spheres: 2000 radii uniform in [0.7, 1.3] with `m = a³`, two size
/// classes, φ = 0.2, elastic: Z against BMCSL over the sampled radii (binned in 60
/// classes of width 0.01, far finer than the contact values vary), and the two classes'
/// temperatures equal (up to the fixed-momentum constraint, which moves them by
/// `m_k/M` of order 1e-3).
fn polydisperse_checks(size: Size) -> Vec<Check> {
    let text = format!(
        "version = 1\ndimension = 3\nseed = 340\n[box]\nlx = {l}\nly = {l}\nlz = {l}\n\
         [[species]]\nname = \"grains\"\nradius = {{ distribution = \"uniform\", min = 0.7, max = 1.3 }}\n\
         count = 2000\nclasses = [0.7, 1.0, 1.3]\n",
        l = 35.7
    );
    let s = Scene::from_toml(&text, "poly-3d").expect("valid");
    let (e, eq) = equilibrium_of(&s, size);
    let phi = s.packing_fraction();
    let mut bins = vec![(0.0, 0.0, 0usize); 60];
    for q in &e.sys.p {
        let k = (((q.radius - 0.7) / 0.01) as usize).min(59);
        bins[k].0 += q.radius;
        bins[k].1 += q.mass;
        bins[k].2 += 1;
    }
    let sp: Vec<Sp> = bins
        .iter()
        .filter(|b| b.2 > 0)
        .map(|&(a, m, c)| Sp {
            a: a / c as f64,
            m: m / c as f64,
            n: c as f64 / eq.volume,
            t: eq.t,
        })
        .collect();
    let z_bmcsl = th3::pressure(&sp, 1.0) / (eq.n / eq.volume * eq.t);
    let note = format!(
        "2000 spheres, radii uniform in [0.7, 1.3], m = a³, φ = {phi:.4}, {} collisions, {} blocks",
        eq.collisions,
        eq.z_excess.len()
    );
    let ratio: Vec<f64> = eq.species_t[1]
        .iter()
        .zip(&eq.species_t[0])
        .map(|(l, s)| l / s)
        .collect();
    vec![
        check(
            G,
            "Z − 1, polydisperse spheres, against BMCSL",
            mean_se(&eq.z_excess),
            z_bmcsl - 1.0,
            0.004 * z_bmcsl,
            "BMCSL over the sampled radii (PHYSICS-3D.md §2); δ_th = 0.4 % of Z",
            note.clone(),
        ),
        check(
            G,
            "equipartition T_large/T_small class, polydisperse spheres",
            mean_se(&ratio),
            1.0,
            0.002,
            "exact up to the fixed-momentum constraint (δ_th = 2e-3 covers it)",
            note,
        ),
    ]
}

/// Fixed-momentum equipartition: 20 spheres and one ten times heavier in a periodic box
/// with zero total momentum share the energy as `m_k⟨v_k²⟩/3 = T(1 − m_k/M)` (PHYSICS-3D.md
/// §2), so `T_heavy/T_light = (1 − m_h/M)/(1 − m_l/M)`, 0.690 here (1 without the
/// constraint).
fn fixed_momentum_check(size: Size) -> Check {
    let species = [(1.0, 1.0, 20usize), (1.5, 10.0, 1)];
    let l = cube_for(&species, 0.05);
    let s = Scene::from_toml(&sphere_text(&species, l, None, 330, ""), "validate").expect("valid");
    let mut e = sphere_engine(&s, Elastic, NoBaths);
    let n = s.n() as f64;
    run3(&mut e, 2000);
    // Snapshots every collision per sphere, in batches of 100.
    let every = (n / 2.0).ceil() as u64;
    let batches = (size.blocks / 2).max(10);
    let mut ratios = vec![];
    for _ in 0..batches {
        let (mut th, mut tl) = (0.0, 0.0);
        for _ in 0..100 {
            let target = e.sys.tally.collisions + every;
            run3(&mut e, target);
            for q in &e.sys.p {
                let t = q.mass * crate::core::kinematics::dot(q.v, q.v) / 3.0;
                if q.species == 1 {
                    th += t;
                } else {
                    tl += t / 20.0;
                }
            }
        }
        ratios.push(th / tl);
    }
    // The zero-momentum temperatures of the two species at a common T (any dimension).
    let sp = species.map(|(a, m, c)| Sp {
        a,
        m,
        n: c as f64,
        t: 1.0,
    });
    let zm = theory::zero_momentum_temperatures(&sp);
    let theory = zm[1] / zm[0];
    check(
        G,
        "fixed-momentum equipartition T_heavy/T_light, 20 spheres + 1 of mass 10",
        mean_se(&ratios),
        theory,
        0.0,
        "exact: m_k⟨v²⟩/3 = T(1 − m_k/M) (PHYSICS-3D.md §2)",
        format!(
            "φ = 0.05, {batches} batches of 100 snapshots one collision per sphere apart, {} collisions",
            e.sys.tally.collisions
        ),
    )
}

/// The scene of the bath-plane checks: 1296 spheres of radius 1 in a 40 × 40 × 160 box
/// between a plane at z = 30 (`t2`) and one at z = 110 (temperature 1).
fn bath_plane_scene(t2: f64, seed: u64, extra: &str) -> Scene {
    let text = sphere_text(
        &[(1.0, 1.0, 1296)],
        40.0,
        Some(160.0),
        seed,
        &format!(
            "[[baths.line]]\nz = 30.0\ntemperature = {t2}\n[[baths.line]]\nz = 110.0\ntemperature = 1.0\n{extra}"
        ),
    );
    Scene::from_toml(&text, "bath-planes").expect("valid")
}

/// The ideal gas between two bath planes: the time-averaged kinetic energy per sphere,
/// over `√(T1 T2)`, by renewal-reward over complete flights (as the disks' check,
/// `RenewalEnergy`). With `disk_law` the planes draw the disks' speed law instead of
/// the 3D one (a deliberately wrong rule: the check must fail).
pub fn bath_plane_check(t2: f64, disk_law: bool, size: Size) -> Check {
    let s = bath_plane_scene(t2, 331, "");
    let lines = Lines::new(s.lines.clone(), 160.0, 0.0, dynamics_rng(331));
    let lines = if disk_law {
        lines.with_disk_speed_law()
    } else {
        lines
    };
    let mut e = sphere_engine(&s, Ghost, lines);
    let warm = size.ideal_time / 10.0;
    let stop = |t: f64| Stop {
        collisions: u64::MAX,
        time: Some(t),
    };
    let why = e
        .run(stop(warm), &mut NoObserver, &mut Control::none())
        .expect("ideal gas runs do not fail");
    assert_eq!(why, StopReason::Time, "ideal-gas warm-up ended early");
    e.rebase_every = 0;
    let mut obs = RenewalEnergy::new(&e.sys.p, warm, warm + size.ideal_time);
    let why = e
        .run(
            stop(warm + 4.0 * size.ideal_time),
            &mut obs,
            &mut Control::none(),
        )
        .expect("ideal gas runs do not fail");
    assert_eq!(why, StopReason::Time, "ideal-gas run ended early");
    let (m, flights) = obs.average();
    let th = th3::ideal_gas_bath_energy(1.0, t2);
    check(
        G,
        &format!(
            "ideal gas between bath planes ⟨E⟩/√(T1T2), T2/T1 = {t2}{}",
            if disk_law {
                ", the disks' speed law"
            } else {
                ""
            }
        ),
        scaled(m, 1.0 / th),
        1.0,
        0.01,
        "exact time average √(T1T2) with the 3D speed law (PHYSICS-3D.md §4)",
        format!(
            "collisions off, 1296 spheres; renewal-reward over the {flights} complete flights that start in a window of {} time units, spheres with |sin θ| > 0.3; δ_th = 1 % as for disks",
            size.ideal_time
        ),
    )
}

/// The energy budget of inelastic spheres (r = 0.9) between a hot and a cold bath plane,
/// the paper's mixture ratios: `ΔE = bath input − collision loss` to round-off.
fn bath_budget_check(size: Size) -> Check {
    let species = [(1.0, 1.0, 588usize), (2.0, 8.0, 60)];
    let l = 24.0;
    let text = sphere_text(
        &species,
        l,
        Some(96.0),
        332,
        "[collisions]\nrestitution = 0.9\n[[baths.line]]\nz = 18.0\ntemperature = 3.0\n[[baths.line]]\nz = 66.0\ntemperature = 1.0\n",
    );
    let s = Scene::from_toml(&text, "bath-budget").expect("valid");
    let lines = Lines::new(s.lines.clone(), 96.0, s.reset_distance, dynamics_rng(332));
    let mut e = sphere_engine(&s, Constant(0.9), lines);
    let e0 = e.sys.kinetic_energy();
    run3(&mut e, (size.blocks as f64 * size.block_cpp * 324.0) as u64);
    let t = &e.sys.tally;
    let res = (e.sys.kinetic_energy() - e0) - (t.bath_input.value() - t.collision_loss.value());
    let rel = res.abs() / t.gross_flux.value();
    bound(
        G,
        "energy budget with bath planes |ΔE − (in − loss)| / Σ|ΔE|",
        rel,
        1e-9,
        "exact identity (PHYSICS.md §1.1)",
        format!(
            "588 + 60 spheres, r = 0.9, planes at T = 3 and 1, {} collisions, {} plane crossings, {} resets",
            t.collisions, t.line_crossings, t.resets
        ),
    )
}

/// A long elastic run of 4000 spheres at φ = 0.2: energy and momentum at round-off (the
/// bound of the disks' long run: 1e-10, which a systematic error of one ulp per
/// collision would exceed at 10⁸ collisions), and the state check at the end.
pub fn sphere_long_run_checks(collisions: u64) -> Vec<Check> {
    let mono = [(1.0, 1.0, 4000usize)];
    let s = Scene::from_toml(
        &sphere_text(&mono, cube_for(&mono, 0.2), None, 333, ""),
        "long-run-3d",
    )
    .expect("valid");
    let mut e = sphere_engine(&s, Elastic, NoBaths);
    let e0 = e.sys.kinetic_energy();
    let p0 = e.sys.momentum();
    let scale: f64 = e
        .sys
        .p
        .iter()
        .map(|q| q.v.iter().map(|v| v.abs()).sum::<f64>())
        .sum();
    let start = std::time::Instant::now();
    run3(&mut e, collisions);
    let secs = start.elapsed().as_secs_f64();
    let de = (e.sys.kinetic_energy() - e0).abs() / e0;
    let p1 = e.sys.momentum();
    let dp = (0..3).map(|a| (p1[a] - p0[a]).abs()).fold(0.0, f64::max) / scale;
    let overlaps = e.check_all().err().map(|x| x.to_string());
    let note = format!(
        "N = 4000 spheres, φ = 0.2, {} collisions, {} rebasings, simulated time {:.4e}, {secs:.0} s",
        e.sys.tally.collisions,
        e.counts.rebases,
        e.time()
    );
    let ok = overlaps.is_none();
    vec![
        bound(
            G,
            "long run: relative energy error |E − E0|/E0, spheres",
            de,
            1e-10,
            "energy conservation; round-off bound of the disks' long run",
            note.clone(),
        ),
        bound(
            G,
            "long run: momentum drift / Σ|v|, spheres",
            dp,
            1e-10,
            "momentum conservation; round-off bound",
            note.clone(),
        ),
        Check {
            pass: ok,
            measured: if ok { 0.0 } else { 1.0 },
            note: overlaps.unwrap_or_else(|| note.clone()),
            ..bound(
                G,
                "long run: state check at the end, spheres (overlaps, finiteness, cells, events in the past)",
                0.0,
                0.0,
                "exact",
                String::new(),
            )
        },
    ]
}

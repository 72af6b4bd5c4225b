//! Walls and gravity for spheres (PHYSICS-3D.md §4): the floor carrying the weight, the
//! barometric law and isothermal state of an ideal gas over a thermal floor, the
//! hydrostatic profile of a dense gas against Carnahan–Starling, the contact
//! theorem at hard walls, and a box closed by walls on all three axes.

use super::spheres::{cube_for, sphere_engine_with, sphere_text};
use super::walls::run_for;
use super::*;
use crate::core::seams::Flight;
use crate::effects::{Gravity, Walls, walls_rng};
use crate::run::Effects;
use crate::theory::spheres as th3;

const G: &str = "spheres";

/// The wall and gravity checks of spheres: weight, barometric, isothermal, hydrostatic
/// and the contact theorem (two routes).
pub fn sphere_wall_checks(size: Size) -> Vec<Check> {
    let mut out = vec![weight_check3(0.05, size.wall_collisions / 4)];
    out.extend(barometric_checks3(
        Gravity {
            g: [0.0, 0.0, -0.05],
        },
        size.knudsen_time,
    ));
    out.push(hydrostatic_check3(size.wall_collisions / 2));
    out.extend(contact_theorem_checks3(size.wall_collisions / 2));
    out.push(closed_box_check(size.wall_collisions / 4));
    out
}

/// A closed cube: 660 elastic spheres (φ = 0.2) between hard walls along all three axes
/// of a cube of side 24 (seed 365), `collisions` after 10⁵: by the cube's symmetry every
/// wall feels the same mean force, so the y and z walls' pressure equals the x walls'
/// (exact), the largest |z| of the four deviations (each y or z wall against the mean of
/// the two x walls, SEs in quadrature) against 4.5. A box that is not a cube does not
/// have that symmetry: a wall's mean pressure is the bulk pressure minus the wall
/// tension times its perimeter over its area (the first design, 24 × 20 × 28 at seed
/// 364, gave y 1.1 % above and z 0.8 % below x at the quick length, in the order of
/// those ratios), which is why the cube.
pub fn closed_box_check(collisions: u64) -> Check {
    let (lx, ly, lz) = (24.0, 24.0, 24.0);
    let n = (0.2 * lx * ly * lz / (4.0 / 3.0 * std::f64::consts::PI)).round() as usize;
    let hard = "low = { kind = \"hard\" }\nhigh = { kind = \"hard\" }\n";
    let text = format!(
        "version = 1\ndimension = 3\nseed = 365\n[box]\nlx = {lx}\nly = {ly}\nlz = {lz}\n[[species]]\nname = \"s\"\nradius = 1.0\ncount = {n}\n\
         [walls.x]\n{hard}[walls.y]\n{hard}[walls.z]\n{hard}[run]\nwarmup_collisions = 100000\n"
    );
    let s = Scene::from_toml(&text, "closed-box-3d").expect("valid");
    let run = run_for(&s, collisions);
    let w = &run.summary.pressure.walls;
    let px = MeanSe {
        mean: 0.5 * (w[0].pressure.mean + w[1].pressure.mean),
        se: 0.5 * w[0].pressure.se.hypot(w[1].pressure.se),
    };
    let others = &w[2..];
    let zmax = others
        .iter()
        .map(|o| (o.pressure.mean - px.mean).abs() / o.pressure.se.hypot(px.se))
        .fold(0.0, f64::max);
    let names: Vec<String> = w
        .iter()
        .map(|o| format!("{} {:.5}", o.wall, o.pressure.mean))
        .collect();
    bound(
        G,
        "closed cube of spheres: the y and z walls' pressure against the x walls', largest |z|",
        zmax,
        K_SIGMA,
        "the cube's symmetry (the mean force on every wall), exact",
        format!(
            "{n} elastic spheres, φ = 0.2, {lx} × {ly} × {lz}, hard walls on all three axes, seed 365, {collisions} collisions after 10⁵; walls: {}",
            names.join(", ")
        ),
    )
}

/// The weight on the floor: 300 elastic spheres between hard walls along z in a
/// 20 × 20 × 40 box under `g` (seed 360): the floor's minus the ceiling's pressure is
/// `N m g/(l_x l_y)` (momentum balance, exact in any state).
fn weight_check3(g: f64, collisions: u64) -> Check {
    let text = sphere_text(
        &[(1.0, 1.0, 300)],
        20.0,
        Some(40.0),
        360,
        &format!(
            "[walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.0, 0.0, -{g}]\n[run]\nwarmup_collisions = 50000\n[profiles]\nslices = 10\n"
        ),
    );
    let s = Scene::from_toml(&text, "weight-3d").expect("valid");
    let run = run_for(&s, collisions);
    let w = &run.summary.pressure.walls;
    let weight = 300.0 * g / (20.0 * 20.0);
    check(
        G,
        "floor minus ceiling pressure over the weight N m g/(l_x l_y), spheres",
        MeanSe {
            mean: (w[0].pressure.mean - w[1].pressure.mean) / weight,
            se: w[0].pressure.se.hypot(w[1].pressure.se) / weight,
        },
        1.0,
        0.0,
        "momentum balance (PHYSICS-3D.md §4), exact",
        format!(
            "300 elastic spheres, 20 × 20 × 40, hard walls along z, g = {g}, seed 360, {collisions} collisions after 5·10⁴; energy budget residual {:.1e}",
            run.summary.energy.relative_residual
        ),
    )
}

/// Barometric law for spheres: 400 spheres without collisions above a thermal floor at
/// `T = 1` under `g = 0.05` (gravity length 20), a hard ceiling 100 up, in a 30 × 30 ×
/// 100 box (seed 361), run for `time` after `time/10`, 20 slices: every slice's share of
/// the spheres against the exact integral and every slice's temperature `m⟨v²⟩/3`
/// against the floor's, Bonferroni at 1e-4 over the slices (temperatures where a slice
/// holds at least 5 spheres on average). `flight` is the scene's gravity, or a wrong one
/// to show the check failing.
pub fn barometric_checks3<F: Flight<3>>(flight: F, time: f64) -> Vec<Check> {
    let (g, tw, lz) = (0.05, 1.0, 100.0);
    let text = sphere_text(
        &[(1.0, 1.0, 400)],
        30.0,
        Some(lz),
        361,
        &format!(
            "[collisions]\nenabled = false\n[walls.z]\nlow = {{ kind = \"thermal\", temperature = {tw} }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.0, 0.0, -{g}]\n[run]\nstop_time = {time}\n[profiles]\nslices = 20\n"
        ),
    );
    let s = Scene::from_toml(&text, "barometric-3d").expect("valid");
    let walls = Walls::new(s.walls, s.box_l, walls_rng(s.seed));
    let mut e = sphere_engine_with(
        &s,
        Effects {
            rule: Ghost,
            baths: NoBaths,
            flight,
            boundary: walls,
        },
    );
    let stop = |t: f64| Stop {
        collisions: u64::MAX,
        time: Some(t),
    };
    let warm = time / 10.0;
    e.run(stop(warm), &mut NoObserver, &mut Control::none())
        .expect("ideal gas runs do not fail");
    e.rebase_every = 0;
    let mut prof =
        crate::observe::Profiles::new(20, lz, vec![1.0], vec![400], e.now, 1.0).with_depth(30.0);
    e.run(stop(warm + time), &mut prof, &mut Control::none())
        .expect("ideal gas runs do not fail");
    let rows = prof.table(&["sphere".to_string()], 1.0);
    let dz = lz / 20.0;
    // Profiles keep 16 to 32 blocks: 15 degrees of freedom is the conservative choice.
    let thr = crate::studies::golden::bonferroni_t(1e-4, 20, 15.0);
    let (worst_d, worst_t, nt) = super::walls::barometric_scan(&rows, dz, lz, g, tw);
    let note = format!(
        "400 spheres, collisions off, 30 × 30 × {lz}, thermal floor T = {tw}, hard ceiling, g = {g} (gravity length {}), seed 361, {time} τ after {warm} τ, 20 slices",
        tw / g
    );
    let src = "Maxwell–Boltzmann in a uniform field (PHYSICS-3D.md §4)";
    let mut iso = bound(
        G,
        "isothermal under gravity, spheres, T(z) = T_floor: largest |z| of a slice",
        worst_t,
        thr,
        src,
        format!("{note}; {nt} slices with ≥ 5 spheres on average"),
    );
    iso.pass &= nt >= 8;
    vec![
        bound(
            G,
            "barometric law for spheres, n(z) ∝ exp(−m g z/T): largest |z| of a slice",
            worst_d,
            thr,
            src,
            format!("{note}; threshold Bonferroni at 1e-4 over 20 slices"),
        ),
        iso,
    ]
}

/// Hydrostatic balance of an elastic sphere gas: 1200 spheres between hard walls along
/// z in a 16 × 16 × 100 box under `g = 0.01` (seed 362; φ about 0.21 at z = 12 and 0.18
/// at z = 88: the dense gas's compressibility makes the drop four times smaller than
/// the barometric one), `collisions` after 2·10⁵. Against the local-density
/// integration with Carnahan–Starling at the run's temperature
/// ([`th3::hydrostatic_profile3`]), normalised to the spheres counted in the compared
/// slices (so that the layers the walls adsorb, which the local-density approximation
/// does not describe, do not enter): every slice at least 5σ from both walls,
/// Bonferroni at 1e-4 over them, with a theory accuracy of 0.5 % of n (CS's 0.3 % in
/// the pressure at these densities, and gradient corrections of order
/// (σ/ℓ_g)² = 4e-4 at the gravity length ℓ_g = 100).
pub fn hydrostatic_check3(collisions: u64) -> Check {
    let (n_s, lxy, lz, g) = (1200usize, 16.0, 100.0, 0.01);
    let slices = 50;
    let text = sphere_text(
        &[(1.0, 1.0, n_s)],
        lxy,
        Some(lz),
        362,
        &format!(
            "[walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n[gravity]\ng = [0.0, 0.0, -{g}]\n[run]\nwarmup_collisions = 200000\n[profiles]\nslices = {slices}\n"
        ),
    );
    let s = Scene::from_toml(&text, "hydrostatic-3d").expect("valid");
    let out = run_for(&s, collisions);
    let t = out.summary.temperature_by_species["s0"].mean;
    let dz = lz / slices as f64;
    let per = n_s as f64 / (lxy * lxy * dz);
    let (z_lo, z_hi) = (1.0 + 10.0, lz - 1.0 - 10.0);
    let rows: Vec<(usize, f64, f64)> = out
        .profiles
        .iter()
        .enumerate()
        .filter(|(k, _)| *k as f64 * dz >= z_lo - 1e-9 && (*k + 1) as f64 * dz <= z_hi + 1e-9)
        .map(|(k, r)| (k, r.density * per, r.density_se * per))
        .collect();
    let (k0, k1) = (rows[0].0, rows[rows.len() - 1].0 + 1);
    let (z0, z1) = (k0 as f64 * dz, k1 as f64 * dz);
    let sub = 20;
    let steps = (k1 - k0) * sub;
    // Slice means of the profile from n(z0) = n0 (Simpson-free: the mean of the
    // midpoints of `sub` sub-intervals, error (dz/sub)² n''/24, negligible).
    let slice_means = |n0: f64| -> Vec<f64> {
        let p = th3::hydrostatic_profile3(n0, [z0, z1], steps, 2.0, g / t);
        (0..k1 - k0)
            .map(|j| {
                (0..sub)
                    .map(|i| 0.5 * (p[j * sub + i] + p[j * sub + i + 1]))
                    .sum::<f64>()
                    / sub as f64
            })
            .collect()
    };
    let measured: f64 = rows.iter().map(|r| r.1).sum();
    let (mut lo, mut hi) = (0.0, 0.9 / (std::f64::consts::PI / 6.0 * 8.0));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if slice_means(mid).iter().sum::<f64>() < measured {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let th = slice_means(0.5 * (lo + hi));
    let thr = crate::studies::golden::bonferroni_t(1e-4, rows.len(), 15.0);
    let delta = 0.005;
    let (mut worst, mut at) = (0.0f64, (0.0, 0.0, 0.0, 0.0));
    for (j, &(k, n, se)) in rows.iter().enumerate() {
        let x = (n - th[j]).abs() / ((thr * se).powi(2) + (delta * th[j]).powi(2)).sqrt();
        if x > worst {
            worst = x;
            at = ((k as f64 + 0.5) * dz, n, se, th[j]);
        }
    }
    let phi = |n: f64| std::f64::consts::PI / 6.0 * 8.0 * n;
    let mut c = bound(
        G,
        "hydrostatic profile of spheres against Carnahan–Starling: largest |n − n_th|/tolerance of a slice",
        worst,
        1.0,
        "dP/dz = −m g n, P = n T Z_CS(φ) (PHYSICS-3D.md §4)",
        format!(
            "{n_s} elastic spheres, {lxy} × {lxy} × {lz}, hard walls, g = {g}, seed 362, {collisions} collisions after 2·10⁵, T = {t:.5}; {} slices of {dz} from z = {z0} to {z1} (φ {:.3} to {:.3}), normalised to their count; per slice √((t·SE)² + (0.005 n)²), t Bonferroni at 1e-4; worst at z = {:.1} (n = {:.5} ± {:.1e}, theory {:.5})",
            rows.len(),
            phi(th[0]),
            phi(th[th.len() - 1]),
            at.0,
            at.1,
            at.2,
            at.3
        ),
    );
    c.pass &= rows.len() >= 30;
    c
}

/// Contact theorem for spheres: 1500 elastic spheres between hard walls along z at
/// φ = 0.2 (cube of side 31.5, seed 363), `collisions` after 2·10⁵; the density of
/// centres in slices 0.05 wide, the contact value `n_c` the quadratic through the 12
/// slices within 0.6 of contact extrapolated to `z = a`, averaged over both walls. Two
/// checks: `n_c T` against the walls' measured pressure (exact in equilibrium; allowance
/// the extrapolation's bias, the cubic's difference), and against Carnahan–Starling at
/// the bulk density of the middle half (δ_th 0.3 %, CS's accuracy at φ ≤ 0.45,
/// PHYSICS-3D.md §2).
pub fn contact_theorem_checks3(collisions: u64) -> Vec<Check> {
    let species = [(1.0, 1.0, 1500usize)];
    let l = cube_for(&species, 0.2);
    let w = 0.05;
    let slices = (l / w).round() as usize;
    let text = sphere_text(
        &species,
        l,
        None,
        363,
        &format!(
            "[walls.z]\nlow = {{ kind = \"hard\" }}\nhigh = {{ kind = \"hard\" }}\n[run]\nwarmup_collisions = 200000\nsample_interval = 0.25\n[profiles]\nslices = {slices}\n"
        ),
    );
    let s = Scene::from_toml(&text, "contact-theorem-3d").expect("valid");
    let out = run_for(&s, collisions);
    let dz = l / slices as f64;
    let n = s.n() as f64;
    let per = n / (l * l * dz);
    let a = 1.0;
    let t = 2.0 * out.summary.energy.r#final / (3.0 * n);
    let (n_c, bias) = super::wall_contacts::contact_density(&out.profiles, dz, per, l, a);
    let p = &out.summary.pressure;
    let (lo, hi) = (p.walls[0].pressure, p.walls[1].pressure);
    let pw = MeanSe {
        mean: 0.5 * (lo.mean + hi.mean),
        se: 0.5 * lo.se.hypot(hi.se),
    };
    let ratio = |num: MeanSe, den: f64, den_rel: f64| MeanSe {
        mean: num.mean * t / den,
        se: (num.se / num.mean).hypot(den_rel) * num.mean * t / den,
    };
    let note = format!(
        "1500 elastic spheres, φ = 0.2, hard walls along z (l = {l:.2}), seed 363, {collisions} collisions, {} blocks; slices {dz:.4} wide; n_c = {:.5} ± {:.1e} (cubic − quadratic {bias:.1e}), T = {t:.6}, wall pressure {:.6} ± {:.1e}",
        p.blocks, n_c.mean, n_c.se, pw.mean, pw.se
    );
    let mut checks = vec![check(
        G,
        "contact theorem for spheres: n_c T over the wall pressure",
        ratio(n_c, pw.mean, pw.se / pw.mean),
        1.0,
        bias / n_c.mean,
        "contact theorem (PHYSICS-3D.md §4), exact; allowance: the extrapolation's bias",
        note.clone(),
    )];
    let (n_b, n_b_se) = super::wall_contacts::bulk_density(&out.profiles, dz, per, l);
    let phi_of = |n: f64| std::f64::consts::PI / 6.0 * 8.0 * n;
    let p_cs = |n: f64| n * t * th3::cs_z(phi_of(n));
    let h = 1e-7;
    let dpdn = (p_cs(n_b + h) - p_cs(n_b - h)) / (2.0 * h);
    let pc = p_cs(n_b);
    checks.push(check(
        G,
        "contact theorem for spheres: n_c T over Carnahan–Starling's P at the bulk density",
        ratio(n_c, pc, dpdn * n_b_se / pc),
        1.0,
        0.003_f64.hypot(bias / n_c.mean),
        "contact theorem with Carnahan–Starling (PHYSICS-3D.md §2, §4)",
        format!("{note}; bulk φ = {:.5}", phi_of(n_b)),
    ));
    checks
}

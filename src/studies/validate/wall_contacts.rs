//! Checks at the wall contacts themselves (PHYSICS.md §6.1, §6.2): the contact theorem
//! between hard walls, and the energy a vibrating floor gives per contact in a dilute
//! gas.

use super::walls::{G, run_for, scene_walls, try_ideal_run};
use super::*;
use crate::core::seams::{Ballistic, Boundary};
use crate::observe::stats::extrapolation_weights;

/// Seed of the suite's dilute vibrating-floor runs.
pub const VIBRATION_SEED: u64 = 13;

/// Seed of the suite's contact-theorem runs.
pub const CONTACT_SEED: u64 = 71;

/// Contact theorem (PHYSICS.md §6.1): an elastic gas of 1296 disks between hard walls
/// along z at area fraction `nu`, `collisions` collisions after 2·10⁵. The density of
/// centres is histogrammed in slices of width 0.05 (a fortieth of a diameter);
/// the contact value `n_c` is the least-squares quadratic through the 12 slices within
/// 0.6 of contact (`z = a`), extrapolated to contact, averaged over floor and ceiling.
/// Two checks: `n_c T` against the walls' measured pressure (the impulse they give per
/// unit time and length; exact in equilibrium, so the only allowance beyond 4.5 SE is
/// the extrapolation's bias, estimated as the difference from a cubic through the same
/// slices), and against Henderson's equation of state at the bulk density (the middle
/// half of the box; Henderson's accuracy as in the wall-pressure check).
pub fn contact_theorem_checks(nu: f64, collisions: u64) -> Vec<Check> {
    contact_theorem_checks_with(nu, collisions, 1.0)
}

/// [`contact_theorem_checks`] with walls of restitution `r_w` (1 for the check; below 1
/// the deliberately broken case: walls that take energy, where the theorem's
/// equilibrium does not hold).
pub fn contact_theorem_checks_with(nu: f64, collisions: u64, r_w: f64) -> Vec<Check> {
    let species = [(1.0, 1.0, 1296)];
    let l = box_for(&species, nu);
    let w = 0.05;
    let slices = (l / w).round() as usize;
    let text = scene_text(
        &species,
        l,
        CONTACT_SEED,
        &format!(
            "[walls.z]\nlow = {{ kind = \"hard\", restitution = {r_w:?} }}\nhigh = {{ kind = \"hard\", restitution = {r_w:?} }}\n[run]\nwarmup_collisions = 200000\nsample_interval = 0.25\n[profiles]\nslices = {slices}\n"
        ),
    );
    let s = Scene::from_toml(&text, "contact-theorem").expect("valid");
    let out = run_for(&s, collisions);
    let dz = s.box_l[1] / slices as f64;
    let n = s.n() as f64;
    let per = n / (s.box_l[0] * dz);
    let a = 1.0;
    let t = out.summary.energy.r#final / n;
    let (n_c, bias) = contact_density(&out.profiles, dz, per, s.box_l[1], a);
    let p = &out.summary.pressure;
    let (lo, hi) = (p.walls[0].pressure, p.walls[1].pressure);
    let pw = MeanSe {
        mean: 0.5 * (lo.mean + hi.mean),
        se: 0.5 * lo.se.hypot(hi.se),
    };
    let ratio = MeanSe {
        mean: n_c.mean * t / pw.mean,
        se: (n_c.se / n_c.mean).hypot(pw.se / pw.mean) * n_c.mean * t / pw.mean,
    };
    let note = format!(
        "1296 elastic disks, ν = {nu}, hard walls along z (l = {l:.2}), {collisions} collisions, {} blocks; slices {dz:.4} wide; n_c = {:.5} ± {:.1e} (cubic − quadratic {bias:.1e}), T = {t:.6}, wall pressure {:.6} ± {:.1e}",
        p.blocks, n_c.mean, n_c.se, pw.mean, pw.se
    );
    let mut checks = vec![check(
        G,
        &format!("contact theorem: n_c T over the wall pressure, ν = {nu}"),
        ratio,
        1.0,
        bias / n_c.mean,
        "contact theorem (PHYSICS.md §6.1), exact; allowance: the extrapolation's bias",
        note.clone(),
    )];
    let (n_b, n_b_se) = bulk_density(&out.profiles, dz, per, s.box_l[1]);
    let nu_b = n_b * std::f64::consts::PI * a * a;
    let zh = theory::henderson_z(nu_b);
    let ph = n_b * t * zh;
    let h = 1e-6;
    let dpdn = t
        * ((n_b + h) * theory::henderson_z((n_b + h) * std::f64::consts::PI)
            - (n_b - h) * theory::henderson_z((n_b - h) * std::f64::consts::PI))
        / (2.0 * h);
    let r2 = MeanSe {
        mean: n_c.mean * t / ph,
        se: (n_c.se / n_c.mean).hypot(dpdn * n_b_se / ph) * n_c.mean * t / ph,
    };
    let dth = (zh - theory::virial_z(nu_b)).abs().max(1e-4) / zh;
    checks.push(check(
        G,
        &format!("contact theorem: n_c T over Henderson's P at the bulk density, ν = {nu}"),
        r2,
        1.0,
        dth.hypot(bias / n_c.mean),
        "contact theorem with Henderson (PHYSICS.md §2.2, §6.1)",
        format!("{note}; bulk ν = {nu_b:.5}"),
    ));
    checks
}

/// The bulk number density of the middle half of a box of height `l` between walls,
/// from slices of width `dz` (densities times `per`), with its SE: the slices' errors
/// taken as independent (thin slices; the contact value's SE dominates the ratios it
/// enters). Disks and spheres alike.
pub(super) fn bulk_density(
    profiles: &[crate::observe::ProfileRow],
    dz: f64,
    per: f64,
    l: f64,
) -> (f64, f64) {
    let mid: Vec<_> = profiles
        .iter()
        .enumerate()
        .filter(|(k, _)| {
            let z = (*k as f64 + 0.5) * dz;
            z > l / 4.0 && z < 3.0 * l / 4.0
        })
        .map(|(_, r)| r)
        .collect();
    let n_b = mid.iter().map(|r| r.density).sum::<f64>() * per / mid.len() as f64;
    let n_b_se = mid
        .iter()
        .map(|r| r.density_se * r.density_se)
        .sum::<f64>()
        .sqrt()
        * per
        / mid.len() as f64;
    (n_b, n_b_se)
}

/// The contact density of centres at hard walls along the vertical (`0` and `l`), from
/// slices of width `dz` (densities times `per` are number densities): at each wall the
/// least-squares quadratic through the slices wholly within `[a, a + 0.6]` of it,
/// extrapolated to contact `z = a`, and the mean of the two walls with its SE; also the
/// mean |cubic − quadratic| of the two extrapolations (the fit's bias estimate). Disks
/// and spheres alike.
pub(super) fn contact_density(
    profiles: &[crate::observe::ProfileRow],
    dz: f64,
    per: f64,
    l: f64,
    a: f64,
) -> (MeanSe, f64) {
    // Slices wholly within [a, a + 0.6] from each wall, in the distance from the wall.
    let near = |from_floor: bool| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut x, mut y, mut e) = (vec![], vec![], vec![]);
        for (k, r) in profiles.iter().enumerate() {
            let (lo, hi) = (k as f64 * dz, (k + 1) as f64 * dz);
            let (lo, hi) = if from_floor {
                (lo, hi)
            } else {
                (l - hi, l - lo)
            };
            if lo >= a && hi <= a + 0.6 {
                x.push(0.5 * (lo + hi));
                y.push(r.density * per);
                e.push(r.density_se * per);
            }
        }
        (x, y, e)
    };
    let mut nc = Vec::new();
    let mut bias = Vec::new();
    for floor in [true, false] {
        let (x, y, e) = near(floor);
        let c2 = extrapolation_weights(&x, a, 2);
        let c3 = extrapolation_weights(&x, a, 3);
        let v2: f64 = c2.iter().zip(&y).map(|(c, y)| c * y).sum();
        let v3: f64 = c3.iter().zip(&y).map(|(c, y)| c * y).sum();
        let se = c2
            .iter()
            .zip(&e)
            .map(|(c, e)| (c * e).powi(2))
            .sum::<f64>()
            .sqrt();
        nc.push(MeanSe { mean: v2, se });
        bias.push((v3 - v2).abs());
    }
    let n_c = MeanSe {
        mean: 0.5 * (nc[0].mean + nc[1].mean),
        se: 0.5 * nc[0].se.hypot(nc[1].se),
    };
    (n_c, 0.5 * (bias[0] + bias[1]))
}

/// Peak speed `U = 2π f A` of the vibrating floor in the dilute energy-input check, in
/// thermal speeds `√(T/m)` of the stream that meets it.
pub const VIBRATION_SPEED: f64 = 0.1;

/// The dilute energy-input scene: 2000 disks of radius 0.1 and mass 1, collisions off, 100 × 40, a vibrating
/// elastic floor (`A = 0.01`, peak speed [`VIBRATION_SPEED`]) and a thermal ceiling at
/// `T = 1`, so the stream reaching the floor is exactly the ceiling's half-Maxwellian.
pub fn vibrating_input_scene(seed: u64) -> Scene {
    let a = 0.01;
    let f = VIBRATION_SPEED / (2.0 * std::f64::consts::PI * a);
    let text = format!(
        "version = 1\nseed = {seed}\n[box]\nlx = 100.0\nly = 40.0\n[[species]]\nname = \"disk\"\nradius = 0.1\nmass = 1.0\ncount = 2000\n\
         [walls.z]\nlow = {{ kind = \"vibrating\", amplitude = {a}, frequency = {f} }}\nhigh = {{ kind = \"thermal\", temperature = 1.0 }}\n[profiles]\nslices = 10\n"
    );
    Scene::from_toml(&text, "vibrating-input").expect("valid")
}

/// Energy the floor (wall 2) gives per contact, summed in 16 groups of disks.
struct FloorGain {
    start: f64,
    mass: f64,
    sums: Vec<(f64, f64)>,
}

impl crate::core::engine::Observer for FloorGain {
    fn on_physical(
        &mut self,
        e: crate::core::engine::Physical,
        p: &[crate::core::system::Particle],
    ) {
        if let crate::core::engine::Physical::Boundary {
            i,
            t,
            impulse,
            wall,
            ..
        } = e
            && wall == 2
            && t >= self.start
        {
            let v = p[i].v;
            let b = [v[0] - impulse[0] / self.mass, v[1] - impulse[1] / self.mass];
            let de = 0.5 * self.mass * (v[0] * v[0] + v[1] * v[1] - b[0] * b[0] - b[1] * b[1]);
            let g = &mut self.sums[i % 16];
            g.0 += de;
            g.1 += 1.0;
        }
    }
}

/// The dilute energy input of a vibrating wall (PHYSICS.md §6.2, a stated-accuracy
/// check): the mean energy the floor of [`vibrating_input_scene`] gives per contact,
/// over `time` after `time/10`, against [`theory::vibrating_wall_gain`] (single contact
/// per approach at a phase uniform in time). What the estimate leaves out (disks met
/// twice in one approach, the phase of meeting shifted by the face's excursion) is of
/// relative order `(U/v_T)²`; the allowance is three times that, 3 %. The SE is over
/// 16 groups of disks (independent without collisions). `walls` is the scene's own, or a
/// deliberately broken kind.
pub fn vibrating_input_check<W: Boundary>(walls: W, time: f64, seed: u64) -> Check {
    let s = vibrating_input_scene(seed);
    let name = "vibrating floor, dilute: energy given per contact over the single-contact estimate";
    let source =
        "dilute, small-amplitude input (McNamara & Luding 1998; Kumaran 1998), PHYSICS.md §6.2";
    let run = try_ideal_run(&s, Ballistic, walls, time / 10.0, time, |start| FloorGain {
        start,
        mass: 1.0,
        sums: vec![(0.0, 0.0); 16],
    });
    let obs = match run {
        Ok(o) => o,
        Err(e) => {
            let nan = MeanSe {
                mean: f64::NAN,
                se: f64::NAN,
            };
            return check(
                G,
                name,
                nan,
                1.0,
                0.0,
                source,
                format!("the run failed: {e}"),
            );
        }
    };
    let per: Vec<f64> = obs.sums.iter().map(|(e, c)| e / c).collect();
    let contacts: f64 = obs.sums.iter().map(|g| g.1).sum();
    let mean = obs.sums.iter().map(|g| g.0).sum::<f64>() / contacts;
    let k = per.len() as f64;
    let var = per.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0);
    let theory_gain = theory::vibrating_wall_gain(VIBRATION_SPEED, 1.0, 1.0);
    check(
        G,
        name,
        MeanSe {
            mean: mean / theory_gain,
            se: (var / k).sqrt() / theory_gain,
        },
        1.0,
        3.0 * VIBRATION_SPEED * VIBRATION_SPEED,
        source,
        format!(
            "2000 disks, collisions off, 100 × 40, elastic floor vibrating at peak speed U = {VIBRATION_SPEED} v_T (A = 0.01), thermal ceiling T = 1, {time} τ after {} τ; {contacts} floor contacts; estimate {theory_gain:.6} (2 m U² = {:.6})",
            time / 10.0,
            2.0 * VIBRATION_SPEED * VIBRATION_SPEED
        ),
    )
}

/// [`vibrating_input_check`] with the scene's own walls, at the suite's seed.
pub(super) fn vibrating_input_check_of_scene(time: f64) -> Check {
    let s = vibrating_input_scene(VIBRATION_SEED);
    vibrating_input_check(scene_walls(&s), time, VIBRATION_SEED)
}

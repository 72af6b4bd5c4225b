//! The contact value of the radial distribution function by three routes (PHYSICS.md
//! §10.2), exact in equilibrium: `g(σ⁺)` extrapolated from the histogram of a scene's
//! `[rdf]` observer, from the measured collision rate
//! `χ_ij = ω_ij / (n_j σ_ij √(2π T/μ_ij))` (§2.4), and from the measured pressure,
//! `Z − 1 = (π/2)(1/n) Σ_ij n_i n_j σ_ij² g_ij(σ⁺)` (§2.5). The same runs observe the
//! mean squared displacement and the velocity autocorrelation (§10.4): the ballistic
//! limit, the MSD–VACF identity and the initial VACF slope against the measured
//! collision rates, exact in elastic equilibrium. Runs go through `edmd run`'s path
//! ([`crate::run::run_scene`]).

use super::*;
use crate::io::output::RunOutput;
use crate::run::{RunOptions, run_scene};

const G: &str = "structure";

/// Seed of the structure runs.
pub const STRUCTURE_SEED: u64 = 61;

/// An elastic periodic scene of `species` at area fraction `nu` observing the rdf up to
/// one small radius beyond contact in 50 bins, the velocity distributions (40 bins) and
/// the MSD/VACF at 20 lags per decade from
/// 0.01 to 20 Enskog mean free times `τ_E = 1/ω_E` of the first species (origins every
/// 2 `τ_E`), `collisions` after a warm-up of 25 per particle.
pub fn rdf_scene(species: &[(f64, f64, usize)], nu: f64, collisions: u64) -> Scene {
    let l = box_for(species, nu);
    let n: usize = species.iter().map(|s| s.2).sum();
    let sp: Vec<crate::theory::Sp> = species
        .iter()
        .map(|&(a, m, c)| crate::theory::Sp {
            a,
            m,
            n: c as f64 / (l * l),
            t: 1.0,
        })
        .collect();
    let tau = 1.0
        / (0..sp.len())
            .map(|j| crate::theory::enskog_omega(&sp, 0, j))
            .sum::<f64>();
    let text = scene_text(
        species,
        l,
        STRUCTURE_SEED,
        &format!(
            "[run]\nwarmup_collisions = {}\ncollisions = {collisions}\nsample_interval = 0.5\n[rdf]\nrange = 1.0\nbins = 50\n[velocities]\nbins = 40\n[msd]\nlag_min = {}\nlag_max = {}\nper_decade = 20\norigin_interval = {}\n[profiles]\nslices = 4\n",
            25 * n,
            0.01 * tau,
            20.0 * tau,
            2.0 * tau
        ),
    );
    Scene::from_toml(&text, "rdf").expect("valid")
}

/// The MSD/VACF checks of one run, per species: the ballistic limit at the first lag,
/// the MSD–VACF identity at the lags nearest `τ_E` and `10 τ_E` (the scene's `lag_max`
/// is `20 τ_E`), and the initial VACF slope against the measured collision rates.
pub fn msd_checks(s: &Scene, o: &RunOutput, label: &str) -> Vec<Check> {
    let Some(spec) = s.msd else {
        return vec![];
    };
    let tau = spec.lag_max / 20.0;
    let mut out = vec![];
    for sp in &s.species {
        let Some(m) = o.summary.msd.get(&sp.name) else {
            continue;
        };
        let rows: Vec<_> = o.msd.iter().filter(|r| r.species == sp.name).collect();
        let Some(lambda) = m.vacf_slope_from_collisions else {
            continue;
        };
        // Ballistic: MSD/(C(0)τ²) = 1 + ψ'(0) τ/3 + O((λτ)²), the next term's
        // coefficient that of an exponential, doubled, as the allowance.
        let r1 = rows[1];
        let lt = -lambda.mean * r1.t;
        out.push(check(
            G,
            &format!("MSD {label}, {}: ballistic limit at λτ = {lt:.3}", sp.name),
            MeanSe {
                mean: r1.msd / r1.ballistic,
                se: (r1.msd_se / r1.ballistic).hypot(lambda.se * r1.t / 3.0),
            },
            1.0 + lambda.mean * r1.t / 3.0,
            lt * lt / 6.0,
            "exact: ⟨Δr²⟩ = C(0)τ² + C'(0)τ³/3 + O(τ⁴), C'(0) = ψ'(0)C(0), PHYSICS.md §10.4",
            format!(
                "`[msd]` of {} disks at ν = {:.2}, {} origins; ψ'(0) = {:.4} from the measured rates",
                s.n(),
                s.area_fraction(),
                m.origins,
                lambda.mean
            ),
        ));
        for at in [1.0, 10.0] {
            let r = rows
                .iter()
                .skip(1)
                .min_by(|a, b| {
                    ((a.t / (at * tau)).ln().abs()).total_cmp(&(b.t / (at * tau)).ln().abs())
                })
                .expect("lags");
            out.push(check(
                G,
                &format!(
                    "MSD {label}, {}: MSD–VACF identity at τ = {at} τ_E",
                    sp.name
                ),
                MeanSe {
                    mean: r.msd / r.msd_from_vacf,
                    se: r.identity_se / r.msd_from_vacf,
                },
                1.0,
                (r.quadrature_bias / r.msd_from_vacf).abs(),
                "exact for a stationary process: ⟨Δr²(τ)⟩ = 2∫₀^τ (τ − s) C(s) ds, PHYSICS.md §10.4",
                format!(
                    "ratio MSD / (2∫(τ − s)C ds) at τ = {:.3}; SE of the difference per block (both estimators from the same origins); allowance: cubic − quadratic interpolation of C between lags",
                    r.t
                ),
            ));
        }
        out.push(check(
            G,
            &format!("VACF {label}, {}: initial slope ψ'(0)", sp.name),
            MeanSe {
                mean: m.vacf_slope.mean,
                se: m.vacf_slope.se.hypot(lambda.se),
            },
            lambda.mean,
            m.vacf_slope_bias.abs(),
            "exact in elastic equilibrium: ψ'(0) = −Σ_j ω_ij (2μ_ij/m_i)(1 + r)/2 with the measured ω_ij, PHYSICS.md §10.4",
            format!(
                "line through (ψ − 1)/τ over the first decade of lags ({} lags from {:.4}); allowance: quadratic − line; rates route {:.4} ± {:.4}",
                m.vacf_slope_lags,
                rows[1].t,
                lambda.mean,
                lambda.se
            ),
        ));
    }
    out
}

/// The contact value of species pair `(a, b)` from the run's measured collision rate,
/// `χ_ab = ω_ab / (n_b σ_ab √(2π T/μ_ab))` with `T = E/(N − 1)` (elastic, zero momentum;
/// PHYSICS.md §2.1, §2.4), with its SE.
fn rate_contact(s: &Scene, o: &RunOutput, a: usize, b: usize) -> MeanSe {
    let t = o.summary.energy.r#final / (s.n() as f64 - 1.0);
    let (sa, sb) = (&s.species[a], &s.species[b]);
    let mu = sa.mass * sb.mass / (sa.mass + sb.mass);
    let nb = sb.count as f64 / (s.box_l[0] * s.box_l[1]);
    let w = o.summary.collision_frequency[&format!("{}-{}", sa.name, sb.name)];
    let scale = 1.0 / (nb * (sa.radius + sb.radius) * (2.0 * std::f64::consts::PI * t / mu).sqrt());
    MeanSe {
        mean: w.mean * scale,
        se: w.se * scale,
    }
}

/// The checks of one scene: per pair rdf against the collision rate, and the pressure
/// against the virial sum of the rdf contact values.
pub fn contact_routes(s: &Scene, o: &RunOutput, label: &str) -> Vec<Check> {
    let sum = &o.summary;
    let area = s.box_l[0] * s.box_l[1];
    let n = s.n() as f64;
    let names: Vec<String> = s.species.iter().map(|x| x.name.clone()).collect();
    let mut out = vec![];
    let mut virial = 0.0;
    let mut virial_var = 0.0;
    for c in &sum.rdf_contact {
        let (a, b) = {
            let mut it = c.pair.splitn(2, '-');
            let (x, y) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
            (
                names.iter().position(|k| k == x).unwrap_or(0),
                names.iter().position(|k| k == y).unwrap_or(0),
            )
        };
        let (sa, sb) = (&s.species[a], &s.species[b]);
        let sigma = sa.radius + sb.radius;
        let nb = sb.count as f64 / area;
        let rate = rate_contact(s, o, a, b);
        out.push(check(
            G,
            &format!("g(σ⁺) {label}, {}: rdf against the collision rate", c.pair),
            MeanSe {
                mean: c.contact.mean,
                se: c.contact.se.hypot(rate.se),
            },
            rate.mean,
            c.bias.abs(),
            "exact in equilibrium: χ = ω/(n σ √(2πT/μ)), PHYSICS.md §2.4, §10.2",
            format!(
                "`[rdf]` of {} disks at ν = {:.2}, {} collisions: quadratic through 8 bins of 0.02 beyond contact, bias allowance = cubic − quadratic; rate route {:.4} ± {:.4}",
                s.n(),
                s.area_fraction(),
                sum.collisions,
                rate.mean,
                rate.se
            ),
        ));
        // Σ over ordered pairs: (a, b) and (b, a) for a ≠ b.
        let mult = if a == b { 1.0 } else { 2.0 };
        let na = sa.count as f64 / area;
        let term = mult * std::f64::consts::PI / 2.0 / (n / area) * na * nb * sigma * sigma;
        virial += term * c.contact.mean;
        virial_var += (term * c.contact.se).powi(2) + (term * c.bias).powi(2);
    }
    if let Some(z) = sum.pressure.z {
        out.push(check(
            G,
            &format!("Z − 1 {label}: pressure against the rdf contact values"),
            MeanSe {
                mean: z.mean - 1.0,
                se: z.se.hypot(virial_var.sqrt()),
            },
            virial * n / (n - 1.0),
            0.0,
            "exact: Z − 1 = (π/2)(1/n) Σ n_i n_j σ_ij² g_ij(σ⁺), PHYSICS.md §2.5, §10.2",
            format!(
                "same run; the rdf's SE and bias allowance in the SE; virial sum {virial:.4}, times N/(N − 1) since Z divides by E/N and the collisions feel T = E/(N − 1)"
            ),
        ));
    }
    out
}

/// The group: equal disks at ν = 0.1 and 0.3, and the paper's mixture at ν = 0.2.
pub(super) fn structure_checks(size: Size, raw: &mut Raw) -> Vec<Check> {
    let c = size.structure_collisions;
    let mut out = vec![];
    let scenes = [
        (
            rdf_scene(&[(1.0, 1.0, 1296)], 0.1, c),
            "equal disks, ν = 0.1",
        ),
        (
            rdf_scene(&[(1.0, 1.0, 1296)], 0.3, c),
            "equal disks, ν = 0.3",
        ),
        (
            rdf_scene(&[(1.0, 1.0, 1176), (2.0, 8.0, 120)], 0.2032, c),
            "paper mixture",
        ),
    ];
    for (s, label) in &scenes {
        let o = run_scene(s, RunOptions::default(), &mut Control::none()).expect("runs");
        out.extend(contact_routes(s, &o, label));
        out.extend(msd_checks(s, &o, label));
        keep_raw(s, &o, raw);
    }
    out
}

/// The figures' data: the mixture's g(r) with its rate-route contact values and f(c);
/// the MSD of the mixture and of the dense equal disks.
fn keep_raw(s: &Scene, o: &RunOutput, raw: &mut Raw) {
    let mixture = s.species.len() == 2;
    let name = |x: &str| match (mixture, x) {
        (true, "s0") => "small".to_string(),
        (true, "s1") => "large".to_string(),
        (_, x) => x.to_string(),
    };
    if mixture {
        raw.structure_rdf = o
            .rdf
            .iter()
            .map(|r| {
                let mut r = r.clone();
                r.pair = r.pair.split('-').map(name).collect::<Vec<_>>().join("-");
                r
            })
            .collect();
        for (ia, a) in s.species.iter().enumerate() {
            for (ib, b) in s.species.iter().enumerate() {
                if a.name > b.name {
                    continue;
                }
                let g = rate_contact(s, o, ia, ib);
                raw.structure_rate_contacts.push((
                    format!("{}-{}", name(&a.name), name(&b.name)),
                    g.mean,
                    g.se,
                ));
            }
        }
        raw.velocities.extend(o.velocities.iter().map(|r| {
            let mut r = r.clone();
            r.species = format!("equilibrium, {}", name(&r.species));
            r
        }));
    }
    if mixture || s.area_fraction() > 0.25 {
        let tag = if mixture { "mixture" } else { "ν = 0.3" };
        raw.msd.extend(o.msd.iter().map(|r| {
            let mut r = r.clone();
            r.species = format!("{tag}, {}", name(&r.species));
            r
        }));
    }
}

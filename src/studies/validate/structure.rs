//! The contact value of the radial distribution function by three routes (PHYSICS.md
//! §10.2), exact in equilibrium: `g(σ⁺)` extrapolated from the histogram of a scene's
//! `[rdf]` observer, from the measured collision rate
//! `χ_ij = ω_ij / (n_j σ_ij √(2π T/μ_ij))` (§2.4), and from the measured pressure,
//! `Z − 1 = (π/2)(1/n) Σ_ij n_i n_j σ_ij² g_ij(σ⁺)` (§2.5). Runs go through `edmd run`'s
//! path ([`crate::run::run_scene`]).

use super::*;
use crate::run::{RunOptions, run_scene};

const G: &str = "structure";

/// Seed of the structure runs.
pub const STRUCTURE_SEED: u64 = 61;

/// An elastic periodic scene of `species` at area fraction `nu` observing the rdf up to
/// one small radius beyond contact in 50 bins, `collisions` after a warm-up of 50 per
/// particle.
pub fn rdf_scene(species: &[(f64, f64, usize)], nu: f64, collisions: u64) -> Scene {
    let l = box_for(species, nu);
    let n: usize = species.iter().map(|s| s.2).sum();
    let text = scene_text(
        species,
        l,
        STRUCTURE_SEED,
        &format!(
            "[run]\nwarmup_collisions = {}\ncollisions = {collisions}\nsample_interval = 0.5\n[rdf]\nrange = 1.0\nbins = 50\n[profiles]\nslices = 4\n",
            25 * n
        ),
    );
    Scene::from_toml(&text, "rdf").expect("valid")
}

/// The checks of one scene: per pair rdf against the collision rate, and the pressure
/// against the virial sum of the rdf contact values.
pub fn contact_routes(s: &Scene, label: &str) -> Vec<Check> {
    let o = run_scene(s, RunOptions::default(), &mut Control::none()).expect("runs");
    let sum = &o.summary;
    let area = s.box_l[0] * s.box_l[1];
    let n = s.n() as f64;
    // Elastic, zero momentum: T = E/(N − 1) exactly (PHYSICS.md §2.1).
    let t = sum.energy.r#final / (n - 1.0);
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
        let mu = sa.mass * sb.mass / (sa.mass + sb.mass);
        let nb = sb.count as f64 / area;
        let w = sum.collision_frequency[&format!("{}-{}", sa.name, sb.name)];
        let scale = 1.0 / (nb * sigma * (2.0 * std::f64::consts::PI * t / mu).sqrt());
        let rate = MeanSe {
            mean: w.mean * scale,
            se: w.se * scale,
        };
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
pub(super) fn structure_checks(size: Size) -> Vec<Check> {
    let c = size.structure_collisions;
    let mut out = vec![];
    for nu in [0.1, 0.3] {
        let s = rdf_scene(&[(1.0, 1.0, 1296)], nu, c);
        out.extend(contact_routes(&s, &format!("equal disks, ν = {nu}")));
    }
    let s = rdf_scene(&[(1.0, 1.0, 1176), (2.0, 8.0, 120)], 0.2032, c);
    out.extend(contact_routes(&s, "paper mixture"));
    out
}

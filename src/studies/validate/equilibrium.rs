//! Equilibrium checks: the elastic gas without baths against the equation of state,
//! Maxwell's distribution, equipartition and the collision frequency (PHYSICS.md §2).

use super::*;

/// Equilibrium measurements of an elastic gas without baths.
struct Equilibrium {
    t: f64,
    z_excess: Vec<f64>,
    omega: Vec<Vec<Vec<f64>>>,
    tx_minus_ty: Vec<f64>,
    tl_over_ts: Vec<f64>,
    reduced: Vec<Vec<f64>>,
    vx: Vec<f64>,
    collisions: u64,
}

#[allow(clippy::needless_range_loop)]
fn equilibrium(species: &[(f64, f64, usize)], nu: f64, seed: u64, size: Size) -> Equilibrium {
    let l = box_for(species, nu);
    let placement = if nu > 0.45 {
        "[init]\nplacement = \"lattice\"\n"
    } else {
        ""
    };
    let mut e = engine_for(&scene_text(species, l, seed, placement), Elastic, NoBaths);
    let n: usize = species.iter().map(|s| s.2).sum();
    let ns = species.len();
    run_to(&mut e, 50 * n as u64);
    let t = e.sys.kinetic_energy() / (n as f64 - 1.0);
    let per_block = (size.block_cpp * n as f64 / 2.0) as u64;
    let mut out = Equilibrium {
        t,
        z_excess: vec![],
        omega: vec![vec![vec![]; ns]; ns],
        tx_minus_ty: vec![],
        tl_over_ts: vec![],
        reduced: vec![vec![]; ns],
        vx: vec![],
        collisions: 0,
    };
    for _ in 0..size.blocks {
        let (c0, dv, dt) = virial_block(&mut e, per_block);
        out.z_excess.push(dv / (2.0 * n as f64 * t * dt));
        let counts: Vec<f64> = species.iter().map(|s| s.2 as f64).collect();
        let rates = pair_rates(&c0, &e.sys.tally.pair_collisions, &counts, dt);
        for i in 0..ns {
            for j in 0..ns {
                out.omega[i][j].push(rates[i][j]);
            }
        }
        let (mut ex, mut ey) = (0.0, 0.0);
        let mut ke = vec![0.0; ns];
        for q in &e.sys.p {
            let s = q.species as usize;
            let m = e.sys.mass[s];
            ex += m * q.v[0] * q.v[0];
            ey += m * q.v[1] * q.v[1];
            let x = 0.5 * m * (q.v[0] * q.v[0] + q.v[1] * q.v[1]) / t;
            ke[s] += x * t;
            out.reduced[s].push(x);
            if s == 0 {
                out.vx.push(q.v[0] * (m / t).sqrt());
            }
        }
        out.tx_minus_ty.push((ex - ey) / n as f64);
        if ns == 2 {
            out.tl_over_ts
                .push((ke[1] / species[1].2 as f64) / (ke[0] / species[0].2 as f64));
        }
    }
    out.collisions = e.sys.tally.collisions;
    out
}

/// Kolmogorov–Smirnov statistic `√n · sup |F_n − F|` of `x` against Exp(1).
pub fn ks_exp(x: &[f64]) -> f64 {
    ks_statistic(x, |xi| 1.0 - (-xi).exp())
}

/// Kolmogorov–Smirnov statistic `√n · sup |F_n − F|` of `x` against the CDF `cdf`.
pub fn ks_statistic(x: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    let mut d = 0.0f64;
    for (k, &xi) in v.iter().enumerate() {
        let f = cdf(xi);
        d = d
            .max((f - k as f64 / n).abs())
            .max(((k + 1) as f64 / n - f).abs());
    }
    d * n.sqrt()
}

/// Asymptotic Kolmogorov critical value of `√n·D` at two-sided level 1e-4.
pub const KS_CRIT_1E4: f64 = 2.226;

pub(super) fn equilibrium_checks(size: Size, raw: &mut Raw) -> Vec<Check> {
    let g = "equilibrium";
    let mut out = vec![];
    let mono = [(1.0, 1.0, 1296usize)];
    for (k, nu) in [0.1, 0.2, 0.4].into_iter().enumerate() {
        let eq = equilibrium(&mono, nu, 100 + k as u64, size);
        let note = format!(
            "N = 1296, {} collisions, {} blocks",
            eq.collisions,
            eq.z_excess.len()
        );
        let zx = mean_se(&eq.z_excess);
        let zh = theory::henderson_z(nu);
        // Henderson's accuracy: its distance from the ten-term virial series (3e-5 relative at 0.2).
        let dth = (zh - theory::virial_z(nu)).abs().max(1e-4);
        raw.eos.push((nu, 1.0 + zx.mean, zx.se));
        out.push(check(
            g,
            &format!("Z − 1, monodisperse, ν = {nu}"),
            zx,
            zh - 1.0,
            dth,
            "Henderson (1975) Eq. 5",
            note.clone(),
        ));
        let om = mean_se(&eq.omega[0][0]);
        let oe = theory::enskog_omega_mono(nu, 2.0, eq.t, 1.0);
        let dg = (theory::henderson_g(nu) - (theory::virial_z(nu) - 1.0) / (2.0 * nu)).abs()
            / theory::henderson_g(nu);
        out.push(check(
            g,
            &format!("collision rate per particle, ν = {nu}"),
            om,
            oe,
            oe * dg.max(1e-4),
            "Enskog with Henderson g(σ)",
            note.clone(),
        ));
        // Exact identity: pressure against collision rate, block by block.
        let d: Vec<f64> = eq
            .z_excess
            .iter()
            .zip(&eq.omega[0][0])
            .map(|(z, w)| z - (theory::z_from_collision_rate(2.0, *w, 1.0, eq.t) - 1.0))
            .collect();
        out.push(check(
            g,
            &format!("Z − 1 − (σω/4)√(πm/T), ν = {nu}"),
            mean_se(&d),
            0.0,
            0.0,
            "exact identity, PHYSICS.md §2.5",
            note.clone(),
        ));
        if nu == 0.2 {
            let ks = ks_exp(&eq.reduced[0]);
            out.push(Check {
        diagnosis: String::new(),
                group: g.into(),
                name: "KS √n·D of m v²/(2T) against Exp(1), ν = 0.2".into(),
                measured: ks,
                se: 0.0,
                theory: 0.0,
                source: "2D Maxwell: reduced energy is Exp(1) (T from the conserved energy)".into(),
                tolerance: KS_CRIT_1E4,
                z: 0.0,
                pass: ks <= KS_CRIT_1E4,
                note: format!("{} energies from {} snapshots {} collisions per particle apart; critical value at α = 1e-4", eq.reduced[0].len(), eq.z_excess.len(), size.block_cpp),
            });
            let txy = mean_se(&eq.tx_minus_ty);
            out.push(check(
                g,
                "T_x − T_y, ν = 0.2",
                txy,
                0.0,
                0.0,
                "equipartition",
                note.clone(),
            ));
            raw.reduced_energy = eq.reduced[0].clone();
            raw.velocity_component = eq.vx.clone();
        }
    }
    // The paper's mixture, elastic, no baths.
    let mix = [(1.0, 1.0, 1176usize), (2.0, 8.0, 120usize)];
    let nu = 1656.0 * std::f64::consts::PI / 25600.0;
    let eq = equilibrium(&mix, nu, 200, size);
    let note = format!(
        "paper mixture, {} collisions, {} blocks",
        eq.collisions,
        eq.z_excess.len()
    );
    let sp = theory::paper_mixture(eq.t);
    let ntot = 1296.0;
    let zjm = theory::pressure(&sp, 1.0) / (sp[0].n + sp[1].n) / eq.t;
    // JM χ about 1 % (PHYSICS.md §5.1), on the collisional part.
    out.push(check(
        g,
        "Z − 1, paper mixture",
        mean_se(&eq.z_excess),
        zjm - 1.0,
        0.01 * (zjm - 1.0),
        "Jenkins–Mancini χ_ij (1987)",
        note.clone(),
    ));
    let names = ["S", "L"];
    for i in 0..2 {
        for j in 0..2 {
            let th = theory::enskog_omega(&sp, i, j);
            out.push(check(
                g,
                &format!(
                    "ω_{}{} (collisions of one {} with {})",
                    names[i], names[j], names[i], names[j]
                ),
                mean_se(&eq.omega[i][j]),
                th,
                0.01 * th,
                "Enskog with JM χ_ij",
                note.clone(),
            ));
        }
    }
    let _ = ntot;
    out.push(check(
        g,
        "T_L/T_S, elastic mixture",
        mean_se(&eq.tl_over_ts),
        1.0,
        0.0,
        "equipartition",
        note.clone(),
    ));
    for (s, name) in [(0, "small"), (1, "large")] {
        let ks = ks_exp(&eq.reduced[s]);
        out.push(Check {
            diagnosis: String::new(),
            group: g.into(),
            name: format!("KS √n·D of m v²/(2T) against Exp(1), {name} disks"),
            measured: ks,
            se: 0.0,
            theory: 0.0,
            source: "2D Maxwell".into(),
            tolerance: KS_CRIT_1E4,
            z: 0.0,
            pass: ks <= KS_CRIT_1E4,
            note: format!("{} energies", eq.reduced[s].len()),
        });
    }
    out
}

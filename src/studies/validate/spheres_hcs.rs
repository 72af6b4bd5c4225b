//! Free cooling of hard spheres (PHYSICS-3D.md §3): Haff's law with the 3D Sonine
//! coefficient, `a2` itself, and the temperature ratio of a mixture against
//! Garzó–Dufty, in periodic boxes below the shear-instability length `L_c`.
//!
//! Temperatures are those of the whole box with zero total momentum (`T = Σ m v²/(3(N −
//! 1))`, the species' ones mapped back from the zero-momentum constraint), not relative
//! to a fitted flow: the disks' checks remove the box's longest flow modes
//! (`crate::observe::flow`, written for disks), which these boxes, further below `L_c`,
//! are meant to make unnecessary.

use super::spheres::{cube_for, sphere_engine, sphere_text};
use super::*;
use crate::theory::Sp;
use crate::theory::spheres as th3;

const G: &str = "spheres";

/// One checkpoint of a cooling sphere replica.
#[derive(Clone, Copy, Debug)]
pub struct SpherePoint {
    /// Collisions per particle.
    pub c: f64,
    /// `ln T`, `T = Σ m v²/(3(N − 1))`.
    pub ln_t: f64,
    /// Snapshot `a2 = 3⟨v⁴⟩/(5⟨v²⟩²) − 1` (first species).
    pub a2: f64,
    /// `T_2/T_1`, each species' temperature mapped back from the zero-momentum
    /// constraint (NaN with one species).
    pub gamma: f64,
    /// Rough spheres: `T_rot = Σ I |ω|²/(3N)` (NaN for smooth ones).
    pub t_rot: f64,
    /// `T = Σ m v²/(3(N − 1))`.
    pub t: f64,
}

/// One free-cooling replica of the scene `text` under constant `r`, checkpoints every
/// `dc` collisions per particle up to `c_max`.
pub fn sphere_cooling_replica(text: &str, r: f64, dc: f64, c_max: f64) -> Vec<SpherePoint> {
    sphere_cooling_replica_with(text, Constant(r), dc, c_max)
}

/// [`sphere_cooling_replica`] under any pair rule (rough spheres: `T_rot` too).
pub fn sphere_cooling_replica_with<P: PairRule<3>>(
    text: &str,
    rule: P,
    dc: f64,
    c_max: f64,
) -> Vec<SpherePoint> {
    let s = Scene::from_toml(text, "hcs-3d").expect("valid");
    let mut e = sphere_engine(&s, rule, NoBaths);
    let n = s.n();
    let ns = s.species.len();
    let counts: Vec<f64> = s.species.iter().map(|x| x.count as f64).collect();
    let masses: Vec<f64> = s.species.iter().map(|x| x.mass).collect();
    let mut out = vec![];
    let mut c = 0.0;
    while c <= c_max + 1e-9 {
        let target = (c * n as f64 / 2.0).round() as u64;
        if target > e.sys.tally.collisions {
            super::spheres::run3(&mut e, target);
        }
        let mut ke = vec![0.0; ns];
        let (mut m2, mut m4, mut n0) = (0.0, 0.0, 0.0);
        for q in &e.sys.p {
            let v2 = crate::core::kinematics::dot(q.v, q.v);
            ke[q.species as usize] += q.mass * v2 / 3.0;
            if q.species == 0 {
                m2 += v2;
                m4 += v2 * v2;
                n0 += 1.0;
            }
        }
        let t = ke.iter().sum::<f64>() / (n as f64 - 1.0);
        let (m2, m4) = (m2 / n0, m4 / n0);
        let gamma = if ns == 2 {
            let measured = [ke[0] / counts[0], ke[1] / counts[1]];
            let true_t = undo_zero_momentum(&masses, &counts, measured);
            true_t[1] / true_t[0]
        } else {
            f64::NAN
        };
        let rot = e.sys.rule.rotational_energy_by_species();
        let t_rot = if rot.is_empty() {
            f64::NAN
        } else {
            2.0 * rot.iter().sum::<f64>() / (3.0 * n as f64)
        };
        out.push(SpherePoint {
            c,
            ln_t: t.ln(),
            a2: 3.0 * m4 / (5.0 * m2 * m2) - 1.0,
            gamma,
            t_rot,
            t,
        });
        c += dc;
    }
    out
}

/// The species temperatures of two species whose zero-momentum snapshot gives
/// `measured`: the inverse of the linear map
/// [`crate::theory::zero_momentum_temperatures`] (any dimension).
fn undo_zero_momentum(m: &[f64], counts: &[f64], measured: [f64; 2]) -> [f64; 2] {
    let map = |t: [f64; 2]| {
        let sp: Vec<Sp> = (0..2)
            .map(|k| Sp {
                a: 1.0,
                m: m[k],
                n: counts[k],
                t: t[k],
            })
            .collect();
        let z = theory::zero_momentum_temperatures(&sp);
        [z[0], z[1]]
    };
    let (c0, c1) = (map([1.0, 0.0]), map([0.0, 1.0]));
    let det = c0[0] * c1[1] - c1[0] * c0[1];
    [
        (measured[0] * c1[1] - c1[0] * measured[1]) / det,
        (c0[0] * measured[1] - measured[0] * c0[1]) / det,
    ]
}

/// Mean of `f` over the points at or after `c0`.
fn late_mean(rep: &[SpherePoint], c0: f64, f: impl Fn(&SpherePoint) -> f64) -> f64 {
    let v: Vec<f64> = rep.iter().filter(|p| p.c >= c0 - 1e-9).map(f).collect();
    v.iter().sum::<f64>() / v.len() as f64
}

/// Equal spheres, φ = 0.2, r = 0.9 and 0.95: the Haff slope `d ln T/dC` and the Sonine
/// `a2`, each the mean over replicas of the replica's fit or window mean; the mixture
/// (100 S + 10 L, size ratio 2, mass ratio 8, φ = 0.1) at r = 0.9: `T_L/T_S` against
/// Garzó–Dufty. `base_seed` numbers the replicas (the suite's: 7000).
pub fn sphere_cooling_checks(size: Size, base_seed: u64) -> Vec<Check> {
    let mut out = vec![];
    let sigma = 2.0;
    // r = 0.9 in the box of 125 spheres, 0.45 L_c: the first design (250 spheres, 0.56
    // L_c) failed at full length on the suite's seeds, 0.6 % below Haff, and the deficit
    // grew with the box (see the check's diagnosis); its replicas take fresh seeds
    // (`base_seed + 1000` on).
    for (r, n, c0, c1, dc, seeds) in [
        (0.95, 500usize, 5.0, 60.0, 5.0, 0u64),
        (0.9, 125, 5.0, 40.0, 2.5, 1000),
    ] {
        let mono = [(1.0, 1.0, n)];
        let l = cube_for(&mono, 0.2);
        let lc = th3::shear_critical_length(0.2, sigma, r);
        let replicas = (size.replicas * 100 / n).max(16);
        let (mut slopes, mut a2s) = (vec![], vec![]);
        for k in 0..replicas {
            let text = sphere_text(&mono, l, None, base_seed + seeds + k as u64, "");
            let rep = sphere_cooling_replica(&text, r, dc, c1);
            let pts: Vec<(f64, f64)> = rep
                .iter()
                .filter(|p| p.c >= c0 - 1e-9)
                .map(|p| (p.c, p.ln_t))
                .collect();
            slopes.push(cooling::slope(&pts));
            a2s.push(late_mean(&rep, c0, |p| p.a2));
        }
        let a2th = th3::a2_hcs(r, 3.0);
        let note = format!(
            "N = {n}, φ = 0.2, l = {l:.1} = {:.2} L_c, {replicas} replicas, fit over C = {c0}…{c1}",
            l / lc
        );
        // Theory accuracy: a2 ±15 % through (1 + 3a2/16)/(1 − a2/16), as for disks.
        let sth = th3::haff_slope(r, a2th);
        let dth = (th3::haff_slope(r, 1.15 * a2th) - sth).abs();
        out.push(check(
            G,
            &format!("Haff d ln T/dC, spheres, r = {r}"),
            mean_se(&slopes),
            sth,
            dth,
            "Haff with the 3D first-Sonine a2 (PHYSICS-3D.md §3)",
            note.clone(),
        ));
        if r == 0.9
            && let Some(c) = out.last_mut()
        {
            c.diagnosis = "Redesigned after a full-length failure: with 250 spheres (0.56 L_c) the slope was 0.9941 of \
                Haff on the suite's seeds (z = 4.8, 0.6 % off against a 0.55 % tolerance) and 0.9942 on the design seeds. \
                On the design seeds (9000 on, C = 5…40) measured/theory falls with the box: 0.9991 (125 spheres, 0.45 L_c), \
                0.9942 (250, 0.56), 0.9906 (500, 0.71), 0.9861 (1000, 0.89); taking the 9 longest waves out of the \
                temperature moves them to 1.0003, 0.9958, 0.9923 and 0.9887, and their share of the energy at C = 40 \
                (3.1 % at 250 against 2.4 % of the degrees of freedom) grows as the box nears L_c: hydrodynamic \
                fluctuations that cool more slowly than the heat, not the engine. The 125-sphere box was chosen on the \
                design seeds; its verdict is from fresh seeds (8000 on)."
                .into();
        }
        let off = theory::nve_a2_offset(3.0 * n as f64 - 3.0);
        let m = mean_se(&a2s);
        out.push(check(
            G,
            &format!("Sonine a2, spheres, r = {r}"),
            MeanSe {
                mean: m.mean - off,
                se: m.se,
            },
            a2th,
            0.15 * a2th.abs(),
            "van Noije & Ernst (1998), first Sonine, d = 3",
            format!("{note}; finite-N offset {off:.5} removed"),
        ));
    }
    let mix = [(1.0, 1.0, 100usize), (2.0, 8.0, 10)];
    let l = cube_for(&mix, 0.1);
    let r = 0.9;
    let sp: [Sp; 2] = mix.map(|(a, m, c)| Sp {
        a,
        m,
        n: c as f64 / (l * l * l),
        t: 1.0,
    });
    let gd = th3::gd_temperature_ratio(&sp, r, false);
    let mut gs = vec![];
    for k in 0..size.replicas {
        let text = sphere_text(&mix, l, None, base_seed + 500 + k as u64, "");
        let rep = sphere_cooling_replica(&text, r, 5.0, 40.0);
        gs.push(late_mean(&rep, 15.0, |p| p.gamma));
    }
    out.push(check(
        G,
        &format!("T_L/T_S in the HCS, spheres, r = {r}"),
        mean_se(&gs),
        gd,
        0.02 * gd,
        "Garzó & Dufty (1999), BMCSL χ (PHYSICS-3D.md §3); δ_th = 2 % as for disks",
        format!(
            "100 S + 10 L, φ = 0.1, l = {l:.1}, {} replicas, C = 15…40, zero-momentum correction",
            size.replicas
        ),
    ));
    out
}

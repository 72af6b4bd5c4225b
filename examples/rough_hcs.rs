//! The rough-disk checks alone, and diagnostics for them:
//! `cargo run --release --example rough_hcs -- [quick|full]`;
//! `-- engine R BETA N NU REPLICAS` (seeds 9000+k) prints the late ratio with the flow
//! removed and in the lab frame; `-- dsmc R BETA N_PARTICLES SEED` the same ratio from a
//! direct simulation of the homogeneous Boltzmann equation (molecular chaos exact, the
//! distribution free to leave the Maxwellian); `-- engine3 …` and `-- dsmc3 …` the same
//! for rough spheres; `-- relax3 N PHI REPLICAS` the elastic perfectly rough spheres'
//! relaxation from spins at rest against the mean field.
use granular_edmd::studies::validate::{ROUGH_Q, Size, rough_checks, settle, table};
use granular_edmd::theory::rough::RoughCooling;

fn arg(k: usize) -> f64 {
    std::env::args()
        .nth(k)
        .expect("argument")
        .parse()
        .expect("number")
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let t = std::time::Instant::now();
    match mode.as_str() {
        "dsmc" => {
            let (r, beta, n) = (arg(2), arg(3), arg(4) as usize);
            let co = RoughCooling::new(r, beta, ROUGH_Q);
            let c0 = settle(&co);
            let pts = granular_edmd::theory::rough::boltzmann_dsmc(
                r,
                beta,
                ROUGH_Q,
                n,
                c0 + 20.0,
                arg(5) as u64,
            );
            for p in pts
                .iter()
                .filter(|p| [1.0, 2.0, 4.0, 8.0, 16.0, 32.0].contains(&p.c))
            {
                println!(
                    "  C = {}: T_tr {:.5e} T_rot/T_tr {:.5}",
                    p.c, p.t_tr, p.ratio
                );
            }
            let late: Vec<f64> = pts.iter().filter(|p| p.c >= c0).map(|p| p.ratio).collect();
            println!(
                "dsmc r={r} beta={beta} N={n}: ratio {:.5} over C={c0}..; mean field {:.5}",
                late.iter().sum::<f64>() / late.len() as f64,
                co.ratio()
            );
        }
        "engine" => {
            use granular_edmd::studies::validate::rough_cooling_curves_seeded;
            let (r, beta, n, nu, reps) = (arg(2), arg(3), arg(4) as usize, arg(5), arg(6) as usize);
            let co = RoughCooling::new(r, beta, ROUGH_Q);
            let c0 = settle(&co);
            let curves = rough_cooling_curves_seeded(r, beta, n, nu, reps, c0 + 20.0, 9000);
            let (mut f, mut lab) = (vec![], vec![]);
            for rep in &curves {
                let late: Vec<_> = rep.iter().filter(|p| p.c >= c0 - 1e-9).collect();
                let k = late.len() as f64;
                f.push(late.iter().map(|p| p.t_rot / p.t).sum::<f64>() / k);
                lab.push(late.iter().map(|p| p.t_rot / p.ln_t_lab.exp()).sum::<f64>() / k);
            }
            let ms = |v: &[f64]| granular_edmd::observe::stats::mean_se(v);
            for c in [1usize, 2, 4, 8, 16, 32] {
                if c < curves[0].len() {
                    let tt: Vec<f64> = curves
                        .iter()
                        .map(|r| r[c].ln_t_lab.exp() / r[0].ln_t_lab.exp())
                        .collect();
                    let ra: Vec<f64> = curves
                        .iter()
                        .map(|r| r[c].t_rot / r[c].ln_t_lab.exp())
                        .collect();
                    let (tt, ra) = (ms(&tt), ms(&ra));
                    println!(
                        "  C = {c}: T_tr {:.5e} ± {:.1e}, T_rot/T_tr {:.5} ± {:.5}",
                        tt.mean, tt.se, ra.mean, ra.se
                    );
                }
            }
            let (f, lab) = (ms(&f), ms(&lab));
            println!(
                "engine r={r} beta={beta} N={n} nu={nu}: flow-removed {:.5} ± {:.5}, lab {:.5} ± {:.5}; mean field {:.5}",
                f.mean,
                f.se,
                lab.mean,
                lab.se,
                co.ratio()
            );
        }
        "engine3" | "dsmc3" => {
            // Rough spheres, seeds 9000+k (engine) or the given seed (DSMC):
            // `-- engine3 R BETA N PHI REPLICAS`, `-- dsmc3 R BETA N_PARTICLES SEED`.
            use granular_edmd::studies::validate::{ROUGH_SPHERE_Q, rough_sphere_curves, settle3};
            use granular_edmd::theory::spheres::RoughCooling3;
            let (r, beta) = (arg(2), arg(3));
            let co = RoughCooling3::new(r, beta, ROUGH_SPHERE_Q);
            let c0 = settle3(&co);
            let ms = |v: &[f64]| granular_edmd::observe::stats::mean_se(v);
            let late = if mode == "dsmc3" {
                let pts = granular_edmd::theory::spheres::boltzmann_dsmc(
                    r,
                    beta,
                    ROUGH_SPHERE_Q,
                    arg(4) as usize,
                    c0 + 20.0,
                    arg(5) as u64,
                );
                let v: Vec<f64> = pts.iter().filter(|p| p.c >= c0).map(|p| p.ratio).collect();
                vec![v.iter().sum::<f64>() / v.len() as f64]
            } else {
                let (n, phi, reps) = (arg(4) as usize, arg(5), arg(6) as usize);
                let curves = rough_sphere_curves(r, beta, n, phi, 1.0, reps, 1.0, c0 + 20.0, 9000);
                curves
                    .iter()
                    .map(|rep| {
                        let v: Vec<f64> = rep
                            .iter()
                            .filter(|p| p.c >= c0 - 1e-9)
                            .map(|p| p.t_rot / p.t)
                            .collect();
                        v.iter().sum::<f64>() / v.len() as f64
                    })
                    .collect()
            };
            let m = ms(&late);
            println!(
                "{mode} r={r} beta={beta}: late ratio {:.5} ± {:.5} over C = {c0}..{}; mean field {:.5}",
                m.mean,
                m.se,
                c0 + 20.0,
                co.ratio()
            );
        }
        "relax3" => {
            // `-- relax3 N PHI REPLICAS`: rough spheres r = β = 1 from ω = 0 (seeds 9100+k):
            // T_rot/T_tr at C = 0.5, 1, 1.5, 2 over the mean field's.
            use granular_edmd::studies::validate::{ROUGH_SPHERE_Q, rough_sphere_curves};
            use granular_edmd::theory::spheres::RoughCooling3;
            let (n, phi, reps) = (arg(2) as usize, arg(3), arg(4) as usize);
            let co = RoughCooling3::new(1.0, 1.0, ROUGH_SPHERE_Q);
            let curves = rough_sphere_curves(1.0, 1.0, n, phi, 0.0, reps, 0.5, 2.0, 9100);
            for k in 1..=4 {
                let v: Vec<f64> = curves
                    .iter()
                    .map(|rep| {
                        let (a, b) = co.evolve(rep[0].t, 0.0, rep[k].c);
                        (rep[k].t_rot / rep[k].t) / (b / a)
                    })
                    .collect();
                let m = granular_edmd::observe::stats::mean_se(&v);
                println!(
                    "relax3 N={n} phi={phi}: C = {}: {:.5} ± {:.5}",
                    curves[0][k].c, m.mean, m.se
                );
            }
        }
        "equipartition" => {
            // `-- equipartition SEED SNAPSHOTS`: per-disk ⟨m v²/2⟩/(E/(N−1)) against 1 − m/M.
            use granular_edmd::core::engine::{Control, Engine, NoObserver, Stop};
            let text = granular_edmd::studies::validate::equipartition_scene(arg(2) as u64);
            let scene = granular_edmd::io::scene::Scene::from_toml(&text, "eq").unwrap();
            let sys = granular_edmd::run::build_system(
                &scene,
                granular_edmd::effects::Elastic,
                granular_edmd::effects::NoBaths,
            )
            .unwrap();
            let mut e = Engine::new(sys, granular_edmd::io::scene::Checker::Off);
            let n = e.sys.n();
            let go = |e: &mut Engine<_, _>, c: u64| {
                e.run(
                    Stop {
                        collisions: c,
                        time: None,
                    },
                    &mut NoObserver,
                    &mut Control::none(),
                )
                .unwrap();
            };
            go(&mut e, 1000 * n as u64);
            let snaps = arg(3) as usize;
            let mut acc = vec![0.0; n];
            let total: f64 = e.sys.p.iter().map(|q| q.mass).sum();
            let p0: [f64; 2] = e.sys.p.iter().fold([0.0, 0.0], |a, q| {
                [a[0] + q.mass * q.v[0], a[1] + q.mass * q.v[1]]
            });
            let dt = n as f64 * e.time() / e.sys.tally.collisions as f64;
            for _ in 0..snaps {
                let until = e.time() + dt;
                e.run(
                    Stop {
                        collisions: u64::MAX,
                        time: Some(until),
                    },
                    &mut NoObserver,
                    &mut Control::none(),
                )
                .unwrap();
                let kt = e.sys.kinetic_energy() / (n as f64 - 1.0);
                for (i, q) in e.sys.p.iter().enumerate() {
                    acc[i] +=
                        0.5 * q.mass * (q.v[0] * q.v[0] + q.v[1] * q.v[1]) / kt / snaps as f64;
                }
            }
            println!("total momentum {p0:?}, M = {total:.3}");
            let mut idx: Vec<usize> = (0..n).collect();
            idx.sort_by(|&a, &b| e.sys.p[a].mass.total_cmp(&e.sys.p[b].mass));
            for i in idx {
                let q = &e.sys.p[i];
                println!(
                    "a = {:.3} m/M = {:.4}: measured {:.4}, 1 − m/M = {:.4}",
                    q.radius,
                    q.mass / total,
                    acc[i],
                    1.0 - q.mass / total
                );
            }
        }
        "sizes" | "sizes-full" => {
            let size = if mode == "sizes-full" {
                Size::full()
            } else {
                Size::quick()
            };
            let checks = granular_edmd::studies::validate::size_checks(size);
            println!("{}", table(&checks));
        }
        _ => {
            let size = if mode == "full" {
                Size::full()
            } else {
                Size::quick()
            };
            let checks = rough_checks(size);
            println!("{}", table(&checks));
        }
    }
    eprintln!("{:.1} s", t.elapsed().as_secs_f64());
}

//! Diagnostic behind the cooling checks' estimator (REPORT.md, validation): free cooling
//! with the temperatures measured relative to the box's flow, for several numbers of
//! removed Fourier modes (`|n| ≤ n_max`, `K = 1, 5, 13, 29`; `granular_edmd::observe::flow`).
//!
//! `cargo run --release --example flow_modes -- gamma N_S N_L L REPLICAS R`: T_L/T_S of
//! the paper's mixture (a = 1, 2; m = 1, 8) against collisions per particle.
//! `cargo run --release --example flow_modes -- haff N REPLICAS R C0 C1`: Haff slope
//! `d ln T/dC` of equal disks at ν = 0.2, fitted over `C0…C1`.
use granular_edmd::core::engine::{Control, Engine, NoObserver, Stop};
use granular_edmd::effects::{Constant, NoBaths};
use granular_edmd::io::scene::{Checker, Scene};
use granular_edmd::observe::flow::{FlowFit, Snapshot, snapshot};
use granular_edmd::observe::stats::mean_se;
use granular_edmd::run::build_system;
use granular_edmd::theory;

const NMAX: [u32; 4] = [0, 1, 2, 3];

fn engine(text: &str, r: f64) -> Result<Engine<Constant, NoBaths>, String> {
    let s = Scene::from_toml(text, "diagnostic").map_err(|e| e.to_string())?;
    let sys = build_system(&s, Constant(r), NoBaths).map_err(|e| e.to_string())?;
    Ok(Engine::new(sys, Checker::Off))
}

/// Argument `k` of `a`, named `name` in the error.
fn arg<T: std::str::FromStr>(a: &[String], k: usize, name: &str) -> Result<T, String> {
    a[k].parse()
        .map_err(|_| format!("{name}: cannot read {:?} as a number", a[k]))
}

fn restitution(a: &[String], k: usize) -> Result<f64, String> {
    let r: f64 = arg(a, k, "R")?;
    if r > 0.0 && r <= 1.0 {
        Ok(r)
    } else {
        Err(format!("R: the restitution must lie in (0, 1], got {r}"))
    }
}

fn run_to(e: &mut Engine<Constant, NoBaths>, c: f64) -> Result<(), String> {
    let n = e.sys.n() as f64;
    let stop = Stop {
        collisions: (c * n / 2.0).round() as u64,
        time: None,
    };
    e.run(stop, &mut NoObserver, &mut Control::none())
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// True species temperatures with the flow modes `|n| ≤ nmax` removed.
fn temperatures(e: &Engine<Constant, NoBaths>, nmax: u32) -> Vec<f64> {
    let ns = e.sys.mass.len();
    let Snapshot {
        x,
        v,
        m,
        species: s,
    } = snapshot(&e.sys.p, e.sys.l, e.now);
    FlowFit::new(&x, &m, e.sys.l, nmax)
        .and_then(|f| f.temperatures(&v, &m, &s, ns))
        .unwrap_or_else(|| vec![f64::NAN; ns])
}

fn gamma(a: &[String]) -> Result<(), String> {
    let (ns, nl): (usize, usize) = (arg(a, 0, "N_S")?, arg(a, 1, "N_L")?);
    let l: f64 = arg(a, 2, "L")?;
    let reps: usize = arg(a, 3, "REPLICAS")?;
    let r = restitution(a, 4)?;
    if ns == 0 || nl == 0 || reps < 2 {
        return Err("N_S and N_L must be at least 1 and REPLICAS at least 2".into());
    }
    let cs: Vec<f64> = (1..=15).map(|k| 2.0 * k as f64).collect();
    let mut g = vec![vec![vec![]; NMAX.len()]; cs.len()];
    for rep in 0..reps {
        let mut e = engine(
            &format!(
                "version = 1\nseed = {}\n[box]\nlx = {l}\nly = {l}\n[[species]]\nname = \"s\"\nradius = 1.0\nmass = 1.0\ncount = {ns}\n[[species]]\nname = \"l\"\nradius = 2.0\nmass = 8.0\ncount = {nl}\n",
                90_000 + rep
            ),
            r,
        )?;
        for (ci, &c) in cs.iter().enumerate() {
            run_to(&mut e, c)?;
            for (mi, &nm) in NMAX.iter().enumerate() {
                let t = temperatures(&e, nm);
                g[ci][mi].push(t[1] / t[0]);
            }
        }
    }
    let area = l * l;
    let sp = [
        theory::Sp {
            a: 1.0,
            m: 1.0,
            n: ns as f64 / area,
            t: 1.0,
        },
        theory::Sp {
            a: 2.0,
            m: 8.0,
            n: nl as f64 / area,
            t: 1.0,
        },
    ];
    let gd = theory::gd_temperature_ratio(&sp, r);
    println!("# {ns} S + {nl} L, l = {l}, r = {r}, {reps} replicas; Garzó–Dufty {gd:.4}");
    println!("# C, then T_L/T_S ± SE for K = 1, 5, 13, 29 removed modes");
    for (ci, c) in cs.iter().enumerate() {
        print!("{c}");
        for x in &g[ci] {
            let m = mean_se(x);
            print!("\t{:.3} ± {:.3}", m.mean, m.se);
        }
        println!();
    }
    Ok(())
}

fn haff(a: &[String]) -> Result<(), String> {
    let n: usize = arg(a, 0, "N")?;
    let reps: usize = arg(a, 1, "REPLICAS")?;
    let r = restitution(a, 2)?;
    let (c0, c1): (f64, f64) = (arg(a, 3, "C0")?, arg(a, 4, "C1")?);
    if n < 30 || reps < 2 || !(c0 >= 0.0 && c1 >= c0 + 2.0) {
        return Err("N must be at least 30, REPLICAS at least 2, and 0 ≤ C0, C1 ≥ C0 + 2".into());
    }
    let l = (n as f64 * std::f64::consts::PI / 0.2).sqrt();
    let mut slopes = vec![vec![]; NMAX.len()];
    for rep in 0..reps {
        let mut e = engine(
            &format!(
                "version = 1\nseed = {}\n[box]\nlx = {l}\nly = {l}\n[[species]]\nname = \"d\"\nradius = 1.0\nmass = 1.0\ncount = {n}\n",
                70_000 + rep
            ),
            r,
        )?;
        let mut pts = vec![vec![]; NMAX.len()];
        let mut c = c0;
        while c <= c1 + 1e-9 {
            run_to(&mut e, c)?;
            for (mi, &nm) in NMAX.iter().enumerate() {
                pts[mi].push((c, temperatures(&e, nm)[0].ln()));
            }
            c += 1.0;
        }
        for (mi, p) in pts.iter().enumerate() {
            let k = p.len() as f64;
            let mx = p.iter().map(|q| q.0).sum::<f64>() / k;
            let my = p.iter().map(|q| q.1).sum::<f64>() / k;
            let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
            let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
            slopes[mi].push(sxy / sxx);
        }
    }
    let th = theory::haff_slope(r, theory::a2_van_noije_ernst(r));
    println!("# N = {n}, l = {l:.2}, r = {r}, {reps} replicas, C = {c0}…{c1}; theory {th:.6}");
    for (mi, s) in slopes.iter().enumerate() {
        let m = mean_se(s);
        println!(
            "K = {:2}: slope {:.6} ± {:.1e}, measured/theory {:.4}, z = {:.1}",
            [1, 5, 13, 29][mi],
            m.mean,
            m.se,
            m.mean / th,
            (m.mean - th) / m.se
        );
    }
    Ok(())
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let done = match a.first().map(String::as_str) {
        Some("gamma") if a.len() == 6 => gamma(&a[1..]),
        Some("haff") if a.len() == 6 => haff(&a[1..]),
        _ => Err(
            "usage: flow_modes gamma N_S N_L L REPLICAS R | flow_modes haff N REPLICAS R C0 C1"
                .into(),
        ),
    };
    if let Err(e) = done {
        eprintln!("flow_modes: {e}");
        std::process::exit(2);
    }
}

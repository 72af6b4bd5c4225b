//! Size distributions (PHYSICS.md §8): the drawn radii (in range, seeded, bit-reproducible,
//! the distribution's moments), masses from a density, size classes as species, the
//! fast engine against the reference engine with a continuous distribution (and rough
//! disks on top), a restart, the outputs (species.csv's summary, the XYZ radii) and the
//! statistics of the draws. Statistical assertions use 4.5 SE (false-alarm rate 7e-6 each).

use crate::common;

use common::{fast_against_reference, stop_and_resume};
use granular_edmd::core::engine::Control;
use granular_edmd::io::scene::Scene;
use granular_edmd::run::init::initial_particles;
use granular_edmd::run::{RunOptions, run_scene};

const POLY: &str = "version = 1\nseed = 5\n[box]\nlx = 60.0\nly = 60.0\n\
    [[species]]\nname = \"grains\"\nradius = { distribution = \"uniform\", min = 0.6, max = 1.6 }\ncount = 200\n\
    classes = [0.6, 1.0, 1.3, 1.6]\n\
    [[species]]\nname = \"tracers\"\nradius = { distribution = \"lognormal\", median = 2.0, sigma = 0.2, min = 1.5, max = 2.6 }\n\
    density = 0.5\ncount = 20\n\
    [collisions]\nrestitution = 0.9\n[baths]\n[[baths.line]]\nz = 15.0\ntemperature = 2.0\n[[baths.line]]\nz = 45.0\ntemperature = 1.0\n\
    [run]\nwarmup_collisions = 0\ncollisions = 20000\nsample_interval = 1.0\n";

fn scene(text: &str) -> Scene {
    Scene::from_toml(text, "test").unwrap()
}

#[test]
fn radii_are_drawn_in_range_by_class_and_reproducibly() {
    let s = scene(POLY);
    let names: Vec<&str> = s.species.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["grains.1", "grains.2", "grains.3", "tracers"]);
    assert_eq!(s.species[..3].iter().map(|x| x.count).sum::<usize>(), 200);
    let edges = [0.6, 1.0, 1.3, 1.6];
    for (k, sp) in s.species[..3].iter().enumerate() {
        assert_eq!(sp.family, "grains");
        assert_eq!(sp.class_range, Some([edges[k], edges[k + 1]]));
        assert_eq!(sp.radii.len(), sp.count);
        for (j, &a) in sp.radii.iter().enumerate() {
            assert!(a >= edges[k] && a <= edges[k + 1], "{a} outside class {k}");
            // m = a³ by default; the species radius is the largest (contact distances).
            assert_eq!(sp.mass_of(j), a * a * a);
            assert!(a <= sp.radius);
        }
    }
    let t = &s.species[3];
    for (j, &a) in t.radii.iter().enumerate() {
        assert!((1.5..=2.6).contains(&a));
        assert_eq!(t.mass_of(j), 0.5 * a * a * a);
    }
    // The same seed draws the same radii; another seed others.
    assert_eq!(scene(POLY).species, s.species);
    let other = scene(&POLY.replace("seed = 5", "seed = 6"));
    assert_ne!(other.species[0].radii, s.species[0].radii);
    // The disks carry their own radii and masses, none overlapping (random placement).
    let p = initial_particles(&s).unwrap();
    let mut mine: Vec<(u32, f64, f64)> = p.iter().map(|q| (q.species, q.radius, q.mass)).collect();
    let mut want: Vec<(u32, f64, f64)> = s
        .species
        .iter()
        .enumerate()
        .flat_map(|(k, sp)| (0..sp.count).map(move |j| (k as u32, sp.radius_of(j), sp.mass_of(j))))
        .collect();
    mine.sort_by(|a, b| a.partial_cmp(b).unwrap());
    want.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(mine, want);
    for (i, a) in p.iter().enumerate() {
        for b in &p[i + 1..] {
            let d = |k: usize| {
                let x = a.x[k] - b.x[k];
                x - 60.0 * (x / 60.0).round()
            };
            assert!(d(0).hypot(d(1)) >= a.radius + b.radius);
        }
    }
}

/// The draws follow their distributions: 20 000 uniform radii have the uniform mean and
/// variance, 20 000 truncated-Gaussian ones stay in their window with the mean of a
/// symmetric truncation, log-normal ones the log-mean and log-deviation asked for.
#[test]
fn draws_have_their_distributions_moments() {
    let species = |radius: &str| {
        let text = format!(
            "version = 1\nseed = 9\n[box]\nlx = 2000.0\nly = 2000.0\n[[species]]\nname = \"g\"\nradius = {radius}\ncount = 20000\n"
        );
        scene(&text).species[0].radii.clone()
    };
    let stats = |x: &[f64]| {
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let v = x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (n - 1.0);
        (m, v)
    };
    let n = 20000f64;
    let (m, v) = stats(&species(
        "{ distribution = \"uniform\", min = 0.5, max = 1.5 }",
    ));
    assert!((m - 1.0).abs() < 4.5 * (1.0f64 / 12.0 / n).sqrt(), "{m}");
    // Var of the sample variance of a uniform: (μ4 − σ⁴)/n = (1/80 − 1/144)/n.
    assert!(
        (v - 1.0 / 12.0).abs() < 4.5 * ((1.0 / 80.0 - 1.0 / 144.0) / n).sqrt(),
        "{v}"
    );
    let g = species("{ distribution = \"gaussian\", mean = 1.0, sd = 0.2, min = 0.7, max = 1.3 }");
    assert!(g.iter().all(|a| (0.7..=1.3).contains(a)));
    let (m, _) = stats(&g);
    assert!((m - 1.0).abs() < 4.5 * 0.2 / n.sqrt(), "{m}");
    let l: Vec<f64> = species("{ distribution = \"lognormal\", median = 1.0, sigma = 0.3 }")
        .iter()
        .map(|a| a.ln())
        .collect();
    let (m, v) = stats(&l);
    assert!(m.abs() < 4.5 * 0.3 / n.sqrt(), "{m}");
    assert!((v - 0.09).abs() < 4.5 * 0.09 * (2.0 / n).sqrt(), "{v}");
}

/// The fast engine against the reference engine, event by event and bit for bit, with
/// a continuous distribution, lines, the inelastic rule and rough disks on top.
#[test]
fn polydisperse_rough_disks_match_the_reference() {
    let small = POLY
        .replace("lx = 60.0\nly = 60.0", "lx = 36.0\nly = 36.0")
        .replace("count = 200", "count = 60")
        .replace("count = 20\n", "count = 6\n")
        .replace("z = 15.0", "z = 9.0")
        .replace("z = 45.0", "z = 27.0");
    let s = scene(&format!("{small}[rough]\nbeta = 0.3\n"));
    let sys = |s: &Scene| {
        let fx = granular_edmd::run::Effects {
            rule: granular_edmd::effects::Rough::with_lines(
                granular_edmd::effects::Constant(0.9),
                s.rough.clone().unwrap().beta,
                vec![0.5; s.species.len()],
                granular_edmd::effects::rough::Spin::Thermal {
                    temperature: 1.0,
                    seed: s.seed,
                },
                granular_edmd::effects::rough::LineSpin::Thermal { seed: s.seed },
            ),
            baths: granular_edmd::effects::Lines::new(
                s.lines.clone(),
                s.box_l[1],
                s.reset_distance,
                granular_edmd::effects::dynamics_rng(s.seed),
            ),
            flight: granular_edmd::effects::Ballistic,
            boundary: granular_edmd::effects::Periodic,
        };
        granular_edmd::run::build_system_with(s, fx).unwrap()
    };
    let sys = sys(&s);
    let (fast, reference) = fast_against_reference(sys, 10_000);
    assert_eq!(fast.sys.rule.omega(), reference.sys.rule.omega());
    // Each disk's inertia is q m a² of its own mass and radius.
    for (q, i) in fast.sys.p.iter().zip(fast.sys.rule.inertia()) {
        assert_eq!(*i, 0.5 * q.mass * q.radius * q.radius);
    }
}

/// A polydisperse run stopped half-way and resumed ends where the straight run ends;
/// its energy budget closes; species.csv summarizes each class's radii.
#[test]
fn a_polydisperse_run_restarts_bit_identically_and_reports_its_classes() {
    let s = scene(POLY);
    let straight = run_scene(&s, RunOptions::default(), &mut Control::none()).unwrap();
    assert!(
        straight.summary.energy.relative_residual < 1e-10,
        "{:?}",
        straight.summary.energy
    );
    let resumed = stop_and_resume(&s, 10_000, "sizes");
    assert_eq!(straight.final_particles, resumed.final_particles);
    let csv = String::from_utf8(granular_edmd::io::output::species_csv(&s, &straight)).unwrap();
    let mut rd = csv::Reader::from_reader(csv.as_bytes());
    let head = rd.headers().unwrap().clone();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 4);
    for (row, sp) in rows.iter().zip(&s.species) {
        let get = |c: &str| row[col(c)].parse::<f64>().unwrap();
        let mean = sp.radii.iter().sum::<f64>() / sp.count as f64;
        assert_eq!(get("radius_max"), sp.radius);
        assert_eq!(get("radius_min"), sp.min_radius());
        assert!((get("radius_mean") - mean).abs() < 1e-12);
        assert!(get("radius_sd") > 0.0);
    }
    assert_eq!(rows[1][col("class_low")].parse::<f64>().unwrap(), 1.0);
}

/// The Jenkins–Mancini check of the suite (quick length) passes with the radii's
/// moments and fails against the one-size equation of state at the same ν (Henderson,
/// A = 1): the check sees the size spread, it would catch an engine that treated every
/// disk as one radius. (The equipartition check's uncorrected ratio is told apart only at
/// full length: 6.3 SE in `edmd validate`, 4.1 SE here, inside the 4.5 SE tolerance.)
#[test]
fn the_jenkins_mancini_check_sees_the_size_spread() {
    use granular_edmd::studies::validate::{Size, size_checks};
    use granular_edmd::theory::henderson_z;
    let checks = size_checks(Size::quick());
    let z = checks
        .iter()
        .find(|c| c.name == "Z − 1, continuous radii")
        .unwrap();
    assert!(z.pass, "{z:?}");
    let s = scene(&granular_edmd::studies::validate::poly_scene(
        granular_edmd::studies::validate::POLY_SEED,
    ));
    let one_size = henderson_z(s.area_fraction()) - 1.0;
    assert!(
        (z.measured - one_size).abs() > z.tolerance,
        "{} vs {one_size}",
        z.measured
    );
}

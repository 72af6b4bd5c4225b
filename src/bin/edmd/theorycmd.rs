//! `edmd theory`: the kinetic-theory prediction of a scene's steady profiles (disks,
//! or spheres of one species).

use anyhow::{Context, Result, bail};
use granular_edmd::io::scene::Scene;
use granular_edmd::theory::hydro::Gas;
use granular_edmd::theory::periodic::Steady;
use granular_edmd::theory::{compare, mixture, steady, tracer};
use std::path::PathBuf;

/// Options of `edmd theory`.
#[derive(clap::Args)]
pub struct TheoryArgs {
    /// Scene file: a periodic box of smooth disks with bath lines, one species or two
    /// (solved together, or the larger as tracers with `--model tracer`); or of smooth
    /// spheres of one species with bath planes (the 3D Navier–Stokes transport).
    pub scene: PathBuf,
    /// Output folder for profiles.csv and theory.json (default out/theory/NAME).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Take each line's power from this run's summary.json (`line_power`) instead of the
    /// Maxwellian crossing model.
    #[arg(long)]
    pub source_from: Option<PathBuf>,
    /// Grid nodes over the box height (second order; even puts both of the paper's lines
    /// on nodes).
    #[arg(long, default_value_t = 800)]
    pub nodes: usize,
    /// Compare with a run (its folder or profiles.csv) or a golden file (.json) in the
    /// bulk between the lines: compare.md (with summary-row.md, one table row for a
    /// report's overview) in the output folder.
    #[arg(long)]
    pub compare: Option<PathBuf>,
    /// Two species: `mixture` solves both (the large disks' volume and dissipation act on
    /// the small), `tracer` takes the large disks as tracers in the small disks alone.
    #[arg(long, value_enum, default_value_t = Model::Mixture)]
    pub model: Model,
    /// Two species: leave out the heat-flux (first-order) terms of the large disks'
    /// balance, keeping the Maxwellian (Enskog) force alone.
    #[arg(long)]
    pub zeroth_order: bool,
}

/// How a two-species scene is solved.
#[derive(Clone, Copy, Debug, PartialEq, clap::ValueEnum)]
pub enum Model {
    /// Both species in one problem.
    Mixture,
    /// The larger species as tracers.
    Tracer,
}

/// The profiles to compare with: a run's folder or profiles.csv, or a golden file (the
/// paper cases with the half-box symmetry averaged over it, as the regression does).
fn reference_rows(path: &std::path::Path) -> Result<Vec<granular_edmd::observe::ProfileRow>> {
    if path.extension().is_some_and(|e| e == "json") {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("{}: cannot read", path.display()))?;
        let g: granular_edmd::studies::golden::GoldenFile = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a golden file", path.display()))?;
        return Ok(granular_edmd::studies::golden::comparable(
            &g.case,
            &g.profiles,
        ));
    }
    let file = if path.is_dir() {
        path.join("profiles.csv")
    } else {
        path.to_path_buf()
    };
    let mut rd = csv::Reader::from_path(&file)
        .with_context(|| format!("{}: cannot read profiles", file.display()))?;
    rd.deserialize()
        .collect::<Result<_, _>>()
        .with_context(|| format!("{}: not a profiles.csv", file.display()))
}

/// Each line's measured power per unit length from a run's summary.json.
fn measured_powers(dir: &std::path::Path, scene: &Scene) -> Result<Vec<f64>> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: cannot read the run's summary", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a summary.json", path.display()))?;
    if v["scene"].as_str() != Some(scene.name.as_str()) {
        bail!(
            "{}: the run is of scene `{}`, not `{}`",
            path.display(),
            v["scene"].as_str().unwrap_or("?"),
            scene.name
        );
    }
    let powers: Vec<f64> = v["line_power"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|l| l["power_per_length"].as_f64())
                .collect()
        })
        .unwrap_or_default();
    if powers.len() != scene.lines.len() {
        bail!(
            "{}: `line_power` lists {} lines, the scene has {} (a run of this build of this scene)",
            path.display(),
            powers.len(),
            scene.lines.len()
        );
    }
    Ok(powers)
}

/// The second species on the nodes: density, temperature, the balance's closure.
type Second = (Vec<f64>, Vec<f64>, f64);

/// Runs `edmd theory`.
pub fn cmd_theory(a: TheoryArgs) -> Result<()> {
    let scene = Scene::from_file(&a.scene)
        .with_context(|| format!("{}: scene is not valid", a.scene.display()))?;
    let measured = match &a.source_from {
        None => None,
        Some(dir) => Some(measured_powers(dir, &scene)?),
    };
    if a.nodes < 12 {
        bail!("--nodes: at least 12 grid nodes, got {}", a.nodes);
    }
    let failed = || format!("{}: the solver failed", a.scene.display());
    if scene.dimension == 3 {
        // Spheres: one species, the 3D transport; no tracers or mixture.
        let th = steady::scene_theory3(&scene, measured.as_deref())
            .map_err(|e| anyhow::anyhow!("{}: {e}", a.scene.display()))?;
        let sol = th.host.solve(a.nodes).with_context(failed)?;
        return report(&a, &scene, &th, measured.as_deref(), &sol, None);
    }
    let th = steady::scene_theory(&scene, measured.as_deref())
        .map_err(|e| anyhow::anyhow!("{}: {e}", a.scene.display()))?;
    // The small disks' profile, and the large disks' density, temperature and closure.
    let (sol, second): (_, Option<Second>) = match (&th.tracer, a.model) {
        (None, _) => (th.host.solve(a.nodes).with_context(failed)?, None),
        (Some((_, t)), Model::Tracer) => {
            let sol = th.host.solve(a.nodes).with_context(failed)?;
            let tp = tracer::tracer_profile(&th.host, &sol, t, !a.zeroth_order);
            (sol, Some((tp.n, tp.t, tp.closure)))
        }
        (Some((_, t)), Model::Mixture) => {
            let mx = mixture::Mixture {
                host: th.host.clone(),
                large: *t,
                first_order: !a.zeroth_order,
            };
            let s = mx.solve(a.nodes).with_context(failed)?;
            (s.small, Some((s.n_large, s.t_large, s.closure)))
        }
    };
    report(&a, &scene, &th, measured.as_deref(), &sol, second)
}

/// Writes the profiles, theory.json and, with `--compare`, the comparison, and prints
/// the summary line: disks or spheres.
fn report<G: Gas>(
    a: &TheoryArgs,
    scene: &Scene,
    th: &steady::SceneTheory<G>,
    measured: Option<&[f64]>,
    sol: &Steady,
    second: Option<Second>,
) -> Result<()> {
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join("theory").join(&scene.name));
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create", out.display()))?;
    let rows = steady::profile_rows(
        scene,
        th,
        sol,
        second.as_ref().map(|(n, t, _)| (&n[..], &t[..])),
    );
    granular_edmd::io::output::write_atomic(
        &out.join("profiles.csv"),
        &granular_edmd::io::output::profiles_csv(&rows),
    )
    .with_context(|| format!("{}: cannot write profiles.csv", out.display()))?;
    if let Some(tc) = scene.tc {
        eprintln!(
            "note: the scene's TC model (t_c = {tc}) is not modelled; the theory takes r = {} for every collision",
            scene.restitution
        );
    }
    let m = sol.t.len();
    let (coldest, hottest) = (0..m).fold((0, 0), |(c, h), i| {
        (
            if sol.t[i] < sol.t[c] { i } else { c },
            if sol.t[i] > sol.t[h] { i } else { h },
        )
    });
    let node = |i: usize| {
        serde_json::json!({
            "z": sol.z[i], "n": sol.n[i], "temperature": sol.t[i],
            "knudsen": th.host.knudsen(sol, i),
            "n_second": second.as_ref().map(|s| s.0[i]),
            "temperature_second": second.as_ref().map(|s| s.1[i]),
        })
    };
    // Knudsen numbers a quarter of the way from each line to the next.
    let kn: Vec<serde_json::Value> = scene
        .lines
        .iter()
        .map(|l| {
            let z = l.z + scene.box_l[1] / (4.0 * scene.lines.len() as f64);
            let i = ((z - sol.z[0]).rem_euclid(scene.box_l[1]) / (scene.box_l[1] / m as f64))
                .round() as usize
                % m;
            node(i)
        })
        .collect();
    if let Some(path) = &a.compare {
        let run = reference_rows(path)?;
        let ly = scene.box_l[1];
        let z0 = scene.lines[0].z;
        let gap = scene
            .lines
            .iter()
            .skip(1)
            .map(|l| (l.z - z0).rem_euclid(ly))
            .fold(ly, f64::min);
        let mirror = scene.lines.len() == 2 && (gap - ly / 2.0).abs() < 1e-9 * ly;
        let ds: Vec<f64> = (1..)
            .map(|k| 10.0 * k as f64)
            .take_while(|d| *d <= gap - 10.0 + 1e-9)
            .collect();
        let pts = compare::bulk_points(&run, &rows, ly, z0, &ds, mirror);
        if pts.is_empty() {
            bail!(
                "{}: no species in common with the scene's theory (or other slices)",
                path.display()
            );
        }
        let kn = |d: f64| {
            let i = ((d + z0 - sol.z[0]).rem_euclid(ly) / (ly / m as f64)).round() as usize % m;
            th.host.knudsen(sol, i)
        };
        let mut md = format!(
            "{} against {} (theory: {}; d = distance above the line at z = {z0}{})\n\n",
            scene.name,
            path.display(),
            match &a.source_from {
                Some(dir) => format!("line powers measured in {}", dir.display()),
                None => "modelled line powers".into(),
            },
            if mirror {
                ", averaged with its mirror image below it"
            } else {
                ""
            }
        );
        md += &compare::markdown(&pts, &kn);
        write_atomic(&out.join("compare.md"), md.as_bytes())?;
        write_atomic(
            &out.join("summary-row.md"),
            summary_row(scene, &pts, &kn, th.tracer.is_some()).as_bytes(),
        )?;
    }
    // Said wherever the powers are printed: the modelled power is a rough estimate
    // (REPORT.md finds it 36–46 % below the measured one in the paper's scenes).
    let power_source = if measured.is_some() {
        "measured"
    } else {
        "modelled"
    };
    let info = serde_json::json!({
        "scene": scene.name,
        "version": env!("CARGO_PKG_VERSION"),
        "commit": granular_edmd::run::COMMIT,
        "host_species": scene.species[th.host_species].name,
        "tracer_species": th.tracer.as_ref().map(|(k, _)| scene.species[*k].name.clone()),
        "source": match (&measured, &a.source_from) {
            (Some(_), Some(dir)) => format!("measured: each line's power from {}", dir.display()),
            _ => "modelled: Maxwellian crossings at each line's temperature".into(),
        },
        "nodes": a.nodes,
        "tc_model": scene.tc.map(|tc| format!("not modelled: the theory takes r = {} for every collision; the run's TC model (t_c = {tc}) makes collisions within t_c of a disk's last one elastic", scene.restitution)),
        "newton_iterations": sol.iterations,
        "pressure": sol.p,
        "line_power_per_length": sol.powers,
        "line_powers": scene.lines.iter().zip(&sol.powers).map(|(l, w)| serde_json::json!({
            "z": l.z,
            "temperature": l.temperature,
            "power_per_length": w,
            "source": power_source,
        })).collect::<Vec<_>>(),
        "coldest": node(coldest),
        "hottest": node(hottest),
        "quarter_points": kn,
        "model": th.tracer.as_ref().map(|_| format!("{}{}", format!("{:?}", a.model).to_lowercase(), if a.zeroth_order { ", zeroth order" } else { ", with the heat-flux terms" })),
        "large_disks_closure": second.as_ref().map(|s| s.2),
    });
    granular_edmd::io::output::write_atomic(
        &out.join("theory.json"),
        serde_json::to_string_pretty(&info)?.as_bytes(),
    )
    .with_context(|| format!("{}: cannot write theory.json", out.display()))?;
    println!(
        "{}: pressure {:.6}, T {:.5} … {:.5}, line powers {:?} per unit length ({}){}; outputs in {}",
        scene.name,
        sol.p,
        sol.t[coldest],
        sol.t[hottest],
        sol.powers
            .iter()
            .map(|w| format!("{w:.4e}"))
            .collect::<Vec<_>>(),
        match &a.source_from {
            Some(dir) => format!("measured in {}", dir.display()),
            None => "modelled from Maxwellian crossings, not measured: pass --source-from RUN_DIR \
                     for the measured powers"
                .into(),
        },
        match &second {
            Some((_, t, _)) => {
                let g: Vec<f64> = t.iter().zip(&sol.t).map(|(a, b)| a / b).collect();
                format!(
                    ", T_L/T_S {:.4} … {:.4}",
                    g.iter().cloned().fold(f64::INFINITY, f64::min),
                    g.iter().cloned().fold(0.0, f64::max)
                )
            }
            None => String::new(),
        },
        out.display()
    );
    Ok(())
}

fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    granular_edmd::io::output::write_atomic(path, bytes)
        .with_context(|| format!("{}: cannot write", path.display()))
}

/// One row of the overview table: scene, r, the lines' temperature ratio, Kn over the
/// bulk (20 … gap − 20 from the first line), the deviations at the point farthest from
/// both lines, and the largest |deviation| over the bulk, for the host; for two species
/// the segregation there (run, theory), its largest |deviation| over the bulk, and
/// `T_L/T_S` there (run, theory).
fn summary_row(
    scene: &Scene,
    pts: &[compare::Point],
    kn: &dyn Fn(f64) -> f64,
    mixture: bool,
) -> String {
    let host = &pts[0].species;
    let hs: Vec<&compare::Point> = pts.iter().filter(|p| &p.species == host).collect();
    let far = hs.len() / 2;
    let bulk: Vec<&&compare::Point> = hs
        .iter()
        .filter(|p| p.d >= 20.0 - 1e-9 && p.d <= hs.last().map_or(0.0, |l| l.d) - 10.0 + 1e-9)
        .collect();
    let pct = |e: compare::Est| format!("{:+.1} ± {:.1} %", 100.0 * e.v, 100.0 * e.se);
    let worst = |f: &dyn Fn(&compare::Point) -> compare::Est| {
        bulk.iter()
            .map(|p| f(p))
            .max_by(|a, b| a.v.abs().total_cmp(&b.v.abs()))
            .map_or("—".into(), pct)
    };
    let kns: Vec<f64> = bulk.iter().map(|p| kn(p.d)).collect();
    let t_ratio = if scene.lines.len() == 2 {
        format!(
            "{}",
            scene.lines[0].temperature / scene.lines[1].temperature
        )
    } else {
        "—".into()
    };
    let p = hs[far];
    let mut row = format!(
        "| {} | {} | {} | {:.3} … {:.3} | {} | {} | {} | {} |",
        scene.name,
        scene.restitution,
        t_ratio,
        kns.iter().cloned().fold(f64::INFINITY, f64::min),
        kns.iter().cloned().fold(0.0, f64::max),
        pct(p.rel.deviation(p.rel_theory)),
        pct(p.t.deviation(p.t_theory)),
        worst(&|p| p.rel.deviation(p.rel_theory)),
        worst(&|p| p.t.deviation(p.t_theory)),
    );
    if mixture && let Some(tracer) = pts.iter().map(|p| &p.species).find(|s| *s != host) {
        let r = compare::pair_ratios(pts, host, tracer);
        let (seg, temp) = &r[far];
        let seg_worst = r
            .iter()
            .filter(|(s, _)| bulk.iter().any(|p| p.d == s.0))
            .map(|(s, _)| s.1.deviation(s.2))
            .max_by(|a, b| a.v.abs().total_cmp(&b.v.abs()))
            .map_or("—".into(), pct);
        row += &format!(
            " {:.3} ± {:.3} | {:.3} | {} | {:.4} ± {:.4} | {:.4} |",
            seg.1.v, seg.1.se, seg.2, seg_worst, temp.1.v, temp.1.se, temp.2
        );
    } else {
        row += " — | — | — | — | — | — |";
    }
    row + "\n"
}

//! `edmd accuracy`: what accuracy costs in time, for any scene.

use crate::ExitError;
use granular_edmd::io::scene::Scene;
use granular_edmd::studies::accuracy::{
    Blocking, CheckerRow, SamplingRow, SliceRow, Study, TcHaffRow, TcRow, blocking_study,
    checker_study, sampling_study, slice_study, study, tc_haff, tc_study,
};
use granular_edmd::studies::golden::GoldenFile;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Options of `edmd accuracy`.
#[derive(clap::Args)]
pub struct AccuracyArgs {
    /// Scenes to study (default: scenes/elastic-mono.toml and scenes/fig2-r0.95.toml, with
    /// the TC study on scenes/fig2-r0.60.toml: the study of the report).
    pub scenes: Vec<PathBuf>,
    /// Production collisions of each statistical study.
    #[arg(long, default_value_t = 20_000_000)]
    pub collisions: u64,
    /// Micro-blocks the production is cut into.
    #[arg(long, default_value_t = 256)]
    pub micro: usize,
    /// Folder of the golden files (references for profiles and T_L/T_S).
    #[arg(long, default_value = "golden")]
    pub golden: PathBuf,
    /// Folder for the JSON results (default out/accuracy; with --report, validation).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Folder for the figures (default: the output folder; with --report, figures).
    #[arg(long)]
    pub figures: Option<PathBuf>,
    /// Update the accuracy section of this report (REPORT.md if no file is given);
    /// without it the section goes to report.md in the output folder.
    #[arg(long, num_args = 0..=1, default_missing_value = "REPORT.md")]
    pub report: Option<PathBuf>,
    /// Shorter runs (a tenth), for a first look.
    #[arg(long)]
    pub quick: bool,
}

#[derive(Serialize)]
struct Systematics {
    scene: String,
    slices: Vec<SliceRow>,
    sampling: Vec<SamplingRow>,
    blocking: Option<Blocking>,
    checker: Vec<CheckerRow>,
    tc_scene: Option<String>,
    tc: Vec<TcRow>,
    tc_haff: Vec<TcHaffRow>,
}

fn usage(m: impl std::fmt::Display) -> ExitError {
    ExitError::Usage(m.to_string())
}

fn fail(m: impl std::fmt::Display) -> ExitError {
    ExitError::Failure(anyhow::anyhow!("{m}"))
}

pub fn cmd_accuracy(a: AccuracyArgs) -> Result<(), ExitError> {
    let report_mode = a.scenes.is_empty();
    let paths: Vec<PathBuf> = if report_mode {
        vec![
            PathBuf::from("scenes/elastic-mono.toml"),
            PathBuf::from("scenes/fig2-r0.95.toml"),
        ]
    } else {
        a.scenes.clone()
    };
    if a.collisions < 16 * a.micro as u64 {
        return Err(usage(format!(
            "--collisions {}: need at least 16 collisions per micro-block ({} micro-blocks)",
            a.collisions, a.micro
        )));
    }
    let scale = if a.quick { 0.02 } else { 1.0 };
    let k = |c: f64| ((c * scale) as u64).max(20_000);
    let committed = a.report.is_some();
    let out = crate::out_dir(a.out.clone(), committed, "validation", "accuracy");
    let figures = a.figures.clone().unwrap_or_else(|| {
        if committed {
            PathBuf::from("figures")
        } else {
            out.clone()
        }
    });
    let report = crate::report_path(a.report.clone(), &out);
    std::fs::create_dir_all(&out).map_err(|e| usage(format!("{}: {e}", out.display())))?;
    std::fs::create_dir_all(&figures).map_err(|e| usage(format!("{}: {e}", figures.display())))?;
    let scenes: Vec<Scene> = paths
        .iter()
        .map(|p| crate::load_scene(p))
        .collect::<Result<_, _>>()?;
    if let Some((p, _)) = paths.iter().zip(&scenes).find(|(_, s)| s.dimension == 3) {
        return Err(usage(format!(
            "{}: the accuracy study runs disk scenes; this one has dimension = 3",
            p.display()
        )));
    }
    let started = std::time::Instant::now();
    let mut studies = Vec::new();
    for s in &scenes {
        let g = GoldenFile::load(&a.golden, &s.name).ok();
        tracing::info!(
            "{}: statistical study, {} collisions in {} micro-blocks{}",
            s.name,
            k(a.collisions as f64),
            a.micro,
            if g.is_some() {
                ", golden reference"
            } else {
                ""
            }
        );
        let st = study(s, k(a.collisions as f64), a.micro, g.as_ref()).map_err(fail)?;
        studies.push(st);
    }
    // Systematics on the last scene (the paper scene in report mode).
    let sys_scene = scenes.last().expect("at least one scene").clone();
    tracing::info!(
        "{}: slices, sampling interval, blocking, checker",
        sys_scene.name
    );
    let slices = slice_study(&sys_scene, &[10, 20, 40, 80, 160], k(1e7)).map_err(fail)?;
    let sampling = sampling_study(
        &sys_scene,
        &[0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0],
        k(5e6),
    );
    let blocking = blocking_study(&sys_scene, if a.quick { 8192 } else { 65_536 }, 1.0).ok();
    let checker = checker_study(&sys_scene, k(2e6));
    let tc_path = if report_mode {
        Some(PathBuf::from("scenes/fig2-r0.60.toml"))
    } else {
        paths
            .iter()
            .zip(&scenes)
            .find(|(_, s)| s.restitution < 1.0)
            .map(|(p, _)| p.clone())
    };
    let (tc_scene, tc, tc_h) = match &tc_path {
        Some(p) => {
            let s = crate::load_scene(p)?;
            if s.dimension == 3 {
                return Err(usage(format!(
                    "{}: the accuracy study runs disk scenes; this one has dimension = 3",
                    p.display()
                )));
            }
            tracing::info!("{}: TC model t_c study", s.name);
            let g = GoldenFile::load(&a.golden, &s.name).ok();
            let rows = tc_study(
                &s,
                &[0.0, 1e-6, 1e-5, 1e-4, 1e-3],
                k(1e6),
                k(1e7),
                g.as_ref(),
            );
            let haff = tc_haff(
                0.9,
                &[0.0, 1e-4, 1e-3, 1e-2, 3e-2],
                if a.quick { 16 } else { 200 },
            );
            (Some(s.name.clone()), rows, haff)
        }
        None => (None, vec![], vec![]),
    };
    let sys = Systematics {
        scene: sys_scene.name.clone(),
        slices,
        sampling,
        blocking,
        checker,
        tc_scene,
        tc,
        tc_haff: tc_h,
    };
    let secs = started.elapsed().as_secs_f64();
    let flags = format!(
        "{}{}",
        if a.quick { " --quick" } else { "" },
        if committed { " --report" } else { "" }
    );
    let cmd = if report_mode {
        format!("edmd accuracy{flags}")
    } else {
        format!(
            "edmd accuracy {}{flags}",
            paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(" ")
        )
    };
    let tag = if report_mode {
        "accuracy".to_string()
    } else {
        format!(
            "accuracy-{}",
            scenes
                .iter()
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join("+")
        )
    };
    let json = serde_json::json!({
        "command": cmd, "version": granular_edmd::run::VERSION,
        "commit": granular_edmd::run::COMMIT, "seconds": secs,
        "studies": studies, "systematics": sys,
    });
    let jp = out.join(format!("{tag}.json"));
    granular_edmd::io::output::write_atomic(&jp, &serde_json::to_vec_pretty(&json).expect("json"))
        .map_err(|e| fail(e.to_string()))?;
    let f_cpu = figures.join(format!("{tag}-cpu.svg"));
    let f_col = figures.join(format!("{tag}-collisions.svg"));
    let f_blk = figures.join(format!("{tag}-blocking.svg"));
    granular_edmd::plots::accuracy_plot(&studies, true, &f_cpu).map_err(fail)?;
    granular_edmd::plots::accuracy_plot(&studies, false, &f_col).map_err(fail)?;
    if let Some(b) = &sys.blocking {
        granular_edmd::plots::blocking_plot(b, &f_blk).map_err(fail)?;
    }
    let rel = |f: &Path| PathBuf::from(crate::link(&report, f));
    let md = render(
        &studies,
        &sys,
        &cmd,
        secs,
        &rel(&f_cpu),
        &rel(&f_col),
        &rel(&f_blk),
    );
    println!("{md}");
    crate::update_report(&report, "accuracy", &md).map_err(ExitError::Failure)?;
    eprintln!(
        "accuracy section of {} updated; raw numbers in {}",
        report.display(),
        jp.display()
    );
    Ok(())
}

/// Least-squares slope of ln(rel. SE) against ln(slices).
fn slice_exponent(rows: &[SliceRow]) -> f64 {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| ((r.slices as f64).ln(), r.rel_se.ln()))
        .collect();
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:.3} %", 100.0 * x)
    } else {
        "—".into()
    }
}

fn dur(s: f64) -> String {
    if !s.is_finite() {
        "—".into()
    } else if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 2.0 * 86400.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} days", s / 86400.0)
    }
}

fn render(
    studies: &[Study],
    sys: &Systematics,
    cmd: &str,
    secs: f64,
    f_cpu: &Path,
    f_col: &Path,
    f_blk: &Path,
) -> String {
    let mut s = String::from("## What accuracy costs in time\n\n");
    s.push_str(
        "How long must I run to know X to within Y? Each study cuts one production run into \
         equal micro-blocks; a run of length k is the first k of them. The standard error is \
         the plateau of a blocking analysis over those k blocks (at least 8), the error is the \
         distance from the reference. The cost table extrapolates the longest run's SE as \
         1/√t, which the plots show it follows. CPU seconds are one thread on this machine.\n\n",
    );
    for st in studies {
        s.push_str(&format!(
            "**{}** (N = {}, seed {}, {} production collisions in {} micro-blocks, {:.3e} collisions per CPU second)\n\n",
            st.scene, st.n, st.seed, st.collisions, st.micro_blocks, st.collisions_per_second
        ));
        s.push_str("| observable | estimate (longest run) | rel. SE | rel. error | reference | reference's own rel. uncertainty |\n|---|---|---|---|---|---|\n");
        for x in &st.series {
            let p = x.points.last().expect("points");
            s.push_str(&format!(
                "| {} | {:.6} | {} | {} | {} | {} |\n",
                x.name,
                p.estimate,
                pct(p.rel_se),
                p.rel_error.map_or("—".into(), pct),
                match x.reference {
                    Some(r) => format!("{r:.6} ({})", x.reference_source),
                    None => x.reference_source.clone(),
                },
                if x.reference_rel_uncertainty > 0.0 {
                    pct(x.reference_rel_uncertainty)
                } else {
                    "—".into()
                }
            ));
        }
        if let (Some(x), Some(g)) = (st.series.last(), st.golden_collisions)
            && x.reference_rel_uncertainty > 0.0
        {
            let p = x.points.last().expect("points");
            let extrap = p.rel_se * (p.collisions as f64 / g as f64).sqrt();
            s.push_str(&format!(
                "\nCheck of the extrapolation: this run's profile SE scaled as 1/√t to the golden run's \
                 length ({g:.2e} collisions) predicts {}; the golden run's own block SE is {}. {}\n",
                pct(extrap),
                pct(x.reference_rel_uncertainty),
                if x.reference_rel_uncertainty > 1.5 * extrap {
                    "The longer run sees slower fluctuations (large disks moving between the slabs) \
                     that a run of this length cannot resolve: its SE, and the cost table below, are \
                     optimistic for the profile. Trust the golden run's SE for long runs."
                } else {
                    "They agree: the extrapolation holds."
                }
            ));
        }
        s.push_str("\nCost to reach a relative standard error:\n\n| observable | target | collisions | collisions per particle | CPU time here |\n|---|---|---|---|---|\n");
        for c in &st.costs {
            s.push_str(&format!(
                "| {} | {} | {:.2e} | {:.3e} | {} |\n",
                c.observable,
                pct(c.target),
                c.collisions,
                c.collisions_per_particle,
                dur(c.cpu_seconds)
            ));
        }
        s.push('\n');
    }
    s.push_str(&format!(
        "![accuracy against CPU time]({})\n\n![accuracy against collisions]({})\n\n",
        f_cpu.display(),
        f_col.display()
    ));
    s.push_str("Where the error (red points) falls with the SE, the estimate is unbiased within its error; where it levels off at the reference's own uncertainty (red line), more run time buys nothing against that reference.\n\n");
    s.push_str(&format!("**Slices** ({}; one run, all binnings observed at once):\n\n| slices | width (Z) | RMS rel. SE of ρ_L | SE / √(slices/80) | largest step between neighbours (ρ/⟨ρ⟩) |\n|---|---|---|---|---|\n", sys.scene));
    for r in &sys.slices {
        s.push_str(&format!(
            "| {} | {:.2} | {} | {} | {:.3} |\n",
            r.slices,
            r.width,
            pct(r.rel_se),
            pct(r.rel_se_scaled),
            r.max_step
        ));
    }
    let p = slice_exponent(&sys.slices);
    s.push_str(&format!(
        "\nMeasured: the per-slice SE grows as slices^{p:.2}. Counting noise alone would give slices^0.5 \
         (the scaled column would be constant); a smaller exponent means that the error is dominated by \
         slow collective motion common to neighbouring slices (large disks moving between the slabs), \
         so finer slices cost less extra run time than counting statistics suggests. Coarse binning \
         costs resolution instead (the step column).\n\n"
    ));
    if let Some(b) = &sys.blocking {
        let plateau = b.levels.iter().map(|l| l.se).fold(f64::NAN, f64::max);
        let tau = if b.plateau {
            format!(
                "integrated correlation time τ = {:.1} time units",
                b.correlation_time
            )
        } else {
            format!(
                "**no plateau**: the SE still rises at the longest blocks, so the series holds modes \
                 slower than this run resolves (composition relaxation across the box, about 700 τ0 by \
                 PHYSICS.md §5.2, and the slower exchange of large disks between the slabs); τ ≥ {:.0} \
                 time units is only a lower bound, and so is the SE of any run of this length",
                b.correlation_time
            )
        };
        s.push_str(&format!(
            "**Sampling interval against the correlation time.** Blocking analysis of {} over {} samples: naive SE {:.3e}, largest {:.3e}; {tau}.\n\n![blocking]({})\n\n",
            b.observable,
            b.levels[0].blocks,
            b.levels[0].se,
            plateau,
            f_blk.display()
        ));
    }
    s.push_str(&format!("Sampling interval at a fixed run length ({}):\n\n| interval | samples | rel. SE of T_L/T_S | RMS rel. SE of ρ_L | collisions/s |\n|---|---|---|---|---|\n", sys.scene));
    for r in &sys.sampling {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {:.3e} |\n",
            r.interval,
            r.samples,
            pct(r.ratio_rel_se),
            pct(r.profile_rel_se),
            r.collisions_per_second
        ));
    }
    s.push_str("\nSamples closer than the correlation time are not independent: below it the SE stops improving while sampling still costs time; far above it (100, 300) the SE grows because too few samples are left.\n\n");
    s.push_str(&format!("**State checker** ({}):\n\n| checker | collisions | collisions/s | slowdown |\n|---|---|---|---|\n", sys.scene));
    for r in &sys.checker {
        s.push_str(&format!(
            "| {} | {} | {:.3e} | {:.1}× |\n",
            r.checker, r.collisions, r.collisions_per_second, r.slowdown
        ));
    }
    if let Some(tcs) = &sys.tc_scene {
        s.push_str(&format!("\n**TC model** on {tcs} (t_c = 0: without the model):\n\n| t_c | outcome | collisions | elastic fraction | 1 − e^(−2ω t_c) | S | clustering | ρ_L RMS vs golden (t_c = 1e-5) | expected from SEs | collisions/s | simulated time per CPU s |\n|---|---|---|---|---|---|---|---|---|---|---|\n"));
        for r in &sys.tc {
            s.push_str(&format!(
                "| {:e} | {} | {} | {} | {} | {:.3} | {:.2} | {} | {} | {:.3e} | {:.1} |\n",
                r.tc,
                r.outcome,
                r.collisions,
                pct(r.elastic_fraction),
                pct(r.poisson_estimate),
                r.segregation,
                r.clustering,
                r.profile_rms_vs_golden.map_or("—".into(), pct),
                r.profile_rms_noise.map_or("—".into(), pct),
                r.collisions_per_second,
                r.sim_time_per_second
            ));
        }
        s.push_str(
            "\nThe elastic fraction in the clustered gas is far above the homogeneous estimate \
             1 − e^(−2ω t_c) with the mean rate ω: the TC model acts where the local collision \
             rate is high, in the clusters, which is what it is for. A profile difference from the \
             golden run (made with t_c = 1e-5) well above the SE column is an effect of t_c or of \
             slow cluster motion; compare several seeds before reading it as the former. Without the model (t_c = 0) this \
             seed happens to survive the run; seeds 2 and 3 of the same scene collapse after about \
             2e7 events (`edmd run` with `tc` removed: the watchdog's error names the particles).\n",
        );
        s.push_str("\nHaff's law at r = 0.9 under the TC model (N = 100, ν = 0.2, fit over C = 5…40, as in the validation suite):\n\n| t_c | d ln T/dC | theory (no TC) | ratio | elastic fraction |\n|---|---|---|---|---|\n");
        for r in &sys.tc_haff {
            s.push_str(&format!(
                "| {:e} | {:.5} ± {:.5} | {:.5} | {:.4} | {} |\n",
                r.tc,
                r.slope.mean,
                r.slope.se,
                r.theory,
                r.slope.mean / r.theory,
                pct(r.elastic_fraction)
            ));
        }
    }
    s.push_str(&format!(
        "\n{} The whole study took {:.0} s.\n",
        crate::provenance_line(cmd),
        secs
    ));
    s
}

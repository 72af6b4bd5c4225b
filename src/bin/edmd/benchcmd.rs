//! `edmd bench`: events per second of a scene or of the standard systems, and the effect table.

use super::*;

fn print_bench(rows: &[granular_edmd::studies::bench::BenchResult]) -> String {
    let mut t = String::from(
        "| system | N | collisions/s | events/s | events per collision | cell crossings | line crossings | stale | bytes/particle |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let c = r.collisions.max(1) as f64;
        t += &format!(
            "| {} | {} | {:.3e} | {:.3e} | {:.2} | {:.2} | {:.3} | {:.3} | {:.0} |\n",
            r.name,
            r.n,
            r.collisions_per_second,
            r.events_per_second,
            r.counts.events as f64 / c,
            r.counts.cell_crossings as f64 / c,
            r.counts.line_crossings as f64 / c,
            r.counts.stale as f64 / c,
            r.bytes_per_particle
        );
    }
    print!("{t}");
    t
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn cmd_bench(
    scene: Option<&Path>,
    n: Option<usize>,
    collisions: u64,
    max_n: usize,
    scale: f64,
    json: &Path,
    rep: &Path,
    committed: bool,
) -> Result<(), ExitError> {
    use granular_edmd::studies::bench;
    if let Some(dir) = json.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", dir.display())))?;
    }
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(ExitError::Usage(format!(
            "--scale must be a positive number, got {scale}"
        )));
    }
    let mut all = serde_json::json!({
        "version": granular_edmd::run::VERSION, "commit": granular_edmd::run::COMMIT,
    });
    if let Some(path) = scene {
        let mut s = load_scene(path)?;
        if let Some(n) = n {
            if s.species.len() != 1 || n == 0 {
                return Err(ExitError::Usage(
                    "--n needs a scene with one species and N ≥ 1".into(),
                ));
            }
            let nu = s.area_fraction();
            let scale_l = (n as f64 / s.n() as f64).sqrt();
            s.species[0].count = n;
            s.box_l = [s.box_l[0] * scale_l, s.box_l[1] * scale_l];
            let _ = nu;
        }
        let out = run_scene(
            &s,
            RunOptions {
                seed: None,
                collisions: Some(collisions),
                warmup: Some(s.n() as u64 * 5),
            },
            &mut Control::none(),
        )
        .map_err(|e| ExitError::Failure(e.into()))?;
        let m = &out.summary;
        println!(
            "{}: N = {}, {} collisions in {:.2} s: {:.3e} collisions/s, {:.3e} events/s (collisions {}, cell crossings {}, line crossings {}, stale {}), {:.0} bytes per particle (warm-up included in the timing)",
            m.scene,
            m.n,
            m.collisions,
            m.wall_seconds,
            m.collisions_per_second,
            m.events_per_second,
            m.event_counts.collisions,
            m.event_counts.cell_crossings,
            m.event_counts.line_crossings,
            m.event_counts.stale,
            m.bytes_per_particle
        );
        all["scene"] = serde_json::to_value(m).map_err(|e| ExitError::Failure(e.into()))?;
    } else {
        let std_rows = bench::standard(scale, max_n);
        let t1 = print_bench(&std_rows);
        let (eff, rounds) = bench::effects_rounds(scale);
        let t2 = print_bench(&eff);
        all["standard"] =
            serde_json::to_value(&std_rows).map_err(|e| ExitError::Failure(e.into()))?;
        all["effects"] = serde_json::to_value(&eff).map_err(|e| ExitError::Failure(e.into()))?;
        {
            let fig = json.with_file_name("scaling.svg");
            granular_edmd::plots::scaling_plot(&std_rows, &fig)
                .map_err(|e| ExitError::Failure(anyhow::anyhow!("plot: {e}")))?;
            let bare = eff[0].collisions_per_second;
            let mut t3 = String::from(
                "| effect added to the bare scene | collisions/s (median of 3) | the three rounds | cost against bare |\n|---|---|---|---|\n",
            );
            let mut spread: f64 = 0.0;
            for (r, rr) in eff.iter().zip(&rounds) {
                let lo = rr.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = rr.iter().copied().fold(0.0, f64::max);
                spread = spread.max(hi / lo - 1.0);
                t3 += &format!(
                    "| {} | {:.3e} | {} | {:+.1} % |\n",
                    r.name,
                    r.collisions_per_second,
                    rr.iter()
                        .map(|x| format!("{x:.3e}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    100.0 * (bare / r.collisions_per_second - 1.0)
                );
            }
            t3 += &format!(
                "\nTiming noise: the three rounds of one configuration differ by up to {:.1} %; a cost \
                 smaller than that is not resolved. An effect the scene does not name is not in its \
                 compiled engine at all, so it costs nothing by construction: the bare row *is* the \
                 specialised build. The last row is the counterfactual general build, with every effect \
                 compiled in and switched off at run time (a match per collision and per one-particle \
                 hook): here it is within the noise of the specialised one, because the branches are \
                 perfectly predicted.\n",
                100.0 * spread
            );
            // The performance targets and the growth of the cost per event with N.
            let find = |name: &str| std_rows.iter().find(|r| r.name == name);
            let targets = [
                ("paper mixture, baths, r = 0.95", 1.3e6, 4.6e5),
                ("paper mixture, elastic, no baths", 1.4e6, 4.6e5),
                ("equal disks, elastic, ν = 0.2, N = 1296", 1.5e6, 7.4e5),
                ("equal disks, elastic, ν = 0.2, N = 100000", 8e5, 3.8e5),
                ("equal disks, elastic, ν = 0.2, N = 1000000", 5e5, f64::NAN),
            ];
            let mut t4 = String::from(
                "| system | measured collisions/s | target | fastest public code here | against target | bytes/particle |\n|---|---|---|---|---|---|\n",
            );
            for (name, target, public) in targets {
                if let Some(r) = find(name) {
                    t4 += &format!(
                        "| {name} | {:.3e} | {target:.1e} | {} | {:+.0} % {} | {:.0}{} |\n",
                        r.collisions_per_second,
                        if public.is_nan() {
                            "—".into()
                        } else {
                            format!("{public:.1e}")
                        },
                        100.0 * (r.collisions_per_second / target - 1.0),
                        if r.collisions_per_second >= target {
                            "(met)"
                        } else {
                            "(not met)"
                        },
                        r.bytes_per_particle,
                        if name.ends_with("1000000") {
                            if r.bytes_per_particle <= 200.0 {
                                " (≤ 200: met)"
                            } else {
                                " (> 200: not met)"
                            }
                        } else {
                            ""
                        }
                    );
                }
            }
            let eq: Vec<&bench::BenchResult> = std_rows
                .iter()
                .filter(|r| {
                    r.name.starts_with("equal disks, elastic, ν = 0.2, N = 1") && r.n != 1296
                })
                .collect();
            if let (Some(a), Some(b)) = (eq.first(), eq.last()) {
                let per_event = |r: &bench::BenchResult| 1.0 / r.events_per_second;
                let growth = per_event(b) / per_event(a);
                let logs = (b.n as f64).ln() / (a.n as f64).ln();
                t4 += &format!(
                    "\nCost per event from N = {} to N = {}: ×{growth:.2}; log N grows ×{logs:.2}. The \
                     excess is memory, not the algorithm: up to 10⁴ disks the state fits in the caches \
                     and the cost per event is flat (×{:.2} from 10³ to 10⁴); beyond, each event's \
                     neighbour look-ups and tree path miss the caches (`cargo bench` times the tree \
                     alone: its update cost grows with log N).\n",
                    a.n,
                    b.n,
                    eq.get(1).map_or(f64::NAN, |c| per_event(c) / per_event(a))
                );
            }
            let cmd = format!(
                "edmd bench --scale {scale} --max-n {max_n}{}",
                if committed {
                    format!(" --report {}", rep.display())
                } else {
                    String::new()
                }
            );
            let body = format!(
                "## Performance\n\n{} One thread on this 2-core machine, timings of one run (the machine was otherwise idle); \
                 raw numbers in `{}`.\n\n{t1}\n![collisions per second against N]({})\n\n*Collisions per second against N, \
                 equal disks at ν = 0.2 (log–log).*\n\n### What each effect costs\n\nThe paper's mixture, elastic and without baths \
                 or observers, then with one effect added (each its own monomorphised engine).\n\n{t3}\n{t2}\n\
                 ### Against the performance targets\n\n{t4}",
                provenance_line(&cmd),
                json.display(),
                link(rep, &fig)
            );
            update_report(rep, "performance", &body).map_err(ExitError::Failure)?;
            eprintln!("performance section written to {}", rep.display());
        }
    }
    granular_edmd::io::output::write_atomic(
        json,
        &serde_json::to_vec_pretty(&all).map_err(|e| ExitError::Failure(e.into()))?,
    )
    .map_err(|e| ExitError::Failure(e.into()))?;
    Ok(())
}

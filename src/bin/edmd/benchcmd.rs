//! `edmd bench`: events per second of a scene or of the standard systems, and the effect table.

use super::*;

fn rates(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn print_bench(rows: &[granular_edmd::studies::bench::BenchResult]) -> String {
    let mut t = String::from(
        "| system | N | collisions per CPU second | every round (CPU) | collisions per wall second | events per CPU second | events per collision | cell crossings | line crossings | stale | bytes/particle |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let c = r.collisions.max(1) as f64;
        t += &format!(
            "| {} | {} | {:.3e} | {} | {:.3e} | {:.3e} | {:.2} | {:.2} | {:.3} | {:.3} | {:.0} |\n",
            r.name,
            r.n,
            r.collisions_per_cpu_second,
            rates(&r.rounds_cpu),
            r.collisions_per_second,
            r.events_per_cpu_second,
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
    spheres: bool,
    scale: f64,
    rounds: usize,
    grid: Option<&str>,
    json: &Path,
    rep: &Path,
    committed: bool,
) -> Result<(), ExitError> {
    use granular_edmd::core::mixgrid::GridChoice;
    if spheres && scene.is_some() {
        return Err(ExitError::Usage(
            "--spheres times the standard systems of spheres, not a scene: give one or the other"
                .into(),
        ));
    }
    let grid = match grid {
        None => None,
        Some("auto") => Some(GridChoice::Auto),
        Some("one") => Some(GridChoice::One),
        Some("two") => Some(GridChoice::Two),
        Some(g) => {
            return Err(ExitError::Usage(format!(
                "--grid must be auto, one or two, got {g:?}"
            )));
        }
    };
    if grid.is_some() && scene.is_none() {
        return Err(ExitError::Usage(
            "--grid needs a scene (the standard systems choose their own cells)".into(),
        ));
    }
    use granular_edmd::studies::bench;
    if let Some(dir) = json.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", dir.display())))?;
    }
    if rounds == 0 {
        return Err(ExitError::Usage("--rounds must be at least 1".into()));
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
        if let Some(g) = grid {
            s.grid = g;
        }
        if let Some(n) = n {
            if s.species.len() != 1 || n == 0 {
                return Err(ExitError::Usage(
                    "--n needs a scene with one species and N ≥ 1".into(),
                ));
            }
            // The same packing fraction: sides scaled by (N'/N)^(1/d).
            let ratio = n as f64 / s.n() as f64;
            let scale_l = if s.dimension == 3 {
                ratio.cbrt()
            } else {
                ratio.sqrt()
            };
            s.species[0].count = n;
            s.box_l = [s.box_l[0] * scale_l, s.box_l[1] * scale_l];
            s.box_y = s.box_y.map(|y| y * scale_l);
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
            "{}: N = {}, {} collisions in {:.2} s ({:.2} CPU s): {:.3e} collisions per CPU second, {:.3e} collisions/s, {:.3e} events/s (collisions {}, cell crossings {}, line crossings {}, stale {}), {:.0} bytes per particle, {} (warm-up included in the timing)",
            m.scene,
            m.n,
            m.collisions,
            m.wall_seconds,
            m.cpu_seconds,
            m.collisions_per_cpu_second,
            m.collisions_per_second,
            m.events_per_second,
            m.event_counts.collisions,
            m.event_counts.cell_crossings,
            m.event_counts.line_crossings,
            m.event_counts.stale,
            m.bytes_per_particle,
            match m.coarse_cells {
                None => format!(
                    "one grid of {} cells",
                    m.cells
                        .iter()
                        .map(|c| c.to_string())
                        .collect::<Vec<_>>()
                        .join("×")
                ),
                Some(c) => format!(
                    "two levels: {}×{} coarse cells, {}×{} fine ones for radii up to {}",
                    c.cells[0], c.cells[1], m.cells[0], m.cells[1], c.split_radius
                ),
            }
        );
        all["scene"] = serde_json::to_value(m).map_err(|e| ExitError::Failure(e.into()))?;
    } else if spheres {
        if committed {
            return Err(ExitError::Usage(
                "--spheres times only the spheres and cannot update the report's performance section; drop --report".into(),
            ));
        }
        let rows = bench::spheres(scale, max_n, rounds);
        print!("{}", print_bench(&rows));
        all["standard"] = serde_json::to_value(&rows).map_err(|e| ExitError::Failure(e.into()))?;
    } else {
        let std_rows = bench::standard(scale, max_n, rounds);
        let t1 = print_bench(&std_rows);
        let eff = bench::effects(scale, rounds);
        let t2 = print_bench(&eff);
        all["standard"] =
            serde_json::to_value(&std_rows).map_err(|e| ExitError::Failure(e.into()))?;
        all["effects"] = serde_json::to_value(&eff).map_err(|e| ExitError::Failure(e.into()))?;
        {
            let fig = json.with_file_name("scaling.svg");
            granular_edmd::plots::scaling_plot(&std_rows, &fig)
                .map_err(|e| ExitError::Failure(anyhow::anyhow!("plot: {e}")))?;
            let bare = eff[0].collisions_per_cpu_second;
            let mut t3 = format!(
                "| effect added to the bare scene | collisions per CPU second (median of {rounds}) | every round | cost against bare |\n|---|---|---|---|\n",
            );
            for r in &eff {
                t3 += &format!(
                    "| {} | {:.3e} | {} | {:+.1} % |\n",
                    r.name,
                    r.collisions_per_cpu_second,
                    rates(&r.rounds_cpu),
                    100.0 * (bare / r.collisions_per_cpu_second - 1.0)
                );
            }
            let spread = bench::round_spread(&eff).max(bench::round_spread(&std_rows));
            t3 += &format!(
                "\nTiming noise: the rounds of one configuration differ by up to {:.1} % in CPU rate; a cost \
                 smaller than that is not resolved. An effect the scene does not name is not in its \
                 compiled engine at all, so it costs nothing by construction: the bare row *is* the \
                 specialised build. The last row is the counterfactual general build, with every effect \
                 compiled in and switched off at run time (a match per collision and per one-particle \
                 hook).\n",
                100.0 * spread
            );
            // The performance targets (per CPU second) and the growth of the cost per event.
            let find = |name: &str| std_rows.iter().find(|r| r.name == name);
            let targets = [
                ("paper mixture, elastic, no baths", 1.8e6),
                (bench::FIG2_ROW, 1.7e6),
                ("equal disks, elastic, ν = 0.2, N = 1296", 1.8e6),
                ("equal disks, elastic, ν = 0.2, N = 100000", 9e5),
                ("equal disks, elastic, ν = 0.2, N = 1000000", 6e5),
            ];
            let mut t4 = String::from(
                "| system | collisions per CPU second | target | against target | bytes/particle |\n|---|---|---|---|---|\n",
            );
            let met = |ok: bool| if ok { "(met)" } else { "(not met)" };
            for (name, target) in targets {
                if let Some(r) = find(name) {
                    let x = r.collisions_per_cpu_second;
                    t4 += &format!(
                        "| {name} | {x:.3e} | {target:.1e} | {:+.0} % {} | {:.0}{} |\n",
                        100.0 * (x / target - 1.0),
                        met(x >= target),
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
                let per_event = |r: &bench::BenchResult| 1.0 / r.events_per_cpu_second;
                let growth = per_event(b) / per_event(a);
                let logs = (b.n as f64).ln() / (a.n as f64).ln();
                t4 += &format!(
                    "\nCPU cost per event from N = {} to N = {}: ×{growth:.2} (target ≤ ×2: {}); log N grows \
                     ×{logs:.2}. Up to 10⁴ disks the state fits in the caches and the cost per event is \
                     nearly flat (×{:.2} from 10³ to 10⁴); beyond, each event's neighbour look-ups and \
                     tree path miss the caches.\n",
                    a.n,
                    b.n,
                    if growth <= 2.0 { "met" } else { "not met" },
                    eq.get(1).map_or(f64::NAN, |c| per_event(c) / per_event(a))
                );
            }
            let cmd = format!(
                "edmd bench --scale {scale} --max-n {max_n} --rounds {rounds}{}",
                if committed {
                    format!(" --report {}", rep.display())
                } else {
                    String::new()
                }
            );
            // How far the wall-clock rates are from the CPU rates: the share of the timed
            // part the process was not running (descheduled by the host or the kernel).
            let off = std_rows
                .iter()
                .chain(&eff)
                .map(|r| (r.collisions_per_cpu_second / r.collisions_per_second - 1.0).abs())
                .fold(0.0, f64::max);
            let body = format!(
                "## Performance\n\n{} One thread on this 2-core machine. Every system is timed in {rounds} interleaved \
                 rounds (each system once per round) and the median round by collisions per CPU second is shown \
                 with every round's rate. In this run the wall-clock rates are within {:.1} % of the CPU rates \
                 (the process was hardly ever descheduled); the spread between rounds, up to {:.1} %, is the \
                 speed of the core itself, which varies with what the rest of the host does to the shared \
                 caches and memory, and which CPU time does not remove. Raw numbers, wall-clock rates \
                 included, in `{}`.\n\n{t1}\n![collisions per CPU second against N]({})\n\n*Collisions per CPU second against N, \
                 equal disks at ν = 0.2 (log–log).*\n\n### What each effect costs\n\nThe paper's mixture, elastic and without baths \
                 or observers, then with one effect added (each its own monomorphised engine).\n\n{t3}\n{t2}\n\
                 ### Against the performance targets\n\n{t4}",
                provenance_line(&cmd),
                100.0 * off,
                100.0 * spread,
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

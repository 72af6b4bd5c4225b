//! `edmd validate`: the statistical validation suite and its report section.

use super::*;

pub(crate) fn cmd_validate(
    quick: bool,
    only: &[String],
    out: &Path,
    report: &Path,
    committed: bool,
    jobs: usize,
) -> Result<(), ExitError> {
    use granular_edmd::studies::validate::{GROUPS, Raw, Size, run_group, table};
    for g in only {
        if !GROUPS.contains(&g.as_str()) {
            return Err(ExitError::Usage(format!(
                "--only: no check group {g:?}; the groups are {}",
                GROUPS.join(", ")
            )));
        }
    }
    if !only.is_empty() && committed {
        return Err(ExitError::Usage(
            "--only with --report: the report's validation section holds every group; \
             run the groups you want without --report"
                .into(),
        ));
    }
    std::fs::create_dir_all(out)
        .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", out.display())))?;
    let size = if quick { Size::quick() } else { Size::full() };
    let start = std::time::Instant::now();
    let cmd = format!(
        "edmd validate{}{}{}{}",
        if quick { " --quick" } else { "" },
        if only.is_empty() {
            String::new()
        } else {
            format!(" --only {}", only.join(","))
        },
        if committed { " --report" } else { "" },
        if jobs > 1 {
            format!(" --jobs {jobs}")
        } else {
            String::new()
        }
    );
    let cmd = cmd.as_str();
    let groups: Vec<&str> = GROUPS
        .into_iter()
        .filter(|g| only.is_empty() || only.iter().any(|o| o == g))
        .collect();
    // Each group's results are written as soon as the group ends (a full run takes hours:
    // an interrupted one keeps the groups it finished), with a line on stderr. Groups run
    // `jobs` at a time, each with its own raw data, merged in the order of GROUPS.
    let done = parallel(&groups, jobs, |_, &g| -> Result<_, ExitError> {
        let t = std::time::Instant::now();
        let mut raw = Raw::default();
        let cs = run_group(g, size, &mut raw).expect("a known group");
        let secs = t.elapsed().as_secs_f64();
        let v = serde_json::json!({
            "command": cmd, "version": granular_edmd::run::VERSION,
            "commit": granular_edmd::run::COMMIT, "checks": &cs,
        });
        granular_edmd::io::output::write_atomic(
            &out.join(format!("{g}.json")),
            &serde_json::to_vec_pretty(&v).map_err(|e| ExitError::Failure(e.into()))?,
        )
        .map_err(|e| ExitError::Failure(e.into()))?;
        eprintln!(
            "{g}: {} of {} checks pass ({secs:.0} s); {}",
            cs.iter().filter(|c| c.pass).count(),
            cs.len(),
            out.join(format!("{g}.json")).display()
        );
        Ok((cs, raw, format!("{g} {secs:.0} s")))
    });
    let mut raw = Raw::default();
    let mut checks = vec![];
    let mut times = vec![];
    for d in done {
        let (cs, r, time) = d?;
        checks.extend(cs);
        raw.merge(r);
        times.push(time);
    }
    let secs = start.elapsed().as_secs_f64();
    granular_edmd::io::output::write_atomic(
        &out.join("raw.json"),
        &serde_json::to_vec(&raw).map_err(|e| ExitError::Failure(e.into()))?,
    )
    .map_err(|e| ExitError::Failure(e.into()))?;
    // The figures need every group's raw data.
    let plots = if only.is_empty() {
        granular_edmd::plots::validation_plots(&raw, out)
            .map_err(|e| ExitError::Failure(anyhow::anyhow!("plots: {e}")))?
    } else {
        vec![]
    };
    let passed = checks.iter().filter(|c| c.pass).count();
    let mut body = format!(
        "## Validation\n\n{}\n{} of {} checks pass ({:.0} s of runs: {}). Tolerance: |measured − theory| ≤ √((4.5·SE)² + δ_th²), \
         δ_th the theory's stated accuracy (PHYSICS.md §5.1); false-alarm rate 7e-6 per statistical check. \
         Raw numbers: `{}/*.json`.\n\n",
        provenance_line(cmd),
        passed,
        checks.len(),
        secs,
        if jobs > 1 {
            format!(
                "{jobs} groups at a time; each group's own time: {}",
                times.join(", ")
            )
        } else {
            times.join(", ")
        },
        out.display()
    );
    body += &table(&checks);
    let failed: Vec<_> = checks.iter().filter(|c| !c.pass).collect();
    if !failed.is_empty() {
        body += "\n### Failing checks and what we found\n\n";
        for c in failed {
            body += &format!(
                "- **{}**: measured {:.6} ± {:.2e}, theory {:.6} (z = {:.1}). {}\n",
                c.name,
                c.measured,
                c.se,
                c.theory,
                c.z,
                if c.diagnosis.is_empty() {
                    "Not yet explained: treat as a bug until shown otherwise."
                } else {
                    &c.diagnosis
                }
            );
        }
    }
    body += "\n";
    body += granular_edmd::studies::validate::COOLING_ESTIMATOR_NOTE;
    body += "\n";
    body += granular_edmd::studies::validate::TRANSIENTS_NOTE;
    body += "\n";
    body += granular_edmd::studies::validate::ROUGH_DESIGN_NOTE;
    for (file, caption) in plots {
        body += &format!(
            "\n![{caption}]({})\n\n*{caption}*\n",
            link(report, &out.join(&file))
        );
    }
    update_report(report, "validation", &body).map_err(ExitError::Failure)?;
    println!(
        "{passed} of {} checks pass; report section written to {}",
        checks.len(),
        report.display()
    );
    for c in checks.iter().filter(|c| !c.pass) {
        println!(
            "FAILED: {} — measured {} ± {}, theory {} (tolerance {})",
            c.name, c.measured, c.se, c.theory, c.tolerance
        );
    }
    if passed < checks.len() {
        return Err(ExitError::Failure(anyhow::anyhow!(
            "{} checks failed",
            checks.len() - passed
        )));
    }
    Ok(())
}

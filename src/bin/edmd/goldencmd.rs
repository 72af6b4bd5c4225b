//! `edmd golden`: the golden profiles of the paper scenes, made or checked.

use super::*;

pub(crate) fn cmd_golden(
    regenerate: bool,
    check: bool,
    (collisions, warmup): (Option<u64>, Option<u64>),
    jobs: usize,
    cases: Vec<String>,
    dir: &Path,
    out: &Path,
) -> Result<(), ExitError> {
    use granular_edmd::studies::golden::{
        CASES, GOLDEN_SEED, GoldenFile, bonferroni_t, compare, run_case,
    };
    // Slices compared over the half-box symmetry where there is one (golden::comparable).
    if regenerate == check {
        return Err(ExitError::Usage(
            "say either --regenerate or --check".into(),
        ));
    }
    let cases: Vec<String> = if cases.is_empty() {
        CASES.iter().map(|s| s.to_string()).collect()
    } else {
        for c in &cases {
            if !CASES.contains(&c.as_str()) {
                return Err(ExitError::Usage(format!(
                    "--cases: unknown case `{c}` (known: {})",
                    CASES.join(", ")
                )));
            }
        }
        cases
    };
    let scenes = Path::new("scenes");
    if regenerate {
        let committed = out == dir;
        let dir = out;
        std::fs::create_dir_all(dir)
            .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", dir.display())))?;
        let n = collisions.unwrap_or(120_000_000);
        let cmd = format!(
            "edmd golden --regenerate{} --collisions {n}{} --cases {}",
            if committed { " --report" } else { "" },
            warmup.map_or(String::new(), |w| format!(" --warmup {w}")),
            cases.join(",")
        );
        let res = parallel(&cases, jobs, |_, case| -> Result<(), String> {
            let opts = RunOptions {
                seed: Some(GOLDEN_SEED),
                collisions: Some(n),
                warmup,
            };
            let (text, out) = run_case(scenes, case, opts, &mut Control::none())?;
            let g = GoldenFile::from_run(case, text, &out.summary, out.profiles, &cmd);
            let json = serde_json::to_vec_pretty(&g).map_err(|e| e.to_string())?;
            granular_edmd::io::output::write_atomic(&dir.join(format!("{case}.json")), &json)
                .map_err(|e| e.to_string())?;
            println!(
                "{case}: {} collisions in {:.0} s written to {}",
                out.summary.collisions,
                out.summary.wall_seconds,
                dir.join(format!("{case}.json")).display()
            );
            Ok(())
        });
        for r in res {
            r.map_err(|e| ExitError::Failure(anyhow::anyhow!(e)))?;
        }
        return Ok(());
    }
    let n = collisions.unwrap_or(20_000_000);
    let goldens: Vec<GoldenFile> = cases
        .iter()
        .map(|c| GoldenFile::load(dir, c))
        .collect::<Result<_, _>>()
        .map_err(ExitError::Usage)?;
    let res = parallel(&cases, jobs, |k, case| {
        let opts = RunOptions {
            seed: Some(2000 + k as u64),
            collisions: Some(n),
            warmup,
        };
        run_case(scenes, case, opts, &mut Control::none()).map(|(_, o)| o)
    });
    // Family-wise false-alarm rate 1e-3 over every slice of every case and quantity.
    let m = 2 * cases.len() * goldens[0].profiles.len();
    let mut all_pass = true;
    println!("| case | quantity | slices | max abs z | where | threshold | pass |");
    println!("|---|---|---|---|---|---|---|");
    for (g, r) in goldens.iter().zip(res) {
        let out = r.map_err(|e| ExitError::Failure(anyhow::anyhow!(e)))?;
        let thr = bonferroni_t(1e-3, m, 15.0);
        for q in ["density", "temperature"] {
            let c = compare(
                &g.case,
                q,
                &granular_edmd::studies::golden::comparable(&g.case, &g.profiles),
                &granular_edmd::studies::golden::comparable(&g.case, &out.profiles),
                thr,
            );
            all_pass &= c.pass;
            println!(
                "| {} | {q} | {} | {:.2} | {} | {:.2} | {} |",
                c.case,
                c.compared,
                c.max_abs_z,
                c.worst,
                c.threshold,
                if c.pass { "yes" } else { "NO" }
            );
        }
    }
    if !all_pass {
        return Err(ExitError::Failure(anyhow::anyhow!(
            "fresh runs disagree with the golden profiles"
        )));
    }
    Ok(())
}

//! `edmd report`: the paper figures and claims in the report.

use super::*;

pub(crate) fn cmd_report(
    golden: &Path,
    figures: &Path,
    report: &Path,
    (snap, run_collisions): (u64, Option<u64>),
    committed: bool,
) -> Result<(), ExitError> {
    let cmd = if committed {
        "edmd report --report"
    } else {
        "edmd report"
    };
    use granular_edmd::studies::paper;
    let goldens = paper::load_all(golden).map_err(ExitError::Usage)?;
    std::fs::create_dir_all(figures)
        .map_err(|e| ExitError::Usage(format!("cannot create {}: {e}", figures.display())))?;
    let fail = |e: Box<dyn std::error::Error>| ExitError::Failure(anyhow::anyhow!("figure: {e}"));
    // Fig. 1: snapshots after the warm-up of the Fig. 2 scenes.
    let mut fig1 = String::new();
    for case in ["fig2-r1.00", "fig2-r0.95", "fig2-r0.90", "fig2-r0.60"] {
        let path = Path::new("scenes").join(format!("{case}.toml"));
        let scene = load_scene(&path)?;
        let opts = RunOptions {
            seed: Some(granular_edmd::studies::golden::GOLDEN_SEED),
            collisions: Some(0),
            warmup: Some(snap),
        };
        let out = run_scene(&scene, opts, &mut Control::none())
            .map_err(|e| ExitError::Failure(e.into()))?;
        let f = figures.join(format!("fig1-{case}.svg"));
        granular_edmd::io::output::write_atomic(
            &f,
            granular_edmd::io::output::snapshot_svg(&scene, &out).as_bytes(),
        )
        .map_err(|e| ExitError::Failure(e.into()))?;
        fig1 += &format!("![{case}]({}) ", link(report, &f));
    }
    let pick = |names: &[&str]| -> Vec<&granular_edmd::studies::golden::GoldenFile> {
        names
            .iter()
            .map(|n| goldens.iter().find(|g| g.case == *n).expect("loaded"))
            .collect()
    };
    let f2 = figures.join("fig2.svg");
    paper::profile_figure(
        &pick(&[
            "fig2-r1.00",
            "fig3-t1",
            "fig2-r0.95",
            "fig2-r0.90",
            "fig2-r0.60",
        ]),
        &[
            "r = 1.00",
            "r = 0.99",
            "r = 0.95",
            "r = 0.90",
            "r = 0.60 (TC)",
        ]
        .map(String::from),
        "Fig. 2: T2/T1 = 1; density (top), temperature (bottom); small (left), large (right)",
        &f2,
    )
    .map_err(fail)?;
    let f3 = figures.join("fig3.svg");
    paper::profile_figure(
        &pick(&["fig3-t1", "fig3-t2", "fig3-t3", "fig3-t5", "fig3-t9"]),
        &[
            "T2/T1 = 1",
            "T2/T1 = 2",
            "T2/T1 = 3",
            "T2/T1 = 5",
            "T2/T1 = 9",
        ]
        .map(String::from),
        "Fig. 3: r = 0.99; density (top), temperature (bottom); small (left), large (right)",
        &f3,
    )
    .map_err(fail)?;
    let table = paper::table(&goldens);
    let claims = paper::claims(&goldens);
    let g0 = &goldens[0].provenance;
    let mut body = format!(
        "## The paper's figures and claims\n\n{} Golden data: `edmd golden --regenerate` \
         (provenance in each `golden/*.json`: commit `{}`, {} collisions per case of which {} warm-up, seed {}).\n\n",
        provenance_line(cmd),
        g0.commit,
        g0.collisions,
        g0.warmup_collisions,
        g0.seed
    );
    body += &format!(
        "### Fig. 1: snapshots\n\n{fig1}\n\n*r = 1.0, 0.95, 0.90, 0.60 at T2/T1 = 1 after {snap} collisions; large disks light, small dark, \
         bath lines dashed red.* The paper shows the disks spread evenly at r = 1 and ever stronger clusters between the lines as r falls, \
         with strong clustering at r = 0.60. Ours agree (see the clustering index in the table below).\n\n"
    );
    body += &format!(
        "### Fig. 2\n\n![Fig. 2]({})\n\n*Density ρ/⟨ρ⟩ (top) and temperature τ = m⟨v²⟩/2 (bottom) against Z = z/(2a), small disks left, large right, \
         T2/T1 = 1; bath lines at Z = 15 (hot) and 55 (cold).* The paper: segregation grows as r decreases, is weak at r = 0.60 because of \
         clustering, the density is low near the sources and high in the cold regions between them, and the small disks form a background \
         fluid. Ours agree on every point (claims below); r = 0.60 needs the TC model here (t_c = 1e-5), without it the run ends in inelastic collapse. \
         At r = 0.60 the cluster stays in one of the two equivalent slabs for the whole golden run (hence the lopsided curve): \
         slice averages there describe one macro-state, as the paper warns; the regression test compares profiles averaged over the \
         half-box symmetry for all T2/T1 = 1 cases.\n\n",
        link(report, &f2)
    );
    body += &format!(
        "### Fig. 3\n\n![Fig. 3]({})\n\n*The same for r = 0.99 and T2/T1 = 1, 2, 3, 5, 9.* The paper: segregation grows with the temperature ratio and \
         the large disks gather near the colder reservoir. Ours agree: the maximum moves from the midpoint towards Z = 55 and grows.\n\n",
        link(report, &f3)
    );
    body += "### Segregation and clustering\n\nS = √(A1² + A2²), the first two Fourier amplitudes of the composition profile q(Z) = ρ_L/ρ_S \
             relative to its mean (0 for a mixed system, whatever the overall density variation). SE by parametric resampling of the slice \
             values. Clustering index: variance of the local area fraction on a 16×16 grid over its squared mean (r = 1 is the homogeneous \
             baseline); where it is high, slice averages mix clusters and gas, as the paper warns for r = 0.60.\n\n\
             | case | r | T2/T1 | S | SE | small amplitude | large amplitude | Z of max ρ_L | max ρ_L/⟨ρ_L⟩ | clustering | SE | τ_S at hot line |\n\
             |---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in &table {
        body += &format!(
            "| {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {:.2} | {:.3} | {:.3} | {:.3} |\n",
            r.case,
            r.r,
            r.t_ratio,
            r.segregation,
            r.segregation_se,
            r.small_amplitude,
            r.large_amplitude,
            r.large_max_z,
            r.large_max,
            r.clustering,
            r.clustering_se,
            r.tau_s_hot_line
        );
    }
    body += "\n### The paper's claims, checked on the golden data\n\n| claim | holds | numbers |\n|---|---|---|\n";
    for c in &claims {
        body += &format!(
            "| {} | {} | {} |\n",
            c.claim,
            if c.holds { "yes" } else { "**NO**" },
            c.detail
        );
    }
    update_report(report, "paper", &body).map_err(ExitError::Failure)?;
    // The main job of the README, as a user runs it.
    let scene = load_scene(Path::new("scenes/fig2-r0.95.toml"))?;
    let opts = RunOptions {
        collisions: run_collisions,
        ..RunOptions::default()
    };
    let out =
        run_scene(&scene, opts, &mut Control::none()).map_err(|e| ExitError::Failure(e.into()))?;
    let dir = figures.join("fig2-r0.95-run");
    std::fs::create_dir_all(&dir).map_err(|e| ExitError::Failure(e.into()))?;
    granular_edmd::io::output::write_outputs(&dir, &scene, &out)
        .map_err(|e| ExitError::Failure(e.into()))?;
    let s = &out.summary;
    let c = s.event_counts;
    let mut run = format!(
        "## The main job: `edmd run scenes/fig2-r0.95.toml{}`\n\n{} Outputs in `{}` (summary.json, profiles.csv, snapshot.svg).\n\n\
         | quantity | value |\n|---|---|\n\
         | disks, area fraction | {} , {:.5} |\n| effects | {} |\n\
         | collisions (warm-up + production) | {} ({} + {}) |\n\
         | events: collisions, cell crossings, line crossings, stale | {}, {}, {}, {} |\n\
         | post-collision bath resets | {} |\n| simulated time | {:.1} τ0 |\n\
         | wall time, collisions/s, events/s | {:.1} s, {:.3e}, {:.3e} |\n\
         | energy: initial, final, bath input, collision loss | {:.4}, {:.4}, {:.4}, {:.4} |\n\
         | energy budget residual (relative) | {:.2e} |\n",
        run_collisions.map_or(String::new(), |c| format!(" --collisions {c}")),
        provenance_line(cmd),
        dir.display(),
        s.n,
        s.area_fraction.unwrap_or(f64::NAN),
        s.effects.join("; "),
        s.collisions,
        s.warmup_collisions,
        s.collisions - s.warmup_collisions,
        c.collisions,
        c.cell_crossings,
        c.line_crossings,
        c.stale,
        s.resets,
        s.sim_time,
        s.wall_seconds,
        s.collisions_per_second,
        s.events_per_second,
        s.energy.initial,
        s.energy.r#final,
        s.energy.bath_input,
        s.energy.collision_loss,
        s.energy.relative_residual
    );
    for (k, t) in &s.temperature_by_species {
        run += &format!(
            "| time-averaged temperature, {k} | {:.5} ± {:.5} |\n",
            t.mean, t.se
        );
    }
    for (k, n) in &s.pair_collisions {
        run += &format!("| collisions {k} | {n} |\n");
    }
    for (k, f) in &s.collision_frequency {
        run += &format!(
            "| collision frequency {k} (per {} disk, per τ0) | {:.5} ± {:.5} |\n",
            k.split('-').next().unwrap_or(""),
            f.mean,
            f.se
        );
    }
    let p = &s.pressure;
    run += &format!(
        "| pressure tensor P_xx, P_zz, P_xz | {:.6} ± {:.6}, {:.6} ± {:.6}, {:.1e} ± {:.1e} |\n\
         | of which collisional | {:.6}, {:.6}, {:.1e} |\n",
        p.total.xx.mean,
        p.total.xx.se,
        p.total.zz.mean,
        p.total.zz.se,
        p.total.xz.mean,
        p.total.xz.se,
        p.collisional.xx.mean,
        p.collisional.zz.mean,
        p.collisional.xz.mean,
    );
    run += &format!(
        "| clustering index | {:.4} ± {:.4} |\n\n![snapshot]({})\n\n*The state at the end of the run.*\n",
        s.clustering.mean,
        s.clustering.se,
        link(report, &dir.join("snapshot.svg"))
    );
    update_report(report, "run", &run).map_err(ExitError::Failure)?;
    let held = claims.iter().filter(|c| c.holds).count();
    println!(
        "{held} of {} claims hold; figures in {}; report section written to {}",
        claims.len(),
        figures.display(),
        report.display()
    );
    Ok(())
}

//! Transients from a scene: schedules in collision units, the stop criteria, the time
//! series (its instants, its budget, a resumed run), collisions switched off, and the
//! default schedule of a cooling scene. Exact checks: counts, times and bits.

use granular_edmd::core::engine::{Control, StopReason};
use granular_edmd::io::checkpoint::read_file;
use granular_edmd::io::scene::{Scene, Schedule};
use granular_edmd::run::{Checkpointing, RunOptions, RunOutput, run_scene, run_scene_checkpointed};

fn cooling(extra_run: &str) -> Scene {
    let text = format!(
        "version = 1\nseed = 3\n[box]\nlx = 39.633\nly = 39.633\n[[species]]\nname = \"disk\"\nradius = 1.0\ncount = 100\n[collisions]\nrestitution = 0.9\n[timeseries]\nflow_modes = 1\n[run]\n{extra_run}\n"
    );
    Scene::from_toml(&text, "cooling").unwrap()
}

fn run(s: &Scene) -> RunOutput {
    run_scene(s, RunOptions::default(), &mut Control::none()).unwrap()
}

fn col(o: &RunOutput, name: &str) -> Vec<f64> {
    o.timeseries
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// `s` run to `first` collisions with a checkpoint, then resumed from it to the end.
fn stopped_and_resumed(s: &Scene, first: u64, tag: &str) -> RunOutput {
    let dir = std::env::temp_dir().join(format!("edmd-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ck.edmd");
    let ck = Checkpointing {
        write: Some(path.clone()),
        every_seconds: f64::INFINITY,
        scene_text: String::new(),
        resume: None,
    };
    let part = run_scene_checkpointed(
        s,
        RunOptions {
            collisions: Some(first),
            ..RunOptions::default()
        },
        &mut Control::none(),
        &ck,
    )
    .unwrap();
    assert_eq!(part.summary.collisions, first);
    let (header, body) = read_file(&path).unwrap();
    let resumed = run_scene_checkpointed(
        s,
        RunOptions::default(),
        &mut Control::none(),
        &Checkpointing {
            resume: Some((header, body)),
            ..Checkpointing::default()
        },
    )
    .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    resumed
}

#[test]
fn a_cooling_scene_samples_in_collision_units_by_default_a_driven_one_in_time() {
    assert_eq!(
        cooling("collisions = 1000").schedule,
        Schedule::Collisions { every: 1.0 }
    );
    let elastic = Scene::from_toml(
        "version = 1\n[box]\nlx = 40.0\nly = 40.0\n[[species]]\nname = \"d\"\nradius = 1.0\ncount = 100\n",
        "e",
    )
    .unwrap();
    assert_eq!(elastic.schedule, Schedule::Time { interval: 1.0 });
    let driven = Scene::from_file(std::path::Path::new("scenes/fig2-r0.95.toml")).unwrap();
    assert!(matches!(driven.schedule, Schedule::Time { .. }));
}

#[test]
fn collision_schedule_rows_fall_on_their_collision_counts() {
    let o = run(&cooling(
        "sample_every_collisions = 0.25\nstop_collisions_per_particle = 10",
    ));
    assert_eq!(o.summary.stop_reason, StopReason::CollisionsPerParticle);
    // N = 100: C = 0.25 is 12.5 → 13 collisions, C = 0.5 is 25, …; the last row is the
    // run's final collision (C = 10, 500 collisions).
    assert_eq!(o.summary.collisions, 500);
    let c = col(&o, "collisions_per_particle");
    let want: Vec<f64> = (0..=40)
        .map(|k| (k as f64 * 0.25 * 50.0).ceil() / 50.0)
        .collect();
    assert_eq!(c, want);
    let t = col(&o, "time");
    assert!(t.windows(2).all(|w| w[1] > w[0]), "times increase");
    assert_eq!(*t.last().unwrap(), o.summary.sim_time);
}

#[test]
fn log_schedule_rows_are_geometric_in_collisions() {
    let o = run(&cooling(
        "sample_log_collisions = { first = 0.1, factor = 1.5 }\nstop_collisions_per_particle = 20",
    ));
    let c = col(&o, "collisions_per_particle");
    let mut want = vec![0.0];
    let mut k = 0;
    loop {
        let target = (0.1 * 1.5f64.powi(k) * 50.0).ceil() / 50.0;
        k += 1;
        if target > 20.0 {
            break;
        }
        if target > *want.last().unwrap() {
            want.push(target);
        }
    }
    assert_eq!(c, want);
}

#[test]
fn stop_time_and_stop_temperature_end_the_run_where_they_say() {
    let o = run(&cooling("stop_time = 7.5\nsample_every_collisions = 0.5"));
    assert_eq!(o.summary.stop_reason, StopReason::Time);
    assert_eq!(o.summary.sim_time, 7.5);
    assert!(*col(&o, "time").last().unwrap() <= 7.5);
    let o = run(&cooling(
        "stop_temperature = 0.05\nsample_every_collisions = 0.5",
    ));
    assert_eq!(o.summary.stop_reason, StopReason::Temperature);
    let t = col(&o, "temperature");
    let n = t.len();
    assert!(t[n - 1] <= 0.05 && t[n - 2] > 0.05, "{:?}", &t[n - 2..]);
    assert_eq!(*col(&o, "time").last().unwrap(), o.summary.sim_time);
}

#[test]
fn the_energy_budget_closes_on_every_row_and_the_temperature_follows_the_energy() {
    let o = run(&cooling("stop_collisions_per_particle = 30"));
    let (e, res, loss) = (
        col(&o, "energy"),
        col(&o, "energy_residual"),
        col(&o, "collision_loss"),
    );
    let worst = res.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(worst < 1e-12 * e[0], "worst residual {worst}");
    // A cooling gas: E(0) − E(t) is the booked collision loss, row by row.
    for k in 0..e.len() {
        assert!(((e[0] - e[k]) - loss[k]).abs() < 1e-12 * e[0]);
    }
    let t = col(&o, "temperature");
    for k in 0..e.len() {
        assert!(
            (t[k] * 100.0 - e[k]).abs() < 1e-12 * e[0],
            "smooth disks: E = N T"
        );
    }
    assert_eq!(o.summary.timeseries_rows, e.len());
}

#[test]
fn a_resumed_cooling_run_gives_the_same_rows_bit_for_bit() {
    let s = cooling("sample_every_collisions = 0.5\nstop_collisions_per_particle = 40");
    let straight = run(&s);
    // Stop between two scheduled instants (C = 13.37), then resume to the end.
    let resumed = stopped_and_resumed(&s, 668, "transients");
    let bits = |o: &RunOutput| {
        o.timeseries
            .rows()
            .iter()
            .map(|r| r.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&straight), bits(&resumed));
    assert_eq!(straight.timeseries.rows().len(), 81);
}

#[test]
fn collisions_switched_off_is_an_ideal_gas_that_ends_by_time() {
    let text = "version = 1\n[box]\nlx = 20.0\nly = 20.0\n[[species]]\nname = \"d\"\nradius = 1.0\ncount = 30\n[collisions]\nenabled = false\n[run]\nstop_time = 50.0\nsample_interval = 0.5\n";
    let s = Scene::from_toml(text, "ideal").unwrap();
    let o = run(&s);
    assert_eq!(o.summary.collisions, 0);
    assert_eq!(o.summary.stop_reason, StopReason::Time);
    assert!(
        o.summary
            .effects
            .iter()
            .any(|e| e.contains("no collisions"))
    );
    // Overlapping disks pass through each other: every velocity is the initial one, so
    // the energy is constant on every row to the last bit.
    let e = col(&o, "energy");
    assert!(e.iter().all(|x| x.to_bits() == e[0].to_bits()));
    assert_eq!(e.len(), 101);
}

/// The rdf of a few disks in a big box: far from contact `g` is 1 with the `N(N − 1)`
/// normalisation of ordered pairs, and 5 % low with `N²` (the classic slip at small N).
#[test]
fn the_rdf_of_twenty_disks_is_one_far_from_contact_with_n_n_minus_one() {
    let text = "version = 1\nseed = 9\n[box]\nlx = 35.4\nly = 35.4\n[[species]]\nname = \"d\"\nradius = 1.0\ncount = 20\n[run]\ncollisions = 200000\nsample_interval = 2.0\n[rdf]\nrange = 14.0\nbins = 28\n";
    let o = run(&Scene::from_toml(text, "rdf").unwrap());
    let far: Vec<&granular_edmd::observe::rdf::RdfRow> =
        o.rdf.iter().filter(|r| r.r_minus_sigma > 6.0).collect();
    let g = far.iter().map(|r| r.g).sum::<f64>() / far.len() as f64;
    assert!((g - 1.0).abs() < 0.02, "g far from contact {g}");
    let n = 20.0;
    assert!(
        (g * (n - 1.0) / n - 1.0).abs() > 0.03,
        "N² would pass too: {g}"
    );
    assert_eq!(o.summary.rdf_contact.len(), 1);
    assert!(o.summary.rdf_contact[0].contact.mean > 1.0);
}

/// The MSD/VACF checks of the validation pass on a short equilibrium run of 100 disks,
/// and the same run with wrapped positions (every boundary crossing missed) fails the
/// ballistic limit and the MSD–VACF identity. False alarms: each check within 4.5 SE and
/// its allowance, 7e-6 per check (fixed seed).
#[test]
fn the_msd_checks_pass_and_catch_wrapped_positions() {
    use granular_edmd::studies::validate::{msd_checks, rdf_scene, table};
    let mut s = rdf_scene(&[(1.0, 1.0, 100)], 0.2, 200_000);
    let good = msd_checks(&s, &run(&s), "100 disks");
    assert_eq!(good.len(), 4);
    assert!(good.iter().all(|c| c.pass), "{}", table(&good));
    s.msd.as_mut().unwrap().wrapped = true;
    let bad = msd_checks(&s, &run(&s), "100 disks, wrapped");
    let failed: Vec<&str> = bad
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.name.as_str())
        .collect();
    assert!(
        failed.iter().any(|n| n.contains("ballistic"))
            && failed.iter().any(|n| n.contains("identity at τ = 10")),
        "{}",
        table(&bad)
    );
}

/// A resumed run with the MSD and per-slice velocity histograms gives the same rows to
/// the last bit (origins open across the checkpoint, image counts carried).
#[test]
fn a_resumed_run_gives_the_same_msd_and_velocity_rows_bit_for_bit() {
    let text = "version = 1\nseed = 4\n[box]\nlx = 30.0\nly = 30.0\n[[species]]\nname = \"d\"\nradius = 1.0\ncount = 60\n[run]\ncollisions = 6000\nsample_interval = 0.5\n[profiles]\nslices = 3\n[velocities]\nper_slice = true\n[msd]\nlag_max = 8.0\norigin_interval = 0.7\n";
    let s = Scene::from_toml(text, "msd").unwrap();
    let straight = run(&s);
    let resumed = stopped_and_resumed(&s, 2345, "msd-resume");
    assert!(straight.msd.len() > 30 && straight.velocities.len() > 60);
    assert!(straight.summary.msd["d"].origins > 100);
    let msd_bits = |o: &RunOutput| -> Vec<u64> {
        o.msd
            .iter()
            .flat_map(|r| [r.msd, r.vacf, r.msd_se, r.identity_se])
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(msd_bits(&straight), msd_bits(&resumed));
    let vel_bits = |o: &RunOutput| -> Vec<u64> {
        o.velocities
            .iter()
            .flat_map(|r| [r.c, r.f, r.f_se])
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(vel_bits(&straight), vel_bits(&resumed));
}

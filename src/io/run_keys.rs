//! The scene keys of `[run]`: the schedule, the collision counts and the stop criteria
//! (a leaf of [`crate::io::scene`]).

use crate::core::engine::Checker;
use crate::core::mixgrid::GridChoice;
use crate::error::SceneError;
use crate::io::species::finite_positive;
use crate::observe::schedule::Schedule;
use serde::Deserialize;

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLog {
    pub(crate) first: f64,
    pub(crate) factor: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRun {
    pub(crate) warmup_collisions: Option<u64>,
    pub(crate) collisions: Option<u64>,
    pub(crate) sample_interval: Option<f64>,
    pub(crate) sample_every_collisions: Option<f64>,
    pub(crate) sample_log_collisions: Option<RawLog>,
    pub(crate) stop_time: Option<f64>,
    pub(crate) stop_collisions_per_particle: Option<f64>,
    pub(crate) stop_temperature: Option<f64>,
    pub(crate) checker: Option<Checker>,
    pub(crate) grid: Option<GridChoice>,
}

/// `[run]` validated: the raw table (counts and checker are read from it as given), the
/// time interval, the schedule and the stops.
pub(crate) struct RunKeys {
    pub(crate) run: RawRun,
    pub(crate) sample_interval: f64,
    pub(crate) schedule: Schedule,
    pub(crate) stop_time: Option<f64>,
    pub(crate) stop_collisions_per_particle: Option<f64>,
    pub(crate) stop_temperature: Option<f64>,
}

/// `[run]`: one schedule at most (a `cooling` scene defaults to one sample per collision
/// per particle, others to a time interval of 1), stops positive, and a scene without
/// collisions counting none.
pub(crate) fn run_keys(
    raw: Option<RawRun>,
    cooling: bool,
    collisions_enabled: bool,
) -> Result<RunKeys, SceneError> {
    let run = raw.unwrap_or(RawRun {
        warmup_collisions: None,
        collisions: None,
        sample_interval: None,
        sample_every_collisions: None,
        sample_log_collisions: None,
        stop_time: None,
        stop_collisions_per_particle: None,
        stop_temperature: None,
        checker: None,
        grid: None,
    });
    let given = [
        run.sample_interval.is_some(),
        run.sample_every_collisions.is_some(),
        run.sample_log_collisions.is_some(),
    ];
    if given.iter().filter(|&&g| g).count() > 1 {
        return Err(SceneError::field(
            "run",
            "give one schedule: run.sample_interval (time), run.sample_every_collisions or run.sample_log_collisions (collisions per particle)",
        ));
    }
    let sample_interval = match run.sample_interval {
        Some(s) => finite_positive("run.sample_interval", s)?,
        None => 1.0,
    };
    let schedule = if let Some(e) = run.sample_every_collisions {
        Schedule::Collisions {
            every: finite_positive("run.sample_every_collisions", e)?,
        }
    } else if let Some(l) = run.sample_log_collisions {
        let first = finite_positive("run.sample_log_collisions.first", l.first)?;
        if !l.factor.is_finite() || l.factor <= 1.0 {
            return Err(SceneError::field(
                "run.sample_log_collisions.factor",
                format!("must be a finite number > 1, got {}", l.factor),
            ));
        }
        Schedule::LogCollisions {
            first,
            factor: l.factor,
        }
    } else if run.sample_interval.is_none() && cooling {
        Schedule::Collisions { every: 1.0 }
    } else {
        Schedule::Time {
            interval: sample_interval,
        }
    };
    if !collisions_enabled {
        for (bad, key) in [
            (schedule.in_collisions(), schedule.key()),
            (run.collisions.is_some(), "run.collisions"),
            (
                run.warmup_collisions.is_some_and(|w| w > 0),
                "run.warmup_collisions",
            ),
            (
                run.stop_collisions_per_particle.is_some(),
                "run.stop_collisions_per_particle",
            ),
        ] {
            if bad {
                return Err(SceneError::field(
                    key,
                    "counts collisions, and collisions.enabled = false: use run.stop_time and run.sample_interval",
                ));
            }
        }
        if run.stop_time.is_none() {
            return Err(SceneError::field(
                "run.stop_time",
                "missing: a scene without collisions (collisions.enabled = false) ends at a simulated time",
            ));
        }
    }
    let stop_time = match run.stop_time {
        Some(t) => Some(finite_positive("run.stop_time", t)?),
        None => None,
    };
    let stop_collisions_per_particle = match run.stop_collisions_per_particle {
        Some(c) => Some(finite_positive("run.stop_collisions_per_particle", c)?),
        None => None,
    };
    let stop_temperature = match run.stop_temperature {
        Some(t) => Some(finite_positive("run.stop_temperature", t)?),
        None => None,
    };
    Ok(RunKeys {
        run,
        sample_interval,
        schedule,
        stop_time,
        stop_collisions_per_particle,
        stop_temperature,
    })
}

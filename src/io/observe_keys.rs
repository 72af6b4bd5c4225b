//! The scene keys of the optional observers: `[timeseries]`, `[rdf]`, `[velocities]`,
//! `[msd]` (a leaf of [`crate::io::scene`]).

use crate::effects::walls::WallPair;
use crate::error::SceneError;
use crate::io::species::finite_positive;
use crate::observe::schedule::Schedule;
use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVelocities {
    pub(crate) bins: Option<usize>,
    pub(crate) c_max: Option<f64>,
    pub(crate) per_slice: Option<bool>,
}

/// The velocity distributions a scene asks for (`[velocities]`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct VelocitySpec {
    /// Bins of the reduced speed.
    pub bins: usize,
    /// Upper end of the reduced speed `c = |v|/√(2T/m)`.
    pub c_max: f64,
    /// Also per profile slice, each in its own slice's temperature.
    pub per_slice: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMsd {
    pub(crate) lag_max: Option<f64>,
    pub(crate) lag_min: Option<f64>,
    pub(crate) per_decade: Option<u32>,
    pub(crate) origin_interval: Option<f64>,
}

/// The mean squared displacement and velocity autocorrelation a scene asks for
/// (`[msd]`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MsdSpec {
    /// Shortest nonzero lag.
    pub lag_min: f64,
    /// Longest lag.
    pub lag_max: f64,
    /// Lags per factor ten.
    pub per_decade: u32,
    /// Time between origins.
    pub origin_interval: f64,
    /// Deliberately broken estimator (wrapped positions), for the tests that show the
    /// checks catch it; never from a scene file.
    #[doc(hidden)]
    #[serde(skip)]
    pub wrapped: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRdf {
    pub(crate) range: Option<f64>,
    pub(crate) bins: Option<usize>,
}

/// The radial distribution function a scene asks for (`[rdf]`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RdfSpec {
    /// Separations up to this beyond contact.
    pub range: f64,
    /// Bins over the range.
    pub bins: usize,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTimeseries {
    pub(crate) flow_modes: Option<u32>,
}

/// `[timeseries] flow_modes`: periodic boxes only, 1 to 8.
pub(crate) fn flow_modes_key(
    raw: Option<RawTimeseries>,
    walls: &[Option<WallPair>; 2],
) -> Result<Option<u32>, SceneError> {
    Ok(match raw.and_then(|t| t.flow_modes) {
        None => None,
        Some(k) => {
            if walls.iter().any(Option::is_some) {
                return Err(SceneError::field(
                    "timeseries.flow_modes",
                    "the flow modes are the waves of a periodic box, and this scene has walls",
                ));
            }
            if !(1..=8).contains(&k) {
                return Err(SceneError::field(
                    "timeseries.flow_modes",
                    format!("must be 1 to 8 (waves |n| ≤ K per axis), got {k}"),
                ));
            }
            Some(k)
        }
    })
}

/// `[rdf]`: the range and bins, within half of each periodic side, and a time schedule.
pub(crate) fn rdf_key(
    raw: Option<RawRdf>,
    sigma_max: f64,
    [lx, ly]: [f64; 2],
    walls: &[Option<WallPair>; 2],
    schedule: Schedule,
) -> Result<Option<RdfSpec>, SceneError> {
    Ok(match raw {
        None => None,
        Some(r) => {
            let range = match r.range {
                Some(x) => finite_positive("rdf.range", x)?,
                None => 5.0 * sigma_max,
            };
            let bins = r.bins.unwrap_or(100);
            if !(1..=100_000).contains(&bins) {
                return Err(SceneError::field(
                    "rdf.bins",
                    format!("must be 1 to 100000, got {bins}"),
                ));
            }
            // The minimum image is unique only within half the box.
            for (axis, k, l) in [("x", 0, lx), ("z", 1, ly)] {
                if walls[k].is_none() && range + sigma_max >= l / 2.0 {
                    return Err(SceneError::field(
                        "rdf.range",
                        format!(
                            "{range} beyond contact reaches {}, not less than half the periodic box along {axis} ({})",
                            range + sigma_max,
                            l / 2.0
                        ),
                    ));
                }
            }
            if schedule.in_collisions() {
                return Err(SceneError::field(
                    "rdf",
                    format!(
                        "samples at collision instants ({}) hold the colliding pair at contact, a biased g(σ⁺): sample in time with run.sample_interval",
                        schedule.key()
                    ),
                ));
            }
            Some(RdfSpec { range, bins })
        }
    })
}

/// `[velocities]`: the bins and the largest reduced speed.
pub(crate) fn velocities_key(
    raw: Option<RawVelocities>,
) -> Result<Option<VelocitySpec>, SceneError> {
    Ok(match raw {
        None => None,
        Some(v) => {
            let bins = v.bins.unwrap_or(60);
            if !(1..=100_000).contains(&bins) {
                return Err(SceneError::field(
                    "velocities.bins",
                    format!("must be 1 to 100000, got {bins}"),
                ));
            }
            let c_max = match v.c_max {
                Some(c) => finite_positive("velocities.c_max", c)?,
                None => 4.0,
            };
            Some(VelocitySpec {
                bins,
                c_max,
                per_slice: v.per_slice.unwrap_or(false),
            })
        }
    })
}

/// `[msd]`: the lag grid and the origins, with the memory of the open origins bounded.
pub(crate) fn msd_key(raw: Option<RawMsd>, n: usize) -> Result<Option<MsdSpec>, SceneError> {
    let Some(m) = raw else {
        return Ok(None);
    };
    let lag_max = match m.lag_max {
        Some(x) => finite_positive("msd.lag_max", x)?,
        None => {
            return Err(SceneError::field(
                "msd.lag_max",
                "required: the longest lag, in time units (for example 20 mean free times)",
            ));
        }
    };
    let lag_min = match m.lag_min {
        Some(x) => finite_positive("msd.lag_min", x)?,
        None => lag_max / 1000.0,
    };
    if lag_min >= lag_max {
        return Err(SceneError::field(
            "msd.lag_min",
            format!("must be below msd.lag_max ({lag_max}), got {lag_min}"),
        ));
    }
    let per_decade = m.per_decade.unwrap_or(10);
    if !(1..=100).contains(&per_decade) {
        return Err(SceneError::field(
            "msd.per_decade",
            format!("must be 1 to 100, got {per_decade}"),
        ));
    }
    let lags = (lag_max / lag_min).log10() * f64::from(per_decade);
    if lags > 2000.0 {
        return Err(SceneError::field(
            "msd.lag_min",
            format!(
                "{lags:.0} lags from {lag_min} to {lag_max} at {per_decade} per decade: at most 2000"
            ),
        ));
    }
    let origin_interval = match m.origin_interval {
        Some(x) => finite_positive("msd.origin_interval", x)?,
        None => lag_max / 10.0,
    };
    // Each open origin keeps four numbers per disk.
    let open = (lag_max / origin_interval).ceil() + 1.0;
    let bytes = open * n as f64 * 32.0;
    if bytes > 2e9 {
        return Err(SceneError::field(
            "msd.origin_interval",
            format!(
                "{origin_interval} keeps {open:.0} origins open for lags up to {lag_max}, {:.1} GB for {n} disks: make it longer",
                bytes / 1e9
            ),
        ));
    }
    Ok(Some(MsdSpec {
        lag_min,
        lag_max,
        per_decade,
        origin_interval,
        wrapped: false,
    }))
}

//! The `[walls.x]` / `[walls.y]` (spheres) / `[walls.z]` tables of a scene: each wall's kind and its keys,
//! with field-named errors.

use crate::effects::walls::{Wall, WallPair};
use crate::error::SceneError;
use crate::io::species::finite_positive;
use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWalls {
    pub(crate) x: Option<RawWallPair>,
    pub(crate) y: Option<RawWallPair>,
    pub(crate) z: Option<RawWallPair>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWallPair {
    pub(crate) low: RawWall,
    pub(crate) high: RawWall,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWall {
    pub(crate) kind: String,
    pub(crate) restitution: Option<f64>,
    pub(crate) temperature: Option<f64>,
    pub(crate) amplitude: Option<f64>,
    pub(crate) frequency: Option<f64>,
    pub(crate) phase: Option<f64>,
}

impl RawWall {
    pub(crate) fn from_wall(w: &Wall) -> RawWall {
        let mut raw = RawWall {
            kind: String::new(),
            restitution: None,
            temperature: None,
            amplitude: None,
            frequency: None,
            phase: None,
        };
        match *w {
            Wall::Hard { restitution } => {
                raw.kind = "hard".into();
                raw.restitution = Some(restitution);
            }
            Wall::Thermal { temperature } => {
                raw.kind = "thermal".into();
                raw.temperature = Some(temperature);
            }
            Wall::Vibrating {
                amplitude,
                frequency,
                phase,
                restitution,
            } => {
                raw.kind = "vibrating".into();
                raw.amplitude = Some(amplitude);
                raw.frequency = Some(frequency);
                raw.phase = Some(phase);
                raw.restitution = Some(restitution);
            }
        }
        raw
    }

    /// Rejects a key the wall kind does not have.
    fn forbid(
        &self,
        field: &str,
        key: &str,
        value: Option<f64>,
        why: &str,
    ) -> Result<(), SceneError> {
        match value {
            Some(_) => Err(SceneError::field(format!("{field}.{key}"), why)),
            None => Ok(()),
        }
    }

    fn restitution(&self, field: &str) -> Result<f64, SceneError> {
        let r = self.restitution.unwrap_or(1.0);
        if !(0.0..=1.0).contains(&r) {
            return Err(SceneError::field(
                format!("{field}.restitution"),
                format!("must lie in [0, 1], got {r}"),
            ));
        }
        Ok(r)
    }

    pub(crate) fn validate(&self, field: &str) -> Result<Wall, SceneError> {
        let still = "only a vibrating wall moves (use kind = \"vibrating\")";
        match self.kind.as_str() {
            "hard" => {
                self.forbid(
                    field,
                    "temperature",
                    self.temperature,
                    "a hard wall has no temperature (use kind = \"thermal\")",
                )?;
                self.forbid(field, "amplitude", self.amplitude, still)?;
                self.forbid(field, "frequency", self.frequency, still)?;
                self.forbid(field, "phase", self.phase, still)?;
                Ok(Wall::Hard {
                    restitution: self.restitution(field)?,
                })
            }
            "thermal" => {
                self.forbid(
                    field,
                    "restitution",
                    self.restitution,
                    "a thermal wall re-emits at its temperature and has no restitution",
                )?;
                self.forbid(field, "amplitude", self.amplitude, still)?;
                self.forbid(field, "frequency", self.frequency, still)?;
                self.forbid(field, "phase", self.phase, still)?;
                let t = self.temperature.ok_or_else(|| {
                    SceneError::field(
                        format!("{field}.temperature"),
                        "a thermal wall needs its temperature",
                    )
                })?;
                Ok(Wall::Thermal {
                    temperature: finite_positive(&format!("{field}.temperature"), t)?,
                })
            }
            "vibrating" => {
                self.forbid(
                    field,
                    "temperature",
                    self.temperature,
                    "a vibrating wall has no temperature (it moves: amplitude, frequency, phase)",
                )?;
                let need = |key: &str, v: Option<f64>| {
                    let v = v.ok_or_else(|| {
                        SceneError::field(
                            format!("{field}.{key}"),
                            format!("a vibrating wall needs its {key} (its face moves as A (1 + sin(2π f t + φ)) into the box)"),
                        )
                    })?;
                    finite_positive(&format!("{field}.{key}"), v)
                };
                let amplitude = need("amplitude", self.amplitude)?;
                let frequency = need("frequency", self.frequency)?;
                let phase = self.phase.unwrap_or(0.0);
                if !phase.is_finite() {
                    return Err(SceneError::field(
                        format!("{field}.phase"),
                        format!("must be a finite angle in radians, got {phase}"),
                    ));
                }
                Ok(Wall::Vibrating {
                    amplitude,
                    frequency,
                    phase,
                    restitution: self.restitution(field)?,
                })
            }
            other => Err(SceneError::field(
                format!("{field}.kind"),
                format!("unknown wall kind `{other}` (known: hard, thermal, vibrating)"),
            )),
        }
    }
}

impl RawWallPair {
    pub(crate) fn validate(&self, axis: &str) -> Result<WallPair, SceneError> {
        Ok(WallPair {
            low: self.low.validate(&format!("walls.{axis}.low"))?,
            high: self.high.validate(&format!("walls.{axis}.high"))?,
        })
    }
}

/// `[walls.x]`, `[walls.z]` and (spheres, whose box has `ly`) `[walls.y]`: each pair
/// validated, far enough apart for the largest diameter `2 rmax` at every phase of a
/// vibrating wall. Returns the x and vertical pairs and the y pair.
pub(crate) fn walls_key(
    raw: Option<&RawWalls>,
    [lx, lz]: [f64; 2],
    ly: Option<f64>,
    rmax: f64,
) -> Result<([Option<WallPair>; 2], Option<WallPair>), SceneError> {
    let Some(w) = raw else {
        return Ok(([None, None], None));
    };
    if w.x.is_none() && w.z.is_none() && w.y.is_none() {
        return Err(SceneError::field(
            "walls",
            "a [walls] table needs [walls.x], [walls.y] (spheres) or [walls.z] (an axis without walls is periodic)",
        ));
    }
    if w.y.is_some() && ly.is_none() {
        return Err(SceneError::field(
            "walls.y",
            "disks have no y axis: walls go along x ([walls.x]) or the vertical ([walls.z])",
        ));
    }
    let mut out = [None, None, None];
    for (axis, name, pair, l) in [
        (0, "x", &w.x, lx),
        (1, "z", &w.z, lz),
        (2, "y", &w.y, ly.unwrap_or(0.0)),
    ] {
        if let Some(p) = pair {
            if l <= 2.0 * rmax {
                return Err(SceneError::field(
                    format!("walls.{name}"),
                    format!(
                        "the walls are {l} apart, not more than the largest diameter {}",
                        2.0 * rmax
                    ),
                ));
            }
            let pair = p.validate(name)?;
            let reach = pair.low.reach() + pair.high.reach();
            if reach > 0.0 && l - reach <= 2.0 * rmax {
                return Err(SceneError::field(
                    format!("walls.{name}"),
                    format!(
                        "the vibrating walls sweep {reach} of the {l} between them (twice each amplitude), leaving no more than the largest diameter {}",
                        2.0 * rmax
                    ),
                ));
            }
            out[axis] = Some(pair);
        }
    }
    Ok(([out[0], out[1]], out[2]))
}

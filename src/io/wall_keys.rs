//! The `[walls.x]` / `[walls.z]` tables of a scene: each wall's kind and its keys,
//! with field-named errors.

use crate::effects::walls::{Wall, WallPair};
use crate::error::SceneError;
use crate::io::species::finite_positive;
use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWalls {
    pub(crate) x: Option<RawWallPair>,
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

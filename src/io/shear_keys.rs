//! The `[shear]` table of a scene: uniform shear flow through Lees–Edwards boundaries
//! (flow along x, gradient along z), with field-named errors for the scenes it cannot
//! share a box with.

use crate::effects::walls::WallPair;
use crate::error::SceneError;
use serde::Deserialize;

#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawShear {
    pub(crate) rate: f64,
    pub(crate) offset: Option<f64>,
}

/// A sheared box (PHYSICS-SHEAR.md §1): the mean flow `u = γ̇ z x̂`, the image row above
/// the box offset by `Δx(t) = offset + γ̇ l_z t (mod l_x)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ShearSpec {
    /// Shear rate `γ̇` (either sign; the mean flow is `γ̇ z` along x).
    pub rate: f64,
    /// The image row's offset `Δx` at time 0, in `[0, l_x)`.
    pub offset: f64,
}

impl ShearSpec {
    pub(crate) fn to_raw(self) -> RawShear {
        RawShear {
            rate: self.rate,
            offset: Some(self.offset),
        }
    }
}

/// What else a scene names, as far as shear must know it.
pub(crate) struct Around<'a> {
    pub(crate) box_l: [f64; 2],
    pub(crate) walls: &'a [Option<WallPair>; 2],
    pub(crate) gravity: bool,
    pub(crate) lines: bool,
    pub(crate) collisions: bool,
}

/// Validates `[shear]`: a finite rate, an offset in `[0, l_x)`, both axes periodic, no
/// gravity and no bath lines (both single out heights that the sliding images move),
/// and colliding disks. The box is taller and wider than two largest diameters, so that no
/// disk meets its own sliding image, by the rule every scene obeys (four cells of the
/// largest contact distance per direction).
pub(crate) fn shear_key(
    raw: Option<RawShear>,
    at: Around<'_>,
) -> Result<Option<ShearSpec>, SceneError> {
    let Some(raw) = raw else {
        return Ok(None);
    };
    if !raw.rate.is_finite() {
        return Err(SceneError::field(
            "shear.rate",
            format!("must be a finite number, got {}", raw.rate),
        ));
    }
    let lx = at.box_l[0];
    let offset = raw.offset.unwrap_or(0.0);
    if !offset.is_finite() || !(0.0..lx).contains(&offset) {
        return Err(SceneError::field(
            "shear.offset",
            format!("must lie in [0, box.lx) = [0, {lx}), got {offset}"),
        ));
    }
    for (axis, name) in [(0, "x"), (1, "z")] {
        if at.walls[axis].is_some() {
            return Err(SceneError::field(
                format!("walls.{name}"),
                "a sheared box is periodic along both axes (x through the rows, z through the sliding images): remove the walls or the [shear] table",
            ));
        }
    }
    if at.gravity {
        return Err(SceneError::field(
            "gravity",
            "a sheared box has no floor for gravity to act against: remove [gravity] or [shear]",
        ));
    }
    if at.lines {
        return Err(SceneError::field(
            "baths.line",
            "bath lines reset velocities to a Maxwellian at rest, not in the mean flow γ̇ z of a sheared box (its steady state needs no heating: viscous heating balances the collisional loss): remove [baths] or [shear]",
        ));
    }
    if !at.collisions {
        return Err(SceneError::field(
            "shear",
            "collisions.enabled = false: an ideal gas carries no stress between the rows to shear",
        ));
    }
    Ok(Some(ShearSpec {
        rate: raw.rate,
        offset,
    }))
}

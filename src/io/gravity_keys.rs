//! The `[gravity]` table of a scene: `g = [g_x, g_z]` for disks, `g = [g_x, g_y, g_z]`
//! for spheres, with field-named errors.

use crate::error::SceneError;

/// A scene's gravity: the components along x and the vertical, and (spheres) along y.
pub(crate) type GravityKey = ([f64; 2], Option<f64>);

/// Validates `[gravity]` (`None`: free flight) in `dimension` 2 or 3.
pub(crate) fn gravity_key(
    v: Option<&toml::Value>,
    dimension: usize,
) -> Result<Option<GravityKey>, SceneError> {
    let form = if dimension == 3 {
        "g = [g_x, g_y, g_z]"
    } else {
        "g = [g_x, g_z]"
    };
    Ok(match v {
        None => None,
        Some(v) => {
            let shape = || {
                SceneError::field(
                    "gravity",
                    format!(
                        "must be a table with one key, {form} (numbers), e.g. [gravity] g = {}",
                        if dimension == 3 {
                            "[0.0, 0.0, -1.0]"
                        } else {
                            "[0.0, -1.0]"
                        }
                    ),
                )
            };
            let t = v.as_table().ok_or_else(shape)?;
            if let Some(k) = t.keys().find(|k| k.as_str() != "g") {
                return Err(SceneError::field(
                    format!("gravity.{k}"),
                    format!("unknown key (the only key is {form})"),
                ));
            }
            let arr = t.get("g").and_then(|g| g.as_array()).ok_or_else(shape)?;
            let num = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
            let g: Vec<f64> = arr
                .iter()
                .map(num)
                .collect::<Option<_>>()
                .ok_or_else(shape)?;
            if g.len() != dimension {
                return Err(shape());
            }
            for (k, x) in g.iter().enumerate() {
                if !x.is_finite() {
                    return Err(SceneError::field(
                        format!("gravity.g[{k}]"),
                        format!("must be a finite number, got {x}"),
                    ));
                }
            }
            if dimension == 3 {
                Some(([g[0], g[2]], Some(g[1])))
            } else {
                Some(([g[0], g[1]], None))
            }
        }
    })
}

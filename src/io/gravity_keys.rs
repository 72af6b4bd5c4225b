//! The `[gravity]` table of a scene: `g = [g_x, g_z]`, with field-named errors.

use crate::error::SceneError;

/// Validates `[gravity]` (`None`: free flight).
pub(crate) fn gravity_key(v: Option<&toml::Value>) -> Result<Option<[f64; 2]>, SceneError> {
    Ok(match v {
        None => None,
        Some(v) => {
            let shape = || {
                SceneError::field(
                    "gravity",
                    "must be a table with one key, g = [g_x, g_z] (numbers), e.g. [gravity] g = [0.0, -1.0]",
                )
            };
            let t = v.as_table().ok_or_else(shape)?;
            if let Some(k) = t.keys().find(|k| k.as_str() != "g") {
                return Err(SceneError::field(
                    format!("gravity.{k}"),
                    "unknown key (the only key is g = [g_x, g_z])",
                ));
            }
            let arr = t.get("g").and_then(|g| g.as_array()).ok_or_else(shape)?;
            let num = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
            let g: Vec<f64> = arr
                .iter()
                .map(num)
                .collect::<Option<_>>()
                .ok_or_else(shape)?;
            if g.len() != 2 {
                return Err(shape());
            }
            let g = [g[0], g[1]];
            for (k, x) in g.iter().enumerate() {
                if !x.is_finite() {
                    return Err(SceneError::field(
                        format!("gravity.g[{k}]"),
                        format!("must be a finite number, got {x}"),
                    ));
                }
            }
            Some(g)
        }
    })
}

//! The `[rough]` table of a scene: rough disks (PHYSICS.md §7) and rough spheres
//! (PHYSICS-3D.md §1) as a scene names them, with field-named errors.

use crate::error::SceneError;
use crate::io::species::Species;

/// Rough disks or spheres as a scene names them: `[rough]` with `beta` (tangential restitution
/// `β ∈ [−1, 1]`, one number for every pair or a table `"a-b" = β` naming every pair),
/// `inertia` (`q` in `I = q m a²`, one number or a table by species; default 1/2, the
/// uniform disk, or 2/5, the uniform sphere) and `spin` (`"thermal"`, the default: `⟨I ω_k²⟩ = T`
/// per component at the initial temperature; or `"zero"`) and `line_spin` (`"thermal"`, the default: a bath line
/// redraws the spin from its own temperature, `⟨I ω_k²⟩ = T_line`; or `"keep"`: lines
/// reset translation only).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoughSpec {
    /// `β` by pair of species, row-major, symmetric.
    pub beta: Vec<f64>,
    /// `q` by species.
    pub inertia: Vec<f64>,
    /// Whether the spins start thermal (`true`) or at zero.
    pub thermal_spin: bool,
    /// Whether a bath line redraws the spin (`true`) or keeps it.
    pub line_spin: bool,
}

impl RoughSpec {
    pub(crate) fn from_toml(
        v: &toml::Value,
        species: &[Species],
        dimension: usize,
    ) -> Result<RoughSpec, SceneError> {
        let t = v.as_table().ok_or_else(|| {
            SceneError::field(
                "rough",
                "must be a table: [rough] beta = …, inertia = …, spin = …",
            )
        })?;
        if let Some(k) = t
            .keys()
            .find(|k| !["beta", "inertia", "spin", "line_spin"].contains(&k.as_str()))
        {
            return Err(SceneError::field(
                format!("rough.{k}"),
                "unknown key (known: beta, inertia, spin, line_spin)",
            ));
        }
        let num = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
        let ns = species.len();
        // A name is a species, or a size-distributed species' every class.
        let index = |name: &str| -> Option<Vec<usize>> {
            if let Some(k) = species.iter().position(|s| s.name == name) {
                return Some(vec![k]);
            }
            let all: Vec<usize> = (0..species.len())
                .filter(|&k| species[k].family == name)
                .collect();
            (!all.is_empty()).then_some(all)
        };
        let beta_value = t
            .get("beta")
            .ok_or_else(|| SceneError::field("rough.beta", "rough disks need their tangential restitution β ∈ [−1, 1] (−1: smooth, 1: perfectly rough)"))?;
        let check_beta = |field: String, b: f64| {
            if (-1.0..=1.0).contains(&b) {
                Ok(b)
            } else {
                Err(SceneError::field(
                    field,
                    format!("must lie in [−1, 1], got {b}"),
                ))
            }
        };
        let mut beta = vec![f64::NAN; ns * ns];
        if let Some(b) = num(beta_value) {
            let b = check_beta("rough.beta".into(), b)?;
            beta.iter_mut().for_each(|x| *x = b);
        } else if let Some(tab) = beta_value.as_table() {
            for (k, x) in tab {
                let field = format!("rough.beta.{k}");
                let (a, b) = k
                    .split_once('-')
                    .and_then(|(a, b)| Some((index(a)?, index(b)?)))
                    .ok_or_else(|| {
                        SceneError::field(field.clone(), "must name a pair of species as \"a-b\"")
                    })?;
                let x =
                    num(x).ok_or_else(|| SceneError::field(field.clone(), "must be a number"))?;
                let x = check_beta(field, x)?;
                for &a in &a {
                    for &b in &b {
                        beta[a * ns + b] = x;
                        beta[b * ns + a] = x;
                    }
                }
            }
            if let Some(k) = beta.iter().position(|x| x.is_nan()) {
                return Err(SceneError::field(
                    "rough.beta",
                    format!(
                        "names no β for the pair {}-{} (every pair needs one)",
                        species[k / ns].name,
                        species[k % ns].name
                    ),
                ));
            }
        } else {
            return Err(SceneError::field(
                "rough.beta",
                "must be a number or a table of species pairs, e.g. { \"small-large\" = 0.5, … }",
            ));
        }
        let check_q = |field: String, q: f64| {
            if q > 0.0 && q.is_finite() {
                Ok(q)
            } else {
                Err(SceneError::field(
                    field,
                    format!("the moment of inertia over m a² must be positive, got {q}"),
                ))
            }
        };
        // The uniform disk, or the uniform sphere.
        let mut inertia = vec![if dimension == 3 { 0.4 } else { 0.5 }; ns];
        match t.get("inertia") {
            None => {}
            Some(x) if num(x).is_some() => {
                let q = check_q("rough.inertia".into(), num(x).expect("a number"))?;
                inertia.iter_mut().for_each(|v| *v = q);
            }
            Some(toml::Value::Table(tab)) => {
                for (k, x) in tab {
                    let field = format!("rough.inertia.{k}");
                    let s = index(k)
                        .ok_or_else(|| SceneError::field(field.clone(), "names no species"))?;
                    let q = num(x)
                        .ok_or_else(|| SceneError::field(field.clone(), "must be a number"))?;
                    let q = check_q(field, q)?;
                    s.iter().for_each(|&k| inertia[k] = q);
                }
            }
            Some(_) => {
                return Err(SceneError::field(
                    "rough.inertia",
                    "must be a number (q, I = q m a², for every species) or a table by species",
                ));
            }
        }
        let thermal_spin = match t.get("spin").map(|x| x.as_str()) {
            None | Some(Some("thermal")) => true,
            Some(Some("zero")) => false,
            _ => {
                return Err(SceneError::field(
                    "rough.spin",
                    "must be \"thermal\" (⟨I ω²⟩ = T at start) or \"zero\"",
                ));
            }
        };
        let line_spin = match t.get("line_spin").map(|x| x.as_str()) {
            None | Some(Some("thermal")) => true,
            Some(Some("keep")) => false,
            _ => {
                return Err(SceneError::field(
                    "rough.line_spin",
                    "must be \"thermal\" (a bath line redraws ω at its temperature) or \"keep\"",
                ));
            }
        };
        Ok(RoughSpec {
            beta,
            inertia,
            thermal_spin,
            line_spin,
        })
    }

    pub(crate) fn to_toml(&self, species: &[Species]) -> toml::Value {
        let ns = species.len();
        let mut b = toml::Table::new();
        for a in 0..ns {
            for c in a..ns {
                b.insert(
                    format!("{}-{}", species[a].name, species[c].name),
                    self.beta[a * ns + c].into(),
                );
            }
        }
        let mut q = toml::Table::new();
        for (s, x) in species.iter().zip(&self.inertia) {
            q.insert(s.name.clone(), (*x).into());
        }
        let mut t = toml::Table::new();
        t.insert("beta".into(), toml::Value::Table(b));
        t.insert("inertia".into(), toml::Value::Table(q));
        t.insert(
            "spin".into(),
            (if self.thermal_spin { "thermal" } else { "zero" }).into(),
        );
        t.insert(
            "line_spin".into(),
            (if self.line_spin { "thermal" } else { "keep" }).into(),
        );
        toml::Value::Table(t)
    }
}

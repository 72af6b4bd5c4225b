//! Size distributions (PHYSICS.md §8): a species whose radii are drawn from a
//! distribution or listed, with its mass from a density (`m = ρ a³`, `ρ = 1` by default,
//! as the paper's `m_L = 8 m_S`) or given, optionally split into size classes that the
//! outputs report as species of their own.
//!
//! `radius = { distribution = "uniform", min, max }`,
//! `{ distribution = "gaussian", mean, sd, min, max }` (truncated to `[min, max]` by
//! rejection), `{ distribution = "lognormal", median, sigma [, min, max] }`
//! (`ln a` Gaussian with mean `ln median` and deviation `sigma`, truncated if bounds are
//! given), or `{ list = [a₁, a₂, …] }` (`count` may then be left out). Radii are drawn in
//! species order from ChaCha8 stream 5 of the scene seed: bit-reproducible, and the
//! placement and velocities (stream 0) of other species are unchanged.
//! `classes = [e₀, e₁, …, e_K]` splits the species at those radii into `K` species named
//! `name.1 … name.K` (class `k` holds `e_{k−1} ≤ a < e_k`, the last also `a = e_K`).

use crate::error::SceneError;
use crate::io::species::Species;

/// One `[[species]]` table as written.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpecies {
    pub name: String,
    pub radius: toml::Value,
    pub mass: Option<f64>,
    pub density: Option<f64>,
    pub count: Option<u64>,
    pub classes: Option<Vec<f64>>,
}

fn num(x: &toml::Value) -> Option<f64> {
    x.as_float().or_else(|| x.as_integer().map(|i| i as f64))
}

use crate::core::draw::{gaussian, uniform};

/// The radii of one species: drawn or listed.
fn radii(
    k: usize,
    raw: &RawSpecies,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Result<Vec<f64>, SceneError> {
    let f = |name: &str| format!("species[{k}].radius.{name}");
    let t = raw.radius.as_table().ok_or_else(|| {
        SceneError::field(
            format!("species[{k}].radius"),
            "must be a number or a table: { distribution = \"uniform\", min, max }, \"gaussian\" (mean, sd, min, max), \"lognormal\" (median, sigma, optional min, max) or { list = [...] }",
        )
    })?;
    let get = |name: &str| -> Result<Option<f64>, SceneError> {
        match t.get(name) {
            None => Ok(None),
            Some(x) => {
                let v = num(x).ok_or_else(|| SceneError::field(f(name), "must be a number"))?;
                if !(v.is_finite() && v > 0.0) && name != "sigma" {
                    return Err(SceneError::field(
                        f(name),
                        format!("must be positive and finite, got {v}"),
                    ));
                }
                Ok(Some(v))
            }
        }
    };
    let need = |name: &str, why: &str| -> Result<f64, SceneError> {
        get(name)?.ok_or_else(|| SceneError::field(f(name), format!("missing: {why}")))
    };
    let known: &[&str] = if let Some(list) = t.get("list") {
        let arr = list
            .as_array()
            .ok_or_else(|| SceneError::field(f("list"), "must be an array of radii"))?;
        if let Some(key) = t.keys().find(|q| q.as_str() != "list") {
            return Err(SceneError::field(
                f(key),
                "a listed species takes no other radius keys",
            ));
        }
        let out = arr
            .iter()
            .enumerate()
            .map(|(j, x)| match num(x) {
                Some(v) if v.is_finite() && v > 0.0 => Ok(v),
                _ => Err(SceneError::field(
                    format!("species[{k}].radius.list[{j}]"),
                    "must be a positive finite number",
                )),
            })
            .collect::<Result<Vec<f64>, _>>()?;
        if out.is_empty() {
            return Err(SceneError::field(
                f("list"),
                "must name at least one radius",
            ));
        }
        if let Some(c) = raw.count
            && c as usize != out.len()
        {
            return Err(SceneError::field(
                format!("species[{k}].count"),
                format!("is {c} but the list holds {} radii", out.len()),
            ));
        }
        return Ok(out);
    } else {
        &[
            "distribution",
            "min",
            "max",
            "mean",
            "sd",
            "median",
            "sigma",
        ]
    };
    if let Some(key) = t.keys().find(|q| !known.contains(&q.as_str())) {
        return Err(SceneError::field(
            f(key),
            "unknown key (known: distribution, min, max, mean, sd, median, sigma, list)",
        ));
    }
    let count = raw.count.ok_or_else(|| {
        SceneError::field(
            format!("species[{k}].count"),
            "missing: how many disks to draw",
        )
    })? as usize;
    let (lo, hi) = (get("min")?, get("max")?);
    if let (Some(a), Some(b)) = (lo, hi)
        && a >= b
    {
        return Err(SceneError::field(
            f("max"),
            format!("must exceed min ({a}), got {b}"),
        ));
    }
    let kind = t
        .get("distribution")
        .and_then(|x| x.as_str())
        .ok_or_else(|| {
            SceneError::field(
                f("distribution"),
                "missing: \"uniform\", \"gaussian\" or \"lognormal\" (or give a list)",
            )
        })?;
    // Truncation by rejection; a window the distribution almost never reaches is an error.
    let truncated = |rng: &mut rand_chacha::ChaCha8Rng,
                     draw: &dyn Fn(&mut rand_chacha::ChaCha8Rng) -> f64|
     -> Result<Vec<f64>, SceneError> {
        let (a, b) = (lo.unwrap_or(0.0), hi.unwrap_or(f64::INFINITY));
        let mut out = Vec::with_capacity(count);
        let mut tries = 0u64;
        while out.len() < count {
            let x = draw(rng);
            tries += 1;
            if x > 0.0 && x >= a && x <= b {
                out.push(x);
            } else if tries > 1000 * count as u64 + 10_000 {
                return Err(SceneError::field(
                    format!("species[{k}].radius"),
                    format!(
                        "the window [{a}, {b}] holds under 0.1 % of the distribution: widen it"
                    ),
                ));
            }
        }
        Ok(out)
    };
    match kind {
        "uniform" => {
            let a = need("min", "the smallest radius")?;
            let b = need("max", "the largest radius")?;
            Ok((0..count).map(|_| a + (b - a) * uniform(rng)).collect())
        }
        "gaussian" => {
            let mean = need("mean", "the mean radius")?;
            let sd = need("sd", "the standard deviation of the radius")?;
            need(
                "min",
                "a truncated Gaussian needs its smallest radius (> 0)",
            )?;
            need("max", "a truncated Gaussian needs its largest radius")?;
            truncated(rng, &|r| mean + sd * gaussian(r))
        }
        "lognormal" => {
            let median = need("median", "the median radius")?;
            let sigma = need("sigma", "the deviation of ln a")?;
            if !(sigma.is_finite() && sigma > 0.0) {
                return Err(SceneError::field(
                    f("sigma"),
                    format!("must be positive and finite, got {sigma}"),
                ));
            }
            truncated(rng, &|r| median * (sigma * gaussian(r)).exp())
        }
        other => Err(SceneError::field(
            f("distribution"),
            format!("unknown distribution `{other}` (known: uniform, gaussian, lognormal)"),
        )),
    }
}

/// The species one `[[species]]` table makes: one, or one per size class.
pub(crate) fn species_from_raw(
    k: usize,
    raw: &RawSpecies,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Result<Vec<Species>, SceneError> {
    let f = |name: &str| format!("species[{k}].{name}");
    if raw.name.trim().is_empty() {
        return Err(SceneError::field(f("name"), "must not be empty"));
    }
    if raw.mass.is_some() && raw.density.is_some() {
        return Err(SceneError::field(
            f("density"),
            "give a mass or a density, not both",
        ));
    }
    let mass = raw
        .mass
        .map(|m| crate::io::species::finite_positive(&f("mass"), m))
        .transpose()?;
    let density = raw
        .density
        .map(|d| crate::io::species::finite_positive(&f("density"), d))
        .transpose()?;
    let rho = density.unwrap_or(1.0);
    let mass_of = |a: f64| mass.unwrap_or(rho * a * a * a);
    if let Some(a) = num(&raw.radius) {
        let radius = crate::io::species::finite_positive(&f("radius"), a)?;
        let count = raw
            .count
            .ok_or_else(|| SceneError::field(f("count"), "missing"))?;
        if raw.classes.is_some() {
            return Err(SceneError::field(
                f("classes"),
                "size classes need a distribution of radii",
            ));
        }
        let mut s = Species::new(&raw.name, radius, mass_of(radius), count as usize);
        s.density = density;
        return Ok(vec![s]);
    }
    let all = radii(k, raw, rng)?;
    let edges = match &raw.classes {
        None => vec![],
        Some(e) => {
            if e.len() < 2 || e.windows(2).any(|w| w[0] >= w[1]) || e.iter().any(|x| !x.is_finite())
            {
                return Err(SceneError::field(
                    f("classes"),
                    "must be at least two finite, increasing radii (class edges)",
                ));
            }
            if let Some(a) = all.iter().find(|&&a| a < e[0] || a > e[e.len() - 1]) {
                return Err(SceneError::field(
                    f("classes"),
                    format!(
                        "the radius {a} lies outside the classes [{}, {}]: let the edges cover the distribution's min and max",
                        e[0],
                        e[e.len() - 1]
                    ),
                ));
            }
            e.clone()
        }
    };
    let groups: Vec<(String, Option<[f64; 2]>, Vec<f64>)> = if edges.is_empty() {
        vec![(raw.name.clone(), None, all)]
    } else {
        let kc = edges.len() - 1;
        let mut g = vec![Vec::new(); kc];
        for a in all {
            let c = edges
                .partition_point(|&e| e <= a)
                .saturating_sub(1)
                .min(kc - 1);
            g[c].push(a);
        }
        g.into_iter()
            .enumerate()
            .map(|(c, r)| {
                (
                    format!("{}.{}", raw.name, c + 1),
                    Some([edges[c], edges[c + 1]]),
                    r,
                )
            })
            .collect()
    };
    let mut out = vec![];
    for (name, range, r) in groups {
        if r.is_empty() {
            let [a, b] = range.expect("only classes can be empty");
            return Err(SceneError::field(
                f("classes"),
                format!(
                    "the class [{a}, {b}) got no disk (seed-dependent): merge it with a neighbour or draw more disks"
                ),
            ));
        }
        let amax = r.iter().copied().fold(0.0, f64::max);
        let masses: Vec<f64> = r.iter().map(|&a| mass_of(a)).collect();
        let mean_mass = masses.iter().sum::<f64>() / masses.len() as f64;
        let mut s = Species::new(&name, amax, mean_mass, r.len());
        s.family = raw.name.clone();
        s.class_range = range;
        s.density = if mass.is_some() { None } else { Some(rho) };
        s.fixed_mass = mass;
        s.masses = masses;
        s.radii = r;
        out.push(s);
    }
    Ok(out)
}

/// The table a species is written back as (a distribution as its drawn radii).
pub(crate) fn to_raw(s: &Species) -> RawSpecies {
    let radius = if s.radii.is_empty() {
        toml::Value::Float(s.radius)
    } else {
        let mut t = toml::Table::new();
        t.insert(
            "list".into(),
            toml::Value::Array(s.radii.iter().map(|&a| toml::Value::Float(a)).collect()),
        );
        toml::Value::Table(t)
    };
    let distributed = !s.radii.is_empty();
    RawSpecies {
        name: s.name.clone(),
        radius,
        mass: if distributed {
            s.fixed_mass
        } else {
            Some(s.mass)
        },
        density: if distributed { s.density } else { None },
        count: Some(s.count as u64),
        classes: None,
    }
}

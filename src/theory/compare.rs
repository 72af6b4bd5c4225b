//! Theory against simulation in the bulk between the lines: the profiles of a run (or a
//! golden file) and of `edmd theory` at stated distances from the first line, with the
//! run's standard errors and the relative deviation of the theory.

use crate::observe::ProfileRow;

/// A value with its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Est {
    /// Value.
    pub v: f64,
    /// Standard error (0 for the theory).
    pub se: f64,
}

impl Est {
    /// `a/b` with relative errors in quadrature (independent estimates).
    pub fn ratio(a: Est, b: Est) -> Est {
        let v = a.v / b.v;
        Est {
            v,
            se: v.abs() * ((a.se / a.v).powi(2) + (b.se / b.v).powi(2)).sqrt(),
        }
    }

    /// Relative deviation of `theory` from this run value, `theory/run − 1`, with the
    /// run's SE carried through.
    pub fn deviation(self, theory: f64) -> Est {
        Est {
            v: theory / self.v - 1.0,
            se: theory.abs() * self.se / (self.v * self.v),
        }
    }
}

/// One point of the comparison: a species' density over its mean and temperature, run
/// and theory.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Species.
    pub species: String,
    /// Distance above the first line.
    pub d: f64,
    /// Run: `n/⟨n⟩`.
    pub rel: Est,
    /// Theory: `n/⟨n⟩`.
    pub rel_theory: f64,
    /// Run: temperature.
    pub t: Est,
    /// Theory: temperature.
    pub t_theory: f64,
}

/// `(density_rel, temperature)` with SEs of one species at height `z`: linear
/// interpolation between slice centres (periodic); SEs interpolated alike.
fn value_at(rows: &[&ProfileRow], ly: f64, z: f64) -> (Est, Est) {
    let k = rows.len();
    let dz = ly / k as f64;
    let s = (z / dz - 0.5).rem_euclid(k as f64);
    let i = (s.floor() as usize).min(k - 1);
    let (a, b, w) = (rows[i], rows[(i + 1) % k], s - i as f64);
    let mix = |x: f64, y: f64| x + w * (y - x);
    (
        Est {
            v: mix(a.density_rel, b.density_rel),
            se: mix(a.density_se, b.density_se) * k as f64,
        },
        Est {
            v: mix(a.temperature, b.temperature),
            se: mix(a.temperature_se, b.temperature_se),
        },
    )
}

/// The comparison at distances `ds` above the line at `z0`, for every species of the
/// theory's rows. With `mirror`, each point is averaged with its mirror image `z0 − d`
/// (the scenes with two lines half a box apart are symmetric about each line): values
/// averaged, SEs combined as independent.
pub fn bulk_points(
    run: &[ProfileRow],
    theory: &[ProfileRow],
    ly: f64,
    z0: f64,
    ds: &[f64],
    mirror: bool,
) -> Vec<Point> {
    let names = in_order(theory.iter().map(|r| r.species.as_str()));
    let mut out = Vec::new();
    for name in names {
        let r: Vec<&ProfileRow> = run.iter().filter(|r| r.species == name).collect();
        let t: Vec<&ProfileRow> = theory.iter().filter(|r| r.species == name).collect();
        if r.is_empty() || r.len() != t.len() {
            continue;
        }
        for &d in ds {
            let pick = |rows: &[&ProfileRow]| {
                let (a, b) = value_at(rows, ly, z0 + d);
                if !mirror {
                    return (a, b);
                }
                let (c, e) = value_at(rows, ly, z0 - d);
                let avg = |x: Est, y: Est| Est {
                    v: 0.5 * (x.v + y.v),
                    se: 0.5 * x.se.hypot(y.se),
                };
                (avg(a, c), avg(b, e))
            };
            let (rel, temp) = pick(&r);
            let (rel_t, temp_t) = pick(&t);
            out.push(Point {
                species: name.to_string(),
                d,
                rel,
                rel_theory: rel_t.v,
                t: temp,
                t_theory: temp_t.v,
            });
        }
    }
    out
}

/// The distinct names, in order of first appearance.
fn in_order<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = Vec::new();
    for n in names {
        if !v.contains(&n) {
            v.push(n);
        }
    }
    v
}

fn pct(e: Est) -> String {
    format!("{:+.1} ± {:.1} %", 100.0 * e.v, 100.0 * e.se)
}

/// The points as a markdown table (species, distance, Knudsen number of the theory at
/// that distance, density over its mean and temperature: run ± SE, theory, deviation),
/// and for two species the segregation `(n_L/⟨n_L⟩)/(n_S/⟨n_S⟩)` and `T_L/T_S`.
pub fn markdown(points: &[Point], kn: &dyn Fn(f64) -> f64) -> String {
    let mut s = String::from(
        "| species | d | Kn | n/⟨n⟩ run | theory | deviation | T run | theory | deviation |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for p in points {
        s += &format!(
            "| {} | {} | {:.3} | {:.3} ± {:.3} | {:.3} | {} | {:.4} ± {:.4} | {:.4} | {} |\n",
            p.species,
            p.d,
            kn(p.d),
            p.rel.v,
            p.rel.se,
            p.rel_theory,
            pct(p.rel.deviation(p.rel_theory)),
            p.t.v,
            p.t.se,
            p.t_theory,
            pct(p.t.deviation(p.t_theory)),
        );
    }
    let names = in_order(points.iter().map(|p| p.species.as_str()));
    if let [host, tracer] = names[..] {
        s += "\n| d | segregation run | theory | deviation | T_L/T_S run | theory | deviation |\n|---|---|---|---|---|---|---|\n";
        for (seg, temp) in pair_ratios(points, host, tracer) {
            s += &format!(
                "| {} | {:.3} ± {:.3} | {:.3} | {} | {:.4} ± {:.4} | {:.4} | {} |\n",
                seg.0,
                seg.1.v,
                seg.1.se,
                seg.2,
                pct(seg.1.deviation(seg.2)),
                temp.1.v,
                temp.1.se,
                temp.2,
                pct(temp.1.deviation(temp.2)),
            );
        }
    }
    s
}

/// A ratio of the tracer's to the host's value at one distance: `(d, run, theory)`.
pub type RatioAt = (f64, Est, f64);

/// At each distance, the segregation `(n_L/⟨n_L⟩)/(n_S/⟨n_S⟩)` and the temperature
/// ratio `T_L/T_S`, run and theory.
pub fn pair_ratios(points: &[Point], host: &str, tracer: &str) -> Vec<(RatioAt, RatioAt)> {
    let hs: Vec<&Point> = points.iter().filter(|p| p.species == host).collect();
    let ts: Vec<&Point> = points.iter().filter(|p| p.species == tracer).collect();
    hs.iter()
        .zip(&ts)
        .map(|(h, t)| {
            (
                (h.d, Est::ratio(t.rel, h.rel), t.rel_theory / h.rel_theory),
                (h.d, Est::ratio(t.t, h.t), t.t_theory / h.t_theory),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(name: &str, f: impl Fn(f64) -> f64) -> Vec<ProfileRow> {
        (0..80)
            .map(|k| {
                let z = (k as f64 + 0.5) * 2.0;
                ProfileRow {
                    z_paper: z / 2.0,
                    species: name.into(),
                    density: f(z) / 80.0,
                    density_se: 0.01 / 80.0,
                    density_rel: f(z),
                    temperature: 2.0 * f(z),
                    temperature_se: 0.02,
                    mean_count: 0.0,
                    n_t: 0.0,
                    n_t_se: 0.0,
                    p_zz: 0.0,
                    p_zz_se: 0.0,
                    p_xz: None,
                    p_xz_se: None,
                    u_x: None,
                    u_x_se: None,
                    rot_temperature: None,
                    rot_temperature_se: None,
                }
            })
            .collect()
    }

    #[test]
    fn linear_profiles_are_read_exactly_and_deviations_carry_the_se() {
        // A profile linear between slice centres is interpolated exactly; a theory 10 %
        // above the run gives +10 % with the run's relative SE.
        let run = rows("small", |z| 1.0 + 0.001 * z);
        let th = rows("small", |z| 1.1 * (1.0 + 0.001 * z));
        let pts = bulk_points(&run, &th, 160.0, 30.0, &[10.0, 40.0], false);
        assert_eq!(pts.len(), 2);
        assert!((pts[1].rel.v - 1.07).abs() < 1e-12);
        let dev = pts[1].rel.deviation(pts[1].rel_theory);
        assert!((dev.v - 0.1).abs() < 1e-12 && (dev.se - 1.1 * 0.01 / 1.07).abs() < 1e-12);
        // The mirror average of z0 ± d halves the variance.
        let m = bulk_points(&run, &th, 160.0, 30.0, &[10.0], true);
        assert!((m[0].rel.v - 1.03).abs() < 1e-12);
        assert!((m[0].rel.se - 0.01 / 2f64.sqrt()).abs() < 1e-12);
    }
}

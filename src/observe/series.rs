//! The time series of a run (`timeseries.csv`): one row of global observables per
//! scheduled instant (PHYSICS.md §10.1).
//!
//! Each row is the state at its instant, every disk carried there by its free flight:
//! the energy (translational plus rotational), the temperatures `T = ⟨m v²⟩/d` (the
//! temperature of PHYSICS.md §0 in `d` dimensions; all particles and per species, lab
//! frame), the rotational temperatures `T_rot = ⟨I ω²⟩` of rough disks, the Sonine
//! coefficient `a2 = d⟨v⁴⟩/((d + 2)⟨v²⟩²) − 1` per species (§10.3, for disks
//! `⟨v⁴⟩/(2⟨v²⟩²) − 1`; the `a2` column is the count-weighted
//! mean over species), the pressure tensor over the interval since the previous row
//! (kinetic at the row's instant, collisional within the interval: the block of
//! [`crate::observe::Pressure`]), the clustering index of [`crate::observe::Profiles`],
//! and the energy budget since the run began. The budget closes row by row:
//! `E(t) − E(0) = bath + walls + field − loss` up to round-off (`energy_residual`),
//! with the field's work along the flights still open at the instant included.
//!
//! Where the scene asks (`[timeseries] flow_modes = K`, periodic boxes), the rows also
//! give the temperature relative to the box's longest-wavelength flow (the cooling
//! checks' estimator, [`crate::observe::flow`]) and the energy of the two longest
//! transverse (shear) waves,
//! `E_shear = (|Σ m v_x e^{2πi z/l_z}|² + |Σ m v_z e^{2πi x/l_x}|²) / (2 Σ m)`,
//! which is `T` on average for independent velocities of equal disks and grows with
//! the shear instability of the cooling state (PHYSICS.md §3.4, §10.6).

use crate::core::persist::{CheckpointError, Reader, Writer};
use crate::core::seams::{Baths, Boundary, Flight, PairRule, position_at, velocity_at};
use crate::core::system::{Particle, System, wrap};
use std::f64::consts::PI;

/// Collects the rows of `timeseries.csv`.
#[derive(Clone, Debug)]
pub struct TimeSeries {
    names: Vec<String>,
    counts: Vec<f64>,
    rough: bool,
    flow_modes: Option<u32>,
    /// Energy (translational plus internal) when the run began.
    e0: f64,
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
    /// A sheared box: the shear work is a column and a term of the budget.
    sheared: bool,
}

/// The state of one row's instant that the series does not compute itself.
#[derive(Clone, Copy, Debug)]
pub struct RowContext {
    /// Collisions per particle since the run began.
    pub collisions_per_particle: f64,
    /// `[P_xx, P_zz, P_xz]` over the interval since the previous row (NaN on the first).
    pub pressure: [f64; 3],
    /// Clustering index at the instant.
    pub clustering: f64,
}

impl TimeSeries {
    /// A series for species `names` with `counts` disks, rough or smooth, flow removal
    /// with modes `|n| ≤ flow_modes` if set, and initial energy `e0`.
    pub fn new(
        names: Vec<String>,
        counts: Vec<usize>,
        rough: bool,
        flow_modes: Option<u32>,
        e0: f64,
    ) -> Self {
        let ns = names.len();
        let mut columns: Vec<String> = ["time", "collisions_per_particle", "energy", "temperature"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for n in &names {
            columns.push(format!("temperature_{n}"));
        }
        if rough {
            for n in &names {
                columns.push(format!("rot_temperature_{n}"));
            }
        }
        columns.push("a2".into());
        if ns > 1 {
            for n in &names {
                columns.push(format!("a2_{n}"));
            }
        }
        for c in [
            "p_xx",
            "p_zz",
            "p_xz",
            "clustering",
            "bath_input",
            "wall_input",
            "field_work",
            "collision_loss",
            "energy_residual",
        ] {
            columns.push(c.into());
        }
        if flow_modes.is_some() {
            columns.push("temperature_flow_removed".into());
            if ns > 1 {
                for n in &names {
                    columns.push(format!("temperature_flow_removed_{n}"));
                }
            }
            columns.push("shear_energy".into());
        }
        TimeSeries {
            names,
            counts: counts.iter().map(|&c| c as f64).collect(),
            rough,
            flow_modes,
            e0,
            columns,
            rows: Vec::new(),
            sheared: false,
        }
    }

    /// A sheared box: temperatures, `a2` and the flow-removed temperature of the peculiar
    /// motion, and a `shear_work` column before `energy_residual`, the work of the shear
    /// on the peculiar motion, which the budget books
    /// (`E(t) − E(0) = bath + walls + field + shear − loss`, PHYSICS-SHEAR.md §2).
    pub fn with_shear(mut self) -> Self {
        let k = self
            .columns
            .iter()
            .position(|c| c == "energy_residual")
            .expect("the series has a residual column");
        self.columns.insert(k, "shear_work".into());
        self.sheared = true;
        self
    }

    /// Column names, in order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The rows so far.
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// The value of column `name` in every row (`None` if there is no such column).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// Appends the row of instant `t` (the engine's frame; the row stores absolute time).
    pub fn record<const D: usize, P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        &mut self,
        sys: &System<P, B, F, W, D>,
        t: f64,
        ctx: RowContext,
    ) {
        if W::SHEAR {
            let mut p = Vec::new();
            sys.peculiar_at(t, &mut p);
            self.record_from(sys, &p, t, ctx);
        } else {
            self.record_from(sys, &sys.p, t, ctx);
        }
    }

    /// [`TimeSeries::record`] from disks `p` already at hand: the stored states, or in a
    /// sheared box the peculiar snapshot at `t` ([`System::peculiar_at`]) the caller
    /// made for its other observers.
    pub fn record_from<
        const D: usize,
        P: PairRule<D>,
        B: Baths<D>,
        F: Flight<D>,
        W: Boundary<D>,
    >(
        &mut self,
        sys: &System<P, B, F, W, D>,
        p: &[Particle<D>],
        t: f64,
        ctx: RowContext,
    ) {
        let facts = RowFacts {
            l: [sys.l[0], sys.l[D - 1]],
            time_offset: sys.time_offset,
            rot: sys.rule.rotational_energy_by_species(),
            internal: sys.rule.internal_energy(),
            bath: sys.tally.bath_input.value(),
            wall: sys.tally.boundary_input.value(),
            loss: sys.tally.collision_loss.value(),
            field: sys.tally.field_work.value(),
            shear: sys.shear_work_at(t),
        };
        self.record_row(p, &sys.flight, &facts, t, ctx);
    }

    /// [`TimeSeries::record`] from the disks, their flight and the system's other
    /// facts (generic in the flight only).
    #[inline(never)]
    fn record_row<const D: usize, F: Flight<D>>(
        &mut self,
        p: &[Particle<D>],
        flight: &F,
        facts: &RowFacts,
        t: f64,
        ctx: RowContext,
    ) {
        let ns = self.names.len();
        let mut ke = vec![0.0; ns];
        let mut v2 = vec![0.0; ns];
        let mut v4 = vec![0.0; ns];
        let mut open_work = 0.0;
        for q in p {
            let k = q.species as usize;
            let v = velocity_at(flight, q, t);
            let s = crate::core::kinematics::dot(v, v);
            ke[k] += 0.5 * q.mass * s;
            v2[k] += s;
            v4[k] += s * s;
            if F::ACTIVE {
                open_work += flight.work(q.mass, flight.displacement(q.v, t - q.t));
            }
        }
        let n: f64 = self.counts.iter().sum();
        let rot = &facts.rot;
        let e_tr: f64 = ke.iter().sum();
        let energy = e_tr + facts.internal;
        // The temperature per particle `m⟨v²⟩/d` (disks: the kinetic energy per disk).
        let per = |e: f64, c: f64| {
            if D == 2 {
                e / c
            } else {
                2.0 * e / (D as f64 * c)
            }
        };
        let mut row = vec![
            facts.time_offset + t,
            ctx.collisions_per_particle,
            energy,
            per(e_tr, n),
        ];
        row.extend(ke.iter().zip(&self.counts).map(|(e, c)| per(*e, *c)));
        if self.rough {
            row.extend((0..ns).map(|k| 2.0 * rot.get(k).copied().unwrap_or(0.0) / self.counts[k]));
        }
        let a2: Vec<f64> = (0..ns)
            .map(|k| {
                let (m2, m4) = (v2[k] / self.counts[k], v4[k] / self.counts[k]);
                if D == 2 {
                    m4 / (2.0 * m2 * m2) - 1.0
                } else {
                    // `a2 = d⟨v⁴⟩/((d + 2)⟨v²⟩²) − 1` (PHYSICS-3D.md §2).
                    D as f64 * m4 / ((D as f64 + 2.0) * m2 * m2) - 1.0
                }
            })
            .collect();
        row.push(a2.iter().zip(&self.counts).map(|(a, c)| a * c).sum::<f64>() / n);
        if ns > 1 {
            row.extend(&a2);
        }
        let (bath, wall, loss) = (facts.bath, facts.wall, facts.loss);
        let field = facts.field + open_work;
        row.extend(ctx.pressure);
        row.push(ctx.clustering);
        row.extend([bath, wall, field, loss]);
        if self.sheared {
            row.push(facts.shear);
            row.push((energy - self.e0) - (bath + wall + field + facts.shear - loss));
        } else {
            row.push((energy - self.e0) - (bath + wall + field - loss));
        }
        // Disks only (a sphere scene refuses `[timeseries]`).
        if let Some(modes) = self.flow_modes {
            let l = facts.l;
            let x: Vec<[f64; 2]> = p
                .iter()
                .map(|q| {
                    let p = position_at(flight, q, t);
                    [wrap(p[0], l[0]), wrap(p[D - 1], l[1])]
                })
                .collect();
            let v: Vec<[f64; 2]> = p
                .iter()
                .map(|q| {
                    let v = velocity_at(flight, q, t);
                    [v[0], v[D - 1]]
                })
                .collect();
            let m: Vec<f64> = p.iter().map(|q| q.mass).collect();
            let sp: Vec<usize> = p.iter().map(|q| q.species as usize).collect();
            let ts = crate::observe::flow::FlowFit::new(&x, &m, l, modes)
                .and_then(|f| f.temperatures(&v, &m, &sp, ns))
                .unwrap_or_else(|| vec![f64::NAN; ns]);
            row.push(ts.iter().zip(&self.counts).map(|(t, c)| t * c).sum::<f64>() / n);
            if ns > 1 {
                row.extend(&ts);
            }
            row.push(shear_energy(&x, &v, &m, l));
        }
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    /// The most recent row's value of `temperature` (all disks).
    pub fn last_temperature(&self) -> Option<f64> {
        self.rows.last().map(|r| r[3])
    }

    /// Writes the rows' state (for checkpoints).
    pub fn save(&self, w: &mut Writer) {
        w.tag(b"TSER");
        w.u64(self.columns.len() as u64);
        w.u64(self.rows.len() as u64);
        for r in &self.rows {
            for &x in r {
                w.f64(x);
            }
        }
    }

    /// Reads the rows' state.
    ///
    /// # Errors
    /// A malformed checkpoint, or one whose rows have other columns.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"TSER")?;
        let cols = r.u64()? as usize;
        if cols != self.columns.len() {
            return Err(CheckpointError::Mismatch(format!(
                "time series with {cols} columns, the scene makes {}",
                self.columns.len()
            )));
        }
        let rows = r.u64()? as usize;
        self.rows.clear();
        for _ in 0..rows {
            let mut row = Vec::with_capacity(cols);
            for _ in 0..cols {
                row.push(r.f64()?);
            }
            self.rows.push(row);
        }
        Ok(())
    }
}

/// Energy of the two longest transverse waves of the momentum density, normalised so
/// that independent velocities of equal disks give `T` on average (module docs).
pub fn shear_energy(x: &[[f64; 2]], v: &[[f64; 2]], m: &[f64], l: [f64; 2]) -> f64 {
    let (mut ax, mut bx, mut az, mut bz, mut mt) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for ((p, u), &mi) in x.iter().zip(v).zip(m) {
        let (sz, cz) = (2.0 * PI * p[1] / l[1]).sin_cos();
        let (sx, cx) = (2.0 * PI * p[0] / l[0]).sin_cos();
        ax += mi * u[0] * cz;
        bx += mi * u[0] * sz;
        az += mi * u[1] * cx;
        bz += mi * u[1] * sx;
        mt += mi;
    }
    (ax * ax + bx * bx + az * az + bz * bz) / (2.0 * mt)
}

/// What a row needs of the system besides its disks and their flight.
struct RowFacts {
    l: [f64; 2],
    time_offset: f64,
    rot: Vec<f64>,
    internal: f64,
    bath: f64,
    wall: f64,
    loss: f64,
    field: f64,
    shear: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shear_energy_of_a_pure_shear_wave_and_of_rest() {
        // u_x = U cos(2π z/l): |Σ m v_x e^{ikz}|² = (N U/2)², the z-component wave none.
        let l = [10.0, 20.0];
        let n = 400;
        let x: Vec<[f64; 2]> = (0..n)
            .map(|k| [(k % 20) as f64 * 0.5, (k / 20) as f64])
            .collect();
        let u = 0.3;
        let v: Vec<[f64; 2]> = x
            .iter()
            .map(|p| [u * (2.0 * PI * p[1] / l[1]).cos(), 0.0])
            .collect();
        let m = vec![1.0; n];
        let e = shear_energy(&x, &v, &m, l);
        let want = (n as f64 * u / 2.0).powi(2) / (2.0 * n as f64);
        assert!((e - want).abs() < 1e-9 * want, "{e} vs {want}");
        let still = vec![[0.0, 0.0]; n];
        assert_eq!(shear_energy(&x, &still, &m, l), 0.0);
    }
}

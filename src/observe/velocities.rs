//! Velocity distributions per species (PHYSICS.md §10.3), at the schedule's instants.
//!
//! At each sample every disk's reduced speed `c = |v| / √(2T_s/m)` is binned, `T_s` the
//! species' temperature `⟨m v²⟩/2` at that instant (so a cooling gas gives its scaled
//! distribution). For a 2D Maxwellian the density of `c` is `2c e^{−c²}`
//! (`velocities.csv` gives it beside the measured one). The Sonine coefficient
//! `a2 = ⟨v⁴⟩/(2⟨v²⟩²) − 1` of each sample is averaged with its block SE.

use crate::core::engine::Observer;
use crate::core::persist::{CheckpointError, Persist, Reader, Writer};
use crate::core::seams::{Flight, velocity_at};
use crate::core::system::Particle;
use crate::observe::stats::{BlockAccumulator, MeanSe, mean_se};
use serde::Serialize;

/// One row of `velocities.csv`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct VelocityRow {
    /// Species name.
    pub species: String,
    /// Bin centre of the reduced speed `c = |v|/√(2T/m)`.
    pub c: f64,
    /// Density of `c` (integrates to 1 over all bins and beyond).
    pub f: f64,
    /// Its block SE.
    pub f_se: f64,
    /// The 2D Maxwellian's `2c e^{−c²}` at the bin centre.
    pub maxwell: f64,
}

/// Histograms of reduced speeds and the Sonine coefficient, per species.
#[derive(Clone, Debug)]
pub struct Velocities {
    bins: usize,
    c_max: f64,
    ns: usize,
    acc: BlockAccumulator,
    buf: Vec<f64>,
    a2: BlockAccumulator,
    /// Disks per species.
    counts: Vec<f64>,
}

impl Velocities {
    /// `bins` bins of the reduced speed over `[0, c_max)` for species of `counts` disks.
    pub fn new(bins: usize, c_max: f64, counts: Vec<usize>) -> Self {
        let ns = counts.len();
        Velocities {
            bins,
            c_max,
            ns,
            acc: BlockAccumulator::new(ns * bins, 16),
            buf: vec![0.0; ns * bins],
            a2: BlockAccumulator::new(ns, 16),
            counts: counts.iter().map(|&c| c as f64).collect(),
        }
    }

    /// The table, species by species (names in species order).
    pub fn table(&self, names: &[String]) -> Vec<VelocityRow> {
        let blocks = self.acc.blocks();
        let bs = self.acc.block_size().max(1) as f64;
        let dc = self.c_max / self.bins as f64;
        let mut rows = vec![];
        for (s, name) in names.iter().enumerate().take(self.ns) {
            let per = bs * self.counts[s] * dc;
            for k in 0..self.bins {
                let v: Vec<f64> = blocks.iter().map(|b| b[s * self.bins + k] / per).collect();
                let m = mean_se(&v);
                let c = (k as f64 + 0.5) * dc;
                rows.push(VelocityRow {
                    species: name.clone(),
                    c,
                    f: m.mean,
                    f_se: m.se,
                    maxwell: 2.0 * c * (-c * c).exp(),
                });
            }
        }
        rows
    }

    /// Per species the mean of the samples' `a2` with its block SE.
    pub fn a2(&self) -> Vec<MeanSe> {
        let blocks = self.a2.blocks();
        let bs = self.a2.block_size().max(1) as f64;
        (0..self.ns)
            .map(|s| mean_se(&blocks.iter().map(|b| b[s] / bs).collect::<Vec<_>>()))
            .collect()
    }

    /// Writes the blocks (for checkpoints).
    pub fn save(&self, w: &mut Writer) {
        w.tag(b"VEL1");
        w.u64(self.bins as u64);
        self.acc.save(w);
        self.a2.save(w);
    }

    /// Reads what [`Velocities::save`] wrote.
    ///
    /// # Errors
    /// A malformed checkpoint, or one with other bins.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"VEL1")?;
        let bins = r.u64()? as usize;
        if bins != self.bins {
            return Err(CheckpointError::Mismatch(format!(
                "velocity histograms of {bins} bins, the scene has {}",
                self.bins
            )));
        }
        self.acc.load(r)?;
        self.a2.load(r)
    }
}

impl Observer for Velocities {
    fn sample<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        // Per species Σ m v²/2, Σ v², Σ v⁴ and the count, then the reduced speeds.
        let ns = self.ns;
        let mut ke = vec![0.0; ns];
        let mut m2 = vec![0.0; ns];
        let mut m4 = vec![0.0; ns];
        let mut cnt = vec![0.0; ns];
        for q in p {
            let s = q.species as usize;
            let v = velocity_at(flight, q, t);
            let v2 = v[0] * v[0] + v[1] * v[1];
            ke[s] += 0.5 * q.mass * v2;
            m2[s] += v2;
            m4[s] += v2 * v2;
            cnt[s] += 1.0;
        }
        self.buf.iter_mut().for_each(|x| *x = 0.0);
        let dc = self.c_max / self.bins as f64;
        for q in p {
            let s = q.species as usize;
            let ts = ke[s] / cnt[s];
            let v = velocity_at(flight, q, t);
            let c = (0.5 * q.mass * (v[0] * v[0] + v[1] * v[1]) / ts).sqrt();
            let k = (c / dc) as usize;
            if k < self.bins {
                self.buf[s * self.bins + k] += 1.0;
            }
        }
        self.acc.push(&self.buf);
        let a2: Vec<f64> = (0..ns)
            .map(|s| {
                let (a, b) = (m2[s] / cnt[s], m4[s] / cnt[s]);
                b / (2.0 * a * a) - 1.0
            })
            .collect();
        self.a2.push(&a2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::seams::Ballistic;

    #[test]
    fn known_speeds_land_in_their_bins_and_a2_is_exact() {
        // Four disks of speeds 1, 1, 1, 3 (m = 1): T = (3·½ + 9/2)/4 = 1.5, so
        // c = |v|/√(2T) = |v|/√3: 0.577 (three) and 1.732 (one); a2 = ⟨v⁴⟩/(2⟨v²⟩²) − 1 =
        // (84/4)/(2·3²) − 1 = 1/6.
        let mk = |v: [f64; 2]| Particle {
            x: [0.0, 0.0],
            v,
            t: 0.0,
            radius: 0.5,
            count: 0,
            species: 0,
            mass: 1.0,
        };
        let p = vec![
            mk([1.0, 0.0]),
            mk([0.0, 1.0]),
            mk([-1.0, 0.0]),
            mk([0.0, 3.0]),
        ];
        let mut h = Velocities::new(20, 2.0, vec![4]);
        for _ in 0..32 {
            h.sample(&p, &Ballistic, 0.0);
        }
        let rows = h.table(&["d".into()]);
        let dc = 0.1;
        let at = |c: f64| rows[(c / dc) as usize].f * dc;
        assert!((at(1.0 / 3f64.sqrt()) - 0.75).abs() < 1e-12);
        assert!((at(3.0 / 3f64.sqrt()) - 0.25).abs() < 1e-12);
        let a2 = h.a2()[0];
        assert!((a2.mean - 1.0 / 6.0).abs() < 1e-12, "{a2:?}");
    }
}

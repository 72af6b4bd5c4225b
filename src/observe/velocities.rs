//! Velocity distributions per species (PHYSICS.md §10.3), at the schedule's instants.
//!
//! At each sample every disk's reduced speed `c = |v| / √(2T_s/m)` is binned, `T_s` the
//! species' temperature `⟨m v²⟩/2` at that instant (so a cooling gas gives its scaled
//! distribution). For a 2D Maxwellian the density of `c` is `2c e^{−c²}`
//! (`velocities.csv` gives it beside the measured one). The Sonine coefficient
//! `a2 = ⟨v⁴⟩/(2⟨v²⟩²) − 1` of each sample is averaged with its block SE.
//!
//! **Per slice** (`per_slice`): each disk's `c_g = |v|/√(2T_s(t)/m)` in the species'
//! instantaneous temperature is also binned by the profile slice of its height, over
//! `[0, 2 c_max)`. At the end each slice's histogram is rescaled to its own temperature:
//! `c = c_g √(T̄_s/T̄_slice)`, `f(c) = f_g(c_g) √(T̄_slice/T̄_s)`, with `T̄` the time
//! averages of the same samples (exact while the ratio `T_slice/T_s` is steady, as in a
//! driven steady state or a homogeneous cooling one). The slice's `a2` is
//! `⟨c_g⁴⟩/(2⟨c_g²⟩²) − 1` pooled over each block's samples.

use crate::core::engine::Observer;
use crate::core::persist::{CheckpointError, Persist, Reader, Writer};
use crate::core::seams::{Flight, velocity_at};
use crate::core::system::Particle;
use crate::observe::stats::{BlockAccumulator, MeanSe, mean_se};
use serde::Serialize;

/// One row of `velocities.csv`.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct VelocityRow {
    /// Species name.
    pub species: String,
    /// Profile slice (empty: the whole box).
    pub slice: Option<usize>,
    /// The slice's centre in the profiles' units `Z = z/z_unit` (empty: the whole box).
    pub z_paper: Option<f64>,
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
    slices: Option<Slices>,
}

/// The per-slice histograms and moments.
#[derive(Clone, Debug)]
struct Slices {
    n: usize,
    ly: f64,
    z_unit: f64,
    /// Per slice and species: `2·bins` bins of `c_g` over `[0, 2 c_max)`, then the count,
    /// `Σ c_g²`, `Σ c_g⁴` and `Σ m v²/2`, and per species `Σ m v²/2` over all disks.
    acc: BlockAccumulator,
    buf: Vec<f64>,
}

impl Slices {
    fn width(&self, bins: usize) -> usize {
        2 * bins + 4
    }
}

/// One slice's `a2` (`summary.json`'s `velocity_a2_by_slice`).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SliceA2 {
    /// Species name.
    pub species: String,
    /// Profile slice.
    pub slice: usize,
    /// `⟨c⁴⟩/(2⟨c²⟩²) − 1` with its block SE.
    pub a2: MeanSe,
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
            slices: None,
        }
    }

    /// Also per slice: `slices` slices over the height `ly`, centres reported in units of
    /// `z_unit`.
    pub fn with_slices(mut self, slices: usize, ly: f64, z_unit: f64) -> Self {
        let mut sl = Slices {
            n: slices,
            ly,
            z_unit,
            acc: BlockAccumulator::new(1, 16),
            buf: vec![],
        };
        let dim = slices * self.ns * sl.width(self.bins) + self.ns;
        sl.acc = BlockAccumulator::new(dim, 16);
        sl.buf = vec![0.0; dim];
        self.slices = Some(sl);
        self
    }

    /// The per-slice rows (empty without slices), slice by slice, species by species.
    fn slice_rows(&self, names: &[String]) -> Vec<VelocityRow> {
        let Some(sl) = &self.slices else {
            return vec![];
        };
        let (bins, ns) = (self.bins, self.ns);
        let wd = sl.width(bins);
        let blocks = sl.acc.blocks();
        let total: Vec<f64> = (0..sl.acc.dim())
            .map(|k| blocks.iter().map(|b| b[k]).sum::<f64>())
            .collect();
        let dc = self.c_max / bins as f64;
        let mut rows = vec![];
        for z in 0..sl.n {
            for (s, name) in names.iter().enumerate().take(ns) {
                let base = (z * ns + s) * wd;
                let count = total[base + 2 * bins];
                if count <= 0.0 {
                    continue;
                }
                // T̄_slice/T̄_s from the same samples: ⟨m v²/2⟩ per disk in the slice over
                // ⟨m v²/2⟩ per disk of the species.
                let ke_slice = total[base + 2 * bins + 3] / count;
                let samples = sl.acc.samples().max(1) as f64;
                let ke_all = total[sl.n * ns * wd + s] / (samples * self.counts[s]);
                let ratio = ke_slice / ke_all;
                let scale = ratio.sqrt();
                for k in 0..2 * bins {
                    let cg = (k as f64 + 0.5) * dc;
                    let c = cg / scale;
                    if c > self.c_max {
                        break;
                    }
                    let per_block: Vec<f64> = blocks
                        .iter()
                        .map(|b| {
                            let n = b[base + 2 * bins];
                            if n > 0.0 {
                                b[base + k] / (n * dc) * scale
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    let m = mean_se(&per_block);
                    rows.push(VelocityRow {
                        species: name.clone(),
                        slice: Some(z),
                        z_paper: Some((z as f64 + 0.5) * sl.ly / sl.n as f64 / sl.z_unit),
                        c,
                        f: m.mean,
                        f_se: m.se,
                        maxwell: 2.0 * c * (-c * c).exp(),
                    });
                }
            }
        }
        rows
    }

    /// Per slice and species the pooled `a2` (see the module docs); empty without slices.
    pub fn slice_a2(&self, names: &[String]) -> Vec<SliceA2> {
        let Some(sl) = &self.slices else {
            return vec![];
        };
        let (bins, ns) = (self.bins, self.ns);
        let wd = sl.width(bins);
        let mut out = vec![];
        for z in 0..sl.n {
            for (s, name) in names.iter().enumerate().take(ns) {
                let base = (z * ns + s) * wd + 2 * bins;
                let v: Vec<f64> = sl
                    .acc
                    .blocks()
                    .iter()
                    .filter(|b| b[base] > 0.0)
                    .map(|b| {
                        let (m2, m4) = (b[base + 1] / b[base], b[base + 2] / b[base]);
                        m4 / (2.0 * m2 * m2) - 1.0
                    })
                    .collect();
                out.push(SliceA2 {
                    species: name.clone(),
                    slice: z,
                    a2: mean_se(&v),
                });
            }
        }
        out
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
                    slice: None,
                    z_paper: None,
                    c,
                    f: m.mean,
                    f_se: m.se,
                    maxwell: 2.0 * c * (-c * c).exp(),
                });
            }
        }
        rows.extend(self.slice_rows(names));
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
        if let Some(sl) = &self.slices {
            sl.acc.save(w);
        }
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
        self.a2.load(r)?;
        if let Some(sl) = self.slices.as_mut() {
            sl.acc.load(r)?;
        }
        Ok(())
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
        if let Some(sl) = self.slices.as_mut() {
            let wd = sl.width(self.bins);
            let bins = self.bins;
            sl.buf.iter_mut().for_each(|x| *x = 0.0);
            for q in p {
                let s = q.species as usize;
                let ts = ke[s] / cnt[s];
                let v = velocity_at(flight, q, t);
                let e = 0.5 * q.mass * (v[0] * v[0] + v[1] * v[1]);
                let c2 = e / ts;
                let y = crate::core::seams::position_at(flight, q, t)[1];
                let z = ((crate::core::system::wrap(y, sl.ly) / sl.ly * sl.n as f64) as usize)
                    .min(sl.n - 1);
                let base = (z * ns + s) * wd;
                let k = (c2.sqrt() / dc) as usize;
                if k < 2 * bins {
                    sl.buf[base + k] += 1.0;
                }
                sl.buf[base + 2 * bins] += 1.0;
                sl.buf[base + 2 * bins + 1] += c2;
                sl.buf[base + 2 * bins + 2] += c2 * c2;
                sl.buf[base + 2 * bins + 3] += e;
            }
            let tail = sl.n * ns * wd;
            sl.buf[tail..tail + ns].copy_from_slice(&ke);
            sl.acc.push(&sl.buf);
        }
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

    /// A unit-mass disk of species 0 at height `y` with velocity `v`.
    fn disk(y: f64, v: [f64; 2]) -> Particle {
        Particle {
            x: [1.0, y],
            v,
            t: 0.0,
            radius: 0.5,
            count: 0,
            species: 0,
            mass: 1.0,
        }
    }

    #[test]
    fn known_speeds_land_in_their_bins_and_a2_is_exact() {
        // Four disks of speeds 1, 1, 1, 3 (m = 1): T = (3·½ + 9/2)/4 = 1.5, so
        // c = |v|/√(2T) = |v|/√3: 0.577 (three) and 1.732 (one); a2 = ⟨v⁴⟩/(2⟨v²⟩²) − 1 =
        // (84/4)/(2·3²) − 1 = 1/6.
        let mk = |v: [f64; 2]| disk(0.0, v);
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

    #[test]
    fn each_slice_is_scaled_to_its_own_temperature() {
        // Two disks at speed 1 in the lower slice (T = 1/2), two at speed 3 in the upper
        // (T = 9/2): in its own temperature every disk has c = |v|/√(2T_slice) = 1, so
        // each slice's density is one bin of mass 1 around c = 1, and its a2 is that of
        // a single speed, ⟨c⁴⟩/(2⟨c²⟩²) − 1 = −1/2.
        let mk = disk;
        let p = vec![
            mk(1.0, [1.0, 0.0]),
            mk(2.0, [0.0, -1.0]),
            mk(7.0, [3.0, 0.0]),
            mk(9.0, [0.0, 3.0]),
        ];
        let mut h = Velocities::new(20, 2.0, vec![4]).with_slices(2, 10.0, 1.0);
        for _ in 0..32 {
            h.sample(&p, &Ballistic, 0.0);
        }
        let names = ["d".to_string()];
        let rows = h.table(&names);
        for z in 0..2 {
            let sl: Vec<&VelocityRow> = rows.iter().filter(|r| r.slice == Some(z)).collect();
            assert_eq!(sl[0].z_paper, Some(2.5 + 5.0 * z as f64));
            let width = sl[1].c - sl[0].c;
            let peak = sl.iter().max_by(|a, b| a.f.total_cmp(&b.f)).unwrap();
            assert!((peak.c - 1.0).abs() < width, "slice {z}: {peak:?}");
            assert!((peak.f * width - 1.0).abs() < 1e-9, "slice {z}: {peak:?}");
            let total: f64 = sl.iter().map(|r| r.f * width).sum();
            assert!((total - 1.0).abs() < 1e-9);
        }
        for a in h.slice_a2(&names) {
            assert!((a.a2.mean + 0.5).abs() < 1e-12, "{a:?}");
        }
    }
}

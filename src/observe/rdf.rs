//! The radial distribution function per species pair (PHYSICS.md §10.2), sampled at the
//! schedule's instants (never at collisions: collision-sampled configurations are
//! biased toward contact).
//!
//! Pair `(a, b)`, `a ≤ b`: separations `r` from the contact distance `σ_i + σ_j` of each
//! pair of disks (so the first bin is full for every pair, also with a size
//! distribution) in bins of width `dr`, minimum image along the periodic axes;
//! `g_ab(r) = A ⟨n_ab(r)⟩ / (N_a N_b' · 2π r̄ dr)` with `n_ab` the ordered a–b pairs in the
//! shell and `N_b' = N_b − δ_ab`, `r̄` the shell's mean radius `σ + (k + ½) dr`. The contact
//! value `g(σ⁺)` is the least-squares quadratic through the first bins extrapolated to
//! contact, per block, so that its SE is the blocks' (the bias allowance: the difference
//! from a cubic through the same bins).

use crate::core::engine::Observer;
use crate::core::kinematics::round_half_away;
use crate::core::persist::Persist;
use crate::core::seams::{Flight, position_at};
use crate::core::system::{Particle, wrap};
use crate::observe::stats::{BlockAccumulator, MeanSe, extrapolation_weights, mean_se};
use serde::Serialize;

/// One row of `rdf.csv`.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct RdfRow {
    /// Species pair `a-b`.
    pub pair: String,
    /// Shell centre's distance beyond contact, `r − σ`, with σ the pair's contact
    /// distance (for a species of one size: `r = σ + r_minus_sigma`).
    pub r_minus_sigma: f64,
    /// `r` for the species' nominal radii.
    pub r: f64,
    /// `g(r)`.
    pub g: f64,
    /// Its block SE.
    pub g_se: f64,
}

/// The contact value of one pair, for `summary.json`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct RdfContact {
    /// Species pair `a-b`.
    pub pair: String,
    /// `g(σ⁺)` (quadratic through the first bins) with its block SE.
    pub contact: MeanSe,
    /// The cubic's value minus the quadratic's: the extrapolation's bias allowance.
    pub bias: f64,
}

/// Histograms of pair separations (see the module docs).
#[derive(Clone, Debug)]
pub struct Rdf {
    range: f64,
    dr: f64,
    bins: usize,
    l: [f64; 2],
    periodic: [bool; 2],
    counts: Vec<usize>,
    /// Nominal radius of each species (for the `r` column).
    radii: Vec<f64>,
    acc: BlockAccumulator,
    buf: Vec<f64>,
    /// Sample-time cell list: cells of side ≥ range + largest contact distance.
    cell_of: Vec<usize>,
    heads: Vec<usize>,
    next: Vec<usize>,
    /// Sheared box: the image row's offset `Δx` at the sample being taken (set by the
    /// caller through [`Rdf::set_image_offset`]); `None` in an unsheared box.
    sheared: Option<f64>,
}

/// Bins used for the contact extrapolation.
const CONTACT_BINS: usize = 8;

impl Rdf {
    /// Pairs up to `range` beyond contact in `bins` bins, in a box `l` periodic along
    /// the axes `periodic`, for species of `counts` disks and nominal `radii`.
    pub fn new(
        range: f64,
        bins: usize,
        l: [f64; 2],
        periodic: [bool; 2],
        counts: Vec<usize>,
        radii: Vec<f64>,
    ) -> Self {
        let ns = counts.len();
        let dim = ns * (ns + 1) / 2 * bins;
        Rdf {
            range,
            dr: range / bins as f64,
            bins,
            l,
            periodic,
            counts,
            radii,
            acc: BlockAccumulator::new(dim, 16),
            buf: vec![0.0; dim],
            cell_of: Vec::new(),
            heads: Vec::new(),
            next: Vec::new(),
            sheared: None,
        }
    }

    /// A sheared box (Lees–Edwards along z, flow along x): before each sample the caller
    /// gives the image row's offset `Δx(t)` with [`Rdf::set_image_offset`]; a pair seen `k`
    /// rows apart (`k = round(d_z/l_z)`) is then separated by `d − k (Δx, l_z)`, x taken
    /// to its nearest image (PHYSICS-SHEAR.md §1), and a disk in a boundary row of the
    /// sample's cells meets every cell of the opposite boundary row.
    pub fn sheared(mut self) -> Self {
        self.sheared = Some(0.0);
        self
    }

    /// The image row's offset `Δx` at the coming sample (sheared boxes only).
    pub fn set_image_offset(&mut self, dx: f64) {
        if let Some(o) = self.sheared.as_mut() {
            *o = dx;
        }
    }

    fn pair_index(&self, a: usize, b: usize) -> usize {
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        let ns = self.counts.len();
        a * ns - a * (a + 1) / 2 + b
    }

    /// The pair names and their indices, in order.
    fn pairs(&self, names: &[String]) -> Vec<(usize, usize, String)> {
        let ns = self.counts.len();
        let mut out = vec![];
        for a in 0..ns {
            for b in a..ns {
                out.push((a, b, format!("{}-{}", names[a], names[b])));
            }
        }
        out
    }

    /// Normalisation of bin `k` of pair `(a, b)` for one sample: `g = count × this`.
    fn norm(&self, a: usize, b: usize, k: usize) -> f64 {
        let sigma = self.radii[a] + self.radii[b];
        let rbar = sigma + (k as f64 + 0.5) * self.dr;
        let shell = 2.0 * std::f64::consts::PI * rbar * self.dr;
        let nb = if a == b {
            self.counts[b] as f64 - 1.0
        } else {
            self.counts[b] as f64
        };
        // Ordered a–b pairs: an unordered same-species pair counts twice.
        let ordered = if a == b { 2.0 } else { 1.0 };
        ordered * self.l[0] * self.l[1] / (self.counts[a] as f64 * nb * shell)
    }

    /// Samples taken (in complete blocks).
    pub fn samples(&self) -> usize {
        self.acc.samples()
    }

    /// The table: per pair and bin, `g` and its block SE.
    pub fn table(&self, names: &[String]) -> Vec<RdfRow> {
        let blocks = self.acc.blocks();
        let bs = self.acc.block_size().max(1) as f64;
        let mut rows = vec![];
        for (a, b, name) in self.pairs(names) {
            let base = self.pair_index(a, b) * self.bins;
            for k in 0..self.bins {
                let v: Vec<f64> = blocks
                    .iter()
                    .map(|bl| bl[base + k] / bs * self.norm(a, b, k))
                    .collect();
                let m = mean_se(&v);
                let x = (k as f64 + 0.5) * self.dr;
                rows.push(RdfRow {
                    pair: name.clone(),
                    r_minus_sigma: x,
                    r: self.radii[a] + self.radii[b] + x,
                    g: m.mean,
                    g_se: m.se,
                });
            }
        }
        rows
    }

    /// The contact values `g(σ⁺)` per pair (module docs).
    pub fn contacts(&self, names: &[String]) -> Vec<RdfContact> {
        let blocks = self.acc.blocks();
        let bs = self.acc.block_size().max(1) as f64;
        let nb = CONTACT_BINS.min(self.bins);
        let x: Vec<f64> = (0..nb).map(|k| (k as f64 + 0.5) * self.dr).collect();
        let w2 = extrapolation_weights(&x, 0.0, 2.min(nb.saturating_sub(1)));
        let w3 = extrapolation_weights(&x, 0.0, 3.min(nb.saturating_sub(1)));
        self.pairs(names)
            .into_iter()
            .map(|(a, b, name)| {
                let base = self.pair_index(a, b) * self.bins;
                let g = |bl: &Vec<f64>, k: usize| bl[base + k] / bs * self.norm(a, b, k);
                let per_block = |w: &[f64]| -> Vec<f64> {
                    blocks
                        .iter()
                        .map(|bl| (0..nb).map(|k| w[k] * g(bl, k)).sum())
                        .collect()
                };
                let c2 = mean_se(&per_block(&w2));
                let c3 = mean_se(&per_block(&w3));
                RdfContact {
                    pair: name,
                    contact: c2,
                    bias: c3.mean - c2.mean,
                }
            })
            .collect()
    }

    fn histogram<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        self.buf.iter_mut().for_each(|x| *x = 0.0);
        let rmax = p.iter().map(|q| q.radius).fold(0.0, f64::max);
        let reach = self.range + 2.0 * rmax;
        let grid = [0, 1].map(|k| ((self.l[k] / reach).floor() as usize).clamp(1, 1 << 12));
        let pos: Vec<[f64; 2]> = p
            .iter()
            .map(|q| {
                let x = position_at(flight, q, t);
                [wrap(x[0], self.l[0]), wrap(x[1], self.l[1])]
            })
            .collect();
        let ncell = grid[0] * grid[1];
        self.heads.clear();
        self.heads.resize(ncell, usize::MAX);
        self.next.clear();
        self.next.resize(p.len(), usize::MAX);
        self.cell_of.clear();
        for (i, x) in pos.iter().enumerate() {
            let cx = ((x[0] / self.l[0] * grid[0] as f64) as usize).min(grid[0] - 1);
            let cz = ((x[1] / self.l[1] * grid[1] as f64) as usize).min(grid[1] - 1);
            let c = cz * grid[0] + cx;
            self.cell_of.push(c);
            self.next[i] = self.heads[c];
            self.heads[c] = i;
        }
        // Neighbour cells along each axis: the cell and the two beside it (wrapped
        // along a periodic axis, cut at a wall), or every cell when there are fewer than
        // three (at most two then); each listed once.
        let periodic = self.periodic;
        let around = |k: usize| -> Vec<([usize; 3], usize)> {
            let g = grid[k];
            (0..g)
                .map(|c| {
                    if g < 3 {
                        return ([0, 1, 0], g);
                    }
                    let mut v = [c, 0, 0];
                    let mut n = 1;
                    if c > 0 {
                        v[n] = c - 1;
                        n += 1;
                    } else if periodic[k] {
                        v[n] = g - 1;
                        n += 1;
                    }
                    if c + 1 < g {
                        v[n] = c + 1;
                        n += 1;
                    } else if periodic[k] {
                        v[n] = 0;
                        n += 1;
                    }
                    (v, n)
                })
                .collect()
        };
        let (ax, az) = (around(0), around(1));
        let every_x: Vec<usize> = (0..grid[0]).collect();
        for i in 0..p.len() {
            let c = self.cell_of[i];
            let cz = c / grid[0];
            let (zs, nzs) = az[cz];
            let (xs, nxs) = ax[c % grid[0]];
            for &nz in &zs[..nzs] {
                // Across the sliding plane the x-neighbours are shifted by Δx: scan the
                // whole row there.
                let across = self.sheared.is_some() && (grid[1] < 3 || nz.abs_diff(cz) > 1);
                let row: &[usize] = if across { &every_x } else { &xs[..nxs] };
                for &nx in row {
                    let mut j = self.heads[nz * grid[0] + nx];
                    while j != usize::MAX {
                        if j > i {
                            self.add_pair(p, &pos, i, j);
                        }
                        j = self.next[j];
                    }
                }
            }
        }
        self.acc.push(&self.buf);
    }

    #[inline]
    fn add_pair(&mut self, p: &[Particle], pos: &[[f64; 2]], i: usize, j: usize) {
        let mut d = [pos[i][0] - pos[j][0], pos[i][1] - pos[j][1]];
        if let Some(dx) = self.sheared {
            let k = round_half_away(d[1] / self.l[1]);
            d[1] -= k * self.l[1];
            d[0] -= k * dx;
        }
        for (k, dk) in d.iter_mut().enumerate() {
            if self.periodic[k] {
                *dk -= self.l[k] * round_half_away(*dk / self.l[k]);
            }
        }
        let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let x = r - (p[i].radius + p[j].radius);
        if x < 0.0 || x >= self.range {
            return;
        }
        let k = ((x / self.dr) as usize).min(self.bins - 1);
        let idx = self.pair_index(p[i].species as usize, p[j].species as usize);
        self.buf[idx * self.bins + k] += 1.0;
    }
}

impl Rdf {
    /// Writes the histogram blocks (for checkpoints).
    pub fn save(&self, w: &mut crate::core::persist::Writer) {
        w.tag(b"RDF1");
        w.u64(self.bins as u64);
        self.acc.save(w);
    }

    /// Reads what [`Rdf::save`] wrote.
    ///
    /// # Errors
    /// A malformed checkpoint, or one with other bins.
    pub fn load(
        &mut self,
        r: &mut crate::core::persist::Reader,
    ) -> Result<(), crate::core::persist::CheckpointError> {
        r.tag(b"RDF1")?;
        let bins = r.u64()? as usize;
        if bins != self.bins {
            return Err(crate::core::persist::CheckpointError::Mismatch(format!(
                "an rdf of {bins} bins, the scene has {}",
                self.bins
            )));
        }
        self.acc.load(r)
    }
}

impl Observer for Rdf {
    fn sample<F: Flight>(&mut self, p: &[Particle], flight: &F, t: f64) {
        self.histogram(p, flight, t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::seams::Ballistic;

    fn disk(x: [f64; 2], species: u32) -> Particle {
        Particle {
            x,
            v: [0.0, 0.0],
            t: 0.0,
            radius: 0.5,
            count: 0,
            species,
            mass: 1.0,
        }
    }

    #[test]
    fn two_disks_at_a_known_distance_across_the_boundary() {
        // Centres 1.35 apart through the periodic edge: r − σ = 0.35, the middle of bin 3
        // of width 0.1.
        let p = vec![disk([0.2, 5.0], 0), disk([8.85, 5.0], 0)];
        let mut g = Rdf::new(1.0, 10, [10.0, 10.0], [true, true], vec![2], vec![0.5]);
        for _ in 0..16 {
            g.sample(&p, &Ballistic, 0.0);
        }
        let rows = g.table(&["d".into()]);
        let hit: Vec<usize> = (0..10).filter(|&k| rows[k].g > 0.0).collect();
        assert_eq!(hit, vec![3]);
        // One unordered pair of N = 2: g = 2·A/(N(N − 1)·2π r̄ dr).
        let want = 2.0 * 100.0 / (2.0 * 2.0 * std::f64::consts::PI * 1.35 * 0.1);
        assert!(
            (rows[3].g - want).abs() < 1e-9 * want,
            "{} vs {want}",
            rows[3].g
        );
        // Without the periodic image along x they are 8.65 apart: no pair in range.
        let mut h = Rdf::new(1.0, 10, [10.0, 10.0], [false, true], vec![2], vec![0.5]);
        h.sample(&p, &Ballistic, 0.0);
        assert!(h.buf.iter().all(|&c| c == 0.0));
    }

    #[test]
    fn a_mixture_pair_is_counted_once_per_ordered_direction() {
        let p = vec![disk([1.0, 1.0], 0), disk([2.2, 1.0], 1)];
        let mut g = Rdf::new(
            1.0,
            10,
            [10.0, 10.0],
            [true, true],
            vec![1, 1],
            vec![0.5, 0.5],
        );
        g.sample(&p, &Ballistic, 0.0);
        // Pairs 0-0, 0-1, 1-1: only 0-1 at r − σ = 0.2.
        let i = g.pair_index(0, 1);
        assert_eq!(g.buf[i * 10 + 2], 1.0);
        assert_eq!(g.buf.iter().sum::<f64>(), 1.0);
    }

    #[test]
    fn a_sheared_histogram_counts_every_pair_through_the_sliding_images() {
        // 300 disks placed at random (overlaps allowed: only distances matter) in a
        // 24 × 18 box, the image row shifted by Δx: the cell scan against every pair
        // over the 3 × 3 sheared images, bin by bin.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let l = [24.0, 18.0];
        let p: Vec<Particle> = (0..300)
            .map(|_| disk([rng.random::<f64>() * l[0], rng.random::<f64>() * l[1]], 0))
            .collect();
        for dx in [0.0, 3.7, 11.95, 23.2] {
            let mut g = Rdf::new(2.0, 20, l, [true, true], vec![300], vec![0.5]).sheared();
            g.set_image_offset(dx);
            g.histogram(&p, &Ballistic, 0.0);
            let mut want = vec![0.0; 20];
            for i in 0..p.len() {
                for j in i + 1..p.len() {
                    let mut best = f64::INFINITY;
                    for s in [-1.0, 0.0, 1.0] {
                        for kx in [-2.0, -1.0, 0.0, 1.0, 2.0] {
                            let d = [
                                p[i].x[0] - p[j].x[0] - s * dx - kx * l[0],
                                p[i].x[1] - p[j].x[1] - s * l[1],
                            ];
                            best = best.min(d[0].hypot(d[1]));
                        }
                    }
                    let x = best - 1.0;
                    if (0.0..2.0).contains(&x) {
                        want[((x / 0.1) as usize).min(19)] += 1.0;
                    }
                }
            }
            assert!(want.iter().sum::<f64>() > 100.0);
            assert_eq!(g.buf, want, "Δx = {dx}");
            // The unsheared scan misses or misplaces the pairs across the plane.
            if dx > 0.0 {
                let mut h = Rdf::new(2.0, 20, l, [true, true], vec![300], vec![0.5]);
                h.histogram(&p, &Ballistic, 0.0);
                assert_ne!(h.buf, want, "Δx = {dx}");
            }
        }
    }
}

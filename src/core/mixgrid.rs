//! Cells for a mixture: each pair looked up on a grid sized by its own contact distance.
//!
//! One grid sized by the largest contact distance (the paper's mixture: `σ_LL = 4a`) makes
//! a small disk scan an area four times what it can reach in a small–small contact, and
//! most disks are small. Here the particles are split by radius at `split`:
//!
//! * the *fine* grid (the engine's own [`Cells`]) holds the small ones, cells no smaller
//!   than the small–small contact distance `2·split`;
//! * two *coarse* grids, `k` fine cells to a coarse cell along each axis (so that every
//!   coarse boundary is a fine one), no smaller than the largest contact distance: one
//!   holds the small particles again, one the large.
//!
//! A small particle scans the fine 3×3 block (its small partners) and the large grid's
//! 3×3 coarse block (its large partners); a large one scans both coarse grids' 3×3
//! blocks. Each pair is therefore in range under one rule that both of its particles
//! apply, which is what the one-event-per-particle scheme needs: small–small pairs by
//! fine neighbourhood, pairs with a large particle by coarse neighbourhood. A small
//! particle's crossing events are on the fine grid; where it crosses a coarse boundary
//! too it also moves in the coarse small grid and scans the newly entered coarse row of
//! large particles. A large particle crosses on the coarse grid only. The physical events
//! are those of the one-grid engine (the candidate sets differ only by pairs that cannot
//! meet before a crossing re-examines them); cell crossings and stale events are counted
//! differently.

use crate::core::cells::{Cells, Neighbourhood};

/// The coarse half of a mixture's two-level grid (the fine half is the engine's grid), in
/// `D` dimensions (2 unless named; [`plan`] builds it for disks only, so spheres keep one
/// grid).
#[derive(Clone, Debug)]
pub struct MixGrid<const D: usize = 2> {
    /// Particles of radius above this are large.
    pub split: f64,
    /// Fine cells per coarse cell along each axis.
    pub k: usize,
    /// Coarse grid of the small particles.
    small: Cells<D>,
    /// Coarse grid of the large particles.
    large: Cells<D>,
    /// Per axis, each fine coordinate's coarse coordinate times the coarse stride along
    /// that axis (the coarse column of a fine column, the coarse row times the coarse
    /// columns of a fine row, …): a fine cell's coarse cell without a division.
    maps: [Vec<u32>; D],
}

/// A mixture's two-level grid : pairs with a large particle are
/// looked up on the coarse cells, small–small pairs on the fine ones.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CoarseCells {
    /// Coarse cells per direction.
    pub cells: [usize; 2],
    /// Fine cells per coarse cell along each axis.
    pub fine_per_coarse: usize,
    /// Particles of radius above this are large.
    pub split_radius: f64,
}

/// Which cells a scene's engine uses (`run.grid`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GridChoice {
    /// Two levels where the estimate says they pay ([`MIX_GAIN`]), else one grid.
    #[default]
    Auto,
    /// One grid sized by the largest contact distance.
    One,
    /// Two levels wherever a split of the radii leaves at least two fine cells to a coarse
    /// one (else one grid): for measuring what the choice of `Auto` is worth.
    Two,
}

/// The grids [`plan`] chose: the fine one and, for a mixture that gains from it, the
/// coarse ones.
pub struct Grids<const D: usize = 2> {
    /// The engine's grid: all particles, or the small ones of a two-level grid.
    pub fine: Cells<D>,
    /// The coarse grids of a two-level grid.
    pub mix: Option<MixGrid<D>>,
}

/// Estimated particles scanned per prediction with a two-level grid, as a fraction of
/// those with one grid, at or below which the two-level grid is used. The estimate leaves
/// out what two levels add (twice the cells per scan, `k` times the crossings of the small
/// particles), so the threshold is measured (REPORT.md, "A two-level grid for mixtures";
/// `benches/grids.sh`): 1176 disks of radius 1 with large ones of radius q covering the
/// area the paper's 120 cover, ν ≈ 0.2, elastic, ran on two levels against one ×0.86 at
/// q = 2 (estimate 0.38), ×0.91 and ×1.08 in two runs at q = 3 (0.19), ×1.07 at 3.5
/// (0.17), ×1.18 at 4 (0.11), ×1.63 at 5 (0.07), ×1.95 at 6 (0.05), ×4.4 at 10 (0.017).
/// Set between 3 and 4 after the first runs, then tried on 3.5 and 5: the paper's mixture
/// keeps one grid, and up to about 7 % is left where the two are close. Radii spread
/// uniformly over [0.7, 1.512] leave too few particles small enough for two fine cells to
/// a coarse one, and keep one grid too.
pub const MIX_GAIN: f64 = 0.15;

/// The cells for particles of `radii` in a box `l`: one grid sized by the largest contact
/// distance (at most `3n` cells), or, where the estimate of [`MIX_GAIN`] says it pays, a
/// two-level grid split at one of the radii (disks only: spheres take one grid).
pub fn plan<const D: usize>(l: [f64; D], radii: &[f64]) -> Grids<D> {
    plan_with(l, radii, GridChoice::Auto)
}

/// [`plan`] as `choice` asks.
pub fn plan_with<const D: usize>(l: [f64; D], radii: &[f64], choice: GridChoice) -> Grids<D> {
    let one = plan_one(l, radii);
    if D != 2 {
        return one;
    }
    let gain = match choice {
        GridChoice::One => return one,
        GridChoice::Auto => MIX_GAIN,
        GridChoice::Two => f64::INFINITY,
    };
    match choose(l, radii, one.fine.nc, gain) {
        None => one,
        Some(c) => build(l, radii, one.fine.nc, c),
    }
}

/// One grid sized by the largest contact distance, at most `3n` cells.
pub fn plan_one<const D: usize>(l: [f64; D], radii: &[f64]) -> Grids<D> {
    let n = radii.len();
    let rmax = radii.iter().copied().fold(0.0, f64::max);
    let rmin = radii.iter().copied().fold(f64::INFINITY, f64::min);
    Grids {
        fine: Cells::new(l, 2.0 * rmax, rmin, n, 3 * n),
        mix: None,
    }
}

/// The chosen split: radius and fine cells per coarse cell.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Choice {
    split: f64,
    k: usize,
}

/// The split among the distinct radii (up to 32 quantiles of them) with the fewest
/// estimated particles scanned per prediction, if that is at most `gain` times one grid's.
///
/// Estimate: densities `n_S`, `n_L` of the two classes, number fractions `f_S`, `f_L`,
/// fine side `w_f`, coarse `w_c`; a small particle scans `9 (n_S w_f² + n_L w_c²)`, a
/// large one `9 n w_c²`, against `9 n w_c²` with one grid.
/// Disks only (the first two axes).
fn choose<const D: usize>(l: [f64; D], radii: &[f64], nc: [usize; D], gain: f64) -> Option<Choice> {
    let n = radii.len();
    if n < 2 {
        return None;
    }
    let mut sorted: Vec<f64> = radii.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    if sorted.len() < 2 {
        return None;
    }
    let cand: Vec<f64> = if sorted.len() <= 33 {
        sorted[..sorted.len() - 1].to_vec()
    } else {
        (1..=32)
            .map(|q| sorted[q * (sorted.len() - 1) / 33])
            .collect()
    };
    let area = l[0] * l[1];
    let wc = [l[0] / nc[0] as f64, l[1] / nc[1] as f64];
    let cells = (nc[0] * nc[1]) as f64;
    let dens = n as f64 / area;
    let one = dens * 9.0 * wc[0] * wc[1];
    let mut best: Option<(f64, Choice)> = None;
    for &s in &cand {
        // The fine side must hold the small–small contact distance with the grid's margin.
        let side = 2.0 * s * (1.0 + 1e-9);
        let k_fit = (wc[0] / side).floor().min((wc[1] / side).floor());
        // Memory stays O(N): at most 12 fine cells per particle.
        let k_mem = (12.0 * n as f64 / cells).sqrt().floor();
        let k = k_fit.min(k_mem);
        if k.is_nan() || k < 2.0 {
            continue;
        }
        let ns = radii.iter().filter(|&&r| r <= s).count();
        let nl = n - ns;
        if ns == 0 || nl == 0 {
            continue;
        }
        let (fs, fl) = (ns as f64 / n as f64, nl as f64 / n as f64);
        let (ds, dl) = (ns as f64 / area, nl as f64 / area);
        let wf2 = wc[0] * wc[1] / (k * k);
        let est = fs * 9.0 * (ds * wf2 + dl * wc[0] * wc[1]) + fl * one;
        let c = Choice {
            split: s,
            k: k as usize,
        };
        if best.is_none_or(|(e, _)| est < e) {
            best = Some((est, c));
        }
    }
    best.filter(|(e, _)| *e <= gain * one).map(|(_, c)| c)
}

fn build<const D: usize>(l: [f64; D], radii: &[f64], nc: [usize; D], c: Choice) -> Grids<D> {
    let small_r = radii.iter().copied().filter(|&r| r <= c.split);
    let large_r = radii.iter().copied().filter(|&r| r > c.split);
    let ns = small_r.clone().count();
    let nl = large_r.clone().count();
    let rmin_s = small_r.fold(f64::INFINITY, f64::min);
    let rmin_l = large_r.fold(f64::INFINITY, f64::min);
    let nf: [usize; D] = std::array::from_fn(|a| c.k * nc[a]);
    let fine = Cells::with_nc(l, nf, rmin_s, ns);
    let maps = std::array::from_fn(|a| {
        let stride: usize = nc[..a].iter().product();
        (0..nf[a]).map(|x| ((x / c.k) * stride) as u32).collect()
    });
    Grids {
        fine,
        mix: Some(MixGrid {
            split: c.split,
            k: c.k,
            small: Cells::with_nc(l, nc, rmin_s, ns),
            large: Cells::with_nc(l, nc, rmin_l, nl),
            maps,
        }),
    }
}

impl<const D: usize> MixGrid<D>
where
    Cells<D>: Neighbourhood,
{
    /// Whether a particle of this radius is in the large class.
    #[inline(always)]
    pub fn is_large(&self, radius: f64) -> bool {
        radius > self.split
    }

    /// The coarse cell holding fine cell `c`.
    #[inline(always)]
    pub fn coarse_of(&self, fine: &Cells<D>, c: usize) -> usize {
        let k = fine.coords(c);
        let mut cc = self.maps[D - 1][k[D - 1]];
        for a in (0..D - 1).rev() {
            cc += self.maps[a][k[a]];
        }
        cc as usize
    }

    /// The grid on which a particle of this radius has its cell and crosses.
    #[inline(always)]
    pub fn home<'a>(&'a self, fine: &'a Cells<D>, radius: f64) -> &'a Cells<D> {
        if self.is_large(radius) {
            &self.large
        } else {
            fine
        }
    }

    /// The coarse grid (same for both classes: the large one's cells).
    pub fn coarse(&self) -> &Cells<D> {
        &self.large
    }

    /// Enters particle `i` in its home cell `c` (and a small one in its coarse cell).
    #[inline(always)]
    pub fn insert(&mut self, fine: &mut Cells<D>, i: usize, radius: f64, c: usize) {
        if self.is_large(radius) {
            self.large.insert(i, c);
        } else {
            fine.insert(i, c);
            self.small.insert(i, self.coarse_of(fine, c));
        }
    }

    /// Removes particle `i` from its home cell `c` (and a small one from its coarse cell).
    #[inline(always)]
    pub fn remove(&mut self, fine: &mut Cells<D>, i: usize, radius: f64, c: usize) {
        if self.is_large(radius) {
            self.large.remove(i, c);
        } else {
            fine.remove(i, c);
            self.small.remove(i, self.coarse_of(fine, c));
        }
    }

    /// Moves particle `i` from home cell `from` to `to` (a crossing): for a small particle
    /// the coarse cell changes only where a coarse boundary is crossed.
    #[inline(never)]
    pub fn cross(&mut self, fine: &mut Cells<D>, i: usize, radius: f64, from: usize, to: usize) {
        if self.is_large(radius) {
            self.large.remove(i, from);
            self.large.insert(i, to);
        } else {
            fine.remove(i, from);
            fine.insert(i, to);
            let (a, b) = (self.coarse_of(fine, from), self.coarse_of(fine, to));
            if a != b {
                self.small.remove(i, a);
                self.small.insert(i, b);
            }
        }
    }

    /// Writes every particle a particle of this radius in home cell `c` can meet to the
    /// front of `out` (see [`Cells::gather`]); returns how many.
    #[inline(always)]
    pub fn gather_full(&self, fine: &Cells<D>, radius: f64, c: usize, out: &mut Vec<u32>) -> usize {
        if self.is_large(radius) {
            let k = self.small.gather(self.small.block(c).as_ref(), out);
            self.large.gather_at(self.large.block(c).as_ref(), out, k)
        } else {
            let k = fine.gather(fine.block(c).as_ref(), out);
            let cc = self.coarse_of(fine, c);
            self.large.gather_at(self.large.block(cc).as_ref(), out, k)
        }
    }

    /// Writes the particles newly in range of a particle of this radius that crossed from
    /// home cell `from` into `to` along `axis` in direction `dir`; returns how many.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn gather_row(
        &self,
        fine: &Cells<D>,
        radius: f64,
        from: usize,
        to: usize,
        axis: u8,
        dir: i8,
        out: &mut Vec<u32>,
    ) -> usize {
        if self.is_large(radius) {
            let k = self
                .small
                .gather(self.small.entered(to, axis, dir).as_ref(), out);
            self.large
                .gather_at(self.large.entered(to, axis, dir).as_ref(), out, k)
        } else {
            let k = fine.gather(fine.entered(to, axis, dir).as_ref(), out);
            let (a, b) = (self.coarse_of(fine, from), self.coarse_of(fine, to));
            if a == b {
                k
            } else {
                self.large
                    .gather_at(self.large.entered(b, axis, dir).as_ref(), out, k)
            }
        }
    }

    /// Starts loading the cells [`MixGrid::gather_full`] reads.
    #[inline(never)]
    pub fn prefetch_full(&self, fine: &Cells<D>, radius: f64, c: usize) {
        if self.is_large(radius) {
            self.small.prefetch(self.small.block(c).as_ref());
            self.large.prefetch(self.large.block(c).as_ref());
        } else {
            fine.prefetch(fine.block(c).as_ref());
            let cc = self.coarse_of(fine, c);
            self.large.prefetch(self.large.block(cc).as_ref());
        }
    }

    /// Starts loading the cells [`MixGrid::gather_row`] reads.
    #[inline(never)]
    pub fn prefetch_row(&self, fine: &Cells<D>, radius: f64, to: usize, axis: u8, dir: i8) {
        if self.is_large(radius) {
            self.small
                .prefetch(self.small.entered(to, axis, dir).as_ref());
            self.large
                .prefetch(self.large.entered(to, axis, dir).as_ref());
        } else {
            fine.prefetch(fine.entered(to, axis, dir).as_ref());
        }
    }

    /// The coarse grid, for summaries.
    pub fn describe(&self) -> CoarseCells {
        CoarseCells {
            cells: [self.large.nc[0], self.large.nc[1]],
            fine_per_coarse: self.k,
            split_radius: self.split,
        }
    }

    /// Bytes used by the coarse grids.
    pub fn bytes(&self) -> usize {
        self.small.bytes() + self.large.bytes() + 4 * self.maps.iter().map(Vec::len).sum::<usize>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_radii() -> Vec<f64> {
        let mut r = vec![1.0; 1176];
        r.extend(std::iter::repeat_n(2.0, 120));
        r
    }

    #[test]
    fn which_radii_get_two_levels() {
        // The paper's mixture: a split at radius 1 with two fine cells to a coarse one,
        // where asked for; by estimate (0.38 of one grid's scans) it keeps one grid.
        let g = plan_with([160.0, 160.0], &paper_radii(), GridChoice::Two);
        let m = g.mix.expect("the paper's mixture can be split");
        assert_eq!((m.split, m.k), (1.0, 2));
        assert_eq!(m.coarse().nc, [39, 39]);
        assert_eq!(g.fine.nc, [78, 78]);
        assert!(g.fine.w[0] >= 2.0 && m.coarse().w[0] >= 4.0);
        assert!(plan([160.0, 160.0], &paper_radii()).mix.is_none());
        // Size ratio 4 (30 large disks: the same area): two levels by estimate (0.11).
        let mut r4 = vec![1.0; 1176];
        r4.extend(std::iter::repeat_n(4.0, 30));
        let m = plan([160.0, 160.0], &r4)
            .mix
            .expect("size ratio 4 is split");
        assert_eq!((m.split, m.k, m.coarse().nc), (1.0, 4, [19, 19]));
        assert!(
            plan_with([160.0, 160.0], &r4, GridChoice::One)
                .mix
                .is_none()
        );
        // Equal disks cannot be split; a narrow size distribution gains nothing.
        assert!(
            plan_with([160.0, 160.0], &vec![1.0; 1296], GridChoice::Two)
                .mix
                .is_none()
        );
        let spread: Vec<f64> = (0..1296).map(|i| 0.7 + 0.812 * i as f64 / 1295.0).collect();
        assert!(plan([160.0, 160.0], &spread).mix.is_none());
    }

    #[test]
    fn coarse_cells_are_blocks_of_fine_ones() {
        let g = plan_with([160.0, 120.0], &paper_radii(), GridChoice::Two);
        let m = g.mix.unwrap();
        let (f, c) = (&g.fine, m.coarse());
        for cell in 0..f.len() {
            let (x, y) = f.split(cell);
            let cc = m.coarse_of(f, cell);
            assert_eq!(cc, (y / m.k) * c.nc[0] + x / m.k);
            // The fine cell lies inside its coarse cell (up to round-off).
            for (axis, k) in [(0, x), (1, y)] {
                let (lo, hi) = f.bounds(axis, k);
                let (clo, chi) = c.bounds(axis, [cc % c.nc[0], cc / c.nc[0]][axis]);
                assert!(lo >= clo - 1e-12 && hi <= chi + 1e-12);
            }
        }
    }
}

//! Linked cells: a grid of at least 4 cells per direction (4×4 for disks, 4×4×4 for
//! spheres), no smaller than the largest contact distance, each a fixed-capacity array of particle indices (swap-remove), stored as one
//! block `[count, member, member, …]`: a cell's count and its members share a cache line,
//! and a row of three neighbouring cells is one contiguous span. A bitmap of the occupied
//! cells (one bit a cell: it stays in the caches even at 10⁶ disks) lets a scan skip the
//! empty ones without touching their blocks: at the usual third of a disk per cell, most
//! are empty.

/// Slots copied per cell by [`Cells::gather`] in one fixed-size step.
pub const GATHER: usize = 8;

/// The cell grid in `D` dimensions (2 unless named); cell `c` has coordinates
/// `c = c_x + n_x (c_y + n_y c_z)`, the first axis fastest.
#[derive(Clone, Debug)]
pub struct Cells<const D: usize = 2> {
    /// Cells per direction.
    pub nc: [usize; D],
    /// Cell side per direction.
    pub w: [f64; D],
    /// Box sides.
    pub l: [f64; D],
    cap: usize,
    /// `⌈2⁶⁴ / nc[0]⌉`, for [`Cells::split`].
    inv_nx: u64,
    /// `⌈2⁶⁴ / (nc[0] nc[1])⌉`, for [`Cells::coords`] in 3D (unused in 2D).
    inv_nxy: u64,
    /// Cell `c` is the block `blocks[c·(cap + 1) ..][.. cap + 1]`: its count, then its
    /// members.
    blocks: Vec<u32>,
    /// Bit `c` set: cell `c` has members.
    occupied: Vec<u64>,
    ncell: usize,
}

impl<const D: usize> Cells<D> {
    /// A grid for a box `l`, contact distances up to `sigma_max`, smallest radius `rmin`,
    /// with at most about `max_cells` cells (but at least 4 per direction).
    pub fn new(l: [f64; D], sigma_max: f64, rmin: f64, n: usize, max_cells: usize) -> Self {
        // A tiny margin keeps two disks in contact in neighbouring cells even when a
        // position is off by round-off.
        let side = sigma_max * (1.0 + 1e-9);
        // At least 4 cells per direction: with 3, every cell neighbours every other, and
        // two particles could change their minimum image without ever entering each
        // other's neighbourhood, so no scan would re-examine them (a missed collision
        // found by the degenerate-state test).
        let mut nc: [usize; D] = std::array::from_fn(|k| ((l[k] / side).floor() as usize).max(4));
        let least = 4usize.pow(D as u32);
        // Too many cells: the longest side (the first of equal ones) loses a sixteenth.
        while nc.iter().product::<usize>() > max_cells.max(least) && nc.iter().any(|&k| k > 4) {
            let mut a = 0;
            for k in 1..D {
                if nc[k] > nc[a] {
                    a = k;
                }
            }
            nc[a] -= (nc[a] / 16).max(1);
            nc[a] = nc[a].max(4);
        }
        Self::with_nc(l, nc, rmin, n)
    }

    /// A grid of exactly `nc` cells per direction for `n` particles of smallest radius
    /// `rmin` (the caller makes the cells no smaller than the contact distances they serve,
    /// and at least 4 per direction).
    pub fn with_nc(l: [f64; D], nc: [usize; D], rmin: f64, n: usize) -> Self {
        debug_assert!(nc.iter().all(|&k| k >= 4));
        let w: [f64; D] = std::array::from_fn(|k| l[k] / nc[k] as f64);
        // Area (volume) bound on the disks (spheres) whose centres fit in a cell.
        let mut reach = w[0] + 2.0 * rmin;
        let mut ball = if D == 3 {
            4.0 / 3.0 * std::f64::consts::PI
        } else {
            std::f64::consts::PI
        };
        for wk in &w[1..] {
            reach *= wk + 2.0 * rmin;
        }
        for _ in 0..D {
            ball *= rmin;
        }
        let cap = (reach / ball).floor() as usize + 2;
        let ncell: usize = nc.iter().product();
        // Start from the typical occupancy (mean plus four standard deviations of a
        // Poisson count, at least 4) rather than the close-packing bound: the member
        // array is most of the grid's memory. A fuller cell doubles every cell's capacity
        // (`grow`), up to the area bound.
        let mean = n as f64 / ncell as f64;
        let typical = (mean + 4.0 * mean.sqrt() + 2.0).ceil() as usize;
        let cap = cap.min(typical.max(4)).min(n.max(1));
        Cells {
            nc,
            w,
            l,
            cap,
            inv_nx: (u64::MAX / nc[0] as u64) + 1,
            inv_nxy: (u64::MAX / (nc[0] * nc[1]) as u64) + 1,
            blocks: empty_blocks(ncell, cap),
            occupied: crate::core::mem::filled(ncell.div_ceil(64), 0),
            ncell,
        }
    }

    /// Cell index of a position inside the box.
    #[inline]
    pub fn cell_of(&self, x: [f64; D]) -> usize {
        let mut c = 0;
        for k in (0..D).rev() {
            c = c * self.nc[k] + ((x[k] / self.w[k]) as usize).min(self.nc[k] - 1);
        }
        c
    }

    /// The coordinates of cell `c`, one per axis. The row is `c / nc[0]` (within its
    /// plane, in 3D), computed as the high word of `c · ⌈2⁶⁴/nc[0]⌉` (exact for `c < 2³²`:
    /// the error `c·e/2⁶⁴` with `e < nc[0]` stays below `1/nc[0]`), and the plane likewise
    /// with `nc[0] nc[1]`: a multiplication instead of a division on every prediction.
    #[inline(always)]
    pub fn coords(&self, c: usize) -> [usize; D] {
        debug_assert!(c < (1 << 32));
        let mut out = [0; D];
        let mut rest = c;
        if D == 3 {
            let cz = ((c as u128 * self.inv_nxy as u128) >> 64) as usize;
            out[D - 1] = cz;
            rest = c - cz * self.nc[0] * self.nc[1];
        }
        let cy = ((rest as u128 * self.inv_nx as u128) >> 64) as usize;
        out[0] = rest - cy * self.nc[0];
        out[1] = cy;
        out
    }

    /// The cell at coordinates `k` (the inverse of [`Cells::coords`]).
    #[inline(always)]
    pub fn at(&self, k: [usize; D]) -> usize {
        let mut c = 0;
        for a in (0..D).rev() {
            c = c * self.nc[a] + k[a];
        }
        c
    }

    /// Lower and upper bound of cell column (axis 0) or row (axis 1) `k`.
    #[inline(always)]
    pub fn bounds(&self, axis: usize, k: usize) -> (f64, f64) {
        let lo = k as f64 * self.w[axis];
        let hi = if k + 1 == self.nc[axis] {
            self.l[axis]
        } else {
            (k + 1) as f64 * self.w[axis]
        };
        (lo, hi)
    }

    /// Puts particle `i` into cell `c`. The caller keeps each particle's cell (the
    /// engine in its event slot, which every event reads anyway: no separate array to
    /// miss in large systems).
    #[inline]
    pub fn insert(&mut self, i: usize, c: usize) {
        let mut base = c * (self.cap + 1);
        if self.blocks[base] as usize == self.cap {
            self.grow();
            base = c * (self.cap + 1);
        }
        let s = self.blocks[base] as usize;
        self.blocks[base + 1 + s] = i as u32;
        self.blocks[base] += 1;
        self.occupied[c >> 6] |= 1 << (c & 63);
    }

    /// Removes particle `i` from its cell `c`.
    #[inline]
    pub fn remove(&mut self, i: usize, c: usize) {
        // A linear search of the (few) members instead of a per-particle slot index: one
        // array less, and no write into the record of the particle that moves into the
        // freed slot (a cache miss per crossing in large systems).
        let base = c * (self.cap + 1);
        let k = self.blocks[base] as usize;
        let cell = &mut self.blocks[base + 1..base + 1 + k];
        let s = cell
            .iter()
            .position(|&m| m as usize == i)
            .expect("a particle is a member of its cell");
        cell[s] = cell[k - 1];
        self.blocks[base] -= 1;
        if k == 1 {
            self.occupied[c >> 6] &= !(1 << (c & 63));
        }
    }

    fn grow(&mut self) {
        let (b1, b2) = (self.cap + 1, 2 * self.cap + 1);
        let mut m = empty_blocks(self.ncell, 2 * self.cap);
        for c in 0..self.ncell {
            let k = self.blocks[c * b1] as usize;
            m[c * b2..c * b2 + 1 + k].copy_from_slice(&self.blocks[c * b1..c * b1 + 1 + k]);
        }
        self.blocks = m;
        self.cap *= 2;
    }

    /// Writes the members of the cells `cs`, in order, to the front of `out` and returns
    /// how many there are. Each cell is copied as a fixed block of [`GATHER`] slots (the
    /// tail past the cell's count is overwritten by the next cell), so the copy has no
    /// loop whose length the branch predictor would have to guess; only a cell fuller
    /// than that takes a second step. `out` is grown when too short, never shrunk.
    #[inline(always)]
    pub fn gather(&self, cs: &[usize], out: &mut Vec<u32>) -> usize {
        self.gather_at(cs, out, 0)
    }

    /// [`Cells::gather`] to `out[start..]`: returns the end of what it wrote.
    #[inline(always)]
    pub fn gather_at(&self, cs: &[usize], out: &mut Vec<u32>, start: usize) -> usize {
        let need = start + cs.len() * self.cap + GATHER;
        if out.len() < need {
            out.resize(need, 0);
        }
        let mut len = start;
        for &c in cs {
            let base = self.block_or_empty(c);
            let k = self.blocks[base] as usize;
            let m = base + 1;
            out[len..len + GATHER].copy_from_slice(&self.blocks[m..m + GATHER]);
            if k > GATHER {
                out[len + GATHER..len + k].copy_from_slice(&self.blocks[m + GATHER..m + k]);
            }
            len += k;
        }
        len
    }

    /// Starts loading the blocks of the occupied cells among `cs` (see
    /// [`crate::core::mem::prefetch`]).
    #[inline(always)]
    pub fn prefetch(&self, cs: &[usize]) {
        for &c in cs {
            crate::core::mem::prefetch(&self.blocks[self.block_or_empty(c)]);
        }
    }

    /// Start of cell `c`'s block if it has members, else of the spare empty block after
    /// the last cell: chosen without a branch (whether a cell is empty is a coin toss the
    /// branch predictor would lose), and the spare block is always in the cache.
    #[inline(always)]
    fn block_or_empty(&self, c: usize) -> usize {
        let full = ((self.occupied[c >> 6] >> (c & 63)) & 1) as usize;
        let spare = self.ncell * (self.cap + 1);
        spare ^ (((c * (self.cap + 1)) ^ spare) & full.wrapping_neg())
    }

    /// Members of cell `c`.
    #[inline(always)]
    pub fn members(&self, c: usize) -> &[u32] {
        let base = c * (self.cap + 1);
        let k = self.blocks[base] as usize;
        &self.blocks[base + 1..base + 1 + k]
    }

    /// Bytes used.
    pub fn bytes(&self) -> usize {
        self.blocks.len() * 4 + self.occupied.len() * 8
    }

    /// Total number of cells.
    pub fn len(&self) -> usize {
        self.ncell
    }

    /// Whether the grid has no cells (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.ncell == 0
    }
}

impl Cells<2> {
    /// Column and row of cell `c` ([`Cells::coords`] as a pair).
    #[inline(always)]
    pub fn split(&self, c: usize) -> (usize, usize) {
        let [cx, cy] = self.coords(c);
        (cx, cy)
    }

    /// The row of three cells that a particle crossing into `to` along `axis` in
    /// direction `dir` (±1) has newly in its 3×3 neighbourhood.
    #[inline(always)]
    pub fn new_row(&self, to: usize, axis: u8, dir: i8) -> [usize; 3] {
        let d = dir as isize;
        if axis == 0 {
            [
                self.neighbour(to, d, -1),
                self.neighbour(to, d, 0),
                self.neighbour(to, d, 1),
            ]
        } else {
            [
                self.neighbour(to, -1, d),
                self.neighbour(to, 0, d),
                self.neighbour(to, 1, d),
            ]
        }
    }

    /// Cell at column `cx + dx`, row `cy + dy` (periodic), for `dx, dy ∈ {−1, 0, 1}`.
    #[inline(always)]
    pub fn neighbour(&self, c: usize, dx: isize, dy: isize) -> usize {
        let nx = self.nc[0];
        let (cx, cy) = self.split(c);
        let x = wrap_step(cx, dx, nx);
        let y = wrap_step(cy, dy, self.nc[1]);
        y * nx + x
    }

    /// The 3×3 block of cells around `c`, row by row: one division, no modulo (integer
    /// division was a measurable part of every prediction).
    #[inline(always)]
    pub fn nine(&self, c: usize) -> [usize; 9] {
        let nx = self.nc[0];
        let (cx, cy) = self.split(c);
        let xs = [wrap_step(cx, -1, nx), cx, wrap_step(cx, 1, nx)];
        let ny = self.nc[1];
        let ys = [
            wrap_step(cy, -1, ny) * nx,
            cy * nx,
            wrap_step(cy, 1, ny) * nx,
        ];
        [
            ys[0] + xs[0],
            ys[0] + xs[1],
            ys[0] + xs[2],
            ys[1] + xs[0],
            ys[1] + xs[1],
            ys[1] + xs[2],
            ys[2] + xs[0],
            ys[2] + xs[1],
            ys[2] + xs[2],
        ]
    }
}

impl Cells<3> {
    /// The 27 cells of the 3×3×3 block around `c`, plane by plane (z slowest), each
    /// plane row by row: the 3D [`Cells::nine`].
    #[inline(always)]
    pub fn twenty_seven(&self, c: usize) -> [usize; 27] {
        let k = self.coords(c);
        // Per axis: the coordinate below, itself, the one above (periodic).
        let r: [[usize; 3]; 3] =
            std::array::from_fn(|a| [-1, 0, 1].map(|d| wrap_step(k[a], d, self.nc[a])));
        std::array::from_fn(|m| self.at([r[0][m % 3], r[1][m / 3 % 3], r[2][m / 9]]))
    }

    /// The plane of nine cells that a particle crossing into `to` along `axis` in
    /// direction `dir` (±1) has newly in its 3×3×3 neighbourhood: the 3D
    /// [`Cells::new_row`].
    #[inline(always)]
    pub fn new_plane(&self, to: usize, axis: u8, dir: i8) -> [usize; 9] {
        let k = self.coords(to);
        let a = axis as usize;
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        let mut far = k;
        far[a] = wrap_step(k[a], dir as isize, self.nc[a]);
        std::array::from_fn(|m| {
            let mut q = far;
            q[b] = wrap_step(k[b], (m % 3) as isize - 1, self.nc[b]);
            q[c] = wrap_step(k[c], (m / 3) as isize - 1, self.nc[c]);
            self.at(q)
        })
    }
}

/// What of a grid's neighbourhoods depends on its dimension: the `3^D` cells around a
/// cell (the scan of a full prediction), the `3^(D−1)` cells a crossing brings into reach,
/// and the cell across one face. Implemented for disks (`Cells<2>`: [`Cells::nine`],
/// [`Cells::new_row`]) and spheres (`Cells<3>`: [`Cells::twenty_seven`],
/// [`Cells::new_plane`]); a small trait because `3^D` cannot be an array length in a
/// const-generic signature.
pub trait Neighbourhood {
    /// The cells around a cell, itself included.
    type Block: AsRef<[usize]> + Copy;
    /// The cells a crossing brings into reach.
    type Face: AsRef<[usize]> + Copy;
    /// The block of cells around `c`.
    fn block(&self, c: usize) -> Self::Block;
    /// The cells newly in reach after crossing into `to` along `axis` in direction `dir`.
    fn entered(&self, to: usize, axis: u8, dir: i8) -> Self::Face;
    /// The cell across the face of `c` along `axis` in direction `dir` (periodic).
    fn across(&self, c: usize, axis: u8, dir: i8) -> usize;
}

impl Neighbourhood for Cells<2> {
    type Block = [usize; 9];
    type Face = [usize; 3];
    #[inline(always)]
    fn block(&self, c: usize) -> [usize; 9] {
        self.nine(c)
    }
    #[inline(always)]
    fn entered(&self, to: usize, axis: u8, dir: i8) -> [usize; 3] {
        self.new_row(to, axis, dir)
    }
    #[inline(always)]
    fn across(&self, c: usize, axis: u8, dir: i8) -> usize {
        let (dx, dy) = if axis == 0 {
            (dir as isize, 0)
        } else {
            (0, dir as isize)
        };
        self.neighbour(c, dx, dy)
    }
}

impl Neighbourhood for Cells<3> {
    type Block = [usize; 27];
    type Face = [usize; 9];
    #[inline(always)]
    fn block(&self, c: usize) -> [usize; 27] {
        self.twenty_seven(c)
    }
    #[inline(always)]
    fn entered(&self, to: usize, axis: u8, dir: i8) -> [usize; 9] {
        self.new_plane(to, axis, dir)
    }
    #[inline(always)]
    fn across(&self, c: usize, axis: u8, dir: i8) -> usize {
        let mut k = self.coords(c);
        let a = axis as usize;
        k[a] = wrap_step(k[a], dir as isize, self.nc[a]);
        self.at(k)
    }
}

/// `ncell` empty blocks of `cap` members, one spare block that stays empty, and
/// [`GATHER`] slots of tail so that [`Cells::gather`]'s fixed-size copy of the last block
/// stays inside the array.
fn empty_blocks(ncell: usize, cap: usize) -> Vec<u32> {
    let mut v = crate::core::mem::filled((ncell + 1) * (cap + 1) + GATHER, u32::MAX);
    for c in 0..=ncell {
        v[c * (cap + 1)] = 0;
    }
    v
}

/// `k + d` on a ring of `n`, for `d ∈ {−1, 0, 1}`, without a modulo.
#[inline(always)]
fn wrap_step(k: usize, d: isize, n: usize) -> usize {
    match d {
        -1 => {
            if k == 0 {
                n - 1
            } else {
                k - 1
            }
        }
        1 => {
            if k + 1 == n {
                0
            } else {
                k + 1
            }
        }
        _ => k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_match_a_plain_model() {
        // Random inserts and removes, enough in one cell to make the blocks grow twice:
        // members, gather order, bitmap and counts must match plain per-cell vectors.
        let mut cells = Cells::new([40.0, 40.0], 2.0, 1.0, 200, 600);
        let ncell = cells.len();
        let mut model: Vec<Vec<u32>> = vec![Vec::new(); ncell];
        let mut at: Vec<Option<usize>> = vec![None; 300];
        let mut s = 7u64;
        for step in 0..20_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let i = (s >> 33) as usize % at.len();
            // Every fourth move goes to cell 5, so that it overflows its capacity.
            let c = if step % 4 == 0 {
                5
            } else {
                (s >> 13) as usize % ncell
            };
            if let Some(old) = at[i] {
                cells.remove(i, old);
                let m = &mut model[old];
                let k = m.iter().position(|&x| x as usize == i).unwrap();
                m.swap_remove(k);
                at[i] = None;
            } else {
                cells.insert(i, c);
                model[c].push(i as u32);
                at[i] = Some(c);
            }
            if step % 97 == 0 {
                let mut out = Vec::new();
                let cs: Vec<usize> = (0..ncell).collect();
                let k = cells.gather(&cs, &mut out);
                let flat: Vec<u32> = model.iter().flatten().copied().collect();
                assert_eq!(&out[..k], &flat[..], "step {step}");
                for (c, m) in model.iter().enumerate() {
                    assert_eq!(cells.members(c), &m[..]);
                    let bit = (cells.occupied[c >> 6] >> (c & 63)) & 1;
                    assert_eq!(bit == 1, !m.is_empty(), "cell {c} bitmap");
                }
            }
        }
        assert!(
            cells.cap >= 4 * GATHER,
            "the test made cell 5 grow past a gather step"
        );
    }

    #[test]
    fn a_grid_of_spheres_keeps_its_members_and_finds_its_neighbours() {
        // 3D: sizes, coordinates (exact division) against `%` and `/`, cell_of, members
        // through inserts and removes, and the 27-cell block and the entered plane against
        // a brute-force periodic neighbourhood.
        let l = [13.0, 9.5, 11.0];
        let mut cells: Cells<3> = Cells::new(l, 2.0, 1.0, 60, usize::MAX);
        assert_eq!(cells.nc, [6, 4, 5]);
        let [nx, ny, nz] = cells.nc;
        for c in 0..cells.len() {
            let k = cells.coords(c);
            assert_eq!(k, [c % nx, c / nx % ny, c / (nx * ny)], "cell {c}");
            assert_eq!(cells.at(k), c);
            let centre: [f64; 3] = std::array::from_fn(|a| (k[a] as f64 + 0.5) * cells.w[a]);
            assert_eq!(cells.cell_of(centre), c);
        }
        let ring =
            |k: usize, d: isize, n: usize| ((k as isize + d).rem_euclid(n as isize)) as usize;
        for c in 0..cells.len() {
            let [x, y, z] = cells.coords(c);
            let mut brute = Vec::new();
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        brute.push(cells.at([ring(x, dx, nx), ring(y, dy, ny), ring(z, dz, nz)]));
                    }
                }
            }
            assert_eq!(cells.twenty_seven(c).to_vec(), brute, "cell {c}");
            for axis in 0..3u8 {
                for dir in [-1i8, 1] {
                    let mut from = [x, y, z];
                    from[axis as usize] =
                        ring(from[axis as usize], -dir as isize, cells.nc[axis as usize]);
                    let old = cells.twenty_seven(cells.at(from));
                    let mut new: Vec<usize> = cells
                        .twenty_seven(c)
                        .into_iter()
                        .filter(|k| !old.contains(k))
                        .collect();
                    let mut plane = cells.new_plane(c, axis, dir).to_vec();
                    new.sort();
                    plane.sort();
                    assert_eq!(plane, new, "cell {c}, axis {axis}, dir {dir}");
                }
            }
        }
        let mut model: Vec<Vec<u32>> = vec![Vec::new(); cells.len()];
        for i in 0..400u32 {
            let c = (i as usize * 7919) % cells.len();
            cells.insert(i as usize, c);
            model[c].push(i);
            if i % 3 == 0 {
                let c0 = (i as usize / 2 * 7919) % cells.len();
                if let Some(s) = model[c0].iter().position(|&m| m == i / 2) {
                    cells.remove((i / 2) as usize, c0);
                    model[c0].swap_remove(s);
                }
            }
        }
        for (c, m) in model.iter().enumerate() {
            assert_eq!(cells.members(c), &m[..], "cell {c}");
        }
    }

    #[test]
    fn split_is_exact_division() {
        for nx in [4usize, 5, 7, 40, 64, 1000, 1731, 1732, 65535] {
            let cells = Cells::new([nx as f64 + 0.5, 8.0], 1.0, 0.5, 1, usize::MAX);
            assert_eq!(cells.nc[0], nx);
            let check = |c: usize| {
                let (cx, cy) = cells.split(c);
                assert_eq!((cx, cy), (c % nx, c / nx), "nx = {nx}, c = {c}");
            };
            for c in 0..200_000 {
                check(c);
            }
            for k in 1..2000usize {
                let c = (k * 2_147_483) % (1usize << 32);
                check(c);
                check((k * nx).min((1 << 32) - 1));
                check((k * nx - 1).min((1 << 32) - 1));
            }
            check((1 << 32) - 1);
        }
    }
}

//! The engine on a mixture's two-level grid ([`crate::core::mixgrid`]): which grid a
//! particle lives on, and the scans, out of line so that the one-grid path is compiled
//! as without them.

use super::Engine;
use crate::core::cells::{Cells, Neighbourhood};
use crate::core::seams::{Baths, Boundary, Flight, PairRule};

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    Engine<P, B, F, W, D>
where
    Cells<D>: Neighbourhood,
{
    /// The grid on which particle `i` has its cell and crosses.
    #[inline(always)]
    pub(super) fn home(&self, i: usize) -> &Cells<D> {
        match &self.mix {
            None => &self.cells,
            Some(m) => m.home(&self.cells, self.sys.p[i].radius),
        }
    }

    /// Enters `i` in cell `c` of its home grid.
    pub(super) fn enter(&mut self, i: usize, c: usize) {
        match &mut self.mix {
            None => self.cells.insert(i, c),
            Some(m) => m.insert(&mut self.cells, i, self.sys.p[i].radius, c),
        }
    }

    /// Removes `i` from cell `c` of its home grid.
    pub(super) fn leave(&mut self, i: usize, c: usize) {
        match &mut self.mix {
            None => self.cells.remove(i, c),
            Some(m) => m.remove(&mut self.cells, i, self.sys.p[i].radius, c),
        }
    }

    /// A mixture's two-level grid, if it has one.
    pub fn coarse_grid(&self) -> Option<crate::core::mixgrid::CoarseCells> {
        self.mix
            .as_ref()
            .map(crate::core::mixgrid::MixGrid::describe)
    }

    /// The two-level scan for the earliest collision of `i` in home cell `c`: everything
    /// in range (`row` `None`), or what a crossing into `c` (`row`: the cell left, the axis
    /// and the direction) brought newly in range; returns `best` improved.
    #[inline(never)]
    pub(super) fn scan_mixed(
        &mut self,
        i: usize,
        c: usize,
        row: Option<(usize, u8, i8)>,
        mut best: (f64, u32),
    ) -> (f64, u32) {
        if !P::COLLIDES {
            return best;
        }
        let Engine {
            sys,
            cells: grid,
            mix,
            ids,
            pre,
            now,
            far,
            ..
        } = self;
        let Some(m) = mix else { return best };
        let r = sys.p[i].radius;
        let k = match row {
            None => m.gather_full(grid, r, c, ids),
            Some((from, axis, dir)) => m.gather_row(grid, r, from, c, axis, dir, ids),
        };
        sys.scan_pairs(i, &ids[..k], *now, &mut best, pre, *far);
        best
    }

    /// [`Engine::predict_full`] on a mixture's two-level grid.
    #[inline(never)]
    pub(super) fn predict_full_mixed(&mut self, i: usize) {
        let c = self.ev[i].cell as usize;
        let best = self.scan_mixed(i, c, None, (f64::INFINITY, u32::MAX));
        self.set_candidate(i, best);
        self.predict_other(i);
        self.schedule(i);
    }
}

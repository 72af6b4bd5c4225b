//! The engine in a sheared box (Lees–Edwards, PHYSICS-SHEAR.md §1): which cells a disk
//! scans, and the crossing of the sliding plane. Compiled only for a boundary with
//! [`Boundary::SHEAR`].
//!
//! Across the sliding plane the image row moves at `U`, so a disk in a boundary row can
//! meet, through some image, any disk of the opposite boundary row, and its partner's
//! image slides past without either of them crossing a cell. A disk in a boundary row
//! therefore scans the whole opposite row (the way of DynamO's shearing cells), and the
//! pair prediction looks through every x-image it can reach
//! ([`crate::core::system::System::pair_time`]); such a prediction stays valid however far
//! the rows slide, until one of the two disks changes its motion. Moving along its row a
//! disk scans only the new cells on its own side of the plane; entering a boundary row
//! it scans the whole opposite row.

use super::Engine;
use crate::core::cells::{Cells, Neighbourhood};
use crate::core::seams::{Baths, Boundary, Flight, PairRule};

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    Engine<P, B, F, W, D>
where
    Cells<D>: Neighbourhood,
{
    /// The cells around `c` (all of them with `row = None`; else those newly in reach
    /// after crossing into `c` along `axis` in direction `dir`), into the scratch lists:
    /// those on this side of the sliding plane, and those of the opposite boundary row.
    pub(super) fn sheared_cells(&mut self, c: usize, row: Option<(u8, i8)>) {
        // The flow and vertical axes (a sheared box is 2D: `LeesEdwards` is a
        // `Boundary<2>`).
        let (nx, ny) = (self.cells.nc[0], self.cells.nc[D - 1]);
        let k = self.cells.coords(c);
        let (cx, cy) = (k[0], k[D - 1]);
        let (out, across) = (&mut self.cs, &mut self.cs_across);
        out.clear();
        across.clear();
        let step = |k: usize, d: isize, n: usize| ((k + n) as isize + d) as usize % n;
        let mut rows = |dy: isize, columns: &[isize], out: &mut Vec<usize>| {
            let y = cy as isize + dy;
            if y < 0 || y >= ny as isize {
                // Across the sliding plane: the whole opposite row.
                let y = step(cy, dy, ny);
                across.extend((0..nx).map(|x| y * nx + x));
            } else {
                let y = y as usize;
                out.extend(columns.iter().map(|&dx| y * nx + step(cx, dx, nx)));
            }
        };
        match row {
            None => {
                for dy in -1..=1 {
                    rows(dy, &[-1, 0, 1], out);
                }
            }
            Some((0, dir)) => {
                // Along the row: the new column, on this side of the plane only (the
                // opposite row was scanned whole when the disk entered its row).
                for dy in -1..=1 {
                    let y = cy as isize + dy;
                    if y >= 0 && y < ny as isize {
                        out.push(y as usize * nx + step(cx, dir as isize, nx));
                    }
                }
            }
            Some((_, dir)) => rows(dir as isize, &[-1, 0, 1], out),
        }
    }

    /// Scans the cells [`Engine::sheared_cells`] lists for the earliest collision of
    /// `i`, starting from `best`.
    pub(super) fn scan_sheared(
        &mut self,
        i: usize,
        c: usize,
        row: Option<(u8, i8)>,
        best: &mut (f64, u32),
    ) {
        if !P::COLLIDES {
            return;
        }
        self.sheared_cells(c, row);
        let Engine {
            sys,
            cells,
            ids,
            pre,
            now,
            cs,
            cs_across,
            ..
        } = self;
        // This side of the plane: the nearest image, the periodic box's scan.
        let k = cells.gather(cs, ids);
        sys.scan_pairs_same_row(i, &ids[..k], *now, best, pre, false);
        // The opposite boundary row: through the sliding images.
        if !cs_across.is_empty() {
            let k = cells.gather(cs_across, ids);
            sys.scan_pairs(i, &ids[..k], *now, best, pre, false);
        }
    }

    /// After a crossing of the sliding plane moved `i` to the other boundary row: its new
    /// cell.
    pub(super) fn recell(&mut self, i: usize) {
        let from = self.ev[i].cell as usize;
        let to = self.cells.cell_of(self.sys.p[i].x);
        if to != from {
            self.cells.remove(i, from);
            self.cells.insert(i, to);
            self.ev[i].cell = to as u32;
        }
    }
}

//! The engine's state checks ([`Checker`](super::Checker)): after each physical event, the
//! particles it moved against their neighbours, their cells and the queue.

use super::Engine;
use crate::core::cells::{Cells, Neighbourhood};
use crate::core::seams::{Baths, Boundary, Flight, PairRule};
use crate::error::RunError;

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    Engine<P, B, F, W, D>
where
    Cells<D>: Neighbourhood,
{
    /// Checks particle `i` against its neighbours and its cell.
    pub fn check_local(&self, i: usize) -> Result<(), RunError> {
        if W::CONTACTS
            && !W::SHEAR
            && let Some(w) = self.sys.boundary.violation(
                self.sys.position_at(i, self.now),
                self.sys.p[i].radius,
                self.now,
                1e-9 * self.sys.l.iter().copied().fold(0.0, f64::max),
            )
        {
            return Err(self.state_error(format!("particle {i}: {w}")));
        }
        if let Some(w) = self.sys.check_particle(i) {
            return Err(self.state_error(w));
        }
        if !P::COLLIDES {
            // An ideal gas keeps no cells (no cell crossings) and its disks may overlap.
            return self.check_queue(i);
        }
        let c = self.ev[i].cell as usize;
        let grid = self.home(i);
        // The particle's virtual position now must lie in its cell (up to round-off).
        let pos = self.sys.position_at(i, self.now);
        let cxy = grid.coords(c);
        for axis in 0..D {
            let (lo, hi) = grid.bounds(axis, cxy[axis]);
            let l = self.sys.l[axis];
            let mut d = pos[axis] - lo;
            d -= l * ((d - 0.5 * (hi - lo)) / l).round();
            let tol = 1e-9 * l;
            if d < -tol || d > hi - lo + tol {
                return Err(self.state_error(format!(
                    "particle {i} at {pos:?} is outside its cell {c} along axis {axis} by {:.3e}",
                    if d < 0.0 { -d } else { d - (hi - lo) }
                )));
            }
        }
        let mut around = Vec::new();
        let k = match &self.mix {
            None if W::SHEAR => {
                // Every disk of the rows around: across the sliding plane any column may
                // hold a neighbour.
                let (nx, ny) = (self.cells.nc[0], self.cells.nc[D - 1]);
                let cy = c / nx;
                let cs: Vec<usize> = [ny - 1, 0, 1]
                    .iter()
                    .flat_map(|&d| {
                        let y = (cy + d) % ny;
                        (0..nx).map(move |x| y * nx + x)
                    })
                    .collect();
                self.cells.gather(&cs, &mut around)
            }
            None => self.cells.gather(self.cells.block(c).as_ref(), &mut around),
            Some(m) => m.gather_full(&self.cells, self.sys.p[i].radius, c, &mut around),
        };
        for &j in &around[..k] {
            let j = j as usize;
            if j != i
                && let Some(w) = self.sys.overlap(i, j, self.now, self.overlap_tol)
            {
                return Err(self.state_error(w));
            }
        }
        self.check_queue(i)
    }

    /// Particle `i`'s next event is not in the past.
    fn check_queue(&self, i: usize) -> Result<(), RunError> {
        if self.tree.get(i) < self.now {
            return Err(self.state_error(format!(
                "particle {i} has an event in the past ({} < now {})",
                self.tree.get(i),
                self.now
            )));
        }
        Ok(())
    }

    /// Checks every particle.
    pub fn check_all(&self) -> Result<(), RunError> {
        for i in 0..self.sys.n() {
            self.check_local(i)?;
        }
        Ok(())
    }
}

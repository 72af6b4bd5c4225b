//! The engine's part of a checkpoint: its state is saved, the derived data (queue, cells,
//! candidates) rebuilt on load.

use super::{Engine, EventCounts};
use crate::core::cells::{Cells, Neighbourhood};
use crate::core::persist::{CheckpointError, Persist, Reader, Writer};
use crate::core::seams::{Baths, Boundary, Flight, PairRule};

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    Engine<P, B, F, W, D>
where
    Cells<D>: Neighbourhood,
{
    /// Appends the engine's state (particles, physics, counters, the rebasing schedule and
    /// the watchdog) to a checkpoint. Queue, cells and stored candidates are derived
    /// data and are rebuilt by [`Engine::load`].
    pub fn save(&self, w: &mut Writer) {
        self.sys.save(w);
        w.tag(b"ENGN");
        w.f64(self.now);
        let c = &self.counts;
        for x in [
            c.events,
            c.collisions,
            c.cell_crossings,
            c.line_crossings,
            c.stale,
            c.rebases,
        ] {
            w.u64(x);
        }
        w.u64(self.rebase_every);
        w.u64(self.since_rebase);
        w.u64(self.since_collision);
        // Cell membership: derived from the positions except for a particle that sits
        // exactly on a cell boundary, where it records which side the run put it on.
        let cells: Vec<u32> = self.ev.iter().map(|s| s.cell).collect();
        w.u32s(&cells);
        self.watchdog.save(w);
    }

    /// Restores what [`Engine::save`] wrote into an engine built from the same scene,
    /// then refills the cells and predicts every event afresh from the saved time. Because each predicted time is a pure function of the stored
    /// states, the run continues with the same physical events, bit for bit. (Only the
    /// count of stale events can differ: fresh predictions have none pending.)
    ///
    /// # Errors
    /// [`CheckpointError::Mismatch`] if the state does not fit.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        self.sys.load(r)?;
        r.tag(b"ENGN")?;
        self.now = r.f64()?;
        let mut c = [0u64; 6];
        for x in &mut c {
            *x = r.u64()?;
        }
        self.counts = EventCounts {
            events: c[0],
            collisions: c[1],
            cell_crossings: c[2],
            line_crossings: c[3],
            stale: c[4],
            rebases: c[5],
        };
        self.rebase_every = r.u64()?;
        self.since_rebase = r.u64()?;
        self.since_collision = r.u64()?;
        let n = self.sys.n();
        let cell = r.u32s("cell indices", Some(n))?;
        for (i, &c) in cell.iter().enumerate() {
            let ncell = self.home(i).len();
            if c as usize >= ncell {
                return Err(CheckpointError::Mismatch(format!(
                    "cell index {c} of particle {i} outside the scene's {ncell} cells"
                )));
            }
        }
        self.watchdog.load(r)?;
        for i in 0..n {
            self.leave(i, self.ev[i].cell as usize);
        }
        for (i, &c) in cell.iter().enumerate() {
            self.enter(i, c as usize);
            self.ev[i].cell = c;
        }
        self.predict_all();
        Ok(())
    }
}

//! The event-driven engine (Lubachevsky, J. Comput. Phys. 94, 255 (1991)).
//!
//! Particles fly freely between events and are moved only when an event involves
//! them. Each particle keeps one earliest event, the minimum of three candidates: a pair
//! collision (partner and the partner's collision counter at prediction time), a cell
//! crossing, and a bath-line crossing. A popped collision whose partner has changed
//! velocity since is stale and is re-predicted. Cell crossings change no state; after
//! one, only the newly entered row of cells is scanned, unless the stored collision
//! candidate has gone stale, in which case all nine cells are. A mixture of very different
//! sizes runs on a two-level grid ([`crate::core::mixgrid`], `engine/grid.rs`).

use crate::core::cells::{Cells, Neighbourhood};
use crate::core::mixgrid::{GridChoice, MixGrid};
use crate::core::queue::Tree;
use crate::core::seams::{Ballistic, Baths, Boundary, Flight, PairRule, Periodic};
use crate::core::system::System;
use crate::core::watchdog::Watchdog;
use crate::error::RunError;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

mod check;
mod checkpoint;
mod grid;
mod observer;
mod shear;
pub use observer::{NoObserver, Observer};

const KIND_COLLISION: u8 = 0;
/// Samples allowed between two consecutive events before the run stops with an error.
pub const MAX_SAMPLES_PER_EVENT: u32 = 1_000_000;
const KIND_LINE: u8 = 1;
const KIND_CELL: u8 = 2;
const KIND_BOUNDARY: u8 = 3;
const _: () = assert!(
    std::mem::size_of::<Slot>() == 32,
    "a slot fits half a cache line"
);

/// How much state checking a run does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Checker {
    /// No checks beyond the final state.
    Off,
    /// After each physical event, the particles it moved against their neighbours.
    Local,
    /// After each physical event, every pair of neighbours (slow; for tests).
    Full,
}

/// What a physical event was (for observers and the event log), in `D` dimensions (2
/// unless named).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Physical<const D: usize = 2> {
    /// Pair collision of `i < j` at `t`.
    Collision {
        /// Lower index.
        i: usize,
        /// Higher index.
        j: usize,
        /// Time.
        t: f64,
        /// Momentum given to `i` by the collision, `−(1+r) μ v_n n` (`j` gets the opposite;
        /// zero for a grazing contact). Bath resets after the collision are not included.
        impulse: [f64; D],
        /// Separation `x_i − x_j` at contact, through the boundary (the minimum image in
        /// a periodic box): with `impulse` it gives the collisional stress
        /// `r_α J_β` without the observer knowing the geometry.
        separation: [f64; D],
    },
    /// Bath-line crossing of `i` at `t`.
    Line {
        /// Particle.
        i: usize,
        /// Time.
        t: f64,
    },
    /// Crossing of the sliding plane of a sheared box by `i` at `t` (position and
    /// velocity mapped; the peculiar motion unchanged).
    Crossing {
        /// Particle.
        i: usize,
        /// Time.
        t: f64,
    },
    /// Contact of `i` with the boundary (a wall) at `t`.
    Boundary {
        /// Particle.
        i: usize,
        /// Time.
        t: f64,
        /// Momentum the boundary gave the particle.
        impulse: [f64; D],
        /// Which wall: `2·axis + side` (side 0 at coordinate 0, 1 at the box length).
        wall: u8,
    },
}

/// Event counts by kind.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct EventCounts {
    /// All events popped from the queue.
    pub events: u64,
    /// Pair collisions (valid).
    pub collisions: u64,
    /// Cell crossings.
    pub cell_crossings: u64,
    /// Bath-line crossings.
    pub line_crossings: u64,
    /// Stale collision events (partner changed velocity), re-predicted.
    pub stale: u64,
    /// Time rebasings.
    pub rebases: u64,
}

/// When a run stops.
#[derive(Clone, Copy, Debug)]
pub struct Stop {
    /// Stop when the total collision count reaches this.
    pub collisions: u64,
    /// Stop at this (rebased-frame-independent) absolute time, if set.
    pub time: Option<f64>,
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The collision target was reached.
    Collisions,
    /// The time limit was reached.
    Time,
    /// No event left (nothing moves).
    NoEvents,
    /// More than `max(10⁶, 1000 N)` events without a collision (e.g. all velocities
    /// equal, or a single disk); never for an ideal gas ([`crate::effects::Ghost`]), whose
    /// runs end by time.
    NoCollisions,
    /// Interrupted (Ctrl-C).
    Interrupted,
    /// The observer asked to end the run ([`Observer::stop_requested`]).
    Observer,
    /// The collisions-per-particle target was reached (a collision count the run
    /// derives from it).
    CollisionsPerParticle,
    /// The temperature fell to the stop value (checked at each sample).
    Temperature,
}

/// Run controls: interrupt flag and a progress callback every `2^16` events.
pub struct Control<'a> {
    /// Set (e.g. by a Ctrl-C handler) to stop the run cleanly.
    pub interrupt: Option<&'a AtomicBool>,
    /// Called with the collision count now and then.
    pub progress: Option<&'a mut dyn FnMut(u64)>,
}

impl Control<'_> {
    /// No interrupt, no progress.
    pub fn none() -> Control<'static> {
        Control {
            interrupt: None,
            progress: None,
        }
    }
}

#[derive(Clone, Copy, Debug)]
#[repr(align(32))]
struct Slot {
    cand_t: f64,
    /// The earlier of the cell crossing and the line crossing (the line on ties); the
    /// later one is recomputed when needed, so the slot fits in 32 bytes.
    other_t: f64,
    cand_j: u32,
    cand_cj: u32,
    /// The particle's cell (kept here rather than in the grid: the slot is read by every
    /// event of the particle anyway). The cell it crosses into follows from the axis and
    /// direction below.
    cell: u32,
    cross_axis: u8,
    cross_dir: i8,
    kind: u8,
    other_kind: u8,
}

const EMPTY: Slot = Slot {
    cand_t: f64::INFINITY,
    other_t: f64::INFINITY,
    cand_j: u32::MAX,
    cand_cj: 0,
    cell: 0,
    cross_axis: 0,
    cross_dir: 0,
    kind: KIND_CELL,
    other_kind: KIND_CELL,
};

/// The fast engine, generic over the pair rule `P`, the baths `B`, the free flight `F`
/// and the boundary `W` (see [`crate::core::seams`]).
pub struct Engine<P, B, F = Ballistic, W = Periodic, const D: usize = 2> {
    /// Particles and physics.
    pub sys: System<P, B, F, W, D>,
    /// The grid: all particles, or a mixture's small ones (see [`MixGrid`]).
    cells: Cells<D>,
    /// A mixture's coarse grids, where a two-level grid pays
    /// ([`crate::core::mixgrid::plan`]).
    mix: Option<MixGrid<D>>,
    tree: Tree,
    ev: Vec<Slot>,
    /// Current time (in the rebased frame).
    pub now: f64,
    /// Event counts.
    pub counts: EventCounts,
    checker: Checker,
    /// Relative overlap tolerated by the checker.
    pub overlap_tol: f64,
    watchdog: Watchdog,
    /// Physical events between time rebasings (0: never).
    pub rebase_every: u64,
    since_rebase: u64,
    since_collision: u64,
    /// Scratch: the particles of the cells being scanned.
    ids: Vec<u32>,
    /// Scratch: their pair coefficients.
    pre: Vec<crate::core::system::PairPre<D>>,
    /// Scratch: the cells a sheared box's scan lists on this side of the sliding plane,
    /// and in the opposite boundary row.
    cs: Vec<usize>,
    cs_across: Vec<usize>,
    /// The state is larger than the caches ([`crate::core::mem::PREFETCH_MIN`] particles
    /// or more): prefetch what each event will touch. Below, everything is in the caches
    /// and the prefetches would only cost instructions.
    far: bool,
}

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    Engine<P, B, F, W, D>
where
    Cells<D>: Neighbourhood,
{
    /// Builds the engine around a system, fills the cells and predicts every event.
    pub fn new(sys: System<P, B, F, W, D>, checker: Checker) -> Self {
        Self::with_grid(sys, checker, GridChoice::Auto)
    }

    /// [`Engine::new`] with the cells `choice` asks for (one grid, or a mixture's two
    /// levels): the same physical events with either, bit for bit.
    pub fn with_grid(sys: System<P, B, F, W, D>, checker: Checker, choice: GridChoice) -> Self {
        let radii: Vec<f64> = sys.p.iter().map(|q| q.radius).collect();
        // A sheared box scans across the sliding plane on one grid.
        let choice = if W::SHEAR { GridChoice::One } else { choice };
        let grids = crate::core::mixgrid::plan_with(sys.l, &radii, choice);
        Self::with_grids(sys, checker, grids)
    }

    /// [`Engine::new`] with one grid sized by the largest contact distance whatever the
    /// radii.
    pub fn new_one_grid(sys: System<P, B, F, W, D>, checker: Checker) -> Self {
        Self::with_grid(sys, checker, GridChoice::One)
    }

    fn with_grids(
        mut sys: System<P, B, F, W, D>,
        checker: Checker,
        grids: crate::core::mixgrid::Grids<D>,
    ) -> Self {
        let n = sys.n();
        sys.p = crate::core::mem::copied(&sys.p);
        let mut e = Engine {
            watchdog: Watchdog::new(n),
            sys,
            cells: grids.fine,
            mix: grids.mix,
            tree: Tree::new(n),
            ev: crate::core::mem::filled(n, EMPTY),
            now: 0.0,
            counts: EventCounts::default(),
            checker,
            overlap_tol: 1e-10,
            rebase_every: 200 * n.max(64) as u64,
            since_rebase: 0,
            since_collision: 0,
            ids: Vec::new(),
            pre: Vec::new(),
            cs: Vec::new(),
            cs_across: Vec::new(),
            far: n >= crate::core::mem::PREFETCH_MIN,
        };
        for i in 0..n {
            let c = e.home(i).cell_of(e.sys.p[i].x);
            e.enter(i, c);
            e.ev[i].cell = c as u32;
        }
        e.predict_all();
        e
    }

    /// Absolute simulation time.
    pub fn time(&self) -> f64 {
        self.sys.time_offset + self.now
    }

    /// The next event: particle and time.
    pub fn next_event(&self) -> (usize, f64) {
        self.tree.top()
    }

    /// Cell of particle `i` and its stored collision candidate (time, partner).
    pub fn debug_slot(&self, i: usize) -> (usize, f64, u32, u8) {
        let s = &self.ev[i];
        (s.cell as usize, s.cand_t, s.cand_j, s.kind)
    }

    /// Cells per direction (of the fine grid, for a mixture's two-level grid).
    pub fn cell_grid(&self) -> [usize; D] {
        self.cells.nc
    }

    /// Approximate bytes of engine state per particle.
    pub fn bytes_per_particle(&self) -> f64 {
        let n = self.sys.n().max(1) as f64;
        let b = self.sys.p.len() * std::mem::size_of::<crate::core::system::Particle<D>>()
            + self.ev.len() * std::mem::size_of::<Slot>()
            + self.tree.bytes()
            + self.cells.bytes()
            + self.mix.as_ref().map_or(0, MixGrid::bytes);
        b as f64 / n
    }

    #[inline(never)]
    fn predict_all(&mut self) {
        for i in 0..self.sys.n() {
            self.ev[i] = Slot {
                cell: self.ev[i].cell,
                ..EMPTY
            };
            self.predict_full(i);
        }
    }

    /// Scans the cells `cs` of the one grid for the earliest collision of `i`, starting
    /// from `best` ([`Engine::scan_mixed`] on a mixture's two levels).
    #[inline(always)]
    fn scan(&mut self, i: usize, cells: &[usize], best: &mut (f64, u32)) {
        if !P::COLLIDES {
            return;
        }
        let Engine {
            sys,
            cells: grid,
            ids,
            pre,
            now,
            far,
            ..
        } = self;
        let k = grid.gather(cells, ids);
        sys.scan_pairs(i, &ids[..k], *now, best, pre, *far);
    }

    /// Full prediction after `i` changed velocity: all nine cells, cell and line crossing.
    fn predict_full(&mut self, i: usize) {
        if self.mix.is_some() {
            // Out of line and first: the one-grid path below then compiles nearly as if
            // the two-level grid did not exist (REPORT.md, "A two-level grid for
            // mixtures", has what is left of its cost).
            return self.predict_full_mixed(i);
        }
        let c = self.ev[i].cell as usize;
        if W::SHEAR {
            let mut best = (f64::INFINITY, u32::MAX);
            self.scan_sheared(i, c, None, &mut best);
            self.set_candidate(i, best);
            self.predict_other(i);
            return self.schedule(i);
        }
        let cs = self.cells.block(c);
        let mut best = (f64::INFINITY, u32::MAX);
        self.scan(i, cs.as_ref(), &mut best);
        self.set_candidate(i, best);
        self.predict_other(i);
        self.schedule(i);
    }

    /// Cell crossing, line crossing and boundary contact of `i`, the earliest kept (on
    /// ties the line, then the boundary, then the cell). A pure function of the
    /// particle's state and `now`: the line and boundary times are at or after `now`
    /// whenever they are asked for again after a cell crossing (an earlier one would have
    /// been processed first), so recomputing them gives the same bits.
    #[inline(always)]
    fn predict_other(&mut self, i: usize) {
        // An ideal gas has no pair predictions, so nothing reads its cells: no cell
        // crossings are scheduled (flights are virtual, so the physical events and their
        // times are the same bits with or without them).
        let ct = if P::COLLIDES {
            self.predict_cross(i)
        } else {
            f64::INFINITY
        };
        let lt = if B::ACTIVE {
            self.sys.line_time(i).max(self.now)
        } else {
            f64::INFINITY
        };
        let s = &mut self.ev[i];
        if lt <= ct {
            s.other_t = lt;
            s.other_kind = KIND_LINE;
        } else {
            s.other_t = ct;
            s.other_kind = KIND_CELL;
        }
        if W::CONTACTS {
            let wt = self.sys.boundary_time(i).max(self.now);
            let s = &mut self.ev[i];
            if wt < s.other_t || (wt == s.other_t && s.other_kind == KIND_CELL) {
                s.other_t = wt;
                s.other_kind = KIND_BOUNDARY;
            }
        }
    }

    /// Re-scans all nine cells for a collision candidate only (trajectory unchanged).
    fn predict_candidate(&mut self, i: usize) {
        let c = self.ev[i].cell as usize;
        let best = if W::SHEAR {
            let mut best = (f64::INFINITY, u32::MAX);
            self.scan_sheared(i, c, None, &mut best);
            best
        } else if self.mix.is_some() {
            self.scan_mixed(i, c, None, (f64::INFINITY, u32::MAX))
        } else {
            let cs = self.cells.block(c);
            let mut best = (f64::INFINITY, u32::MAX);
            self.scan(i, cs.as_ref(), &mut best);
            best
        };
        self.set_candidate(i, best);
        self.schedule(i);
    }

    #[inline(always)]
    fn set_candidate(&mut self, i: usize, best: (f64, u32)) {
        let s = &mut self.ev[i];
        if best.1 == u32::MAX {
            s.cand_t = f64::INFINITY;
            s.cand_j = u32::MAX;
        } else {
            s.cand_t = best.0.max(self.now);
            s.cand_j = best.1;
            s.cand_cj = self.sys.p[best.1 as usize].count;
        }
    }

    /// Next cell crossing of `i` from its virtual position now: stores where it goes and
    /// returns when.
    fn predict_cross(&mut self, i: usize) -> f64 {
        let c = self.ev[i].cell as usize;
        let grid = self.home(i);
        let cxy = grid.coords(c);
        let cy = cxy[D - 1];
        let pos = self.sys.position_at(i, self.now);
        let v = self.sys.velocity_at(i, self.now);
        let mut best = (f64::INFINITY, 0u8, 0i8);
        for axis in 0..D {
            let (lo, hi) = grid.bounds(axis, cxy[axis]);
            let l = self.sys.l[axis];
            let w = hi - lo;
            // Offset from the lower bound, taken at the image nearest the cell centre.
            let mut d = pos[axis] - lo;
            d += l * crate::core::kinematics::image_shift(d - 0.5 * w, l);
            let (dt, dir) = if W::SHEAR && axis == D - 1 {
                // Out of a boundary row through the sliding plane is the boundary's
                // crossing event, never a cell crossing.
                let ny = grid.nc[D - 1];
                let below = if cy == 0 { f64::INFINITY } else { d };
                let above = if cy + 1 == ny { f64::INFINITY } else { w - d };
                self.sys.flight.exit_time(axis, v[axis], below, above)
            } else {
                self.sys.flight.exit_time(axis, v[axis], d, w - d)
            };
            if dt < best.0 {
                best = (dt, axis as u8, dir);
            }
        }
        if best.0.is_finite() {
            let s = &mut self.ev[i];
            s.cross_axis = best.1;
            s.cross_dir = best.2;
            self.now + best.0
        } else {
            f64::INFINITY
        }
    }

    #[inline(always)]
    fn schedule(&mut self, i: usize) {
        let s = &mut self.ev[i];
        let (t, k) = if s.cand_t <= s.other_t {
            (s.cand_t, KIND_COLLISION)
        } else {
            (s.other_t, s.other_kind)
        };
        s.kind = k;
        self.tree.update(i, t);
    }

    /// Processes one event. Returns the physical event, if it was one, or `Ok(None)` for
    /// bookkeeping events; `Err` from the checker or the watchdog.
    #[inline]
    pub fn step<O: Observer<D>>(&mut self, obs: &mut O) -> Result<Option<Physical<D>>, RunError> {
        let (i, t) = self.tree.top();
        // What this event will touch first and whose address is known now: in large
        // systems each is a miss to memory, and loads issued together overlap.
        if self.far {
            crate::core::mem::prefetch(&self.ev[i]);
            crate::core::mem::prefetch(&self.sys.p[i]);
            self.tree.prefetch_path(i);
        }
        let mut samples = 0u32;
        while obs.next_due() <= t {
            let due = obs.next_due();
            obs.sample_system(&self.sys, due);
            if obs.stop_requested() {
                // The run ends at this sample, before the event: the state is the one
                // the sample saw.
                self.now = self.now.max(due);
                return Ok(None);
            }
            samples += 1;
            if samples > MAX_SAMPLES_PER_EVENT {
                return Err(self.state_error(format!(
                    "more than {MAX_SAMPLES_PER_EVENT} profile samples fall between two events \
                     (the next event is at {t:.6e}, {:.3e} time units ahead): the gas has cooled or \
                     thinned so far that run.sample_interval is far too short",
                    t - self.now
                )));
            }
        }
        self.counts.events += 1;
        self.now = t;
        let s = self.ev[i];
        match s.kind {
            KIND_COLLISION => {
                let j = s.cand_j as usize;
                if self.far {
                    crate::core::mem::prefetch(&self.ev[j]);
                    self.tree.prefetch_path(j);
                }
                if self.sys.p[j].count != s.cand_cj {
                    self.counts.stale += 1;
                    self.predict_candidate(i);
                    return Ok(None);
                }
                if self.far {
                    let cj = self.ev[j].cell as usize;
                    match &self.mix {
                        None => self.cells.prefetch(self.cells.block(cj).as_ref()),
                        Some(m) => m.prefetch_full(&self.cells, self.sys.p[j].radius, cj),
                    }
                }
                obs.before_event(i, &self.sys.p[i], &self.sys.flight, t);
                obs.before_event(j, &self.sys.p[j], &self.sys.flight, t);
                let (impulse, separation) = self.sys.collide(i, j, t);
                self.counts.collisions += 1;
                self.since_collision = 0;
                self.predict_full(i);
                self.predict_full(j);
                let (a, b) = if i < j { (i, j) } else { (j, i) };
                let e = Physical::Collision {
                    i: a,
                    j: b,
                    t,
                    impulse,
                    separation,
                };
                self.after_physical(e, obs)?;
                Ok(Some(e))
            }
            KIND_LINE => {
                obs.before_event(i, &self.sys.p[i], &self.sys.flight, t);
                self.sys.line_cross(i, t);
                self.counts.line_crossings += 1;
                self.predict_full(i);
                let e = Physical::Line { i, t };
                self.after_physical(e, obs)?;
                Ok(Some(e))
            }
            KIND_BOUNDARY if W::SHEAR => {
                obs.before_event(i, &self.sys.p[i], &self.sys.flight, t);
                self.sys.boundary_contact(i, t);
                self.recell(i);
                self.predict_full(i);
                let e = Physical::Crossing { i, t };
                self.after_physical(e, obs)?;
                Ok(Some(e))
            }
            KIND_BOUNDARY if W::CONTACTS => {
                obs.before_event(i, &self.sys.p[i], &self.sys.flight, t);
                let hit = self.sys.boundary_contact(i, t);
                // Rechecks count too: a search that cannot move on is a stall.
                self.watchdog
                    .wall_contact(i, self.sys.time_offset + t, self.counts.events)?;
                let Some(hit) = hit else {
                    self.predict_full(i);
                    return Ok(None);
                };
                self.predict_full(i);
                let e = Physical::Boundary {
                    i,
                    t,
                    impulse: hit.impulse,
                    wall: hit.wall,
                };
                self.after_physical(e, obs)?;
                Ok(Some(e))
            }
            _ => {
                self.counts.cell_crossings += 1;
                self.since_collision += 1;
                let from = s.cell as usize;
                let to = self.home(i).across(from, s.cross_axis, s.cross_dir);
                if self.far {
                    if s.cand_j != u32::MAX {
                        crate::core::mem::prefetch(&self.sys.p[s.cand_j as usize]);
                    }
                    match &self.mix {
                        None => self
                            .cells
                            .prefetch(self.cells.entered(to, s.cross_axis, s.cross_dir).as_ref()),
                        Some(m) => m.prefetch_row(
                            &self.cells,
                            self.sys.p[i].radius,
                            to,
                            s.cross_axis,
                            s.cross_dir,
                        ),
                    }
                }
                match &mut self.mix {
                    None => {
                        self.cells.remove(i, from);
                        self.cells.insert(i, to);
                    }
                    Some(m) => m.cross(&mut self.cells, i, self.sys.p[i].radius, from, to),
                }
                self.ev[i].cell = to as u32;
                let cand_valid =
                    s.cand_j != u32::MAX && self.sys.p[s.cand_j as usize].count == s.cand_cj;
                let mut best = if cand_valid {
                    (s.cand_t, s.cand_j)
                } else {
                    (f64::INFINITY, u32::MAX)
                };
                let row = cand_valid || s.cand_j == u32::MAX;
                if W::SHEAR {
                    let r = row.then_some((s.cross_axis, s.cross_dir));
                    self.scan_sheared(i, to, r, &mut best);
                } else if self.mix.is_some() {
                    let r = row.then_some((from, s.cross_axis, s.cross_dir));
                    best = self.scan_mixed(i, to, r, best);
                } else if row {
                    // Only the newly entered row of cells is new.
                    let cs = self.cells.entered(to, s.cross_axis, s.cross_dir);
                    self.scan(i, cs.as_ref(), &mut best);
                } else {
                    let cs = self.cells.block(to);
                    self.scan(i, cs.as_ref(), &mut best);
                }
                if best.1 != s.cand_j || !cand_valid {
                    self.set_candidate(i, best);
                }
                self.predict_other(i);
                self.schedule(i);
                Ok(None)
            }
        }
    }

    fn after_physical<O: Observer<D>>(
        &mut self,
        e: Physical<D>,
        obs: &mut O,
    ) -> Result<(), RunError> {
        obs.on_physical(e, &self.sys.p);
        if let Physical::Collision { i, j, t, .. } = e {
            self.watchdog
                .collision(i, j, self.sys.time_offset + t, self.counts.events)?;
        }
        if self.checker != Checker::Off {
            match e {
                Physical::Collision { i, j, .. } => {
                    self.check_local(i)?;
                    self.check_local(j)?;
                }
                Physical::Line { i, .. }
                | Physical::Boundary { i, .. }
                | Physical::Crossing { i, .. } => self.check_local(i)?,
            }
            if self.checker == Checker::Full {
                self.check_all()?;
            }
        }
        self.since_rebase += 1;
        if self.rebase_every > 0 && self.since_rebase >= self.rebase_every {
            let off = self.now;
            self.rebase();
            obs.rebase(off);
        }
        Ok(())
    }

    /// Shifts all times so that now is zero, and re-predicts every event.
    pub fn rebase(&mut self) {
        let off = self.now;
        self.sys.rebase(off);
        self.now = 0.0;
        self.since_rebase = 0;
        self.counts.rebases += 1;
        self.predict_all();
    }

    fn state_error(&self, what: String) -> RunError {
        RunError::State {
            event: self.counts.events,
            time: self.time(),
            what,
        }
    }

    /// Takes the samples due at or before the current time (a collision instant armed
    /// by the last event of a run), so that a run that ends on a scheduled instant
    /// records it.
    pub fn sample_due<O: Observer<D>>(&mut self, obs: &mut O) {
        while obs.next_due() <= self.now {
            let due = obs.next_due();
            obs.sample_system(&self.sys, due);
        }
    }

    /// Runs until `stop`, feeding `obs`.
    pub fn run<O: Observer<D>>(
        &mut self,
        stop: Stop,
        obs: &mut O,
        ctl: &mut Control,
    ) -> Result<StopReason, RunError> {
        let n = self.sys.n() as u64;
        let idle_limit = 1_000_000u64.max(1000 * n);
        let mut countdown: u32 = 1 << 16;
        loop {
            if self.sys.tally.collisions >= stop.collisions {
                return Ok(StopReason::Collisions);
            }
            let (_, t) = self.tree.top();
            if let Some(tmax) = stop.time
                && self.sys.time_offset + t > tmax
            {
                // Bring observers up to the end time.
                let tl = tmax - self.sys.time_offset;
                while obs.next_due() <= tl {
                    let due = obs.next_due();
                    obs.sample_system(&self.sys, due);
                }
                // The state is defined at every instant (flights are virtual): the run
                // ends at the stop time itself, not at its last event before it.
                if tl > self.now {
                    self.now = tl;
                }
                return Ok(StopReason::Time);
            }
            if t == f64::INFINITY {
                return Ok(StopReason::NoEvents);
            }
            self.step(obs)?;
            if obs.stop_requested() {
                return Ok(StopReason::Observer);
            }
            // Nothing but cell crossings for a long time (e.g. all velocities equal). An
            // ideal gas (no pair collisions by design) is never idle in this sense.
            if P::COLLIDES && self.since_collision > idle_limit {
                return Ok(StopReason::NoCollisions);
            }
            countdown -= 1;
            if countdown == 0 {
                countdown = 1 << 16;
                if let Some(flag) = ctl.interrupt
                    && flag.load(Ordering::Relaxed)
                {
                    return Ok(StopReason::Interrupted);
                }
                if let Some(p) = ctl.progress.as_mut() {
                    p(self.sys.tally.collisions);
                }
            }
        }
    }
}

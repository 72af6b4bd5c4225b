//! Inelastic-collapse watchdog: turns collisions piling up in a vanishing time span
//! into an error that names the particles, instead of a run that never ends.
//!
//! Two triggers (PHYSICS.md §3.4, ALGORITHMS.md):
//! - a window of `W = max(1000, 10 N)` collisions spans less than `1e-7` of the time the
//!   same number of collisions took on average so far in the run (the collision rate
//!   jumped by seven orders of magnitude: a collapsing cluster, not a gas);
//! - more than `100 000` consecutive collisions without time advancing at all;
//! - more than `10 000` consecutive wall contacts of one disk without time advancing (a
//!   wall rule that leaves a disk moving into the wall, or an inelastic disk coming to
//!   rest on a floor under gravity without the TC model).
//!
//! Does not guarantee: a collapse that develops slowly (the rate growing by less than
//! `10⁷` within one window) is caught only once it accelerates; the run stays correct
//! meanwhile, just slow.

use crate::error::RunError;

const RING: usize = 256;

/// Collapse watchdog state.
#[derive(Clone, Debug)]
pub struct Watchdog {
    window: u64,
    in_window: u64,
    window_start: f64,
    first: Option<f64>,
    total: u64,
    zero_run: u64,
    last_t: f64,
    ring: Vec<(u32, u32)>,
    ring_pos: usize,
    /// The last wall contact (particle, time) and how many in a row repeated it. Not
    /// checkpointed: a restart only starts the count afresh.
    wall_last: (u32, f64),
    wall_run: u32,
}

/// Consecutive wall contacts of one disk at one instant that end the run.
const WALL_RUN: u32 = 10_000;

impl Watchdog {
    /// A watchdog for `n` particles.
    pub fn new(n: usize) -> Self {
        Watchdog {
            window: 1000u64.max(10 * n as u64),
            in_window: 0,
            window_start: 0.0,
            first: None,
            total: 0,
            zero_run: 0,
            last_t: f64::NEG_INFINITY,
            ring: vec![(u32::MAX, u32::MAX); RING],
            ring_pos: 0,
            wall_last: (u32::MAX, f64::NEG_INFINITY),
            wall_run: 0,
        }
    }

    /// Records a wall contact of `i` at absolute time `t` (event index `event`).
    ///
    /// # Errors
    /// [`RunError::Collapse`] naming the disk after more than 10 000 contacts of it in a
    /// row at one instant.
    #[inline]
    pub fn wall_contact(&mut self, i: usize, t: f64, event: u64) -> Result<(), RunError> {
        if self.wall_last == (i as u32, t) {
            self.wall_run += 1;
            if self.wall_run > WALL_RUN {
                return Err(RunError::Collapse {
                    event,
                    time: t,
                    what: format!(
                        "disk {i} met a wall {WALL_RUN} times in a row without time advancing \
                         (it keeps moving into the wall: an inelastic disk coming to rest on a fixed wall needs the TC model; \
                         one at rest in the frame of a vibrating wall that accelerates into it faster than gravity rides it, \
                         a lasting contact no event-driven engine holds: make that wall elastic)"
                    ),
                });
            }
        } else {
            self.wall_last = (i as u32, t);
            self.wall_run = 0;
        }
        Ok(())
    }

    /// Records a collision of `i` and `j` at absolute time `t` (event index `event`).
    #[inline]
    pub fn collision(&mut self, i: usize, j: usize, t: f64, event: u64) -> Result<(), RunError> {
        self.ring[self.ring_pos] = (i as u32, j as u32);
        self.ring_pos = (self.ring_pos + 1) % RING;
        self.total += 1;
        if t == self.last_t {
            self.zero_run += 1;
            if self.zero_run > 100_000 {
                return Err(self.error(
                    event,
                    t,
                    format!(
                        "{} consecutive collisions without time advancing",
                        self.zero_run
                    ),
                ));
            }
        } else {
            self.zero_run = 0;
        }
        self.last_t = t;
        let first = *self.first.get_or_insert(t);
        if self.in_window == 0 {
            self.window_start = t;
        }
        self.in_window += 1;
        if self.in_window == self.window {
            let span = t - self.window_start;
            let mean = (t - first) / self.total as f64 * self.window as f64;
            if self.total > 2 * self.window && span < 1e-7 * mean {
                return Err(self.error(
                    event,
                    t,
                    format!(
                        "the last {} collisions took {span:.3e} time units, against {mean:.3e} on average",
                        self.window
                    ),
                ));
            }
            self.in_window = 0;
        }
        Ok(())
    }

    fn error(&self, event: u64, time: f64, why: String) -> RunError {
        let mut freq: std::collections::BTreeMap<u32, u32> = Default::default();
        for &(a, b) in &self.ring {
            if a != u32::MAX {
                *freq.entry(a).or_default() += 1;
                *freq.entry(b).or_default() += 1;
            }
        }
        let mut v: Vec<(u32, u32)> = freq.into_iter().collect();
        v.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let names: Vec<String> = v
            .iter()
            .take(8)
            .map(|(p, c)| format!("{p} ({c} of the last {RING} collisions)"))
            .collect();
        RunError::Collapse {
            event,
            time,
            what: format!("{why}; particles involved: {}", names.join(", ")),
        }
    }
}

impl crate::core::persist::Persist for Watchdog {
    fn save(&self, w: &mut crate::core::persist::Writer) {
        w.tag(b"WDOG");
        w.u64(self.window);
        w.u64(self.in_window);
        w.f64(self.window_start);
        w.u64(self.first.is_some() as u64);
        w.f64(self.first.unwrap_or(0.0));
        w.u64(self.total);
        w.u64(self.zero_run);
        w.f64(self.last_t);
        w.u64(self.ring_pos as u64);
        for &(a, b) in &self.ring {
            w.u32(a);
            w.u32(b);
        }
    }
    fn load(
        &mut self,
        r: &mut crate::core::persist::Reader,
    ) -> Result<(), crate::core::persist::CheckpointError> {
        r.tag(b"WDOG")?;
        self.window = r.u64()?;
        self.in_window = r.u64()?;
        self.window_start = r.f64()?;
        let has_first = r.u64()? != 0;
        let first = r.f64()?;
        self.first = has_first.then_some(first);
        self.total = r.u64()?;
        self.zero_run = r.u64()?;
        self.last_t = r.f64()?;
        self.ring_pos = (r.u64()? as usize) % RING;
        for slot in &mut self.ring {
            *slot = (r.u32()?, r.u32()?);
        }
        Ok(())
    }
}

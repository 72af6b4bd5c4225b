//! When a run samples: at fixed intervals of simulated time, or in collision units.
//!
//! In the homogeneous cooling state `T(t) = T0/(1 + t/t0)²`, so a fixed interval in time
//! costs `∝ 1/√T` samples per collision: a gas that cools 10⁴-fold spends ~100× more work
//! sampling than colliding (PHYSICS.md §10.1). Collision units follow the gas: with
//! `C = 2 × collisions / N` (collisions per particle) a sample every `ΔC` costs the same
//! per collision at every temperature.
//!
//! A collision instant is exact: the sample is taken at the time of the collision that
//! completes the count, with that collision's outcome, before any later event.

use crate::core::persist::{CheckpointError, Reader, Writer};
use serde::Serialize;

/// A sampling schedule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Schedule {
    /// Every `interval` of simulated time, the first at the start of sampling.
    Time {
        /// Simulated time between samples.
        interval: f64,
    },
    /// Every `every` collisions per particle, the first at the start of sampling:
    /// `C_k = C_start + k·every`.
    Collisions {
        /// Collisions per particle between samples.
        every: f64,
    },
    /// Logarithmic in collisions per particle counted from the start of sampling: a
    /// sample at the start, then at `C − C_start = first·factor^k`, `k = 0, 1, …`
    /// (instants that fall on the same collision are taken once).
    LogCollisions {
        /// First offset in collisions per particle.
        first: f64,
        /// Ratio of successive offsets (> 1).
        factor: f64,
    },
}

impl Schedule {
    /// Whether the schedule counts collisions (rather than time).
    pub fn in_collisions(&self) -> bool {
        !matches!(self, Schedule::Time { .. })
    }

    /// The scene-file key that sets this schedule.
    pub fn key(&self) -> &'static str {
        match self {
            Schedule::Time { .. } => "run.sample_interval",
            Schedule::Collisions { .. } => "run.sample_every_collisions",
            Schedule::LogCollisions { .. } => "run.sample_log_collisions",
        }
    }
}

/// The state of a [`Schedule`] in a run: the next due time (finite once a collision
/// instant is reached, or always for a time schedule) and the collision count.
#[derive(Clone, Debug)]
pub struct Clock {
    schedule: Schedule,
    /// `N/2`: collisions per unit of `C`.
    half_n: f64,
    /// Collision count (all collisions since the run began).
    count: u64,
    /// The count at the start of sampling.
    start: u64,
    /// Index of the next collision instant (`k` of the schedule).
    k: u64,
    /// Collision count of the next instant (`u64::MAX`: none armed).
    target: u64,
    /// Time of the next sample (infinite: waiting for a collision count).
    next: f64,
}

impl Clock {
    /// A clock for `n` particles whose first sample is due at `start_time`, with
    /// `collisions` already done.
    pub fn new(schedule: Schedule, n: usize, start_time: f64, collisions: u64) -> Self {
        Clock {
            schedule,
            half_n: n as f64 / 2.0,
            count: collisions,
            start: collisions,
            k: 0,
            target: u64::MAX,
            next: start_time,
        }
    }

    /// The schedule.
    pub fn schedule(&self) -> Schedule {
        self.schedule
    }

    /// Time of the next sample.
    #[inline(always)]
    pub fn next_due(&self) -> f64 {
        self.next
    }

    /// Collisions counted so far.
    pub fn collisions(&self) -> u64 {
        self.count
    }

    /// Collisions per particle so far, `2 × collisions / N`.
    pub fn collisions_per_particle(&self) -> f64 {
        self.count as f64 / self.half_n
    }

    /// Books one pair collision at time `t`; arms a sample at `t` when it completes the
    /// count of the next instant.
    #[inline(always)]
    pub fn collision(&mut self, t: f64) {
        self.count += 1;
        if self.count >= self.target {
            self.next = t;
            self.target = u64::MAX;
        }
    }

    /// The sample due at `t` was taken: schedules the next one.
    pub fn sampled(&mut self, t: f64) {
        match self.schedule {
            Schedule::Time { interval } => self.next = t + interval,
            _ => {
                self.next = f64::INFINITY;
                self.target = self.next_target();
            }
        }
    }

    /// The collision count of the next instant after the current count.
    fn next_target(&mut self) -> u64 {
        loop {
            let c = match self.schedule {
                Schedule::Time { .. } => return u64::MAX,
                Schedule::Collisions { every } => (self.k + 1) as f64 * every,
                Schedule::LogCollisions { first, factor } => first * factor.powi(self.k as i32),
            };
            self.k += 1;
            let target = self.start as f64 + (c * self.half_n).ceil();
            if !target.is_finite() || target >= u64::MAX as f64 {
                return u64::MAX;
            }
            let target = target as u64;
            if target > self.count {
                return target;
            }
        }
    }

    /// Shifts the stored time by `-offset` (time rebasing).
    pub fn rebase(&mut self, offset: f64) {
        self.next -= offset;
    }

    /// Writes the clock's state.
    pub fn save(&self, w: &mut Writer) {
        w.tag(b"CLK1");
        w.u64(self.count);
        w.u64(self.start);
        w.u64(self.k);
        w.u64(self.target);
        w.f64(self.next);
    }

    /// Reads the clock's state.
    ///
    /// # Errors
    /// A malformed checkpoint.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"CLK1")?;
        self.count = r.u64()?;
        self.start = r.u64()?;
        self.k = r.u64()?;
        self.target = r.u64()?;
        self.next = r.f64()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drives a clock through `collisions` collisions one time unit apart; returns the
    /// collision counts at which samples were taken.
    fn instants(s: Schedule, n: usize, collisions: u64) -> Vec<u64> {
        let mut c = Clock::new(s, n, 0.0, 0);
        let mut out = vec![];
        for k in 1..=collisions {
            let t = k as f64;
            // A sample due before this event is taken first, as the engine does.
            while c.next_due() <= t {
                out.push(c.collisions());
                let due = c.next_due();
                c.sampled(due);
            }
            c.collision(t);
        }
        out
    }

    #[test]
    fn linear_collision_schedule_samples_every_delta_c() {
        // N = 10: C = 0.5 is 2.5 → 3 collisions; C = 1 is 5.
        assert_eq!(
            instants(Schedule::Collisions { every: 0.5 }, 10, 21),
            vec![0, 3, 5, 8, 10, 13, 15, 18, 20]
        );
    }

    #[test]
    fn log_schedule_skips_instants_on_the_same_collision() {
        // N = 2: one collision per unit of C. Offsets 0.1, 0.2, 0.4, 0.8 all round up to
        // the first collision; then 1.6 → 2, 3.2 → 4, 6.4 → 7, 12.8 → 13.
        assert_eq!(
            instants(
                Schedule::LogCollisions {
                    first: 0.1,
                    factor: 2.0
                },
                2,
                14
            ),
            vec![0, 1, 2, 4, 7, 13]
        );
    }

    #[test]
    fn time_schedule_ignores_collisions() {
        let mut c = Clock::new(Schedule::Time { interval: 0.25 }, 4, 1.0, 7);
        assert_eq!(c.next_due(), 1.0);
        c.collision(0.5);
        c.sampled(1.0);
        assert_eq!(c.next_due(), 1.25);
        assert_eq!(c.collisions(), 8);
        assert_eq!(c.collisions_per_particle(), 4.0);
    }
}

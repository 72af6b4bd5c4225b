//! Brute-force reference engine for small N: every step examines all pairs (through
//! the 3^D nearest periodic images, nine for disks and 27 for spheres, fewer along walled
//! axes), all line crossings and all boundary contacts, and processes the earliest.
//! No cells, no queue, no stale events. It shares the state and the event processing
//! with the fast engine, so the two must agree event by event, bit for bit.

use crate::core::engine::{Observer, Physical};
use crate::core::seams::{Ballistic, Baths, Boundary, Flight, PairRule, Periodic};
use crate::core::system::System;
use crate::core::watchdog::Watchdog;
use crate::error::RunError;

/// The reference engine, in `D` dimensions (2 unless named).
pub struct Reference<P, B, F = Ballistic, W = Periodic, const D: usize = 2> {
    /// Particles and physics.
    pub sys: System<P, B, F, W, D>,
    /// Current time.
    pub now: f64,
    /// Physical events between time rebasings (0: never); must match the fast engine's.
    pub rebase_every: u64,
    since_rebase: u64,
    events: u64,
    watchdog: Watchdog,
    /// The image offsets around a pair's minimum image: −1, 0, 1 on each periodic axis (0
    /// between walls), the first axis varying slowest.
    offsets: Vec<[f64; D]>,
}

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    Reference<P, B, F, W, D>
{
    /// Wraps a system.
    pub fn new(sys: System<P, B, F, W, D>) -> Self {
        let n = sys.n();
        let mut offsets: Vec<[f64; D]> = vec![[0.0; D]];
        for axis in 0..D {
            let range = if sys.boundary.periodic(axis) {
                -1..=1
            } else {
                0..=0
            };
            offsets = offsets
                .iter()
                .flat_map(|o| {
                    range.clone().map(move |k| {
                        let mut o = *o;
                        o[axis] = k as f64;
                        o
                    })
                })
                .collect();
        }
        Reference {
            offsets,
            sys,
            now: 0.0,
            rebase_every: 200 * n.max(64) as u64,
            since_rebase: 0,
            events: 0,
            watchdog: Watchdog::new(n),
        }
    }

    /// Processes the next physical event; `None` if nothing will ever happen.
    ///
    /// Pairs are examined through the 3^D images around their minimum image at `now`.
    /// That finds every collision before the horizon `now + H`, `H = min(l)/(4 v_max,rel)`,
    /// since no separation changes by more than a quarter box in that time; if the
    /// earliest event found lies beyond the horizon, `now` moves to the horizon (no state
    /// changes) and the search repeats.
    pub fn step<O: Observer<D>>(&mut self, obs: &mut O) -> Result<Option<Physical<D>>, RunError> {
        loop {
            let vmax = (0..self.sys.n())
                .map(|i| {
                    let v = self.sys.velocity_at(i, self.now);
                    crate::core::kinematics::dot(v, v).sqrt()
                })
                .fold(0.0, f64::max);
            if vmax == 0.0 {
                return Ok(None);
            }
            // A sheared box: images across the sliding plane move at `U` besides.
            let vmax = vmax + self.sys.boundary.image_row(self.now).1.abs();
            let lmin = self.sys.l.iter().copied().fold(f64::INFINITY, f64::min);
            let horizon = self.now + lmin / (8.0 * vmax);
            match self.step_within(horizon, obs)? {
                Some(e) => return Ok(Some(e)),
                None => self.now = horizon,
            }
        }
    }

    fn step_within<O: Observer<D>>(
        &mut self,
        horizon: f64,
        obs: &mut O,
    ) -> Result<Option<Physical<D>>, RunError> {
        let n = self.sys.n();
        let mut best = (f64::INFINITY, usize::MAX, usize::MAX);
        for i in 0..n {
            if !P::COLLIDES {
                break;
            }
            for j in i + 1..n {
                if W::SHEAR {
                    // The nine images around the nearest sheared image: rows above and
                    // below, each at the x-image nearest in that row, and its neighbours.
                    let (s0, _) = self.sys.sheared_image_at(i, j, self.now);
                    for ds in -1..=1 {
                        let s = s0 + ds as f64;
                        let m0 = self.sys.sheared_x_image_at(i, j, self.now, s);
                        for dm in -1..=1 {
                            let t = self
                                .sys
                                .pair_time_sheared_image(i, j, s, m0 + dm as f64)
                                .max(self.now);
                            if t < best.0 {
                                best = (t, i, j);
                            }
                        }
                    }
                    continue;
                }
                let k0 = self.sys.image_at(i, j, self.now);
                for o in &self.offsets {
                    let k = std::array::from_fn(|a| k0[a] + o[a]);
                    let t = self.sys.pair_time_image(i, j, k).max(self.now);
                    if t < best.0 {
                        best = (t, i, j);
                    }
                }
            }
        }
        let mut one = None;
        for i in 0..n {
            let t = self.sys.line_time(i).max(self.now);
            if t < best.0 {
                best = (t, i, usize::MAX);
                one = Some((i, false));
            }
        }
        if W::CONTACTS {
            for i in 0..n {
                let t = self.sys.boundary_time(i).max(self.now);
                if t < best.0 {
                    best = (t, i, usize::MAX);
                    one = Some((i, true));
                }
            }
        }
        let (t, i, j) = best;
        if t > horizon {
            return Ok(None);
        }
        while obs.next_due() <= t {
            let due = obs.next_due();
            if let Some((w, i)) = self.sys.rule.spins() {
                obs.spins(due, w, i);
            }
            obs.sample(&self.sys.p, &self.sys.flight, due);
        }
        self.now = t;
        self.events += 1;
        let e = if let Some((i, wall)) = one {
            obs.before_event(i, &self.sys.p[i], &self.sys.flight, t);
            if wall && W::SHEAR {
                self.sys.boundary_contact(i, t);
                Physical::Crossing { i, t }
            } else if wall {
                let Some(hit) = self.sys.boundary_contact(i, t) else {
                    // A moving wall's search bound, not a contact: predict afresh.
                    return self.step_within(horizon, obs);
                };
                Physical::Boundary {
                    i,
                    t,
                    impulse: hit.impulse,
                    wall: hit.wall,
                }
            } else {
                self.sys.line_cross(i, t);
                Physical::Line { i, t }
            }
        } else {
            obs.before_event(i, &self.sys.p[i], &self.sys.flight, t);
            obs.before_event(j, &self.sys.p[j], &self.sys.flight, t);
            let (impulse, separation) = self.sys.collide(i, j, t);
            self.watchdog
                .collision(i, j, self.sys.time_offset + t, self.events)?;
            Physical::Collision {
                i,
                j,
                t,
                impulse,
                separation,
            }
        };
        obs.on_physical(e, &self.sys.p);
        self.since_rebase += 1;
        if self.rebase_every > 0 && self.since_rebase >= self.rebase_every {
            self.sys.rebase(self.now);
            obs.rebase(self.now);
            self.now = 0.0;
            self.since_rebase = 0;
        }
        Ok(Some(e))
    }
}

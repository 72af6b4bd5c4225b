//! The observer seam: what a run shows its observers, and when.

use crate::core::engine::Physical;
use crate::core::seams::{Baths, Boundary, Flight, PairRule};
use crate::core::system::{Particle, System};

/// Observers see the state at sampling times and every physical event, in `D`
/// dimensions (2 unless named). All methods default to nothing, so an observer pays only
/// for what it implements.
pub trait Observer<const D: usize = 2> {
    /// Time of the next sample (infinite: never).
    #[inline(always)]
    fn next_due(&self) -> f64 {
        f64::INFINITY
    }
    /// Takes the sample due at time `t`. Positions and velocities are virtual: each
    /// particle's stored state carried to `t` by the free flight
    /// ([`crate::core::seams::position_at`], [`crate::core::seams::velocity_at`]).
    fn sample<F: Flight<D>>(&mut self, _p: &[Particle<D>], _flight: &F, _t: f64) {}
    /// Angular velocities and moments of inertia of rough disks, given just before each
    /// [`Observer::sample`] (never for smooth disks).
    fn spins(&mut self, _t: f64, _omega: &[f64], _inertia: &[f64]) {}
    /// Takes the sample due at `t` with the whole system at hand (its tallies, its
    /// pair rule): what the engine calls. The default hands the spins of rough disks to
    /// [`Observer::spins`] and the particles to [`Observer::sample`]; in a sheared box,
    /// the particles at `t` with their peculiar velocities ([`System::peculiar_at`]), so
    /// that every observer measures the motion relative to the mean flow.
    fn sample_system<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        &mut self,
        sys: &System<P, B, F, W, D>,
        t: f64,
    ) {
        if let Some((w, i)) = sys.rule.spins() {
            self.spins(t, w, i);
        }
        if W::SHEAR {
            let mut p = Vec::new();
            sys.peculiar_at(t, &mut p);
            self.sample(&p, &sys.flight, t);
        } else {
            self.sample(&sys.p, &sys.flight, t);
        }
    }
    /// Whether the observer asks the run to end (checked after each event; a criterion
    /// met at a sample, such as a temperature reached).
    #[inline(always)]
    fn stop_requested(&self) -> bool {
        false
    }
    /// Called just before a physical event moves particle `i` (state `q`) to time `t` and changes its
    /// state: the flight from `q.t` (the stored state) to `t` is then complete. An
    /// observer of what happens along flights (plane crossings) counts it here.
    #[inline(always)]
    fn before_event<F: Flight<D>>(&mut self, _i: usize, _q: &Particle<D>, _flight: &F, _t: f64) {}
    /// Called after each physical event, with the particles as they are after it.
    #[inline(always)]
    fn on_physical(&mut self, _e: Physical<D>, _p: &[Particle<D>]) {}
    /// Shift stored times by `-offset`.
    fn rebase(&mut self, _offset: f64) {}
}

/// An observer that observes nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;
impl<const D: usize> Observer<D> for NoObserver {}

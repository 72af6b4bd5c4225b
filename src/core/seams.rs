//! The seams: the contracts through which effects plug into the event core, and the
//! zero-sized absent case of each. The core names no effect; it calls these traits, and
//! every engine is monomorphised over them, so an absent effect costs nothing.
//!
//! | seam | what it decides | absent case | effects |
//! |---|---|---|---|
//! | [`PairRule`] | what a collision does to the pair | (always present) | `effects::restitution`, `effects::rough` |
//! | [`Baths`] | one-particle events at fixed heights | [`NoBaths`] | `effects::lines` |
//! | [`Flight`] | motion between events; one-particle crossing times | [`Ballistic`] | `effects::gravity` |
//! | [`Boundary`] | images and wrapping per axis; wall contacts | [`Periodic`] | `effects::walls`, `effects::shear` |
//!
//! Pair predictions never ask the flight for a root: under any uniform field the
//! relative motion of two disks stays linear, so the pair rule of
//! [`crate::core::kinematics`] holds once both are brought to a common time with
//! [`Flight::displacement`] and [`Flight::velocity_after`].

use crate::core::kinematics;
use crate::core::particle::Particle;
use crate::core::persist::{CheckpointError, Reader, Writer};

/// One collision as the core hands it to a [`PairRule`]: the pair `a < b` at its
/// contact time `t`, their velocities and masses, and the separation `n = x_a − x_b`
/// (minimum image, not normalised), in `D` dimensions (2 unless named).
#[derive(Clone, Copy, Debug)]
pub struct Contact<const D: usize = 2> {
    /// Lower index.
    pub a: usize,
    /// Higher index.
    pub b: usize,
    /// Time of contact.
    pub t: f64,
    /// Velocity of `a` before.
    pub va: [f64; D],
    /// Velocity of `b` before.
    pub vb: [f64; D],
    /// Mass of `a`.
    pub ma: f64,
    /// Mass of `b`.
    pub mb: f64,
    /// Separation `x_a − x_b` at contact (minimum image).
    pub n: [f64; D],
}

/// What a [`PairRule`] made of a collision.
#[derive(Clone, Copy, Debug)]
pub struct PairOutcome<const D: usize = 2> {
    /// New velocity of `a`.
    pub v1: [f64; D],
    /// New velocity of `b`.
    pub v2: [f64; D],
    /// Normal relative velocity before, `(v_a − v_b)·n̂`.
    pub vn: f64,
    /// Energy lost (all degrees of freedom the rule keeps).
    pub energy_loss: f64,
    /// Normal restitution applied (the virial books `σ (1 + r) μ |v_n|`).
    pub r: f64,
}

/// A rule giving the restitution coefficient of each collision, in `D` dimensions (2
/// unless named).
pub trait PairRule<const D: usize = 2> {
    /// Whether disks collide at all; `false` only for [`crate::effects::Ghost`] (an ideal gas), and then
    /// the engines skip the pair scans, and with them the cell crossings, at compile time.
    const COLLIDES: bool = true;
    /// Restitution for a collision of `i` and `j` at time `t`; records what the rule needs.
    fn restitution(&mut self, i: usize, j: usize, t: f64) -> f64;
    /// Applies the collision of `c.a` and `c.b`: the new velocities and what the budget
    /// books. The default is the smooth rule of the paper's Eq. (1)
    /// ([`kinematics::collide`]) with [`PairRule::restitution`]; a rule that needs more
    /// (rough disks: tangential restitution, angular velocities and moments of inertia,
    /// kept per particle by the rule itself) overrides it.
    #[inline(always)]
    fn collide(&mut self, c: &Contact<D>) -> PairOutcome<D> {
        let r = self.restitution(c.a, c.b, c.t);
        let o = kinematics::collide(c.va, c.vb, c.ma, c.mb, c.n, r);
        PairOutcome {
            v1: o.v1,
            v2: o.v2,
            vn: o.vn,
            energy_loss: o.energy_loss,
            r,
        }
    }
    /// Sets up per-particle state from the initial particles (rough disks: species and
    /// spins); called once when the system is built.
    fn init(&mut self, _p: &[Particle<D>]) {}
    /// A bath line reset the velocity of `i` (crossing or after a collision) at the
    /// line's temperature; returns the energy the rule's own degrees of freedom gained
    /// (rough disks redraw the spin there). Smooth disks: nothing, zero.
    #[inline(always)]
    fn bath_reset(&mut self, _i: usize, _temperature: f64) -> f64 {
        0.0
    }
    /// Shift all stored times by `-offset` (time rebasing).
    fn rebase(&mut self, _offset: f64) {}
    /// Energy the rule keeps in degrees of freedom of its own (rough disks: the
    /// rotational energy `Σ I ω²/2`), for the energy budget; zero for smooth disks.
    fn internal_energy(&self) -> f64 {
        0.0
    }
    /// Angular velocities (`D(D − 1)/2` numbers per particle: one for a disk, three
    /// for a sphere) and moments of inertia (rough particles), for the observers;
    /// `None` for smooth ones.
    fn spins(&self) -> Option<(&[f64], &[f64])> {
        None
    }
    /// Rotational energy by species (rough disks; empty for smooth ones).
    fn rotational_energy_by_species(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Collisions the rule made elastic although `r < 1` (TC model).
    fn elastic_overrides(&self) -> u64 {
        0
    }
    /// Appends the rule's state to a checkpoint (stateless rules write nothing).
    fn save(&self, _w: &mut Writer) {}
    /// Restores what [`PairRule::save`] wrote.
    ///
    /// # Errors
    /// If the saved state does not fit.
    fn load(&mut self, _r: &mut Reader) -> Result<(), CheckpointError> {
        Ok(())
    }
}

/// Result of a bath reset: the energy it injected (may be negative).
pub type EnergyChange = f64;

/// One-particle events tied to horizontal lines (heat baths; planes in 3D), in `D`
/// dimensions (2 unless named): heights are along the last axis.
pub trait Baths<const D: usize = 2> {
    /// Whether this effect exists (for reporting only; never tested in the hot loop).
    const ACTIVE: bool;
    /// Sets up per-particle state from the initial heights `y`.
    fn init(&mut self, y: &[f64]);
    /// The particle moved vertically by `dy` in free flight.
    fn on_move(&mut self, i: usize, dy: f64);
    /// Absolute time of the next line crossing of particle `i`, from its state at time `t`
    /// with velocity `v` in the free flight `flight`; infinite if none. A pure function of
    /// the state.
    fn crossing_time<F: Flight<D>>(&self, i: usize, t: f64, v: [f64; D], flight: &F) -> f64;
    /// Applies the crossing of particle `i` (already moved to the line): sets `y` exactly on
    /// the line, resets the velocity by Eq. (2) and returns the energy injected.
    fn cross(&mut self, i: usize, mass: f64, y: &mut f64, v: &mut [f64; D]) -> EnergyChange;
    /// After a collision: resets `v` by Eq. (2) if the particle is within the reset distance
    /// of a line. Returns the energy injected, or `None` if not near a line.
    fn after_collision(&mut self, i: usize, mass: f64, v: &mut [f64; D]) -> Option<EnergyChange>;
    /// Index of the slab (region between consecutive lines) that particle `i` belongs to.
    fn slab(&self, i: usize) -> usize;
    /// Temperature of the line that made the last reset (crossing or after a collision).
    fn last_temperature(&self) -> f64 {
        0.0
    }
    /// Books the energy `de` the last reset injected (translation and spin) to its line.
    #[inline(always)]
    fn book(&mut self, _de: f64) {}
    /// Starts the per-line accounts of [`Baths::line_energies`] afresh at absolute time `t`
    /// (the start of production).
    fn mark(&mut self, _t: f64) {}
    /// Energy each line injected since [`Baths::mark`], and the absolute time of the mark.
    fn line_energies(&self) -> (Vec<f64>, f64) {
        (Vec::new(), 0.0)
    }
    /// Appends the per-particle state and the random stream's position to a checkpoint.
    fn save(&self, _w: &mut Writer) {}
    /// Restores what [`Baths::save`] wrote.
    ///
    /// # Errors
    /// If the saved state does not fit.
    fn load(&mut self, _r: &mut Reader) -> Result<(), CheckpointError> {
        Ok(())
    }
}

/// No baths: every method is a no-op.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoBaths;

impl<const D: usize> Baths<D> for NoBaths {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn init(&mut self, _y: &[f64]) {}
    #[inline(always)]
    fn on_move(&mut self, _i: usize, _dy: f64) {}
    #[inline(always)]
    fn crossing_time<F: Flight<D>>(&self, _i: usize, _t: f64, _v: [f64; D], _f: &F) -> f64 {
        f64::INFINITY
    }
    #[inline(always)]
    fn cross(&mut self, _i: usize, _m: f64, _y: &mut f64, _v: &mut [f64; D]) -> EnergyChange {
        0.0
    }
    #[inline(always)]
    fn after_collision(&mut self, _i: usize, _m: f64, _v: &mut [f64; D]) -> Option<EnergyChange> {
        None
    }
    #[inline(always)]
    fn slab(&self, _i: usize) -> usize {
        0
    }
}

/// Free flight between events (PHYSICS.md §6.3 for the uniform field), in `D` dimensions
/// (2 unless named). The state of a particle is stored at its own time; everything else
/// is asked of the flight.
pub trait Flight<const D: usize = 2>: Clone + std::fmt::Debug {
    /// Whether a force acts (for reporting only; never tested in the hot loop).
    const ACTIVE: bool;
    /// Displacement after a flight of `dt` with initial velocity `v`.
    fn displacement(&self, v: [f64; D], dt: f64) -> [f64; D];
    /// Velocity after a flight of `dt` with initial velocity `v`.
    fn velocity_after(&self, v: [f64; D], dt: f64) -> [f64; D];
    /// Position and velocity after a flight of `dt` from `x` with velocity `v` (not
    /// wrapped): `x + displacement` and [`Flight::velocity_after`], bit for bit.
    #[inline(always)]
    fn advance(&self, x: [f64; D], v: [f64; D], dt: f64) -> ([f64; D], [f64; D]) {
        let d = self.displacement(v, dt);
        (
            std::array::from_fn(|k| x[k] + d[k]),
            self.velocity_after(v, dt),
        )
    }
    /// Time until a coordinate moving along `axis` with velocity `v` (component along that
    /// axis) first leaves the interval `[−below, above]` around where it is now, and the
    /// side it leaves by (`+1` above, `−1` below); `(∞, 0)` if never. Negative distances
    /// count as zero (round-off at a boundary).
    fn exit_time(&self, axis: usize, v: f64, below: f64, above: f64) -> (f64, i8);
    /// The acceleration along `axis` (zero without a field).
    #[inline(always)]
    fn acceleration(&self, _axis: usize) -> f64 {
        0.0
    }
    /// Potential energy of a particle of mass `m` at `x` (zero without a field).
    #[inline(always)]
    fn potential(&self, _m: f64, _x: [f64; D]) -> f64 {
        0.0
    }
    /// Work the field does on a particle of mass `m` over a flight of displacement `d`
    /// (its kinetic-energy gain; zero without a field). Booked at every move, so the
    /// energy budget holds in a periodic box too, where the potential jumps at a wrap.
    #[inline(always)]
    fn work(&self, _m: f64, _d: [f64; D]) -> f64 {
        0.0
    }
}

/// Position of `q` at time `t` under `flight` (virtual; not wrapped).
#[inline(always)]
pub fn position_at<F: Flight<D>, const D: usize>(flight: &F, q: &Particle<D>, t: f64) -> [f64; D] {
    flight.advance(q.x, q.v, t - q.t).0
}

/// Velocity of `q` at time `t` under `flight` (virtual).
#[inline(always)]
pub fn velocity_at<F: Flight<D>, const D: usize>(flight: &F, q: &Particle<D>, t: f64) -> [f64; D] {
    flight.velocity_after(q.v, t - q.t)
}

/// Straight-line flight at constant velocity (no field).
#[derive(Clone, Copy, Debug, Default)]
pub struct Ballistic;

impl<const D: usize> Flight<D> for Ballistic {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn displacement(&self, v: [f64; D], dt: f64) -> [f64; D] {
        v.map(|c| c * dt)
    }
    #[inline(always)]
    fn velocity_after(&self, v: [f64; D], _dt: f64) -> [f64; D] {
        v
    }
    #[inline(always)]
    fn advance(&self, x: [f64; D], v: [f64; D], dt: f64) -> ([f64; D], [f64; D]) {
        (std::array::from_fn(|k| x[k] + v[k] * dt), v)
    }
    #[inline(always)]
    fn exit_time(&self, _axis: usize, v: f64, below: f64, above: f64) -> (f64, i8) {
        if v > 0.0 {
            (above.max(0.0) / v, 1)
        } else if v < 0.0 {
            (below.max(0.0) / -v, -1)
        } else {
            (f64::INFINITY, 0)
        }
    }
}

/// What a boundary contact did: the energy it injected (negative if it removed energy)
/// and the momentum it gave the particle (for the mechanical pressure on the wall).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryContact<const D: usize = 2> {
    /// Energy injected.
    pub energy: f64,
    /// Momentum given to the particle.
    pub impulse: [f64; D],
    /// Which wall: `2·axis + side` (side 0 at coordinate 0, 1 at the box length).
    pub wall: u8,
}

impl<const D: usize> Default for BoundaryContact<D> {
    fn default() -> Self {
        BoundaryContact {
            energy: 0.0,
            impulse: [0.0; D],
            wall: 0,
        }
    }
}

/// The box's edges, per axis: periodic (minimum images, wrapping) or walls, which are
/// one more kind of one-particle event; in `D` dimensions (2 unless named).
pub trait Boundary<const D: usize = 2>: Clone + std::fmt::Debug {
    /// Whether there are contact events at all; `false` for a periodic box, and then the
    /// engines compile them out.
    const CONTACTS: bool;
    /// Whether both axes are periodic (then [`Boundary::image_shift`] must be the minimum
    /// image, [`kinematics::image_shift`], and the pair scan calls that directly).
    const ALL_PERIODIC: bool = false;
    /// Whether the box is sheared (Lees–Edwards: the image rows above and below slide
    /// along x; PHYSICS-SHEAR.md §1). Then pairs take their images from
    /// [`Boundary::image_row`], the contacts are crossings of the sliding plane that map
    /// position and velocity, and the engines scan a boundary row's whole opposite row;
    /// every such path is compiled only where this is `true`.
    const SHEAR: bool = false;
    /// Whether `axis` is periodic (the reference engine looks through images only there).
    fn periodic(&self, axis: usize) -> bool;
    /// The image row above the box at time `t` (rebased frame): its offset `Δx(t)` along
    /// x in `[0, l_x)` and its velocity `U = γ̇ l_z`; `(0, 0)` unless sheared.
    #[inline(always)]
    fn image_row(&self, _t: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
    /// The shear rate `γ̇` of the mean flow `u = γ̇ z x̂` (zero unless sheared).
    #[inline(always)]
    fn shear_rate(&self) -> f64 {
        0.0
    }
    /// Image shift `k` (in box lengths `l`) making `d + k l` the separation to use along
    /// `axis`: the minimum image on a periodic axis, zero between walls.
    fn image_shift(&self, axis: usize, d: f64, l: f64) -> f64;
    /// A coordinate brought back into `[0, l)` along `axis` after free flight.
    fn wrap(&self, axis: usize, x: f64, l: f64) -> f64;
    /// Absolute time of particle `i`'s next contact with the boundary from its stored
    /// state; infinite if none. A pure function of the state (and of the boundary's own
    /// clock, for a moving wall).
    #[inline(always)]
    fn contact_time<F: Flight<D>>(&self, _i: usize, _q: &Particle<D>, _flight: &F) -> f64 {
        f64::INFINITY
    }
    /// Applies the contact of particle `i` (already moved to the contact time): new
    /// velocity, position exactly at contact distance. `None` if the disk touches no wall
    /// at this time: the time was a bound from a root search that had not converged (a
    /// moving wall), and the event only re-predicts.
    #[inline(always)]
    fn contact<F: Flight<D>>(
        &mut self,
        _i: usize,
        _mass: f64,
        _q: &mut Particle<D>,
        _flight: &F,
    ) -> Option<BoundaryContact<D>> {
        None
    }
    /// Whether a disk centre at `x` (radius `radius`) at time `t` lies beyond the
    /// boundary by more than `tol` (a missed contact), for the state checker; `None` if
    /// not.
    #[inline(always)]
    fn violation(&self, _x: [f64; D], _radius: f64, _t: f64, _tol: f64) -> Option<String> {
        None
    }
    /// Contacts the TC model made elastic (zero unless the boundary applies it).
    fn elastic_overrides(&self) -> u64 {
        0
    }
    /// Shift stored times by `-offset` (time rebasing; a moving wall keeps its phase).
    fn rebase(&mut self, _offset: f64) {}
    /// Appends the boundary's state to a checkpoint (a periodic box writes nothing).
    fn save(&self, _w: &mut Writer) {}
    /// Restores what [`Boundary::save`] wrote.
    ///
    /// # Errors
    /// If the saved state does not fit.
    fn load(&mut self, _r: &mut Reader) -> Result<(), CheckpointError> {
        Ok(())
    }
}

/// Periodic along every axis: no contacts, minimum images, wrapping.
#[derive(Clone, Copy, Debug, Default)]
pub struct Periodic;

impl<const D: usize> Boundary<D> for Periodic {
    const CONTACTS: bool = false;
    const ALL_PERIODIC: bool = true;
    #[inline(always)]
    fn periodic(&self, _axis: usize) -> bool {
        true
    }
    #[inline(always)]
    fn image_shift(&self, _axis: usize, d: f64, l: f64) -> f64 {
        kinematics::image_shift(d, l)
    }
    #[inline(always)]
    fn wrap(&self, _axis: usize, x: f64, l: f64) -> f64 {
        kinematics::wrap(x, l)
    }
}

//! The effects a scene can name, each a type that implements one of the core's seams
//! ([`crate::core::seams`]): pair rules ([`restitution`], [`rough`]), one-particle events
//! ([`lines`]), the flight under a field ([`gravity`]) and boundaries ([`walls`], the sheared
//! box of [`shear`]); size
//! distributions are drawn when the scene is read ([`crate::io::sizes`]). The engine is
//! generic over them, so a scene compiles to exactly the effects it names and an absent
//! effect is a zero-sized no-op that the compiler removes from the hot loop (static
//! dispatch, no run-time flags).
//!
//! Adding an effect: a new file here implementing the seam it plugs into, its scene keys
//! in [`crate::io::scene`], and its arm in [`crate::run::dispatch`].

pub mod gravity;
pub mod lines;
pub mod restitution;
pub mod rough;
pub mod shear;
pub mod walls;

pub use crate::core::seams::{
    Ballistic, Baths, Boundary, BoundaryContact, EnergyChange, Flight, NoBaths, PairRule, Periodic,
};
pub use gravity::Gravity;
pub use lines::{BathLine, Lines, SignMode, dynamics_rng};
pub use restitution::{Constant, Elastic, Ghost, Tc};
pub use rough::Rough;
pub use shear::LeesEdwards;
pub use walls::{Wall, WallPair, Walls, walls_rng};

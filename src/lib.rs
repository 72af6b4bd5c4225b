//! granular-edmd: an exact event-driven simulator of smooth inelastic hard disks in a
//! periodic 2D box driven by heat-bath lines (Luding, Strauss & McNamara 2000), with the
//! checks that show it is right.
//!
//! A small core ([`engine`], [`queue`], [`cells`], [`system`]) with pluggable physics
//! ([`physics`]: pair rules and bath lines) and observers ([`observe`]); kinematics as
//! pure functions ([`kinematics`]); scenes as validated TOML ([`scene`]).
#![warn(missing_docs)]

pub mod core;
pub mod effects;
pub mod error;
pub mod io;
pub mod observe;
pub mod plots;
pub mod run;
pub mod studies;
pub mod sweep;

//! granular-edmd: an exact event-driven simulator of smooth inelastic hard disks in a
//! periodic 2D box driven by heat-bath lines (Luding, Strauss & McNamara 2000), with the
//! checks that show it is right.
//!
//! A small core ([`engine`], [`queue`], [`cells`], [`system`]) with pluggable physics
//! ([`physics`]: pair rules and bath lines) and observers ([`observe`]); kinematics as
//! pure functions ([`kinematics`]); scenes as validated TOML ([`scene`]).
#![warn(missing_docs)]

pub mod accuracy;
pub mod bench;
pub mod cells;
pub mod checkpoint;
pub mod engine;
pub mod error;
pub mod flow;
pub mod golden;
pub mod init;
pub mod kinematics;
pub mod mem;
pub mod observe;
pub mod output;
pub mod paper;
pub mod physics;
pub mod plots;
pub mod queue;
pub mod reference;
pub mod run;
pub mod scene;
pub mod stats;
pub mod sweep;
pub mod system;
pub mod theory;
pub mod validate;
pub mod watchdog;

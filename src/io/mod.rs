//! Input and output: scenes, checkpoints, output files.
mod box_keys;
pub mod checkpoint;
mod gravity_keys;
mod observe_keys;
pub mod output;
pub mod rough;
mod run_keys;
pub mod scene;
mod shear_keys;
pub use shear_keys::ShearSpec;
pub mod sizes;
pub mod species;
mod wall_keys;

//! Input and output: scenes, checkpoints, output files.
pub mod checkpoint;
pub mod output;
pub mod rough;
pub mod scene;
pub mod sizes;
pub mod species;
mod wall_keys;

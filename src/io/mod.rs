//! Input and output: scenes, checkpoints, output files.
pub mod checkpoint;
pub mod output;
pub mod rough;
pub mod scene;
mod wall_keys;

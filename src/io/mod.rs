//! Input and output: scenes, checkpoints, output files.
pub mod checkpoint;
pub mod output;
pub mod scene;

//! Studies: the validation suite, the accuracy study, golden profiles, the paper's
//! figures, benchmarks and the theory formulas they compare against.
pub mod accuracy;
pub mod bench;
pub mod golden;
pub mod paper;
pub mod theory;
pub mod validate;

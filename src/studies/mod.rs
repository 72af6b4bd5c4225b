//! Studies: the validation suite, the accuracy study, golden profiles, the paper's
//! figures and benchmarks (the theory they compare against is [`crate::theory`]).
pub mod accuracy;
pub mod bench;
pub mod golden;
pub mod paper;
pub mod validate;

//! The event core: kinematics, cells (and a mixture's two-level grid), queue, particle state, the event loop, the
//! brute-force reference engine, the watchdog, and the seams the effects plug into;
//! and the CPU clock the benchmarks read.
pub mod cells;
pub mod cpu;
pub mod draw;
pub mod engine;
pub mod kinematics;
pub mod mem;
pub mod mixgrid;
pub mod particle;
pub mod persist;
pub mod queue;
pub mod reference;
pub mod seams;
pub mod sum;
pub mod system;
pub mod watchdog;

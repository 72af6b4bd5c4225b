//! granular-edmd: an exact event-driven simulator of inelastic hard disks in a 2D box
//! driven by heat-bath lines (Luding, Strauss & McNamara 2000), with the checks that
//! show it is right.
//!
//! # Layers
//! Imports run downwards only; the core defines the seams, the effects implement them,
//! and nothing in the core names an effect. Only [`run`] names both.
//!
//! | folder | what lives there |
//! |---|---|
//! | [`core`] | the event loop ([`core::engine`]), the tournament-tree queue, cells, the particle state and event processing ([`core::system`]), kinematics as pure functions, the brute-force reference engine, the collapse watchdog, the checkpoint primitives, and the seams ([`core::seams`]): pair rule, baths, free flight, boundary |
//! | [`effects`] | one file per effect behind a seam: restitution rules (elastic, constant, TC model, the ideal gas), rough disks, bath lines, gravity, and hard, thermal and vibrating walls |
//! | [`observe`] | observers fed by the engine (slice profiles, XYZ frames, event log), flow-mode fits and statistics (blocking, standard errors) |
//! | [`io`] | scenes (TOML → validated parameters), checkpoint files, output files written atomically |
//! | [`run`] | a scene compiled to one monomorphised engine ([`run::dispatch`]), initial placement, warm-up and production, checkpointing |
//! | [`theory`] | the theory every check compares against (closed forms of PHYSICS.md, kinetic theory of the profiles and the `edmd theory` solver), one place for tests, studies and reports |
//! | [`studies`] | the validation suite (one file per check group), the accuracy study, golden profiles, the paper's figures, benchmarks |
//! | [`plots`] | SVG figures without system fonts |
//! | [`sweep`] | grids of runs: plan, tasks (Slurm, GNU parallel, threads), merge |
//!
//! # One event through the layers
//! 1. [`run::dispatch`] turns the scene's effects into types, e.g. `Constant` restitution
//!    with `Lines`, straight flight in a periodic box: `Engine<Constant, Lines>`.
//! 2. [`core::engine::Engine::step`] pops the particle with the earliest event from the
//!    queue. Observers due before it sample the state first (positions carried by the
//!    free flight, [`core::seams::Flight`]).
//! 3. For a collision, [`core::system::System::collide`] moves both disks to the contact
//!    time, hands the pair to the rule ([`core::seams::PairRule::collide`]: Eq. (1) with
//!    the rule's restitution) and books energy and virial; the baths
//!    ([`core::seams::Baths::after_collision`]) reset a disk next to a line.
//! 4. The engine re-predicts both disks: pair times over the nine neighbour cells
//!    ([`core::kinematics`]'s stable rule), the cell crossing and the line crossing through
//!    the flight ([`core::seams::Flight::exit_time`]), a wall contact through the
//!    boundary ([`core::seams::Boundary::contact_time`]); the earliest goes back into the
//!    queue.
//! 5. The observers see the event ([`core::engine::Observer::on_physical`]), the watchdog
//!    counts it, the optional checker looks at the two disks, and times are rebased now
//!    and then.
//!
//! A line crossing, a cell crossing and a wall contact take the same path with one
//! particle.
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
pub mod theory;

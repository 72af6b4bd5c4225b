//! Typed errors of the library. Run-time failures carry the event index and the time.

use thiserror::Error;

/// A scene file or parameter set that cannot be simulated.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// The file is not valid TOML, or a key is unknown, missing or of the wrong type.
    #[error("scene is not valid: {0}")]
    Parse(String),
    /// A field has a value outside its allowed range.
    #[error("scene field `{field}`: {reason}")]
    Field {
        /// Dotted path of the field, e.g. `species[1].radius`.
        field: String,
        /// Why the value is rejected.
        reason: String,
    },
}

impl SceneError {
    pub(crate) fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        SceneError::Field {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// A failure during a run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RunError {
    /// The initial state could not be built (for example, the packing cannot be placed).
    #[error("initial state: {0}")]
    Init(String),
    /// The state checker found overlapping disks or non-finite values.
    #[error("state check failed at event {event}, time {time:.12e}: {what}")]
    State {
        /// Index of the event after which the check failed.
        event: u64,
        /// Simulation time of that event.
        time: f64,
        /// What is wrong, in physical terms.
        what: String,
    },
    /// Inelastic collapse: collisions pile up in a vanishing time span.
    #[error(
        "inelastic collapse detected at event {event}, time {time:.12e}: {what}; \
         use the TC model (collisions.tc) or a larger restitution"
    )]
    Collapse {
        /// Index of the event at which the watchdog fired.
        event: u64,
        /// Simulation time.
        time: f64,
        /// The particles involved and the rate that triggered the watchdog.
        what: String,
    },
    /// A checkpoint could not be written, or does not fit the scene it is resumed with.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// An output written during the run (frames) could not be written.
    #[error("output: {0}")]
    Output(String),
}

//! Checkpoints: the complete state of a run, written so that a run restarted from one
//! continues **bit-identically** to a run that never stopped.
//!
//! What makes that possible: the state changes only at physical events and every
//! predicted event time is a pure function of the stored particle states
//! ([`crate::core::system`]). The event queue, the cell lists and the stored candidates are
//! therefore *derived* data; a restart rebuilds them from the particles at the
//! checkpoint's time and finds the same sequence of physical events. Everything that
//! is not derived is saved exactly: every `f64` as its bit pattern (so infinities,
//! negative zeros and the last ulp survive), the compensated sums with their
//! compensation terms, the random stream's position, the observers' block sums and
//! the time-rebasing schedule.
//!
//! # File format (version 4)
//! ```text
//! "EDMDCKPT"                 8 bytes magic
//! format version             u32 little-endian (4; earlier versions are refused:
//!                             3 lacked a sheared box's net crossing mass, 2 the
//!                             transients' state, 1 the pressure observer's plane
//!                             crossings)
//! header length              u64 LE, then the header: UTF-8 JSON (CheckpointHeader)
//! body length                u64 LE, then the body: the binary state, little-endian
//! FNV-1a 64 of the body      u64 LE
//! ```
//! The header is readable by any JSON tool; it holds the scene file's text, the
//! effective seed and collision targets, the crate version and commit that wrote it.
//! A truncated or corrupted file is refused with a message, never half-loaded.

pub use crate::core::persist::{CheckpointError, Persist, Reader, Writer};
use serde::{Deserialize, Serialize};
use std::path::Path;

const MAGIC: &[u8; 8] = b"EDMDCKPT";
/// Checkpoint format version written by this build.
pub const FORMAT_VERSION: u32 = 4;

/// Readable part of a checkpoint.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct CheckpointHeader {
    /// Crate version that wrote it.
    pub version: String,
    /// Git commit that wrote it.
    pub commit: String,
    /// Scene name.
    pub scene: String,
    /// The scene file's text, verbatim.
    pub scene_text: String,
    /// Effective seed.
    pub seed: u64,
    /// Effective warm-up collisions.
    pub warmup_collisions: u64,
    /// Effective production collisions.
    pub collisions: u64,
    /// `"warmup"` or `"production"`.
    pub phase: String,
    /// Collisions done when it was written.
    pub collisions_done: u64,
    /// Absolute simulation time when it was written.
    pub sim_time: f64,
    /// Wall seconds spent so far (all segments of the run).
    pub wall_seconds: f64,
    /// CPU seconds of the run's thread so far (all segments; 0 in checkpoints written
    /// before it was recorded).
    #[serde(default)]
    pub cpu_seconds: f64,
    /// Why it was written: `"interval"`, `"interrupt"` or `"end"`.
    pub reason: String,
}

/// FNV-1a, 64 bit.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The bytes of a checkpoint file.
pub fn encode(header: &CheckpointHeader, body: &[u8]) -> Vec<u8> {
    let h = serde_json::to_vec_pretty(header).expect("a header serialises");
    let mut out = Vec::with_capacity(body.len() + h.len() + 40);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(h.len() as u64).to_le_bytes());
    out.extend_from_slice(&h);
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
    out.extend_from_slice(&fnv1a(body).to_le_bytes());
    out
}

/// Splits checkpoint bytes into header and body, checking magic, version, lengths and
/// the checksum.
///
/// # Errors
/// [`CheckpointError::Format`] naming `path` and the problem.
pub fn decode(bytes: &[u8], path: &str) -> Result<(CheckpointHeader, Vec<u8>), CheckpointError> {
    let err = |reason: String| CheckpointError::Format {
        path: path.to_string(),
        reason,
    };
    if bytes.len() < 20 || &bytes[..8] != MAGIC {
        return Err(err("not an edmd checkpoint (wrong magic bytes)".into()));
    }
    let v = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if v != FORMAT_VERSION {
        return Err(err(format!(
            "format version {v}; this build reads version {FORMAT_VERSION}"
        )));
    }
    let mut r = Reader::new(&bytes[12..]);
    let hl = r.u64().map_err(|_| err("truncated header".into()))? as usize;
    let h = r.take(hl).map_err(|_| err("truncated header".into()))?;
    let header: CheckpointHeader =
        serde_json::from_slice(h).map_err(|e| err(format!("header is not valid: {e}")))?;
    let bl = r.u64().map_err(|_| err("truncated body".into()))? as usize;
    let body = r
        .take(bl)
        .map_err(|_| err(format!("truncated: the body should have {bl} bytes")))?;
    let sum = r.u64().map_err(|_| err("the checksum is missing".into()))?;
    if sum != fnv1a(body) {
        return Err(err("checksum mismatch: the file is corrupted".into()));
    }
    if !r.finished() {
        return Err(err("trailing bytes after the checksum".into()));
    }
    Ok((header, body.to_vec()))
}

/// Reads and checks a checkpoint file.
///
/// # Errors
/// [`CheckpointError::Format`] if the file cannot be read or is not a valid checkpoint.
pub fn read_file(path: &Path) -> Result<(CheckpointHeader, Vec<u8>), CheckpointError> {
    let bytes = std::fs::read(path).map_err(|e| CheckpointError::Format {
        path: path.display().to_string(),
        reason: format!("cannot read: {e}"),
    })?;
    decode(&bytes, &path.display().to_string())
}

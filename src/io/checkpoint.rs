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
//! # File format (version 1)
//! ```text
//! "EDMDCKPT"                 8 bytes magic
//! format version             u32 little-endian (1)
//! header length              u64 LE, then the header: UTF-8 JSON (CheckpointHeader)
//! body length                u64 LE, then the body: the binary state, little-endian
//! FNV-1a 64 of the body      u64 LE
//! ```
//! The header is readable by any JSON tool; it holds the scene file's text, the
//! effective seed and collision targets, the crate version and commit that wrote it.
//! A truncated or corrupted file is refused with a message, never half-loaded.

use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

const MAGIC: &[u8; 8] = b"EDMDCKPT";
/// Checkpoint format version written by this build.
pub const FORMAT_VERSION: u32 = 1;

/// A checkpoint that cannot be read or does not fit the scene.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CheckpointError {
    /// Not a checkpoint, a newer format, truncated, or failing its checksum.
    #[error("checkpoint {path}: {reason}")]
    Format {
        /// File.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// The state in the file does not match the scene it names.
    #[error("checkpoint does not fit the scene: {0}")]
    Mismatch(String),
}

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
    /// Why it was written: `"interval"`, `"interrupt"` or `"end"`.
    pub reason: String,
}

/// Appends little-endian values to a buffer.
#[derive(Default, Debug)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    /// A `u64`.
    pub fn u64(&mut self, x: u64) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    /// A `u32`.
    pub fn u32(&mut self, x: u32) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    /// An `f64`, as its bit pattern.
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    /// A length-prefixed slice of `f64`.
    pub fn f64s(&mut self, x: &[f64]) {
        self.u64(x.len() as u64);
        for &v in x {
            self.f64(v);
        }
    }
    /// A length-prefixed slice of `u64`.
    pub fn u64s(&mut self, x: &[u64]) {
        self.u64(x.len() as u64);
        for &v in x {
            self.u64(v);
        }
    }
    /// A length-prefixed slice of `u32`.
    pub fn u32s(&mut self, x: &[u32]) {
        self.u64(x.len() as u64);
        for &v in x {
            self.u32(v);
        }
    }
    /// A section tag (checked on reading, so a layout error is caught where it happens).
    pub fn tag(&mut self, t: &[u8; 4]) {
        self.buf.extend_from_slice(t);
    }
    /// The bytes written.
    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }
}

/// Reads what [`Writer`] wrote.
#[derive(Debug)]
pub struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

fn short() -> CheckpointError {
    CheckpointError::Mismatch("the state ends early".into())
}

impl<'a> Reader<'a> {
    /// A reader over `b`.
    pub fn new(b: &'a [u8]) -> Self {
        Reader { b, pos: 0 }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        let s = self.b.get(self.pos..self.pos + n).ok_or_else(short)?;
        self.pos += n;
        Ok(s)
    }
    /// A `u64`.
    pub fn u64(&mut self) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    /// A `u32`.
    pub fn u32(&mut self) -> Result<u32, CheckpointError> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    /// An `f64`.
    pub fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn len(&mut self, what: &str, expect: Option<usize>) -> Result<usize, CheckpointError> {
        let n = self.u64()? as usize;
        if let Some(e) = expect
            && n != e
        {
            return Err(CheckpointError::Mismatch(format!(
                "{what}: the checkpoint holds {n} values, the scene needs {e}"
            )));
        }
        if n > self.b.len() {
            return Err(short());
        }
        Ok(n)
    }
    /// A length-prefixed `f64` slice; `expect` checks its length.
    pub fn f64s(&mut self, what: &str, expect: Option<usize>) -> Result<Vec<f64>, CheckpointError> {
        let n = self.len(what, expect)?;
        (0..n).map(|_| self.f64()).collect()
    }
    /// A length-prefixed `u64` slice.
    pub fn u64s(&mut self, what: &str, expect: Option<usize>) -> Result<Vec<u64>, CheckpointError> {
        let n = self.len(what, expect)?;
        (0..n).map(|_| self.u64()).collect()
    }
    /// A length-prefixed `u32` slice.
    pub fn u32s(&mut self, what: &str, expect: Option<usize>) -> Result<Vec<u32>, CheckpointError> {
        let n = self.len(what, expect)?;
        (0..n).map(|_| self.u32()).collect()
    }
    /// Checks a section tag.
    pub fn tag(&mut self, t: &[u8; 4]) -> Result<(), CheckpointError> {
        let got = self.take(4)?;
        if got != t {
            return Err(CheckpointError::Mismatch(format!(
                "expected section {:?}, found {:?} (the checkpoint was written for other effects)",
                String::from_utf8_lossy(t),
                String::from_utf8_lossy(got)
            )));
        }
        Ok(())
    }
    /// Whether everything was read.
    pub fn finished(&self) -> bool {
        self.pos == self.b.len()
    }
}

/// State that a checkpoint saves and restores exactly.
pub trait Persist {
    /// Appends the state.
    fn save(&self, w: &mut Writer);
    /// Replaces the state by the saved one. The object must have been built from the same
    /// scene (sizes are checked).
    ///
    /// # Errors
    /// [`CheckpointError::Mismatch`] if the saved state does not fit.
    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError>;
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

impl Persist for crate::observe::stats::NeumaierSum {
    fn save(&self, w: &mut Writer) {
        let (s, c) = self.parts();
        w.f64(s);
        w.f64(c);
    }
    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        let s = r.f64()?;
        let c = r.f64()?;
        *self = crate::observe::stats::NeumaierSum::from_parts(s, c);
        Ok(())
    }
}

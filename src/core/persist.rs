//! The exact binary state of a run: little-endian writer and reader, and the
//! [`Persist`] contract every piece of state implements (the file around it is
//! [`crate::io::checkpoint`]). Every `f64` goes as its bit pattern, so a restored state
//! is the saved one bit for bit.

use thiserror::Error;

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
    /// The next `n` bytes.
    ///
    /// # Errors
    /// If fewer remain.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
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

impl Persist for crate::core::sum::NeumaierSum {
    fn save(&self, w: &mut Writer) {
        let (s, c) = self.parts();
        w.f64(s);
        w.f64(c);
    }
    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        let s = r.f64()?;
        let c = r.f64()?;
        *self = crate::core::sum::NeumaierSum::from_parts(s, c);
        Ok(())
    }
}

/// Appends a ChaCha8 stream: seed, stream number and its 128-bit word position
/// (rand_chacha's `get_word_pos`/`set_word_pos` restore it exactly).
pub fn save_chacha(w: &mut Writer, rng: &rand_chacha::ChaCha8Rng) {
    for c in rng.get_seed().chunks_exact(8) {
        w.u64(u64::from_le_bytes(c.try_into().expect("8 bytes")));
    }
    w.u64(rng.get_stream());
    let pos = rng.get_word_pos();
    w.u64(pos as u64);
    w.u64((pos >> 64) as u64);
}

/// Reads what [`save_chacha`] wrote.
///
/// # Errors
/// If the data end early.
pub fn load_chacha(r: &mut Reader) -> Result<rand_chacha::ChaCha8Rng, CheckpointError> {
    use rand::SeedableRng;
    let mut seed = [0u8; 32];
    for c in seed.chunks_exact_mut(8) {
        c.copy_from_slice(&r.u64()?.to_le_bytes());
    }
    let stream = r.u64()?;
    let lo = r.u64()? as u128;
    let hi = r.u64()? as u128;
    let mut rng = rand_chacha::ChaCha8Rng::from_seed(seed);
    rng.set_stream(stream);
    rng.set_word_pos(lo | (hi << 64));
    Ok(rng)
}

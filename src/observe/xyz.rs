//! Extended XYZ frames of a run ([`XyzFrames`]).

use crate::core::engine::Observer;
use crate::core::seams::{Flight, position_at, velocity_at};
use crate::core::system::{Particle, wrap};

/// Extended XYZ frames (readable by OVITO and ASE) every `interval` of simulated time:
/// per disk `species x y z radius vx vy vz` with `z = vz = 0`, the box as `Lattice`,
/// periodic in x and y (spheres, [`XyzFrames::with_depth`]: three coordinates, the
/// paper's vertical z the third, periodic in all three), and the absolute time in the
/// comment line; rough disks add their
/// angular velocity `omega` (counter-clockwise) as a last column. Frames are written to
/// `.NAME.partial` beside the target and renamed into place by [`XyzFrames::finish`].
#[derive(Debug)]
pub struct XyzFrames {
    next: f64,
    interval: f64,
    offset: f64,
    names: Vec<String>,
    l: [f64; 2],
    /// `key=value` pairs added to every comment line (provenance).
    info: String,
    path: std::path::PathBuf,
    partial: std::path::PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
    bytes: u64,
    frames: u64,
    error: Option<String>,
    omega: Vec<f64>,
    /// Spheres: the side `l_y` (the box given to [`XyzFrames::create`] is `[l_x, l_z]`).
    depth: Option<f64>,
}

impl XyzFrames {
    /// Frames from time `start` (engine frame) on; `offset` is the engine's time offset,
    /// so that frames carry absolute times.
    ///
    /// # Errors
    /// If the file cannot be created.
    pub fn create(
        path: &std::path::Path,
        interval: f64,
        start: f64,
        offset: f64,
        names: Vec<String>,
        l: [f64; 2],
        info: String,
    ) -> std::io::Result<Self> {
        let partial = partial_path(path);
        // Fail early if the folder is not writable; the file itself is opened (and
        // truncated) at the first frame, so a resumed run keeps the frames it continues.
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        if std::fs::metadata(dir)?.permissions().readonly() {
            return Err(std::io::Error::other(format!(
                "{} is read-only",
                dir.display()
            )));
        }
        Ok(XyzFrames {
            next: start,
            interval,
            offset,
            names,
            l,
            info,
            path: path.to_path_buf(),
            partial,
            file: None,
            bytes: 0,
            frames: 0,
            error: None,
            omega: Vec::new(),
            depth: None,
        })
    }

    /// Reads past a saved section without touching any file.
    ///
    /// # Errors
    /// If the section is malformed.
    pub fn skip_saved(
        r: &mut crate::core::persist::Reader,
    ) -> Result<(), crate::core::persist::CheckpointError> {
        r.tag(b"XYZ1")?;
        for _ in 0..5 {
            r.u64()?;
        }
        Ok(())
    }

    /// Flushes buffered frames to disk.
    ///
    /// # Errors
    /// The first I/O error, naming the file.
    pub fn sync(&mut self) -> Result<(), String> {
        use std::io::Write;
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        if let Some(f) = self.file.as_mut() {
            f.flush()
                .and_then(|_| f.get_ref().sync_data())
                .map_err(|e| format!("{}: {e}", self.partial.display()))?;
        }
        Ok(())
    }

    /// Frames written.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Flushes and renames the frames into place; returns the first write error, if any.
    ///
    /// # Errors
    /// The first I/O error of the run, naming the file.
    pub fn finish(&mut self) -> Result<(), String> {
        use std::io::Write;
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        match self.file.take() {
            Some(mut f) => f
                .flush()
                .and_then(|_| f.get_ref().sync_all())
                .map_err(|e| format!("{}: {e}", self.partial.display()))?,
            None => {
                if !self.partial.exists() {
                    // No frame fell into the run: an empty file says so.
                    std::fs::File::create(&self.partial)
                        .map_err(|e| format!("{}: {e}", self.partial.display()))?;
                }
            }
        }
        std::fs::rename(&self.partial, &self.path)
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }
}

fn partial_path(path: &std::path::Path) -> std::path::PathBuf {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

impl XyzFrames {
    /// Spheres in a box of side `ly` across x and the vertical.
    pub fn with_depth(mut self, ly: f64) -> Self {
        self.depth = Some(ly);
        self
    }
}

impl<const D: usize> Observer<D> for XyzFrames {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        self.next
    }

    fn sample<F: Flight<D>>(&mut self, p: &[Particle<D>], flight: &F, t: f64) {
        use std::io::Write;
        self.next = t + self.interval;
        if self.error.is_some() {
            return;
        }
        if self.file.is_none() {
            match std::fs::File::create(&self.partial) {
                Ok(f) => self.file = Some(std::io::BufWriter::new(f)),
                Err(e) => {
                    self.error = Some(format!("{}: {e}", self.partial.display()));
                    return;
                }
            }
        }
        let f = self.file.as_mut().expect("opened above");
        let mut s = String::with_capacity(80 * p.len() + 200);
        let spin = !self.omega.is_empty();
        let (lattice, pbc) = match self.depth {
            Some(ly) => (
                format!("{} 0 0 0 {ly} 0 0 0 {}", self.l[0], self.l[1]),
                "T T T",
            ),
            None => (
                format!("{} 0 0 0 {} 0 0 0 1", self.l[0], self.l[1]),
                "T T F",
            ),
        };
        s.push_str(&format!(
            "{}\nLattice=\"{lattice}\" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3{} Time={:.17e} pbc=\"{pbc}\" {}\n",
            p.len(),
            if !spin {
                ""
            } else if D == 3 {
                ":omega:R:3"
            } else {
                ":omega:R:1"
            },
            self.offset + t,
            self.info
        ));
        for (i, q) in p.iter().enumerate() {
            let pos = position_at(flight, q, t);
            let v = velocity_at(flight, q, t);
            let x = wrap(pos[0], self.l[0]);
            let z = wrap(pos[D - 1], self.l[1]);
            let name = &self.names[q.species as usize];
            if D == 3 {
                let y = wrap(pos[1], self.depth.unwrap_or(f64::INFINITY));
                s.push_str(&format!(
                    "{name} {x:.10} {y:.10} {z:.10} {} {:.10e} {:.10e} {:.10e}",
                    q.radius, v[0], v[1], v[2]
                ));
            } else {
                s.push_str(&format!(
                    "{name} {x:.10} {z:.10} 0 {} {:.10e} {:.10e} 0",
                    q.radius, v[0], v[1]
                ));
            }
            if spin {
                let k = crate::effects::rough::spin_components(D);
                for w in &self.omega[k * i..k * i + k] {
                    s.push_str(&format!(" {w:.10e}"));
                }
            }
            s.push('\n');
        }
        match f.write_all(s.as_bytes()) {
            Ok(()) => {
                self.bytes += s.len() as u64;
                self.frames += 1;
            }
            Err(e) => self.error = Some(format!("{}: {e}", self.partial.display())),
        }
    }

    fn spins(&mut self, _t: f64, omega: &[f64], _inertia: &[f64]) {
        self.omega.clear();
        self.omega.extend_from_slice(omega);
    }

    fn rebase(&mut self, offset: f64) {
        self.next -= offset;
        self.offset += offset;
    }
}

impl crate::core::persist::Persist for XyzFrames {
    fn save(&self, w: &mut crate::core::persist::Writer) {
        w.tag(b"XYZ1");
        w.f64(self.next);
        w.f64(self.interval);
        w.f64(self.offset);
        w.u64(self.bytes);
        w.u64(self.frames);
    }
    /// Continues the frames of the saved run: the file written so far (renamed into place
    /// at the end of that segment) is cut to the frames the checkpoint covers.
    fn load(
        &mut self,
        r: &mut crate::core::persist::Reader,
    ) -> Result<(), crate::core::persist::CheckpointError> {
        use crate::core::persist::CheckpointError;
        r.tag(b"XYZ1")?;
        self.next = r.f64()?;
        self.interval = r.f64()?;
        self.offset = r.f64()?;
        let bytes = r.u64()?;
        self.frames = r.u64()?;
        // A cleanly ended segment renamed its frames into place; a crashed one left them
        // in the partial file.
        let src = if self.path.exists() {
            self.path.clone()
        } else {
            self.partial.clone()
        };
        let have = std::fs::metadata(&src).map(|m| m.len()).unwrap_or(0);
        if have < bytes {
            return Err(CheckpointError::Mismatch(format!(
                "the checkpoint continues {} with {bytes} bytes of frames, the file has {have}",
                self.path.display()
            )));
        }
        self.file = None;
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&src)
            .and_then(|f| f.set_len(bytes).map(|_| f))
            .and_then(|f| {
                if src != self.partial {
                    std::fs::rename(&src, &self.partial)?;
                }
                Ok(f)
            })
            .map_err(|e| CheckpointError::Mismatch(format!("{}: {e}", src.display())))?;
        use std::io::Seek;
        let mut f = f;
        f.seek(std::io::SeekFrom::End(0))
            .map_err(|e| CheckpointError::Mismatch(e.to_string()))?;
        self.file = Some(std::io::BufWriter::new(f));
        self.bytes = bytes;
        Ok(())
    }
}

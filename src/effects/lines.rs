//! Heat-bath lines (the paper's Eq. (2)): one-particle events at fixed heights, and the
//! post-collision reset next to a line.

use crate::core::kinematics::{bath_speed, bath_speed_3d, kinetic_energy};
use crate::core::persist::{CheckpointError, Reader, Writer};
use crate::core::seams::{Baths, EnergyChange, Flight};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// Sign rule of Eq. (2) at a bath line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SignMode {
    /// Random ± with equal probability (the paper).
    Random,
    /// Always −: the line reflects, each slab keeps its particles.
    Minus,
    /// Always +: the direction of motion is kept.
    Plus,
}

/// One heat-bath line `z = const` across the whole width (the paper's Eq. (2)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BathLine {
    /// Height of the line, in `[0, ly)`.
    pub z: f64,
    /// Bath temperature `T_j`.
    pub temperature: f64,
    /// Sign rule of Eq. (2).
    pub sign: SignMode,
}

/// Heat-bath lines by the paper's Eq. (2): a particle crossing line `j` gets
/// `v' = ± v^{T_j} v/|v|`, with `v^{T_j} = √(2T_j/m) √(−ln U)` (Eqs. (3)–(4)); the same
/// reset is applied after a collision to a particle whose centre is closer than the
/// reset distance to a line (the paper: `a_L`).
///
/// Each particle belongs to a slab (between two consecutive lines, periodic) and carries
/// its height above the slab's lower line, `ζ ∈ [0, w]`. Crossings are predicted from
/// `ζ`, so a particle placed exactly on a line after a crossing belongs to the side its
/// new velocity points into and never re-crosses at zero time. A particle at rest gets
/// a uniformly random direction. Random numbers come from a ChaCha8 stream.
#[derive(Clone, Debug)]
pub struct Lines {
    lines: Vec<BathLine>,
    widths: Vec<f64>,
    ly: f64,
    reset_distance: f64,
    slab: Vec<u32>,
    zeta: Vec<f64>,
    rng: ChaCha8Rng,
    /// Number of post-collision resets applied.
    pub resets: u64,
    /// Index of the line of the last reset.
    last_line: usize,
    /// Energy injected by each line since the mark, and the mark's absolute time.
    energy: Vec<crate::core::sum::NeumaierSum>,
    mark_t: f64,
    /// Spheres drawing the disks' speed law (a deliberately wrong rule, for the check
    /// that must catch it; see [`Lines::with_disk_speed_law`]).
    disk_law: bool,
}

impl Lines {
    /// Lines sorted by `z` (as the scene gives them), in a box of height `ly`.
    pub fn new(lines: Vec<BathLine>, ly: f64, reset_distance: f64, rng: ChaCha8Rng) -> Self {
        let m = lines.len();
        let widths = (0..m)
            .map(|s| {
                if s + 1 < m {
                    lines[s + 1].z - lines[s].z
                } else {
                    lines[0].z + ly - lines[m - 1].z
                }
            })
            .collect();
        Lines {
            lines,
            widths,
            ly,
            reset_distance,
            slab: Vec::new(),
            zeta: Vec::new(),
            rng,
            resets: 0,
            last_line: 0,
            energy: vec![crate::core::sum::NeumaierSum::default(); m],
            mark_t: 0.0,
            disk_law: false,
        }
    }

    /// Planes that give spheres the disks' speed `√(2T/m)√(−ln U)`: the wrong law in 3D,
    /// injecting `T` per crossing instead of `3T/2` (PHYSICS-3D.md §4). Only the check
    /// that shows the ideal-gas identity failing under it uses this; disks are unchanged.
    pub fn with_disk_speed_law(mut self) -> Self {
        self.disk_law = true;
        self
    }

    /// A uniform number in (0, 1], portable: `1 − k 2⁻⁵³` for a 53-bit integer `k`.
    #[inline]
    fn uniform_open0(&mut self) -> f64 {
        crate::core::draw::uniform_open0(&mut self.rng)
    }

    /// New velocity by Eq. (2) for a particle of mass `mass` at line `line`. After a
    /// collision (`crossing == false`) the "always −" rule keeps the direction instead:
    /// reversing both partners of a collision next to a reflecting line would send them
    /// back into each other, forever.
    ///
    /// In 3D the line is a plane and the speed law is [`bath_speed_3d`] (PHYSICS-3D.md
    /// §4): the disks' `√(−ln U)` would inject `T`, not the `3T/2` a sphere crossing a
    /// plane carries. The dimension is a constant, so each build has one law.
    fn reset<const D: usize>(
        &mut self,
        line: usize,
        mass: f64,
        v: &mut [f64; D],
        crossing: bool,
    ) -> EnergyChange {
        let before = kinetic_energy(mass, *v);
        self.last_line = line;
        let t = self.lines[line].temperature;
        let speed = if D == 3 && !self.disk_law {
            let u = self.uniform_open0();
            let g = crate::core::draw::gaussian(&mut self.rng);
            bath_speed_3d(t, mass, u, g)
        } else {
            bath_speed(t, mass, self.uniform_open0())
        };
        let sign = match self.lines[line].sign {
            SignMode::Plus => 1.0,
            SignMode::Minus if crossing => -1.0,
            SignMode::Minus => 1.0,
            SignMode::Random => {
                if self.rng.next_u32() & 1 == 0 {
                    1.0
                } else {
                    -1.0
                }
            }
        };
        let norm = crate::core::kinematics::dot(*v, *v).sqrt();
        let dir: [f64; D] = if norm > 0.0 {
            std::array::from_fn(|k| v[k] / norm)
        } else {
            self.random_direction()
        };
        *v = std::array::from_fn(|k| sign * speed * dir[k]);
        kinetic_energy(mass, *v) - before
    }

    /// A uniformly random unit vector: an angle on the circle in 2D; in 3D a uniform
    /// `cos θ` and azimuth (Archimedes: uniform `z` on a sphere is uniform area).
    fn random_direction<const D: usize>(&mut self) -> [f64; D] {
        let mut d = [0.0; D];
        let phi = 2.0 * std::f64::consts::PI * self.uniform_open0();
        if D == 3 {
            let c = 2.0 * self.uniform_open0() - 1.0;
            let s = (1.0 - c * c).max(0.0).sqrt();
            d[0] = s * phi.cos();
            d[1] = s * phi.sin();
            d[2] = c;
        } else {
            d[0] = phi.cos();
            d[1] = phi.sin();
        }
        d
    }

    /// Sets up per-particle state from the initial heights `y` ([`Baths::init`]).
    pub fn init(&mut self, y: &[f64]) {
        let m = self.lines.len();
        if m == 0 {
            // No lines: every particle in one slab that never ends.
            self.slab = vec![0; y.len()];
            self.zeta = vec![0.0; y.len()];
            self.widths = vec![f64::INFINITY];
            return;
        }
        self.slab = Vec::with_capacity(y.len());
        self.zeta = Vec::with_capacity(y.len());
        for &yi in y {
            // Slab s spans [z_s, z_{s+1}); below the first line is the last slab.
            let s = match self.lines.iter().rposition(|l| l.z <= yi) {
                Some(s) => s,
                None => m - 1,
            };
            let zeta = (yi - self.lines[s].z)
                .rem_euclid(self.ly)
                .min(self.widths[s]);
            self.slab.push(s as u32);
            self.zeta.push(zeta);
        }
    }

    /// The particle moved vertically by `dy` ([`Baths::on_move`]).
    #[inline(always)]
    pub fn on_move(&mut self, i: usize, dy: f64) {
        self.zeta[i] += dy;
    }

    /// The slab particle `i` belongs to ([`Baths::slab`]).
    pub fn slab(&self, i: usize) -> usize {
        self.slab[i] as usize
    }

    /// Temperature of the line of the last reset ([`Baths::last_temperature`]).
    pub fn last_temperature(&self) -> f64 {
        self.lines
            .get(self.last_line)
            .map_or(0.0, |l| l.temperature)
    }

    /// Books the last reset's energy to its line ([`Baths::book`]).
    #[inline]
    pub fn book(&mut self, de: f64) {
        self.energy[self.last_line].add(de);
    }

    /// Starts the per-line accounts afresh at absolute time `t` ([`Baths::mark`]).
    pub fn mark(&mut self, t: f64) {
        self.energy
            .iter_mut()
            .for_each(|e| *e = crate::core::sum::NeumaierSum::default());
        self.mark_t = t;
    }

    /// Energy each line injected since the mark, and the mark's time ([`Baths::line_energies`]).
    pub fn line_energies(&self) -> (Vec<f64>, f64) {
        (self.energy.iter().map(|e| e.value()).collect(), self.mark_t)
    }

    /// Appends the per-particle state and the stream to a checkpoint ([`Baths::save`]).
    pub fn save(&self, w: &mut Writer) {
        w.tag(b"LINE");
        w.u32s(&self.slab);
        w.f64s(&self.zeta);
        w.u64(self.resets);
        crate::core::persist::save_chacha(w, &self.rng);
        w.u64(self.energy.len() as u64);
        for e in &self.energy {
            crate::core::persist::Persist::save(e, w);
        }
        w.f64(self.mark_t);
    }

    /// Restores what [`Lines::save`] wrote ([`Baths::load`]).
    ///
    /// # Errors
    /// If the saved state does not fit.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        r.tag(b"LINE")?;
        let n = self.slab.len();
        self.slab = r.u32s("bath slab indices", Some(n))?;
        self.zeta = r.f64s("bath heights", Some(n))?;
        self.resets = r.u64()?;
        self.rng = crate::core::persist::load_chacha(r)?;
        if r.u64()? as usize != self.energy.len() {
            return Err(CheckpointError::Mismatch(
                "the checkpoint's bath lines differ from the scene's".into(),
            ));
        }
        for e in &mut self.energy {
            crate::core::persist::Persist::load(e, r)?;
        }
        self.mark_t = r.f64()?;
        Ok(())
    }

    /// Height above the lower line of the slab, `ζ`.
    pub fn zeta(&self, i: usize) -> f64 {
        self.zeta[i]
    }
}

impl<const D: usize> Baths<D> for Lines {
    const ACTIVE: bool = true;

    fn init(&mut self, y: &[f64]) {
        Lines::init(self, y)
    }

    #[inline(always)]
    fn on_move(&mut self, i: usize, dy: f64) {
        Lines::on_move(self, i, dy)
    }

    #[inline]
    fn crossing_time<F: Flight<D>>(&self, i: usize, t: f64, v: [f64; D], flight: &F) -> f64 {
        if self.lines.is_empty() {
            return f64::INFINITY;
        }
        let s = self.slab[i] as usize;
        let z = self.zeta[i];
        let (dt, _) = flight.exit_time(D - 1, v[D - 1], z, self.widths[s] - z);
        t + dt
    }

    fn cross(&mut self, i: usize, mass: f64, y: &mut f64, v: &mut [f64; D]) -> EnergyChange {
        let m = self.lines.len();
        let s = self.slab[i] as usize;
        // Moving up, the particle meets the upper line of its slab (line s+1); moving
        // down, the lower one (line s).
        let line = if v[D - 1] > 0.0 { (s + 1) % m } else { s };
        *y = self.lines[line].z;
        let de = self.reset(line, mass, v, true);
        if v[D - 1] >= 0.0 {
            // Into the slab above the line: at its lower edge.
            self.slab[i] = line as u32;
            self.zeta[i] = 0.0;
        } else {
            // Into the slab below the line: at its upper edge.
            let below = (line + m - 1) % m;
            self.slab[i] = below as u32;
            self.zeta[i] = self.widths[below];
        }
        de
    }

    fn after_collision(&mut self, i: usize, mass: f64, v: &mut [f64; D]) -> Option<EnergyChange> {
        if self.lines.is_empty() {
            return None;
        }
        let s = self.slab[i] as usize;
        let z = self.zeta[i];
        let m = self.lines.len();
        let (line, dist) = if z <= self.widths[s] - z {
            (s, z)
        } else {
            ((s + 1) % m, self.widths[s] - z)
        };
        if dist < self.reset_distance {
            self.resets += 1;
            Some(self.reset(line, mass, v, false))
        } else {
            None
        }
    }

    fn slab(&self, i: usize) -> usize {
        Lines::slab(self, i)
    }
    fn last_temperature(&self) -> f64 {
        Lines::last_temperature(self)
    }
    #[inline]
    fn book(&mut self, de: f64) {
        Lines::book(self, de)
    }
    fn mark(&mut self, t: f64) {
        Lines::mark(self, t)
    }
    fn line_energies(&self) -> (Vec<f64>, f64) {
        Lines::line_energies(self)
    }

    fn save(&self, w: &mut Writer) {
        Lines::save(self, w)
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        Lines::load(self, r)
    }
}

/// The dynamics random stream for a run: ChaCha8 seeded from the scene seed, stream 1
/// (stream 0 builds the initial state), so the two never share numbers.
pub fn dynamics_rng(seed: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(1);
    r
}

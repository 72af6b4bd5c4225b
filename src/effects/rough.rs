//! Rough disks (PHYSICS.md §7) and rough spheres (PHYSICS-3D.md §1): an angular
//! velocity per particle (a scalar for disks, a 3-vector for spheres), a moment of inertia
//! `I = q m a²` per particle (`q` per species; `m` and `a` the particle's own, so a size
//! distribution gets each particle's inertia), and a constant tangential restitution `β ∈ [−1, 1]` per
//! pair of species, on top of any normal rule (elastic, constant `r`, the TC model),
//! through [`kinematics::rough_collide`] (disks) or [`kinematics::rough_collide_3d`]
//! (spheres). `β = −1` is the smooth rule, bit for bit in positions and velocities. The spins are the rule's own state: the core never sees
//! them (free flight does not change them); the energy budget counts their energy
//! through [`PairRule::internal_energy`].
//!
//! At a bath line (a crossing, or a reset after a collision) the spin is redrawn from
//! the line's Maxwellian, each component of `ω` Gaussian with `⟨I ω_k²⟩ = T_line` (the line thermalizes
//! every degree of freedom it touches, as a wall of the same temperature would), from
//! ChaCha8 stream 4 of the scene seed; [`LineSpin::Keep`] leaves spins to collisions.

use crate::core::kinematics::{self, RoughDisk, RoughSphere};
use crate::core::persist::{CheckpointError, Reader, Writer};
use crate::core::seams::{Contact, PairOutcome, PairRule};

/// Components of the angular velocity in `d` dimensions, `d(d − 1)/2`: one for disks
/// (about the axis normal to the plane), three for spheres.
pub const fn spin_components(d: usize) -> usize {
    d * (d - 1) / 2
}

/// Rough disks (`D = 2`) or rough spheres (`D = 3`) on top of the normal rule `P`.
#[derive(Clone, Debug)]
pub struct Rough<P, const D: usize = 2> {
    normal: P,
    /// `β` by species pair, row-major.
    beta: Vec<f64>,
    ns: usize,
    /// Species of each disk.
    species: Vec<u32>,
    /// `q = I/(m a²)` by species.
    q: Vec<f64>,
    /// Radius and moment of inertia of each disk.
    radius: Vec<f64>,
    inertia: Vec<f64>,
    /// Angular velocity of each particle, [`spin_components`]`(D)` numbers per
    /// particle.
    omega: Vec<f64>,
    spin: Spin,
    line_spin: LineSpin,
    rng: rand_chacha::ChaCha8Rng,
}

/// What a bath line does to a spin.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum LineSpin {
    /// Redrawn from the line's Maxwellian, `⟨I ω²⟩ = T_line` (ChaCha8 stream 4 of `seed`).
    Thermal {
        /// Scene seed.
        seed: u64,
    },
    /// Kept: lines reset translation only.
    Keep,
}

/// A standard normal number from two `(0, 1]` draws (the spins' own Box–Muller pairing).
fn gaussian(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
    use crate::core::draw::{box_muller, uniform_open0};
    let u1 = uniform_open0(rng);
    let u2 = uniform_open0(rng);
    box_muller(u1, u2)
}

/// How the spins start.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Spin {
    /// `ω = 0` (for the relaxation check).
    Zero,
    /// Each component of `ω` Gaussian with `⟨I ω_k²⟩ = T` (equipartition with the
    /// initial translation), from ChaCha8 stream 3 of `seed` (so the translational initial state is the one
    /// the smooth scene has).
    Thermal {
        /// Rotational temperature.
        temperature: f64,
        /// Scene seed.
        seed: u64,
    },
}

impl<P, const D: usize> Rough<P, D> {
    /// Components of each particle's angular velocity.
    const K: usize = spin_components(D);

    /// Rough disks with `q = I/(m a²)` by species and `β` by pair of species
    /// (`beta[a·ns + b]`, symmetric); each disk's radius, inertia, species and spin are
    /// set by [`PairRule::init`] from the initial state. Lines keep the spins.
    pub fn new(normal: P, beta: Vec<f64>, q: Vec<f64>, spin: Spin) -> Self {
        Self::with_lines(normal, beta, q, spin, LineSpin::Keep)
    }

    /// [`Rough::new`] with what a bath line does to a spin.
    pub fn with_lines(
        normal: P,
        beta: Vec<f64>,
        q: Vec<f64>,
        spin: Spin,
        line_spin: LineSpin,
    ) -> Self {
        use rand::SeedableRng;
        let ns = q.len();
        assert_eq!(beta.len(), ns * ns, "β for every pair of species");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(match line_spin {
            LineSpin::Thermal { seed } => seed,
            LineSpin::Keep => 0,
        });
        rng.set_stream(4);
        Rough {
            normal,
            beta,
            ns,
            species: Vec::new(),
            q,
            radius: Vec::new(),
            inertia: Vec::new(),
            omega: Vec::new(),
            spin,
            line_spin,
            rng,
        }
    }

    /// The angular velocities, [`spin_components`]`(D)` numbers per particle.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// Moment of inertia of each disk.
    pub fn inertia(&self) -> &[f64] {
        &self.inertia
    }
}

impl<P: PairRule<D>, const D: usize> PairRule<D> for Rough<P, D> {
    const COLLIDES: bool = P::COLLIDES;

    #[inline(always)]
    fn restitution(&mut self, i: usize, j: usize, t: f64) -> f64 {
        self.normal.restitution(i, j, t)
    }

    #[inline]
    fn collide(&mut self, c: &Contact<D>) -> PairOutcome<D> {
        let r = self.normal.restitution(c.a, c.b, c.t);
        let (sa, sb) = (self.species[c.a] as usize, self.species[c.b] as usize);
        let beta = self.beta[sa * self.ns + sb];
        // `D` is a constant: one branch is compiled out; the array copies are free.
        if D == 2 {
            let d1 = RoughDisk {
                v: [c.va[0], c.va[1]],
                w: self.omega[c.a],
                m: c.ma,
                a: self.radius[c.a],
                i: self.inertia[c.a],
            };
            let d2 = RoughDisk {
                v: [c.vb[0], c.vb[1]],
                w: self.omega[c.b],
                m: c.mb,
                a: self.radius[c.b],
                i: self.inertia[c.b],
            };
            let o = kinematics::rough_collide(d1, d2, [c.n[0], c.n[1]], r, beta);
            self.omega[c.a] = o.w1;
            self.omega[c.b] = o.w2;
            PairOutcome {
                v1: std::array::from_fn(|k| o.v1[k]),
                v2: std::array::from_fn(|k| o.v2[k]),
                vn: o.vn,
                energy_loss: o.energy_loss,
                r,
            }
        } else {
            let w = |i: usize| -> [f64; 3] { std::array::from_fn(|k| self.omega[3 * i + k]) };
            let s1 = RoughSphere {
                v: std::array::from_fn(|k| c.va[k]),
                w: w(c.a),
                m: c.ma,
                a: self.radius[c.a],
                i: self.inertia[c.a],
            };
            let s2 = RoughSphere {
                v: std::array::from_fn(|k| c.vb[k]),
                w: w(c.b),
                m: c.mb,
                a: self.radius[c.b],
                i: self.inertia[c.b],
            };
            let o = kinematics::rough_collide_3d(s1, s2, std::array::from_fn(|k| c.n[k]), r, beta);
            self.omega[3 * c.a..3 * c.a + 3].copy_from_slice(&o.w1);
            self.omega[3 * c.b..3 * c.b + 3].copy_from_slice(&o.w2);
            PairOutcome {
                v1: std::array::from_fn(|k| o.v1[k]),
                v2: std::array::from_fn(|k| o.v2[k]),
                vn: o.vn,
                energy_loss: o.energy_loss,
                r,
            }
        }
    }

    fn init(&mut self, p: &[crate::core::particle::Particle<D>]) {
        self.normal.init(p);
        self.species = p.iter().map(|q| q.species).collect();
        self.radius = p.iter().map(|q| q.radius).collect();
        self.inertia = p
            .iter()
            .map(|d| self.q[d.species as usize] * d.mass * d.radius * d.radius)
            .collect();
        let k = Self::K;
        self.omega = match self.spin {
            Spin::Zero => vec![0.0; k * p.len()],
            Spin::Thermal { temperature, seed } => {
                use rand::SeedableRng;
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(3);
                self.inertia
                    .iter()
                    .flat_map(|i| std::iter::repeat_n((temperature / i).sqrt(), k))
                    .map(|s| gaussian(&mut rng) * s)
                    .collect()
            }
        };
    }

    fn bath_reset(&mut self, i: usize, temperature: f64) -> f64 {
        if self.line_spin == LineSpin::Keep {
            return 0.0;
        }
        let inertia = self.inertia[i];
        let k = Self::K;
        let mut de = 0.0;
        for w in &mut self.omega[k * i..k * i + k] {
            let before = 0.5 * inertia * *w * *w;
            *w = gaussian(&mut self.rng) * (temperature / inertia).sqrt();
            de += 0.5 * inertia * *w * *w - before;
        }
        de
    }

    fn rebase(&mut self, offset: f64) {
        self.normal.rebase(offset);
    }

    fn elastic_overrides(&self) -> u64 {
        self.normal.elastic_overrides()
    }

    fn spins(&self) -> Option<(&[f64], &[f64])> {
        Some((&self.omega, &self.inertia))
    }

    fn rotational_energy_by_species(&self) -> Vec<f64> {
        let mut e = vec![0.0; self.ns];
        for (j, &w) in self.omega.iter().enumerate() {
            let i = j / Self::K;
            e[self.species[i] as usize] += 0.5 * self.inertia[i] * w * w;
        }
        e
    }

    fn internal_energy(&self) -> f64 {
        let mut s = crate::core::sum::NeumaierSum::default();
        for (j, &w) in self.omega.iter().enumerate() {
            s.add(0.5 * self.inertia[j / Self::K] * w * w);
        }
        s.value()
    }

    fn save(&self, w: &mut Writer) {
        self.normal.save(w);
        w.tag(b"ROUG");
        w.f64s(&self.omega);
        crate::core::persist::save_chacha(w, &self.rng);
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        self.normal.load(r)?;
        r.tag(b"ROUG")?;
        self.omega = r.f64s("angular velocities", Some(self.omega.len()))?;
        self.rng = crate::core::persist::load_chacha(r)?;
        Ok(())
    }
}

//! Rough disks (PHYSICS.md §7): an angular velocity per disk, a moment of inertia
//! `I = q m a²` per species, and a constant tangential restitution `β ∈ [−1, 1]` per
//! pair of species, on top of any normal rule (elastic, constant `r`, the TC model),
//! through [`kinematics::rough_collide`]. `β = −1` is the smooth rule, bit for bit in
//! positions and velocities. The spins are the rule's own state: the core never sees
//! them (free flight does not change them); the energy budget counts their energy
//! through [`PairRule::internal_energy`].
//!
//! Does not guarantee: the bath lines reset translation only (a disk's spin is not
//! redrawn at a line), so a line drives the rotation only through collisions.

use crate::core::kinematics::{self, RoughDisk};
use crate::core::persist::{CheckpointError, Reader, Writer};
use crate::core::seams::{Contact, PairOutcome, PairRule};

/// Rough disks on top of the normal rule `P`.
#[derive(Clone, Debug)]
pub struct Rough<P> {
    normal: P,
    /// `β` by species pair, row-major.
    beta: Vec<f64>,
    ns: usize,
    /// Species of each disk.
    species: Vec<u8>,
    /// Radius and moment of inertia by species.
    radius: Vec<f64>,
    inertia: Vec<f64>,
    /// Angular velocity of each disk.
    omega: Vec<f64>,
    spin: Spin,
}

/// How the spins start.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Spin {
    /// `ω = 0` (for the relaxation check).
    Zero,
    /// `ω` Gaussian with `⟨I ω²⟩ = T` (equipartition with the initial translation),
    /// from ChaCha8 stream 3 of `seed` (so the translational initial state is the one
    /// the smooth scene has).
    Thermal {
        /// Rotational temperature.
        temperature: f64,
        /// Scene seed.
        seed: u64,
    },
}

impl<P: PairRule> Rough<P> {
    /// Rough disks with radii and moments of inertia by species and `β` by pair of
    /// species (`beta[a·ns + b]`, symmetric); the disks' species and spins are set by
    /// [`PairRule::init`] from the initial state.
    pub fn new(normal: P, beta: Vec<f64>, radius: Vec<f64>, inertia: Vec<f64>, spin: Spin) -> Self {
        let ns = radius.len();
        assert_eq!(beta.len(), ns * ns, "β for every pair of species");
        Rough {
            normal,
            beta,
            ns,
            species: Vec::new(),
            radius,
            inertia,
            omega: Vec::new(),
            spin,
        }
    }

    /// The angular velocities.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// Moment of inertia by species.
    pub fn inertia(&self) -> &[f64] {
        &self.inertia
    }
}

impl<P: PairRule> PairRule for Rough<P> {
    const COLLIDES: bool = P::COLLIDES;

    #[inline(always)]
    fn restitution(&mut self, i: usize, j: usize, t: f64) -> f64 {
        self.normal.restitution(i, j, t)
    }

    #[inline]
    fn collide(&mut self, c: &Contact) -> PairOutcome {
        let r = self.normal.restitution(c.a, c.b, c.t);
        let (sa, sb) = (self.species[c.a] as usize, self.species[c.b] as usize);
        let disk = |v, s: usize, w| RoughDisk {
            v,
            w,
            m: 0.0,
            a: self.radius[s],
            i: self.inertia[s],
        };
        let d1 = RoughDisk {
            m: c.ma,
            ..disk(c.va, sa, self.omega[c.a])
        };
        let d2 = RoughDisk {
            m: c.mb,
            ..disk(c.vb, sb, self.omega[c.b])
        };
        let o = kinematics::rough_collide(d1, d2, c.n, r, self.beta[sa * self.ns + sb]);
        self.omega[c.a] = o.w1;
        self.omega[c.b] = o.w2;
        PairOutcome {
            v1: o.v1,
            v2: o.v2,
            vn: o.vn,
            energy_loss: o.energy_loss,
            r,
        }
    }

    fn init(&mut self, p: &[crate::core::particle::Particle]) {
        self.normal.init(p);
        self.species = p.iter().map(|q| q.species as u8).collect();
        self.omega = match self.spin {
            Spin::Zero => vec![0.0; p.len()],
            Spin::Thermal { temperature, seed } => {
                use rand::{Rng, SeedableRng};
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(3);
                let mut u = || 1.0 - (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                p.iter()
                    .map(|q| {
                        let (u1, u2) = (u(), u());
                        let g = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                        g * (temperature / self.inertia[q.species as usize]).sqrt()
                    })
                    .collect()
            }
        };
    }

    fn rebase(&mut self, offset: f64) {
        self.normal.rebase(offset);
    }

    fn elastic_overrides(&self) -> u64 {
        self.normal.elastic_overrides()
    }

    fn rotational_energy_by_species(&self) -> Vec<f64> {
        let mut e = vec![0.0; self.ns];
        for (i, &w) in self.omega.iter().enumerate() {
            let s = self.species[i] as usize;
            e[s] += 0.5 * self.inertia[s] * w * w;
        }
        e
    }

    fn internal_energy(&self) -> f64 {
        let mut s = crate::core::sum::NeumaierSum::default();
        for (i, &w) in self.omega.iter().enumerate() {
            s.add(0.5 * self.inertia[self.species[i] as usize] * w * w);
        }
        s.value()
    }

    fn save(&self, w: &mut Writer) {
        self.normal.save(w);
        w.tag(b"ROUG");
        w.f64s(&self.omega);
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        self.normal.load(r)?;
        r.tag(b"ROUG")?;
        self.omega = r.f64s("angular velocities", Some(self.omega.len()))?;
        Ok(())
    }
}

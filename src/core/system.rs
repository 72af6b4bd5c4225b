//! The particle state and the processing of physical events (collisions, line
//! crossings), shared by the fast engine and the brute-force reference engine.
//!
//! The state changes only at physical events. Every predicted time is a pure function
//! of the stored states of the particles involved, so two engines that process the same
//! events in the same order stay bit-identical (the reference test relies on it).

use crate::core::kinematics::{self, kinetic_energy};
use crate::core::seams::{self, Ballistic, Baths, Boundary, Contact, Flight, PairRule, Periodic};
use crate::core::sum::NeumaierSum;

pub use crate::core::kinematics::wrap;
pub use crate::core::particle::Particle;

mod persist;
mod shear;
pub use shear::ShearIdentityStart;
use shear::sheared_pair_time;

/// Counts and energy bookkeeping of a run.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    /// Pair collisions processed (including grazing ones that changed nothing).
    pub collisions: u64,
    /// Collisions per species pair, `[s_i * n_species + s_j]` with `s_i ≤ s_j`.
    pub pair_collisions: Vec<u64>,
    /// Contacts found not approaching at the moment of collision (round-off), left unchanged.
    pub grazing: u64,
    /// Bath-line crossings.
    pub line_crossings: u64,
    /// Post-collision bath resets.
    pub resets: u64,
    /// Energy lost in collisions, `Σ (1 − r²) μ v_n²/2`.
    pub collision_loss: NeumaierSum,
    /// Energy injected by bath events (crossings and resets), net.
    pub bath_input: NeumaierSum,
    /// The bath events that raised the kinetic energy: their total gain.
    pub bath_injected: NeumaierSum,
    /// The bath events that lowered it: their total loss (positive).
    pub bath_removed: NeumaierSum,
    /// `Σ |ΔE|` over all events, the scale of round-off in the budget.
    pub gross_flux: NeumaierSum,
    /// Boundary contacts (walls; none in a periodic box).
    pub boundary_contacts: u64,
    /// Energy injected by boundary contacts, net (thermal and moving walls).
    pub boundary_input: NeumaierSum,
    /// Collisional virial `Σ σ_ij J`, `J = (1+r) μ |v_n|` (PHYSICS.md §2.5).
    pub virial: NeumaierSum,
    /// Work done by the field (gravity) on the particles over their flights (zero
    /// without a field).
    pub field_work: NeumaierSum,
    /// Crossings of the sliding plane (a sheared box; zero otherwise).
    pub crossings: u64,
    /// A sheared box: the mass carried up through the sliding plane less the mass carried
    /// down, so that `Σ m z + l_z ·` it is the mass-weighted height unwrapped (the
    /// momentum identity's right side, PHYSICS-SHEAR.md §2).
    pub crossing_mass: NeumaierSum,
    /// A sheared box: `K = Σ ∫ m V_x V_z dt` over every flight, the kinetic part of
    /// `A t P_xz` (PHYSICS-SHEAR.md §2).
    pub shear_kinetic: NeumaierSum,
    /// A sheared box: `C = Σ z_ij Δp_{i,x}` over every collision, through the image the
    /// pair met in: the collisional part of `A t P_xz`.
    pub shear_collisional: NeumaierSum,
}

impl Tally {
    /// The work of the shear on the peculiar motion, `−γ̇ (K + C)` (PHYSICS-SHEAR.md §2:
    /// with the collision loss it is the whole change of `Σ ½ m V²`).
    pub fn shear_work(&self, rate: f64) -> f64 {
        -rate * (self.shear_kinetic.value() + self.shear_collisional.value())
    }

    /// Books the energy change `de` of one bath event.
    #[inline]
    pub fn add_bath(&mut self, de: f64) {
        self.bath_input.add(de);
        self.gross_flux.add(de.abs());
        if de >= 0.0 {
            self.bath_injected.add(de);
        } else {
            self.bath_removed.add(-de);
        }
    }
}

/// Particles, box, species and the pluggable physics: the pair rule `P`, the bath lines
/// `B`, the free flight `F` and the boundary `W` (straight flight in a periodic box
/// unless named), in `D` dimensions (disks, `D = 2`, unless named; the last axis is the
/// vertical).
#[derive(Clone, Debug)]
pub struct System<P, B, F = Ballistic, W = Periodic, const D: usize = 2> {
    /// The particles.
    pub p: Vec<Particle<D>>,
    /// Box sides.
    pub l: [f64; D],
    /// Mass per species.
    pub mass: Vec<f64>,
    /// Pair rule.
    pub rule: P,
    /// Bath lines (or none).
    pub baths: B,
    /// Free flight between events.
    pub flight: F,
    /// The box's edges.
    pub boundary: W,
    /// Counters and energy budget.
    pub tally: Tally,
    /// Time removed by rebasing so far: absolute time = `time_offset + t`.
    pub time_offset: f64,
}

impl<P: PairRule<D>, B: Baths<D>, const D: usize> System<P, B, Ballistic, Periodic, D> {
    /// Builds a system with straight flight in a periodic box; `baths.init` is called
    /// with the initial heights.
    pub fn new(p: Vec<Particle<D>>, l: [f64; D], mass: Vec<f64>, rule: P, baths: B) -> Self {
        System::with_flight(p, l, mass, rule, baths, Ballistic, Periodic)
    }
}

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize>
    System<P, B, F, W, D>
{
    /// Builds a system with every seam named; `baths.init` is called with the initial
    /// heights.
    pub fn with_flight(
        p: Vec<Particle<D>>,
        l: [f64; D],
        mass: Vec<f64>,
        mut rule: P,
        mut baths: B,
        flight: F,
        boundary: W,
    ) -> Self {
        let y: Vec<f64> = p.iter().map(|q| q.x[D - 1]).collect();
        baths.init(&y);
        rule.init(&p);
        let ns = mass.len();
        System {
            p,
            l,
            mass,
            rule,
            baths,
            flight,
            boundary,
            tally: Tally {
                pair_collisions: vec![0; ns * ns],
                ..Tally::default()
            },
            time_offset: 0.0,
        }
    }

    /// Number of particles.
    pub fn n(&self) -> usize {
        self.p.len()
    }

    /// Position of particle `i` at time `t` (virtual; nothing is written), not wrapped.
    #[inline(always)]
    pub fn position_at(&self, i: usize, t: f64) -> [f64; D] {
        seams::position_at(&self.flight, &self.p[i], t)
    }

    /// Velocity of particle `i` at time `t` (virtual).
    #[inline(always)]
    pub fn velocity_at(&self, i: usize, t: f64) -> [f64; D] {
        seams::velocity_at(&self.flight, &self.p[i], t)
    }

    /// Moves particle `i` to time `t` and wraps it into the box.
    #[inline]
    pub fn advance(&mut self, i: usize, t: f64) {
        let q = &mut self.p[i];
        let dt = t - q.t;
        if dt != 0.0 {
            let d = self.flight.displacement(q.v, dt);
            if F::ACTIVE {
                let m = q.mass;
                self.tally.field_work.add(self.flight.work(m, d));
            }
            if W::SHEAR {
                let rate = self.boundary.shear_rate();
                let k = kinematics::flight_flux(q.mass, q.x[D - 1], xz(q.v), rate, dt);
                self.tally.shear_kinetic.add(k);
                self.tally.gross_flux.add((rate * k).abs());
            }
            q.x = std::array::from_fn(|k| self.boundary.wrap(k, q.x[k] + d[k], self.l[k]));
            q.v = self.flight.velocity_after(q.v, dt);
            self.baths.on_move(i, d[D - 1]);
        }
        q.t = t;
    }

    /// The pair `(min(i,j), max(i,j))` at its reference time `tref = max(t_i, t_j)`: the
    /// separation (without any periodic shift), the relative velocity, the contact
    /// distance and `tref`. Every pair prediction starts from exactly these numbers.
    #[inline(always)]
    fn pair_at_reference(&self, i: usize, j: usize) -> ([f64; D], [f64; D], f64, f64) {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        let pa = &self.p[a];
        let pb = &self.p[b];
        let tref = pa.t.max(pb.t);
        let (xa, va) = self.flight.advance(pa.x, pa.v, tref - pa.t);
        let (xb, vb) = self.flight.advance(pb.x, pb.v, tref - pb.t);
        let d = std::array::from_fn(|k| xa[k] - xb[k]);
        let dv = std::array::from_fn(|k| va[k] - vb[k]);
        (d, dv, pa.radius + pb.radius, tref)
    }

    /// Predicted absolute collision time of `i` and `j` (infinite if none).
    ///
    /// The periodic image is the minimum image of the pair's separation at time `now`;
    /// the time itself is computed from the stored states at `max(t_i, t_j)`, so the
    /// result depends only on the two states and the image (bit for bit, in either
    /// order: see `pair_pre`). `bound` is the best time found so far: a pair that cannot
    /// beat it is rejected before the square root (the result is then infinite).
    #[inline(always)]
    pub fn pair_time(&self, i: usize, j: usize, now: f64, bound: f64) -> f64 {
        if W::SHEAR {
            return sheared_pair_time(
                &self.p[i],
                &self.p[j],
                self.l,
                now,
                &self.flight,
                &self.boundary,
                bound,
            );
        }
        let s = pair_pre(
            &self.p[i],
            &self.p[j],
            j as u32,
            self.l,
            now,
            &self.flight,
            &self.boundary,
        );
        pair_time_core(s.d, s.dv, s.sigma, s.tref, bound)
    }

    /// The earliest collision of `i` with any particle listed in `ids` (itself skipped),
    /// if earlier than `best.0`; `best` becomes `(time, partner)`. Same times, bit for bit,
    /// and the same winner (first found on ties) as calling [`System::pair_time`] on each
    /// listed particle in order.
    ///
    /// Two passes, because the branches of a pair test are unpredictable: the first
    /// computes the pair's coefficients without branching and keeps only the pairs that
    /// approach (`b < 0`) and whose paths meet (`D = b² − a c` not below `−1e-12 (b² + a r²)`,
    /// far outside its rounding error, so no pair the exact rule would accept is
    /// dropped); the second runs the exact rule on the few that remain. With `prefetch`
    /// (large systems), the partners' records are asked for first, all at once.
    #[inline(always)]
    pub fn scan_pairs(
        &self,
        i: usize,
        ids: &[u32],
        now: f64,
        best: &mut (f64, u32),
        pre: &mut Vec<PairPre<D>>,
        prefetch: bool,
    ) {
        let pi = self.p[i];
        if W::SHEAR {
            // A pair across the sliding plane can meet through any x-image as the rows
            // slide: no first-pass filter on the nearest one (`sheared_pair_time`).
            for &j in ids {
                if j as usize != i {
                    let q = &self.p[j as usize];
                    let t = sheared_pair_time(
                        &pi,
                        q,
                        self.l,
                        now,
                        &self.flight,
                        &self.boundary,
                        best.0,
                    );
                    if t < best.0 {
                        *best = (t, j);
                    }
                }
            }
            return;
        }
        self.scan_pairs_same_row(i, ids, now, best, pre, prefetch);
    }

    /// [`System::scan_pairs`] through the nearest image only, with its branch-free first
    /// pass: every pair of a periodic box, and in a sheared box the pairs on the same side
    /// of the sliding plane (their row image is `s = 0` until one of them crosses it; an
    /// across-plane contact of theirs is found when the second disk enters its boundary
    /// row and scans the opposite one).
    #[inline(always)]
    pub fn scan_pairs_same_row(
        &self,
        i: usize,
        ids: &[u32],
        now: f64,
        best: &mut (f64, u32),
        pre: &mut Vec<PairPre<D>>,
        prefetch: bool,
    ) {
        let pi = self.p[i];
        if pre.len() < ids.len() + 1 {
            pre.resize(ids.len() + 1, PairPre::default());
        }
        let bound0 = best.0;
        if prefetch {
            for &j in ids {
                crate::core::mem::prefetch(&self.p[j as usize]);
            }
        }
        // Loop invariants in locals: the stores to `pre` could alias `self` as far as the
        // optimiser knows, and whether it reloaded the box from `self` in every iteration
        // depended on unrelated code around the inlined scan (3 % of a run's instructions).
        let (l, p, flight, boundary) = (self.l, &self.p[..], &self.flight, &self.boundary);
        let mut k = 0usize;
        for &j in ids {
            let s = pair_pre(&pi, &p[j as usize], j, l, now, flight, boundary);
            let b = kinematics::dot(s.d, s.dv);
            let r2 = kinematics::dot(s.d, s.d);
            let a = kinematics::dot(s.dv, s.dv);
            let c = r2 - s.sigma * s.sigma;
            let d = b * b - a * c;
            // The bound of the exact rule with the bound at entry (only ever lowered).
            let reach = c * (1.0 - 1e-12) <= (bound0 - s.tref) * (-2.0 * b);
            let keep = (j as usize != i) & (b < 0.0) & (d >= -1e-12 * (b * b + a * r2)) & reach;
            pre[k] = s;
            k += keep as usize;
        }
        for s in &pre[..k] {
            let t = pair_time_core(s.d, s.dv, s.sigma, s.tref, best.0);
            if t < best.0 {
                *best = (t, s.j);
            }
        }
    }

    /// Collision time through an explicit image shift `k` (in box lengths per axis);
    /// used by the reference engine to look through neighbouring images.
    pub fn pair_time_image(&self, i: usize, j: usize, k: [f64; D]) -> f64 {
        let (d, dv, sigma, tref) = self.pair_at_reference(i, j);
        let d = std::array::from_fn(|a| d[a] + self.l[a] * k[a]);
        pair_time_core(d, dv, sigma, tref, f64::INFINITY)
    }

    /// Image shift (in box lengths) of the pair `(min(i,j), max(i,j))` at time `now`.
    pub fn image_at(&self, i: usize, j: usize, now: f64) -> [f64; D] {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        let xa = self.position_at(a, now);
        let xb = self.position_at(b, now);
        std::array::from_fn(|k| self.boundary.image_shift(k, xa[k] - xb[k], self.l[k]))
    }

    /// Absolute time of the next line crossing of `i` (infinite without baths).
    #[inline(always)]
    pub fn line_time(&self, i: usize) -> f64 {
        let q = &self.p[i];
        self.baths.crossing_time(i, q.t, q.v, &self.flight)
    }

    /// Absolute time of the next boundary contact of `i` (infinite in a periodic box).
    #[inline(always)]
    pub fn boundary_time(&self, i: usize) -> f64 {
        self.boundary.contact_time(i, &self.p[i], &self.flight)
    }

    /// Processes the collision of `i` and `j` at time `t`: moves both, applies Eq. (1)
    /// with the pair rule's restitution, then the post-collision bath resets in index order.
    /// Returns the momentum given to the lower-index particle by the collision and the
    /// separation `x_a − x_b` at contact (through the boundary: the minimum image).
    pub fn collide(&mut self, i: usize, j: usize, t: f64) -> ([f64; D], [f64; D]) {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        self.advance(a, t);
        self.advance(b, t);
        let (pa, mut pb) = (self.p[a], self.p[b]);
        // A sheared box: `b` as the image `a` meets, `s` rows down (its velocity shifted
        // by `−s U`); the rule acts on that image and the shift is undone after.
        let mut shift = 0.0;
        let n = if W::SHEAR {
            let (off, u) = self.boundary.image_row(t);
            let d = [pa.x[0] - pb.x[0], pa.x[D - 1] - pb.x[D - 1]];
            let dv = [pa.v[0] - pb.v[0], pa.v[D - 1] - pb.v[D - 1]];
            let (s, r, _) = kinematics::sheared_image(d, dv, 0.0, xz(self.l), off, u);
            shift = s * u;
            pb.v[0] -= shift;
            from_xz(r, |k| self.min_image(k, pa.x[k] - pb.x[k]))
        } else {
            std::array::from_fn(|k| self.min_image(k, pa.x[k] - pb.x[k]))
        };
        let (sa, sb) = (pa.species as usize, pb.species as usize);
        let (ma, mb) = (pa.mass, pb.mass);
        let g: [f64; D] = std::array::from_fn(|k| pa.v[k] - pb.v[k]);
        let vn = kinematics::dot(g, n);
        self.tally.collisions += 1;
        let (s0, s1) = if sa <= sb { (sa, sb) } else { (sb, sa) };
        let ns = self.mass.len();
        self.tally.pair_collisions[s0 * ns + s1] += 1;
        self.p[a].count = self.p[a].count.wrapping_add(1);
        self.p[b].count = self.p[b].count.wrapping_add(1);
        let dv2 = kinematics::dot(g, g);
        let n2 = kinematics::dot(n, n);
        if vn >= 0.0 || vn.is_nan() || vn * vn <= GRAZING2 * n2 * dv2 {
            self.tally.grazing += 1;
            return ([0.0; D], n);
        }
        let out = self.rule.collide(&Contact {
            a,
            b,
            t,
            va: pa.v,
            vb: pb.v,
            ma,
            mb,
            n,
        });
        let r = out.r;
        let impulse: [f64; D] = std::array::from_fn(|k| ma * (out.v1[k] - pa.v[k]));
        self.p[a].v = out.v1;
        self.p[b].v = out.v2;
        if W::SHEAR {
            self.p[b].v[0] += shift;
            let c = n[D - 1] * impulse[0];
            self.tally.shear_collisional.add(c);
            self.tally
                .gross_flux
                .add((self.boundary.shear_rate() * c).abs());
        }
        self.tally.collision_loss.add(out.energy_loss);
        let mu = ma * mb / (ma + mb);
        self.tally
            .virial
            .add((pa.radius + pb.radius) * (1.0 + r) * mu * out.vn.abs());
        self.tally.gross_flux.add(out.energy_loss);
        if B::ACTIVE {
            for k in [a, b] {
                let m = self.p[k].mass;
                let mut v = self.p[k].v;
                if let Some(de) = self.baths.after_collision(k, m, &mut v) {
                    self.p[k].v = v;
                    self.tally.resets += 1;
                    let spin = self.rule.bath_reset(k, self.baths.last_temperature());
                    self.tally.add_bath(de + spin);
                    self.baths.book(de + spin);
                }
            }
        }
        (impulse, n)
    }

    /// Processes the line crossing of `i` at time `t`.
    pub fn line_cross(&mut self, i: usize, t: f64) {
        self.advance(i, t);
        let m = self.p[i].mass;
        let mut y = self.p[i].x[D - 1];
        let mut v = self.p[i].v;
        let de = self.baths.cross(i, m, &mut y, &mut v);
        let q = &mut self.p[i];
        q.x[D - 1] = y;
        q.v = v;
        q.count = q.count.wrapping_add(1);
        self.tally.line_crossings += 1;
        let spin = self.rule.bath_reset(i, self.baths.last_temperature());
        self.tally.add_bath(de + spin);
        self.baths.book(de + spin);
    }

    /// Processes the boundary event of `i` at time `t`; returns what the boundary did, or
    /// `None` if the disk touches no wall then (a moving wall's search bound: the disk
    /// is moved to `t` and its count bumped, so everything is predicted afresh, but
    /// nothing is booked).
    pub fn boundary_contact(
        &mut self,
        i: usize,
        t: f64,
    ) -> Option<crate::core::seams::BoundaryContact<D>> {
        self.advance(i, t);
        let m = self.p[i].mass;
        let mut q = self.p[i];
        let hit = self.boundary.contact(i, m, &mut q, &self.flight);
        // The contact puts the disk exactly at contact distance: the bath lines follow.
        let dy = q.x[D - 1] - self.p[i].x[D - 1];
        if dy != 0.0 {
            self.baths.on_move(i, dy);
        }
        q.count = q.count.wrapping_add(1);
        self.p[i] = q;
        if W::SHEAR {
            // A crossing of the sliding plane: the peculiar motion is unchanged, nothing
            // is injected. Up through the top (`dy < 0`, wrapped to the bottom) counts
            // `+m`, down through the bottom `−m`.
            self.tally.crossings += 1;
            self.tally.crossing_mass.add(if dy < 0.0 { m } else { -m });
            return hit;
        }
        if let Some(hit) = hit {
            self.tally.boundary_contacts += 1;
            self.tally.boundary_input.add(hit.energy);
            self.tally.gross_flux.add(hit.energy.abs());
        }
        hit
    }

    /// Velocity of `q` relative to the mean flow at its stored position: the peculiar
    /// velocity `V = v − γ̇ z x̂` in a sheared box, `v` otherwise.
    #[inline(always)]
    pub fn peculiar(&self, q: &Particle<D>) -> [f64; D] {
        if W::SHEAR {
            let mut v = q.v;
            v[0] -= self.boundary.shear_rate() * q.x[D - 1];
            v
        } else {
            q.v
        }
    }

    /// Separation `d` along `axis` in the image the boundary prescribes.
    #[inline(always)]
    pub fn min_image(&self, axis: usize, d: f64) -> f64 {
        d + self.l[axis] * self.boundary.image_shift(axis, d, self.l[axis])
    }

    /// Subtracts `offset` from every stored time (time rebasing; the caller re-predicts).
    pub fn rebase(&mut self, offset: f64) {
        for q in &mut self.p {
            q.t -= offset;
        }
        self.rule.rebase(offset);
        self.boundary.rebase(offset);
        self.time_offset += offset;
    }

    /// Total kinetic energy (of the peculiar motion in a sheared box), from the stored
    /// states.
    pub fn kinetic_energy(&self) -> f64 {
        let mut s = NeumaierSum::default();
        for q in &self.p {
            s.add(kinetic_energy(q.mass, self.peculiar(q)));
        }
        s.value()
    }

    /// Kinetic energy per species.
    pub fn kinetic_energy_by_species(&self) -> Vec<f64> {
        let mut e = vec![0.0; self.mass.len()];
        for q in &self.p {
            e[q.species as usize] += kinetic_energy(q.mass, self.peculiar(q));
        }
        e
    }

    /// Total momentum (of the peculiar motion in a sheared box, `Σ m V`).
    pub fn momentum(&self) -> [f64; D] {
        let mut p = [NeumaierSum::default(); D];
        for q in &self.p {
            let m = q.mass;
            let v = self.peculiar(q);
            for k in 0..D {
                p[k].add(m * v[k]);
            }
        }
        p.map(|s| s.value())
    }

    /// Checks the pair `(i, j)` at time `now` for overlap deeper than `tol·σ`; returns a
    /// description if it is.
    pub fn overlap(&self, i: usize, j: usize, now: f64, tol: f64) -> Option<String> {
        let xa = self.position_at(i, now);
        let xb = self.position_at(j, now);
        let r: [f64; D] = if W::SHEAR {
            let (off, u) = self.boundary.image_row(now);
            let d = [xa[0] - xb[0], xa[D - 1] - xb[D - 1]];
            let (_, r, _) = kinematics::sheared_image(d, [0.0, 0.0], 0.0, xz(self.l), off, u);
            from_xz(r, |k| self.min_image(k, xa[k] - xb[k]))
        } else {
            std::array::from_fn(|k| self.min_image(k, xa[k] - xb[k]))
        };
        let d = kinematics::dot(r, r).sqrt();
        let sigma = self.p[i].radius + self.p[j].radius;
        if d < sigma * (1.0 - tol) {
            Some(format!(
                "particles {i} and {j} overlap by {:.3e} of their contact distance {sigma} \
                 (centres {d:.15} apart)",
                (sigma - d) / sigma
            ))
        } else {
            None
        }
    }

    /// Checks particle `i` for non-finite or out-of-box values.
    pub fn check_particle(&self, i: usize) -> Option<String> {
        let q = &self.p[i];
        let finite = q.x.iter().chain(q.v.iter()).all(|z| z.is_finite()) && q.t.is_finite();
        if !finite {
            return Some(format!(
                "particle {i} has a non-finite value: x = {:?}, v = {:?}, t = {}",
                q.x, q.v, q.t
            ));
        }
        // A sheared box puts a disk leaving through the bottom at z = l_z exactly.
        let z_in = if W::SHEAR {
            (0.0..=self.l[D - 1]).contains(&q.x[D - 1])
        } else {
            (0.0..self.l[D - 1]).contains(&q.x[D - 1])
        };
        if !(0..D - 1).all(|k| (0.0..self.l[k]).contains(&q.x[k])) || !z_in {
            return Some(format!("particle {i} is outside the box: x = {:?}", q.x));
        }
        None
    }
}

/// Squared relative threshold below which a contact counts as sliding, not approaching:
/// `(r·v)² ≤ GRAZING2 · |r|² |v|²`, i.e. a normal approach below 1e-10 of the relative speed.
/// The collision rule uses the same test, so prediction and collision always agree.
pub const GRAZING2: f64 = 1e-20;

/// The pair `(i, j)` at its reference time `tref = max(t_i, t_j)`, in the minimum image
/// of its separation at `now`: separation, relative velocity, contact distance, `tref`.
/// Every pair prediction starts from exactly these numbers. Taken in the other order, the
/// separation and the relative velocity are negated exactly (IEEE subtraction is odd, the
/// image shift too) and every quantity the collision rule uses is even in them, so the
/// predicted time has the same bits either way (`tests/kinematics.rs` checks it).
///
/// Both disks are brought to `tref` by the free flight; their relative motion after
/// that is linear under any uniform field, which is why the rule needs no other input.
#[inline(always)]
fn pair_pre<F: Flight<D>, W: Boundary<D>, const D: usize>(
    pi: &Particle<D>,
    q: &Particle<D>,
    j: u32,
    l: [f64; D],
    now: f64,
    flight: &F,
    boundary: &W,
) -> PairPre<D> {
    let tref = pi.t.max(q.t);
    let (xi, vi) = flight.advance(pi.x, pi.v, tref - pi.t);
    let (xj, vj) = flight.advance(q.x, q.v, tref - q.t);
    let mut d: [f64; D] = std::array::from_fn(|k| xi[k] - xj[k]);
    let dv: [f64; D] = std::array::from_fn(|k| vi[k] - vj[k]);
    let dn = now - tref;
    for k in 0..D {
        if W::ALL_PERIODIC {
            // The same shift as `boundary.image_shift`, called directly: through the
            // trait LLVM vectorises the scan's first pass less well (4 % more
            // instructions in `predict_full`, callgrind), although the inlined code
            // computes the same.
            d[k] += l[k] * kinematics::image_shift(d[k] + dv[k] * dn, l[k]);
        } else {
            d[k] += l[k] * boundary.image_shift(k, d[k] + dv[k] * dn, l[k]);
        }
    }
    PairPre {
        d,
        dv,
        sigma: pi.radius + q.radius,
        tref,
        j,
    }
}

/// A pair's coefficients as the first pass of [`System::scan_pairs`] computed them.
#[derive(Clone, Copy, Debug)]
pub struct PairPre<const D: usize = 2> {
    d: [f64; D],
    dv: [f64; D],
    sigma: f64,
    tref: f64,
    j: u32,
}

impl<const D: usize> Default for PairPre<D> {
    fn default() -> Self {
        PairPre {
            d: [0.0; D],
            dv: [0.0; D],
            sigma: 0.0,
            tref: 0.0,
            j: 0,
        }
    }
}

/// The flow and vertical components `[a_x, a_z]` of a vector (the first and the last
/// axis): what a sheared box's geometry acts on (its boundaries exist in 2D only).
#[inline(always)]
fn xz<const D: usize>(a: [f64; D]) -> [f64; 2] {
    [a[0], a[D - 1]]
}

/// A vector with the flow and vertical components `r` and `rest(k)` along the axes
/// between them (the inverse of [`xz`] in 2D, where there are none).
#[inline(always)]
fn from_xz<const D: usize>(r: [f64; 2], rest: impl Fn(usize) -> f64) -> [f64; D] {
    std::array::from_fn(|k| {
        if k == 0 {
            r[0]
        } else if k == D - 1 {
            r[1]
        } else {
            rest(k)
        }
    })
}

/// Stable pair-time rule on a separation `d`, relative velocity `dv`, contact distance
/// `sigma`, at reference time `tref`; `bound` allows rejecting pairs whose earliest
/// possible contact `tref + c/(−2b)` is not earlier than it. Sums in axis order (the 2D
/// value is the written-out `d_x v_x + d_z v_z`'s, bit for bit).
#[inline(always)]
fn pair_time_core<const D: usize>(
    d: [f64; D],
    dv: [f64; D],
    sigma: f64,
    tref: f64,
    bound: f64,
) -> f64 {
    let b = kinematics::dot(d, dv);
    if b >= 0.0 {
        return f64::INFINITY;
    }
    let r2 = kinematics::dot(d, d);
    let a = kinematics::dot(dv, dv);
    // A normal approach slower than GRAZING of the relative speed counts as sliding: the
    // impulse of such a contact would be lost below round-off, leaving the pair
    // "approaching" at the same instant for ever (found in the r = 0.60 paper scene).
    if b * b <= GRAZING2 * r2 * a {
        return f64::INFINITY;
    }
    let c = r2 - sigma * sigma;
    if c <= 0.0 {
        return tref;
    }
    // Lower bound on the root: √D ≤ −b, so t ≥ c/(−2b); compared as
    // c > (bound − tref)(−2b) without a division (bound ≥ tref, and an infinite bound
    // rejects nothing). The factor keeps the rejection conservative against rounding.
    if c * (1.0 - 1e-12) > (bound - tref) * (-2.0 * b) {
        return f64::INFINITY;
    }
    if r2 > 16.0 * sigma * sigma {
        // Far apart at `tref` (a stale reference time in a dilute gas): `c = |r|² − σ²`
        // would carry an absolute error of order 1e-16·|r|², enough to misjudge a grazing
        // pair. Evaluate at the time of closest approach `s = −b/a` instead, where the
        // separation is at most the contact distance for a hit: `d_min² − σ²` is then
        // accurate to 1e-16·σ², and the contact time is `s − √((σ² − d_min²)/a)`, with no
        // cancellation since `|r| > 4σ`. Still a pure function of the two states.
        let s = -b / a;
        let m: [f64; D] = std::array::from_fn(|k| d[k] + dv[k] * s);
        let cm = kinematics::dot(m, m) - sigma * sigma;
        if cm >= 0.0 {
            return f64::INFINITY;
        }
        return tref + (s - (-cm / a).sqrt());
    }
    let d = b * b - a * c;
    if d < 0.0 {
        return f64::INFINITY;
    }
    tref + c / (-b + d.sqrt())
}

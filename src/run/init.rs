//! Initial states: non-overlapping placement and Maxwellian velocities, from the
//! scene seed's ChaCha8 stream 0.

use crate::core::draw::{gaussian, uniform};
use crate::core::system::Particle;
use crate::error::RunError;
use crate::io::scene::{Placement, Scene};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// From this many disks on, particles are numbered along a Z-order (Morton) curve over
/// a grid of about one disk per square, so that neighbours in space are neighbours in
/// memory: at 10⁵ and more disks the engine's state no longer fits in the caches, and
/// random numbering turns every neighbour look-up into a cache miss. Disks move only a
/// few diameters in a typical run, so the order stays good. Smaller systems keep the
/// placement order (their state fits in L2; this also keeps their results unchanged).
pub const SPATIAL_ORDER_MIN: usize = crate::core::mem::PREFETCH_MIN;

/// Interleaves the bits of `x` and `y` (16 bits each).
fn morton(x: u32, y: u32) -> u64 {
    fn spread(v: u32) -> u64 {
        let mut v = v as u64 & 0xffff_ffff;
        v = (v | (v << 16)) & 0x0000_ffff_0000_ffff;
        v = (v | (v << 8)) & 0x00ff_00ff_00ff_00ff;
        v = (v | (v << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
        v = (v | (v << 2)) & 0x3333_3333_3333_3333;
        v = (v | (v << 1)) & 0x5555_5555_5555_5555;
        v
    }
    spread(x) | (spread(y) << 1)
}

/// Sorts positions along a Z-order curve (stable, so equal keys keep their order).
fn spatial_order(p: &mut [([f64; 2], Disk)], l: [f64; 2]) {
    let side = (l[0] * l[1] / p.len() as f64).sqrt();
    let key = |x: &[f64; 2]| {
        let cx = ((x[0] / side) as u32).min(u32::MAX >> 1);
        let cy = ((x[1] / side) as u32).min(u32::MAX >> 1);
        morton(cx, cy)
    };
    p.sort_by_key(|(x, _)| key(x));
}

/// Builds the initial particles of a scene.
///
/// Positions: random sequential placement (largest disks first) with at most
/// `2000` attempts per disk, or a triangular lattice; from [`SPATIAL_ORDER_MIN`] disks on,
/// numbered along a Z-order curve. Velocities: Maxwellian at
/// `init.temperature` per species; with `zero_momentum` (and `N > 1`) the total momentum
/// is removed; then all velocities are scaled so that the kinetic energy is exactly
/// `(d.o.f./2)·T`, with `2N − 2` degrees of freedom when momentum is removed, else `2N`.
/// In a sheared box these are the peculiar velocities, and the mean flow `γ̇ z x̂` is
/// added.
///
/// # Errors
/// [`RunError::Init`] when the packing cannot be placed, naming the species and the
/// area fraction.
pub fn initial_particles(scene: &Scene) -> Result<Vec<Particle>, RunError> {
    let mut rng = ChaCha8Rng::seed_from_u64(scene.seed);
    rng.set_stream(0);
    let mut particles: Vec<Particle> = Vec::with_capacity(scene.n());
    let mut positions = match scene.placement {
        Placement::Random => random_placement(scene, &mut rng)?,
        Placement::Lattice => lattice_placement(scene, &mut rng)?,
    };
    if positions.len() >= SPATIAL_ORDER_MIN {
        spatial_order(&mut positions, scene.box_l);
    }
    for (x, d) in positions {
        particles.push(Particle {
            x,
            v: [0.0, 0.0],
            t: 0.0,
            radius: d.radius,
            count: 0,
            species: d.species as u32,
            mass: d.mass,
        });
    }
    // Velocities in particle order.
    let t0 = scene.init_temperature;
    for q in &mut particles {
        let m = q.mass;
        let sd = (t0 / m).sqrt();
        q.v = [sd * gaussian(&mut rng), sd * gaussian(&mut rng)];
    }
    let n = particles.len();
    let zero_p = scene.zero_momentum && n > 1;
    if zero_p {
        let (mut px, mut py, mut mt) = (0.0, 0.0, 0.0);
        for q in &particles {
            let m = q.mass;
            px += m * q.v[0];
            py += m * q.v[1];
            mt += m;
        }
        for q in &mut particles {
            q.v[0] -= px / mt;
            q.v[1] -= py / mt;
        }
    }
    let e: f64 = particles
        .iter()
        .map(|q| 0.5 * q.mass * (q.v[0] * q.v[0] + q.v[1] * q.v[1]))
        .sum();
    let dof = if zero_p { 2 * n - 2 } else { 2 * n };
    let target = 0.5 * dof as f64 * t0;
    if e > 0.0 {
        let s = (target / e).sqrt();
        for q in &mut particles {
            q.v[0] *= s;
            q.v[1] *= s;
        }
    }
    if let Some(sh) = scene.shear {
        // A sheared box starts in its mean flow: the Maxwellian above is the peculiar
        // velocity `V`, and `v = V + γ̇ z x̂`.
        for q in &mut particles {
            q.v[0] += sh.rate * q.x[1];
        }
    }
    Ok(particles)
}

/// One disk to place: species, radius, mass.
#[derive(Clone, Copy, Debug)]
struct Disk {
    species: usize,
    radius: f64,
    mass: f64,
}

/// Disks in placement order: species by largest radius first, then scene order; within
/// a size-distributed species, largest disks first (stable, so equal radii keep the
/// order they were drawn in).
fn placement_order(scene: &Scene) -> Vec<Disk> {
    let mut order: Vec<usize> = (0..scene.species.len()).collect();
    order.sort_by(|&a, &b| scene.species[b].radius.total_cmp(&scene.species[a].radius));
    let mut out = Vec::with_capacity(scene.n());
    for s in order {
        let sp = &scene.species[s];
        let mut disks: Vec<Disk> = (0..sp.count)
            .map(|j| Disk {
                species: s,
                radius: sp.radius_of(j),
                mass: sp.mass_of(j),
            })
            .collect();
        if !sp.radii.is_empty() {
            disks.sort_by(|a, b| b.radius.total_cmp(&a.radius));
        }
        out.extend(disks);
    }
    out
}

fn random_placement(
    scene: &Scene,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<([f64; 2], Disk)>, RunError> {
    const ATTEMPTS: usize = 2000;
    let [lx, ly] = scene.box_l;
    let rmax = scene.max_radius();
    let sigma_max = 2.0 * rmax;
    // Cells no smaller than the largest contact distance, and no more of them than
    // about four per disk: a dilute scene of tiny disks would otherwise allocate a
    // grid by its box over its radii (400 disks of radius 1e-4 in 100 × 40: 400 MB).
    // Larger cells find the same overlaps; they only hold more candidates.
    let mut ncx = ((lx / sigma_max) as usize).clamp(1, 4096);
    let mut ncy = ((ly / sigma_max) as usize).clamp(1, 4096);
    let most = 4 * scene.n() + 16;
    if ncx * ncy > most {
        let f = ((ncx * ncy) as f64 / most as f64).sqrt();
        ncx = ((ncx as f64 / f) as usize).max(1);
        ncy = ((ncy as f64 / f) as usize).max(1);
    }
    let (wx, wy) = (lx / ncx as f64, ly / ncy as f64);
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); ncx * ncy];
    let mut placed: Vec<([f64; 2], Disk)> = Vec::with_capacity(scene.n());
    for d in placement_order(scene) {
        let (r, s) = (d.radius, d.species);
        let mut ok = false;
        for _ in 0..ATTEMPTS {
            // Along an axis with walls the centre keeps its radius from both (beyond a
            // vibrating wall's whole sweep).
            let along = |u: f64, axis: usize, l: f64| match scene.walls[axis] {
                Some(p) => {
                    let (lo, hi) = (r + p.low.reach(), l - r - p.high.reach());
                    lo + u * (hi - lo)
                }
                None => u * l,
            };
            let x = [along(uniform(rng), 0, lx), along(uniform(rng), 1, ly)];
            let cx = ((x[0] / wx) as usize).min(ncx - 1);
            let cy = ((x[1] / wy) as usize).min(ncy - 1);
            let mut free = true;
            'scan: for ddy in [ncy - 1, 0, 1] {
                for ddx in [ncx - 1, 0, 1] {
                    let c = ((cy + ddy) % ncy) * ncx + (cx + ddx) % ncx;
                    for &k in &grid[c] {
                        let (y, dk) = placed[k];
                        let dx = crate::core::kinematics::min_image(x[0] - y[0], lx);
                        let dy = crate::core::kinematics::min_image(x[1] - y[1], ly);
                        let sig = r + dk.radius;
                        if dx * dx + dy * dy < sig * sig * (1.0 + 1e-9) {
                            free = false;
                            break 'scan;
                        }
                    }
                }
            }
            if free {
                grid[cy * ncx + cx].push(placed.len());
                placed.push((x, d));
                ok = true;
                break;
            }
        }
        if !ok {
            return Err(RunError::Init(format!(
                "could not place disk {} of {} (species `{}`) after {ATTEMPTS} random attempts: \
                 area fraction {:.4} is too dense for random placement; \
                 use `placement = \"lattice\"` in [init]",
                placed.len() + 1,
                scene.n(),
                scene.species[s].name,
                scene.area_fraction()
            )));
        }
    }
    Ok(placed)
}

fn lattice_placement(
    scene: &Scene,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<([f64; 2], Disk)>, RunError> {
    // Between walls the lattice fills the band the largest centres can reach, [a_max,
    // l − a_max], as if that band were periodic (conservative: the seam is a real gap).
    let rmax = scene.max_radius();
    let band = |axis: usize| {
        let l = scene.box_l[axis];
        match scene.walls[axis] {
            Some(p) => (
                rmax + p.low.reach(),
                l - 2.0 * rmax - p.low.reach() - p.high.reach(),
            ),
            None => (0.0, l),
        }
    };
    let ((ox, lx), (oy, ly)) = (band(0), band(1));
    let n = scene.n();
    // Triangular lattice with an even number of rows (periodic), choosing the row count
    // that gives the largest nearest-neighbour distance.
    let nearest_of = |rows: usize| {
        let cols = n.div_ceil(rows).max(1);
        let (dx, dy) = (lx / cols as f64, ly / rows as f64);
        (dx.min((dx * dx / 4.0 + dy * dy).sqrt()).min(dy * 2.0), cols)
    };
    let mut rows = 2;
    let mut best = nearest_of(2);
    let mut r = 4;
    while r <= 2 * n + 2 {
        let c = nearest_of(r);
        if c.0 > best.0 {
            best = c;
            rows = r;
        }
        r += 2;
    }
    let (nearest, cols) = best;
    let (dx, dy) = (lx / cols as f64, ly / rows as f64);
    let sigma_max = 2.0 * scene.max_radius();
    if nearest < sigma_max * (1.0 + 1e-9) {
        return Err(RunError::Init(format!(
            "a {cols}×{rows} triangular lattice has nearest-neighbour distance {nearest:.4}, \
             less than the largest contact distance {sigma_max}: the packing (area fraction {:.4}) \
             cannot be placed on a lattice",
            scene.area_fraction()
        )));
    }
    let mut sites: Vec<[f64; 2]> = Vec::with_capacity(rows * cols);
    for r in 0..rows {
        let shift = if r % 2 == 1 { 0.5 * dx } else { 0.0 };
        for c in 0..cols {
            sites.push([(c as f64 + 0.25) * dx + shift, (r as f64 + 0.5) * dy]);
        }
    }
    // Choose n sites and assign species by a seeded Fisher–Yates shuffle.
    for k in (1..sites.len()).rev() {
        let j = (rng.next_u64() % (k as u64 + 1)) as usize;
        sites.swap(k, j);
    }
    Ok(sites
        .into_iter()
        .zip(placement_order(scene))
        .map(|(x, d)| ([ox + x[0].rem_euclid(lx), oy + x[1].rem_euclid(ly)], d))
        .collect())
}

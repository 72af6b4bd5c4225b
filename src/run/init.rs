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

/// Interleaves the low 21 bits of each of three coordinates.
fn morton3(c: [u32; 3]) -> u64 {
    fn spread(v: u32) -> u64 {
        let mut v = v as u64 & 0x1f_ffff;
        v = (v | (v << 32)) & 0x001f_0000_0000_ffff;
        v = (v | (v << 16)) & 0x001f_0000_ff00_00ff;
        v = (v | (v << 8)) & 0x100f_00f0_0f00_f00f;
        v = (v | (v << 4)) & 0x10c3_0c30_c30c_30c3;
        v = (v | (v << 2)) & 0x1249_2492_4924_9249;
        v
    }
    spread(c[0]) | (spread(c[1]) << 1) | (spread(c[2]) << 2)
}

/// Sorts positions along a Z-order curve (stable, so equal keys keep their order), over
/// cells of about one particle each.
fn spatial_order<const D: usize>(p: &mut [([f64; D], Disk)], l: [f64; D]) {
    let measure: f64 = l.iter().product();
    let per = measure / p.len() as f64;
    let side = if D == 2 { per.sqrt() } else { per.cbrt() };
    let key = |x: &[f64; D]| {
        let c: [u32; D] = std::array::from_fn(|k| ((x[k] / side) as u32).min(u32::MAX >> 1));
        if D == 2 {
            morton(c[0], c[1])
        } else {
            morton3(std::array::from_fn(|k| c[k.min(D - 1)]))
        }
    };
    p.sort_by_key(|(x, _)| key(x));
}

/// Builds the initial disks of a scene (see [`initial_state`]).
///
/// # Errors
/// As [`initial_state`].
pub fn initial_particles(scene: &Scene) -> Result<Vec<Particle>, RunError> {
    initial_state::<2>(scene)
}

/// Builds the initial particles of a scene in `D` dimensions (the scene's own).
///
/// Positions: random sequential placement (largest particles first) with at most
/// `2000` attempts per particle, or a lattice (triangular for disks, simple cubic for
/// spheres); from [`SPATIAL_ORDER_MIN`] particles on, numbered along a Z-order curve.
/// Velocities: Maxwellian at `init.temperature` per species; with `zero_momentum` (and
/// `N > 1`) the total momentum is removed; then all velocities are scaled so that the
/// kinetic energy is exactly `(d.o.f./2)·T`, with `D N − D` degrees of freedom when
/// momentum is removed, else `D N`. In a sheared box these are the peculiar velocities,
/// and the mean flow `γ̇ z x̂` is added.
///
/// # Errors
/// [`RunError::Init`] when the packing cannot be placed, naming the species and the
/// packing fraction.
pub fn initial_state<const D: usize>(scene: &Scene) -> Result<Vec<Particle<D>>, RunError> {
    let mut rng = ChaCha8Rng::seed_from_u64(scene.seed);
    rng.set_stream(0);
    let mut particles: Vec<Particle<D>> = Vec::with_capacity(scene.n());
    let mut positions = match scene.placement {
        Placement::Random => random_placement::<D>(scene, &mut rng)?,
        Placement::Lattice if D == 2 => lattice_placement(scene, &mut rng)?
            .into_iter()
            .map(|(x, d)| (std::array::from_fn(|k| x[k]), d))
            .collect(),
        Placement::Lattice => cubic_placement::<D>(scene, &mut rng)?,
    };
    if positions.len() >= SPATIAL_ORDER_MIN {
        spatial_order(&mut positions, scene.sides::<D>());
    }
    for (x, d) in positions {
        particles.push(Particle {
            x,
            v: [0.0; D],
            t: 0.0,
            radius: d.radius,
            count: 0,
            species: d.species as u32,
            mass: d.mass,
        });
    }
    // Velocities in particle order, components in axis order.
    let t0 = scene.init_temperature;
    for q in &mut particles {
        let m = q.mass;
        let sd = (t0 / m).sqrt();
        for k in 0..D {
            q.v[k] = sd * gaussian(&mut rng);
        }
    }
    let n = particles.len();
    let zero_p = scene.zero_momentum && n > 1;
    if zero_p {
        let (mut p, mut mt) = ([0.0; D], 0.0);
        for q in &particles {
            let m = q.mass;
            for (pk, vk) in p.iter_mut().zip(q.v) {
                *pk += m * vk;
            }
            mt += m;
        }
        for q in &mut particles {
            for (vk, pk) in q.v.iter_mut().zip(p) {
                *vk -= pk / mt;
            }
        }
    }
    let e: f64 = particles
        .iter()
        .map(|q| crate::core::kinematics::kinetic_energy(q.mass, q.v))
        .sum();
    let dof = if zero_p { D * n - D } else { D * n };
    let target = 0.5 * dof as f64 * t0;
    if e > 0.0 {
        let s = (target / e).sqrt();
        for q in &mut particles {
            for k in 0..D {
                q.v[k] *= s;
            }
        }
    }
    if let Some(sh) = scene.shear {
        // A sheared box starts in its mean flow: the Maxwellian above is the peculiar
        // velocity `V`, and `v = V + γ̇ z x̂`.
        for q in &mut particles {
            q.v[0] += sh.rate * q.x[D - 1];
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

fn random_placement<const D: usize>(
    scene: &Scene,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<([f64; D], Disk)>, RunError> {
    const ATTEMPTS: usize = 2000;
    let l = scene.sides::<D>();
    let rmax = scene.max_radius();
    let sigma_max = 2.0 * rmax;
    // Cells no smaller than the largest contact distance, and no more of them than
    // about four per disk: a dilute scene of tiny disks would otherwise allocate a
    // grid by its box over its radii (400 disks of radius 1e-4 in 100 × 40: 400 MB).
    // Larger cells find the same overlaps; they only hold more candidates.
    let mut nc: [usize; D] = std::array::from_fn(|k| ((l[k] / sigma_max) as usize).clamp(1, 4096));
    let most = 4 * scene.n() + 16;
    let cells = nc.iter().product::<usize>();
    if cells > most {
        let r = cells as f64 / most as f64;
        let f = if D == 2 { r.sqrt() } else { r.cbrt() };
        nc = std::array::from_fn(|k| ((nc[k] as f64 / f) as usize).max(1));
    }
    let w: [f64; D] = std::array::from_fn(|k| l[k] / nc[k] as f64);
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); nc.iter().product()];
    let mut placed: Vec<([f64; D], Disk)> = Vec::with_capacity(scene.n());
    let wall_of = |axis: usize| scene.walls_along::<D>(axis);
    for d in placement_order(scene) {
        let (r, s) = (d.radius, d.species);
        let mut ok = false;
        for _ in 0..ATTEMPTS {
            // Along an axis with walls the centre keeps its radius from both (beyond a
            // vibrating wall's whole sweep).
            let mut x = [0.0; D];
            for k in 0..D {
                let u = uniform(rng);
                x[k] = match wall_of(k) {
                    Some(p) => {
                        let (lo, hi) = (r + p.low.reach(), l[k] - r - p.high.reach());
                        lo + u * (hi - lo)
                    }
                    None => u * l[k],
                };
            }
            let c: [usize; D] = std::array::from_fn(|k| ((x[k] / w[k]) as usize).min(nc[k] - 1));
            let mut free = true;
            // The 3^D block around the cell, as an odometer over the axes.
            let mut off = [0usize; D];
            'scan: loop {
                let mut cell = 0;
                for k in (0..D).rev() {
                    let ck = (c[k] + [nc[k] - 1, 0, 1][off[k]]) % nc[k];
                    cell = cell * nc[k] + ck;
                }
                for &j in &grid[cell] {
                    let (y, dj) = &placed[j];
                    let mut d2 = 0.0;
                    for k in 0..D {
                        let dk = crate::core::kinematics::min_image(x[k] - y[k], l[k]);
                        d2 += dk * dk;
                    }
                    let sig = r + dj.radius;
                    if d2 < sig * sig * (1.0 + 1e-9) {
                        free = false;
                        break 'scan;
                    }
                }
                let mut k = 0;
                loop {
                    off[k] += 1;
                    if off[k] < 3 {
                        break;
                    }
                    off[k] = 0;
                    k += 1;
                    if k == D {
                        break 'scan;
                    }
                }
            }
            if free {
                let mut cell = 0;
                for k in (0..D).rev() {
                    cell = cell * nc[k] + c[k];
                }
                grid[cell].push(placed.len());
                placed.push((x, d));
                ok = true;
                break;
            }
        }
        if !ok {
            let what = if D == 3 { "sphere" } else { "disk" };
            let fraction = if D == 3 { "volume" } else { "area" };
            return Err(RunError::Init(format!(
                "could not place {what} {} of {} (species `{}`) after {ATTEMPTS} random attempts: \
                 {fraction} fraction {:.4} is too dense for random placement; \
                 use `placement = \"lattice\"` in [init]",
                placed.len() + 1,
                scene.n(),
                scene.species[s].name,
                scene.packing_fraction()
            )));
        }
    }
    Ok(placed)
}

/// A simple cubic lattice of spheres: `n_x n_y n_z ≥ N` sites with
/// the spacing along each axis as even as the sides allow, the sites chosen and the
/// species assigned by a seeded shuffle (it holds volume fractions up to `π/6 ≈ 0.52`
/// for a cube; the run's first collisions melt it).
fn cubic_placement<const D: usize>(
    scene: &Scene,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<([f64; D], Disk)>, RunError> {
    let sides = scene.sides::<D>();
    let rmax = scene.max_radius();
    // Between walls the lattice fills the band the largest centres can reach, beyond a
    // vibrating wall's sweep, as the disks' lattice does.
    let band = |k: usize| match scene.walls_along::<D>(k) {
        Some(p) => (
            rmax + p.low.reach(),
            sides[k] - 2.0 * rmax - p.low.reach() - p.high.reach(),
        ),
        None => (0.0, sides[k]),
    };
    let origin: [f64; D] = std::array::from_fn(|k| band(k).0);
    let l: [f64; D] = std::array::from_fn(|k| band(k).1);
    let n = scene.n();
    let measure: f64 = l.iter().product();
    let spacing = (measure / n as f64).powf(1.0 / D as f64);
    let mut nc: [usize; D] = std::array::from_fn(|k| ((l[k] / spacing).floor() as usize).max(1));
    // Grow the axis with the widest spacing until the sites suffice.
    while nc.iter().product::<usize>() < n {
        let k = (0..D)
            .max_by(|&a, &b| (l[a] / nc[a] as f64).total_cmp(&(l[b] / nc[b] as f64)))
            .unwrap_or(0);
        nc[k] += 1;
    }
    let nearest = (0..D)
        .map(|k| l[k] / nc[k] as f64)
        .fold(f64::INFINITY, f64::min);
    let sigma_max = 2.0 * scene.max_radius();
    if nearest < sigma_max * (1.0 + 1e-9) {
        return Err(RunError::Init(format!(
            "a simple cubic lattice of {} sites has nearest-neighbour distance {nearest:.4}, \
             less than the largest contact distance {sigma_max}: the packing (volume fraction {:.4}) \
             cannot be placed on a lattice",
            nc.iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join("×"),
            scene.packing_fraction()
        )));
    }
    let total: usize = nc.iter().product();
    let mut sites: Vec<[f64; D]> = (0..total)
        .map(|mut s| {
            std::array::from_fn(|k| {
                let c = s % nc[k];
                s /= nc[k];
                origin[k] + (c as f64 + 0.5) * l[k] / nc[k] as f64
            })
        })
        .collect();
    for k in (1..sites.len()).rev() {
        let j = (rng.next_u64() % (k as u64 + 1)) as usize;
        sites.swap(k, j);
    }
    Ok(sites.into_iter().zip(placement_order(scene)).collect())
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
            scene.packing_fraction()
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

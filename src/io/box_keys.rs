//! The box of a scene: its dimension (`dimension = 2` or `3`), its sides, and the
//! geometry the rest of the code asks of it; what a sphere scene may name.

use crate::error::SceneError;
use crate::io::scene::Scene;
use crate::io::species::{Species, finite_positive};

/// `dimension`: 2 (disks, the default) or 3 (spheres).
pub(crate) fn dimension_key(raw: Option<u32>) -> Result<usize, SceneError> {
    match raw {
        None | Some(2) => Ok(2),
        Some(3) => Ok(3),
        Some(d) => Err(SceneError::field(
            "dimension",
            format!("must be 2 (disks) or 3 (spheres), got {d}"),
        )),
    }
}

/// `[box]`: `lx, ly` for disks (`ly` the vertical), `lx, ly, lz` for spheres (`lz` the
/// vertical). Returns the sides along x and the vertical, and the spheres' `ly`.
pub(crate) fn box_key(
    dimension: usize,
    lx: f64,
    ly: f64,
    lz: Option<f64>,
) -> Result<([f64; 2], Option<f64>), SceneError> {
    match (dimension, lz) {
        (2, None) => Ok((
            [
                finite_positive("box.lx", lx)?,
                finite_positive("box.ly", ly)?,
            ],
            None,
        )),
        (2, Some(_)) => Err(SceneError::field(
            "box.lz",
            "a disk scene has two sides, lx and ly (ly the vertical); add `dimension = 3` for spheres",
        )),
        (_, Some(lz)) => Ok((
            [
                finite_positive("box.lx", lx)?,
                finite_positive("box.lz", lz)?,
            ],
            Some(finite_positive("box.ly", ly)?),
        )),
        (_, None) => Err(SceneError::field(
            "box.lz",
            "missing: a sphere scene (dimension = 3) has three sides lx, ly, lz (z the vertical)",
        )),
    }
}

/// What a sphere scene (`dimension = 3`) can name today: walls along x and z (hard,
/// thermal, vibrating; y stays periodic), gravity, elastic, constant-`r` or TC collisions
/// (or none), bath planes, size distributions, the run, init and profile keys. Every
/// other table, given as `(key, present)`, is refused by name, so that no 2D-only effect
/// runs on spheres.
pub(crate) fn spheres_offer(tables: &[(&str, bool)]) -> Result<(), SceneError> {
    for &(key, present) in tables {
        if present {
            // The time series itself is written for spheres; its table holds only the
            // disks' flow modes.
            let what = if key == "timeseries" {
                "`[timeseries] flow_modes` (the flow-corrected temperatures) is not available for \
                 spheres (dimension = 3) in this build; timeseries.csv is written without it"
                    .to_string()
            } else {
                format!("`[{key}]` is not available for spheres (dimension = 3) in this build")
            };
            return Err(SceneError::field(
                key,
                format!(
                    "{what}: sphere scenes have walls, gravity, elastic, constant-r or TC \
                     collisions, rough spheres, bath planes and size distributions"
                ),
            ));
        }
    }
    Ok(())
}

impl Scene {
    /// The walls bounding coordinate `k` in `D` dimensions: x, the vertical (the last
    /// coordinate) or, for spheres, y (`None`: periodic).
    pub fn walls_along<const D: usize>(&self, k: usize) -> Option<crate::effects::WallPair> {
        if k == 0 {
            self.walls[0]
        } else if k == D - 1 {
            self.walls[1]
        } else {
            self.walls_y
        }
    }

    /// Whether any axis has walls.
    pub fn has_walls(&self) -> bool {
        self.walls.iter().any(Option::is_some) || self.walls_y.is_some()
    }

    /// The uniform acceleration in `D` dimensions, the vertical last (`None`: free
    /// flight).
    pub fn gravity_vector<const D: usize>(&self) -> Option<[f64; D]> {
        let g = self.gravity?;
        let all = [g[0], self.gravity_y.unwrap_or(0.0), g[1]];
        Some(if D == 2 {
            std::array::from_fn(|k| g[k])
        } else {
            std::array::from_fn(|k| all[k])
        })
    }

    /// The box sides in `D` dimensions, the vertical last: `[lx, ly]` for disks,
    /// `[lx, ly, lz]` for spheres.
    ///
    /// # Panics
    /// If `D` is not the scene's [`Scene::dimension`] (a caller's mix-up, never input).
    pub fn sides<const D: usize>(&self) -> [f64; D] {
        assert_eq!(
            D, self.dimension,
            "a {}D scene asked for {D} sides",
            self.dimension
        );
        let all = match self.box_y {
            Some(y) => [self.box_l[0], y, self.box_l[1]],
            None => [self.box_l[0], self.box_l[1], f64::NAN],
        };
        std::array::from_fn(|k| all[k])
    }

    /// The box's horizontal cross-section: `lx` for disks (a line), `lx ly` for spheres.
    pub fn cross_section(&self) -> f64 {
        self.box_l[0] * self.box_y.unwrap_or(1.0)
    }

    /// The box's area (disks) or volume (spheres).
    pub fn box_measure(&self) -> f64 {
        self.cross_section() * self.box_l[1]
    }

    /// Area fraction for disks, volume fraction `Σ (4π/3) a³ / V` for spheres.
    pub fn packing_fraction(&self) -> f64 {
        if self.dimension == 3 {
            self.species.iter().map(Species::volume).sum::<f64>() / self.box_measure()
        } else {
            self.area_fraction()
        }
    }

    /// Total number of disks.
    pub fn n(&self) -> usize {
        self.species.iter().map(|s| s.count).sum()
    }

    /// Area fraction `ν = Σ π a_k² N_k / (lx ly)`.
    pub fn area_fraction(&self) -> f64 {
        self.species.iter().map(Species::area).sum::<f64>() / (self.box_l[0] * self.box_l[1])
    }

    /// Index of the species with the largest radius (the last of equal ones).
    pub fn largest_species(&self) -> usize {
        (0..self.species.len())
            .max_by(|&a, &b| self.species[a].radius.total_cmp(&self.species[b].radius))
            .unwrap_or(0)
    }

    /// Largest radius.
    pub fn max_radius(&self) -> f64 {
        self.species.iter().map(|s| s.radius).fold(0.0, f64::max)
    }
}

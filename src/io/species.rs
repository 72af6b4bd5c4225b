//! One species of disks, and the value checks every scene key shares. A leaf: the scene
//! key modules ([`crate::io::sizes`], [`crate::io::rough`], the walls' keys) and
//! [`crate::io::scene`] import it, and it imports none of them.

use crate::error::SceneError;

/// One species of disks (or one size class of a size distribution, [`crate::io::sizes`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Species {
    /// Name used in outputs.
    pub name: String,
    /// Radius in units of `a`; with a size distribution the largest radius of the
    /// species (contact distances, cells).
    pub radius: f64,
    /// Mass in units of `m_S`; defaults to `radius³` (the paper's choice, `m_L = 8 m_S`);
    /// with a size distribution the mean mass.
    pub mass: f64,
    /// Number of disks.
    pub count: usize,
    /// The `[[species]]` table it comes from (a size class: the distribution's name).
    pub family: String,
    /// Radius of each disk (size distributions); empty: every disk has `radius`.
    #[serde(skip)]
    pub radii: Vec<f64>,
    /// Mass of each disk (size distributions); empty: every disk has `mass`.
    #[serde(skip)]
    pub masses: Vec<f64>,
    /// Radius range `[e_{k−1}, e_k)` of a size class.
    pub class_range: Option<[f64; 2]>,
    /// Density `ρ` of `m = ρ a³` when the masses follow the radii.
    pub density: Option<f64>,
    /// A mass given for every disk of a size distribution.
    #[serde(skip)]
    pub fixed_mass: Option<f64>,
}

impl Species {
    /// `count` disks of one radius and mass.
    pub fn new(name: &str, radius: f64, mass: f64, count: usize) -> Species {
        Species {
            name: name.to_string(),
            radius,
            mass,
            count,
            family: name.to_string(),
            radii: Vec::new(),
            masses: Vec::new(),
            class_range: None,
            density: None,
            fixed_mass: None,
        }
    }

    /// Radius of the `j`-th disk.
    pub fn radius_of(&self, j: usize) -> f64 {
        self.radii.get(j).copied().unwrap_or(self.radius)
    }

    /// Mass of the `j`-th disk.
    pub fn mass_of(&self, j: usize) -> f64 {
        self.masses.get(j).copied().unwrap_or(self.mass)
    }

    /// Area of all its disks, `Σ π a²`.
    pub fn area(&self) -> f64 {
        if self.radii.is_empty() {
            self.count as f64 * std::f64::consts::PI * self.radius * self.radius
        } else {
            self.radii
                .iter()
                .map(|a| std::f64::consts::PI * a * a)
                .sum()
        }
    }

    /// Volume of all its spheres, `Σ (4π/3) a³` (a sphere scene).
    pub fn volume(&self) -> f64 {
        let v = |a: f64| 4.0 / 3.0 * std::f64::consts::PI * a * a * a;
        if self.radii.is_empty() {
            self.count as f64 * v(self.radius)
        } else {
            self.radii.iter().map(|&a| v(a)).sum()
        }
    }

    /// Smallest radius.
    pub fn min_radius(&self) -> f64 {
        self.radii.iter().copied().fold(self.radius, f64::min)
    }
}

/// `x` if it is finite and positive, else an error naming `field`.
pub(crate) fn finite_positive(field: &str, x: f64) -> Result<f64, SceneError> {
    if !x.is_finite() {
        return Err(SceneError::field(
            field,
            format!("must be a finite number, got {x}"),
        ));
    }
    if x <= 0.0 {
        return Err(SceneError::field(field, format!("must be > 0, got {x}")));
    }
    Ok(x)
}

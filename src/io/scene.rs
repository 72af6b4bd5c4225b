//! Scene files: TOML (`version = 1`, unknown keys rejected) validated into typed
//! parameters. Every error names the field and the reason.
//!
//! Units: lengths in small-disk radii `a`, masses in `m_S`, temperatures with `k_B = 1`,
//! times in `τ0 = a √(m_S/T)` at `T = 1` (PHYSICS.md §0).

pub use crate::core::engine::Checker;
pub use crate::effects::lines::{BathLine, SignMode};
pub use crate::effects::walls::{Wall, WallPair};
use crate::error::SceneError;
use crate::io::box_keys::{box_key, dimension_key, spheres_offer};
use crate::io::gravity_keys::gravity_key;
pub use crate::io::observe_keys::{MsdSpec, RdfSpec, VelocitySpec};
use crate::io::observe_keys::{
    RawMsd, RawRdf, RawTimeseries, RawVelocities, flow_modes_key, msd_key, rdf_key, velocities_key,
};
pub use crate::io::rough::RoughSpec;
use crate::io::run_keys::{RawLog, RawRun, RunKeys, run_keys};
use crate::io::shear_keys::{Around, RawShear, ShearSpec, shear_key};
use crate::io::sizes::RawSpecies;
pub use crate::io::species::Species;
pub(crate) use crate::io::species::finite_positive;
use crate::io::wall_keys::{RawWall, RawWallPair, RawWalls};
pub use crate::observe::schedule::Schedule;
use serde::Deserialize;
use std::path::Path;

/// The scene-file versions this build understands.
pub const SCENE_VERSION: u32 = 1;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    version: u32,
    dimension: Option<u32>,
    name: Option<String>,
    description: Option<String>,
    seed: Option<u64>,
    #[serde(rename = "box")]
    box_: RawBox,
    species: Vec<RawSpecies>,
    collisions: Option<RawCollisions>,
    baths: Option<RawBaths>,
    init: Option<RawInit>,
    run: Option<RawRun>,
    profiles: Option<RawProfiles>,
    walls: Option<RawWalls>,
    gravity: Option<toml::Value>,
    rough: Option<toml::Value>,
    shear: Option<RawShear>,
    timeseries: Option<RawTimeseries>,
    rdf: Option<RawRdf>,
    velocities: Option<RawVelocities>,
    msd: Option<RawMsd>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBox {
    lx: f64,
    ly: f64,
    lz: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCollisions {
    enabled: Option<bool>,
    restitution: Option<f64>,
    tc: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBaths {
    sign: Option<SignMode>,
    reset_distance: Option<f64>,
    line: Vec<RawLine>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLine {
    z: f64,
    temperature: f64,
    sign: Option<SignMode>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInit {
    temperature: Option<f64>,
    placement: Option<Placement>,
    zero_momentum: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProfiles {
    slices: Option<usize>,
    z_unit: Option<f64>,
}

/// How the initial positions are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Placement {
    /// Random sequential placement without overlap, largest disks first.
    Random,
    /// A triangular lattice (for dense packings), species shuffled over the sites.
    Lattice,
}

/// Validated scene parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Scene {
    /// Scene name (defaults to the file stem).
    pub name: String,
    /// Free text.
    pub description: String,
    /// Base seed of the run.
    pub seed: u64,
    /// 2 (disks) or 3 (spheres; `dimension = 3`).
    pub dimension: usize,
    /// Box sides along x and the vertical: `[lx, ly]` for disks, `[lx, lz]` for spheres
    /// (whose third side is [`Scene::box_y`]); [`Scene::sides`] gives all of them.
    pub box_l: [f64; 2],
    /// Spheres: the horizontal side `ly` across x and the vertical (`None` for disks).
    pub box_y: Option<f64>,
    /// Walls along x and z (`None`: periodic along that axis), at `0` and the box length.
    pub walls: [Option<WallPair>; 2],
    /// Spheres: walls along y (`None`: periodic).
    pub walls_y: Option<WallPair>,
    /// Uniform acceleration along x and the vertical, `[g_x, g_z]` (`None`: free flight);
    /// [`Scene::gravity_vector`] gives all components.
    pub gravity: Option<[f64; 2]>,
    /// Spheres: the acceleration's component along y (`None` for disks or without
    /// gravity).
    pub gravity_y: Option<f64>,
    /// Rough disks (PHYSICS.md §7) or spheres (PHYSICS-3D.md §1); `None`: smooth.
    pub rough: Option<RoughSpec>,
    /// Uniform shear flow through Lees–Edwards boundaries (PHYSICS-SHEAR.md §1);
    /// `None`: an unsheared box.
    pub shear: Option<ShearSpec>,
    /// The species.
    pub species: Vec<Species>,
    /// Normal restitution coefficient `r` in `[0, 1]`.
    pub restitution: f64,
    /// TC model contact duration `t_c` (Luding & McNamara 1998); `None` when off.
    pub tc: Option<f64>,
    /// Bath lines, sorted by `z`; empty when the scene has no baths.
    pub lines: Vec<BathLine>,
    /// A particle whose centre is closer than this to a line after a collision is reset
    /// by Eq. (2) (the paper: `a_L`). Defaults to the largest radius.
    pub reset_distance: f64,
    /// Temperature of the initial Maxwellian.
    pub init_temperature: f64,
    /// Initial placement.
    pub placement: Placement,
    /// Remove the total momentum of the initial state.
    pub zero_momentum: bool,
    /// Whether disks collide (`false`: an ideal gas, [`crate::effects::Ghost`]; walls
    /// and lines act as before).
    pub collisions_enabled: bool,
    /// Collisions before sampling starts.
    pub warmup_collisions: u64,
    /// Collisions while sampling (`u64::MAX`: no collision limit, another stop ends
    /// the run).
    pub collisions: u64,
    /// Time between samples of a time schedule, and of the studies that sample in time.
    pub sample_interval: f64,
    /// When `edmd run` samples (profiles, pressure, `timeseries.csv`): in time (every
    /// [`Scene::sample_interval`], whatever the interval stored here), or in collisions
    /// per particle (the default for a cooling scene: dissipative, with no energy input).
    pub schedule: Schedule,
    /// End the run at this simulated time (from the start of the run).
    pub stop_time: Option<f64>,
    /// End the run after this many collisions per particle (`2 × collisions / N`, from
    /// the start of the run).
    pub stop_collisions_per_particle: Option<f64>,
    /// End the run at the first sample whose temperature (all disks) is at or below
    /// this.
    pub stop_temperature: Option<f64>,
    /// Flow modes `|n| ≤ K` removed for the time series' `temperature_flow_removed`
    /// (periodic boxes); `None`: not computed.
    pub flow_modes: Option<u32>,
    /// The radial distribution function per species pair (`rdf.csv`); `None`: not
    /// observed.
    pub rdf: Option<RdfSpec>,
    /// Velocity distributions per species (`velocities.csv`); `None`: not observed.
    pub velocities: Option<VelocitySpec>,
    /// Mean squared displacement and velocity autocorrelation (`msd.csv`); `None`: not
    /// observed.
    pub msd: Option<MsdSpec>,
    /// State checking.
    pub checker: Checker,
    /// The engine's cells (`run.grid`: a mixture's two-level grid where it pays, or as
    /// asked).
    pub grid: crate::core::mixgrid::GridChoice,
    /// Number of profile slices along z.
    pub slices: usize,
    /// Length unit of the profile axis (the paper's `Z = z/(2 a_S)`: `2 × smallest radius`).
    pub z_unit: f64,
}

/// A TOML error as a [`SceneError::Parse`] with the line and column it points at.
pub(crate) fn toml_error(text: &str, e: &toml::de::Error) -> SceneError {
    let at = match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
            format!("line {line}, column {col}: ")
        }
        None => String::new(),
    };
    SceneError::Parse(format!("{at}{}", e.message().trim_end()))
}

impl Scene {
    /// Reads and validates a scene file.
    ///
    /// # Errors
    /// [`SceneError::Parse`] for unreadable or malformed files, [`SceneError::Field`] for
    /// values out of range; the message names the file.
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Parse(format!("cannot read {}: {e}", path.display())))?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into());
        Scene::from_toml(&text, &stem)
    }

    /// Parses and validates scene text; `default_name` is used when the scene has no `name`.
    ///
    /// # Errors
    /// As [`Scene::from_file`].
    pub fn from_toml(text: &str, default_name: &str) -> Result<Scene, SceneError> {
        if text.trim().is_empty() {
            return Err(SceneError::Parse(
                "the file is empty (a scene needs at least `version`, `[box]` and `[[species]]`)"
                    .into(),
            ));
        }
        // Check the version first, so that a future file gets a clear message rather
        // than complaints about keys this build does not know.
        if let Ok(table) = text.parse::<toml::Table>() {
            match table.get("version") {
                Some(toml::Value::Integer(v)) if *v != SCENE_VERSION as i64 => {
                    return Err(SceneError::field(
                        "version",
                        format!(
                            "this build reads scene version {SCENE_VERSION}, the file says {v}"
                        ),
                    ));
                }
                Some(toml::Value::Integer(_)) => {}
                Some(_) => {
                    return Err(SceneError::field("version", "must be an integer"));
                }
                None => return Err(SceneError::field("version", "missing (use `version = 1`)")),
            }
        }
        let raw: RawScene = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
        Scene::validate(raw, default_name)
    }

    /// A scene built in code: `species` in a periodic box `box_l`, every other setting at
    /// its scene-file default (elastic, no baths, Maxwellian at T = 1, random placement,
    /// seed 1, …); change fields, then [`Scene::check`] it.
    ///
    /// # Errors
    /// [`SceneError::Field`] if the box or the species are impossible (overlap-free
    /// placement is tried only when the scene is run).
    pub fn new(name: &str, box_l: [f64; 2], species: Vec<Species>) -> Result<Scene, SceneError> {
        let raw = RawScene {
            version: SCENE_VERSION,
            dimension: None,
            name: Some(name.to_string()),
            description: None,
            seed: None,
            box_: RawBox {
                lx: box_l[0],
                ly: box_l[1],
                lz: None,
            },
            species: species.iter().map(crate::io::sizes::to_raw).collect(),
            collisions: None,
            baths: None,
            init: None,
            run: None,
            profiles: None,
            walls: None,
            gravity: None,
            rough: None,
            shear: None,
            timeseries: None,
            rdf: None,
            velocities: None,
            msd: None,
        };
        Scene::validate(raw, name)
    }

    /// Checks a scene built or changed in code by the rules a scene file obeys, and
    /// returns it as a file would give it (lines sorted by `z`).
    ///
    /// # Errors
    /// [`SceneError::Field`] naming the field and the reason, as for a file.
    pub fn check(&self) -> Result<Scene, SceneError> {
        let raw = RawScene {
            version: SCENE_VERSION,
            dimension: (self.dimension != 2).then_some(self.dimension as u32),
            name: Some(self.name.clone()),
            description: Some(self.description.clone()),
            seed: Some(self.seed),
            box_: match self.box_y {
                Some(ly) => RawBox {
                    lx: self.box_l[0],
                    ly,
                    lz: Some(self.box_l[1]),
                },
                None => RawBox {
                    lx: self.box_l[0],
                    ly: self.box_l[1],
                    lz: None,
                },
            },
            species: self.species.iter().map(crate::io::sizes::to_raw).collect(),
            collisions: Some(RawCollisions {
                enabled: Some(self.collisions_enabled),
                restitution: Some(self.restitution),
                tc: self.tc,
            }),
            baths: (!self.lines.is_empty()).then(|| RawBaths {
                sign: None,
                reset_distance: Some(self.reset_distance),
                line: self
                    .lines
                    .iter()
                    .map(|l| RawLine {
                        z: l.z,
                        temperature: l.temperature,
                        sign: Some(l.sign),
                    })
                    .collect(),
            }),
            init: Some(RawInit {
                temperature: Some(self.init_temperature),
                placement: Some(self.placement),
                zero_momentum: Some(self.zero_momentum),
            }),
            run: Some(RawRun {
                warmup_collisions: Some(self.warmup_collisions),
                collisions: (self.collisions != u64::MAX).then_some(self.collisions),
                sample_interval: match self.schedule {
                    Schedule::Time { interval } => Some(interval),
                    _ => None,
                },
                sample_every_collisions: match self.schedule {
                    Schedule::Collisions { every } => Some(every),
                    _ => None,
                },
                sample_log_collisions: match self.schedule {
                    Schedule::LogCollisions { first, factor } => Some(RawLog { first, factor }),
                    _ => None,
                },
                stop_time: self.stop_time,
                stop_collisions_per_particle: self.stop_collisions_per_particle,
                stop_temperature: self.stop_temperature,
                checker: Some(self.checker),
                grid: (self.grid != crate::core::mixgrid::GridChoice::Auto).then_some(self.grid),
            }),
            timeseries: self.flow_modes.map(|k| RawTimeseries {
                flow_modes: Some(k),
            }),
            rdf: self.rdf.map(|r| RawRdf {
                range: Some(r.range),
                bins: Some(r.bins),
            }),
            velocities: self.velocities.map(|v| RawVelocities {
                bins: Some(v.bins),
                c_max: Some(v.c_max),
                per_slice: Some(v.per_slice),
            }),
            msd: self.msd.map(|m| RawMsd {
                lag_max: Some(m.lag_max),
                lag_min: Some(m.lag_min),
                per_decade: Some(m.per_decade),
                origin_interval: Some(m.origin_interval),
            }),
            profiles: Some(RawProfiles {
                slices: Some(self.slices),
                z_unit: Some(self.z_unit),
            }),
            rough: self.rough.as_ref().map(|r| r.to_toml(&self.species)),
            shear: self.shear.map(ShearSpec::to_raw),
            gravity: self.gravity.map(|g| {
                let mut t = toml::Table::new();
                let v = match self.gravity_y {
                    Some(y) => vec![g[0].into(), y.into(), g[1].into()],
                    None => vec![g[0].into(), g[1].into()],
                };
                t.insert("g".into(), toml::Value::Array(v));
                toml::Value::Table(t)
            }),
            walls: (self.walls.iter().any(Option::is_some) || self.walls_y.is_some()).then(|| {
                let pair = |p: &Option<WallPair>| {
                    p.as_ref().map(|p| RawWallPair {
                        low: RawWall::from_wall(&p.low),
                        high: RawWall::from_wall(&p.high),
                    })
                };
                RawWalls {
                    x: pair(&self.walls[0]),
                    y: pair(&self.walls_y),
                    z: pair(&self.walls[1]),
                }
            }),
        };
        Scene::validate(raw, &self.name)
    }

    fn validate(raw: RawScene, default_name: &str) -> Result<Scene, SceneError> {
        if raw.version != SCENE_VERSION {
            return Err(SceneError::field(
                "version",
                format!(
                    "this build reads scene version {SCENE_VERSION}, the file says {}",
                    raw.version
                ),
            ));
        }
        let dimension = dimension_key(raw.dimension)?;
        let (box_l, box_y) = box_key(dimension, raw.box_.lx, raw.box_.ly, raw.box_.lz)?;
        if dimension == 3 {
            spheres_offer(&[
                ("shear", raw.shear.is_some()),
                ("rdf", raw.rdf.is_some()),
                ("velocities", raw.velocities.is_some()),
                ("msd", raw.msd.is_some()),
                ("timeseries", raw.timeseries.is_some()),
            ])?;
        }
        // From here on `ly` is the vertical side (z of the lines and profiles).
        let [lx, ly] = box_l;
        let vertical = if dimension == 3 { "box.lz" } else { "box.ly" };
        if raw.species.is_empty() {
            return Err(SceneError::field(
                "species",
                "at least one species is needed",
            ));
        }
        let mut species: Vec<Species> = Vec::new();
        let mut size_rng = {
            use rand::SeedableRng;
            let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(raw.seed.unwrap_or(1));
            r.set_stream(5);
            r
        };
        for (k, s) in raw.species.iter().enumerate() {
            let f = |name: &str| format!("species[{k}].{name}");
            for sp in crate::io::sizes::species_from_raw(k, s, &mut size_rng)? {
                if sp.count == 0 {
                    return Err(SceneError::field(f("count"), "must be at least 1"));
                }
                if sp.count > u32::MAX as usize / 2 {
                    return Err(SceneError::field(f("count"), "too many particles"));
                }
                if species.iter().any(|o: &Species| o.name == sp.name) {
                    return Err(SceneError::field(
                        f("name"),
                        format!("`{}` is used twice", sp.name),
                    ));
                }
                species.push(sp);
            }
        }
        let rmax = species.iter().map(|s| s.radius).fold(0.0, f64::max);
        let rmin = species
            .iter()
            .map(|s| s.min_radius())
            .fold(f64::INFINITY, f64::min);
        let sigma_max = 2.0 * rmax;
        let mut sides = vec![("box.lx", lx), (vertical, ly)];
        if let Some(y) = box_y {
            sides.insert(1, ("box.ly", y));
        }
        for (field, l) in sides {
            if l < 4.0 * sigma_max * (1.0 + 1e-9) {
                return Err(SceneError::field(
                    field,
                    format!(
                        "{l} is smaller than 4 cells of the largest contact distance {sigma_max} \
                         (the cell grid needs at least 4 cells per direction)"
                    ),
                ));
            }
        }
        if let Some(y) = box_y {
            let phi = species.iter().map(Species::volume).sum::<f64>() / (lx * y * ly);
            let close = std::f64::consts::PI / (3.0 * 2f64.sqrt());
            if phi >= close {
                return Err(SceneError::field(
                    "species",
                    format!(
                        "volume fraction {phi:.4} is at or above close packing {close:.4}: the spheres cannot be placed"
                    ),
                ));
            }
        }
        let area: f64 = species.iter().map(Species::area).sum();
        let nu = area / (lx * ly);
        if box_y.is_none() && nu >= std::f64::consts::PI / (2.0 * 3f64.sqrt()) {
            return Err(SceneError::field(
                "species",
                format!(
                    "area fraction {nu:.4} is at or above close packing 0.9069: the disks cannot be placed"
                ),
            ));
        }
        let (restitution, tc, collisions_enabled) = match raw.collisions {
            Some(c) => {
                let restitution = c.restitution.unwrap_or(1.0);
                if !restitution.is_finite() || !(0.0..=1.0).contains(&restitution) {
                    return Err(SceneError::field(
                        "collisions.restitution",
                        format!("must be in [0, 1], got {restitution}"),
                    ));
                }
                let tc = match c.tc {
                    Some(t) => Some(finite_positive("collisions.tc", t)?),
                    None => None,
                };
                let enabled = c.enabled.unwrap_or(true);
                if !enabled {
                    if restitution < 1.0 {
                        return Err(SceneError::field(
                            "collisions.restitution",
                            "has no effect with collisions.enabled = false (disks pass through each other)",
                        ));
                    }
                    if tc.is_some() {
                        return Err(SceneError::field(
                            "collisions.tc",
                            "has no effect with collisions.enabled = false (disks pass through each other)",
                        ));
                    }
                    if raw.rough.is_some() {
                        return Err(SceneError::field(
                            "rough",
                            "rough disks change spin only in collisions, and collisions.enabled = false",
                        ));
                    }
                }
                (restitution, tc, enabled)
            }
            None => (1.0, None, true),
        };
        let mut lines = Vec::new();
        let mut reset_distance = rmax;
        if let Some(b) = raw.baths {
            let default_sign = b.sign.unwrap_or(SignMode::Random);
            if let Some(d) = b.reset_distance {
                if !d.is_finite() || d < 0.0 {
                    return Err(SceneError::field(
                        "baths.reset_distance",
                        format!("must be a finite number ≥ 0, got {d}"),
                    ));
                }
                reset_distance = d;
            }
            if b.line.is_empty() {
                return Err(SceneError::field(
                    "baths.line",
                    "a [baths] table needs at least one [[baths.line]]",
                ));
            }
            for (k, l) in b.line.iter().enumerate() {
                if !l.z.is_finite() || l.z < 0.0 || l.z >= ly {
                    return Err(SceneError::field(
                        format!("baths.line[{k}].z"),
                        format!("must lie inside the box, in [0, {ly}), got {}", l.z),
                    ));
                }
                let t = finite_positive(&format!("baths.line[{k}].temperature"), l.temperature)?;
                lines.push(BathLine {
                    z: l.z,
                    temperature: t,
                    sign: l.sign.unwrap_or(default_sign),
                });
            }
            lines.sort_by(|a, b| a.z.total_cmp(&b.z));
            for w in lines.windows(2) {
                if w[0].z == w[1].z {
                    return Err(SceneError::field(
                        "baths.line",
                        format!("two lines at the same z = {}", w[0].z),
                    ));
                }
            }
            let half_gap = lines
                .windows(2)
                .map(|w| w[1].z - w[0].z)
                .chain(std::iter::once(lines[0].z + ly - lines[lines.len() - 1].z))
                .fold(f64::INFINITY, f64::min)
                / 2.0;
            if reset_distance >= half_gap {
                return Err(SceneError::field(
                    "baths.reset_distance",
                    format!(
                        "{reset_distance} must be less than half the smallest gap between lines ({half_gap})"
                    ),
                ));
            }
        }
        let (walls, walls_y) = crate::io::wall_keys::walls_key(
            raw.walls.as_ref(),
            [lx, ly],
            box_y.filter(|_| dimension == 3),
            rmax,
        )?;
        if let Some(pair) = walls[1] {
            // Between z walls disk centres stay in [a, ly − a] (beyond a vibrating
            // wall's sweep, to be met by every disk at any phase); the slab the lines
            // wrap around (below the first line and above the last) ends at the walls,
            // so a reset across the wrap would act at a distance no disk can bridge.
            let (lo, hi) = (rmin + pair.low.reach(), ly - rmin - pair.high.reach());
            for (k, l) in lines.iter().enumerate() {
                if l.z <= lo || l.z >= hi {
                    return Err(SceneError::field(
                        "baths.line",
                        format!(
                            "line {k} at z = {} lies where no disk centre reaches between the z walls at every phase of their motion (centres stay in [{lo}, {hi}])",
                            l.z,
                        ),
                    ));
                }
            }
            if let (Some(first), Some(last)) = (lines.first(), lines.last())
                && (first.z + rmin <= reset_distance || ly - last.z + rmin <= reset_distance)
            {
                return Err(SceneError::field(
                    "baths.reset_distance",
                    format!(
                        "{reset_distance} reaches from the first or last line through a z wall (lines at {} and {}, walls at 0 and {ly})",
                        first.z, last.z
                    ),
                ));
            }
        }
        let (gravity, gravity_y) = match gravity_key(raw.gravity.as_ref(), dimension)? {
            Some((g, y)) => (Some(g), y),
            None => (None, None),
        };
        let rough = match &raw.rough {
            None => None,
            Some(v) => Some(RoughSpec::from_toml(v, &species, dimension)?),
        };
        let shear = shear_key(
            raw.shear,
            Around {
                box_l: [lx, ly],
                walls: &walls,
                gravity: gravity.is_some(),
                lines: !lines.is_empty(),
                collisions: collisions_enabled,
            },
        )?;
        let init = raw.init.unwrap_or(RawInit {
            temperature: None,
            placement: None,
            zero_momentum: None,
        });
        let init_temperature = match init.temperature {
            Some(t) => finite_positive("init.temperature", t)?,
            None => lines.first().map(|l| l.temperature).unwrap_or(1.0),
        };
        // A cooling scene (dissipative, nothing puts energy in) samples in collision
        // units by default: in time, its samples per collision grow as it cools.
        let input = !lines.is_empty()
            || shear.is_some()
            || walls.iter().flatten().any(|p| {
                [&p.low, &p.high]
                    .iter()
                    .any(|w| !matches!(w, Wall::Hard { .. }))
            });
        let cooling = collisions_enabled && !input && (restitution < 1.0 || rough.is_some());
        let RunKeys {
            run,
            sample_interval,
            schedule,
            stop_time,
            stop_collisions_per_particle,
            stop_temperature,
        } = run_keys(raw.run, cooling, collisions_enabled)?;
        let other_stop = stop_time.is_some()
            || stop_collisions_per_particle.is_some()
            || stop_temperature.is_some();
        let flow_modes = flow_modes_key(raw.timeseries, &walls)?;
        let prof = raw.profiles.unwrap_or(RawProfiles {
            slices: None,
            z_unit: None,
        });
        let slices = prof.slices.unwrap_or(80);
        if slices == 0 {
            return Err(SceneError::field("profiles.slices", "must be at least 1"));
        }
        let z_unit = match prof.z_unit {
            Some(z) => finite_positive("profiles.z_unit", z)?,
            None => 2.0 * rmin,
        };
        let rdf = rdf_key(raw.rdf, sigma_max, [lx, ly], &walls, schedule)?;
        let velocities = velocities_key(raw.velocities)?;
        let msd = msd_key(raw.msd, species.iter().map(|s| s.count).sum())?;
        Ok(Scene {
            name: raw.name.unwrap_or_else(|| default_name.to_string()),
            description: raw.description.unwrap_or_default(),
            seed: raw.seed.unwrap_or(1),
            dimension,
            box_l,
            box_y,
            walls_y,
            walls,
            gravity,
            gravity_y,
            rough,
            shear,
            species,
            restitution,
            tc,
            lines,
            reset_distance,
            init_temperature,
            placement: init.placement.unwrap_or(Placement::Random),
            zero_momentum: init.zero_momentum.unwrap_or(true),
            collisions_enabled,
            warmup_collisions: run.warmup_collisions.unwrap_or(0),
            collisions: run
                .collisions
                .unwrap_or(if other_stop || !collisions_enabled {
                    u64::MAX
                } else {
                    100_000
                }),
            sample_interval,
            schedule,
            stop_time,
            stop_collisions_per_particle,
            stop_temperature,
            flow_modes,
            rdf,
            velocities,
            msd,
            checker: run.checker.unwrap_or(Checker::Off),
            grid: run.grid.unwrap_or_default(),
            slices,
            z_unit,
        })
    }
}

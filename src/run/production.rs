//! The production observer of `edmd run`: profiles, pressure and time series on the
//! scene's schedule, XYZ frames and the MSD's origins and lags on their own instants,
//! and the temperature stop.
//!
//! One type for every run, so each combination of effects compiles the production loop
//! once; what a scene does not ask for (frames, rdf, velocity histograms) is an empty
//! slot looked at only at sample times. The one per-event look is the MSD's image count
//! ([`Observer::before_event`]: an `Option` test on a field already in cache, which the
//! bench's effect table measures).

use crate::core::engine::{Observer, Physical};
use crate::core::persist::{CheckpointError, Reader, Writer};
use crate::core::seams::{Baths, Boundary, Flight, PairRule};
use crate::core::system::{Particle, System};
use crate::io::scene::Scene;
use crate::observe::msd::Msd;
use crate::observe::rdf::Rdf;
use crate::observe::schedule::Clock;
use crate::observe::series::{RowContext, TimeSeries};
use crate::observe::velocities::Velocities;
use crate::observe::{Pressure, Profiles, XyzFrames};
use std::time::{Duration, Instant};

/// Profiles, pressure and the time series on one clock; frames beside them.
pub(crate) struct Production {
    pub clock: Clock,
    pub prof: Profiles,
    pub press: Pressure,
    pub series: TimeSeries,
    pub xyz: Option<XyzFrames>,
    /// The radial distribution function, where the scene asks for it.
    pub rdf: Option<Rdf>,
    /// The velocity distributions, where the scene asks for them.
    pub velocities: Option<Velocities>,
    /// The mean squared displacement and velocity autocorrelation, where the scene asks.
    pub msd: Option<Msd>,
    /// The earlier of the clock's and the frames' next instants.
    due: f64,
    /// End the run at the first row whose temperature is at or below this.
    stop_temperature: Option<f64>,
    stop: bool,
    /// Wall time spent taking samples (profiles, pressure, rows, frames).
    pub sampling: Duration,
    /// A sheared box: the disks at the sample with their peculiar velocities
    /// ([`System::peculiar_at`]), what every observer but the pressure's samples.
    peculiar: Vec<Particle>,
}

impl Production {
    pub fn new(
        clock: Clock,
        prof: Profiles,
        press: Pressure,
        series: TimeSeries,
        stop_temperature: Option<f64>,
    ) -> Self {
        let due = clock.next_due();
        Production {
            clock,
            prof,
            press,
            series,
            xyz: None,
            rdf: None,
            velocities: None,
            msd: None,
            due,
            stop_temperature,
            stop: false,
            sampling: Duration::ZERO,
            peculiar: Vec::new(),
        }
    }

    /// Sets (or clears) the frames and recomputes the next instant.
    pub fn set_xyz(&mut self, xyz: Option<XyzFrames>) {
        self.xyz = xyz;
        self.refresh();
    }

    /// Sets (or clears) the MSD observer and recomputes the next instant.
    pub fn set_msd(&mut self, msd: Option<Msd>) {
        self.msd = msd;
        self.refresh();
    }

    fn refresh(&mut self) {
        let x = self.xyz.as_ref().map_or(f64::INFINITY, Observer::next_due);
        let m = self.msd.as_ref().map_or(f64::INFINITY, Observer::next_due);
        self.due = self.clock.next_due().min(x).min(m);
    }

    /// Writes the state a resumed run needs (the frames are saved by the caller).
    pub fn save(&self, w: &mut Writer) {
        use crate::core::persist::Persist;
        self.clock.save(w);
        self.prof.save(w);
        self.press.save(w);
        self.series.save(w);
        if let Some(g) = &self.rdf {
            g.save(w);
        }
        if let Some(v) = &self.velocities {
            v.save(w);
        }
        if let Some(m) = &self.msd {
            m.save(w);
        }
    }

    /// Reads what [`Production::save`] wrote.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        use crate::core::persist::Persist;
        self.clock.load(r)?;
        self.prof.load(r)?;
        self.press.load(r)?;
        self.series.load(r)?;
        if let Some(g) = self.rdf.as_mut() {
            g.load(r)?;
        }
        if let Some(v) = self.velocities.as_mut() {
            v.load(r)?;
        }
        if let Some(m) = self.msd.as_mut() {
            m.load(r)?;
        }
        self.refresh();
        Ok(())
    }
}

impl Observer for Production {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        self.due
    }

    fn sample_system<P: PairRule, B: Baths, F: Flight, W: Boundary>(
        &mut self,
        sys: &System<P, B, F, W>,
        t: f64,
    ) {
        let start = Instant::now();
        // The peculiar motion in a sheared box (the stored states otherwise); the
        // pressure takes the stored states, whose open flights cross its planes.
        let mut snapshot = std::mem::take(&mut self.peculiar);
        let p: &[Particle] = if W::SHEAR {
            sys.peculiar_at(t, &mut snapshot);
            &snapshot
        } else {
            &sys.p
        };
        if self.clock.next_due() <= t {
            if let Some((w, i)) = sys.rule.spins() {
                self.prof.spins(t, w, i);
            }
            self.prof.sample(p, &sys.flight, t);
            self.press.sample(&sys.p, &sys.flight, t);
            if let Some(g) = self.rdf.as_mut() {
                if W::SHEAR {
                    g.set_image_offset(sys.boundary.image_row(t).0);
                }
                g.sample(p, &sys.flight, t);
            }
            if let Some(v) = self.velocities.as_mut() {
                v.sample(p, &sys.flight, t);
            }
            self.series.record_from(
                sys,
                p,
                t,
                RowContext {
                    collisions_per_particle: self.clock.collisions_per_particle(),
                    pressure: self.press.last_tensor(),
                    clustering: self.prof.last_clustering(),
                },
            );
            self.clock.sampled(t);
            if let (Some(tmin), Some(tnow)) =
                (self.stop_temperature, self.series.last_temperature())
                && tnow <= tmin
            {
                self.stop = true;
            }
        }
        if let Some(x) = self.xyz.as_mut()
            && x.next_due() <= t
        {
            x.sample_system(sys, t);
        }
        if let Some(m) = self.msd.as_mut()
            && m.next_due() <= t
        {
            m.sample(&sys.p, &sys.flight, t);
        }
        self.peculiar = snapshot;
        self.refresh();
        self.sampling += start.elapsed();
    }

    #[inline(always)]
    fn before_event<F: Flight>(&mut self, i: usize, q: &Particle, flight: &F, t: f64) {
        self.press.before_event(i, q, flight, t);
        if let Some(m) = self.msd.as_mut() {
            m.before_event(i, q, flight, t);
        }
    }

    #[inline(always)]
    fn on_physical(&mut self, e: Physical, p: &[Particle]) {
        self.press.on_physical(e, p);
        if let Some(m) = self.msd.as_mut() {
            m.on_physical(e, p);
        }
        if let Physical::Collision { t, .. } = e {
            self.clock.collision(t);
            self.due = self.due.min(self.clock.next_due());
        }
    }

    #[inline(always)]
    fn stop_requested(&self) -> bool {
        self.stop
    }

    fn rebase(&mut self, offset: f64) {
        self.clock.rebase(offset);
        self.prof.rebase(offset);
        self.press.rebase(offset);
        if let Some(x) = self.xyz.as_mut() {
            x.rebase(offset);
        }
        if let Some(m) = self.msd.as_mut() {
            m.rebase(offset);
        }
        self.due -= offset;
    }
}

fn new_profiles(scene: &Scene, start: f64) -> Profiles {
    let p = Profiles::new(
        scene.slices,
        scene.box_l[1],
        scene.species.iter().map(|s| s.mass).collect(),
        scene.species.iter().map(|s| s.count).collect(),
        start,
        scene.sample_interval,
    )
    .with_geometry(scene.box_l[0], 16);
    let p = match scene.shear {
        Some(sh) => p.with_shear(sh.rate),
        None => p,
    };
    if scene.rough.is_some() {
        p.with_rotation()
    } else {
        p
    }
}

fn new_pressure(scene: &Scene, start: f64) -> Pressure {
    let p = Pressure::new(
        scene.box_l,
        scene.slices,
        scene.species.iter().map(|s| s.mass).collect(),
        scene.species.iter().map(|s| s.count).collect(),
        start,
        scene.sample_interval,
    )
    .with_walls([scene.walls[0].is_some(), scene.walls[1].is_some()]);
    match scene.shear {
        Some(sh) => p.with_shear(sh.rate),
        None => p,
    }
}

/// The schedule a run samples on: the scene's, a time schedule at `sample_interval`
/// (which code may change after reading the scene, as the accuracy study does).
pub(crate) fn effective_schedule(scene: &Scene) -> crate::observe::schedule::Schedule {
    use crate::observe::schedule::Schedule;
    match scene.schedule {
        Schedule::Time { .. } => Schedule::Time {
            interval: scene.sample_interval,
        },
        s => s,
    }
}

/// The production observer of a scene, sampling from time `start` with `collisions`
/// done and the run's initial energy `e0`.
pub(crate) fn new_production(scene: &Scene, start: f64, collisions: u64, e0: f64) -> Production {
    let clock = crate::observe::schedule::Clock::new(
        effective_schedule(scene),
        scene.n(),
        start,
        collisions,
    );
    let series = crate::observe::series::TimeSeries::new(
        scene.species.iter().map(|s| s.name.clone()).collect(),
        scene.species.iter().map(|s| s.count).collect(),
        scene.rough.is_some(),
        scene.flow_modes,
        e0,
    );
    let series = if scene.shear.is_some() {
        series.with_shear()
    } else {
        series
    };
    let mut p = Production::new(
        clock,
        new_profiles(scene, start),
        new_pressure(scene, start),
        series,
        scene.stop_temperature,
    );
    p.rdf = scene.rdf.map(|r| {
        let g = crate::observe::rdf::Rdf::new(
            r.range,
            r.bins,
            scene.box_l,
            [scene.walls[0].is_none(), scene.walls[1].is_none()],
            scene.species.iter().map(|s| s.count).collect(),
            scene.species.iter().map(|s| s.radius).collect(),
        );
        if scene.shear.is_some() {
            g.sheared()
        } else {
            g
        }
    });
    p.velocities = scene.velocities.map(|v| {
        let h = crate::observe::velocities::Velocities::new(
            v.bins,
            v.c_max,
            scene.species.iter().map(|s| s.count).collect(),
        );
        if v.per_slice {
            h.with_slices(scene.slices, scene.box_l[1], scene.z_unit)
        } else {
            h
        }
    });
    p.set_msd(scene.msd.map(|m| {
        let msd = Msd::new(
            m.lag_min,
            m.lag_max,
            m.per_decade,
            m.origin_interval,
            start,
            scene.box_l,
            [scene.walls[0].is_none(), scene.walls[1].is_none()],
            scene.species.iter().map(|s| s.count).collect(),
            m.wrapped,
        );
        match &scene.shear {
            Some(sh) => msd.sheared(sh.rate),
            None => msd,
        }
    }));
    p
}

/// `msd.csv` and the summary's `msd` entries: Enskog's `D_E` at the box-mean density
/// and the measured temperatures, the VACF slope against the measured collision rates.
pub(crate) fn msd_outputs(
    scene: &Scene,
    prod: &Production,
    names: &[String],
) -> (
    Vec<crate::observe::msd::MsdRow>,
    std::collections::BTreeMap<String, crate::io::output::MsdSummary>,
) {
    use crate::observe::stats::MeanSe;
    let Some(m) = prod.msd.as_ref() else {
        return (vec![], Default::default());
    };
    let area = scene.box_l[0] * scene.box_l[1];
    let v2 = m.mean_square_velocity();
    let temps: Vec<MeanSe> = scene
        .species
        .iter()
        .zip(&v2)
        .map(|(s, c)| MeanSe {
            mean: 0.5 * s.mass * c.mean,
            se: 0.5 * s.mass * c.se,
        })
        .collect();
    let sp: Vec<crate::theory::Sp> = scene
        .species
        .iter()
        .zip(&temps)
        .map(|(s, t)| crate::theory::Sp {
            a: s.radius,
            m: s.mass,
            n: s.count as f64 / area,
            t: t.mean,
        })
        .collect();
    let d_e: Vec<f64> = (0..sp.len())
        .map(|i| crate::theory::transients::enskog_self_diffusion(&sp, i))
        .collect();
    let rows = m.table(names, &d_e);
    let slopes = m.vacf_slopes();
    let masses: Vec<f64> = scene.species.iter().map(|s| s.mass).collect();
    let smooth_constant = scene.rough.is_none() && scene.tc.is_none();
    let nl = m.lags().len();
    let mut out = std::collections::BTreeMap::new();
    for (i, name) in names.iter().enumerate() {
        let from = smooth_constant.then(|| {
            let w = crate::theory::transients::vacf_slope_weights(&masses, i, scene.restitution);
            prod.press.frequency_weighted(i, &w)
        });
        let last = &rows[i * nl + nl - 1];
        out.insert(
            name.clone(),
            crate::io::output::MsdSummary {
                origins: m.origins(),
                temperature: temps[i],
                vacf_slope: slopes[i].slope,
                vacf_slope_bias: slopes[i].bias,
                vacf_slope_lags: slopes[i].lags,
                vacf_slope_from_collisions: from,
                diffusion_enskog: d_e[i],
                d_over_enskog_at_lag_max: MeanSe {
                    mean: last.d_over_enskog,
                    se: last.d_over_enskog_se,
                },
            },
        );
    }
    (rows, out)
}

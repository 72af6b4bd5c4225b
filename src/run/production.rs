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

/// The observers only disk scenes compile (a sphere scene refuses their keys): the
/// radial distribution function, the velocity distributions, the mean squared
/// displacement; each an empty slot where the scene does not ask for it.
#[derive(Default)]
pub(crate) struct DiskExtras {
    /// The radial distribution function, where the scene asks for it.
    pub rdf: Option<Rdf>,
    /// The velocity distributions, where the scene asks for them.
    pub velocities: Option<Velocities>,
    /// The mean squared displacement and velocity autocorrelation, where the scene asks.
    pub msd: Option<Msd>,
}

/// No disk-only observers (spheres).
#[derive(Default)]
pub(crate) struct SphereExtras;

/// The observers of [`Production`] that depend on the dimension's own geometry: what
/// the production loop asks of them.
pub(crate) trait Extras<const D: usize>: Default {
    /// The extras a scene asks for, sampling from time `start`.
    fn for_scene(_scene: &Scene, _start: f64) -> Self {
        Self::default()
    }
    /// Time of the extras' own next instant (the MSD's), infinite if none.
    fn next_due(&self) -> f64 {
        f64::INFINITY
    }
    /// Samples those that follow the scene's clock (given the particles every observer
    /// samples: the stored states, or a sheared box's peculiar snapshot).
    fn sample_clocked<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        &mut self,
        _sys: &System<P, B, F, W, D>,
        _p: &[Particle<D>],
        _t: f64,
    ) {
    }
    /// Samples those with their own instants, when due at `t`.
    fn sample_own<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        &mut self,
        _sys: &System<P, B, F, W, D>,
        _t: f64,
    ) {
    }
    /// See [`Observer::before_event`].
    #[inline(always)]
    fn before_event<F: Flight<D>>(&mut self, _i: usize, _q: &Particle<D>, _flight: &F, _t: f64) {}
    /// See [`Observer::on_physical`].
    #[inline(always)]
    fn on_physical(&mut self, _e: Physical<D>, _p: &[Particle<D>]) {}
    /// See [`Observer::rebase`].
    fn rebase(&mut self, _offset: f64) {}
    /// Writes their checkpoint state.
    fn save(&self, _w: &mut Writer) {}
    /// Reads what [`Extras::save`] wrote.
    fn load(&mut self, _r: &mut Reader) -> Result<(), CheckpointError> {
        Ok(())
    }
    /// The disk observers, for the outputs (`None` for spheres).
    fn disks(&self) -> Option<&DiskExtras> {
        None
    }
    /// The final particles as [`crate::io::output::RunOutput`] keeps them: disks, spheres.
    fn final_state(p: Vec<Particle<D>>) -> (Vec<Particle>, Vec<Particle<3>>);
}

impl Extras<3> for SphereExtras {
    fn final_state(p: Vec<Particle<3>>) -> (Vec<Particle>, Vec<Particle<3>>) {
        (Vec::new(), p)
    }
}

impl Extras<2> for DiskExtras {
    fn for_scene(scene: &Scene, start: f64) -> Self {
        disk_extras(scene, start)
    }
    fn next_due(&self) -> f64 {
        self.msd.as_ref().map_or(f64::INFINITY, Observer::next_due)
    }
    fn sample_clocked<P: PairRule, B: Baths, F: Flight, W: Boundary>(
        &mut self,
        sys: &System<P, B, F, W>,
        p: &[Particle],
        t: f64,
    ) {
        if let Some(g) = self.rdf.as_mut() {
            if W::SHEAR {
                g.set_image_offset(sys.boundary.image_row(t).0);
            }
            g.sample(p, &sys.flight, t);
        }
        if let Some(v) = self.velocities.as_mut() {
            v.sample(p, &sys.flight, t);
        }
    }
    fn sample_own<P: PairRule, B: Baths, F: Flight, W: Boundary>(
        &mut self,
        sys: &System<P, B, F, W>,
        t: f64,
    ) {
        if let Some(m) = self.msd.as_mut()
            && m.next_due() <= t
        {
            m.sample(&sys.p, &sys.flight, t);
        }
    }
    #[inline(always)]
    fn before_event<F: Flight>(&mut self, i: usize, q: &Particle, flight: &F, t: f64) {
        if let Some(m) = self.msd.as_mut() {
            m.before_event(i, q, flight, t);
        }
    }
    #[inline(always)]
    fn on_physical(&mut self, e: Physical, p: &[Particle]) {
        if let Some(m) = self.msd.as_mut() {
            m.on_physical(e, p);
        }
    }
    fn rebase(&mut self, offset: f64) {
        if let Some(m) = self.msd.as_mut() {
            Observer::rebase(m, offset);
        }
    }
    fn save(&self, w: &mut Writer) {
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
    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        if let Some(g) = self.rdf.as_mut() {
            g.load(r)?;
        }
        if let Some(v) = self.velocities.as_mut() {
            v.load(r)?;
        }
        if let Some(m) = self.msd.as_mut() {
            m.load(r)?;
        }
        Ok(())
    }
    fn disks(&self) -> Option<&DiskExtras> {
        Some(self)
    }
    fn final_state(p: Vec<Particle>) -> (Vec<Particle>, Vec<Particle<3>>) {
        (p, Vec::new())
    }
}

/// Profiles, pressure and the time series on one clock; frames beside them; in `D`
/// dimensions, with the disk-only observers `X` ([`DiskExtras`] for disks,
/// [`SphereExtras`] for spheres).
pub(crate) struct Production<const D: usize = 2, X = DiskExtras> {
    pub clock: Clock,
    pub prof: Profiles,
    pub press: Pressure,
    pub series: TimeSeries,
    pub xyz: Option<XyzFrames>,
    /// The observers only disks have.
    pub extras: X,
    /// The earlier of the clock's and the frames' next instants.
    due: f64,
    /// End the run at the first row whose temperature is at or below this.
    stop_temperature: Option<f64>,
    stop: bool,
    /// Wall time spent taking samples (profiles, pressure, rows, frames).
    pub sampling: Duration,
    /// A sheared box: the disks at the sample with their peculiar velocities
    /// ([`System::peculiar_at`]), what every observer but the pressure's samples.
    peculiar: Vec<Particle<D>>,
}

impl<const D: usize, X: Extras<D>> Production<D, X> {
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
            extras: X::default(),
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

    fn refresh(&mut self) {
        let x = self
            .xyz
            .as_ref()
            .map_or(f64::INFINITY, Observer::<D>::next_due);
        let m = self.extras.next_due();
        self.due = self.clock.next_due().min(x).min(m);
    }

    /// Writes the state a resumed run needs (the frames are saved by the caller).
    pub fn save(&self, w: &mut Writer) {
        use crate::core::persist::Persist;
        self.clock.save(w);
        self.prof.save(w);
        self.press.save(w);
        self.series.save(w);
        self.extras.save(w);
    }

    /// Reads what [`Production::save`] wrote.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        use crate::core::persist::Persist;
        self.clock.load(r)?;
        self.prof.load(r)?;
        self.press.load(r)?;
        self.series.load(r)?;
        self.extras.load(r)?;
        self.refresh();
        Ok(())
    }
}

impl<const D: usize, X: Extras<D>> Observer<D> for Production<D, X> {
    #[inline(always)]
    fn next_due(&self) -> f64 {
        self.due
    }

    fn sample_system<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        &mut self,
        sys: &System<P, B, F, W, D>,
        t: f64,
    ) {
        let start = Instant::now();
        // The peculiar motion in a sheared box (the stored states otherwise); the
        // pressure takes the stored states, whose open flights cross its planes.
        let mut snapshot = std::mem::take(&mut self.peculiar);
        let p: &[Particle<D>] = if W::SHEAR {
            sys.peculiar_at(t, &mut snapshot);
            &snapshot
        } else {
            &sys.p
        };
        if self.clock.next_due() <= t {
            if let Some((w, i)) = sys.rule.spins() {
                Observer::<D>::spins(&mut self.prof, t, w, i);
            }
            self.prof.sample(p, &sys.flight, t);
            self.press.sample(&sys.p, &sys.flight, t);
            self.extras.sample_clocked(sys, p, t);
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
            && Observer::<D>::next_due(x) <= t
        {
            x.sample_system(sys, t);
        }
        self.extras.sample_own(sys, t);
        self.peculiar = snapshot;
        self.refresh();
        self.sampling += start.elapsed();
    }

    #[inline(always)]
    fn before_event<F: Flight<D>>(&mut self, i: usize, q: &Particle<D>, flight: &F, t: f64) {
        self.press.before_event(i, q, flight, t);
        self.extras.before_event(i, q, flight, t);
    }

    #[inline(always)]
    fn on_physical(&mut self, e: Physical<D>, p: &[Particle<D>]) {
        self.press.on_physical(e, p);
        self.extras.on_physical(e, p);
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
        Observer::<D>::rebase(&mut self.prof, offset);
        Observer::<D>::rebase(&mut self.press, offset);
        if let Some(x) = self.xyz.as_mut() {
            Observer::<D>::rebase(x, offset);
        }
        self.extras.rebase(offset);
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
    let p = match scene.box_y {
        Some(ly) => p.with_depth(ly),
        None => p,
    };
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
    let p = match scene.box_y {
        Some(ly) => p.with_depth(ly),
        None => p,
    };
    let p = match scene.shear {
        Some(sh) => p.with_shear(sh.rate),
        None => p,
    };
    if scene.walls_y.is_some() {
        p.with_y_walls()
    } else {
        p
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

/// The production observer of a disk scene, sampling from time `start` with
/// `collisions` done and the run's initial energy `e0`.
pub(crate) fn new_production(scene: &Scene, start: f64, collisions: u64, e0: f64) -> Production {
    production_for(scene, start, collisions, e0)
}

/// [`new_production`] in `D` dimensions with the extras `X` ([`DiskExtras`] or
/// [`SphereExtras`]).
pub(crate) fn production_for<const D: usize, X: Extras<D>>(
    scene: &Scene,
    start: f64,
    collisions: u64,
    e0: f64,
) -> Production<D, X> {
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
    p.extras = X::for_scene(scene, start);
    p.refresh();
    p
}

/// The disk observers a scene asks for.
fn disk_extras(scene: &Scene, start: f64) -> DiskExtras {
    let rdf = scene.rdf.map(|r| {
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
    let velocities = scene.velocities.map(|v| {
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
    let msd = scene.msd.map(|m| {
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
    });
    DiskExtras {
        rdf,
        velocities,
        msd,
    }
}

/// `msd.csv` and the summary's `msd` entries: Enskog's `D_E` at the box-mean density
/// and the measured temperatures, the VACF slope against the measured collision rates.
pub(crate) fn msd_outputs(
    scene: &Scene,
    disks: Option<&DiskExtras>,
    press: &Pressure,
    names: &[String],
) -> (
    Vec<crate::observe::msd::MsdRow>,
    std::collections::BTreeMap<String, crate::io::output::MsdSummary>,
) {
    use crate::observe::stats::MeanSe;
    let Some(m) = disks.and_then(|d| d.msd.as_ref()) else {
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
            press.frequency_weighted(i, &w)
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

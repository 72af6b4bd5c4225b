//! The one place where a scene's effects become types ([`dispatch`]).

use super::Effects;
use crate::effects::{
    Ballistic, Baths, Boundary, Constant, Elastic, Flight, Ghost, Gravity, LeesEdwards, Lines,
    NoBaths, PairRule, Periodic, Tc, Walls, dynamics_rng, walls_rng,
};
use crate::io::scene::Scene;

/// Work done with a scene's effects as static types in `D` dimensions (see
/// [`dispatch`] for disks, [`dispatch_spheres`] for spheres).
pub trait WithEffects<const D: usize = 2> {
    /// What the work returns.
    type Output;
    /// Does the work with pair rule `P`, baths `B`, flight `F` and boundary `W`.
    fn with<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        self,
        scene: &Scene,
        fx: Effects<P, B, F, W>,
    ) -> Self::Output;
}

/// How a dimension finishes a scene's effects once the normal rule is chosen: disks
/// ([`Disks`]) and spheres ([`Spheres`]) may be rough on top of it.
trait Rules<const D: usize> {
    fn finish<V: WithEffects<D>, P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>>(
        scene: &Scene,
        v: V,
        fx: Effects<P, B, F, W>,
    ) -> V::Output;
}

/// Disks: smooth, or rough on top of the normal rule.
struct Disks;
/// Spheres: smooth, or rough on top of the normal rule.
struct Spheres;

impl Rules<2> for Disks {
    fn finish<V: WithEffects, P: PairRule, B: Baths, F: Flight, W: Boundary>(
        scene: &Scene,
        v: V,
        fx: Effects<P, B, F, W>,
    ) -> V::Output {
        with_rule(scene, v, fx)
    }
}

impl Rules<3> for Spheres {
    fn finish<V: WithEffects<3>, P: PairRule<3>, B: Baths<3>, F: Flight<3>, W: Boundary<3>>(
        scene: &Scene,
        v: V,
        fx: Effects<P, B, F, W>,
    ) -> V::Output {
        with_rule::<3, V, P, B, F, W>(scene, v, fx)
    }
}

/// The effects of a sphere scene (`dimension = 3`) as static types: free flight or
/// gravity, a periodic box or walls along x, y and z, elastic, constant `r`, the TC model or
/// no collisions, smooth or rough, with or without bath planes (the scene refuses the
/// rest by name).
pub fn dispatch_spheres<V: WithEffects<3>>(scene: &Scene, v: V) -> V::Output {
    match scene.gravity_vector::<3>() {
        None => with_flight::<3, Spheres, V, Ballistic>(scene, v, Ballistic),
        Some(g) => with_flight::<3, Spheres, V, Gravity<3>>(scene, v, Gravity { g }),
    }
}

/// The one place where a scene's effects become types: periodic or walled, elastic,
/// constant `r` or the TC model, with or without bath lines, or sheared. Each combination
/// is its own monomorphised engine, so an effect the scene does not name is not in the
/// compiled loop.
pub fn dispatch<V: WithEffects>(scene: &Scene, v: V) -> V::Output {
    if let Some(sh) = scene.shear {
        return with_shear(scene, v, LeesEdwards::new(sh.rate, scene.box_l, sh.offset));
    }
    match scene.gravity {
        None => with_flight::<2, Disks, V, Ballistic>(scene, v, Ballistic),
        Some(g) => with_flight::<2, Disks, V, Gravity>(scene, v, Gravity { g }),
    }
}

fn with_flight<const D: usize, R: Rules<D>, V: WithEffects<D>, F: Flight<D>>(
    scene: &Scene,
    v: V,
    flight: F,
) -> V::Output {
    if !scene.has_walls() {
        with_boundary::<D, R, V, F, Periodic>(scene, v, flight, Periodic)
    } else {
        let mut walls = Walls::new(scene.walls, scene.box_l, walls_rng(scene.seed));
        if let (Some(pair), Some(ly)) = (scene.walls_y, scene.box_y) {
            walls = walls.with_y(Some(pair), ly);
        }
        if let Some(tc) = scene.tc {
            walls = walls.with_tc(tc, scene.n());
        }
        with_boundary::<D, R, V, F, Walls>(scene, v, flight, walls)
    }
}

fn with_boundary<const D: usize, R: Rules<D>, V: WithEffects<D>, F: Flight<D>, W: Boundary<D>>(
    scene: &Scene,
    v: V,
    flight: F,
    boundary: W,
) -> V::Output {
    let n = scene.n();
    let r = scene.restitution;
    let (f, w) = (&flight, &boundary);
    fn fx<P, B, F: Clone, W: Clone>(rule: P, baths: B, f: &F, w: &W) -> Effects<P, B, F, W> {
        Effects {
            rule,
            baths,
            flight: f.clone(),
            boundary: w.clone(),
        }
    }
    if !scene.collisions_enabled {
        // An ideal gas: no pair predictions compiled in, no rough disks (the scene
        // refuses them), walls and lines as in any scene.
        return if scene.lines.is_empty() {
            v.with(scene, fx(Ghost, NoBaths, f, w))
        } else {
            v.with(scene, fx(Ghost, scene_lines(scene), f, w))
        };
    }
    if scene.lines.is_empty() {
        match (r < 1.0, scene.tc) {
            (false, _) => R::finish(scene, v, fx(Elastic, NoBaths, f, w)),
            (true, None) => R::finish(scene, v, fx(Constant(r), NoBaths, f, w)),
            (true, Some(tc)) => R::finish(scene, v, fx(Tc::new(r, tc, n), NoBaths, f, w)),
        }
    } else {
        let lines = scene_lines(scene);
        match (r < 1.0, scene.tc) {
            (false, _) => R::finish(scene, v, fx(Elastic, lines, f, w)),
            (true, None) => R::finish(scene, v, fx(Constant(r), lines, f, w)),
            (true, Some(tc)) => R::finish(scene, v, fx(Tc::new(r, tc, n), lines, f, w)),
        }
    }
}

/// A sheared box: free flight, no bath lines, colliding disks (the scene refuses the
/// rest), smooth or rough.
fn with_shear<V: WithEffects>(scene: &Scene, v: V, w: LeesEdwards) -> V::Output {
    fn fx<P>(rule: P, w: LeesEdwards) -> Effects<P, NoBaths, Ballistic, LeesEdwards> {
        Effects {
            rule,
            baths: NoBaths,
            flight: Ballistic,
            boundary: w,
        }
    }
    let r = scene.restitution;
    match (r < 1.0, scene.tc) {
        (false, _) => with_rule(scene, v, fx(Elastic, w)),
        (true, None) => with_rule(scene, v, fx(Constant(r), w)),
        (true, Some(tc)) => with_rule(scene, v, fx(Tc::new(r, tc, scene.n()), w)),
    }
}

/// The bath lines of a scene, on the dynamics stream of its seed.
fn scene_lines(scene: &Scene) -> Lines {
    Lines::new(
        scene.lines.clone(),
        scene.box_l[1],
        scene.reset_distance,
        dynamics_rng(scene.seed),
    )
}

/// Smooth particles, or the same normal rule with rough disks or spheres on top.
fn with_rule<
    const D: usize,
    V: WithEffects<D>,
    P: PairRule<D>,
    B: Baths<D>,
    F: Flight<D>,
    W: Boundary<D>,
>(
    scene: &Scene,
    v: V,
    fx: Effects<P, B, F, W>,
) -> V::Output {
    match &scene.rough {
        None => v.with(scene, fx),
        Some(spec) => {
            let spin = if spec.thermal_spin {
                crate::effects::rough::Spin::Thermal {
                    temperature: scene.init_temperature,
                    seed: scene.seed,
                }
            } else {
                crate::effects::rough::Spin::Zero
            };
            let line_spin = if spec.line_spin {
                crate::effects::rough::LineSpin::Thermal { seed: scene.seed }
            } else {
                crate::effects::rough::LineSpin::Keep
            };
            let rule = crate::effects::Rough::<P, D>::with_lines(
                fx.rule,
                spec.beta.clone(),
                spec.inertia.clone(),
                spin,
                line_spin,
            );
            v.with(
                scene,
                Effects {
                    rule,
                    baths: fx.baths,
                    flight: fx.flight,
                    boundary: fx.boundary,
                },
            )
        }
    }
}

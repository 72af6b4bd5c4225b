//! Vibrating walls (PHYSICS.md §6.2): the contact search against a brute-force fine-time
//! scan, along chained single-disk trajectories, at wall speeds `A ω` from 0.1 to 100
//! thermal speeds and frequencies from 0.01 to 100 Enskog collision frequencies of the
//! paper's gas, with and without gravity (up to very large g); a search that ignores the
//! wall's speed shown to fail the same scan. Deterministic: no statistics, seeds fixed.

use granular_edmd::effects::walls::{Search, Vibration, vibrating_contact};
use granular_edmd::theory::enskog_omega_mono;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A disk's motion along the wall normal: `y(s) = y0 + v s + g s²/2` from `t0`.
#[derive(Clone, Copy, Debug)]
struct Flight1 {
    t0: f64,
    y0: f64,
    v: f64,
    g: f64,
}

impl Flight1 {
    fn at(&self, t: f64) -> (f64, f64) {
        let s = t - self.t0;
        (
            self.y0 + self.v * s + 0.5 * self.g * s * s,
            self.v + self.g * s,
        )
    }
}

/// Gap `h(t) = y(t) − a − y_w(t)` and its rate.
fn gap(vib: &Vibration, f: &Flight1, a: f64, t: f64) -> (f64, f64) {
    let (y, v) = f.at(t);
    let (yw, uw) = vib.face(t);
    (y - a - yw, v - uw)
}

/// The search under test: `vibrating_contact`, continued from each bound it returns
/// (as the engine does); the contact time or `None` (never), and how many bounds.
fn search(vib: &Vibration, f: &Flight1, a: f64, tol: f64) -> (Option<f64>, usize) {
    let mut from = *f;
    let mut bounds = 0;
    loop {
        match vibrating_contact(vib, from.t0, from.y0, from.v, from.g, a, tol) {
            Search::Contact(t) => return (Some(t), bounds),
            Search::Never => return (None, bounds),
            Search::Bound(t) => {
                bounds += 1;
                assert!(t > from.t0, "a bound must move on: {t} from {from:?}");
                assert!(bounds < 10_000, "bounds without end from {f:?}");
                let (y, v) = from.at(t);
                from = Flight1 {
                    t0: t,
                    y0: y,
                    v,
                    g: from.g,
                };
            }
        }
    }
}

/// A search that treats the face as fixed at its position at the start (steps of the
/// gap over the disk's own speed): the deliberately broken rule.
fn naive_search(vib: &Vibration, f: &Flight1, a: f64, tol: f64) -> (Option<f64>, usize) {
    let mut t = f.t0;
    for _ in 0..100_000 {
        let (h, hd) = gap(vib, f, a, t);
        let (_, v) = f.at(t);
        if h <= tol && hd < 0.0 {
            return (Some(t), 0);
        }
        if v >= 0.0 && f.g >= 0.0 {
            return (None, 0);
        }
        let step = if v < 0.0 { h.max(0.0) / -v } else { 1e-3 };
        t += step.max(1e-9);
    }
    (None, 0)
}

/// The root of the gap between `lo` (open) and `hi` (closed), by bisection to the last
/// digit.
fn first_root(vib: &Vibration, f: &Flight1, a: f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gap(vib, f, a, mid).0 > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// What the brute-force scan found wrong with a search's answer, if anything.
fn brute_force_disagrees(
    vib: &Vibration,
    f: &Flight1,
    a: f64,
    found: Option<f64>,
    dt: f64,
) -> Option<String> {
    let scale = 1.0 + 2.0 * vib.amplitude + f.y0.abs();
    let eta = 1e-9 * scale;
    // Until the contact found, or (never) until the disk is above the sweep for good.
    let end = found.unwrap_or(f64::INFINITY);
    let mut t = f.t0;
    let mut prev = (t, gap(vib, f, a, t).0);
    let mut k = 0u64;
    loop {
        k += 1;
        t = f.t0 + k as f64 * dt;
        if t >= end {
            break;
        }
        let (h, _) = gap(vib, f, a, t);
        if h < -eta {
            // The first sign change on the grid: bisect it for the record.
            let hi = first_root(vib, f, a, prev.0, t);
            return Some(format!(
                "missed a contact at t = {hi:.12} (search said {found:?}), gap there {h:.3e}"
            ));
        }
        prev = (t, h);
        if found.is_none() {
            let (y, v) = f.at(t);
            if y - a > 2.0 * vib.amplitude && v >= 0.0 && f.g >= 0.0 {
                break;
            }
            assert!(k < 50_000_000, "never-ending scan from {f:?}");
        }
    }
    if let Some(te) = found {
        let (h, hd) = gap(vib, f, a, te);
        if h.abs() > eta || hd >= 0.0 {
            return Some(format!(
                "contact at t = {te} is not one: gap {h:.3e}, rate {hd:.3e}"
            ));
        }
        // Where the grid sees the disk inside the face just after, the bisected first
        // root agrees with the search.
        let after = te + dt;
        if gap(vib, f, a, after).0 < -eta {
            let hi = first_root(vib, f, a, prev.0, after);
            if (hi - te).abs() > 1e-9 * (1.0 + te.abs()) {
                return Some(format!("contact at {te}, brute force at {hi}"));
            }
        }
    }
    None
}

/// A contact search: the contact time or `None` (never), and how many bounds it took.
type Searcher = fn(&Vibration, &Flight1, f64, f64) -> (Option<f64>, usize);

struct Tally {
    contacts: usize,
    never: usize,
    bounds: usize,
    skipped: usize,
    failures: Vec<String>,
}

/// Chained trajectories: from a random start, find the contact, apply the rule in the
/// wall's frame, find the next, and so on, each answer checked by the scan.
fn chained(searcher: Searcher, seed: u64) -> Tally {
    let nu_c = enskog_omega_mono(0.2, 2.0, 1.0, 1.0);
    let a = 1.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tally = Tally {
        contacts: 0,
        never: 0,
        bounds: 0,
        skipped: 0,
        failures: Vec::new(),
    };
    let gauss = |rng: &mut ChaCha8Rng| {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    for speed in [0.1, 1.0, 10.0, 100.0] {
        for freq in [0.01, 1.0, 100.0] {
            for g in [0.0, -0.05, -5.0, -500.0] {
                for r in [1.0, 0.8] {
                    let omega = 2.0 * std::f64::consts::PI * freq * nu_c;
                    let vib = Vibration {
                        amplitude: speed / omega,
                        omega,
                        phase: 2.0 * std::f64::consts::PI * rng.random::<f64>(),
                    };
                    let period = 2.0 * std::f64::consts::PI / omega;
                    let t0 = 100.0 * rng.random::<f64>();
                    let (yw, _) = vib.face(t0);
                    let mut f = Flight1 {
                        t0,
                        y0: a
                            + yw
                            + 2.0 * vib.amplitude * rng.random::<f64>()
                            + 3.0 * rng.random::<f64>(),
                        v: gauss(&mut rng),
                        g,
                    };
                    let tol = 1e-12 * (1.0 + 2.0 * vib.amplitude);
                    for _ in 0..30 {
                        let (found, bounds) = searcher(&vib, &f, a, tol);
                        tally.bounds += bounds;
                        // The grid: a thousandth of a period, or of the time to cross a
                        // radius at the fastest relative speed reached, whichever is less.
                        let vmax = f.v.abs() + speed + g.abs() * (found.unwrap_or(t0) - f.t0 + 1.0);
                        let dt = (period / 1000.0).min(0.001 * a / vmax);
                        let span = found.map_or(4.0 * period + 10.0, |t| t - f.t0);
                        if span / dt > 4e6 {
                            // Too long a flight to scan (a slow disk far away): stop here.
                            tally.skipped += 1;
                            break;
                        }
                        if let Some(e) = brute_force_disagrees(&vib, &f, a, found, dt) {
                            tally.failures.push(format!(
                                "A ω = {speed}, f = {freq} ν_c, g = {g}, r = {r}: {e}"
                            ));
                            break;
                        }
                        let Some(te) = found else {
                            tally.never += 1;
                            break;
                        };
                        tally.contacts += 1;
                        let (_, v) = f.at(te);
                        let (yw, uw) = vib.face(te);
                        f = Flight1 {
                            t0: te,
                            y0: a + yw,
                            v: uw - r * (v - uw),
                            g,
                        };
                    }
                }
            }
        }
    }
    tally
}

#[test]
fn the_contact_search_misses_no_contact_a_brute_force_scan_finds() {
    let t = chained(search, 11);
    assert!(
        t.failures.is_empty(),
        "{} failures:\n{}",
        t.failures.len(),
        t.failures.join("\n")
    );
    // The cases really bounce: most chains run to many contacts.
    assert!(t.contacts > 1000, "only {} contacts", t.contacts);
    eprintln!(
        "{} contacts, {} chains left for good, {} cut (too long to scan), {} search bounds",
        t.contacts, t.never, t.skipped, t.bounds
    );
}

#[test]
fn a_search_that_ignores_the_wall_speed_fails_the_scan() {
    let t = chained(naive_search, 11);
    eprintln!(
        "naive: {} failures, {} contacts",
        t.failures.len(),
        t.contacts
    );
    assert!(
        t.failures.len() > 10,
        "the naive search must miss contacts: {} failures",
        t.failures.len()
    );
}

/// The engine's loop as it runs it: each bound moves the disk (in the box's coordinate,
/// `z += v dt`, the high wall's inward coordinate `l − z`) and asks again. Returns the
/// contact time and how many bounds it took.
fn engine_loop(l: f64, mut z: f64, mut vz: f64, gz: f64, vib: &Vibration, a: f64) -> (f64, usize) {
    let tol = 16.0 * f64::EPSILON * l;
    let mut t = 0.0f64;
    for bounds in 0..1000 {
        match vibrating_contact(vib, t, l - z, -vz, -gz, a, tol) {
            Search::Contact(tc) => return (tc, bounds),
            Search::Never => panic!("the disk moves towards the wall"),
            Search::Bound(tb) => {
                let dt = tb - t;
                z += vz * dt + 0.5 * gz * dt * dt;
                vz += gz * dt;
                t = tb;
            }
        }
    }
    panic!("no contact after 1000 bounds: the bounds do not move the disk");
}

/// Hard cases: a disk exactly at the top of the face's sweep (a bound there would not
/// move it: the search must go on, not repeat), a disk exactly at the face, grazing
/// the face's highest point, and a very large g.
#[test]
fn hard_cases_reach_their_contact() {
    let vib = Vibration {
        amplitude: 0.3,
        omega: 2.0 * std::f64::consts::PI * 2.0,
        phase: 1.0,
    };
    // Centre exactly where the sweep's top is met (36 − 1 − 0.6, round-off above it).
    let (t, bounds) = engine_loop(36.0, 34.4, 0.7983183047632226, -0.3, &vib, 1.0);
    assert!(t > 0.0 && bounds < 5, "t = {t}, {bounds} bounds");
    // Exactly at the face, moving into it: a contact now.
    let (yw, uw) = vib.face(0.0);
    let r = vibrating_contact(&vib, 0.0, 1.0 + yw, uw - 0.1, 0.0, 1.0, 1e-12);
    assert_eq!(r, Search::Contact(0.0));
    // At the face and leaving it: no contact now.
    let r = vibrating_contact(&vib, 0.0, 1.0 + yw, uw + 0.1, 0.0, 1.0, 1e-12);
    assert!(!matches!(r, Search::Contact(0.0)), "{r:?}");
    // Resting at the sweep's top, exactly reached by the face at its crest: the
    // contact is at the crest (a grazing touch, h' = 0 there, counted as met only if
    // the face then pushes into it, which a face at its crest does not: no contact).
    let crest = (std::f64::consts::FRAC_PI_2 - vib.phase).rem_euclid(2.0 * std::f64::consts::PI)
        / vib.omega;
    let r = vibrating_contact(&vib, 0.0, 1.0 + 0.6 + 1e-9, 0.0, 0.0, 1.0, 1e-12);
    match r {
        Search::Bound(t) | Search::Contact(t) => {
            assert!(t >= crest - 1e-6, "{r:?} before the crest {crest}")
        }
        Search::Never => {}
    }
    // Very large g (10⁴ times the scenes'): the disk falls on the face within a period.
    let flight = Flight1 {
        t0: 0.0,
        y0: 5.0,
        v: 0.0,
        g: -200.0,
    };
    let (found, _) = search(&vib, &flight, 1.0, 1e-12);
    let te = found.expect("a falling disk meets the floor");
    assert!(brute_force_disagrees(&vib, &flight, 1.0, found, 1e-6).is_none());
    assert!(te < 0.3, "{te}");
}

//! The validation suite in its quick form (the same code as `edmd validate`, shorter
//! runs), and a check shown to catch a deliberately broken collision rule.
//!
//! False-alarm rate: each statistical check passes within √((4.5 SE)² + δ_th²), a
//! two-sided rate of 7e-6 per check; about 2e-4 for the 32 checks together (fixed seeds,
//! so a failure repeats: it is a bug until shown otherwise).

use granular_edmd::physics::{Constant, PairRule};
use granular_edmd::validate::{Size, haff_check, run_all, table};

#[test]
fn quick_validation_suite_passes() {
    let (checks, _) = run_all(Size::quick());
    let failed: Vec<_> = checks.iter().filter(|c| !c.pass).collect();
    assert!(checks.len() >= 30);
    assert!(failed.is_empty(), "failed checks:\n{}", table(&checks));
}

/// The mistake of applying the restitution twice (r² instead of r).
#[derive(Clone)]
struct RestitutionTwice(f64);

impl PairRule for RestitutionTwice {
    fn restitution(&mut self, _i: usize, _j: usize, _t: f64) -> f64 {
        self.0 * self.0
    }
}

#[test]
fn haff_check_catches_restitution_applied_twice() {
    // Same run length as the quick suite's r = 0.95 check.
    let good = haff_check(&Constant(0.95), 0.95, 196, 24, 5.0, 60.0, 5.0);
    assert!(good.pass, "the correct rule must pass: {good:?}");
    let bad = haff_check(&RestitutionTwice(0.95), 0.95, 196, 24, 5.0, 60.0, 5.0);
    assert!(
        !bad.pass,
        "restitution applied twice must fail the Haff check: {bad:?}"
    );
    // It cools by (1 − r⁴)/(1 − r²) = 1 + r² ≈ 1.9 times faster per collision.
    assert!(bad.measured / good.measured > 1.7);
}

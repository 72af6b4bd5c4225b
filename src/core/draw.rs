//! Portable random draws from a ChaCha8 stream: the same numbers on every platform
//! (53-bit mantissas from one `u64` each; Box–Muller without rejection). The initial
//! state, the size distributions, the bath lines, the thermal walls and the spins all
//! draw through these.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// A uniform number in `[0, 1)`: `k 2⁻⁵³` for the top 53 bits `k` of one word.
#[inline]
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform number in `(0, 1]`: `1 − k 2⁻⁵³` (safe under a logarithm).
#[inline]
pub fn uniform_open0(rng: &mut ChaCha8Rng) -> f64 {
    1.0 - uniform(rng)
}

/// Box–Muller: a standard normal number from `u1 ∈ (0, 1]` and `u2`,
/// `√(−2 ln u1) cos(2π u2)`.
#[inline]
pub fn box_muller(u1: f64, u2: f64) -> f64 {
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// A standard normal number: [`box_muller`] of `1 − U₁` and `U₂`, two consecutive
/// [`uniform`] draws.
#[inline]
pub fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = uniform_open0(rng);
    let u2 = uniform(rng);
    box_muller(u1, u2)
}

//! Exact samplers of the wall distributions.
//!
//! Each sampler consumes a fixed number of 64-bit draws (stated on it), so
//! the position in the stream after a wall contact is known, and it keeps no
//! state of its own: the generator's state is the whole state. The
//! transcendental functions are the portable ones of this crate, so a seed
//! gives the same bits on every platform.

use crate::Rng;
use crate::portable_math::{cos_2pi, ln};
use rand::Rng as _;

/// 2^-53, the spacing of the unit-interval grids below.
const EPS53: f64 = 1.0 / (1u64 << 53) as f64;

/// A uniform draw in (0, 1] (never 0, so ln is finite). One 64-bit draw:
/// u = (k + 1) 2^-53 with k its top 53 bits, so every value is exactly
/// representable and the 2^53 values are equally likely.
pub fn sample_unit_open(rng: &mut Rng) -> f64 {
    ((rng.next_u64() >> 11) + 1) as f64 * EPS53
}

/// A uniform draw in (0, 1), open at both ends. One 64-bit draw:
/// u = (2k + 1) 2^-53 with k its top 52 bits, the midpoints of 2^52 equal
/// cells, so that 1 - u and u have the same law and ln u < 0 strictly.
pub fn sample_unit_interior(rng: &mut Rng) -> f64 {
    ((rng.next_u64() >> 12) as f64 + 0.5) * (2.0 * EPS53)
}

/// A Gaussian draw with mean 0 and standard deviation `sigma`.
///
/// Box-Muller, exact: sigma sqrt(-2 ln u1) cos(2 pi u2) with u1 then u2 from
/// [`sample_unit_open`]: two 64-bit draws. The partner value
/// sigma sqrt(-2 ln u1) sin(2 pi u2) is discarded rather than cached, so
/// that the generator state stays the only state (checkpoints, independence
/// of wall contacts).
pub fn sample_gaussian(rng: &mut Rng, sigma: f64) -> f64 {
    let u1 = sample_unit_open(rng);
    let u2 = sample_unit_open(rng);
    sigma * (-2.0 * ln(u1)).sqrt() * cos_2pi(u2)
}

/// A draw from the Rayleigh flux law (v / sigma^2) exp(-v^2 / (2 sigma^2)),
/// v > 0, by inversion: v = sigma sqrt(-2 ln U).
///
/// U comes from [`sample_unit_interior`], in (0, 1) open at both ends, so
/// v > 0 strictly (the smallest value is about 1.5e-8 sigma, the largest
/// about 8.6 sigma); U = 1, which would give v = 0, cannot occur. One 64-bit
/// draw.
pub fn sample_rayleigh_flux(rng: &mut Rng, sigma: f64) -> f64 {
    sigma * (-2.0 * ln(sample_unit_interior(rng))).sqrt()
}

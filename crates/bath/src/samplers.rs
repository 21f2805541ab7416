//! Exact samplers of the wall distributions.

use crate::Rng;

/// A uniform draw in (0, 1] (never 0, so ln is finite).
pub fn sample_unit_open(_rng: &mut Rng) -> f64 {
    todo!("bath helper")
}

/// A Gaussian draw with mean 0 and standard deviation `sigma`.
pub fn sample_gaussian(_rng: &mut Rng, _sigma: f64) -> f64 {
    todo!("bath helper")
}

/// A draw from the Rayleigh flux law (v / sigma^2) exp(-v^2 / (2 sigma^2)),
/// v > 0, by inversion: v = sigma sqrt(-2 ln U), U in (0, 1].
pub fn sample_rayleigh_flux(_rng: &mut Rng, _sigma: f64) -> f64 {
    todo!("bath helper")
}

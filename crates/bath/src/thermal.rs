//! The thermal wall (heat bath) of the paper.

use crate::{Rng, WallError, WallRule, sample_gaussian, sample_rayleigh_flux};

/// A heat bath at temperature `temperature` (units of k = 1): the outgoing
/// tangential velocity is Gaussian with variance kT/m, the normal one follows
/// the Rayleigh flux law (m/kT) v exp(-m v^2 / 2kT); both are independent of
/// the incoming velocity.
///
/// The flux law, not a half-Gaussian, is what a gas at T sends through a
/// surface: with it the mean outgoing energy is (1/2 + 1) kT = 3/2 kT per
/// emitted disk in 2D (a half-Gaussian would give kT and heat the system
/// to the wrong temperature).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalWall {
    temperature: f64,
}

impl ThermalWall {
    /// A thermal wall; `temperature` must be finite and > 0.
    pub fn new(temperature: f64) -> Result<Self, WallError> {
        Ok(Self {
            temperature: WallError::positive("temperature", temperature)?,
        })
    }
    /// The wall temperature.
    pub fn temperature(&self) -> f64 {
        self.temperature
    }
}

impl WallRule for ThermalWall {
    const RANDOM: bool = true;
    /// Three 64-bit draws, in this order: two for the tangential Gaussian,
    /// one for the normal Rayleigh flux. `v_in` is ignored; `mass` must be
    /// finite and > 0.
    fn outgoing(&self, _v_in: [f64; 2], mass: f64, rng: &mut Rng) -> [f64; 2] {
        debug_assert!(mass.is_finite() && mass > 0.0, "mass {mass}");
        let sigma = (self.temperature / mass).sqrt();
        let tangential = sample_gaussian(rng, sigma);
        let normal = sample_rayleigh_flux(rng, sigma);
        [tangential, normal]
    }
}

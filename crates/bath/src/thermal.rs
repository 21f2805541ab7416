//! The thermal wall (heat bath) of the paper.

use crate::{Rng, WallError, WallRule};

/// A heat bath at temperature `temperature` (units of k = 1): the outgoing
/// tangential velocity is Gaussian with variance kT/m, the normal one follows
/// the Rayleigh flux law (m/kT) v exp(-m v^2 / 2kT); both are independent of
/// the incoming velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalWall {
    temperature: f64,
}

impl ThermalWall {
    /// A thermal wall; `temperature` must be finite and > 0.
    pub fn new(temperature: f64) -> Result<Self, WallError> {
        let _ = temperature;
        todo!("bath helper")
    }
    /// The wall temperature.
    pub fn temperature(&self) -> f64 {
        self.temperature
    }
}

impl WallRule for ThermalWall {
    const RANDOM: bool = true;
    fn outgoing(&self, _v_in: [f64; 2], _mass: f64, _rng: &mut Rng) -> [f64; 2] {
        todo!("bath helper")
    }
}

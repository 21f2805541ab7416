//! The Maxwell wall: thermal with probability alpha, specular otherwise.

use crate::{Rng, WallError, WallRule};

/// With probability `accommodation` the disk is re-emitted thermally at
/// `temperature`, otherwise it is reflected specularly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaxwellWall {
    temperature: f64,
    accommodation: f64,
}

impl MaxwellWall {
    /// A Maxwell wall; `temperature` > 0, `accommodation` in [0, 1].
    pub fn new(temperature: f64, accommodation: f64) -> Result<Self, WallError> {
        let _ = (temperature, accommodation);
        todo!("bath helper")
    }
}

impl WallRule for MaxwellWall {
    const RANDOM: bool = true;
    fn outgoing(&self, _v_in: [f64; 2], _mass: f64, _rng: &mut Rng) -> [f64; 2] {
        todo!("bath helper")
    }
}

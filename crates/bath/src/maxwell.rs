//! The Maxwell wall: thermal with probability alpha, specular otherwise.

use crate::{Rng, SpecularWall, ThermalWall, WallError, WallRule, sample_unit_open};

/// With probability `accommodation` the disk is re-emitted thermally at
/// `temperature`, otherwise it is reflected specularly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaxwellWall {
    thermal: ThermalWall,
    accommodation: f64,
}

impl MaxwellWall {
    /// A Maxwell wall; `temperature` > 0, `accommodation` in [0, 1].
    pub fn new(temperature: f64, accommodation: f64) -> Result<Self, WallError> {
        Ok(Self {
            thermal: ThermalWall::new(temperature)?,
            accommodation: WallError::unit_interval("accommodation", accommodation)?,
        })
    }
    /// The temperature of the thermal part.
    pub fn temperature(&self) -> f64 {
        self.thermal.temperature()
    }
    /// The accommodation coefficient: the probability of a thermal emission.
    pub fn accommodation(&self) -> f64 {
        self.accommodation
    }
}

impl WallRule for MaxwellWall {
    const RANDOM: bool = true;
    /// The coin is drawn first, always, even for accommodation 0 or 1, so
    /// the draw count depends only on the outcome: one draw u from
    /// [`sample_unit_open`], thermal if u <= accommodation (probability
    /// accommodation rounded down to a multiple of 2^-53), then three more
    /// for a thermal emission (4 in all) or none for a specular one (1).
    fn outgoing(&self, v_in: [f64; 2], mass: f64, rng: &mut Rng) -> [f64; 2] {
        if sample_unit_open(rng) <= self.accommodation {
            self.thermal.outgoing(v_in, mass, rng)
        } else {
            SpecularWall.outgoing(v_in, mass, rng)
        }
    }
}

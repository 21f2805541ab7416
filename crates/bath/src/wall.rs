//! The interface of every wall rule.

use crate::Rng;

/// Invalid wall parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WallError {
    /// A parameter outside its allowed range.
    #[error("{name} = {value} is outside {allowed}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
}

impl WallError {
    /// `value` if it is a finite number > 0, else the error naming `name`.
    pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, Self> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(Self::OutOfRange {
                name,
                value,
                allowed: "(0, +inf), finite",
            })
        }
    }

    /// `value` if it lies in [0, 1] (NaN does not), else the error.
    pub(crate) fn unit_interval(name: &'static str, value: f64) -> Result<f64, Self> {
        if (0.0..=1.0).contains(&value) {
            Ok(value)
        } else {
            Err(Self::OutOfRange {
                name,
                value,
                allowed: "[0, 1]",
            })
        }
    }
}

/// What a wall does to a disk that touches it. `v_in` and the result are in
/// the wall's frame: `[tangential, normal]`, the normal pointing into the
/// system, so `v_in[1] <= 0` and the result's normal component is > 0
/// (or >= 0 for a wall with restitution 0).
pub trait WallRule: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// True if the rule draws random numbers.
    const RANDOM: bool;
    /// The outgoing velocity of a disk of mass `mass`.
    fn outgoing(&self, v_in: [f64; 2], mass: f64, rng: &mut Rng) -> [f64; 2];
}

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

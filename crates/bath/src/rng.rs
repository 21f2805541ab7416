//! The named, portable generator of every run.

use serde::{Deserialize, Serialize};

/// The generator: Xoshiro256++ (portable, fast, 256 bits of state).
pub type Rng = rand_xoshiro::Xoshiro256PlusPlus;

/// The generator's full state, for checkpoints (restores bit for bit).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RngState(pub [u64; 4]);

/// The generator for a scene seed.
pub fn rng_from_seed(_seed: u64) -> Rng {
    todo!("bath helper")
}

impl RngState {
    /// Captures the state of `rng`.
    pub fn capture(_rng: &Rng) -> Self {
        todo!("bath helper")
    }
    /// A generator continuing exactly where the captured one stood.
    pub fn restore(&self) -> Rng {
        todo!("bath helper")
    }
}

//! The named, portable generator of every run.

use rand::SeedableRng;
use serde::{Deserialize, Serialize};

/// The generator: Xoshiro256++ (portable, fast, 256 bits of state).
pub type Rng = rand_xoshiro::Xoshiro256PlusPlus;

/// The generator's full state, for checkpoints (restores bit for bit).
///
/// The four words are Xoshiro256++'s `s[0..4]` in the reference
/// implementation's order. The all-zero state is a fixed point of the
/// generator and unreachable from any seed; restoring it yields instead the
/// generator rand_xoshiro substitutes for an all-zero seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RngState(pub [u64; 4]);

/// The generator for a scene seed: `Xoshiro256PlusPlus::seed_from_u64`,
/// which expands the seed into the 256-bit state with four SplitMix64
/// outputs (Vigna's recommended seeding), so that nearby seeds give
/// unrelated streams.
pub fn rng_from_seed(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

impl RngState {
    /// Captures the state of `rng`.
    pub fn capture(rng: &Rng) -> Self {
        // `state()` (rand_xoshiro >= 0.8.1) gives the words as little-endian
        // bytes, exactly what `from_seed` reads back.
        let bytes = rng.state();
        Self(std::array::from_fn(|i| {
            let mut word = [0; 8];
            word.copy_from_slice(&bytes[8 * i..8 * i + 8]);
            u64::from_le_bytes(word)
        }))
    }

    /// A generator continuing exactly where the captured one stood.
    pub fn restore(&self) -> Rng {
        let mut bytes = [0; 32];
        for (chunk, word) in bytes.chunks_exact_mut(8).zip(self.0) {
            chunk.copy_from_slice(&word.to_le_bytes());
        }
        Rng::from_seed(bytes)
    }
}

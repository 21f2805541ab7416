//! The exact, serialisable state of a system.
//!
//! A checkpoint stores each disk's delayed state exactly as held in memory
//! (its own time, position and velocity), its cell, the counters, the ledgers,
//! the sampling clock and the generator state. The queue is not stored: it is
//! rebuilt on load, and because every predicted time is a pure function of
//! the stored states, the continuation is bit-identical.

use edisks_bath::RngState;
use serde::{Deserialize, Serialize};

use crate::{Counters, Ledger};

/// Format version of [`Checkpoint`].
pub const CHECKPOINT_FORMAT: u32 = 1;

/// One disk's delayed state: it was at `r` with velocity `v` at local time `t`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiskState {
    /// Centre at time `t` (x wrapped into [0, L_x)).
    pub r: [f64; 2],
    /// Velocity at time `t`.
    pub v: [f64; 2],
    /// Local time of the last update.
    pub t: f64,
    /// Periodic images crossed in x.
    pub image: i64,
    /// Cell index.
    pub cell: u32,
}

/// The sampling clock of the observer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SampleClock {
    /// Grid spacing.
    pub interval: f64,
    /// Local time of the next sample.
    pub next: f64,
    /// Index of the next sample.
    pub index: u64,
}

/// Everything needed to continue a run bit for bit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// Number of disks (must match the scene).
    pub n: usize,
    /// Width (must match the scene).
    pub width: f64,
    /// Height (must match the scene; null for an open column).
    pub height: Option<f64>,
    /// Gravity (must match the scene).
    pub g: f64,
    /// True for a fully periodic box.
    pub periodic_y: bool,
    /// Restitution (must match the scene).
    pub restitution: f64,
    /// Absolute time of local time 0.
    pub time_origin: f64,
    /// Local time now.
    pub local_time: f64,
    /// Local time of the next re-basing.
    pub next_rebase: f64,
    /// The disks.
    pub disks: Vec<DiskState>,
    /// Local time of each disk's last collision (TC model only).
    pub last_collision: Option<Vec<f64>>,
    /// The generator.
    pub rng: RngState,
    /// Counters.
    pub counters: Counters,
    /// Ledgers.
    pub ledger: Ledger,
    /// The sampling clock, if observing.
    pub sampling: Option<SampleClock>,
    /// Absolute time at the start of the current collapse-detection window.
    pub collapse_window_time: f64,
}

impl Checkpoint {
    /// A 64-bit FNV-1a hash of the trajectory's bits: every disk's
    /// position, velocity, state time and cell, in order. Equal hashes
    /// before and after a change show that it kept the trajectory (the
    /// hashes in docs/perf.md are of this form).
    pub fn state_hash(&self) -> u64 {
        const PRIME: u64 = 0x0100_0000_01b3;
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for d in &self.disks {
            for x in [d.r[0], d.r[1], d.v[0], d.v[1], d.t] {
                h = (h ^ x.to_bits()).wrapping_mul(PRIME);
            }
            h = (h ^ u64::from(d.cell)).wrapping_mul(PRIME);
        }
        h
    }

    /// This checkpoint without its per-disk arrays (`disks` empty,
    /// `last_collision` none): the small part, to store or pass apart from
    /// them without copying them.
    pub fn head(&self) -> Checkpoint {
        // Every field by name: a new one must be placed here by choice.
        let Checkpoint {
            format,
            n,
            width,
            height,
            g,
            periodic_y,
            restitution,
            time_origin,
            local_time,
            next_rebase,
            disks: _,
            last_collision: _,
            rng,
            counters,
            ledger,
            sampling,
            collapse_window_time,
        } = *self;
        Checkpoint {
            format,
            n,
            width,
            height,
            g,
            periodic_y,
            restitution,
            time_origin,
            local_time,
            next_rebase,
            disks: Vec::new(),
            last_collision: None,
            rng,
            counters,
            ledger,
            sampling,
            collapse_window_time,
        }
    }
}

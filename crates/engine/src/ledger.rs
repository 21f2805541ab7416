//! What a run has counted and conserved since its start: the event
//! counters and the energy and momentum ledgers (both checkpointed).

use serde::{Deserialize, Serialize};

/// Event counts since the start of the run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    /// Every event popped and processed (stale entries excluded).
    pub events: u64,
    /// Disk-disk collisions.
    pub collisions: u64,
    /// Floor contacts.
    pub floor_hits: u64,
    /// Lid contacts.
    pub lid_hits: u64,
    /// Cell crossings (including periodic wraps).
    pub cell_crossings: u64,
    /// Collisions made elastic by the TC guard.
    pub tc_activations: u64,
    /// Time-origin re-basings.
    pub rebases: u64,
}

/// Exact energy and momentum accounts since the start of the run.
/// E(t) - E(0) = floor_input + lid_input - dissipated, to round-off.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Ledger {
    /// Total energy (kinetic + potential) at the start.
    pub initial_energy: f64,
    /// Energy put in by the floor (net, may be negative).
    pub floor_input: f64,
    /// Energy put in by the lid (0 for a specular lid).
    pub lid_input: f64,
    /// Energy lost in disk-disk collisions (>= 0).
    pub dissipated: f64,
    /// Momentum at the start.
    pub initial_momentum: [f64; 2],
    /// Momentum given by walls (floor and lid).
    pub wall_impulse: [f64; 2],
    /// Impulse of gravity, -N m g t (y only).
    pub gravity_impulse: f64,
    /// Collision virial sum over collisions of r_ij . Delta p_i.
    pub virial: f64,
}

//! The object-safe face of a running system (dynamic dispatch happens here,
//! once per call, never per event).

use serde::{Deserialize, Serialize};

use crate::{Checkpoint, Counters, EngineError, Ledger, Observer, SystemInfo};

/// The event queue's own work since this process built or restored the
/// system. Not part of the trajectory, and not in checkpoints: a restored
/// run starts from a fresh queue, so it counts differently from an
/// uninterrupted one while the trajectories agree bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct QueueCounts {
    /// Entries popped and dropped because their owner had changed since.
    pub dropped: u64,
    /// Entries popped whose partner alone had changed (the owner was
    /// predicted anew).
    pub orphaned: u64,
    /// Entries pending now, stale ones included.
    pub pending: u64,
}

/// A consistency check of the current state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Audit {
    /// Smallest centre distance over all pairs (periodic images included),
    /// in diameters; infinity for N = 1.
    pub min_pair_distance: f64,
    /// True if every position, velocity and time is finite.
    pub all_finite: bool,
    /// Lowest centre height relative to contact with the floor (>= 0 when
    /// no disk is inside the floor; 0 for a periodic box).
    pub floor_penetration: f64,
    /// Current total energy (kinetic + potential).
    pub energy: f64,
    /// |E - E(0) - input + dissipated| / max(|E|, |E(0)|, input, dissipated).
    pub energy_ledger_error: f64,
    /// Same for momentum: |P - P(0) - wall impulse - gravity impulse| / scale.
    pub momentum_ledger_error: f64,
}

/// Why [`Simulation::advance`] returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The event budget of this call is spent.
    Events,
    /// Simulated time reached the requested time.
    Time,
    /// The collision count reached the requested count.
    Collisions,
}

/// Limits for one call of [`Simulation::advance`]; it returns at the first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Process at most this many events.
    pub max_events: u64,
    /// Stop at this absolute time (the state is then exactly at it).
    pub until_time: f64,
    /// Stop once the collision counter reaches this.
    pub until_collisions: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_events: u64::MAX,
            until_time: f64::INFINITY,
            until_collisions: u64::MAX,
        }
    }
}

/// A running system, whatever its field, walls and collision rule.
pub trait Simulation<O: Observer>: Send {
    /// Fixed facts about the system.
    fn info(&self) -> SystemInfo;
    /// Absolute simulated time.
    fn time(&self) -> f64;
    /// Event counts.
    fn counters(&self) -> Counters;
    /// Energy and momentum accounts.
    fn ledger(&self) -> Ledger;
    /// The event queue's work (diagnostics; see [`QueueCounts`]).
    fn queue_counts(&self) -> QueueCounts;
    /// Runs events until a limit is reached.
    fn advance(&mut self, limits: Limits) -> Result<Stop, EngineError>;
    /// Starts feeding the observer: samples every `interval` from now on
    /// (the first at the current time) and per-event hooks.
    fn start_observing(&mut self, interval: f64);
    /// Stops feeding the observer.
    fn stop_observing(&mut self);
    /// The observer.
    fn observer(&self) -> &O;
    /// The observer, mutably.
    fn observer_mut(&mut self) -> &mut O;
    /// Checks overlaps, finiteness and the ledgers now (O(N) with cells).
    fn audit(&self) -> Audit;
    /// Positions (x wrapped), velocities and images of all disks now.
    fn snapshot(
        &self,
    ) -> (
        Vec<edisks_geometry::Vec2>,
        Vec<edisks_geometry::Vec2>,
        Vec<i64>,
    );
    /// The exact state, from which [`crate::restore`] continues bit for bit.
    fn checkpoint(&self) -> Checkpoint;
}

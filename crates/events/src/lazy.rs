//! Lazy invalidation: events carry the counters of their particles.

use crate::EventQueue;

/// `partner` value of an event that involves one particle only.
pub const NO_PARTNER: u32 = u32::MAX;

/// A scheduled event of particle `owner` (and `partner`, or [`NO_PARTNER`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event<K: Copy> {
    /// Absolute time of the event.
    pub time: f64,
    /// The particle whose event this is.
    pub owner: u32,
    /// The other particle, or [`NO_PARTNER`].
    pub partner: u32,
    /// What happens (opaque to this crate).
    pub kind: K,
    /// Counter of `owner` when scheduled.
    pub owner_stamp: u32,
    /// Counter of `partner` when scheduled (0 without partner).
    pub partner_stamp: u32,
}

/// What [`LazyScheduler::pop`] hands back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Popped<K: Copy> {
    /// Both counters unchanged since scheduling: the event happens.
    Valid(Event<K>),
    /// The owner is unchanged but its partner has had an event since: the
    /// owner's prediction is void and the owner must be predicted anew at
    /// `time` (no earlier contact of the owner can be missed: every particle
    /// that changed predicted its own events against the owner).
    Orphaned {
        /// Time at which the void event was due.
        time: f64,
        /// The particle to predict anew.
        owner: u32,
    },
}

/// A queue of [`Event`]s with per-particle event counters.
#[derive(Debug, Clone)]
pub struct LazyScheduler<K: Copy, Q: EventQueue<Event<K>>> {
    _queue: Q,
    _counters: Vec<u32>,
    _k: std::marker::PhantomData<K>,
}

impl<K: Copy, Q: EventQueue<Event<K>>> LazyScheduler<K, Q> {
    /// A scheduler for `n` particles, all counters 0, over an empty `queue`.
    pub fn new(_n: usize, _queue: Q) -> Self {
        todo!("events helper")
    }
    /// Schedules an event of `owner` (with `partner` or [`NO_PARTNER`]),
    /// stamped with their current counters.
    pub fn schedule(&mut self, _time: f64, _owner: u32, _partner: u32, _kind: K) {
        todo!("events helper")
    }
    /// Marks every pending event of `particle` stale (bumps its counter).
    pub fn invalidate(&mut self, _particle: u32) {
        todo!("events helper")
    }
    /// Pops the next event that is not stale for its owner. Events whose
    /// owner has changed are dropped silently; those whose partner alone has
    /// changed come back as [`Popped::Orphaned`].
    pub fn pop(&mut self) -> Option<Popped<K>> {
        todo!("events helper")
    }
    /// Time of the earliest pending entry (possibly stale).
    pub fn peek_time(&mut self) -> Option<f64> {
        todo!("events helper")
    }
    /// The counter of `particle`.
    pub fn counter(&self, _particle: u32) -> u32 {
        todo!("events helper")
    }
    /// All counters (for checkpoints).
    pub fn counters(&self) -> &[u32] {
        todo!("events helper")
    }
    /// Replaces the counters (restoring a checkpoint) and empties the queue.
    pub fn restore_counters(&mut self, _counters: Vec<u32>) {
        todo!("events helper")
    }
    /// Empties the queue, keeping the counters.
    pub fn clear(&mut self) {
        todo!("events helper")
    }
    /// Entries pending, stale ones included.
    pub fn len(&self) -> usize {
        todo!("events helper")
    }
    /// True when no entry is pending.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

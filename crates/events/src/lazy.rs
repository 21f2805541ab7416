//! Lazy invalidation: events carry the counters of their particles.

use std::marker::PhantomData;

use crate::EventQueue;

/// `partner` value of an event that involves one particle only.
pub const NO_PARTNER: u32 = u32::MAX;

/// A scheduled event of particle `owner` (and `partner`, or [`NO_PARTNER`]).
///
/// 32 bytes when `K` is one byte: the fields are declared largest first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event<K: Copy> {
    /// Absolute time of the event.
    pub time: f64,
    /// The particle whose event this is.
    pub owner: u32,
    /// The other particle, or [`NO_PARTNER`].
    pub partner: u32,
    /// Counter of `owner` when scheduled.
    pub owner_stamp: u32,
    /// Counter of `partner` when scheduled (0 without partner).
    pub partner_stamp: u32,
    /// What happens (opaque to this crate).
    pub kind: K,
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
///
/// Stale entries are not removed when their particle changes; they stay
/// queued (counted by [`len`](Self::len)) until popped and dropped.
#[derive(Debug, Clone)]
pub struct LazyScheduler<K: Copy, Q: EventQueue<Event<K>>> {
    queue: Q,
    counters: Vec<u32>,
    dropped: u64,
    orphaned: u64,
    _kind: PhantomData<K>,
}

impl<K: Copy, Q: EventQueue<Event<K>>> LazyScheduler<K, Q> {
    /// A scheduler for `n` particles, all counters 0, over an empty `queue`.
    pub fn new(n: usize, mut queue: Q) -> Self {
        queue.clear();
        Self {
            queue,
            counters: vec![0; n],
            dropped: 0,
            orphaned: 0,
            _kind: PhantomData,
        }
    }

    /// Schedules an event of `owner` (with `partner` or [`NO_PARTNER`]),
    /// stamped with their current counters. Inlined: the engine pushes
    /// from one place, and a call costs ~20 instructions of ~100.
    #[inline(always)]
    pub fn schedule(&mut self, time: f64, owner: u32, partner: u32, kind: K) {
        let owner_stamp = self.counters[owner as usize];
        let partner_stamp = if partner == NO_PARTNER {
            0
        } else {
            self.counters[partner as usize]
        };
        let event = Event {
            time,
            owner,
            partner,
            owner_stamp,
            partner_stamp,
            kind,
        };
        self.queue.push(time, event);
    }

    /// Marks every pending event of `particle` stale (bumps its counter).
    #[inline]
    pub fn invalidate(&mut self, particle: u32) {
        let c = &mut self.counters[particle as usize];
        *c = c.wrapping_add(1);
    }

    /// Pops the next event that is not stale for its owner. Events whose
    /// owner has changed are dropped silently; those whose partner alone has
    /// changed come back as [`Popped::Orphaned`].
    #[inline]
    pub fn pop(&mut self) -> Option<Popped<K>> {
        self.pop_not_after(f64::INFINITY)
    }

    /// Like [`pop`](Self::pop), but `None` without removing anything if the
    /// earliest entry (stale or not) lies after `limit`. Once that entry is
    /// taken, stale ones are dropped as by `pop`, so the entry handed back
    /// may itself lie after `limit`.
    #[inline]
    pub fn pop_not_after(&mut self, limit: f64) -> Option<Popped<K>> {
        let (_, mut event) = self.queue.pop_not_after(limit)?;
        while event.owner_stamp != self.counters[event.owner as usize] {
            self.dropped += 1;
            event = self.queue.pop()?.1;
        }
        if event.partner != NO_PARTNER
            && event.partner_stamp != self.counters[event.partner as usize]
        {
            self.orphaned += 1;
            return Some(Popped::Orphaned {
                time: event.time,
                owner: event.owner,
            });
        }
        Some(Popped::Valid(event))
    }

    /// Owner and partner of the entry `k` places after the earliest, if the
    /// queue sees it cheaply (possibly stale: a hint for prefetching).
    #[inline(always)]
    pub fn upcoming(&self, k: usize) -> Option<(u32, u32)> {
        self.queue.upcoming(k).map(|e| (e.owner, e.partner))
    }

    /// Time of the earliest pending entry (possibly stale).
    #[inline]
    pub fn peek_time(&mut self) -> Option<f64> {
        self.queue.peek_time()
    }

    /// Stale entries popped and dropped since this scheduler was made.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Entries popped as [`Popped::Orphaned`] since this scheduler was made.
    pub fn orphaned(&self) -> u64 {
        self.orphaned
    }

    /// The counter of `particle`.
    #[inline]
    pub fn counter(&self, particle: u32) -> u32 {
        self.counters[particle as usize]
    }

    /// Asks for the cache line of `particle`'s counter (a hint, for an
    /// event about to be popped; see `edisks_memory::prefetch`).
    #[inline(always)]
    pub fn prefetch_counter(&self, particle: u32) {
        if let Some(c) = self.counters.get(particle as usize) {
            edisks_memory::prefetch(c);
        }
    }

    /// All counters (for checkpoints).
    pub fn counters(&self) -> &[u32] {
        &self.counters
    }

    /// Replaces the counters (restoring a checkpoint) and empties the queue.
    /// The particle count becomes `counters.len()`.
    pub fn restore_counters(&mut self, counters: Vec<u32>) {
        self.counters = counters;
        self.queue.clear();
    }

    /// Empties the queue, keeping the counters.
    pub fn clear(&mut self) {
        self.queue.clear();
    }

    /// Entries pending, stale ones included.
    pub fn len(&self) -> usize {
        self.queue.len()
    }

    /// True when no entry is pending.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The underlying queue (for its statistics).
    pub fn queue(&self) -> &Q {
        &self.queue
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CalendarQueue, HeapQueue};

    type Sched = LazyScheduler<u8, HeapQueue<Event<u8>>>;

    #[test]
    fn event_is_compact() {
        assert_eq!(std::mem::size_of::<Event<u8>>(), 32);
    }

    #[test]
    fn valid_events_come_back_stamped() {
        let mut s = Sched::new(3, HeapQueue::new());
        s.invalidate(1);
        s.schedule(2.0, 0, 1, 7);
        s.schedule(1.0, 2, NO_PARTNER, 9);
        assert_eq!(s.len(), 2);
        assert_eq!(s.peek_time(), Some(1.0));
        let e = |time, owner, partner, owner_stamp, partner_stamp, kind| Event {
            time,
            owner,
            partner,
            owner_stamp,
            partner_stamp,
            kind,
        };
        assert_eq!(s.pop(), Some(Popped::Valid(e(1.0, 2, NO_PARTNER, 0, 0, 9))));
        assert_eq!(s.pop(), Some(Popped::Valid(e(2.0, 0, 1, 0, 1, 7))));
        assert_eq!(s.pop(), None);
    }

    #[test]
    fn stale_owner_is_dropped_and_stale_partner_orphans() {
        let mut s = Sched::new(4, HeapQueue::new());
        s.schedule(1.0, 0, 1, 0);
        s.schedule(2.0, 1, 0, 0);
        s.schedule(3.0, 2, 3, 0);
        s.schedule(4.0, 3, NO_PARTNER, 0);
        s.invalidate(0);
        s.invalidate(3);
        assert_eq!(
            s.pop(),
            Some(Popped::Orphaned {
                time: 2.0,
                owner: 1
            })
        );
        assert_eq!(
            s.pop(),
            Some(Popped::Orphaned {
                time: 3.0,
                owner: 2
            })
        );
        assert_eq!(s.pop(), None);
        assert!(s.is_empty());
        assert_eq!(s.counters(), &[1, 0, 0, 1]);
        // Dropped: the entries of 0 (t = 1) and of 3 (t = 4).
        assert_eq!((s.dropped(), s.orphaned()), (2, 2));
    }

    #[test]
    fn counters_wrap() {
        let mut s = Sched::new(1, HeapQueue::new());
        s.restore_counters(vec![u32::MAX]);
        s.schedule(1.0, 0, NO_PARTNER, 0);
        s.invalidate(0);
        assert_eq!(s.counter(0), 0);
        assert_eq!(s.pop(), None);
    }

    #[test]
    fn restore_and_clear() {
        let mut s = LazyScheduler::<u8, _>::new(2, CalendarQueue::new());
        s.schedule(1.0, 0, 1, 0);
        s.invalidate(1);
        s.clear();
        assert!(s.is_empty());
        assert_eq!(s.counter(1), 1);
        s.schedule(1.0, 0, 1, 0);
        s.restore_counters(vec![5, 6, 7]);
        assert!(s.is_empty());
        assert_eq!(s.counter(2), 7);
        s.schedule(0.5, 2, 0, 3);
        assert!(
            matches!(s.pop(), Some(Popped::Valid(e)) if e.owner_stamp == 7 && e.partner_stamp == 5)
        );
    }
}

//! The interface shared by every priority queue of timed entries.

/// A min-priority queue of `(time, item)` entries. Equal times pop in the
/// order they were pushed (first in, first out).
pub trait EventQueue<T: Copy> {
    /// Adds an entry. `time` must be finite (the queue may panic otherwise).
    fn push(&mut self, time: f64, item: T);
    /// Removes and returns the earliest entry.
    fn pop(&mut self) -> Option<(f64, T)>;
    /// The time of the earliest entry, without removing it.
    fn peek_time(&mut self) -> Option<f64>;
    /// Removes and returns the earliest entry if its time is not after
    /// `limit`; `None` (nothing removed) if it is, or if the queue is empty.
    /// The same as `peek_time` then `pop`, which a queue may do in one step.
    fn pop_not_after(&mut self, limit: f64) -> Option<(f64, T)> {
        match self.peek_time() {
            Some(t) if t <= limit => self.pop(),
            _ => None,
        }
    }
    /// The item of the entry `k` places after the earliest, if the queue
    /// can see it without doing any work (a hint for prefetching what it
    /// will need; `None` is always a correct answer, and the default).
    fn upcoming(&self, k: usize) -> Option<&T> {
        let _ = k;
        None
    }
    /// Number of entries pending.
    fn len(&self) -> usize;
    /// True when nothing is pending.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Drops every entry (and resets the tie-break sequence).
    fn clear(&mut self);
}

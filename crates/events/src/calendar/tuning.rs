//! When to rebuild: on the entry count, and on the work operations do.

use super::CalendarQueue;

/// Work counters that decide when to re-estimate the width.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Tuning {
    /// Work units spent since the last check.
    pub cost: u64,
    /// Operations (pushes and pops) left before the next check.
    countdown: u64,
    /// Operations between checks.
    window: u64,
    /// Window multiplier, raised while re-tuning does not help.
    backoff: u64,
}

/// Average work units per operation above which the width is re-estimated.
/// A well-tuned queue spends about 1-2: one per entry loaded from a bucket
/// and one per bucket stepped over, plus the depth of the heaps touched.
const RETUNE_COST: u64 = 4;
/// Work units charged for a trip through the far heap, beyond its depth.
const FAR_COST: u64 = 2;

/// Work units of a push into, or pop from, a heap of `len` entries.
#[inline]
pub(super) fn far_trip(len: usize) -> u64 {
    FAR_COST + u64::from(len.max(1).ilog2())
}
/// Shortest re-tuning window, in operations.
const MIN_WINDOW: u64 = 1024;
/// Largest window multiplier.
const MAX_BACKOFF: u64 = 64;

impl<T: Copy> CalendarQueue<T> {
    /// Starts a new window (after a rebuild, keeping the backoff only if
    /// asked).
    pub(super) fn reset_tuning(&mut self, keep_backoff: bool) {
        let backoff = if keep_backoff { self.tuning.backoff } else { 1 };
        let window = (2 * self.len as u64).max(MIN_WINDOW) * backoff;
        self.tuning = Tuning {
            cost: 0,
            countdown: window,
            window,
            backoff,
        };
    }

    /// Counts an operation down to the next re-tuning check.
    #[inline]
    pub(super) fn tick(&mut self) {
        self.tuning.countdown -= 1;
        if self.tuning.countdown == 0 {
            self.check_tuning();
        }
    }

    /// Re-tunes at once when the window's work already exceeds what its
    /// check would allow. Stepping over empty buckets can cost up to a year
    /// of buckets per pop, and at 1e7 entries a window is 2e7 operations:
    /// waiting for its end was a stall (docs/perf.md, "Large N end to end").
    #[inline]
    pub(super) fn check_cost(&mut self) {
        if self.tuning.cost > RETUNE_COST * self.tuning.window {
            self.check_tuning();
        }
    }

    /// Rebuilds with a fresh width if the last window's operations were
    /// expensive; backs off while that does not help.
    #[cold]
    fn check_tuning(&mut self) {
        // An early check (`check_cost`) comes before the window's end: the
        // cost is spread over the operations done, not the whole window.
        let done = (self.tuning.window - self.tuning.countdown).max(1);
        self.stats.cost_per_op = self.tuning.cost as f64 / done as f64;
        if self.tuning.cost > RETUNE_COST * self.tuning.window {
            self.stats.retunes += 1;
            self.rebuild(self.heads.len());
            self.tuning.backoff = (self.tuning.backoff * 2).min(MAX_BACKOFF);
        } else {
            self.tuning.backoff = 1;
        }
        self.reset_tuning(true);
    }

    /// Rebuilds for a new entry count.
    #[cold]
    pub(super) fn resize(&mut self, buckets: usize) {
        self.rebuild(buckets);
        self.reset_tuning(false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::queue::EventQueue;

    /// A queue of 4096 entries spread evenly, its window freshly set.
    fn spread_queue() -> CalendarQueue<u32> {
        let mut q = CalendarQueue::new();
        for i in 0..4096u32 {
            q.push(f64::from(i) * 1e-3, i);
        }
        q
    }

    #[test]
    fn an_early_retune_reports_the_cost_of_the_operations_done() {
        // The statistic divided by the whole window, so a re-tune forced a
        // tenth of the way in reported a tenth of the cost it acted on.
        let mut q = spread_queue();
        let window = q.tuning.window;
        let done = window / 10;
        q.tuning.countdown = window - done;
        q.tuning.cost = RETUNE_COST * window + 1;
        q.check_cost();
        let expected = (RETUNE_COST * window + 1) as f64 / done as f64;
        assert_eq!(q.stats().cost_per_op, expected);
        assert_eq!(q.stats().retunes, 1);
    }

    #[test]
    fn a_full_window_reports_its_cost_per_operation() {
        let mut q = spread_queue();
        let window = q.tuning.window;
        q.tuning.countdown = 1;
        q.tuning.cost = window;
        q.tick();
        assert_eq!(q.stats().cost_per_op, 1.0);
        assert_eq!(q.stats().retunes, 0);
    }
}

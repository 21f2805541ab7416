//! What a calendar queue can tell about its own state and history.

/// A snapshot of a [`CalendarQueue`](crate::CalendarQueue)'s tuning.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CalendarStats {
    /// Number of buckets (a power of two).
    pub buckets: usize,
    /// Bucket width (time units).
    pub width: f64,
    /// Entries parked in the far-future overflow heap.
    pub far: usize,
    /// Rebuilds so far: resizes plus re-tunings.
    pub rebuilds: u64,
    /// Rebuilds triggered by a high operation cost rather than the count.
    pub retunes: u64,
    /// Pops that found nothing in a whole year and searched directly.
    pub direct_searches: u64,
    /// Buckets the cursor has stepped to one at a time (not by a direct
    /// search), in all: mostly empty ones stepped over.
    pub bucket_steps: u64,
    /// Work units per operation over the operations of the last re-tuning
    /// window, up to its check (early when the work ran high): about one
    /// per entry moved or bucket stepped over, plus heap depths.
    pub cost_per_op: f64,
}

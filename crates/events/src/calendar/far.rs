//! Entries parked outside the calendar: the far future, and rebuild scratch.

use std::cmp::Ordering;

/// A reference to a node, with the ordering key copied out so that sorting
/// and the overflow heap never chase the node itself.
#[derive(Debug, Clone, Copy)]
pub(super) struct Far {
    /// Ordered time key (see `key_of`).
    pub key: i64,
    /// Insertion sequence number (tie-break).
    pub seq: u64,
    /// Index of the node holding the item.
    pub idx: u32,
}

impl Far {
    /// Ascending (time, sequence) order.
    #[inline]
    pub fn ascending(&self, other: &Self) -> Ordering {
        self.key.cmp(&other.key).then(self.seq.cmp(&other.seq))
    }
}

// Reversed so that `BinaryHeap<Far>` pops the earliest entry.
impl Ord for Far {
    fn cmp(&self, other: &Self) -> Ordering {
        other.ascending(self)
    }
}

impl PartialOrd for Far {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Far {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Far {}

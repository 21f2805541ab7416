//! The reference queue: a binary heap ordered by (time, insertion sequence).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::EventQueue;

/// A binary-heap queue: O(log n) per operation, obviously correct.
///
/// Times are ordered by [`f64::total_cmp`] (so `-0.0` comes before `0.0`)
/// and equal times by insertion order.
#[derive(Debug, Clone)]
pub struct HeapQueue<T> {
    heap: BinaryHeap<Entry<T>>,
    seq: u64,
}

/// One pending entry; its order is the reverse of (time, seq) because
/// [`BinaryHeap`] is a max-heap.
#[derive(Debug, Clone, Copy)]
struct Entry<T> {
    time: f64,
    seq: u64,
    item: T,
}

impl<T> Ord for Entry<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .time
            .total_cmp(&self.time)
            .then_with(|| other.seq.cmp(&self.seq))
    }
}

impl<T> PartialOrd for Entry<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> PartialEq for Entry<T> {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl<T> Eq for Entry<T> {}

impl<T> Default for HeapQueue<T> {
    fn default() -> Self {
        Self::with_capacity(0)
    }
}

impl<T: Copy> HeapQueue<T> {
    /// An empty queue.
    pub fn new() -> Self {
        Self::default()
    }
}

impl<T> HeapQueue<T> {
    /// An empty queue with room for `capacity` entries.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            heap: BinaryHeap::with_capacity(capacity),
            seq: 0,
        }
    }
}

impl<T: Copy> EventQueue<T> for HeapQueue<T> {
    fn push(&mut self, time: f64, item: T) {
        assert!(time.is_finite(), "event time must be finite, got {time}");
        let seq = self.seq;
        self.seq += 1;
        self.heap.push(Entry { time, seq, item });
    }

    fn pop(&mut self) -> Option<(f64, T)> {
        self.heap.pop().map(|e| (e.time, e.item))
    }

    fn peek_time(&mut self) -> Option<f64> {
        self.heap.peek().map(|e| e.time)
    }

    fn len(&self) -> usize {
        self.heap.len()
    }

    fn clear(&mut self) {
        self.heap.clear();
        self.seq = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_time_order() {
        let mut q = HeapQueue::new();
        for (i, t) in [3.0, -1.0, 2.5, 0.0, 1e300, -1e-300]
            .into_iter()
            .enumerate()
        {
            q.push(t, i);
        }
        let times: Vec<f64> = std::iter::from_fn(|| q.pop().map(|(t, _)| t)).collect();
        assert_eq!(times, vec![-1.0, -1e-300, 0.0, 2.5, 3.0, 1e300]);
    }

    #[test]
    fn ties_pop_first_in_first_out() {
        let mut q = HeapQueue::new();
        for i in 0..10 {
            q.push(1.0, i);
        }
        q.push(0.5, 99);
        assert_eq!(q.peek_time(), Some(0.5));
        assert_eq!(q.pop(), Some((0.5, 99)));
        for i in 0..10 {
            assert_eq!(q.pop(), Some((1.0, i)));
        }
        assert_eq!(q.pop(), None);
    }

    #[test]
    fn negative_zero_precedes_zero() {
        let mut q = HeapQueue::new();
        q.push(0.0, 0);
        q.push(-0.0, 1);
        assert_eq!(q.pop().map(|(_, i)| i), Some(1));
        assert_eq!(q.pop().map(|(_, i)| i), Some(0));
    }

    #[test]
    fn clear_empties_and_resets_sequence() {
        let mut q = HeapQueue::new();
        q.push(1.0, 0);
        q.push(2.0, 1);
        q.clear();
        assert!(q.is_empty());
        assert_eq!(q.pop(), None);
        q.push(1.0, 7);
        assert_eq!(q.len(), 1);
        assert_eq!(q.pop(), Some((1.0, 7)));
    }

    #[test]
    #[should_panic(expected = "finite")]
    fn rejects_nan() {
        HeapQueue::new().push(f64::NAN, ());
    }
}

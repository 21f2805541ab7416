//! The reference queue: a binary heap ordered by (time, insertion sequence).

use crate::EventQueue;

/// A binary-heap queue: O(log n) per operation, obviously correct.
#[derive(Debug, Clone, Default)]
pub struct HeapQueue<T> {
    _items: Vec<T>,
}

impl<T: Copy> HeapQueue<T> {
    /// An empty queue.
    pub fn new() -> Self {
        todo!("events helper")
    }
}

impl<T: Copy> EventQueue<T> for HeapQueue<T> {
    fn push(&mut self, _time: f64, _item: T) {
        todo!("events helper")
    }
    fn pop(&mut self) -> Option<(f64, T)> {
        todo!("events helper")
    }
    fn peek_time(&mut self) -> Option<f64> {
        todo!("events helper")
    }
    fn len(&self) -> usize {
        todo!("events helper")
    }
    fn clear(&mut self) {
        todo!("events helper")
    }
}

//! The calendar queue (Brown 1988): buckets of width w over a "year".

use crate::EventQueue;

/// A calendar queue with an adaptive bucket width.
#[derive(Debug, Clone, Default)]
pub struct CalendarQueue<T> {
    _items: Vec<T>,
}

impl<T: Copy> CalendarQueue<T> {
    /// An empty queue.
    pub fn new() -> Self {
        todo!("events helper")
    }
}

impl<T: Copy> EventQueue<T> for CalendarQueue<T> {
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

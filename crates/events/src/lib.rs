//! Event queues keyed by f64 time, and lazy invalidation of stale events.
//!
//! This crate owns the order in which events happen. [`CalendarQueue`]
//! (Brown 1988) pops the earliest pending entry in O(1) amortised time with a
//! bucket width that adapts to the density of pending events; [`HeapQueue`]
//! is the plain binary-heap reference with the same interface. Both break
//! ties between equal times by insertion order, so runs are deterministic.
//! [`LazyScheduler`] stamps each event with the event counters of its
//! particles when it is scheduled and never hands back one whose counters have
//! changed since. It knows no physics: particles are `u32` indices and an
//! event's kind is an opaque `Copy` payload. A large calendar prefetches its
//! next buckets' entries and its bucket heads (through the memory crate);
//! hints only, they never change what is popped.

mod calendar;
mod heap;
mod lazy;
mod queue;

pub use calendar::{CalendarQueue, CalendarStats};
pub use heap::HeapQueue;
pub use lazy::{Event, LazyScheduler, NO_PARTNER, Popped};
pub use queue::EventQueue;

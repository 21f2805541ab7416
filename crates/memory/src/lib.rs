//! Memory hints: a cache-line prefetch for the engine's hot path and a
//! global allocator that backs large arrays with transparent huge pages.
//!
//! This crate owns the two places where edisks talks to the memory system
//! below the language: it is the only crate with `unsafe` code, each block
//! with the reason it is sound. Neither hint changes a result: a prefetch
//! never faults and reads nothing into the program, and the allocator hands
//! out memory of the layout asked for (only more strictly aligned). It
//! knows nothing of disks or events; it depends on no other edisks crate.
//!
//! Why: at 1e5-1e6 disks every event touches a few dozen cache lines at
//! random in 100-300 MB of state, and with 4 KiB pages each of those is also
//! a TLB miss (docs/perf.md, "Memory at large N").

#![allow(unsafe_code)]

mod huge_pages;
mod prefetch;

pub use huge_pages::HugePageAlloc;
pub use prefetch::prefetch;

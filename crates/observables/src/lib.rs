//! Measurements of a running system.
//!
//! (Being written: see the observables issue.)

//! Measurements of a running system.
//!
//! This crate owns what is measured and how its error is estimated: time
//! averages on the engine's uniform sampling grid with block-average errors,
//! height profiles, velocity PDFs and their two-component fits, flatness,
//! spatial correlations, displacement and current fields, surface height and
//! its dynamical structure factor, fluidized holes. [`Observables`] is the
//! engine observer that a scene's `[observables]` section configures; a
//! measurement not asked for is never built and costs nothing. It writes no
//! files: results come back as [`Estimate`]s and [`Table`]s that the CLI
//! writes as JSON and CSV.

mod accumulator;
mod set;
mod table;

pub use accumulator::Accumulator;
pub use set::{Observables, ObservablesError, ObservablesSpec};
pub use table::{Estimate, Table};

//! Measurements of a running system.
//!
//! This crate owns what is measured and how its error is estimated: time
//! averages on the engine's uniform sampling grid with block-average errors
//! (Flyvbjerg-Petersen, O(log n) storage), whole-system scalars (energies,
//! raw temperatures, mu = K/U), height profiles in layers (exact strip
//! areas for A(y), T_x, T_y, flatness f(y), A_max, H_Amax, f(H_fmax),
//! H_fmax), v_x PDFs and their two-component maximum-likelihood fits,
//! spatial velocity correlations, event-level rates and the collision-virial
//! pressure, energy time series; and (in their own files) displacement and
//! current fields, surface height and its dynamical structure factor,
//! fluidized holes; and the correlation times of a stored series
//! ([`correlation_times`], for the current's feedback time). [`Observables`] is the engine observer that a scene's
//! `[observables]` section ([`ObservablesSpec`]) configures; a measurement
//! not asked for is never built and costs nothing, and the whole state
//! serialises exactly for checkpoints. It never touches the dynamics and
//! writes no files: results come back as [`Estimate`]s and [`Table`]s that
//! the CLI writes as JSON and CSV. The block-averaged estimates can also be
//! assessed one by one mid-run ([`Observables::assess`]: value, error,
//! plateau) for the stop rule by accuracy ([`judge`]).

mod accumulator;
mod accuracy;
mod autocorrelation;
mod blocking;
mod correlation;
pub mod current;
pub mod displacement;
mod error;
mod events;
mod fit;
pub mod holes;
mod layers;
mod linalg;
mod profiles;
mod scalars;
mod set;
#[cfg(test)]
mod set_tests;
mod spec;
mod special;
mod strip;
pub mod structure_factor;
pub mod surface;
mod system;
mod table;
#[cfg(test)]
mod testutil;
mod time_series;
mod two_component;
mod vx_pdf;

pub use accumulator::Accumulator;
pub use accuracy::{Assessment, Tolerance, Verdict, judge};
pub use autocorrelation::{CorrelationTimes, correlation_times};
pub use blocking::{
    BlockedError, Blocking, LevelError, PLATEAU_MIN_BLOCKS, PLATEAU_Z, PlateauCheck,
};
pub use error::ObservablesError;
pub use fit::{FitResult, Held, fit};
pub use set::{Observables, SamplesOnly};
pub use spec::{
    CorrelationSpec, EventsSpec, FitSpec, ObservablesSpec, ProfilesSpec, TimeSeriesSpec, VxPdfSpec,
};
pub use special::{gamma, incomplete_gamma, ln_gamma};
pub use system::System;
pub use table::{Estimate, Table};
pub use two_component::{TwoComponent, flatness, weight_for_flatness};
pub use vx_pdf::{Bins, Histogram};

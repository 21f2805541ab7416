//! edisks: event-driven molecular dynamics of inelastic hard disks.
//!
//! This facade crate owns nothing but names: it re-exports the workspace's
//! layered crates so that tests, benches and downstream users write
//! `edisks::engine::...` with one dependency. The layers, top to bottom:
//! study (sweeps, phases, the paper's report and figures), run (scene
//! files, the run driver, output files), observables (measurements), engine
//! (scene, state, event loop), and the
//! kernels geometry (flights, contact times), events (calendar queue) and
//! bath (wall rules), over memory (prefetch and the huge-page allocator).
//! The command-line program lives in `crates/cli`.

pub use edisks_bath as bath;
pub use edisks_engine as engine;
pub use edisks_events as events;
pub use edisks_geometry as geometry;
pub use edisks_memory as memory;
pub use edisks_observables as observables;
pub use edisks_run as run;
pub use edisks_study as study;

//! One edisks run as a library: what `edisks run` does, for any program.
//!
//! Owns the scene file (the engine's scene and the observables in one TOML
//! type), its loading with `--set` overrides and `file:line` locating of
//! every error, all validation of a run's input, the relaxation/production
//! driver with progress, stop and checkpoint callbacks ([`Monitor`]), and
//! the output files: summary.json, CSV tables, final.xyz, state.json (a
//! checksummed JSON envelope), checkpoint.bin (a checksummed binary
//! file; the checkpoint.json of earlier versions is still read), and the
//! files production appends to (the trajectory, `run.until`'s until.csv).
//!
//! Guarantees: a scene is resolved and validated once, in [`load`] (or
//! [`validate`] for one already typed), by the engine's `Scene::resolve`,
//! and the `ResolvedScene` it makes is the value the run builds from; a
//! library user gets exactly the cli's checks; bad input is an
//! [`InputError`] naming its key as data; every decision that shapes a trajectory is made at an exact event count
//! or time, so a run continued from a checkpoint is bit for bit the run
//! that was never stopped; files are written atomically, and the large ones
//! (checkpoint, state, final.xyz) streamed, so that writing them costs no
//! memory in proportion to N beyond one copy of the disks.
//!
//! Never: parses command lines, installs signal handlers, prints (notes go
//! to the [`Monitor`]), or plans sweeps (edisks-study does).
//!
//! ```no_run
//! use edisks_run::{Options, Outcome, Silent};
//! let loaded = edisks_run::load("scenes/ihshg.toml".as_ref(), &["gravity.lambda=250".into()])?;
//! let outcome = edisks_run::run_new(loaded, "runs/lambda-250".as_ref(), &Options::default(), &mut Silent)?;
//! if let Outcome::Complete(done) = outcome {
//!     println!("mu = {:?}", done.summary.mu);
//! }
//! # Ok::<(), edisks_run::RunError>(())
//! ```

mod append;
mod checksum;
pub mod ckfile;
pub mod configuration;
pub mod csv;
mod driver;
pub mod envelope;
mod error;
mod locate;
mod monitor;
pub mod outdir;
mod overrides;
pub mod run_file;
mod scene_file;
pub mod summary;
pub mod trajectory;
pub mod until_log;
pub mod xyz;

#[cfg(test)]
mod fuzz_tests;

pub use driver::{Finished, Options, Outcome, resume, run_idempotent, run_new};
pub use error::{InputError, Result, RunError, input, input_at};
pub use locate::Source;
pub use monitor::{Monitor, Silent, Status, StopRequest};
pub use overrides::Override;
pub use run_file::Phase;
pub use scene_file::{LoadedScene, OutputSpec, SceneFile, load, validate};
pub use trajectory::{TrajectoryFormat, TrajectorySpec};

//! Studies of edisks runs as a library: what `edisks sweep`, `report`,
//! `plot` and `pack` know, for any program.
//!
//! Owns sweep files and their plans (points, seeds, replicas), the manifest
//! that records a sweep, merging finished points into sweep.csv, the phase
//! classification, the paper's numbers ([`paper`], and nowhere else), the
//! names of the scalars it reads ([`keys`], typed), the
//! reproduction report and its figures, and packing a study for a commit.
//!
//! Guarantees: a plan is a pure function of the sweep file and the base
//! seed (the same points, names and seeds on every machine); the report
//! and the figures are functions of the points' files only, so a packed
//! study reports what the sweep folder reports.
//!
//! Never: runs the engine or spawns processes (a sweep's points are runs of
//! edisks-run, started by the cli or by the caller), or reads anything but
//! the files runs write.

pub mod error;
pub mod feedback;
pub mod format;
pub mod keys;
pub mod lg_signals;
pub mod manifest;
pub mod markdown;
pub mod merge;
pub mod pack;
pub mod paper;
pub mod phases;
pub mod plot;
pub mod points_data;
pub mod report;
pub mod segmented_spectrum;
pub mod sweep_plan;
pub mod sweep_spec;
pub mod table;

pub use error::{InputError, Result, StudyError, input};

//! DIR/checkpoint.json (a run that can be continued) and DIR/state.json (a
//! system state that a new scene can start from), both in the checksummed
//! envelope.

use std::path::Path;

use edisks_engine::{Checkpoint, Counters, Ledger};
use edisks_observables::Observables;
use serde::{Deserialize, Serialize};

use crate::envelope::{self, decode, decode_value, encode};
use crate::error::{Result, input};
use crate::scene_file::SceneFile;
use crate::trajectory::TrajectoryMark;

/// Format tag of DIR/checkpoint.json.
pub const RUN_FORMAT: &str = "edisks-run-checkpoint";
/// Format tag of DIR/state.json.
pub const STATE_FORMAT: &str = "edisks-state";

/// The phase a run is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Relaxation: nothing is measured.
    Relax,
    /// Production: observables are fed.
    Production,
    /// Finished.
    Done,
}

impl Phase {
    /// The name shown in progress and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Relax => "relax",
            Phase::Production => "production",
            Phase::Done => "done",
        }
    }
}

/// What ended the production of a run with `run.until`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StoppedBy {
    /// Every named estimate reached its error on a plateau.
    Accuracy,
    /// The maximum length (`run.production_*`) came first.
    Length,
}

/// The system's counters at an instant (the start of production).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mark {
    /// Absolute simulated time.
    pub time: f64,
    /// Event counts since the start of the run.
    pub counters: Counters,
    /// Ledgers since the start of the run.
    pub ledger: Ledger,
}

/// Everything a run needs to continue where it stood.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunState {
    /// Version of the program that wrote it.
    pub program_version: String,
    /// The scene file's path as given when the run started.
    pub scene_path: String,
    /// The overrides given then (already applied to `scene`).
    pub overrides: Vec<String>,
    /// The scene as run.
    pub scene: SceneFile,
    /// The phase.
    pub phase: Phase,
    /// Counters at the start of production (once it has started).
    pub production_start: Option<Mark>,
    /// Wall-clock seconds spent so far, over all sessions of the run.
    pub wall_seconds: f64,
    /// Of which in production.
    pub production_wall_seconds: f64,
    /// Checkpoint interval in wall seconds (None: only at the end).
    pub checkpoint_seconds: Option<f64>,
    /// The engine's exact state.
    pub engine: Checkpoint,
    /// The measurements so far.
    pub observables: Observables,
    /// What ended production, once it has ended (only with `run.until`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<StoppedBy>,
    /// How far the trajectory had got (absent without one, or before
    /// production).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectoryMark>,
}

/// The bytes of a run checkpoint.
pub fn encode_run(state: &RunState) -> Result<Vec<u8>> {
    encode(RUN_FORMAT, state)
}

/// Reads and verifies DIR/checkpoint.json.
pub fn read_run(path: &Path) -> Result<RunState> {
    let bytes = read(path)?;
    decode(&bytes, &path.display().to_string(), RUN_FORMAT)
}

/// The bytes of a state file.
pub fn encode_state(ck: &Checkpoint) -> Result<Vec<u8>> {
    encode(STATE_FORMAT, ck)
}

/// Reads a state file to start from: a state.json, or the engine state
/// inside a run's checkpoint.json.
pub fn read_state(path: &Path, label: &str) -> Result<Checkpoint> {
    let bytes = read(path).map_err(|e| input(format!("{label}: {e:#}")))?;
    let shown = format!("{label} ({})", path.display());
    let (format, mut payload) = decode_value(&bytes, &shown, &[STATE_FORMAT, RUN_FORMAT])?;
    if format == RUN_FORMAT {
        payload = payload
            .get_mut("engine")
            .map(serde_json::Value::take)
            .unwrap_or_default();
    }
    serde_json::from_value(payload).map_err(|e| {
        input(format!(
            "{shown}: not an edisks state ({e}); refusing to use it"
        ))
    })
}

fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| input(format!("cannot read {}: {e}", path.display())))
}

/// Writes `bytes` to `path` atomically.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    envelope::write_atomic(path, bytes)
}

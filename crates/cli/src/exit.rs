//! Exit statuses, and which one an error deserves.
//!
//! Everything that fails in the cli is an `anyhow::Error`; a library error
//! inside it that says it is the input's fault (edisks-run's `RunError`,
//! edisks-study's `StudyError`) means the user gave something we refuse
//! (exit 2); anything else is a runtime failure (exit 1).

use edisks_run::RunError;
use edisks_study::StudyError;

/// The run finished (or there was nothing to do).
pub const EXIT_OK: u8 = 0;
/// A runtime failure: engine integrity error, inelastic collapse, I/O.
pub const EXIT_RUNTIME: u8 = 1;
/// Bad input: scene, overrides, state or checkpoint file, output folder.
pub const EXIT_INPUT: u8 = 2;
/// Stopped by SIGINT after writing a checkpoint (128 + 2, as shells do).
pub const EXIT_SIGINT: u8 = 130;
/// Stopped by SIGTERM after writing a checkpoint (128 + 15).
pub const EXIT_SIGTERM: u8 = 143;

/// The exit status an error deserves.
pub fn exit_status(err: &anyhow::Error) -> u8 {
    let input = err.chain().any(|e| {
        e.downcast_ref::<RunError>().is_some_and(RunError::is_input)
            || e.downcast_ref::<StudyError>()
                .is_some_and(StudyError::is_input)
    });
    if input { EXIT_INPUT } else { EXIT_RUNTIME }
}

//! Exit statuses and the one error type that marks bad input.
//!
//! Everything that fails in the cli is an `anyhow::Error`; an [`InputError`]
//! inside it means the user gave something we refuse (exit 2), anything else
//! is a runtime failure (exit 1).

use std::fmt;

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

/// Bad input; the message names the file, the key and the line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// An [`InputError`] as an `anyhow::Error`.
pub fn input(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(message.into()))
}

/// The exit status an error deserves.
pub fn exit_status(err: &anyhow::Error) -> u8 {
    if err
        .chain()
        .any(|e| e.downcast_ref::<InputError>().is_some())
    {
        EXIT_INPUT
    } else {
        EXIT_RUNTIME
    }
}

//! The run's typed errors: bad input (the user's to fix) apart from
//! failures of the run itself, each carrying what it is about as data.

use std::path::PathBuf;

use edisks_engine::EngineError;

/// Bad input; the message names the file, the key and the line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct InputError {
    /// The dotted scene key at fault, when one is (e.g. `box.width`).
    pub key: Option<String>,
    /// The whole message, location first.
    pub message: String,
}

impl InputError {
    /// Bad input about no particular key.
    pub fn new(message: impl Into<String>) -> Self {
        InputError {
            key: None,
            message: message.into(),
        }
    }

    /// Bad input about `key`.
    pub fn at_key(key: &str, message: impl Into<String>) -> Self {
        InputError {
            key: Some(key.to_string()),
            message: message.into(),
        }
    }
}

/// Anything that stops a run, a load or a write.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The user gave something we refuse.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The engine stopped during a phase (collapse, integrity failure).
    #[error("{error} (in the {phase} phase; the last checkpoint, if any, is in {})", .dir.display())]
    Failed {
        /// What the engine reported.
        error: EngineError,
        /// The phase it stopped in.
        phase: &'static str,
        /// The run's folder.
        dir: PathBuf,
    },
    /// The engine refused to build or restore a system.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// Reading, writing or renaming a file failed.
    #[error("{what}")]
    Io {
        /// What was being done, e.g. `writing runs/x/summary.json`.
        what: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// JSON that could not be written or read back.
    #[error("{what}")]
    Json {
        /// What was being done.
        what: String,
        /// The cause.
        #[source]
        source: serde_json::Error,
    },
    /// JSON that could not be written, as serde_json says.
    #[error(transparent)]
    Serde(#[from] serde_json::Error),
}

impl RunError {
    /// Whether the fault is the input's (exit status 2) rather than the
    /// run's (exit status 1).
    pub fn is_input(&self) -> bool {
        matches!(self, RunError::Input(_))
    }

    /// The input error, if this is one.
    pub fn as_input(&self) -> Option<&InputError> {
        match self {
            RunError::Input(e) => Some(e),
            _ => None,
        }
    }

    /// An I/O failure while doing `what`.
    pub fn io(what: impl Into<String>, source: std::io::Error) -> Self {
        RunError::Io {
            what: what.into(),
            source,
        }
    }
}

/// Bad input about no particular key, as a [`RunError`].
pub fn input(message: impl Into<String>) -> RunError {
    RunError::Input(InputError::new(message))
}

/// Bad input about `key`, as a [`RunError`].
pub fn input_at(key: &str, message: impl Into<String>) -> RunError {
    RunError::Input(InputError::at_key(key, message))
}

/// The result of everything in this crate.
pub type Result<T, E = RunError> = std::result::Result<T, E>;

//! The study's typed errors: bad input (a sweep file, a folder that is not
//! a sweep) apart from failures to read, write or draw.

pub use edisks_run::InputError;
use edisks_run::RunError;

/// Anything that stops planning, merging, reporting or drawing.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The user gave something we refuse.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A run-level failure (loading a scene, writing a file).
    #[error(transparent)]
    Run(#[from] RunError),
    /// Reading or writing a file failed.
    #[error("{what}")]
    Io {
        /// What was being done, e.g. `reading runs/x/manifest.json`.
        what: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A table or file that does not read as it should.
    #[error("{what}")]
    Data {
        /// What was being done, e.g. `parsing x.csv`.
        what: String,
        /// The cause, if another error.
        #[source]
        source: Option<Box<StudyError>>,
    },
    /// The plotting backend failed.
    #[error("drawing: {0}")]
    Draw(String),
    /// JSON that could not be written or read.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

impl StudyError {
    /// Whether the fault is the input's (exit status 2) rather than the
    /// program's (exit status 1).
    pub fn is_input(&self) -> bool {
        match self {
            StudyError::Input(_) => true,
            StudyError::Run(e) => e.is_input(),
            StudyError::Data {
                source: Some(e), ..
            } => e.is_input(),
            _ => false,
        }
    }

    /// An I/O failure while doing `what`.
    pub fn io(what: impl Into<String>, source: std::io::Error) -> Self {
        StudyError::Io {
            what: what.into(),
            source,
        }
    }

    /// Data that do not read, with no further cause.
    pub fn data(what: impl Into<String>) -> Self {
        StudyError::Data {
            what: what.into(),
            source: None,
        }
    }

    /// `self` as the cause of a failure while doing `what`.
    pub fn context(self, what: impl Into<String>) -> Self {
        StudyError::Data {
            what: what.into(),
            source: Some(Box::new(self)),
        }
    }
}

/// Bad input, as a [`StudyError`].
pub fn input(message: impl Into<String>) -> StudyError {
    StudyError::Input(InputError::new(message))
}

/// The result of everything in this crate.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;

//! The observables section's one error: a value out of its range, naming
//! its dotted key as data.

/// An invalid observables section.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObservablesError {
    /// A value outside its allowed range.
    #[error("{key} = {value} is out of range: allowed is {allowed}")]
    OutOfRange {
        /// Dotted key, e.g. `observables.vx_pdf.bins`.
        key: String,
        /// The value given.
        value: String,
        /// Allowed range in words.
        allowed: String,
    },
}

impl ObservablesError {
    /// The dotted key the error names (to point at its line).
    pub fn key(&self) -> &str {
        match self {
            ObservablesError::OutOfRange { key, .. } => key,
        }
    }

    /// An [`ObservablesError::OutOfRange`] at the full dotted `key`.
    pub(crate) fn out_of_range(
        key: String,
        value: impl std::fmt::Display,
        allowed: &str,
    ) -> ObservablesError {
        ObservablesError::OutOfRange {
            key,
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

//! The set of observables a scene asks for, as one engine observer.

use std::collections::BTreeMap;

use edisks_engine::{Observer, Snapshot, SystemInfo};
use serde::{Deserialize, Serialize};

use crate::{Estimate, Table};

/// The `[observables]` section of a scene. Unknown keys are errors.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservablesSpec {}

/// An invalid observables section.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObservablesError {
    /// A value outside its allowed range.
    #[error("{key} = {value} is out of range: allowed is {allowed}")]
    OutOfRange {
        /// Dotted key, e.g. `observables.pdf_bins`.
        key: String,
        /// The value given.
        value: String,
        /// Allowed range in words.
        allowed: String,
    },
}

/// Every requested measurement, fed by the engine.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Observables {}

impl Observables {
    /// The measurements `spec` asks for, for the system `info`.
    pub fn new(spec: &ObservablesSpec, info: &SystemInfo) -> Result<Self, ObservablesError> {
        let _ = (spec, info);
        Ok(Observables {})
    }

    /// Time-averaged scalars with errors, by name (e.g. `kinetic_energy_per_disk`).
    pub fn estimates(&self) -> BTreeMap<String, Estimate> {
        BTreeMap::new()
    }

    /// Every table of results (profiles, PDFs, correlations, patterns, spectra).
    pub fn tables(&self) -> Vec<Table> {
        Vec::new()
    }
}

impl Observer for Observables {
    const WANTS_EVENTS: bool = false;
    fn sample(&mut self, _snapshot: &Snapshot<'_>) {}
}

//! Results as plain data: named estimates and column tables.

use serde::{Deserialize, Serialize};

/// A time-averaged scalar with its block-average standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The mean.
    pub value: f64,
    /// Standard error of the mean (block averaging); NaN if unknown.
    pub error: f64,
}

/// A table of numbers with named columns, written by the CLI as CSV.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// File name, e.g. `profiles.csv`.
    pub name: String,
    /// Column headers.
    pub columns: Vec<String>,
    /// Rows, each as long as `columns`.
    pub rows: Vec<Vec<f64>>,
}

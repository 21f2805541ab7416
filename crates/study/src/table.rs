//! Reading the CSV tables the runs write (header line, numbers, `NaN`):
//! columns by name, everything as f64.

use crate::error::{Result, StudyError};
use std::path::Path;

/// A numeric table.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows; an unparsable cell is NaN.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`, or `path.gz` beside it (a packed study, see
    /// [`crate::pack`]).
    pub fn read(path: &Path) -> Result<Table> {
        let text = crate::pack::read_table_text(path)?;
        Table::parse(&text).map_err(|e| e.context(format!("parsing {}", path.display())))
    }

    /// Reads `path` if it exists.
    pub fn read_opt(path: &Path) -> Option<Table> {
        Table::read(path).ok()
    }

    /// Parses CSV text (no quoting: the runs write none).
    pub fn parse(text: &str) -> Result<Table> {
        let mut lines = text
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| StudyError::data("empty table"))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        Ok(Table { header, rows })
    }

    /// The index of column `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Column `name` (NaN where a row is short).
    pub fn col(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.index(name)?;
        Some(
            self.rows
                .iter()
                .map(|r| r.get(i).copied().unwrap_or(f64::NAN))
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_by_name() {
        let t = Table::parse("a,b\n1,2\n3,NaN\n").unwrap();
        assert_eq!(t.col("a").unwrap(), vec![1.0, 3.0]);
        assert!(t.col("b").unwrap()[1].is_nan());
        assert!(t.col("c").is_none());
    }
}

//! `--set key=value` overrides, applied to the parsed scene table before it
//! is deserialised, so that an override is checked exactly like a file key.

use toml::{Table, Value};

use crate::error::{Result, input};

/// One `--set dotted.key=value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Dotted key path, e.g. `gravity.lambda`.
    pub key: String,
    /// The value as typed.
    pub raw: String,
    /// The value as TOML.
    pub value: Value,
}

impl Override {
    /// Parses `key=value`. The value is read as a TOML value; a bare word
    /// that is not valid TOML (`specular`) becomes a string.
    pub fn parse(arg: &str) -> Result<Self> {
        let Some((key, raw)) = arg.split_once('=') else {
            return Err(input(format!(
                "--set {arg}: expected key=value, e.g. --set gravity.lambda=250"
            )));
        };
        let key = key.trim();
        let raw = raw.trim();
        if key.is_empty() || key.split('.').any(|part| part.trim().is_empty()) {
            return Err(input(format!(
                "--set {arg}: the key must be a dotted path such as run.seed"
            )));
        }
        let value = parse_value(raw);
        Ok(Override {
            key: key.split('.').map(str::trim).collect::<Vec<_>>().join("."),
            raw: raw.to_string(),
            value,
        })
    }

    /// `key=raw`, as the user typed it (for messages and the summary).
    pub fn display(&self) -> String {
        format!("{}={}", self.key, self.raw)
    }

    /// True if this override set `key` or a table containing it.
    pub fn covers(&self, key: &str) -> bool {
        key == self.key
            || key
                .strip_prefix(self.key.as_str())
                .is_some_and(|rest| rest.starts_with('.'))
    }

    /// True if this override sets something inside the table `table`.
    pub fn covers_inside(&self, table: &str) -> bool {
        self.key
            .strip_prefix(table)
            .is_some_and(|rest| rest.starts_with('.'))
    }

    /// Sets the value in `table`, creating intermediate tables.
    pub fn apply(&self, table: &mut Table) -> Result<()> {
        let parts: Vec<&str> = self.key.split('.').collect();
        let (last, path) = parts.split_last().expect("a key has at least one part");
        let mut here = table;
        for (depth, part) in path.iter().enumerate() {
            let entry = here
                .entry(part.to_string())
                .or_insert_with(|| Value::Table(Table::new()));
            here = match entry {
                Value::Table(t) => t,
                other => {
                    return Err(input(format!(
                        "--set {}: {} is a {}, not a table",
                        self.display(),
                        parts[..=depth].join("."),
                        other.type_str()
                    )));
                }
            };
        }
        here.insert(last.to_string(), self.value.clone());
        Ok(())
    }
}

fn parse_value(raw: &str) -> Value {
    let doc = format!("v = {raw}");
    match toml::from_str::<Table>(&doc) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| Value::String(raw.to_string())),
        Err(_) => Value::String(raw.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_toml_and_bare_words_strings() {
        assert_eq!(
            Override::parse("gravity.lambda=181.8").unwrap().value,
            Value::Float(181.8)
        );
        assert_eq!(
            Override::parse("run.seed=3").unwrap().value,
            Value::Integer(3)
        );
        assert_eq!(
            Override::parse("box.floor.rule=specular").unwrap().value,
            Value::String("specular".into())
        );
        assert_eq!(
            Override::parse("a.b=\"x y\"").unwrap().value,
            Value::String("x y".into())
        );
        assert!(Override::parse("novalue").is_err());
        assert!(Override::parse("a..b=1").is_err());
    }

    #[test]
    fn apply_creates_tables_and_refuses_scalars_as_tables() {
        let mut t = Table::new();
        Override::parse("box.floor.rule=specular")
            .unwrap()
            .apply(&mut t)
            .unwrap();
        assert_eq!(t["box"]["floor"]["rule"].as_str(), Some("specular"));
        let err = Override::parse("box.floor.rule.x=1")
            .unwrap()
            .apply(&mut t)
            .unwrap_err();
        assert!(err.to_string().contains("box.floor.rule is a string"));
    }

    #[test]
    fn covers_is_by_path_component() {
        let o = Override::parse("box.floor=1").unwrap();
        assert!(o.covers("box.floor"));
        assert!(o.covers("box.floor.rule"));
        assert!(!o.covers("box.floors"));
        assert!(!o.covers("box"));
    }
}

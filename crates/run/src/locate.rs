//! Pointing at the line of a dotted key in the scene file.
//!
//! Validation happens on typed structs that have forgotten where their
//! values came from, so errors name a dotted key (`collisions.restitution`)
//! and this module finds its line in the source text from the spans of a
//! re-parse (only ever on an error path).

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The text of a scene file and the name to call it by in messages.
#[derive(Clone, Debug)]
pub struct Source {
    /// The path as the user gave it (`scenes/x.toml`).
    pub label: String,
    /// The file's text.
    pub text: String,
}

impl Source {
    /// 1-based line of the deepest prefix of `key` that the file defines
    /// (the key itself, else its table's header), or None if not even the
    /// first part is in the file.
    pub fn line_of(&self, key: &str) -> Option<usize> {
        let doc = DeTable::parse(&self.text).ok()?;
        let mut table: &DeTable<'_> = doc.get_ref();
        let mut found = None;
        for part in key.split('.') {
            let Some((k, v)) = table.iter().find(|(k, _)| k.get_ref() == part) else {
                break;
            };
            found = Some(span_start(k));
            match v.get_ref() {
                DeValue::Table(t) => table = t,
                _ => break,
            }
        }
        found.map(|offset| self.line_at(offset))
    }

    /// True if the file itself sets `key` (the exact dotted path).
    pub fn defines(&self, key: &str) -> bool {
        let Ok(doc) = DeTable::parse(&self.text) else {
            return false;
        };
        let mut table: &DeTable<'_> = doc.get_ref();
        let mut parts = key.split('.').peekable();
        while let Some(part) = parts.next() {
            let Some((_, v)) = table.iter().find(|(k, _)| k.get_ref() == part) else {
                return false;
            };
            if parts.peek().is_none() {
                return true;
            }
            match v.get_ref() {
                DeValue::Table(t) => table = t,
                _ => return false,
            }
        }
        false
    }

    /// 1-based line containing byte `offset`.
    pub fn line_at(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    /// `label:line` for `key`, or just the label.
    pub fn at(&self, key: &str) -> String {
        match self.line_of(key) {
            Some(line) => format!("{}:{line}", self.label),
            None => self.label.clone(),
        }
    }
}

fn span_start<T>(s: &Spanned<T>) -> usize {
    s.span().start
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(text: &str) -> Source {
        Source {
            label: "x.toml".into(),
            text: text.into(),
        }
    }

    #[test]
    fn finds_keys_under_headers_dotted_keys_and_inline_tables() {
        let s = src(
            "# comment\n[box]\nwidth = 200\nfloor.rule = \"thermal\"\n\n[collisions]\nrestitution = 1.5\n[run]\nx = { y = 1 }\n",
        );
        assert_eq!(s.line_of("collisions.restitution"), Some(7));
        assert_eq!(s.line_of("box.width"), Some(3));
        assert_eq!(s.line_of("box.floor.rule"), Some(4));
        assert_eq!(s.line_of("run.x.y"), Some(9));
        // Missing key: its table's header.
        assert_eq!(s.line_of("collisions.tc"), Some(6));
        assert_eq!(s.line_of("gravity.lambda"), None);
        assert_eq!(s.at("box.n"), "x.toml:2");
        assert!(s.defines("box.floor.rule") && s.defines("box.floor"));
        assert!(!s.defines("box.floor.temperature") && !s.defines("run.x.z"));
    }
}

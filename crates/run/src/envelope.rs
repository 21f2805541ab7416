//! The checksummed JSON envelope of checkpoint and state files, and atomic
//! writes.
//!
//! `{"format": TAG, "version": 1, "checksum": "fnv1a64:…", "payload": {…}}`.
//! The checksum is over the payload's canonical JSON: compact, keys sorted
//! (serde_json's `Value` map). Reading re-canonicalises the parsed payload;
//! with `float_roundtrip` every number comes back as the same bits and
//! prints the same, so any change in the file changes the checksum.

use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::checksum::{Fnv1a64, fnv1a64};
use crate::error::{Result, RunError, input};

/// Version of the envelope and of the payloads the cli defines.
pub const VERSION: u32 = 1;

fn checksum_of(canonical: &str) -> String {
    checksum_text(fnv1a64(canonical.as_bytes()))
}

fn checksum_text(sum: u64) -> String {
    format!("fnv1a64:{sum:016x}")
}

/// A writer that checksums what passes through it.
struct Hashing<W> {
    inner: W,
    hash: Fnv1a64,
}

impl<W: Write> Write for Hashing<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hash.update(&buf[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

/// Streams the envelope of a payload into `file`, byte for byte what
/// [`encode`] gives, without holding it: `payload` must write the canonical
/// JSON (compact, keys sorted), which is checksummed on its way; the
/// checksum, of fixed width, is then patched into the head.
pub fn write_streamed(
    file: &mut File,
    format: &str,
    payload: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let placeholder = checksum_text(0);
    let head = serde_json::json!({ "format": format, "version": VERSION, "checksum": placeholder });
    let head = serde_json::to_string(&head)?;
    let at = head.find(&placeholder).unwrap_or_default() + "fnv1a64:".len();
    let mut w = BufWriter::with_capacity(1 << 20, &mut *file);
    w.write_all(&head.as_bytes()[..head.len() - 1])?;
    w.write_all(b",\"payload\":")?;
    let mut hashing = Hashing {
        inner: &mut w,
        hash: Fnv1a64::new(),
    };
    payload(&mut hashing)?;
    let sum = hashing.hash.finish();
    w.write_all(b"}\n")?;
    w.flush()?;
    drop(w);
    file.seek(SeekFrom::Start(at as u64))?;
    file.write_all(format!("{sum:016x}").as_bytes())?;
    file.seek(SeekFrom::End(0))?;
    Ok(())
}

/// The fast way to read a large envelope: parses `bytes` straight into `T`
/// (no `Value` tree, which costs ~10 times the file) and checks the
/// checksum over `T`'s canonical JSON as `canonical` writes it. `None` when
/// that does not verify (a corrupt file, or one whose payload is not in
/// this program's canonical form): [`decode`] then says why, or reads it.
pub fn decode_streamed<T: DeserializeOwned>(
    bytes: &[u8],
    format: &str,
    canonical: impl FnOnce(&T, &mut dyn Write) -> io::Result<()>,
) -> Option<T> {
    #[derive(Deserialize)]
    struct Doc<T> {
        format: String,
        version: u64,
        checksum: String,
        payload: T,
    }
    let doc: Doc<T> = serde_json::from_slice(bytes).ok()?;
    if doc.format != format || doc.version != u64::from(VERSION) {
        return None;
    }
    let mut sink = Hashing {
        inner: io::sink(),
        hash: Fnv1a64::new(),
    };
    canonical(&doc.payload, &mut sink).ok()?;
    (checksum_text(sink.hash.finish()) == doc.checksum).then_some(doc.payload)
}

/// The file's bytes for `payload` under the tag `format`. Also checks that
/// the payload reads back (a non-finite float becomes `null` in JSON and
/// would make the file unreadable): `Err` carries the reason.
pub fn encode<T: Serialize + DeserializeOwned>(format: &str, payload: &T) -> Result<Vec<u8>> {
    let value = serde_json::to_value(payload).map_err(|source| RunError::Json {
        what: "serialising the payload".into(),
        source,
    })?;
    let canonical = serde_json::to_string(&value)?;
    let checksum = checksum_of(&canonical);
    serde_json::from_value::<T>(value).map_err(|source| RunError::Json {
        what: "the state does not survive JSON (a non-finite number?)".into(),
        source,
    })?;
    let head = serde_json::json!({ "format": format, "version": VERSION, "checksum": checksum });
    let head = serde_json::to_string(&head)?;
    // `head` is `{...}`: splice the payload in as its last member.
    let mut out = String::with_capacity(canonical.len() + head.len() + 16);
    out.push_str(&head[..head.len() - 1]);
    out.push_str(",\"payload\":");
    out.push_str(&canonical);
    out.push_str("}\n");
    Ok(out.into_bytes())
}

/// Reads and verifies an envelope from `bytes` (named `label` in messages),
/// accepting any of `formats`; returns the tag and the payload.
pub fn decode_value(bytes: &[u8], label: &str, formats: &[&str]) -> Result<(String, Value)> {
    let refuse = |why: String| input(format!("{label}: {why}; refusing to use it"));
    let mut doc: serde_json::Map<String, Value> = serde_json::from_slice(bytes).map_err(|e| {
        refuse(format!(
            "not a readable edisks file (corrupt or truncated? {e})"
        ))
    })?;
    let format = match doc.get("format") {
        Some(Value::String(s)) => s.clone(),
        _ => return Err(refuse("no format tag: not an edisks file".into())),
    };
    if !formats.contains(&format.as_str()) {
        return Err(refuse(format!(
            "is a \"{format}\" file, expected {}",
            formats
                .iter()
                .map(|f| format!("\"{f}\""))
                .collect::<Vec<_>>()
                .join(" or ")
        )));
    }
    match doc.get("version").and_then(Value::as_u64) {
        Some(v) if v == u64::from(VERSION) => {}
        other => {
            return Err(refuse(format!(
                "format version {other:?} is not supported (this program reads version {VERSION})"
            )));
        }
    }
    let stored = match doc.get("checksum") {
        Some(Value::String(s)) => s.clone(),
        _ => return Err(refuse("no checksum".into())),
    };
    let payload = doc
        .remove("payload")
        .ok_or_else(|| refuse("no payload".into()))?;
    let actual = checksum_of(&serde_json::to_string(&payload)?);
    if actual != stored {
        return Err(refuse(format!(
            "checksum mismatch (stored {stored}, computed {actual}): the file is corrupt"
        )));
    }
    Ok((format, payload))
}

/// [`decode_value`] into a typed payload.
pub fn decode<T: DeserializeOwned>(bytes: &[u8], label: &str, format: &str) -> Result<T> {
    let (_, payload) = decode_value(bytes, label, &[format])?;
    serde_json::from_value(payload).map_err(|e| {
        input(format!(
            "{label}: the checksum is right but the contents do not fit this program ({e}); refusing to use it"
        ))
    })
}

/// Writes `bytes` to `path` so that `path` is always either the old file or
/// the complete new one: `path.tmp`, flush, fsync, rename, fsync the folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |f| f.write_all(bytes))
}

/// [`write_atomic`] of what `body` streams into the new file (buffering is
/// `body`'s to choose), so that a large file is never held in memory. A
/// failed `body` leaves the old file and removes the partial new one.
pub fn write_atomic_with(
    path: &Path,
    body: impl FnOnce(&mut File) -> std::io::Result<()>,
) -> Result<()> {
    let tmp = tmp_path(path);
    let write = || -> std::io::Result<()> {
        let mut f = File::create(&tmp)?;
        if let Err(e) = body(&mut f) {
            drop(f);
            std::fs::remove_file(&tmp).ok();
            return Err(e);
        }
        f.flush()?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)?;
        if let Some(dir) = path.parent() {
            // Makes the rename itself durable; not all systems allow it.
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            if let Ok(d) = File::open(dir) {
                d.sync_all().ok();
            }
        }
        Ok(())
    };
    write().map_err(|e| RunError::io(format!("writing {}", path.display()), e))
}

/// `name.tmp` beside `path`.
pub fn tmp_path(path: &Path) -> std::path::PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, serde::Deserialize)]
    struct P {
        a: f64,
        b: Vec<u64>,
        c: String,
    }

    fn p() -> P {
        P {
            a: 0.1 + 0.2,
            b: vec![u64::MAX, 0, 7],
            c: "x".into(),
        }
    }

    #[test]
    fn round_trips_bit_for_bit() {
        let bytes = encode("t", &p()).unwrap();
        let back: P = decode(&bytes, "f", "t").unwrap();
        assert_eq!(back, p());
        assert_eq!(back.a.to_bits(), p().a.to_bits());
    }

    #[test]
    fn refuses_corrupt_truncated_and_foreign_files() {
        let bytes = encode("t", &p()).unwrap();
        let text = String::from_utf8(bytes.clone()).unwrap();
        let corrupt = text.replace("\"x\"", "\"y\"");
        let e = decode::<P>(corrupt.as_bytes(), "f", "t").unwrap_err();
        assert!(e.to_string().contains("checksum mismatch"), "{e}");
        let e = decode::<P>(&bytes[..bytes.len() / 2], "f", "t").unwrap_err();
        assert!(e.to_string().contains("corrupt or truncated"), "{e}");
        let e = decode::<P>(&bytes, "f", "u").unwrap_err();
        assert!(e.to_string().contains("expected \"u\""), "{e}");
        for e in [corrupt.as_bytes(), &bytes[..10]] {
            let err = decode::<P>(e, "f", "t").unwrap_err();
            assert!(err.is_input(), "{err}");
        }
    }

    #[test]
    fn a_non_finite_number_is_caught_when_writing() {
        let mut bad = p();
        bad.a = f64::NAN;
        assert!(encode("t", &bad).is_err());
    }
}

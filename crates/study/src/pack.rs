//! `edisks pack SWEEP DEST`: what a report needs of a sweep, small enough to
//! commit. A clean clone holds no runs, and a study at the paper's length
//! takes sessions; its finished points are packed and committed as they
//! come, and `edisks report DEST` reads the packed folder as it reads the
//! sweep (tables as `.csv` or `.csv.gz`).
//!
//! Per finished point: summary.json and every CSV table; a table larger
//! than [`COMPRESS_ABOVE`] is gzip-compressed (the bytes inside are the
//! run's, unchanged). A table still larger than the limit once compressed
//! (the surface pattern and its spectrum, 5120 samples of 200 columns) is
//! kept only at the values given by `--full-at` (the paper's figure
//! panels) or where a `--keep` rule names it (`NAME`, or `NAME@v1,v2`: at
//! those values of the swept parameter only, replica 0, and in a grid at
//! the points where any parameter has one of them, or `NAME@KEY=v1,v2`
//! where parameter KEY has; `*` in NAME matches any text), and listed in
//! DEST/pack.json elsewhere: the summary
//! keeps its scalars. Never copied: checkpoints, state files and snapshots
//! (`final.xyz`), which a report does not read. Points not finished are
//! left out; packing again adds the points finished since, and a point
//! already packed is left as it is.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use edisks_run::envelope::write_atomic;

use crate::error::{Result, StudyError, input};
use crate::manifest::Manifest;
use crate::sweep_plan::same;
use crate::sweep_spec::SweepValue;

/// Tables above this many bytes are compressed.
pub const COMPRESS_ABOVE: u64 = 64 * 1024;

/// What to pack.
#[derive(Clone, Debug)]
pub struct PackOptions {
    /// Compressed tables above this many bytes are dropped, except at
    /// `full_at`.
    pub max_bytes: u64,
    /// Parameter values (as in the sweep: g for gravity.g) whose points
    /// keep every table.
    pub full_at: Vec<f64>,
    /// Rules for tables kept whatever their size: `NAME` at every point
    /// (e.g. the hole pattern, which the report reads again at every Λ),
    /// `NAME@v1,v2` at replica 0 of those values (the figures' panels).
    pub keep: Vec<String>,
}

/// Whether a rule of `keep` keeps `file` at the point whose values (one
/// per axis of the sweep, whose parameters are `params`) are `values`, of
/// replica `replica`. A rule's `@` list matches a point when one of its
/// values is the point's value of any parameter (of a grid: any of its
/// axes), or, as `@KEY=v1,v2`, of the parameter KEY (the full key, or its
/// last part: `lambda`).
fn kept(
    keep: &[String],
    file: &str,
    params: &[String],
    values: &[SweepValue],
    replica: u32,
) -> bool {
    keep.iter().any(|rule| {
        let (name, at) = match rule.split_once('@') {
            Some((n, v)) => (n, Some(v)),
            None => (rule.as_str(), None),
        };
        let matches = match name.split_once('*') {
            Some((pre, post)) => {
                file.len() >= pre.len() + post.len()
                    && file.starts_with(pre)
                    && file.ends_with(post)
            }
            None => file == name,
        };
        matches && at.is_none_or(|list| replica == 0 && at_values(list, params, values))
    })
}

/// Whether the list `v1,v2` (or `KEY=v1,v2`) names a value of the point.
fn at_values(list: &str, params: &[String], values: &[SweepValue]) -> bool {
    let (key, list) = match list.split_once('=') {
        Some((k, l)) => (Some(k.trim()), l),
        None => (None, list),
    };
    let wanted: Vec<SweepValue> = list
        .split(',')
        .map(str::trim)
        .filter(|v| !v.is_empty())
        .map(SweepValue::parse_item)
        .collect();
    params.iter().zip(values).any(|(p, v)| {
        key.is_none_or(|k| p == k || p.rsplit('.').next() == Some(k))
            && wanted.iter().any(|w| w.same(v))
    })
}

/// Whether a point of `values` is one of `full_at`: a number there equals
/// its value of some parameter (of a grid, of any axis).
fn full_at(full_at: &[f64], values: &[SweepValue]) -> bool {
    values
        .iter()
        .filter_map(SweepValue::as_f64)
        .any(|x| full_at.iter().any(|&v| same(v, x)))
}

/// DEST/pack.json: what was left out, by point, and when each point's
/// summary was written (a clone's files carry the time of the checkout,
/// and the report's elapsed time of the study is read from these).
#[derive(Debug, Default, Serialize)]
struct PackRecord {
    max_bytes: u64,
    full_at: Vec<f64>,
    dropped: Vec<Dropped>,
    finished_at: BTreeMap<String, f64>,
}

#[derive(Debug, Serialize)]
struct Dropped {
    point: String,
    file: String,
    compressed_bytes: u64,
}

/// Packs the finished points of the sweep in `sweep` into `dest`; returns
/// the result line.
pub fn pack(sweep: &Path, dest: &Path, opts: &PackOptions) -> Result<String> {
    let manifest = Manifest::read(sweep)?.ok_or_else(|| {
        input(format!(
            "{}: no manifest.json: not a sweep folder",
            sweep.display()
        ))
    })?;
    std::fs::create_dir_all(dest)
        .map_err(|e| StudyError::io(format!("creating {}", dest.display()), e))?;
    let mut record = PackRecord {
        max_bytes: opts.max_bytes,
        full_at: opts.full_at.clone(),
        dropped: Vec::new(),
        finished_at: finished_times(dest),
    };
    let params: Vec<String> = manifest
        .sweep
        .axes
        .iter()
        .map(|a| a.param.clone())
        .collect();
    let (mut packed, mut already, mut unfinished) = (0, 0, 0);
    for e in &manifest.points {
        let from = Manifest::point_dir(sweep, e);
        let to = Manifest::point_dir(dest, e);
        if !finished(&from) {
            unfinished += 1;
            continue;
        }
        if finished(&to) {
            already += 1;
            continue;
        }
        let values = e.point.value.values();
        let full = full_at(&opts.full_at, values);
        std::fs::create_dir_all(&to)
            .map_err(|e| StudyError::io(format!("creating {}", to.display()), e))?;
        for file in tables(&from)? {
            let src = from.join(&file);
            let bytes = std::fs::read(&src)
                .map_err(|e| StudyError::io(format!("reading {}", src.display()), e))?;
            if bytes.len() as u64 <= COMPRESS_ABOVE {
                write_atomic(&to.join(&file), &bytes)?;
                continue;
            }
            let gz = gzip(&bytes)?;
            let keep = full || kept(&opts.keep, &file, &params, values, e.point.replica);
            if gz.len() as u64 > opts.max_bytes && !keep {
                record.dropped.push(Dropped {
                    point: e.dir.clone(),
                    file,
                    compressed_bytes: gz.len() as u64,
                });
                continue;
            }
            write_atomic(&to.join(format!("{file}.gz")), &gz)?;
        }
        // The summary last: a packed point is complete once it is there.
        let from_summary = from.join("summary.json");
        let summary = std::fs::read(&from_summary)
            .map_err(|e| StudyError::io(format!("reading {}", from_summary.display()), e))?;
        write_atomic(&to.join("summary.json"), &summary)?;
        if let Some(t) = modified(&from.join("summary.json")) {
            record.finished_at.insert(e.dir.clone(), t);
        }
        packed += 1;
    }
    manifest.write(dest)?;
    let old: Vec<Dropped> = read_record(dest)
        .into_iter()
        .filter(|d| {
            !record
                .dropped
                .iter()
                .any(|n| n.point == d.point && n.file == d.file)
        })
        .collect();
    record.dropped.extend(old);
    record
        .dropped
        .sort_by(|a, b| (&a.point, &a.file).cmp(&(&b.point, &b.file)));
    let mut bytes = serde_json::to_vec_pretty(&record)?;
    bytes.push(b'\n');
    write_atomic(&dest.join("pack.json"), &bytes)?;
    Ok(format!(
        "edisks pack: {packed} point(s) packed into {}, {already} already there, {unfinished} not finished",
        dest.display()
    ))
}

/// Whether `dir` holds a finished run (or a packed one).
fn finished(dir: &Path) -> bool {
    std::fs::read(dir.join("summary.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .is_some_and(|s| s["complete"] == true)
}

/// The CSV tables of a run folder, by name.
fn tables(dir: &Path) -> Result<Vec<String>> {
    let mut out: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| StudyError::io(format!("reading {}", dir.display()), e))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    out.sort();
    Ok(out)
}

fn gzip(bytes: &[u8]) -> Result<Vec<u8>> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    let fail = |e| StudyError::io("compressing a table", e);
    enc.write_all(bytes).map_err(fail)?;
    enc.finish().map_err(fail)
}

/// Seconds since the Unix epoch at which `path` was last written.
fn modified(path: &Path) -> Option<f64> {
    let t = std::fs::metadata(path).ok()?.modified().ok()?;
    Some(t.duration_since(std::time::UNIX_EPOCH).ok()?.as_secs_f64())
}

/// When the summary of the run in `dir` (a point folder of a sweep or of a
/// packed sweep) was written: the packed record's time, else the file's.
pub fn summary_written(dir: &Path) -> Option<f64> {
    let point = dir.file_name()?.to_string_lossy().into_owned();
    let packed = dir.parent()?.parent()?;
    finished_times(packed)
        .get(&format!("points/{point}"))
        .copied()
        .or_else(|| modified(&dir.join("summary.json")))
}

/// The summary times an earlier pack recorded in `dest`.
fn finished_times(dest: &Path) -> BTreeMap<String, f64> {
    std::fs::read(dest.join("pack.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .and_then(|v| serde_json::from_value(v["finished_at"].clone()).ok())
        .unwrap_or_default()
}

/// The dropped files an earlier pack recorded.
fn read_record(dest: &Path) -> Vec<Dropped> {
    let Ok(bytes) = std::fs::read(dest.join("pack.json")) else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(&bytes) else {
        return Vec::new();
    };
    v["dropped"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|d| {
            Some(Dropped {
                point: d["point"].as_str()?.to_string(),
                file: d["file"].as_str()?.to_string(),
                compressed_bytes: d["compressed_bytes"].as_u64()?,
            })
        })
        .collect()
}

/// A table path as written, or its `.gz` beside it.
pub fn table_path(path: &Path) -> Option<PathBuf> {
    if path.is_file() {
        return Some(path.to_path_buf());
    }
    let mut gz = path.as_os_str().to_owned();
    gz.push(".gz");
    let gz = PathBuf::from(gz);
    gz.is_file().then_some(gz)
}

/// The text of a table at `path`, or of its `.gz` beside it.
pub fn read_table_text(path: &Path) -> Result<String> {
    let found = table_path(path)
        .ok_or_else(|| StudyError::data(format!("reading {}: not found", path.display())))?;
    let bytes = std::fs::read(&found)
        .map_err(|e| StudyError::io(format!("reading {}", found.display()), e))?;
    if found.extension().is_some_and(|e| e == "gz") {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut flate2::read::GzDecoder::new(&bytes[..]), &mut text)
            .map_err(|e| StudyError::io(format!("decompressing {}", found.display()), e))?;
        Ok(text)
    } else {
        String::from_utf8(bytes).map_err(|e| StudyError::Data {
            what: format!("reading {}", found.display()),
            source: Some(Box::new(StudyError::data(e.to_string()))),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keep_rules_name_files_everywhere_or_at_values_of_replica_zero() {
        let keep = [
            "holes_pattern.csv".to_string(),
            "displacement_t*.csv@0.04,0.004".to_string(),
        ];
        let g = ["gravity.g".to_string()];
        let at = |x: f64| [SweepValue::Number(x)];
        assert!(kept(&keep, "holes_pattern.csv", &g, &at(0.01), 1));
        assert!(kept(&keep, "displacement_t100.csv", &g, &at(0.004), 0));
        assert!(
            !kept(&keep, "displacement_t100.csv", &g, &at(0.004), 1),
            "replica 0 only"
        );
        assert!(!kept(&keep, "displacement_t100.csv", &g, &at(0.01), 0));
        assert!(!kept(&keep, "surface_pattern.csv", &g, &at(0.04), 0));
        assert!(!kept(&keep, "displacement_t.cs", &g, &at(0.04), 0));
    }

    #[test]
    fn keep_rules_and_full_at_match_grid_points_by_any_or_a_named_axis() {
        let params = ["box.floor.rule".to_string(), "gravity.lambda".to_string()];
        let point = |rule: &str, lambda: f64| {
            [
                SweepValue::Text(rule.to_string()),
                SweepValue::Number(lambda),
            ]
        };
        let any = ["s.csv@250".to_string()];
        assert!(kept(&any, "s.csv", &params, &point("thermal", 250.0), 0));
        assert!(!kept(&any, "s.csv", &params, &point("thermal", 25.0), 0));
        let text = ["s.csv@specular".to_string()];
        assert!(kept(&text, "s.csv", &params, &point("specular", 25.0), 0));
        assert!(!kept(&text, "s.csv", &params, &point("thermal", 25.0), 0));
        // By key, full or its last part; another axis's value does not match.
        for rule in ["s.csv@lambda=25,250", "s.csv@gravity.lambda=25,250"] {
            let keep = [rule.to_string()];
            assert!(kept(&keep, "s.csv", &params, &point("thermal", 25.0), 0));
            assert!(!kept(&keep, "s.csv", &params, &point("thermal", 50.0), 0));
        }
        let wrong_axis = ["s.csv@rule=250".to_string()];
        assert!(!kept(
            &wrong_axis,
            "s.csv",
            &params,
            &point("thermal", 250.0),
            0
        ));
        assert!(full_at(&[250.0], &point("thermal", 250.0)));
        assert!(!full_at(&[250.0], &point("thermal", 25.0)));
        assert!(!full_at(&[], &point("thermal", 25.0)));
    }

    #[test]
    fn a_compressed_table_reads_back_as_the_same_text() {
        let dir = std::env::temp_dir().join(format!("edisks-pack-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text: String = (0..5000)
            .map(|i| format!("{i},{}\n", i as f64 * 0.1))
            .collect();
        std::fs::write(dir.join("t.csv.gz"), gzip(text.as_bytes()).unwrap()).unwrap();
        assert_eq!(read_table_text(&dir.join("t.csv")).unwrap(), text);
        std::fs::write(dir.join("u.csv"), "a\n1\n").unwrap();
        assert_eq!(read_table_text(&dir.join("u.csv")).unwrap(), "a\n1\n");
        assert!(read_table_text(&dir.join("v.csv")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! What a sweep is: a base scene, one parameter, its values, replicas and
//! overrides, from the command line or from a sweep file
//! (`scenes/sweeps/*.toml`, a `[sweep]` table; see paper-main.toml).

use std::path::{Path, PathBuf};

use crate::error::{Result, StudyError, input};
use serde::{Deserialize, Serialize};

/// Overrides that apply only to the points with some of the values
/// (e.g. the surface measurement only in the condensed phase).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Extra {
    /// The parameter values it applies to.
    pub values: Vec<f64>,
    /// `key=value` overrides, as with `--set`.
    #[serde(default)]
    pub set: Vec<String>,
    /// At least this many replicas of these values (the sweep's own
    /// `replicas` elsewhere): more repeats where the phases change.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replicas: Option<u32>,
}

/// A sweep file's `[sweep]` table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepTable {
    scene: PathBuf,
    param: String,
    #[serde(default)]
    values: Vec<f64>,
    #[serde(default)]
    range: Option<String>,
    #[serde(default = "one")]
    replicas: u32,
    #[serde(default)]
    set: Vec<String>,
    #[serde(default)]
    extra: Vec<Extra>,
    #[serde(default)]
    out: Option<PathBuf>,
    #[serde(default)]
    checkpoint_seconds: Option<f64>,
}

fn one() -> u32 {
    1
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    sweep: SweepTable,
}

/// A sweep, resolved: paths as the sweep's working folder sees them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The sweep file, if there was one.
    pub sweep_file: Option<PathBuf>,
    /// The base scene file.
    pub scene: PathBuf,
    /// The dotted key swept, e.g. `gravity.lambda`.
    pub param: String,
    /// Its values, in the order given.
    pub values: Vec<f64>,
    /// Independent replicas per value.
    pub replicas: u32,
    /// Overrides applied to every point (before the parameter and the seed).
    pub sets: Vec<String>,
    /// Overrides for some values only.
    pub extra: Vec<Extra>,
    /// Output folder.
    pub out: PathBuf,
    /// Checkpoint interval of each point (wall seconds).
    pub checkpoint_seconds: f64,
}

/// What the command line gave (each may be absent when a sweep file is used).
#[derive(Clone, Debug, Default)]
pub struct CliSweep {
    /// SCENE or sweep file.
    pub file: PathBuf,
    /// --param.
    pub param: Option<String>,
    /// --values a,b,c.
    pub values: Option<String>,
    /// --range start:stop:step.
    pub range: Option<String>,
    /// --replicas.
    pub replicas: Option<u32>,
    /// --out.
    pub out: Option<PathBuf>,
    /// --set (appended after the file's).
    pub sets: Vec<String>,
    /// --checkpoint-seconds.
    pub checkpoint_seconds: Option<f64>,
}

/// Default checkpoint interval of a sweep point: a killed point loses at
/// most this much work.
pub const DEFAULT_CHECKPOINT_SECONDS: f64 = 60.0;

/// True if `path` is a sweep file (has a top-level `[sweep]` table).
pub fn is_sweep_file(path: &Path) -> Result<bool> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("{}: cannot read: {e}", path.display())))?;
    let table: toml::Table = text
        .parse()
        .map_err(|e| input(format!("{}: {e}", path.display())))?;
    Ok(table.get("sweep").is_some_and(toml::Value::is_table))
}

/// Resolves the sweep from the command line (and the sweep file it names).
pub fn resolve(cli: &CliSweep) -> Result<SweepSpec> {
    let mut spec = if is_sweep_file(&cli.file)? {
        from_file(&cli.file)?
    } else {
        SweepSpec {
            sweep_file: None,
            scene: cli.file.clone(),
            param: String::new(),
            values: Vec::new(),
            replicas: 1,
            sets: Vec::new(),
            extra: Vec::new(),
            out: PathBuf::new(),
            checkpoint_seconds: DEFAULT_CHECKPOINT_SECONDS,
        }
    };
    if let Some(p) = &cli.param {
        spec.param = p.trim().to_string();
    }
    if let Some(v) = &cli.values {
        spec.values = parse_list(v)?;
    }
    if let Some(r) = &cli.range {
        spec.values = parse_range(r)?;
    }
    if let Some(k) = cli.replicas {
        spec.replicas = k;
    }
    if let Some(c) = cli.checkpoint_seconds {
        spec.checkpoint_seconds = c;
    }
    spec.sets.extend(cli.sets.iter().cloned());
    if let Some(o) = &cli.out {
        spec.out = o.clone();
    }
    if spec.out.as_os_str().is_empty() {
        let stem = cli.file.file_stem().unwrap_or_default();
        spec.out = PathBuf::from("runs").join(stem);
    }
    check(&spec)?;
    Ok(spec)
}

fn check(spec: &SweepSpec) -> Result<()> {
    if spec.param.is_empty() {
        return Err(input(
            "sweep: no parameter: give --param KEY (e.g. gravity.lambda) or a sweep file",
        ));
    }
    if spec.values.is_empty() {
        return Err(input(format!(
            "sweep: no values for {}: give --values a,b,c or --range start:stop:step",
            spec.param
        )));
    }
    if let Some(v) = spec.values.iter().find(|v| !v.is_finite()) {
        return Err(input(format!("sweep: value {v} is not a finite number")));
    }
    if spec.replicas == 0 || spec.replicas > 1000 {
        return Err(input(format!(
            "sweep: replicas = {} is out of range: allowed is 1 to 1000",
            spec.replicas
        )));
    }
    if let Some(r) = spec
        .extra
        .iter()
        .filter_map(|e| e.replicas)
        .find(|&r| r == 0 || r > 1000)
    {
        return Err(input(format!(
            "sweep: extra replicas = {r} is out of range: allowed is 1 to 1000"
        )));
    }
    if !(spec.checkpoint_seconds.is_finite() && spec.checkpoint_seconds >= 0.0) {
        return Err(input(format!(
            "sweep: checkpoint_seconds = {} is out of range: allowed is a finite number >= 0",
            spec.checkpoint_seconds
        )));
    }
    if spec.param == "run.seed" {
        return Err(input(
            "sweep: run.seed is set per point by the sweep; use --replicas for independent runs",
        ));
    }
    Ok(())
}

fn from_file(path: &Path) -> Result<SweepSpec> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| StudyError::io(format!("reading {}", path.display()), e))?;
    let file: SweepFile =
        toml::from_str(&text).map_err(|e| input(format!("{}: {e}", path.display())))?;
    let t = file.sweep;
    // The scene is relative to the sweep file's folder.
    let folder = path.parent().unwrap_or(Path::new(""));
    let scene = if t.scene.is_absolute() {
        t.scene.clone()
    } else {
        folder.join(&t.scene)
    };
    let mut values = t.values.clone();
    if let Some(r) = &t.range {
        values.extend(parse_range(r)?);
    }
    Ok(SweepSpec {
        sweep_file: Some(path.to_path_buf()),
        scene: normalise(&scene),
        param: t.param.trim().to_string(),
        values,
        replicas: t.replicas,
        sets: t.set,
        extra: t.extra,
        out: t.out.unwrap_or_default(),
        checkpoint_seconds: t.checkpoint_seconds.unwrap_or(DEFAULT_CHECKPOINT_SECONDS),
    })
}

/// Drops `.` and folds `dir/..` so that paths in commands stay short.
fn normalise(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir
                if out
                    .components()
                    .next_back()
                    .is_some_and(|l| matches!(l, std::path::Component::Normal(_))) =>
            {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// `a,b,c`.
pub fn parse_list(s: &str) -> Result<Vec<f64>> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|_| input(format!("--values {s}: {p:?} is not a number")))
        })
        .collect()
}

/// `start:stop:step`, stop included when it falls on the grid (to 1e-9 of
/// a step); values are start + i step, not accumulated sums.
pub fn parse_range(s: &str) -> Result<Vec<f64>> {
    let bad = || {
        input(format!(
            "--range {s}: expected start:stop:step with step > 0"
        ))
    };
    let parts: Vec<f64> = s
        .split(':')
        .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_>>()?;
    let [start, stop, step] = parts[..] else {
        return Err(bad());
    };
    if !(start.is_finite() && stop.is_finite() && step.is_finite() && step > 0.0) {
        return Err(bad());
    }
    let n = ((stop - start) / step + 1e-9).floor();
    if !(0.0..=100_000.0).contains(&n) {
        return Err(input(format!(
            "--range {s}: gives {} values (allowed 1 to 100001)",
            n + 1.0
        )));
    }
    Ok((0..=n as u64).map(|i| start + i as f64 * step).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_the_stop_on_the_grid() {
        assert_eq!(parse_range("1:2:0.5").unwrap(), vec![1.0, 1.5, 2.0]);
        assert_eq!(parse_range("0:1:0.3").unwrap().len(), 4);
        assert_eq!(
            parse_range("0.1:0.3:0.1").unwrap().len(),
            3,
            "0.1 + 2 * 0.1 is a hair above 0.3"
        );
        assert!(parse_range("1:0:1").is_err());
        assert!(parse_range("1:2:0").is_err());
        assert!(parse_range("1:2").is_err());
    }

    #[test]
    fn lists_parse() {
        assert_eq!(parse_list("25, 100,250").unwrap(), vec![25.0, 100.0, 250.0]);
        assert!(parse_list("25,x").is_err());
    }

    #[test]
    fn paths_are_folded() {
        assert_eq!(
            normalise(Path::new("scenes/sweeps/../ihshg.toml")),
            PathBuf::from("scenes/ihshg.toml")
        );
        assert_eq!(normalise(Path::new("./a/./b")), PathBuf::from("a/b"));
    }
}

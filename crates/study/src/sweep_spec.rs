//! What a sweep is: a base scene, one parameter or a grid of several
//! (their Cartesian product), their values, replicas and overrides, from
//! the command line or from a sweep file (`scenes/sweeps/*.toml`, a
//! `[sweep]` table; see paper-main.toml).
//!
//! Values are TOML values: numbers, booleans or strings (e.g.
//! `box.floor.rule` = thermal, specular). A grid is written in a sweep file
//! as an array of axes, in the order their values nest (the first axis
//! outermost):
//!
//! ```toml
//! [sweep]
//! scene = "paper-base.toml"
//! grid = [
//!     { param = "gravity.g", values = [0.004, 0.002] },
//!     { param = "box.floor.rule", values = ["thermal", "specular"] },
//! ]
//! ```
//!
//! and on the command line as `--grid KEY=a,b,c` (repeatable; `--param KEY
//! --values LIST`, if also given, is the first axis).

use std::fmt;
use std::path::{Path, PathBuf};

use crate::error::{Result, StudyError, input};
use serde::{Deserialize, Serialize};

/// One value of a swept parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SweepValue {
    /// A number (integers too: an override writes it as a float, `25.0`,
    /// as sweeps always have).
    Number(f64),
    /// `true` or `false`.
    Bool(bool),
    /// A string, e.g. `specular`.
    Text(String),
}

impl SweepValue {
    /// The number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            SweepValue::Number(x) => Some(*x),
            _ => None,
        }
    }

    /// Equal values: numbers to 1e-12 relative ([`same`]),
    /// the rest exactly.
    pub fn same(&self, other: &SweepValue) -> bool {
        match (self, other) {
            (SweepValue::Number(a), SweepValue::Number(b)) => same(*a, *b),
            (a, b) => a == b,
        }
    }

    /// One item of a command-line list: a number if it reads as one,
    /// `true`/`false`, a TOML string in quotes (`"25"` is text), else the
    /// bare word as text.
    pub fn parse_item(s: &str) -> SweepValue {
        let s = s.trim();
        if let Ok(x) = s.parse::<f64>() {
            return SweepValue::Number(x);
        }
        match s {
            "true" => return SweepValue::Bool(true),
            "false" => return SweepValue::Bool(false),
            _ => {}
        }
        if s.len() >= 2
            && (s.starts_with('"') && s.ends_with('"') || s.starts_with('\'') && s.ends_with('\''))
        {
            return SweepValue::Text(s[1..s.len() - 1].to_string());
        }
        SweepValue::Text(s.to_string())
    }

    /// The value as an override's right-hand side, read back by `--set` as
    /// the same TOML type: numbers as the shortest exact decimal with a
    /// point (`25.0`), booleans bare, strings bare when `--set` reads the
    /// bare word as that string (`specular`), else TOML-quoted (`"true"`).
    pub fn override_text(&self) -> String {
        match self {
            SweepValue::Number(x) => value_text(*x),
            SweepValue::Bool(b) => b.to_string(),
            SweepValue::Text(t) => {
                let bare = edisks_run::Override::parse(&format!("k={t}"))
                    .is_ok_and(|o| o.value == toml::Value::String(t.clone()));
                if bare && !t.is_empty() && t.trim() == t && !t.starts_with(['"', '\'']) {
                    t.clone()
                } else {
                    toml::Value::String(t.clone()).to_string()
                }
            }
        }
    }

    /// The value in a folder name: numbers as in overrides, strings with
    /// every character but ASCII letters, digits and `.+_-` made `_` (at
    /// most 40 of them). Names stay unique by their index prefix.
    pub fn name_text(&self) -> String {
        match self {
            SweepValue::Number(x) => value_text(*x),
            SweepValue::Bool(b) => b.to_string(),
            SweepValue::Text(t) => {
                let s: String = t
                    .chars()
                    .take(40)
                    .map(|c| {
                        if c.is_ascii_alphanumeric() || ".+_-".contains(c) {
                            c
                        } else {
                            '_'
                        }
                    })
                    .collect();
                if s.is_empty() || s.chars().all(|c| c == '.') {
                    "_".to_string()
                } else {
                    s
                }
            }
        }
    }
}

impl fmt::Display for SweepValue {
    /// Numbers as Rust prints them (as sweep.csv always has), booleans and
    /// strings as they are.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepValue::Number(x) => write!(f, "{x}"),
            SweepValue::Bool(b) => write!(f, "{b}"),
            SweepValue::Text(t) => f.write_str(t),
        }
    }
}

/// One swept parameter and its values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The dotted key swept, e.g. `gravity.lambda`.
    pub param: String,
    /// Its values, in the order given.
    pub values: Vec<SweepValue>,
}

/// Overrides that apply only to the points with some of the values
/// (e.g. the surface measurement only in the condensed phase).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Extra {
    /// The parameter whose values these are: may be left out in a sweep of
    /// one parameter, must be given in a grid (the extra then applies to
    /// every point whose value of `param` is one of `values`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub param: Option<String>,
    /// The parameter values it applies to.
    pub values: Vec<SweepValue>,
    /// `key=value` overrides, as with `--set`.
    #[serde(default)]
    pub set: Vec<String>,
    /// At least this many replicas of these values (the sweep's own
    /// `replicas` elsewhere): more repeats where the phases change.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replicas: Option<u32>,
}

/// An axis as a sweep file writes it: values, or a range, or both.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisTable {
    param: String,
    #[serde(default)]
    values: Vec<SweepValue>,
    #[serde(default)]
    range: Option<String>,
}

/// A sweep file's `[sweep]` table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepTable {
    scene: PathBuf,
    #[serde(default)]
    param: String,
    #[serde(default)]
    values: Vec<SweepValue>,
    #[serde(default)]
    grid: Vec<AxisTable>,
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
///
/// In manifest.json a sweep of one parameter is recorded as `param` and
/// `values` (as before grids existed, so older manifests read and
/// re-write byte for byte), a grid as `grid`, a list of axes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "SpecRepr", into = "SpecRepr")]
pub struct SweepSpec {
    /// The sweep file, if there was one.
    pub sweep_file: Option<PathBuf>,
    /// The base scene file.
    pub scene: PathBuf,
    /// The swept parameters, the first outermost: one for a plain sweep,
    /// several for a grid (their Cartesian product).
    pub axes: Vec<Axis>,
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

impl SweepSpec {
    /// The one axis of a sweep that is not a grid.
    pub fn single(&self) -> Option<&Axis> {
        match self.axes.as_slice() {
            [a] => Some(a),
            _ => None,
        }
    }

    /// True for a sweep over more than one parameter.
    pub fn is_grid(&self) -> bool {
        self.axes.len() > 1
    }

    /// The parameters, joined by ` x ` (for messages and the report).
    pub fn params(&self) -> String {
        self.axes
            .iter()
            .map(|a| a.param.as_str())
            .collect::<Vec<_>>()
            .join(" x ")
    }

    /// The numeric values of a one-parameter sweep of numbers (what the
    /// paper's report reads), else None.
    pub fn numeric_values(&self) -> Option<Vec<f64>> {
        self.single()?
            .values
            .iter()
            .map(SweepValue::as_f64)
            .collect()
    }
}

/// The manifest's form of a [`SweepSpec`] (field order as it always was).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct SpecRepr {
    sweep_file: Option<PathBuf>,
    scene: PathBuf,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    param: String,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    values: Vec<SweepValue>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    grid: Vec<Axis>,
    replicas: u32,
    sets: Vec<String>,
    extra: Vec<Extra>,
    out: PathBuf,
    checkpoint_seconds: f64,
}

impl From<SpecRepr> for SweepSpec {
    fn from(r: SpecRepr) -> Self {
        let mut axes = Vec::new();
        if !r.param.is_empty() || !r.values.is_empty() {
            axes.push(Axis {
                param: r.param,
                values: r.values,
            });
        }
        axes.extend(r.grid);
        SweepSpec {
            sweep_file: r.sweep_file,
            scene: r.scene,
            axes,
            replicas: r.replicas,
            sets: r.sets,
            extra: r.extra,
            out: r.out,
            checkpoint_seconds: r.checkpoint_seconds,
        }
    }
}

impl From<SweepSpec> for SpecRepr {
    fn from(s: SweepSpec) -> Self {
        let (param, values, grid) = if s.axes.len() == 1 {
            let a = s.axes.into_iter().next().expect("one axis");
            (a.param, a.values, Vec::new())
        } else {
            (String::new(), Vec::new(), s.axes)
        };
        SpecRepr {
            sweep_file: s.sweep_file,
            scene: s.scene,
            param,
            values,
            grid,
            replicas: s.replicas,
            sets: s.sets,
            extra: s.extra,
            out: s.out,
            checkpoint_seconds: s.checkpoint_seconds,
        }
    }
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
    /// --grid KEY=LIST (repeatable): the axes of a grid.
    pub grid: Vec<String>,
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
            axes: Vec::new(),
            replicas: 1,
            sets: Vec::new(),
            extra: Vec::new(),
            out: PathBuf::new(),
            checkpoint_seconds: DEFAULT_CHECKPOINT_SECONDS,
        }
    };
    let one_axis = cli.param.is_some() || cli.values.is_some() || cli.range.is_some();
    if !cli.grid.is_empty() {
        // The command line's axes replace the file's.
        let mut axes = Vec::new();
        if one_axis {
            let param = cli.param.as_deref().map(str::trim).unwrap_or_default();
            if param.is_empty() {
                return Err(input(
                    "sweep: --values or --range with --grid needs --param KEY (the first axis)",
                ));
            }
            axes.push(Axis {
                param: param.to_string(),
                values: cli_values(cli)?,
            });
        }
        for g in &cli.grid {
            axes.push(parse_grid_arg(g)?);
        }
        spec.axes = axes;
    } else if one_axis {
        if spec.is_grid() {
            return Err(input(format!(
                "sweep: {} sweeps a grid ({}); --param, --values and --range change one \
                 parameter: give the whole grid with --grid KEY=LIST (repeatable)",
                cli.file.display(),
                spec.params()
            )));
        }
        if spec.axes.is_empty() {
            spec.axes.push(Axis {
                param: String::new(),
                values: Vec::new(),
            });
        }
        let axis = &mut spec.axes[0];
        if let Some(p) = &cli.param {
            axis.param = p.trim().to_string();
        }
        if cli.values.is_some() || cli.range.is_some() {
            axis.values = cli_values(cli)?;
        }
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
    if spec.axes.is_empty() || spec.axes.iter().any(|a| a.param.is_empty()) {
        return Err(input(
            "sweep: no parameter: give --param KEY (e.g. gravity.lambda), --grid KEY=LIST, \
             or a sweep file",
        ));
    }
    for a in &spec.axes {
        if a.values.is_empty() {
            return Err(input(format!(
                "sweep: no values for {}: give --values a,b,c or --range start:stop:step",
                a.param
            )));
        }
        if let Some(v) = a
            .values
            .iter()
            .filter_map(SweepValue::as_f64)
            .find(|v| !v.is_finite())
        {
            return Err(input(format!("sweep: value {v} is not a finite number")));
        }
        if a.param == "run.seed" {
            return Err(input(
                "sweep: run.seed is set per point by the sweep; use --replicas for independent runs",
            ));
        }
    }
    for (i, a) in spec.axes.iter().enumerate() {
        if let Some(b) = spec.axes[..i].iter().find(|b| {
            b.param == a.param
                || a.param.starts_with(&format!("{}.", b.param))
                || b.param.starts_with(&format!("{}.", a.param))
        }) {
            return Err(input(format!(
                "sweep: the grid sets {} and {}: each parameter once, none inside another",
                b.param, a.param
            )));
        }
    }
    let points: usize = spec
        .axes
        .iter()
        .map(|a| a.values.len())
        .try_fold(1usize, |n, k| n.checked_mul(k))
        .unwrap_or(usize::MAX);
    if points > 100_000 {
        return Err(input(format!(
            "sweep: the grid has {points} points: allowed is at most 100000"
        )));
    }
    for e in &spec.extra {
        match (&e.param, spec.single()) {
            (None, Some(_)) => {}
            (None, None) => {
                return Err(input(format!(
                    "sweep: an extra (values {}) in a grid over {} must name its parameter: \
                     param = \"KEY\" (it then applies to every point with one of its values)",
                    list_text(&e.values),
                    spec.params()
                )));
            }
            (Some(p), _) if !spec.axes.iter().any(|a| &a.param == p) => {
                return Err(input(format!(
                    "sweep: an extra names param = {p:?}, which the sweep does not sweep ({})",
                    spec.params()
                )));
            }
            _ => {}
        }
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
    Ok(())
}

fn list_text(v: &[SweepValue]) -> String {
    v.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The values of --values or --range.
fn cli_values(cli: &CliSweep) -> Result<Vec<SweepValue>> {
    match (&cli.values, &cli.range) {
        (Some(v), _) => Ok(parse_values(v)),
        (None, Some(r)) => Ok(numbers(parse_range(r)?)),
        (None, None) => Ok(Vec::new()),
    }
}

fn numbers(v: Vec<f64>) -> Vec<SweepValue> {
    v.into_iter().map(SweepValue::Number).collect()
}

/// `--grid KEY=a,b,c` or `--grid KEY=start:stop:step`.
pub fn parse_grid_arg(arg: &str) -> Result<Axis> {
    let Some((key, list)) = arg.split_once('=') else {
        return Err(input(format!(
            "--grid {arg}: expected KEY=a,b,c or KEY=start:stop:step, e.g. --grid box.floor.rule=thermal,specular"
        )));
    };
    let param = key.trim().to_string();
    if param.is_empty() {
        return Err(input(format!("--grid {arg}: no key before the '='")));
    }
    let values = if !list.contains(',') && list.matches(':').count() == 2 {
        match parse_range(list) {
            Ok(v) => numbers(v),
            Err(_) => parse_values(list),
        }
    } else {
        parse_values(list)
    };
    Ok(Axis { param, values })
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
    let mut axes = Vec::new();
    if !t.param.trim().is_empty() || !t.values.is_empty() || t.range.is_some() {
        if !t.grid.is_empty() {
            return Err(input(format!(
                "{}: [sweep] has both param/values and grid: put every parameter in grid",
                path.display()
            )));
        }
        let mut values = t.values.clone();
        if let Some(r) = &t.range {
            values.extend(numbers(parse_range(r)?));
        }
        axes.push(Axis {
            param: t.param.trim().to_string(),
            values,
        });
    }
    for a in t.grid {
        let mut values = a.values;
        if let Some(r) = &a.range {
            values.extend(numbers(parse_range(r)?));
        }
        axes.push(Axis {
            param: a.param.trim().to_string(),
            values,
        });
    }
    Ok(SweepSpec {
        sweep_file: Some(path.to_path_buf()),
        scene: normalise(&scene),
        axes,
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

/// `a,b,c` of any values ([`SweepValue::parse_item`]).
pub fn parse_values(s: &str) -> Vec<SweepValue> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(SweepValue::parse_item)
        .collect()
}

/// `a,b,c` of numbers.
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

/// The value as it is written in folder names and overrides: the shortest
/// decimal that reads back exactly.
pub fn value_text(v: f64) -> String {
    let s = format!("{v}");
    if s.contains(['.', 'e', 'E']) || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// Values equal to 1e-12 relative (sweep files give the same decimals).
pub fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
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

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        std::fs::create_dir_all(dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("edisks-spec-{}-{name}", std::process::id()));
        std::fs::remove_dir_all(&d).ok();
        d
    }

    #[test]
    fn a_file_grid_keeps_its_axes_order_and_value_types() {
        let d = tmp("grid");
        let f = write(
            &d,
            "g.toml",
            r#"[sweep]
scene = "s.toml"
grid = [
    { param = "gravity.g", values = [0.004, 2] },
    { param = "box.floor.rule", values = ["thermal", "specular"] },
    { param = "a.flag", values = [true, false] },
    { param = "collisions.restitution", range = "0.9:0.95:0.05" },
]
[[sweep.extra]]
param = "box.floor.rule"
values = ["specular"]
replicas = 2
"#,
        );
        let s = resolve(&CliSweep {
            file: f,
            ..Default::default()
        })
        .unwrap();
        let params: Vec<&str> = s.axes.iter().map(|a| a.param.as_str()).collect();
        assert_eq!(
            params,
            [
                "gravity.g",
                "box.floor.rule",
                "a.flag",
                "collisions.restitution"
            ]
        );
        assert_eq!(
            s.axes[0].values,
            [SweepValue::Number(0.004), SweepValue::Number(2.0)]
        );
        assert_eq!(s.axes[1].values[1], SweepValue::Text("specular".into()));
        assert_eq!(s.axes[2].values[0], SweepValue::Bool(true));
        assert_eq!(s.axes[3].values.len(), 2);
        assert!(s.is_grid() && s.numeric_values().is_none());
        // The manifest's form reads back as the same sweep.
        let json = serde_json::to_string(&s).unwrap();
        assert!(json.contains("\"grid\"") && !json.contains("\"param\":\"\""));
        assert_eq!(serde_json::from_str::<SweepSpec>(&json).unwrap(), s);

        // An extra that names no parameter is refused in a grid.
        let f = write(
            &d,
            "bad.toml",
            r#"[sweep]
scene = "s.toml"
grid = [{ param = "a.x", values = [1, 2] }, { param = "a.y", values = [1] }]
[[sweep.extra]]
values = [1]
set = ["run.sample_interval=2.0"]
"#,
        );
        let e = resolve(&CliSweep {
            file: f.clone(),
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("must name its parameter"), "{e}");
        // --values cannot change one axis of a grid.
        let e = resolve(&CliSweep {
            file: write(
                &d,
                "g2.toml",
                "[sweep]\nscene = \"s.toml\"\ngrid = [{ param = \"a.x\", values = [1] }, { param = \"a.y\", values = [1] }]\n",
            ),
            values: Some("3".into()),
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("--grid"), "{e}");
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn the_command_line_makes_grids_and_typed_values() {
        let d = tmp("cli");
        let scene = write(&d, "scene.toml", "[run]\nseed = 1\n");
        let s = resolve(&CliSweep {
            file: scene.clone(),
            param: Some("gravity.g".into()),
            values: Some("0.004,0.002".into()),
            grid: vec![
                "box.floor.rule=thermal,specular".into(),
                "collisions.restitution=0.9:1.0:0.05".into(),
                "a.b=true,\"25\"".into(),
            ],
            ..Default::default()
        })
        .unwrap();
        assert_eq!(s.axes.len(), 4);
        assert_eq!(
            s.params(),
            "gravity.g x box.floor.rule x collisions.restitution x a.b"
        );
        assert_eq!(s.axes[2].values.len(), 3);
        assert_eq!(
            s.axes[3].values,
            [SweepValue::Bool(true), SweepValue::Text("25".into())]
        );
        assert_eq!(
            parse_values("25, specular ,false"),
            [
                SweepValue::Number(25.0),
                SweepValue::Text("specular".into()),
                SweepValue::Bool(false)
            ]
        );
        // A plain string sweep is one axis, not a grid.
        let s = resolve(&CliSweep {
            file: scene.clone(),
            param: Some("box.floor.rule".into()),
            values: Some("thermal,specular".into()),
            ..Default::default()
        })
        .unwrap();
        assert!(!s.is_grid());
        assert!(parse_grid_arg("nokey").is_err());
        let e = resolve(&CliSweep {
            file: scene,
            grid: vec!["a.b=1".into(), "a.b=2".into()],
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("each parameter once"), "{e}");
        std::fs::remove_dir_all(&d).ok();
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

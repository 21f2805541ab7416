//! DIR/manifest.json, the single source of truth of a sweep: every point
//! with its value, replica, seed, overrides, folder and status; and
//! DIR/commands.txt, one `edisks run` line per point for a scheduler.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::envelope::write_atomic;
use crate::error::input;
use crate::sweep_plan::Point;
use crate::sweep_spec::SweepSpec;

/// The manifest file name.
pub const MANIFEST: &str = "manifest.json";
/// The command list file name.
pub const COMMANDS: &str = "commands.txt";

/// A point's state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Not started.
    Pending,
    /// A run is under way.
    Running,
    /// Stopped with a checkpoint; resumes on the next sweep.
    Interrupted,
    /// Finished (summary.json with complete = true).
    Done,
    /// The run failed (see `exit_code` and the point's run.log).
    Failed,
}

/// One point in the manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// The point.
    #[serde(flatten)]
    pub point: Point,
    /// Folder relative to the sweep folder.
    pub dir: String,
    /// Where it stands.
    pub status: Status,
    /// Exit status of its last run, if any.
    pub exit_code: Option<i32>,
    /// Wall seconds of the run (from its summary) once done.
    pub wall_seconds: Option<f64>,
}

/// The whole manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// "edisks <version>".
    pub program: String,
    /// The sweep.
    pub sweep: SweepSpec,
    /// Base seed (the scene's run.seed after the sweep's overrides).
    pub base_seed: u64,
    /// How point seeds are derived.
    pub seed_rule: String,
    /// The folder the sweep was started in (relative paths start there).
    pub cwd: String,
    /// Number of disks of the base scene.
    pub n: usize,
    /// L_x of the base scene.
    pub width: f64,
    /// Every point.
    pub points: Vec<Entry>,
}

/// The seed rule in words, written into every manifest.
pub const SEED_RULE: &str = "seed = splitmix64(base_seed ^ splitmix64(index * 2^20 + replica)) & (2^53 - 1); index = position of the value in the list, replica from 0";

impl Manifest {
    /// Reads DIR/manifest.json, if there is one.
    pub fn read(dir: &Path) -> Result<Option<Manifest>> {
        let path = dir.join(MANIFEST);
        if !path.is_file() {
            return Ok(None);
        }
        let bytes = std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
        let m = serde_json::from_slice(&bytes)
            .map_err(|e| input(format!("{}: not a sweep manifest: {e}", path.display())))?;
        Ok(Some(m))
    }

    /// Writes DIR/manifest.json atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut bytes = serde_json::to_vec_pretty(self)?;
        bytes.push(b'\n');
        write_atomic(&dir.join(MANIFEST), &bytes)
    }

    /// The point folder of `e`.
    pub fn point_dir(dir: &Path, e: &Entry) -> PathBuf {
        dir.join(&e.dir)
    }
}

/// Quotes `s` for a POSIX shell when it needs it.
pub fn shell_quote(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if plain {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The arguments (after the program name) that run point `e` afresh.
pub fn run_args(m: &Manifest, sweep_dir: &Path, e: &Entry) -> Vec<String> {
    let mut a = vec![
        "run".to_string(),
        m.sweep.scene.display().to_string(),
        "--out".to_string(),
        sweep_dir.join(&e.dir).display().to_string(),
        "--quiet".to_string(),
        "--checkpoint-seconds".to_string(),
        format!("{}", m.sweep.checkpoint_seconds),
    ];
    for o in &e.point.overrides {
        a.push("--set".to_string());
        a.push(o.clone());
    }
    a
}

/// DIR/commands.txt: one line per point, runnable from `m.cwd`; a line
/// re-run after an interruption should be `edisks run --resume <folder>`,
/// which the comment header says.
pub fn write_commands(m: &Manifest, sweep_dir: &Path) -> Result<()> {
    let mut text = format!(
        "# {} points of the sweep in {}; run each line from {}\n\
         # (e.g. one array task per line). An interrupted point continues with\n\
         # `edisks run --resume <its --out folder>`; `edisks sweep` does that itself.\n",
        m.points.len(),
        sweep_dir.display(),
        m.cwd
    );
    for e in &m.points {
        let line: Vec<String> = std::iter::once("edisks".to_string())
            .chain(run_args(m, sweep_dir, e).iter().map(|a| shell_quote(a)))
            .collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    write_atomic(&sweep_dir.join(COMMANDS), text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_keeps_plain_words_and_protects_the_rest() {
        assert_eq!(shell_quote("gravity.g=0.004"), "gravity.g=0.004");
        assert_eq!(
            shell_quote("observables.surface={}"),
            "'observables.surface={}'"
        );
        assert_eq!(shell_quote("a'b"), r"'a'\''b'");
    }
}

//! DIR/manifest.json, the single source of truth of a sweep: every point
//! with its value, replica, seed, overrides, folder and status; and
//! DIR/commands.txt, one `edisks run` line per point for a scheduler.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use edisks_run::envelope::write_atomic;

use crate::error::{Result, StudyError, input};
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

/// The seed rule of a grid (the same formula; the index runs over the
/// Cartesian product).
pub const SEED_RULE_GRID: &str = "seed = splitmix64(base_seed ^ splitmix64(index * 2^20 + replica)) & (2^53 - 1); index = position of the combination in the grid's Cartesian product (first parameter outermost), replica from 0";

impl Manifest {
    /// The manifest of a sweep about to run in `dir`: its `points`, each
    /// with the status its folder shows, merged with the manifest already
    /// there (refused if that one is another sweep, or ran a point with
    /// other overrides). `n` and `width` are the base scene's.
    pub fn plan(
        spec: &SweepSpec,
        dir: &Path,
        base_seed: u64,
        n: usize,
        width: f64,
        points: Vec<Point>,
    ) -> Result<Manifest> {
        let old = Manifest::read(dir)?;
        if let Some(old) = &old {
            if old.sweep.scene != spec.scene || old.sweep.params() != spec.params() {
                return Err(input(format!(
                    "{}: holds a sweep of {} over {}, not {} over {}; use another --out",
                    dir.display(),
                    old.sweep.params(),
                    old.sweep.scene.display(),
                    spec.params(),
                    spec.scene.display()
                )));
            }
            for p in &points {
                if let Some(e) = old.points.iter().find(|e| e.point.name == p.name)
                    && e.point.overrides != p.overrides
                {
                    return Err(input(format!(
                        "{}: point {} was run with other overrides ({}); use another --out",
                        dir.display(),
                        p.name,
                        e.point.overrides.join(" ")
                    )));
                }
            }
        }
        let mut entries: Vec<Entry> = Vec::new();
        for p in points {
            let folder = format!("points/{}", p.name);
            let mut e = Entry {
                point: p,
                dir: folder,
                status: Status::Pending,
                exit_code: None,
                wall_seconds: None,
            };
            if let Some(o) = old
                .as_ref()
                .and_then(|o| o.points.iter().find(|x| x.point.name == e.point.name))
            {
                e.exit_code = o.exit_code;
            }
            refresh(&mut e, dir);
            entries.push(e);
        }
        // Points of an earlier, longer list stay in the record.
        if let Some(old) = old {
            for o in old.points {
                if !entries.iter().any(|e| e.point.name == o.point.name) {
                    let mut o = o;
                    refresh(&mut o, dir);
                    entries.push(o);
                }
            }
        }
        Ok(Manifest {
            program: format!("edisks {}", env!("CARGO_PKG_VERSION")),
            sweep: spec.clone(),
            base_seed,
            seed_rule: if spec.is_grid() {
                SEED_RULE_GRID
            } else {
                SEED_RULE
            }
            .to_string(),
            cwd: std::env::current_dir()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            n,
            width,
            points: entries,
        })
    }

    /// Reads DIR/manifest.json, if there is one.
    pub fn read(dir: &Path) -> Result<Option<Manifest>> {
        let path = dir.join(MANIFEST);
        if !path.is_file() {
            return Ok(None);
        }
        let bytes = std::fs::read(&path)
            .map_err(|e| StudyError::io(format!("reading {}", path.display()), e))?;
        let m = serde_json::from_slice(&bytes)
            .map_err(|e| input(format!("{}: not a sweep manifest: {e}", path.display())))?;
        Ok(Some(m))
    }

    /// Writes DIR/manifest.json atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut bytes = serde_json::to_vec_pretty(self)?;
        bytes.push(b'\n');
        Ok(write_atomic(&dir.join(MANIFEST), &bytes)?)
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
        "--idempotent".to_string(),
        "--checkpoint-seconds".to_string(),
        format!("{}", m.sweep.checkpoint_seconds),
    ];
    for o in &e.point.overrides {
        a.push("--set".to_string());
        a.push(o.clone());
    }
    a
}

/// The point's status as its folder shows it.
pub fn refresh(e: &mut Entry, dir: &Path) {
    let folder = Manifest::point_dir(dir, e);
    match read_summary(&folder) {
        Some(s) if s["complete"] == true => {
            e.status = Status::Done;
            e.wall_seconds = s["wall_seconds"].as_f64();
        }
        _ if edisks_run::outdir::checkpoint_in(&folder).is_some() => e.status = Status::Interrupted,
        _ if e.status == Status::Failed || e.exit_code.is_some_and(|c| c == 1 || c == 2) => {
            e.status = Status::Failed;
        }
        _ => e.status = Status::Pending,
    }
}

/// A point folder's summary.json, if it reads.
pub fn read_summary(folder: &Path) -> Option<serde_json::Value> {
    serde_json::from_slice(&std::fs::read(folder.join(edisks_run::outdir::SUMMARY)).ok()?).ok()
}

/// DIR/commands.txt: one line per point, runnable from `m.cwd`; a line
/// re-run after an interruption should be `edisks run --resume <folder>`,
/// which the comment header says.
pub fn write_commands(m: &Manifest, sweep_dir: &Path) -> Result<()> {
    let mut text = format!(
        "# {} points of the sweep in {}; run each line from {}\n\
         # (e.g. one array task per line). Each line is safe to repeat (--idempotent):\n\
         # a finished point is skipped, an interrupted one continues from its\n\
         # checkpoint, any other starts; `edisks sweep` runs the same lines.\n",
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
    Ok(write_atomic(&sweep_dir.join(COMMANDS), text.as_bytes())?)
}

/// The Slurm batch script's file name.
pub const SLURM: &str = "sweep.slurm";

/// Writes DIR/sweep.slurm: a Slurm job array with one task per line of
/// commands.txt. The lines are idempotent, so a task that is re-queued,
/// or the whole array submitted again, skips finished points and
/// continues interrupted ones; `edisks report DIR` merges whatever
/// finished. SIGINT two minutes before the time limit makes a run write
/// its checkpoint and stop cleanly (`exec`: the run is the batch shell).
/// A re-queued task's log is appended to, not truncated: its sessions stay
/// on record in one file.
pub fn write_slurm(m: &Manifest, sweep_dir: &Path) -> Result<()> {
    let n = m.points.len();
    let dir = sweep_dir.display();
    let name = sweep_dir
        .file_name()
        .map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
    let text = format!(
        "#!/bin/bash\n\
         # Slurm job array over the {n} points of the sweep in {dir}, one task per\n\
         # line of commands.txt. Submit from anywhere: sbatch {dir}/{SLURM}\n\
         # A re-queued task (or the array submitted again) skips finished points\n\
         # and continues interrupted ones; merge with: edisks report {dir}\n\
         # Needs edisks on PATH (cargo install --path crates/cli). Add a time\n\
         # limit (#SBATCH --time=...) as your cluster asks.\n\
         #SBATCH --job-name=edisks-{name}\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --output={dir}/points/slurm-%A_%a.log\n\
         #SBATCH --open-mode=append\n\
         #SBATCH --signal=B:INT@120\n\
         set -euo pipefail\n\
         cd {cwd}\n\
         line=$(grep -v '^#' {commands} | sed -n \"${{SLURM_ARRAY_TASK_ID}}p\")\n\
         eval \"exec $line\"\n",
        cwd = shell_quote(&m.cwd),
        commands = shell_quote(&sweep_dir.join(COMMANDS).display().to_string()),
    );
    Ok(write_atomic(&sweep_dir.join(SLURM), text.as_bytes())?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed studies' manifests, written before grids existed, read
    /// and write back byte for byte, and today's planner gives their
    /// points the same names, seeds and overrides.
    #[test]
    fn manifests_from_before_grids_read_back_and_replan_identically() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for study in ["data/paper-100k", "data/paper-size-30k"] {
            let dir = root.join(study);
            let Some(m) = Manifest::read(&dir).unwrap() else {
                panic!("{study}: no manifest");
            };
            let mut bytes = serde_json::to_vec_pretty(&m).unwrap();
            bytes.push(b'\n');
            let file = std::fs::read(dir.join(MANIFEST)).unwrap();
            assert!(bytes == file, "{study}: manifest.json does not round-trip");
            let planned = crate::sweep_plan::points(&m.sweep, m.base_seed);
            assert_eq!(planned.len(), m.points.len(), "{study}");
            for (p, e) in planned.iter().zip(&m.points) {
                assert_eq!(p, &e.point, "{study}");
                assert_eq!(e.dir, format!("points/{}", p.name));
            }
        }
    }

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

//! The output folder: made and probed before anything runs, cleared of an
//! earlier run's results, and written so that results appear only when
//! complete (temporary names, renamed at the end).

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::envelope::{tmp_path, write_atomic_with};
use crate::error::{Result, RunError, input};
use crate::scene_file::SceneFile;
use crate::trajectory::{TRAJECTORY_LAMMPS, TRAJECTORY_XYZ};
use crate::until_log::UNTIL_LOG;

/// The checkpoint of a run (binary: see [`crate::ckfile`]).
pub const CHECKPOINT: &str = "checkpoint.bin";
/// The checkpoint of a run as earlier versions wrote it (JSON): still read,
/// and removed once a checkpoint.bin replaces it.
pub const LEGACY_CHECKPOINT: &str = "checkpoint.json";
/// The headline numbers (written last: its presence marks the end).
pub const SUMMARY: &str = "summary.json";
/// The final engine state.
pub const STATE: &str = "state.json";
/// The final snapshot.
pub const FINAL_XYZ: &str = "final.xyz";

/// The run checkpoint in `dir`, if there is one: checkpoint.bin, else an
/// earlier version's checkpoint.json.
pub fn checkpoint_in(dir: &Path) -> Option<PathBuf> {
    [CHECKPOINT, LEGACY_CHECKPOINT]
        .iter()
        .map(|name| dir.join(name))
        .find(|p| p.is_file())
}

/// Creates `dir` if needed and proves it is writable by writing a probe file.
pub fn ensure_writable(dir: &Path) -> Result<()> {
    let fail = |e: std::io::Error| {
        input(format!(
            "{}: the output folder is not writable: {e}",
            dir.display()
        ))
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(".edisks-write-probe");
    std::fs::write(&probe, b"probe").map_err(fail)?;
    std::fs::remove_file(&probe).map_err(fail)?;
    Ok(())
}

/// Gets `dir` ready for a new run: refuses to overwrite an unfinished run
/// (unless `force`), then removes the results of an earlier one, so that
/// an interrupted new run cannot leave old files that look like its results.
pub fn prepare_fresh(dir: &Path, force: bool) -> Result<()> {
    ensure_writable(dir)?;
    let previous = read_summary(dir);
    let complete = previous
        .as_ref()
        .and_then(|s| s.get("complete"))
        .and_then(serde_json::Value::as_bool)
        == Some(true);
    if checkpoint_in(dir).is_some() && !complete && !force {
        return Err(input(format!(
            "{}: holds an unfinished run; continue it with `edisks run --resume {}`, \
             or pass --force to start afresh (its checkpoint is then lost)",
            dir.display(),
            dir.display()
        )));
    }
    let mut names: Vec<String> = [
        CHECKPOINT,
        LEGACY_CHECKPOINT,
        SUMMARY,
        STATE,
        FINAL_XYZ,
        TRAJECTORY_XYZ,
        TRAJECTORY_LAMMPS,
        UNTIL_LOG,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if let Some(files) = previous
        .as_ref()
        .and_then(|s| s.get("files"))
        .and_then(serde_json::Value::as_array)
    {
        names.extend(files.iter().filter_map(|f| f.as_str().map(str::to_string)));
    }
    for name in names {
        // Only plain names inside dir: never follow a path out of it.
        if name.contains(['/', '\\']) || name.starts_with('.') {
            continue;
        }
        let path = dir.join(&name);
        for p in [tmp_path(&path), path] {
            if p.is_file() {
                std::fs::remove_file(&p).map_err(|e| {
                    input(format!("{}: cannot remove an old result: {e}", p.display()))
                })?;
            }
        }
    }
    Ok(())
}

/// Takes DIR/.run.lock for as long as the returned file lives, or refuses:
/// another run is writing into DIR (a scheduler's re-queued job while the
/// first still runs).
pub fn lock_run(dir: &Path) -> Result<std::fs::File> {
    lock(
        dir,
        ".run.lock",
        "another edisks run is writing into this folder; refusing to run \
         the same point twice at once",
    )
}

/// Takes DIR/`name` exclusively for as long as the returned file lives,
/// or refuses with `busy` (bad input) when another process holds it. The
/// kernel drops the lock when the process ends, however it ends.
pub fn lock(dir: &Path, name: &str, busy: &str) -> Result<std::fs::File> {
    let path = dir.join(name);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| RunError::io(format!("opening {}", path.display()), e))?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => Err(input(format!("{}: {busy}", dir.display()))),
        Err(std::fs::TryLockError::Error(e)) => {
            Err(RunError::io(format!("locking {}", path.display()), e))
        }
    }
}

/// The scene of the finished run in `dir`, if its summary says complete.
pub fn completed_scene(dir: &Path) -> Option<SceneFile> {
    let s = read_summary(dir)?;
    if s.get("complete").and_then(serde_json::Value::as_bool) != Some(true) {
        return None;
    }
    serde_json::from_value(s.get("scene")?.clone()).ok()
}

fn read_summary(dir: &Path) -> Option<serde_json::Value> {
    let text = std::fs::read(dir.join(SUMMARY)).ok()?;
    serde_json::from_slice(&text).ok()
}

/// Result files written under temporary names, renamed together.
#[derive(Debug)]
pub struct Staging {
    dir: PathBuf,
    staged: Vec<String>,
}

impl Staging {
    /// Stages files in `dir`.
    pub fn new(dir: &Path) -> Self {
        Staging {
            dir: dir.to_path_buf(),
            staged: Vec::new(),
        }
    }

    /// Writes `name.tmp` (durably).
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        self.write_with(name, |f| f.write_all(bytes))
    }

    /// Writes `name.tmp` (durably) as `body` streams it.
    pub fn write_with(
        &mut self,
        name: &str,
        body: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
    ) -> Result<()> {
        let path = self.dir.join(name);
        let tmp = tmp_path(&path);
        write_atomic_with(&tmp, body)?;
        self.staged.push(name.to_string());
        Ok(())
    }

    /// The names staged so far.
    pub fn names(&self) -> &[String] {
        &self.staged
    }

    /// Renames every staged file to its final name.
    pub fn commit(self) -> Result<()> {
        for name in &self.staged {
            let path = self.dir.join(name);
            std::fs::rename(tmp_path(&path), &path)
                .map_err(|e| RunError::io(format!("renaming {}", path.display()), e))?;
        }
        Ok(())
    }
}

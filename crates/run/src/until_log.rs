//! The stop rule's log, DIR/until.csv: at every check of `run.until` in
//! production (each multiple of the driver's chunk of events), one row per
//! named estimate as the rule judged it there. It says why a run stopped
//! when it did, or why not earlier: which estimate's error was still above
//! its target, or whose blocking had not reached a plateau.
//!
//! Long format (pandas: `df.pivot(index="collisions", columns="name")`):
//! `collisions` (disk-disk collisions since production began),
//! `collisions_per_particle`, `time` (since production began), `name`,
//! `value`, `error`, `target` (the absolute error allowed at this value),
//! `plateau_check` (`reached` or the first test that failed), `block_size`,
//! `blocks`, `met` (1 or 0). Checks below the rule's minimum length are
//! logged too; the rule does not stop there.
//!
//! A resume cuts the file back to the checkpoint's length (append.rs):
//! the checks after it come again, equal, so a resumed run's log is byte
//! for byte the one of a run never stopped. The log is a diagnostic, not
//! a result: where it cannot continue (a checkpoint older than the log, or
//! the file deleted), the resume notes it and the log starts afresh there.

use std::fmt::Write;
use std::path::Path;

use edisks_observables::Verdict;
use serde::{Deserialize, Serialize};

use crate::append::Appended;
use crate::csv::quote;
use crate::error::Result;

/// The log's file name.
pub const UNTIL_LOG: &str = "until.csv";

const HEADER: &str = "collisions,collisions_per_particle,time,name,value,error,target,plateau_check,block_size,blocks,met\n";

/// How far the log had got at a checkpoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct UntilLogMark {
    /// Checks logged.
    pub checks: u64,
    /// The file's length after them, in bytes.
    pub bytes: u64,
}

/// The open log.
#[derive(Debug)]
pub(crate) struct UntilLog {
    file: Appended,
    checks: u64,
}

impl UntilLog {
    /// Starts the log of a new production phase in `dir`.
    pub(crate) fn create(dir: &Path) -> Result<Self> {
        let mut file = Appended::create(&dir.join(UNTIL_LOG))?;
        file.append(HEADER.as_bytes())?;
        Ok(UntilLog { file, checks: 0 })
    }

    /// Reopens the log in `dir` where a checkpoint left it (`None`: none
    /// is there to continue).
    pub(crate) fn resume(dir: &Path, mark: UntilLogMark) -> Result<Option<Self>> {
        let path = dir.join(UNTIL_LOG);
        if !path.is_file() {
            return Ok(None);
        }
        let checks = (mark.checks, "checks");
        let file = Appended::resume(&path, mark.bytes, "the stop rule's log", checks)?;
        Ok(Some(UntilLog {
            file,
            checks: mark.checks,
        }))
    }

    /// Appends one check: `collisions` since production began among `n`
    /// disks, at `time` since then, and each estimate's verdict.
    pub(crate) fn write(
        &mut self,
        collisions: u64,
        n: usize,
        time: f64,
        verdicts: &[(String, Verdict)],
    ) -> Result<()> {
        let cpp = collisions as f64 / n as f64;
        let mut text = String::new();
        for (name, v) in verdicts {
            let _ = writeln!(
                text,
                "{collisions},{cpp},{time},{},{},{},{},{},{},{},{}",
                quote(name),
                v.value,
                v.error,
                v.allowed,
                v.check.name(),
                v.block_size,
                v.blocks,
                u8::from(v.met)
            );
        }
        self.file.append(text.as_bytes())?;
        self.checks += 1;
        Ok(())
    }

    /// Makes the checks so far durable and returns how far they go.
    pub(crate) fn sync(&mut self) -> Result<UntilLogMark> {
        Ok(UntilLogMark {
            checks: self.checks,
            bytes: self.file.sync()?,
        })
    }
}

//! A file the run appends to in production (the trajectory, the stop
//! rule's log), cut back on a resume to the length a checkpoint recorded,
//! so that what is written again after it is not there twice.

use std::fs::{File, OpenOptions};
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::{Result, RunError, input};

/// An open file, appended to, with its length so far.
#[derive(Debug)]
pub(crate) struct Appended {
    path: PathBuf,
    file: File,
    bytes: u64,
}

impl Appended {
    /// Starts `path` empty.
    pub(crate) fn create(path: &Path) -> Result<Self> {
        let file = File::create(path)
            .map_err(|e| RunError::io(format!("creating {}", path.display()), e))?;
        Ok(Appended {
            path: path.to_path_buf(),
            file,
            bytes: 0,
        })
    }

    /// Reopens `path` where a checkpoint left it, `bytes` long, after
    /// `count` `units` (e.g. 3 "frames"); `noun` names the file in errors
    /// ("the trajectory"). A file found shorter lost some of them: the run
    /// must start afresh.
    pub(crate) fn resume(
        path: &Path,
        bytes: u64,
        noun: &str,
        (count, units): (u64, &str),
    ) -> Result<Self> {
        let mut file = OpenOptions::new().write(true).open(path).map_err(|e| {
            input(format!(
                "{}: cannot reopen {noun} to continue it: {e}",
                path.display()
            ))
        })?;
        let len = file
            .metadata()
            .map_err(|e| RunError::io(format!("reading {}", path.display()), e))?
            .len();
        if len < bytes {
            return Err(input(format!(
                "{}: {len} bytes, shorter than the {bytes} the checkpoint recorded \
                 ({count} {units}): {units} were lost; start afresh with --force",
                path.display(),
            )));
        }
        file.set_len(bytes)
            .map_err(|e| RunError::io(format!("truncating {}", path.display()), e))?;
        file.seek(SeekFrom::End(0))
            .map_err(|e| RunError::io(format!("seeking {}", path.display()), e))?;
        Ok(Appended {
            path: path.to_path_buf(),
            file,
            bytes,
        })
    }

    /// Appends `text`.
    pub(crate) fn append(&mut self, text: &[u8]) -> Result<()> {
        self.file
            .write_all(text)
            .map_err(|e| RunError::io(format!("writing {}", self.path.display()), e))?;
        self.bytes += text.len() as u64;
        Ok(())
    }

    /// Makes what was appended durable and returns the length (for a
    /// checkpoint, which must never claim more than is on disk).
    pub(crate) fn sync(&mut self) -> Result<u64> {
        self.file
            .sync_data()
            .map_err(|e| RunError::io(format!("writing {}", self.path.display()), e))?;
        Ok(self.bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_resume_cuts_what_came_after_the_mark_and_refuses_a_shorter_file() {
        let dir = std::env::temp_dir().join(format!("edisks-append-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.csv");
        let mut a = Appended::create(&path).unwrap();
        a.append(b"head\n1\n").unwrap();
        let mark = a.sync().unwrap();
        a.append(b"2\n").unwrap();
        drop(a);
        let mut a = Appended::resume(&path, mark, "the log", (1, "rows")).unwrap();
        a.append(b"2'\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "head\n1\n2'\n");
        assert_eq!(a.sync().unwrap(), 10);
        std::fs::write(&path, b"head").unwrap();
        let e = Appended::resume(&path, mark, "the log", (1, "rows")).unwrap_err();
        assert!(
            e.is_input() && e.to_string().contains("(1 rows): rows were lost"),
            "{e}"
        );
        std::fs::remove_file(&path).unwrap();
        let e = Appended::resume(&path, mark, "the log", (1, "rows")).unwrap_err();
        assert!(e.to_string().contains("cannot reopen the log"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

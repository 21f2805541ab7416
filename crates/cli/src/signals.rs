//! SIGINT/SIGTERM as a flag the driver checks between chunks: the first
//! signal asks for a clean stop (checkpoint, incomplete summary); a second
//! one kills the process at once (the last checkpoint remains).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use anyhow::{Context, Result};
use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;

/// The stop request of the run, if any.
#[derive(Debug, Clone)]
pub struct Signals {
    seen: Arc<AtomicBool>,
    which: Arc<AtomicUsize>,
}

impl Signals {
    /// Installs the handlers.
    pub fn install() -> Result<Self> {
        let seen = Arc::new(AtomicBool::new(false));
        let which = Arc::new(AtomicUsize::new(0));
        for sig in [SIGINT, SIGTERM] {
            // Order matters: the conditional default must see the flag as
            // it was before this signal set it.
            flag::register_conditional_default(sig, Arc::clone(&seen))
                .context("installing a signal handler")?;
            flag::register(sig, Arc::clone(&seen)).context("installing a signal handler")?;
            flag::register_usize(sig, Arc::clone(&which), sig as usize)
                .context("installing a signal handler")?;
        }
        Ok(Signals { seen, which })
    }

    /// The signal received, if one was.
    pub fn received(&self) -> Option<i32> {
        if self.seen.load(Ordering::Relaxed) {
            Some(self.which.load(Ordering::Relaxed) as i32)
        } else {
            None
        }
    }
}

/// Makes a write past the file-size limit (`ulimit -f`, a quota) fail with
/// an error the run reports, instead of SIGXFSZ killing the process
/// mid-write: a handler that only records it replaces the default action.
pub fn survive_file_size_limit() {
    let seen = Arc::new(AtomicBool::new(false));
    // Best effort: without it the default (termination) stays.
    flag::register(signal_hook::consts::SIGXFSZ, seen).ok();
}

/// Name of a stop signal.
pub fn name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// The exit status after a clean stop on `sig`.
pub fn exit_status(sig: i32) -> u8 {
    if sig == SIGTERM {
        crate::exit::EXIT_SIGTERM
    } else {
        crate::exit::EXIT_SIGINT
    }
}

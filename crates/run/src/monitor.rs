//! What a run tells, and asks, whoever drives it: progress, notes, stop
//! requests and checkpoints, between chunks of events (never on the hot
//! path, so a trait object is fine).

use std::path::Path;

/// The driver's side of a running run: the cli draws progress and turns
/// signals into stop requests; a library user may do neither ([`Silent`]).
pub trait Monitor {
    /// A line for the user: the start, a warning, how to resume.
    fn note(&mut self, message: &str);

    /// Where the run stands, after each chunk.
    fn update(&mut self, status: &Status);

    /// Clears any transient display before a note that ends the run.
    fn clear(&mut self) {}

    /// A request to stop cleanly (checkpoint, incomplete summary), checked
    /// after each chunk.
    fn stop_requested(&mut self) -> Option<StopRequest> {
        None
    }

    /// Called after each checkpoint written to `path`.
    fn checkpoint_written(&mut self, _path: &Path) {}
}

/// Where the run stands, as the driver reports it between chunks.
#[derive(Clone, Copy, Debug)]
pub struct Status {
    /// "relax" or "production".
    pub phase: &'static str,
    /// Events since the start of the run.
    pub events: u64,
    /// Disk-disk collisions since the start of the run.
    pub collisions: u64,
    /// Simulated time.
    pub time: f64,
    /// Fraction of the current phase done, in [0, 1].
    pub fraction: f64,
}

/// A request to stop: what asked, for the exit status and the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StopRequest {
    /// The signal number (or any code the caller chooses).
    pub code: i32,
    /// Its name in messages, e.g. `SIGINT`.
    pub name: &'static str,
}

/// A monitor that shows nothing and never asks to stop.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Monitor for Silent {
    fn note(&mut self, _message: &str) {}
    fn update(&mut self, _status: &Status) {}
}

//! Progress on stderr: a one-line bar redrawn a few times a second on a
//! terminal, a plain line every few seconds otherwise, nothing with --quiet.
//! stdout is kept for the final result line. [`Terminal`] is the run's
//! monitor in the cli: this display, and SIGINT/SIGTERM as stop requests.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use edisks_run::{Monitor, Status, StopRequest};

use crate::signals::{self, Signals};

/// The longest wait for the first progress report.
const FIRST_REPORT: Duration = Duration::from_secs(1);

/// The cli's monitor of a run: progress on stderr, signals as stops.
#[derive(Debug)]
pub struct Terminal {
    progress: Progress,
    signals: Signals,
}

impl Terminal {
    /// Installs the signal handlers; `quiet` silences progress and notes.
    pub fn new(quiet: bool) -> anyhow::Result<Self> {
        Ok(Terminal {
            signals: Signals::install()?,
            progress: Progress::new(quiet),
        })
    }
}

impl Monitor for Terminal {
    fn note(&mut self, message: &str) {
        self.progress.note(message);
    }

    fn update(&mut self, status: &Status) {
        self.progress.update(status);
    }

    fn clear(&mut self) {
        self.progress.clear();
    }

    fn stop_requested(&mut self) -> Option<StopRequest> {
        let code = self.signals.received()?;
        Some(StopRequest {
            code,
            name: signals::name(code),
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Bar,
    Lines,
    Quiet,
}

/// The progress reporter.
#[derive(Debug)]
pub struct Progress {
    mode: Mode,
    interval: Duration,
    last_draw: Option<Instant>,
    // The previous report, for rates.
    last: Option<(Instant, u64)>,
    rate: f64,
    // Start of the current phase in this process, for the ETA.
    phase_start: Option<(&'static str, Instant, f64)>,
    drawn: bool,
}

impl Progress {
    /// A reporter for stderr.
    pub fn new(quiet: bool) -> Self {
        let mode = if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            Mode::Bar
        } else {
            Mode::Lines
        };
        Progress {
            mode,
            interval: match mode {
                Mode::Bar => Duration::from_millis(250),
                _ => Duration::from_secs(5),
            },
            last_draw: None,
            last: None,
            rate: f64::NAN,
            phase_start: None,
            drawn: false,
        }
    }

    /// A message on its own line (clears the bar first).
    pub fn note(&mut self, message: &str) {
        if self.mode == Mode::Quiet {
            return;
        }
        self.clear();
        eprintln!("{message}");
    }

    /// Reports `s` if it is time to.
    pub fn update(&mut self, s: &Status) {
        if self.mode == Mode::Quiet {
            return;
        }
        let now = Instant::now();
        match self.phase_start {
            Some((p, _, _)) if p == s.phase => {}
            _ => self.phase_start = Some((s.phase, now, s.fraction)),
        }
        if self.last.is_none() {
            self.last = Some((now, s.collisions));
        }
        if self
            .last_draw
            .is_some_and(|t| now.duration_since(t) < self.interval)
        {
            return;
        }
        if self.last_draw.is_none() {
            // First call: the first report comes a second later at most (a
            // short run in line mode showed nothing but its banner).
            let first = self.interval.min(FIRST_REPORT);
            self.last_draw = Some(now.checked_sub(self.interval - first).unwrap_or(now));
            return;
        }
        self.last_draw = Some(now);
        if let Some((t, c)) = self.last {
            let dt = now.duration_since(t).as_secs_f64();
            if dt > 0.0 {
                let r = (s.collisions - c.min(s.collisions)) as f64 / dt;
                // Smooth the rate a little so the bar does not flicker.
                self.rate = if self.rate.is_finite() {
                    0.7 * self.rate + 0.3 * r
                } else {
                    r
                };
            }
        }
        self.last = Some((now, s.collisions));
        let eta = self.eta(now, s.fraction);
        let line = format!(
            "{:<10} {:>5.1}% | {} events | t = {} | {} coll/s | ETA {}",
            s.phase,
            100.0 * s.fraction,
            si(s.events as f64),
            sig(s.time),
            si(self.rate),
            eta.map_or_else(|| "?".to_string(), format_duration),
        );
        let mut err = std::io::stderr().lock();
        match self.mode {
            Mode::Bar => {
                let _ = write!(err, "\r\x1b[K{line}");
                self.drawn = true;
            }
            _ => {
                let _ = writeln!(err, "{line}");
            }
        }
        let _ = err.flush();
    }

    fn eta(&self, now: Instant, fraction: f64) -> Option<f64> {
        let (_, t0, f0) = self.phase_start?;
        let elapsed = now.duration_since(t0).as_secs_f64();
        let done = fraction - f0;
        (done > 1e-9 && elapsed > 0.5).then(|| elapsed * (1.0 - fraction) / done)
    }

    /// Removes the bar (before other output).
    pub fn clear(&mut self) {
        if self.drawn {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r\x1b[K");
            let _ = err.flush();
            self.drawn = false;
        }
    }
}

/// 1234567 -> "1.23M".
pub fn si(x: f64) -> String {
    if !x.is_finite() {
        return "?".into();
    }
    let (v, unit) = match x.abs() {
        a if a >= 1e12 => (x / 1e12, "T"),
        a if a >= 1e9 => (x / 1e9, "G"),
        a if a >= 1e6 => (x / 1e6, "M"),
        a if a >= 1e3 => (x / 1e3, "k"),
        _ => return format!("{x:.0}"),
    };
    format!("{v:.2}{unit}")
}

fn sig(x: f64) -> String {
    if x.abs() >= 1e6 {
        format!("{x:.3e}")
    } else {
        format!("{x:.1}")
    }
}

/// Seconds as "1h02m", "3m05s" or "12s".
pub fn format_duration(secs: f64) -> String {
    if !secs.is_finite() || secs < 0.0 {
        return "?".into();
    }
    let s = secs.round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_durations_read_well() {
        assert_eq!(si(1_234_567.0), "1.23M");
        assert_eq!(si(999.0), "999");
        assert_eq!(format_duration(3725.0), "1h02m");
        assert_eq!(format_duration(185.0), "3m05s");
        assert_eq!(format_duration(7.4), "7s");
    }
}

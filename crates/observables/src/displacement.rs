//! Displacement fields between two times (paper Sec. III.E, Figs. 11-12).
//!
//! At the first sample at or after `start` (measured from the first sample
//! observed) every disk's position is recorded, with x unwrapped through
//! its periodic images; at the first sample at or after each `start + T`
//! for `T` in `times`, the displacement of every disk is written to
//! `displacement_t{T}.csv`. Samples fall on the grid, so the elapsed time
//! actually used is written with each table. "At or after" allows a
//! round-off slack of `1e-9 max(1, T)`, so that a grid point meant to fall
//! on `T` is not missed by one sample.

use std::collections::BTreeMap;

use edisks_engine::{Snapshot, SystemInfo};
use serde::{Deserialize, Serialize};

use crate::{Accumulator, Estimate, ObservablesError, Table};

/// The `[observables.displacement]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisplacementSpec {
    /// Time of the initial positions, from the first observed sample.
    pub start: f64,
    /// Elapsed times after `start` at which displacements are written
    /// (the paper's Fig. 11: 100, 200, 300, 400 tau).
    pub times: Vec<f64>,
}

impl Default for DisplacementSpec {
    fn default() -> Self {
        DisplacementSpec {
            start: 0.0,
            times: vec![100.0, 200.0, 300.0, 400.0],
        }
    }
}

impl DisplacementSpec {
    /// Checks ranges; keys are named `observables.displacement.<key>`.
    pub fn validate(&self) -> Result<(), ObservablesError> {
        let key = |k: &str| format!("observables.displacement.{k}");
        if !self.start.is_finite() || self.start < 0.0 {
            return Err(ObservablesError::out_of_range(
                key("start"),
                self.start,
                "finite and >= 0",
            ));
        }
        if self.times.is_empty() {
            return Err(ObservablesError::out_of_range(
                key("times"),
                "[]",
                "a non-empty list",
            ));
        }
        for &t in &self.times {
            if !t.is_finite() || t <= 0.0 {
                return Err(ObservablesError::out_of_range(
                    key("times"),
                    t,
                    "finite and > 0",
                ));
            }
        }
        Ok(())
    }
}

/// Displacements recorded at one requested time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Frame {
    /// The requested elapsed time.
    requested: f64,
    /// The elapsed time of the sample used.
    elapsed: f64,
    dx: Vec<f64>,
    dy: Vec<f64>,
}

/// Displacement fields from a start time.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Displacement {
    width: f64,
    start: f64,
    /// Requested times, ascending, without duplicates.
    times: Vec<f64>,
    /// Time of the first sample observed.
    first_time: Option<f64>,
    /// Time of the initial positions.
    origin_time: Option<f64>,
    /// Initial positions: wrapped x, unwrapped x, y.
    x0: Vec<f64>,
    ux0: Vec<f64>,
    y0: Vec<f64>,
    frames: Vec<Frame>,
}

/// Slack for "at or after" on a grid of floating-point times.
fn reached(elapsed: f64, target: f64) -> bool {
    elapsed >= target - 1e-9 * target.abs().max(1.0)
}

impl Displacement {
    /// A displacement accumulator for `spec` in the system `info`.
    pub fn new(spec: &DisplacementSpec, info: &SystemInfo) -> Self {
        let mut times = spec.times.clone();
        times.sort_by(f64::total_cmp);
        times.dedup();
        Displacement {
            width: info.width,
            start: spec.start,
            times,
            first_time: None,
            origin_time: None,
            x0: Vec::new(),
            ux0: Vec::new(),
            y0: Vec::new(),
            frames: Vec::new(),
        }
    }

    /// The file name for requested time `t`: `displacement_t100.csv`,
    /// `displacement_t12.5.csv`.
    pub fn file_name(t: f64) -> String {
        if t.fract() == 0.0 && t.abs() < 1e15 {
            format!("displacement_t{t:.0}.csv")
        } else {
            format!("displacement_t{t}.csv")
        }
    }
}

impl Accumulator for Displacement {
    fn sample(&mut self, snapshot: &Snapshot<'_>) {
        let t = snapshot.time;
        let first = *self.first_time.get_or_insert(t);
        let Some(origin) = self.origin_time else {
            if reached(t - first, self.start) {
                self.origin_time = Some(t);
                let w = self.width;
                self.x0 = snapshot.positions.iter().map(|p| p.x).collect();
                self.ux0 = snapshot
                    .positions
                    .iter()
                    .zip(snapshot.images)
                    .map(|(p, &k)| p.x + k as f64 * w)
                    .collect();
                self.y0 = snapshot.positions.iter().map(|p| p.y).collect();
            }
            return;
        };
        while let Some(&target) = self.times.get(self.frames.len()) {
            if !reached(t - origin, target) {
                break;
            }
            let w = self.width;
            let dx = snapshot
                .positions
                .iter()
                .zip(snapshot.images)
                .zip(&self.ux0)
                .map(|((p, &k), ux0)| p.x + k as f64 * w - ux0)
                .collect();
            let dy = snapshot
                .positions
                .iter()
                .zip(&self.y0)
                .map(|(p, y0)| p.y - y0)
                .collect();
            self.frames.push(Frame {
                requested: target,
                elapsed: t - origin,
                dx,
                dy,
            });
        }
    }

    /// `displacement_start_time` (absolute time of the initial positions),
    /// if reached.
    fn estimates(&self, out: &mut BTreeMap<String, Estimate>) {
        if let Some(t) = self.origin_time {
            out.insert(
                "displacement_start_time".into(),
                Estimate {
                    value: t,
                    error: f64::NAN,
                },
            );
        }
    }

    /// One `displacement_t{T}.csv` per requested time reached: `x0, y0`
    /// (initial centre, x wrapped into `[0, L_x)`), `dx, dy` (displacement,
    /// x unwrapped), `elapsed` (the actual elapsed time, the same on every
    /// row). One row per disk, in disk order.
    fn tables(&self, out: &mut Vec<Table>) {
        for f in &self.frames {
            let rows = (0..f.dx.len())
                .map(|i| vec![self.x0[i], self.y0[i], f.dx[i], f.dy[i], f.elapsed])
                .collect();
            out.push(Table {
                name: Self::file_name(f.requested),
                columns: ["x0", "y0", "dx", "dy", "elapsed"]
                    .map(String::from)
                    .to_vec(),
                rows,
            });
        }
    }
}

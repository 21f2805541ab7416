//! Horizontally averaged particle current in a height band (paper Sec. III.F,
//! Fig. 13).
//!
//! Per sample, `j(t) = (1/N_s) sum_{i in band} v_i` over the disks whose
//! centre lies in `[y_low, y_high)`, with `N_s` the number of such disks in
//! that sample: the mean velocity of one disk of the band. The paper sums
//! over the packed region (ii), `H_fmax < y < H_Amax`, which is known only
//! at the end of a run; the band is therefore a fixed user choice with the
//! default `[1 d, N_h d)` (above the bottom layer, whose disks carry the
//! bath's random kicks, and below the top of a bed of `N_h` layers), to be
//! narrowed to `[H_fmax, H_Amax)` from a previous run. The paper averages
//! over windows of `Delta t = N / (collision rate)`, also known only at the
//! end: [`Current::windowed`] builds that table for any `Delta t`, and the
//! spec option `window` fixes one in advance.

use std::collections::BTreeMap;

use edisks_engine::{Snapshot, SystemInfo};
use serde::{Deserialize, Serialize};

use crate::{Accumulator, Blocking, Estimate, ObservablesError, Table};

/// The `[observables.current]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CurrentSpec {
    /// Lower edge of the band (centres at or above it), in length units.
    pub y_low: f64,
    /// Upper edge of the band (centres below it); default `N_h d = n d^2 / L_x`.
    pub y_high: Option<f64>,
    /// Use every `stride`-th sample of the grid.
    pub stride: u64,
    /// At most this many samples are stored for `current.csv` and
    /// [`Current::windowed`]; the estimates use every sample.
    pub max_samples: usize,
    /// A fixed averaging window `Delta t`: if given, `current_windowed.csv`
    /// is written with it.
    pub window: Option<f64>,
}

impl Default for CurrentSpec {
    fn default() -> Self {
        CurrentSpec {
            y_low: 1.0,
            y_high: None,
            stride: 1,
            max_samples: 1_000_000,
            window: None,
        }
    }
}

impl CurrentSpec {
    /// Checks ranges; keys are named `observables.current.<key>`.
    pub fn validate(&self) -> Result<(), ObservablesError> {
        let key = |k: &str| format!("observables.current.{k}");
        if !self.y_low.is_finite() || self.y_low < 0.0 {
            return Err(ObservablesError::out_of_range(
                key("y_low"),
                self.y_low,
                "finite and >= 0",
            ));
        }
        if let Some(h) = self.y_high
            && (!h.is_finite() || h <= self.y_low)
        {
            return Err(ObservablesError::out_of_range(
                key("y_high"),
                h,
                "finite and > y_low",
            ));
        }
        if self.stride == 0 {
            return Err(ObservablesError::out_of_range(
                key("stride"),
                self.stride,
                ">= 1",
            ));
        }
        if self.max_samples == 0 {
            return Err(ObservablesError::out_of_range(
                key("max_samples"),
                self.max_samples,
                ">= 1",
            ));
        }
        if let Some(w) = self.window
            && (!w.is_finite() || w <= 0.0)
        {
            return Err(ObservablesError::out_of_range(
                key("window"),
                w,
                "finite and > 0",
            ));
        }
        Ok(())
    }
}

/// The current in a band: a time series and its mean.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Current {
    y_low: f64,
    y_high: f64,
    stride: u64,
    max_samples: usize,
    window: Option<f64>,
    /// Samples offered so far (for the stride).
    seen: u64,
    times: Vec<f64>,
    /// Per stored sample: sums of v_x and v_y over the band and its count.
    /// Sums, not means, so that windows weight every disk equally.
    sum_vx: Vec<f64>,
    sum_vy: Vec<f64>,
    counts: Vec<u32>,
    jx: SeriesMean,
    jy: SeriesMean,
    band_count: SeriesMean,
}

impl Current {
    /// A current accumulator for the band of `spec` in the system `info`.
    pub fn new(spec: &CurrentSpec, info: &SystemInfo) -> Self {
        let layers = info.n as f64 * info.diameter / info.width;
        Current {
            y_low: spec.y_low,
            y_high: spec.y_high.unwrap_or(layers * info.diameter),
            stride: spec.stride.max(1),
            max_samples: spec.max_samples,
            window: spec.window,
            seen: 0,
            times: Vec::new(),
            sum_vx: Vec::new(),
            sum_vy: Vec::new(),
            counts: Vec::new(),
            jx: SeriesMean::new(),
            jy: SeriesMean::new(),
            band_count: SeriesMean::new(),
        }
    }

    /// The band `[y_low, y_high)`.
    pub fn band(&self) -> (f64, f64) {
        (self.y_low, self.y_high)
    }

    /// The stored series averaged over consecutive windows of length
    /// `delta_t` starting at the first stored sample: per window,
    /// `j = (sum of v over band disks and samples) / (number of band disks
    /// summed over samples)`, the paper's `(1/N_s) sum sum v`. Columns: `time`
    /// (window centre), `j_x`, `j_y`, `samples`, `n_in_band` (mean per
    /// sample). The last window may be partial (see `samples`); windows
    /// without band disks have NaN currents. Table `current_windowed.csv`.
    pub fn windowed(&self, delta_t: f64) -> Table {
        let mut rows: Vec<Vec<f64>> = Vec::new();
        if let (Some(&t0), true) = (self.times.first(), delta_t > 0.0 && delta_t.is_finite()) {
            let mut current: Option<(u64, f64, f64, u64, u64)> = None;
            let flush = |rows: &mut Vec<Vec<f64>>, w: (u64, f64, f64, u64, u64)| {
                let (index, sx, sy, n, samples) = w;
                let (jx, jy) = if n > 0 {
                    (sx / n as f64, sy / n as f64)
                } else {
                    (f64::NAN, f64::NAN)
                };
                rows.push(vec![
                    t0 + (index as f64 + 0.5) * delta_t,
                    jx,
                    jy,
                    samples as f64,
                    n as f64 / samples as f64,
                ]);
            };
            for (i, &t) in self.times.iter().enumerate() {
                // The tiny slack keeps grid points that fall on a window edge
                // by round-off in the window they start.
                let index = ((t - t0) / delta_t + 1e-9).floor().max(0.0) as u64;
                match current.as_mut() {
                    Some(w) if w.0 == index => {
                        w.1 += self.sum_vx[i];
                        w.2 += self.sum_vy[i];
                        w.3 += u64::from(self.counts[i]);
                        w.4 += 1;
                    }
                    _ => {
                        if let Some(w) = current.take() {
                            flush(&mut rows, w);
                        }
                        current = Some((
                            index,
                            self.sum_vx[i],
                            self.sum_vy[i],
                            u64::from(self.counts[i]),
                            1,
                        ));
                    }
                }
            }
            if let Some(w) = current {
                flush(&mut rows, w);
            }
        }
        Table {
            name: "current_windowed.csv".to_string(),
            columns: ["time", "j_x", "j_y", "samples", "n_in_band"]
                .map(String::from)
                .to_vec(),
            rows,
        }
    }
}

impl Accumulator for Current {
    fn sample(&mut self, snapshot: &Snapshot<'_>) {
        let take = self.seen.is_multiple_of(self.stride);
        self.seen += 1;
        if !take {
            return;
        }
        let (mut sx, mut sy, mut n) = (0.0, 0.0, 0u32);
        for (r, v) in snapshot.positions.iter().zip(snapshot.velocities) {
            if r.y >= self.y_low && r.y < self.y_high {
                sx += v.x;
                sy += v.y;
                n += 1;
            }
        }
        if n > 0 {
            // A sample with an empty band has no current; it is left out of
            // the mean rather than counted as zero.
            self.jx.push(sx / f64::from(n));
            self.jy.push(sy / f64::from(n));
        }
        self.band_count.push(f64::from(n));
        if self.times.len() < self.max_samples {
            self.times.push(snapshot.time);
            self.sum_vx.push(sx);
            self.sum_vy.push(sy);
            self.counts.push(n);
        }
    }

    /// `current_x_mean`, `current_y_mean` (time averages of `j(t)` with
    /// block-average errors) and `current_band_count_mean`.
    fn estimates(&self, out: &mut BTreeMap<String, Estimate>) {
        out.insert("current_x_mean".into(), self.jx.estimate());
        out.insert("current_y_mean".into(), self.jy.estimate());
        out.insert("current_band_count_mean".into(), self.band_count.estimate());
    }

    /// `current.csv` (time, j_x, j_y, n_in_band) and, with a fixed window,
    /// `current_windowed.csv`.
    fn tables(&self, out: &mut Vec<Table>) {
        let rows = (0..self.times.len())
            .map(|i| {
                let n = f64::from(self.counts[i]);
                let (jx, jy) = if n > 0.0 {
                    (self.sum_vx[i] / n, self.sum_vy[i] / n)
                } else {
                    (f64::NAN, f64::NAN)
                };
                vec![self.times[i], jx, jy, n]
            })
            .collect();
        out.push(Table {
            name: "current.csv".to_string(),
            columns: ["time", "j_x", "j_y", "n_in_band"]
                .map(String::from)
                .to_vec(),
            rows,
        });
        if let Some(w) = self.window {
            out.push(self.windowed(w));
        }
    }
}

/// The time average of a scalar series with the crate's block-average
/// error ([`Blocking`]: Flyvbjerg-Petersen blocking with an automatic
/// plateau choice, O(log n) storage), as an [`Estimate`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct SeriesMean(Blocking);

impl SeriesMean {
    /// Empty.
    pub(crate) fn new() -> Self {
        SeriesMean(Blocking::new(1))
    }

    /// Adds one value of the series.
    pub(crate) fn push(&mut self, x: f64) {
        self.0.push(&[x]);
    }

    /// Mean of all values (NaN if none) and its block-average error (NaN
    /// with fewer than two values).
    pub(crate) fn estimate(&self) -> Estimate {
        Estimate {
            value: self.0.mean_of(0),
            error: self.0.error_of(0),
        }
    }
}

//! Dynamical structure factor `S(k, omega)` of the surface height (paper
//! Sec. III.G, Fig. 14) and its strongest peak.
//!
//! The paper's definition is
//! `S(k, w) = 1/(2 pi N_gx) int_{-T}^{T} sum_{i,j} <dh(x_i,t) dh(x_j,0)>_T
//! exp(-ik(x_i-x_j)) exp(iwt) dt`. By Wiener-Khinchin its estimate from one
//! record of `n_t` samples `dt` apart (length `T = n_t dt`) is the
//! periodogram
//!
//! `S(k_m, w_l) = dt / (2 pi N_gx n_t <w^2>) |sum_n w_n sum_i dh(x_i,t_n)
//! exp(-i k_m x_i + i w_l t_n)|^2`,
//!
//! with `k_m = 2 pi m / L_x`, `w_l = 2 pi l / T`, a time window `w_n`
//! (`<w^2>` its mean square, so that windowing keeps the power) and
//! `dh = h - <h>`. With this sign convention a wave `cos(k x - w t)` moving
//! towards +x appears at `(+k, +w)` and one moving towards -x at `(+k, -w)`;
//! both are reported for `k >= 0`. The transform is a plain 2D FFT (x is
//! periodic and needs no window).
//!
//! With `segments = K > 1` the record is cut into `K` consecutive segments
//! of `n_s = n_t / K` samples (a remainder at the end is dropped), each
//! segment's periodogram is computed as above with `n_s` for `n_t`, and
//! `S` is their mean (Welch's estimate without overlap): the frequency
//! resolution coarsens to `2 pi / (n_s dt)`, and every value gets an error,
//! the standard error of the mean over the segments. The peak's `k` and
//! `omega` get the jackknife error over the segments (the peak of each
//! leave-one-out mean) combined with the grid's quantisation error
//! `spacing / sqrt(12)`. `K = 1` (the default) is the paper's single
//! periodogram, with NaN errors.
//!
//! This is not a separate accumulator: it is computed at the end from the
//! pattern [`crate::surface::Surface`] stores, which it configures through
//! `[observables.surface.structure_factor]`.

use std::f64::consts::PI;

use rustfft::FftPlannerScalar;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use crate::{ObservablesError, Table};

/// The time window applied to each column before the transform.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeWindow {
    /// Rectangular: the paper's plain finite-time transform. A static
    /// surface profile stays exactly in `omega = 0`.
    #[default]
    None,
    /// Periodic Hann window `(1 - cos(2 pi n / n_t))/2`: less leakage from a
    /// slow drift, but a static profile leaks into `l = +-1`.
    Hann,
}

/// What is subtracted from `h` before the transform.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MeanRemoval {
    /// The mean over all columns and times (the paper's `dh = h - <h>`):
    /// only `S(0, 0)` changes.
    #[default]
    Global,
    /// Each column's own time mean: removes the static profile, so that
    /// `S(k, 0) = 0` for every `k` and nothing static can leak.
    Column,
}

/// The `[observables.surface.structure_factor]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StructureFactorSpec {
    /// Compute `S(k, omega)` at all.
    pub enabled: bool,
    /// Largest `m` of `k = 2 pi m / L_x` in the table and the peak search
    /// (capped at `N_gx / 2`).
    pub k_max_index: usize,
    /// Largest `l` of `omega = 2 pi l / T` in the table and the peak search
    /// (default and cap: the Nyquist index `n_t / 2`).
    pub omega_max_index: Option<usize>,
    /// Time window.
    pub window: TimeWindow,
    /// Mean removal.
    pub subtract: MeanRemoval,
    /// Number of segments averaged (1: the paper's single periodogram).
    pub segments: usize,
}

impl Default for StructureFactorSpec {
    fn default() -> Self {
        StructureFactorSpec {
            enabled: true,
            k_max_index: 20,
            omega_max_index: None,
            window: TimeWindow::None,
            subtract: MeanRemoval::Global,
            segments: 1,
        }
    }
}

impl StructureFactorSpec {
    /// Checks ranges; keys are named `observables.surface.structure_factor.<key>`.
    pub fn validate(&self) -> Result<(), ObservablesError> {
        let key = |k: &str| format!("observables.surface.structure_factor.{k}");
        if self.k_max_index == 0 {
            return Err(ObservablesError::out_of_range(
                key("k_max_index"),
                self.k_max_index,
                ">= 1",
            ));
        }
        if self.omega_max_index == Some(0) {
            return Err(ObservablesError::out_of_range(
                key("omega_max_index"),
                0,
                ">= 1",
            ));
        }
        if self.segments == 0 {
            return Err(ObservablesError::out_of_range(key("segments"), 0, ">= 1"));
        }
        Ok(())
    }
}

/// The strongest peak of `S` away from `k = 0` and `omega = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// Index `m` of `k = 2 pi m / L_x` (>= 1).
    pub m: usize,
    /// Index `l` of `|omega| = 2 pi l / T` (>= 1).
    pub l: usize,
    /// `k_max`.
    pub k: f64,
    /// `omega_max` (>= 0).
    pub omega: f64,
    /// `S(k, omega) + S(k, -omega)` there.
    pub s: f64,
    /// Errors of `k`, `omega` and `s` (NaN with one segment).
    pub k_err: f64,
    /// See `k_err`.
    pub omega_err: f64,
    /// See `k_err`.
    pub s_err: f64,
    /// +1 if the wave moves towards +x (`S(k, omega) >= S(k, -omega)`), else -1.
    pub direction: f64,
}

/// `S(k, omega)` on the grid `m = 0..=m_max`, `l = -l_max..=l_max`.
#[derive(Clone, Debug, PartialEq)]
pub struct StructureFactor {
    dk: f64,
    domega: f64,
    m_max: usize,
    l_max: usize,
    /// Samples per segment.
    n_s: usize,
    /// `S(k_m, +omega_l)`, row-major in `m` then `l = 0..=l_max`.
    plus: Vec<f64>,
    /// `S(k_m, -omega_l)`, same layout.
    minus: Vec<f64>,
    /// Standard errors of `plus`, `minus` and the folded values over the
    /// segments (NaN with one segment).
    plus_err: Vec<f64>,
    minus_err: Vec<f64>,
    folded_err: Vec<f64>,
    /// Each segment's folded values, for the peak's jackknife.
    folded_segments: Vec<Vec<f64>>,
}

impl StructureFactor {
    /// `S(k, omega)` of a pattern `heights[n * n_x + i] = h(x_i, t_n)` on
    /// `n_x` columns of a box of width `width`, sampled `dt` apart. `None`
    /// if there are fewer than two columns, fewer than two samples per
    /// segment, or `dt <= 0`.
    pub fn compute(
        spec: &StructureFactorSpec,
        heights: &[f64],
        n_x: usize,
        width: f64,
        dt: f64,
    ) -> Option<Self> {
        let segments = spec.segments.max(1);
        let n_s = heights.len() / n_x.max(1) / segments;
        if n_x < 2 || n_s < 2 || dt.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        let n_t = n_s * segments;
        let heights = &heights[..n_t * n_x];
        let m_max = spec.k_max_index.min(n_x / 2);
        let l_max = spec
            .omega_max_index
            .unwrap_or(usize::MAX)
            .min(n_s / 2)
            .max(1);

        // Mean removal, over the whole record used.
        let mut offsets = vec![0.0; n_x];
        match spec.subtract {
            MeanRemoval::Global => {
                let mean = heights.iter().sum::<f64>() / heights.len() as f64;
                offsets.fill(mean);
            }
            MeanRemoval::Column => {
                for row in heights.chunks_exact(n_x) {
                    for (o, h) in offsets.iter_mut().zip(row) {
                        *o += h;
                    }
                }
                for o in &mut offsets {
                    *o /= n_t as f64;
                }
            }
        }
        let window: Vec<f64> = (0..n_s)
            .map(|n| match spec.window {
                TimeWindow::None => 1.0,
                TimeWindow::Hann => 0.5 * (1.0 - (2.0 * PI * n as f64 / n_s as f64).cos()),
            })
            .collect();
        let w2 = window.iter().map(|w| w * w).sum::<f64>() / n_s as f64;

        let mut planner = FftPlannerScalar::<f64>::new();
        // Along x: forward FFT, exp(-i k x). The half-cell offset of x_i only
        // multiplies by a phase, which |.|^2 drops.
        let fft_x = planner.plan_fft_forward(n_x);
        // Along t: exp(+i w t) is rustfft's (unnormalised) inverse.
        let fft_t = planner.plan_fft_inverse(n_s);
        let norm = dt / (2.0 * PI * n_x as f64 * n_s as f64 * w2);
        let cells = (m_max + 1) * (l_max + 1);
        let mut row = vec![Complex::new(0.0, 0.0); n_x];
        let mut columns = vec![Complex::new(0.0, 0.0); (m_max + 1) * n_s];
        // Per segment: S(k, +w), S(k, -w) and the folded values.
        let mut per_segment: [Vec<Vec<f64>>; 3] = Default::default();
        for segment in heights.chunks_exact(n_s * n_x) {
            for (n, hs) in segment.chunks_exact(n_x).enumerate() {
                for ((c, h), o) in row.iter_mut().zip(hs).zip(&offsets) {
                    *c = Complex::new((h - o) * window[n], 0.0);
                }
                fft_x.process(&mut row);
                for m in 0..=m_max {
                    columns[m * n_s + n] = row[m];
                }
            }
            let mut values: [Vec<f64>; 3] = Default::default();
            for col in columns.chunks_exact_mut(n_s) {
                fft_t.process(col);
                for l in 0..=l_max {
                    let p = norm * col[l].norm_sqr();
                    let q = norm * col[(n_s - l) % n_s].norm_sqr();
                    values[0].push(p);
                    values[1].push(q);
                    values[2].push(fold(p, q, l, n_s));
                }
            }
            for (all, v) in per_segment.iter_mut().zip(values) {
                all.push(v);
            }
        }
        let [plus, minus, _] = per_segment.each_ref().map(|v| mean_over(v, cells));
        let [plus_err, minus_err, folded_err] = per_segment
            .each_ref()
            .map(|v| standard_error_over(v, cells));
        let [_, _, folded_segments] = per_segment;
        Some(StructureFactor {
            dk: 2.0 * PI / width,
            domega: 2.0 * PI / (n_s as f64 * dt),
            m_max,
            l_max,
            n_s,
            plus,
            minus,
            plus_err,
            minus_err,
            folded_err,
            folded_segments,
        })
    }

    /// `S(k, omega)` of a record whose rows `n` (of `n_x` heights each) were
    /// sampled at `times[n]`, taken as uniform: `dt = (t_last - t_first) /
    /// (n_t - 1)`. `None` for fewer than two samples, or as [`Self::compute`].
    pub fn of_record(
        spec: &StructureFactorSpec,
        times: &[f64],
        heights: &[f64],
        n_x: usize,
        width: f64,
    ) -> Option<Self> {
        let n_t = times.len();
        if n_t < 2 {
            return None;
        }
        let dt = (times[n_t - 1] - times[0]) / (n_t - 1) as f64;
        Self::compute(spec, heights, n_x, width, dt)
    }

    /// A stored pattern's `(time, h)` rows, time-major with `n_x` columns
    /// per sample (as `surface_pattern.csv` holds them), as the sample times,
    /// the heights and `n_x` for [`Self::of_record`]. `None` if empty or if
    /// the samples do not all have the same number of columns.
    pub fn record_of_rows(
        rows: impl IntoIterator<Item = (f64, f64)>,
    ) -> Option<(Vec<f64>, Vec<f64>, usize)> {
        let mut times: Vec<f64> = Vec::new();
        let mut heights = Vec::new();
        for (time, h) in rows {
            if times.last() != Some(&time) {
                times.push(time);
            }
            heights.push(h);
        }
        if times.is_empty() || heights.len() % times.len() != 0 {
            return None;
        }
        let n_x = heights.len() / times.len();
        Some((times, heights, n_x))
    }

    /// Wavenumber of index `m`.
    pub fn k(&self, m: usize) -> f64 {
        self.dk * m as f64
    }

    /// Angular frequency of index `l`.
    pub fn omega(&self, l: usize) -> f64 {
        self.domega * l as f64
    }

    /// `S(k_m, omega_l)` for signed `l`, `|l| <= l_max`, `m <= m_max`.
    pub fn s(&self, m: usize, l: i64) -> f64 {
        let i = m * (self.l_max + 1) + l.unsigned_abs() as usize;
        if l >= 0 { self.plus[i] } else { self.minus[i] }
    }

    /// `S(k, omega) + S(k, -omega)`: the power at `|omega|` from waves of
    /// both directions (`S(k, 0)` itself at `omega = 0` and at the Nyquist
    /// frequency, which are one bin each).
    pub fn folded(&self, m: usize, l: usize) -> f64 {
        let i = m * (self.l_max + 1) + l;
        fold(self.plus[i], self.minus[i], l, self.n_s)
    }

    /// The standard error of [`Self::folded`] (NaN with one segment).
    pub fn folded_error(&self, m: usize, l: usize) -> f64 {
        self.folded_err[m * (self.l_max + 1) + l]
    }

    /// The largest `l` of the grid.
    pub fn omega_max_index(&self) -> usize {
        self.l_max
    }

    /// Number of segments averaged.
    pub fn segments(&self) -> usize {
        self.folded_segments.len()
    }

    /// The strongest peak of [`Self::folded`] over `1 <= m <= m_max`,
    /// `1 <= l <= l_max` (the first in `m`, then `l`, on ties), with the
    /// errors of the module doc.
    pub fn peak(&self) -> Option<Peak> {
        let (m, l) = self.argmax(|i| self.folded_at_index(i))?;
        let i = m * (self.l_max + 1) + l;
        let (k_err, omega_err) = self.peak_position_errors();
        Some(Peak {
            m,
            l,
            k: self.k(m),
            omega: self.omega(l),
            s: self.folded(m, l),
            k_err,
            omega_err,
            s_err: self.folded_err[i],
            direction: if self.plus[i] >= self.minus[i] {
                1.0
            } else {
                -1.0
            },
        })
    }

    fn folded_at_index(&self, i: usize) -> f64 {
        self.folded(i / (self.l_max + 1), i % (self.l_max + 1))
    }

    /// `(m, l)` of the largest `value(index)` over `m, l >= 1`, the first on
    /// ties.
    fn argmax(&self, value: impl Fn(usize) -> f64) -> Option<(usize, usize)> {
        let mut best: Option<(usize, usize, f64)> = None;
        for m in 1..=self.m_max {
            for l in 1..=self.l_max {
                let s = value(m * (self.l_max + 1) + l);
                if best.is_none_or(|b| s > b.2) {
                    best = Some((m, l, s));
                }
            }
        }
        best.map(|(m, l, _)| (m, l))
    }

    /// Jackknife errors of the peak's `k` and `omega` over the segments,
    /// each combined with its grid spacing / sqrt(12); NaN with one segment.
    fn peak_position_errors(&self) -> (f64, f64) {
        let k = self.folded_segments.len();
        if k < 2 {
            return (f64::NAN, f64::NAN);
        }
        let kf = k as f64;
        let total: Vec<f64> = (0..self.plus.len())
            .map(|i| self.folded_segments.iter().map(|f| f[i]).sum())
            .collect();
        let mut peaks = Vec::with_capacity(k);
        for left_out in &self.folded_segments {
            if let Some((m, l)) = self.argmax(|i| (total[i] - left_out[i]) / (kf - 1.0)) {
                peaks.push((self.k(m), self.omega(l)));
            }
        }
        let jackknife = |x: &dyn Fn(&(f64, f64)) -> f64| {
            let mean = peaks.iter().map(x).sum::<f64>() / kf;
            ((kf - 1.0) / kf * peaks.iter().map(|p| (x(p) - mean).powi(2)).sum::<f64>()).sqrt()
        };
        let quantisation = |spacing: f64| spacing * spacing / 12.0;
        (
            (jackknife(&|p| p.0).powi(2) + quantisation(self.dk)).sqrt(),
            (jackknife(&|p| p.1).powi(2) + quantisation(self.domega)).sqrt(),
        )
    }

    /// Table `structure_factor.csv`, long format, `k >= 0`, `omega >= 0`:
    /// `k, omega, s` (folded), `s_plus = S(k, +omega)` (waves towards +x),
    /// `s_minus = S(k, -omega)` (towards -x), each followed by its error
    /// (NaN with one segment).
    pub fn table(&self) -> Table {
        let mut rows = Vec::with_capacity((self.m_max + 1) * (self.l_max + 1));
        for m in 0..=self.m_max {
            for l in 0..=self.l_max {
                let i = m * (self.l_max + 1) + l;
                rows.push(vec![
                    self.k(m),
                    self.omega(l),
                    self.folded(m, l),
                    self.folded_err[i],
                    self.plus[i],
                    self.plus_err[i],
                    self.minus[i],
                    self.minus_err[i],
                ]);
            }
        }
        Table {
            name: "structure_factor.csv".to_string(),
            columns: [
                "k",
                "omega",
                "s",
                "s_err",
                "s_plus",
                "s_plus_err",
                "s_minus",
                "s_minus_err",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        }
    }
}

/// `S(k, +omega_l) + S(k, -omega_l)`, except at `omega = 0` and at the
/// Nyquist frequency of `n_s` samples, which are one bin each.
fn fold(plus: f64, minus: f64, l: usize, n_s: usize) -> f64 {
    if l == 0 || 2 * l == n_s {
        plus
    } else {
        plus + minus
    }
}

/// Per cell, the mean over segments.
fn mean_over(segments: &[Vec<f64>], cells: usize) -> Vec<f64> {
    let k = segments.len() as f64;
    (0..cells)
        .map(|i| segments.iter().map(|v| v[i]).sum::<f64>() / k)
        .collect()
}

/// Per cell, the standard error of the mean over segments (two passes);
/// NaN for one segment.
fn standard_error_over(segments: &[Vec<f64>], cells: usize) -> Vec<f64> {
    let k = segments.len() as f64;
    if segments.len() < 2 {
        return vec![f64::NAN; cells];
    }
    mean_over(segments, cells)
        .iter()
        .enumerate()
        .map(|(i, mean)| {
            let ss: f64 = segments.iter().map(|v| (v[i] - mean).powi(2)).sum();
            (ss / (k - 1.0) / k).sqrt()
        })
        .collect()
}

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
//! This is not a separate accumulator: it is computed at the end from the
//! pattern [`crate::surface::Surface`] stores, which it configures through
//! `[observables.surface.structure_factor]`.

use std::f64::consts::PI;

use rustfft::FftPlannerScalar;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use crate::current::out_of_range;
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
}

impl Default for StructureFactorSpec {
    fn default() -> Self {
        StructureFactorSpec {
            enabled: true,
            k_max_index: 20,
            omega_max_index: None,
            window: TimeWindow::None,
            subtract: MeanRemoval::Global,
        }
    }
}

impl StructureFactorSpec {
    /// Checks ranges; keys are named `observables.surface.structure_factor.<key>`.
    pub fn validate(&self) -> Result<(), ObservablesError> {
        let key = |k: &str| format!("observables.surface.structure_factor.{k}");
        if self.k_max_index == 0 {
            return Err(out_of_range(key("k_max_index"), self.k_max_index, ">= 1"));
        }
        if self.omega_max_index == Some(0) {
            return Err(out_of_range(key("omega_max_index"), 0, ">= 1"));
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
    n_t: usize,
    /// `S(k_m, +omega_l)`, row-major in `m` then `l = 0..=l_max`.
    plus: Vec<f64>,
    /// `S(k_m, -omega_l)`, same layout.
    minus: Vec<f64>,
}

impl StructureFactor {
    /// `S(k, omega)` of a pattern `heights[n * n_x + i] = h(x_i, t_n)` on
    /// `n_x` columns of a box of width `width`, sampled `dt` apart. `None`
    /// if there are fewer than two samples or columns, or `dt <= 0`.
    pub fn compute(
        spec: &StructureFactorSpec,
        heights: &[f64],
        n_x: usize,
        width: f64,
        dt: f64,
    ) -> Option<Self> {
        if n_x < 2
            || heights.len() < 2 * n_x
            || dt.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            return None;
        }
        let n_t = heights.len() / n_x;
        let heights = &heights[..n_t * n_x];
        let m_max = spec.k_max_index.min(n_x / 2);
        let l_max = spec
            .omega_max_index
            .unwrap_or(usize::MAX)
            .min(n_t / 2)
            .max(1);

        // Mean removal.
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
        let window: Vec<f64> = (0..n_t)
            .map(|n| match spec.window {
                TimeWindow::None => 1.0,
                TimeWindow::Hann => 0.5 * (1.0 - (2.0 * PI * n as f64 / n_t as f64).cos()),
            })
            .collect();
        let w2 = window.iter().map(|w| w * w).sum::<f64>() / n_t as f64;

        let mut planner = FftPlannerScalar::<f64>::new();
        // Along x: forward FFT, exp(-i k x). The half-cell offset of x_i only
        // multiplies by a phase, which |.|^2 drops.
        let fft_x = planner.plan_fft_forward(n_x);
        // Along t: exp(+i w t) is rustfft's (unnormalised) inverse.
        let fft_t = planner.plan_fft_inverse(n_t);
        let mut row = vec![Complex::new(0.0, 0.0); n_x];
        let mut columns = vec![Complex::new(0.0, 0.0); (m_max + 1) * n_t];
        for (n, hs) in heights.chunks_exact(n_x).enumerate() {
            for ((c, h), o) in row.iter_mut().zip(hs).zip(&offsets) {
                *c = Complex::new((h - o) * window[n], 0.0);
            }
            fft_x.process(&mut row);
            for m in 0..=m_max {
                columns[m * n_t + n] = row[m];
            }
        }
        let norm = dt / (2.0 * PI * n_x as f64 * n_t as f64 * w2);
        let mut plus = Vec::with_capacity((m_max + 1) * (l_max + 1));
        let mut minus = Vec::with_capacity((m_max + 1) * (l_max + 1));
        for col in columns.chunks_exact_mut(n_t) {
            fft_t.process(col);
            for l in 0..=l_max {
                plus.push(norm * col[l].norm_sqr());
                minus.push(norm * col[(n_t - l) % n_t].norm_sqr());
            }
        }
        Some(StructureFactor {
            dk: 2.0 * PI / width,
            domega: 2.0 * PI / (n_t as f64 * dt),
            m_max,
            l_max,
            n_t,
            plus,
            minus,
        })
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
        if l == 0 || 2 * l == self.n_t {
            self.plus[i]
        } else {
            self.plus[i] + self.minus[i]
        }
    }

    /// The strongest peak of [`Self::folded`] over `1 <= m <= m_max`,
    /// `1 <= l <= l_max` (the first in `m`, then `l`, on ties).
    pub fn peak(&self) -> Option<Peak> {
        let mut best: Option<Peak> = None;
        for m in 1..=self.m_max {
            for l in 1..=self.l_max {
                let s = self.folded(m, l);
                if best.is_none_or(|b| s > b.s) {
                    let i = m * (self.l_max + 1) + l;
                    best = Some(Peak {
                        m,
                        l,
                        k: self.k(m),
                        omega: self.omega(l),
                        s,
                        direction: if self.plus[i] >= self.minus[i] {
                            1.0
                        } else {
                            -1.0
                        },
                    });
                }
            }
        }
        best
    }

    /// Table `structure_factor.csv`, long format, `k >= 0`, `omega >= 0`:
    /// `k, omega, s` (folded), `s_plus = S(k, +omega)` (waves towards +x),
    /// `s_minus = S(k, -omega)` (towards -x).
    pub fn table(&self) -> Table {
        let mut rows = Vec::with_capacity((self.m_max + 1) * (self.l_max + 1));
        for m in 0..=self.m_max {
            for l in 0..=self.l_max {
                let i = m * (self.l_max + 1) + l;
                rows.push(vec![
                    self.k(m),
                    self.omega(l),
                    self.folded(m, l),
                    self.plus[i],
                    self.minus[i],
                ]);
            }
        }
        Table {
            name: "structure_factor.csv".to_string(),
            columns: ["k", "omega", "s", "s_plus", "s_minus"]
                .map(String::from)
                .to_vec(),
            rows,
        }
    }
}

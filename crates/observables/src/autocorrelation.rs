//! Correlation times of a sampled series, for a time series stored whole
//! (the current of Fig. 13, `current.csv`): the normalised
//! autocorrelation function C(t)/C(0), the time it first falls below 1/e,
//! its first zero (the time over which the series keeps its sign on
//! average, after which it reverses: the paper's "feedback"), and its
//! integral up to that zero. Errors are the jackknife's over segments of
//! the series: each replicate drops the lag products whose first sample
//! lies in one segment, so a product straddling two segments is kept and
//! lags longer than a segment are measured. A series correlated over T
//! needs segments much longer than T for the errors to mean anything.
//!
//! Non-finite samples (an empty band has no current) are missing: every
//! product that touches one is left out.

use crate::Estimate;

/// Correlation times of a series, in the units of its sampling interval.
#[derive(Clone, Debug, PartialEq)]
pub struct CorrelationTimes {
    /// The time C(t)/C(0) first falls below 1/e.
    pub e_fold: Estimate,
    /// The time C(t) first reaches zero; NaN with a NaN error if it does
    /// not within the lags searched.
    pub first_zero: Estimate,
    /// ∫ C(t)/C(0) dt from 0 to the first zero (trapezoids).
    pub integrated: Estimate,
    /// Segments of the jackknife.
    pub segments: usize,
    /// The sampling interval.
    pub dt: f64,
    /// C(t)/C(0) of the whole series at lags 0, dt, 2 dt, ... up to the
    /// last lag searched.
    pub curve: Vec<f64>,
}

/// The correlation times of `x` sampled every `dt`, with jackknife errors
/// over `segments` (at least 2) segments, searching lags up to `max_lag`
/// samples. `None` if fewer than `2 * segments` samples are finite or the
/// series is constant.
pub fn correlation_times(
    x: &[f64],
    dt: f64,
    segments: usize,
    max_lag: usize,
) -> Option<CorrelationTimes> {
    let k = segments.max(2);
    let finite: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.len() < 2 * k {
        return None;
    }
    let mean = finite.iter().sum::<f64>() / finite.len() as f64;
    let y: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let n = y.len();
    let seg_len = n.div_ceil(k);
    // Crossings of the full function (index k) and of each replicate.
    let mut tracks = vec![Track::default(); k + 1];
    let mut c0 = vec![0.0; k + 1];
    let mut curve = Vec::new();
    let max_lag = max_lag.min(n - 1);
    for lag in 0..=max_lag {
        let (s, c) = lag_products(&y, lag, seg_len, k);
        let (s_all, c_all): (f64, f64) = (s.iter().sum(), c.iter().sum());
        let mut done = true;
        for (r, track) in tracks.iter_mut().enumerate() {
            let (sr, cr) = if r == k {
                (s_all, c_all)
            } else {
                (s_all - s[r], c_all - c[r])
            };
            if cr == 0.0 {
                continue;
            }
            let value = sr / cr;
            if lag == 0 {
                if value <= 0.0 {
                    return None;
                }
                c0[r] = value;
            }
            track.push(lag as f64 * dt, value / c0[r]);
            if r == k {
                curve.push(value / c0[r]);
            }
            done &= track.zero.is_some();
        }
        if done {
            break;
        }
    }
    let estimate = |get: fn(&Track) -> Option<f64>| -> Estimate {
        let value = get(&tracks[k]).unwrap_or(f64::NAN);
        let reps: Option<Vec<f64>> = tracks[..k].iter().map(get).collect();
        let error = reps.map_or(f64::NAN, |r| jackknife_error(&r));
        Estimate { value, error }
    };
    Some(CorrelationTimes {
        e_fold: estimate(|t| t.e_fold),
        first_zero: estimate(|t| t.zero),
        integrated: estimate(|t| t.zero.map(|_| t.integral)),
        segments: k,
        dt,
        curve,
    })
}

/// Per segment (by the first sample of each pair), the sum of the lag
/// products `y[i] y[i + lag]` and their count.
fn lag_products(y: &[f64], lag: usize, seg_len: usize, k: usize) -> (Vec<f64>, Vec<f64>) {
    let mut s = vec![0.0; k];
    let mut c = vec![0.0; k];
    let end = y.len() - lag;
    for seg in 0..k {
        let lo = seg * seg_len;
        let hi = ((seg + 1) * seg_len).min(end);
        let (mut sum, mut count) = (0.0, 0.0);
        for i in lo..hi {
            let p = y[i] * y[i + lag];
            if p.is_finite() {
                sum += p;
                count += 1.0;
            }
        }
        s[seg] = sum;
        c[seg] = count;
    }
    (s, c)
}

/// One normalised autocorrelation function read lag by lag.
#[derive(Clone, Debug, Default)]
struct Track {
    last: Option<(f64, f64)>,
    e_fold: Option<f64>,
    zero: Option<f64>,
    integral: f64,
}

impl Track {
    fn push(&mut self, t: f64, r: f64) {
        if self.zero.is_some() {
            return;
        }
        if let Some((t0, r0)) = self.last {
            let cross = |level: f64| t0 + (r0 - level) / (r0 - r) * (t - t0);
            if self.e_fold.is_none() && r < (-1.0f64).exp() {
                self.e_fold = Some(cross((-1.0f64).exp()));
            }
            if r <= 0.0 {
                let tz = cross(0.0);
                self.integral += 0.5 * r0 * (tz - t0);
                self.zero = Some(tz);
                return;
            }
            self.integral += 0.5 * (r0 + r) * (t - t0);
        }
        self.last = Some((t, r));
    }
}

/// The jackknife's standard error of leave-one-out estimates.
fn jackknife_error(reps: &[f64]) -> f64 {
    let k = reps.len() as f64;
    let mean = reps.iter().sum::<f64>() / k;
    ((k - 1.0) / k * reps.iter().map(|r| (r - mean).powi(2)).sum::<f64>()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn ar1(phi: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut x = 0.0;
        (0..n)
            .map(|_| {
                // Uniform noise of unit variance: the ACF is phi^t whatever its law.
                let e: f64 = (rng.random::<f64>() - 0.5) * 12f64.sqrt();
                x = phi * x + e;
                x
            })
            .collect()
    }

    #[test]
    fn a_sine_wave_crosses_zero_at_a_quarter_period() {
        // C(t) = cos(2 pi t / P): zero at P/4, 1/e at acos(1/e) P / 2 pi,
        // integral P / 2 pi.
        let p = 40.0;
        let x: Vec<f64> = (0..40_000)
            .map(|i| (std::f64::consts::TAU * i as f64 / p).sin())
            .collect();
        let c = correlation_times(&x, 0.5, 8, 1000).unwrap();
        let dt = 0.5;
        assert!((c.first_zero.value - dt * p / 4.0).abs() < 1e-3, "{c:?}");
        let e = dt * (-1.0f64).exp().acos() * p / std::f64::consts::TAU;
        assert!((c.e_fold.value - e).abs() < 0.01 * e, "{c:?}");
        let i = dt * p / std::f64::consts::TAU;
        assert!((c.integrated.value - i).abs() < 0.01 * i, "{c:?}");
        assert!(c.first_zero.error < 1e-3);
    }

    #[test]
    fn the_e_fold_time_of_ar1_is_found_and_its_error_covers_repeats() {
        // phi = 0.95: C(t) = phi^t, e-fold time -1/ln(phi) = 19.5 samples.
        let phi: f64 = 0.95;
        let truth = -1.0 / phi.ln();
        let runs: Vec<CorrelationTimes> = (0..24)
            .map(|s| correlation_times(&ar1(phi, 40_000, 100 + s), 1.0, 8, 2000).unwrap())
            .collect();
        let z2: f64 = runs
            .iter()
            .map(|c| ((c.e_fold.value - truth) / c.e_fold.error).powi(2))
            .sum::<f64>()
            / runs.len() as f64;
        // <z^2> of 24 unit normals lies in [0.45, 1.75] with ~99 % chance
        // (chi^2_24 / 24); a jackknife over 8 segments has 7 degrees of
        // freedom, widening that, so [0.3, 2.5].
        assert!((0.3..2.5).contains(&z2), "<z^2> = {z2}");
    }

    #[test]
    fn missing_samples_are_left_out_not_read_as_zero() {
        let mut x: Vec<f64> = (0..8000)
            .map(|i| (std::f64::consts::TAU * i as f64 / 100.0).sin())
            .collect();
        for i in (0..8000).step_by(7) {
            x[i] = f64::NAN;
        }
        let c = correlation_times(&x, 1.0, 4, 500).unwrap();
        assert!((c.first_zero.value - 25.0).abs() < 0.05, "{c:?}");
    }

    #[test]
    fn a_constant_or_short_series_has_no_times() {
        assert!(correlation_times(&[1.0; 100], 1.0, 4, 10).is_none());
        assert!(correlation_times(&[1.0, 2.0, 3.0], 1.0, 4, 10).is_none());
    }
}

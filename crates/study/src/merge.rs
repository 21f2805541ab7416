//! Merging the replicas of one sweep value into a mean and a standard error.
//!
//! Each replica k gives x_k with a block-average error e_k (its own run's
//! estimate of the error of x_k). The mean over K replicas is the plain
//! mean; its error is the larger of two estimates of the same thing:
//!
//! - from the block errors: sqrt(sum e_k^2) / K (exact if the e_k are);
//! - from the spread: s / sqrt(K), s the sample standard deviation of the
//!   x_k (needs K >= 2; unbiased whatever the runs' correlation times, but
//!   itself noisy for small K).
//!
//! Taking the larger guards against block errors that are too small (runs
//! short for their correlation time, where blocking gives a lower bound)
//! without trusting a two-replica spread alone. With one replica the error
//! is that replica's block error (unknown if it has none).

/// A merged estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Merged {
    /// Mean over the replicas with a finite value.
    pub mean: f64,
    /// Standard error of the mean (NaN if unknown).
    pub error: f64,
    /// Replicas that had a finite value.
    pub count: usize,
}

/// Merges (value, error) pairs; NaN values are left out, NaN errors make
/// the block-error estimate unknown (the spread may still give one).
pub fn merge(samples: &[(f64, f64)]) -> Merged {
    let xs: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .filter(|(v, _)| v.is_finite())
        .collect();
    let k = xs.len();
    if k == 0 {
        return Merged {
            mean: f64::NAN,
            error: f64::NAN,
            count: 0,
        };
    }
    let kf = k as f64;
    let mean = xs.iter().map(|(v, _)| v).sum::<f64>() / kf;
    let block = if xs.iter().all(|(_, e)| e.is_finite()) {
        xs.iter().map(|(_, e)| e * e).sum::<f64>().sqrt() / kf
    } else {
        f64::NAN
    };
    let spread = if k >= 2 {
        let var = xs.iter().map(|(v, _)| (v - mean).powi(2)).sum::<f64>() / (kf - 1.0);
        (var / kf).sqrt()
    } else {
        f64::NAN
    };
    let error = match (block.is_finite(), spread.is_finite()) {
        (true, true) => block.max(spread),
        (true, false) => block,
        (false, true) => spread,
        (false, false) => f64::NAN,
    };
    Merged {
        mean,
        error,
        count: k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_replica_keeps_its_error() {
        let m = merge(&[(2.0, 0.1)]);
        assert_eq!((m.mean, m.error, m.count), (2.0, 0.1, 1));
        assert!(merge(&[(2.0, f64::NAN)]).error.is_nan());
    }

    #[test]
    fn consistent_replicas_use_the_block_errors() {
        // Spread s = 0.1 (values 1.0 +- 0.1): s/sqrt(2) = 0.0707; block
        // errors 0.2 each: sqrt(0.08)/2 = 0.1414, the larger.
        let m = merge(&[(0.9, 0.2), (1.1, 0.2)]);
        assert!((m.mean - 1.0).abs() < 1e-15);
        assert!((m.error - 0.08f64.sqrt() / 2.0).abs() < 1e-15);
    }

    #[test]
    fn scattered_replicas_use_the_spread() {
        // Values 0, 1, 2, 3: mean 1.5, s^2 = 5/3, error sqrt(5/12); the
        // block errors (0.01) are far too small.
        let m = merge(&[(0.0, 0.01), (1.0, 0.01), (2.0, 0.01), (3.0, 0.01)]);
        assert!((m.mean - 1.5).abs() < 1e-15);
        assert!((m.error - (5.0f64 / 12.0).sqrt()).abs() < 1e-15);
        assert_eq!(m.count, 4);
    }

    #[test]
    fn missing_values_are_left_out() {
        let m = merge(&[(f64::NAN, 0.1), (4.0, 0.3)]);
        assert_eq!((m.mean, m.error, m.count), (4.0, 0.3, 1));
        let m = merge(&[(1.0, f64::NAN), (3.0, f64::NAN)]);
        assert_eq!(m.mean, 2.0);
        assert!(
            (m.error - 1.0).abs() < 1e-15,
            "spread alone: s = sqrt 2, /sqrt 2"
        );
        assert!(merge(&[]).mean.is_nan());
    }
}

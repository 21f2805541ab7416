//! Statistics shared by the test binaries: moment z-scores, the normal CDF
//! and the Kolmogorov-Smirnov test.

// Each test binary uses a different subset of these helpers.
#![allow(dead_code)]

use edisks_bath::{Rng, rng_from_seed};

/// The generator of a test, from a fixed seed.
pub fn rng(seed: u64) -> Rng {
    rng_from_seed(seed)
}

/// z-score of the sample mean of `values` against the exact mean `mean`,
/// whose exact variance is `variance` (the standard error is exact, not
/// estimated, so the threshold is analytic).
pub fn z_mean(values: &[f64], mean: f64, variance: f64) -> f64 {
    let n = values.len() as f64;
    let sum: f64 = values.iter().sum();
    (sum / n - mean) / (variance / n).sqrt()
}

/// z-score of the sample k-th raw moment against the exact moments
/// `m_k` = E X^k and `m_2k` = E X^2k.
pub fn z_moment(samples: &[f64], k: i32, m_k: f64, m_2k: f64) -> f64 {
    let powers: Vec<f64> = samples.iter().map(|x| x.powi(k)).collect();
    z_mean(&powers, m_k, m_2k - m_k * m_k)
}

/// Sample correlation coefficient of paired values.
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let ma = a.iter().sum::<f64>() / n;
    let mb = b.iter().sum::<f64>() / n;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// erf x by the all-positive series
/// erf x = (2/sqrt pi) e^{-x^2} sum_n 2^n x^{2n+1} / (1 3 5 ... (2n+1)),
/// which has no cancellation: relative accuracy near 1e-15 for every x it is
/// used at here (|x| < 7).
pub fn erf(x: f64) -> f64 {
    let a = x.abs();
    if a > 7.0 {
        return x.signum();
    }
    let (mut term, mut sum, mut n) = (a, a, 0.0);
    while term > 1e-17 * sum {
        n += 1.0;
        term *= 2.0 * a * a / (2.0 * n + 1.0);
        sum += term;
    }
    let value = 2.0 / std::f64::consts::PI.sqrt() * (-a * a).exp() * sum;
    value.min(1.0).copysign(x)
}

/// The normal CDF with mean 0 and standard deviation `sigma` (accurate in
/// absolute terms, which is what a KS distance needs).
pub fn normal_cdf(x: f64, sigma: f64) -> f64 {
    0.5 * (1.0 + erf(x / (sigma * std::f64::consts::SQRT_2)))
}

/// The Rayleigh CDF 1 - exp(-v^2 / 2 sigma^2), v >= 0.
pub fn rayleigh_cdf(v: f64, sigma: f64) -> f64 {
    -(-(v * v) / (2.0 * sigma * sigma)).exp_m1()
}

/// Kolmogorov-Smirnov distance D_n between the samples and `cdf`.
pub fn ks_distance(samples: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    let mut d: f64 = 0.0;
    for (i, &x) in sorted.iter().enumerate() {
        let f = cdf(x);
        d = d.max((i as f64 + 1.0) / n - f).max(f - i as f64 / n);
    }
    d
}

/// P(K > x) for the Kolmogorov distribution: 2 sum (-1)^{k-1} e^{-2 k^2 x^2}.
pub fn kolmogorov_survival(x: f64) -> f64 {
    (1..100)
        .map(|k| {
            let k = f64::from(k);
            let sign = if k % 2.0 == 1.0 { 2.0 } else { -2.0 };
            sign * (-2.0 * k * k * x * x).exp()
        })
        .sum()
}

/// The x with P(K > x) = `alpha`, by bisection.
pub fn kolmogorov_quantile(alpha: f64) -> f64 {
    let (mut lo, mut hi) = (0.3, 4.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if kolmogorov_survival(mid) > alpha {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The KS critical distance at significance `alpha` for `n` samples, with
/// Stephens' finite-n correction: D_crit = x_alpha / (sqrt n + 0.12 +
/// 0.11 / sqrt n).
pub fn ks_critical(n: usize, alpha: f64) -> f64 {
    let sn = (n as f64).sqrt();
    kolmogorov_quantile(alpha) / (sn + 0.12 + 0.11 / sn)
}

#[test]
fn erf_reference_values() {
    // Abramowitz and Stegun, Table 7.1 / DLMF.
    for (x, e) in [
        (0.5, 0.520_499_877_813_046_5),
        (1.0, 0.842_700_792_949_714_9),
        (2.0, 0.995_322_265_018_952_7),
        (3.0, 0.999_977_909_503_001_4),
    ] {
        assert!((erf(x) - e).abs() < 1e-14, "erf({x}) = {}", erf(x));
        assert!((erf(-x) + e).abs() < 1e-14);
    }
}

#[test]
fn kolmogorov_critical_value() {
    // Tabulated asymptotic values: 1.3581 at 5%, 1.9495 at 0.1%.
    assert!((kolmogorov_quantile(0.05) - 1.3581).abs() < 1e-4);
    assert!((kolmogorov_quantile(1e-3) - 1.9495).abs() < 1e-4);
}

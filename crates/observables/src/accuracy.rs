//! The stop rule by accuracy (a scene's `run.until`): an estimate is done
//! when its block-average error is within the error asked of it AND its
//! blocking has reached a plateau ([`BlockedError::plateau`]: read from at
//! least 32 blocks, `STOP_MIN_BLOCKS`, flat over every
//! larger block size down to the run's halves), since an error still
//! growing with the block size is only a lower bound.
//!
//! The rule is a pure function of the accumulated sums. When to ask is the
//! caller's: at fixed points of the simulated run (never on the wall
//! clock), so that a continued run asks at the same points and stops at the
//! same event.

use crate::blocking::{BlockedError, PlateauCheck};

/// The error asked of one estimate: relative, absolute, or both (then the
/// looser, `max(rel |value|, abs)`, so that a value near zero can be met).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative error.
    pub rel: Option<f64>,
    /// Absolute error, in the estimate's units.
    pub abs: Option<f64>,
}

impl Tolerance {
    /// The absolute error allowed at `value` (NaN if nothing is asked or
    /// only a relative error is, of a value that is not finite).
    pub fn allowed(&self, value: f64) -> f64 {
        let rel = self.rel.map(|r| r * value.abs());
        match (rel, self.abs) {
            (Some(r), Some(a)) if r.is_finite() => r.max(a),
            (Some(r), None) => r,
            (_, Some(a)) => a,
            (None, None) => f64::NAN,
        }
    }
}

/// An estimate as the stop rule sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Assessment {
    /// The mean.
    pub value: f64,
    /// Its block-average error.
    pub error: f64,
    /// Whether the blocking has reached a plateau (false: not trusted).
    pub plateau: bool,
    /// What the plateau test found, with the block size and count the
    /// error was read at (0 and 0 with no error).
    pub check: PlateauCheck,
    /// Samples per block at the error's block size.
    pub block_size: u64,
    /// Blocks at that size.
    pub blocks: u64,
}

impl Assessment {
    /// `value` with the blocked error of its series (None: too few
    /// samples, which is an error of NaN and no plateau).
    pub fn new(value: f64, blocked: Option<BlockedError>) -> Self {
        match blocked {
            Some(b) => Assessment {
                value,
                error: b.error,
                plateau: b.plateau,
                check: b.check,
                block_size: b.block_size,
                blocks: b.blocks,
            },
            None => Assessment::unknown(value),
        }
    }

    /// Nothing known of the error yet.
    pub fn unknown(value: f64) -> Self {
        Assessment {
            value,
            error: f64::NAN,
            plateau: false,
            check: PlateauCheck::NoSamples,
            block_size: 0,
            blocks: 0,
        }
    }
}

/// The rule's answer for one estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// The mean.
    pub value: f64,
    /// Its error.
    pub error: f64,
    /// The absolute error allowed at this value.
    pub allowed: f64,
    /// The blocking's plateau flag.
    pub plateau: bool,
    /// Why the plateau was or was not reached, and at which block size
    /// and count the error was read (as [`Assessment`]).
    pub check: PlateauCheck,
    /// Samples per block at the error's block size.
    pub block_size: u64,
    /// Blocks at that size.
    pub blocks: u64,
    /// Error within `allowed`, on a plateau, all numbers finite.
    pub met: bool,
}

/// Judges one estimate against its tolerance.
pub fn judge(a: Assessment, t: Tolerance) -> Verdict {
    let allowed = t.allowed(a.value);
    let met = a.plateau
        && a.value.is_finite()
        && a.error.is_finite()
        && allowed.is_finite()
        && a.error <= allowed;
    Verdict {
        value: a.value,
        error: a.error,
        allowed,
        plateau: a.plateau,
        check: a.check,
        block_size: a.block_size,
        blocks: a.blocks,
        met,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blocking::Blocking;
    use crate::testutil::{Rng, gaussian, rng};
    use proptest::prelude::*;

    /// Feeds `next` into a blocking and asks the rule every `every`
    /// samples from `min` on, up to `max` samples: the sample count at the
    /// stop (None: never) with the last verdict, and whether the error
    /// alone (without the plateau) was ever within the tolerance.
    fn run_until(
        mut next: impl FnMut() -> f64,
        t: Tolerance,
        every: u64,
        min: u64,
        max: u64,
    ) -> (Option<u64>, Verdict, bool) {
        let mut b = Blocking::new(1);
        let mut error_alone_met = false;
        let mut last = judge(Assessment::unknown(f64::NAN), t);
        for n in 1..=max {
            b.push(&[next()]);
            if n % every == 0 && n >= min {
                let v = judge(Assessment::new(b.mean_of(0), b.assess(&[1.0])), t);
                error_alone_met |= v.error <= v.allowed;
                last = v;
                if v.met {
                    return (Some(n), v, error_alone_met);
                }
            }
        }
        (None, last, error_alone_met)
    }

    fn ar1(r: &mut Rng, phi: f64) -> impl FnMut() -> f64 + '_ {
        let mut x = gaussian(r) / (1.0 - phi * phi).sqrt();
        move || {
            x = phi * x + gaussian(r);
            x
        }
    }

    /// One standard deviation of a binomial fraction.
    fn binomial_sd(p: f64, n: usize) -> f64 {
        (p * (1.0 - p) / n as f64).sqrt()
    }

    #[test]
    fn ar1_stops_within_its_target_and_the_error_covers_the_mean() {
        // AR(1) with phi = 0.9 and unit innovations about a mean of 10:
        // variance 1/(1 - phi^2), statistical inefficiency (1 + phi)/(1 - phi)
        // = 19 (integrated correlation time 9.5 samples), so the true error
        // of the mean of n samples is 10/sqrt(n): a relative target of
        // 0.005 (0.05 absolute) needs n = 40000.
        let (phi, mu, rel) = (0.9, 10.0, 0.005);
        let t = Tolerance {
            rel: Some(rel),
            abs: None,
        };
        let seeds = 400;
        let (mut covered, mut ratios) = (0, Vec::new());
        for seed in 0..seeds {
            let mut r = rng(1000 + seed as u64);
            let mut x = ar1(&mut r, phi);
            let (stop, v, _) = run_until(|| mu + x(), t, 1024, 0, 1 << 20);
            let n = stop.expect("the true error at the maximum is 0.0098, far below 0.05");
            assert!(
                v.met && v.plateau && v.error <= rel * v.value.abs(),
                "{v:?}"
            );
            if (v.value - mu).abs() <= v.error {
                covered += 1;
            }
            ratios.push(10.0 / (n as f64).sqrt() / (rel * mu));
        }
        let coverage = covered as f64 / seeds as f64;
        let mean_ratio = ratios.iter().sum::<f64>() / seeds as f64;
        let worst = ratios.iter().cloned().fold(0.0, f64::max);
        eprintln!(
            "AR(1) until 0.5%: coverage {coverage:.3}, true error at the stop / target: \
             mean {mean_ratio:.3}, worst {worst:.3}"
        );
        // A 1-sigma error covers 68.27% of Gaussian means; 400 seeds put
        // 2.3% of binomial noise on the fraction: three of those.
        let p = 0.6827;
        let sd = binomial_sd(p, seeds);
        assert!(
            (coverage - p).abs() < 3.0 * sd,
            "coverage {coverage} vs {p} +- {sd}"
        );
        // The stop's own true error is near the target: at the stop the rule
        // reads its error at a block size of 256-512 (80-160 blocks), a
        // relative noise of 1/sqrt(2 blocks) < 8%, and a bias of a few %
        // low (tau/B). On average the first check that reads low is within
        // a noise or two of the target; the worst of 400 within five.
        assert!((0.9..1.15).contains(&mean_ratio), "mean ratio {mean_ratio}");
        assert!(worst < 1.4, "worst ratio {worst}");
    }

    #[test]
    fn a_still_growing_error_never_stops_the_run() {
        // White noise plus a slow random walk: at the block sizes the rule
        // reads first the noise dominates and the error looks small, but it
        // grows like sqrt(block size) beyond (the walk's share). The error
        // alone would meet the target; the plateau test must not. (A walk
        // too slow to show within the largest blocks, fewer than 1/8 of the
        // samples, is beyond any blocking analysis: there the minimum
        // length is the guard. With the target 0.02 here the noise alone
        // meets it after 2500 samples, before the walk shows, and most
        // seeds stop.)
        let (step, target) = (0.002, 0.01);
        let t = Tolerance {
            rel: None,
            abs: Some(target),
        };
        let seeds = 40;
        let mut fooled_error = 0;
        for seed in 0..seeds {
            let mut r = rng(5000 + seed);
            let mut walk = 0.0;
            let next = || {
                walk += step * gaussian(&mut r);
                walk + gaussian(&mut r)
            };
            let (stop, v, error_alone_met) = run_until(next, t, 1024, 0, 1 << 18);
            assert_eq!(stop, None, "seed {seed} stopped on a growing error: {v:?}");
            if error_alone_met {
                fooled_error += 1;
            }
        }
        eprintln!("random walk: the error alone met the target in {fooled_error} of {seeds}");
        // The test is only worth something if the error alone was fooled
        // (35 of the 40 seeds here).
        assert!(fooled_error * 4 > seeds * 3, "{fooled_error} of {seeds}");
    }

    #[test]
    fn a_slow_component_beyond_the_first_blocks_does_not_stop_early() {
        // Unit white noise plus a slow AR(1) component of unit variance
        // and phi = 0.98 (correlation time ~ 1/(1 - phi) = 50 samples),
        // about a mean of 0: statistical inefficiency
        // 1 + (1 + phi)/(1 - phi) = 100, so the true error of the mean of n
        // samples is 10/sqrt(n) and the absolute target 0.1 needs
        // n = 10000. At the first checks the noise dominates the first
        // levels and the slow part shows only in the levels with few
        // blocks. Without the 32-block minimum and the few-block (halves)
        // test of `BlockedError::plateau` the same 200 seeds give: 4 stops
        // with a true error above twice the target, a mean true error at
        // the stop of 1.17 targets, coverage 63.0%; with them: 0, 0.83,
        // 67.5%. (A component slower than the run, invisible in every
        // level, is beyond any test on the run's own data; there the
        // minimum length is the guard, as for the random walk below.)
        let (phi, target): (f64, f64) = (0.98, 0.1);
        let t = Tolerance {
            rel: None,
            abs: Some(target),
        };
        let seeds = 200;
        let (mut covered, mut early, mut ratios) = (0, 0, Vec::new());
        for seed in 0..seeds {
            let mut r = rng(9000 + seed as u64);
            let mut slow = gaussian(&mut r);
            let innovation = (1.0 - phi * phi).sqrt();
            let next = || {
                slow = phi * slow + innovation * gaussian(&mut r);
                slow + gaussian(&mut r)
            };
            let (stop, v, _) = run_until(next, t, 1024, 0, 1 << 20);
            let n = stop.expect("the true error at the maximum is 0.01, far below 0.1");
            if v.value.abs() <= v.error {
                covered += 1;
            }
            let ratio = (100.0 / n as f64).sqrt() / target;
            if ratio > 2.0 {
                early += 1;
            }
            ratios.push(ratio);
        }
        let coverage = covered as f64 / seeds as f64;
        let mean_ratio = ratios.iter().sum::<f64>() / seeds as f64;
        let worst = ratios.iter().cloned().fold(0.0, f64::max);
        eprintln!(
            "slow component: coverage {coverage:.3}, true error at the stop / target: \
             mean {mean_ratio:.3}, worst {worst:.3}, {early} of {seeds} above 2"
        );
        assert_eq!(
            early, 0,
            "stops at less than a quarter of the length needed"
        );
        assert!(mean_ratio <= 1.05, "mean ratio {mean_ratio}");
        let p = 0.6827;
        let sd = binomial_sd(p, seeds);
        assert!(
            (coverage - p).abs() < 3.0 * sd,
            "coverage {coverage} vs {p} +- {sd}"
        );
    }

    #[test]
    fn a_minimum_length_is_respected_and_no_target_is_never_met() {
        let mut r = rng(3);
        let t = Tolerance {
            rel: None,
            abs: Some(1.0),
        };
        let (stop, _, _) = run_until(|| gaussian(&mut r), t, 100, 5000, 10_000);
        assert_eq!(stop, Some(5000));
        let none = Tolerance {
            rel: None,
            abs: None,
        };
        let (stop, v, _) = run_until(|| gaussian(&mut r), none, 100, 0, 10_000);
        assert_eq!(stop, None);
        assert!(v.allowed.is_nan() && !v.met);
    }

    proptest! {
        #[test]
        fn met_means_within_the_looser_target_on_a_plateau(
            value in -1e3..1e3f64,
            error in 0.0..10.0f64,
            plateau: bool,
            rel in proptest::option::of(1e-4..1.0f64),
            abs in proptest::option::of(1e-4..10.0f64),
        ) {
            let t = Tolerance { rel, abs };
            let check = if plateau { PlateauCheck::Reached } else { PlateauCheck::StillGrowing };
            let a = Assessment { value, error, plateau, check, block_size: 64, blocks: 32 };
            let v = judge(a, t);
            let by_rel = rel.is_some_and(|r| error <= r * value.abs());
            let by_abs = abs.is_some_and(|a| error <= a);
            prop_assert_eq!(v.met, plateau && (by_rel || by_abs));
            if v.met {
                prop_assert!(v.error <= v.allowed);
            }
        }

        #[test]
        fn assess_agrees_with_error_and_converged_and_scales(
            seed in 0u64..1000,
            n in 2usize..3000,
            phi in 0.0..0.95f64,
            scale in 1e-3..1e3f64,
        ) {
            let mut r = rng(seed);
            let mut x = ar1(&mut r, phi);
            let xs: Vec<f64> = (0..n).map(|_| x()).collect();
            let (mut b, mut c) = (Blocking::new(1), Blocking::new(1));
            for &v in &xs {
                b.push(&[v]);
                c.push(&[scale * v]);
            }
            let a = b.assess(&[1.0]).unwrap();
            prop_assert_eq!(a.error.to_bits(), b.error(&[1.0]).to_bits());
            prop_assert_eq!(a.rule_met, b.converged(&[1.0]));
            prop_assert!(!a.plateau || a.rule_met);
            // Scaling the series scales the error and keeps the block size.
            let s = c.assess(&[1.0]).unwrap();
            prop_assert!((s.error - scale * a.error).abs() <= 1e-9 * scale * a.error.max(1e-300));
            prop_assert_eq!(s.block_size, a.block_size);
            // Weighting by w = scale is the same linear series.
            let w = b.assess(&[scale]).unwrap();
            prop_assert!((w.error - s.error).abs() <= 1e-9 * s.error.max(1e-300));
        }
    }
}

//! Maximum-likelihood fit of the two-component law to a binned v_x PDF.
//!
//! The counts of the bins and of the under- and overflow are a multinomial
//! sample, so the log-likelihood is `sum_i n_i ln P_i(theta)` with `P_i` the
//! exact bin probabilities of the law (differences of incomplete-gamma
//! tails; no midpoint rule, which would fail at the cusp of a beta < 1
//! stretched exponential). Binned Poisson/multinomial likelihood weights the
//! sparse tails correctly, where least squares on the log-density breaks
//! down at low counts. It is maximised by Fisher scoring with
//! Levenberg-Marquardt damping in unconstrained coordinates
//! (ln sigma_G, ln x0~, logit of (beta - 0.1)/9.9, logit p) from several
//! starts; the covariance is the inverse expected Fisher information
//! `N sum_i dP_i dP_i^T / P_i` in the natural parameters at the optimum.

// Index loops over small fixed-size arrays read like the formulas.
#![allow(clippy::needless_range_loop)]

use crate::Estimate;
use crate::linalg::{inverse_spd, solve};
use crate::two_component::{TwoComponent, flatness};
use crate::vx_pdf::{Bins, Histogram};

/// Which parameters are held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Held {
    /// All four free.
    None,
    /// x0/sigma_G and beta held at these values; sigma_G and p free.
    Shape {
        /// x0/sigma_G.
        x0_over_sigma_g: f64,
        /// beta.
        beta: f64,
    },
}

/// The outcome of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitResult {
    /// Best parameters.
    pub law: TwoComponent,
    /// Standard errors of (sigma_G, x0/sigma_G, beta, p); 0 for held ones,
    /// NaN if the information matrix is singular (e.g. p -> 0).
    pub errors: [f64; 4],
    /// The flatness the law implies, with its propagated error.
    pub flatness: Estimate,
    /// Maximum log-likelihood.
    pub log_likelihood: f64,
    /// Counts fitted.
    pub total: u64,
}

const BETA_MIN: f64 = 0.1;
const BETA_SPAN: f64 = 9.9;

fn logistic(u: f64) -> f64 {
    1.0 / (1.0 + (-u).exp())
}

fn logit(p: f64) -> f64 {
    (p / (1.0 - p)).ln()
}

struct Problem<'a> {
    counts: Vec<f64>,
    total: f64,
    bins: &'a Bins,
    held: Held,
    free: Vec<usize>,
}

impl Problem<'_> {
    fn law_from_u(&self, u: &[f64]) -> TwoComponent {
        let mut a = match self.held {
            Held::None => [0.0; 4],
            Held::Shape {
                x0_over_sigma_g,
                beta,
            } => [0.0, x0_over_sigma_g, beta, 0.0],
        };
        for (k, &i) in self.free.iter().enumerate() {
            a[i] = match i {
                0 | 1 => u[k].exp(),
                2 => BETA_MIN + BETA_SPAN * logistic(u[k]),
                _ => logistic(u[k]),
            };
        }
        TwoComponent::from_array(a)
    }

    fn u_from_law(&self, law: &TwoComponent) -> Vec<f64> {
        let a = law.to_array();
        self.free
            .iter()
            .map(|&i| match i {
                0 | 1 => a[i].ln(),
                2 => logit((a[i] - BETA_MIN) / BETA_SPAN),
                _ => logit(a[i]),
            })
            .collect()
    }

    fn probabilities(&self, law: &TwoComponent, out: &mut Vec<f64>) {
        law.bin_probabilities(self.bins.lo, self.bins.width, self.bins.bins, out);
    }

    fn log_likelihood(&self, pr: &[f64]) -> f64 {
        self.counts
            .iter()
            .zip(pr)
            .filter(|(n, _)| **n > 0.0)
            .map(|(n, &q)| n * q.max(1e-300).ln())
            .sum()
    }

    /// Columns dP/dx_a by central differences, `x -> law` given by `make`.
    fn jacobian(
        &self,
        x: &[f64],
        steps: &[f64],
        make: &dyn Fn(&[f64]) -> TwoComponent,
    ) -> Vec<Vec<f64>> {
        let mut cols = Vec::with_capacity(x.len());
        let (mut plus, mut minus) = (Vec::new(), Vec::new());
        for a in 0..x.len() {
            let mut xp = x.to_vec();
            let mut xm = x.to_vec();
            xp[a] += steps[a];
            xm[a] -= steps[a];
            self.probabilities(&make(&xp), &mut plus);
            self.probabilities(&make(&xm), &mut minus);
            cols.push(
                plus.iter()
                    .zip(&minus)
                    .map(|(p, m)| (p - m) / (2.0 * steps[a]))
                    .collect(),
            );
        }
        cols
    }

    /// Score and expected information from the Jacobian.
    fn score_information(&self, pr: &[f64], d: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let k = d.len();
        let mut g = vec![0.0; k];
        let mut info = vec![vec![0.0; k]; k];
        for i in 0..pr.len() {
            let q = pr[i];
            if q <= 1e-300 {
                continue;
            }
            for a in 0..k {
                g[a] += self.counts[i] * d[a][i] / q;
                for b in 0..=a {
                    info[a][b] += self.total * d[a][i] * d[b][i] / q;
                }
            }
        }
        for a in 0..k {
            for b in 0..a {
                info[b][a] = info[a][b];
            }
        }
        (g, info)
    }

    /// Damped Fisher scoring from `start`; returns (u, log L).
    fn maximise(&self, start: &TwoComponent) -> (Vec<f64>, f64) {
        let mut u = self.u_from_law(start);
        let mut pr = Vec::new();
        self.probabilities(&self.law_from_u(&u), &mut pr);
        let mut ll = self.log_likelihood(&pr);
        let mut lambda = 1e-3;
        let steps = vec![1e-5; u.len()];
        let make = |x: &[f64]| self.law_from_u(x);
        let mut trial = Vec::new();
        for _ in 0..300 {
            let d = self.jacobian(&u, &steps, &make);
            let (g, info) = self.score_information(&pr, &d);
            let mut improved = false;
            while lambda < 1e12 {
                let mut damped = info.clone();
                for a in 0..u.len() {
                    damped[a][a] += lambda * info[a][a].max(1e-12);
                }
                let Some(delta) = solve(&damped, &g) else {
                    lambda *= 10.0;
                    continue;
                };
                let un: Vec<f64> = u
                    .iter()
                    .zip(&delta)
                    .map(|(x, dx)| x + dx.clamp(-2.0, 2.0))
                    .collect();
                self.probabilities(&self.law_from_u(&un), &mut trial);
                let lln = self.log_likelihood(&trial);
                if lln.is_finite() && lln >= ll {
                    let gain = lln - ll;
                    u = un;
                    std::mem::swap(&mut pr, &mut trial);
                    ll = lln;
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = gain > 1e-9;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        (u, ll)
    }
}

/// An initial sigma_G: the half width at half maximum of the histogram
/// over sqrt(2 ln 2).
fn sigma_guess(h: &Histogram, b: &Bins) -> f64 {
    let (peak, &top) = h
        .counts
        .iter()
        .enumerate()
        .max_by_key(|(_, c)| **c)
        .unwrap_or((0, &0));
    let half = top / 2;
    let mut lo = peak;
    while lo > 0 && h.counts[lo] > half {
        lo -= 1;
    }
    let mut hi = peak;
    while hi + 1 < h.counts.len() && h.counts[hi] > half {
        hi += 1;
    }
    let hwhm = 0.5 * (hi - lo).max(1) as f64 * b.width;
    (hwhm / (2.0 * 2f64.ln()).sqrt()).max(b.width)
}

/// Fits the law to `h` (binned by `b`), `None` with fewer than 100 counts.
pub fn fit(h: &Histogram, b: &Bins, held: Held) -> Option<FitResult> {
    let total = h.total();
    if total < 100 {
        return None;
    }
    let mut counts: Vec<f64> = h.counts.iter().map(|&c| c as f64).collect();
    counts.push(h.under as f64);
    counts.push(h.over as f64);
    let free = match held {
        Held::None => vec![0, 1, 2, 3],
        Held::Shape { .. } => vec![0, 3],
    };
    let problem = Problem {
        counts,
        total: total as f64,
        bins: b,
        held,
        free,
    };
    let s0 = sigma_guess(h, b);
    let starts: Vec<TwoComponent> = match held {
        Held::None => [
            (1.7, 0.85, 0.25),
            (3.0, 1.0, 0.1),
            (1.5, 1.5, 0.5),
            (5.0, 0.7, 0.05),
        ]
        .iter()
        .map(|&(x, be, p)| TwoComponent {
            sigma_g: s0,
            x0_over_sigma_g: x,
            beta: be,
            p,
        })
        .collect(),
        Held::Shape {
            x0_over_sigma_g,
            beta,
        } => [0.05, 0.25, 0.6]
            .iter()
            .map(|&p| TwoComponent {
                sigma_g: s0,
                x0_over_sigma_g,
                beta,
                p,
            })
            .collect(),
    };
    let (u, ll) = starts
        .iter()
        .map(|s| problem.maximise(s))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let law = problem.law_from_u(&u);
    // Information in the natural parameters of the free set.
    let theta = law.to_array();
    let x: Vec<f64> = problem.free.iter().map(|&i| theta[i]).collect();
    let steps: Vec<f64> = problem
        .free
        .iter()
        .map(|&i| {
            let v = theta[i];
            let h = 1e-5 * v.abs().max(1e-3);
            // Keep p +- h inside (0, 1).
            if i == 3 {
                h.min(0.5 * v.min(1.0 - v))
            } else {
                h
            }
        })
        .collect();
    let make = |y: &[f64]| {
        let mut a = theta;
        for (k, &i) in problem.free.iter().enumerate() {
            a[i] = y[k];
        }
        TwoComponent::from_array(a)
    };
    let mut pr = Vec::new();
    problem.probabilities(&law, &mut pr);
    let d = problem.jacobian(&x, &steps, &make);
    let (_, info) = problem.score_information(&pr, &d);
    let cov = inverse_spd(&info);
    let mut errors = [0.0; 4];
    for (k, &i) in problem.free.iter().enumerate() {
        errors[i] = cov.as_ref().map_or(f64::NAN, |c| c[k][k].sqrt());
    }
    // Flatness error: gradient over the free (x0~, beta, p) by differences.
    let f0 = law.flatness();
    let f_err = cov.as_ref().map_or(f64::NAN, |c| {
        let grad: Vec<f64> = problem
            .free
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                if i == 0 {
                    return 0.0;
                }
                let mut up = theta;
                let mut dn = theta;
                up[i] += steps[k];
                dn[i] -= steps[k];
                (flatness(up[1], up[2], up[3]) - flatness(dn[1], dn[2], dn[3])) / (2.0 * steps[k])
            })
            .collect();
        let mut v = 0.0;
        for a in 0..grad.len() {
            for bb in 0..grad.len() {
                v += grad[a] * c[a][bb] * grad[bb];
            }
        }
        v.max(0.0).sqrt()
    });
    Some(FitResult {
        law,
        errors,
        flatness: Estimate {
            value: f0,
            error: f_err,
        },
        log_likelihood: ll,
        total,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{rng, two_component};

    const TRUE: [f64; 4] = [0.048, 1.7, 0.85, 0.25];

    fn histogram(seed: u64, draws: usize) -> (Histogram, Bins) {
        let b = Bins {
            lo: -2.0,
            width: 4.0 / 801.0,
            bins: 801,
        };
        let mut h = Histogram::new(801);
        let mut r = rng(seed);
        for _ in 0..draws {
            h.add(
                &b,
                two_component(&mut r, TRUE[0], TRUE[0] * TRUE[1], TRUE[2], TRUE[3]),
            );
        }
        (h, b)
    }

    #[test]
    fn recovers_the_paper_parameters() {
        let (h, b) = histogram(2024, 1_000_000);
        let start = std::time::Instant::now();
        let f = fit(&h, &b, Held::None).unwrap();
        eprintln!("free fit of 801 bins: {:?}", start.elapsed());
        let got = f.law.to_array();
        for i in 0..4 {
            let z = (got[i] - TRUE[i]) / f.errors[i];
            eprintln!(
                "param {i}: {:.5} +- {:.5} (true {}, z {z:.2})",
                got[i], f.errors[i], TRUE[i]
            );
            assert!(z.abs() < 4.0, "param {i}: z = {z}");
            assert!(f.errors[i] > 0.0 && f.errors[i] < 0.05 * TRUE[i]);
        }
        let ft = flatness(TRUE[1], TRUE[2], TRUE[3]);
        eprintln!(
            "fit flatness {:.3} +- {:.3} (true {ft:.3})",
            f.flatness.value, f.flatness.error
        );
        assert!((f.flatness.value - ft).abs() < 4.0 * f.flatness.error);
        // Held at the true shape: sigma_G and p within their errors.
        let g = fit(
            &h,
            &b,
            Held::Shape {
                x0_over_sigma_g: 1.7,
                beta: 0.85,
            },
        )
        .unwrap();
        assert!(((g.law.sigma_g - TRUE[0]) / g.errors[0]).abs() < 4.0);
        assert!(((g.law.p - TRUE[3]) / g.errors[3]).abs() < 4.0);
        assert_eq!((g.errors[1], g.errors[2]), (0.0, 0.0));
        assert!(g.errors[3] < f.errors[3], "holding the shape sharpens p");
    }

    #[test]
    fn reported_errors_match_the_spread_of_replicas() {
        // 8 replicas of 2e5 draws: the 32 z-scores against the true values
        // have an rms of 1 within about 0.125 (chi^2 with 32 dof) if the
        // errors are right; [0.6, 1.6] allows three of those and still
        // fails errors off by a factor ~2.
        let mut sum = 0.0;
        let mut n = 0.0;
        for rep in 0..8 {
            let (h, b) = histogram(100 + rep, 200_000);
            let f = fit(&h, &b, Held::None).unwrap();
            let got = f.law.to_array();
            for i in 0..4 {
                let z = (got[i] - TRUE[i]) / f.errors[i];
                sum += z * z;
                n += 1.0;
            }
        }
        let rms = (sum / n).sqrt();
        eprintln!("rms z over 8 replicas x 4 parameters: {rms:.3}");
        assert!((0.6..1.6).contains(&rms), "rms z = {rms}");
    }

    #[test]
    fn a_pure_gaussian_gives_a_small_weight_or_no_errors() {
        let b = Bins {
            lo: -1.0,
            width: 0.01,
            bins: 200,
        };
        let mut h = Histogram::new(200);
        let mut r = rng(5);
        for _ in 0..100_000 {
            h.add(&b, 0.1 * crate::testutil::gaussian(&mut r));
        }
        let f = fit(
            &h,
            &b,
            Held::Shape {
                x0_over_sigma_g: 1.7,
                beta: 0.85,
            },
        )
        .unwrap();
        assert!((f.law.sigma_g / 0.1 - 1.0).abs() < 0.02, "{:?}", f.law);
        assert!(f.law.p < 0.02, "{:?}", f.law);
    }
}

//! The two-component velocity law of the paper,
//! phi = p phi_S + (1 - p) phi_G, with the stretched exponential
//! phi_S(x) = beta / (2 x0 Gamma(1/beta)) exp(-|x/x0|^beta) and the
//! Gaussian phi_G of width sigma_G; its bin probabilities and its flatness.

use std::f64::consts::PI;

use crate::special::{gamma, gaussian_tail, ln_gamma, stretched_tail};

/// The parameters (x0 is given relative to sigma_G, as in the paper).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoComponent {
    /// Width of the Gaussian part.
    pub sigma_g: f64,
    /// x0 / sigma_G.
    pub x0_over_sigma_g: f64,
    /// Stretching exponent.
    pub beta: f64,
    /// Weight of the stretched part.
    pub p: f64,
}

impl TwoComponent {
    /// The parameters as an array (sigma_G, x0/sigma_G, beta, p).
    pub fn to_array(self) -> [f64; 4] {
        [self.sigma_g, self.x0_over_sigma_g, self.beta, self.p]
    }

    /// From (sigma_G, x0/sigma_G, beta, p).
    pub fn from_array(a: [f64; 4]) -> Self {
        TwoComponent {
            sigma_g: a[0],
            x0_over_sigma_g: a[1],
            beta: a[2],
            p: a[3],
        }
    }

    fn x0(&self) -> f64 {
        self.x0_over_sigma_g * self.sigma_g
    }

    /// (1 - p) phi_G(x).
    pub fn gaussian_part(&self, x: f64) -> f64 {
        let s = self.sigma_g;
        (1.0 - self.p) * (-0.5 * (x / s).powi(2)).exp() / ((2.0 * PI).sqrt() * s)
    }

    /// p phi_S(x).
    pub fn stretched_part(&self, x: f64) -> f64 {
        let (x0, b) = (self.x0(), self.beta);
        self.p * (b.ln() - (2.0 * x0).ln() - ln_gamma(1.0 / b) - (x / x0).abs().powf(b)).exp()
    }

    /// phi(x).
    pub fn density(&self, x: f64) -> f64 {
        self.gaussian_part(x) + self.stretched_part(x)
    }

    /// P(X > x) for x >= 0.
    pub fn tail(&self, x: f64) -> f64 {
        self.p * stretched_tail(x, self.x0(), self.beta)
            + (1.0 - self.p) * gaussian_tail(x / self.sigma_g)
    }

    /// Probabilities of `bins` equal bins from `lo` of width `w`, followed by
    /// the under- and overflow. Each is a difference of tails on one side of
    /// zero, so far-tail bins keep their relative precision.
    pub fn bin_probabilities(&self, lo: f64, w: f64, bins: usize, out: &mut Vec<f64>) {
        out.clear();
        let tails: Vec<f64> = (0..=bins)
            .map(|i| self.tail((lo + i as f64 * w).abs()))
            .collect();
        for i in 0..bins {
            let (a, b) = (lo + i as f64 * w, lo + (i + 1) as f64 * w);
            let pr = if a >= 0.0 {
                tails[i] - tails[i + 1]
            } else if b <= 0.0 {
                tails[i + 1] - tails[i]
            } else {
                1.0 - tails[i] - tails[i + 1]
            };
            out.push(pr.max(0.0));
        }
        let (a, b) = (lo, lo + bins as f64 * w);
        out.push(if a < 0.0 { tails[0] } else { 1.0 - tails[0] });
        out.push(if b > 0.0 {
            tails[bins]
        } else {
            1.0 - tails[bins]
        });
    }

    /// The flatness <x^4>/<x^2>^2 (the paper's equation):
    /// ([G(5/b)/G(1/b)] x~^4 p + 3 (1-p)) / ([G(3/b)/G(1/b)] x~^2 p + (1-p))^2.
    pub fn flatness(&self) -> f64 {
        flatness(self.x0_over_sigma_g, self.beta, self.p)
    }
}

/// The flatness of the two-component law, the paper's equation.
pub fn flatness(x0_over_sigma_g: f64, beta: f64, p: f64) -> f64 {
    let g1 = gamma(1.0 / beta);
    let m2 = gamma(3.0 / beta) / g1 * x0_over_sigma_g.powi(2);
    let m4 = gamma(5.0 / beta) / g1 * x0_over_sigma_g.powi(4);
    (m4 * p + 3.0 * (1.0 - p)) / (m2 * p + (1.0 - p)).powi(2)
}

/// The weight `p` at which the two-component law of a held shape
/// (`x0_over_sigma_g`, `beta`) has flatness `f`, on the branch above the
/// maximum of f(p) (the paper's values, 0.25 at Lambda = 250 and 0.49 at
/// 476.2, lie there): the larger root of
/// `f (1 + c p)^2 = 3 + (m4 - 3) p`, `c = m2 - 1`. None where no p in
/// [0, 1] gives `f` (f below the stretched law's own flatness, or above
/// the largest f(p)). This is our reading of "fitted by changing p" (the
/// paper gives no method): p is the weight with which the held shape
/// reproduces the measured fourth moment, i.e. the tails.
pub fn weight_for_flatness(x0_over_sigma_g: f64, beta: f64, f: f64) -> Option<f64> {
    let g1 = gamma(1.0 / beta);
    let m2 = gamma(3.0 / beta) / g1 * x0_over_sigma_g.powi(2);
    let m4 = gamma(5.0 / beta) / g1 * x0_over_sigma_g.powi(4);
    let c = m2 - 1.0;
    let (qa, qb, qc) = (f * c * c, 2.0 * f * c - (m4 - 3.0), f - 3.0);
    let disc = qb * qb - 4.0 * qa * qc;
    if !(f.is_finite() && disc >= 0.0 && qa != 0.0) {
        return None;
    }
    let p = (-qb + disc.sqrt()) / (2.0 * qa);
    (0.0..=1.0).contains(&p).then_some(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_weight_for_a_flatness_inverts_the_flatness_above_its_maximum(
            x0 in 0.8f64..3.0,
            beta in 0.5f64..1.5,
            p in 0.0f64..=1.0,
        ) {
            // f(p) rises from 3 to a maximum at p*, then falls: where f
            // decreases at p the inverse is p itself; elsewhere it is a
            // larger p with the same f, or none in [0, 1].
            let f = flatness(x0, beta, p);
            let back = weight_for_flatness(x0, beta, f);
            if let Some(back) = back {
                prop_assert!((flatness(x0, beta, back) - f).abs() <= 1e-9 * f);
                prop_assert!(back >= p - 1e-7, "p {} back {}", p, back);
            }
            let h = 1e-6;
            if p > h && p < 1.0 - h && flatness(x0, beta, p + h) < flatness(x0, beta, p - h) {
                let back = back.expect("the falling branch is reached");
                prop_assert!((back - p).abs() < 1e-7, "p {} back {}", p, back);
            }
        }
    }

    #[test]
    fn the_paper_weights_come_back_from_their_flatness() {
        // The paper's p = 0.25 (f ~ 19.0) and 0.49 lie above the maximum.
        for p in [0.25, 0.49] {
            let f = flatness(1.7, 0.85, p);
            let back = weight_for_flatness(1.7, 0.85, f).unwrap();
            assert!((back - p).abs() < 1e-12, "{p} -> {back}");
        }
        // Below the stretched law's own flatness (p = 1) and above the
        // largest f(p): no weight.
        let f1 = flatness(1.7, 0.85, 1.0);
        assert!(weight_for_flatness(1.7, 0.85, f1 - 0.1).is_none());
        assert!(weight_for_flatness(1.7, 0.85, 1e3).is_none());
    }

    #[test]
    fn paper_flatness_value() {
        // The paper: sigma_G = 0.048, x~0 = 1.7, beta = 0.85, p = 0.25
        // "yields f ~ 19.0".
        let f = flatness(1.7, 0.85, 0.25);
        assert!((f - 19.0).abs() < 0.5, "f = {f}");
        // Limits: the Gaussian alone has 3, a Laplace (beta = 1) alone 6.
        assert!((flatness(1.7, 0.85, 0.0) - 3.0).abs() < 1e-12);
        assert!((flatness(2.0, 1.0, 1.0) - 6.0).abs() < 1e-12);
    }

    #[test]
    fn density_integrates_to_bins() {
        let law = TwoComponent {
            sigma_g: 0.048,
            x0_over_sigma_g: 1.7,
            beta: 0.85,
            p: 0.25,
        };
        let mut pr = Vec::new();
        law.bin_probabilities(-2.0, 0.005, 800, &mut pr);
        let total: f64 = pr.iter().sum();
        assert!((total - 1.0).abs() < 1e-12, "{total}");
        // A bin off the cusp: the midpoint rule agrees to O(w^2).
        let i = 430; // [0.15, 0.155)
        let mid = law.density(-2.0 + (i as f64 + 0.5) * 0.005) * 0.005;
        assert!((pr[i] / mid - 1.0).abs() < 1e-3);
        // Symmetry.
        assert!((pr[10] - pr[789]).abs() < 1e-15);
    }
}

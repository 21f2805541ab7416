//! Properties of `quadratic_roots`.

mod common;

use common::{EPS, config, log_uniform};
use edisks_geometry::quadratic_roots;
use proptest::prelude::*;

fn signed(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (log_uniform(lo, hi), any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m })
}

proptest! {
    #![proptest_config(config(20_000, 0x2007_0001))]

    /// Roots of `a (x - r1)(x - r2)` with magnitudes over 24 decades come
    /// back sorted and to the accuracy the rounded coefficients allow:
    /// perturbing b and c by a few eps moves a root by
    /// `eps |r_i| (|r_i| + 2 |r_j|) / |r_i - r_j|`. A small root beside a
    /// huge one is therefore recovered to a few eps (the naive formula
    /// would lose it to cancellation).
    #[test]
    fn recovers_constructed_roots(
        r1 in signed(-12.0, 12.0),
        r2 in signed(-12.0, 12.0),
        a in signed(-6.0, 6.0),
    ) {
        let (lo, hi) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
        let (b, c) = (-a * (r1 + r2), a * r1 * r2);
        let roots = quadratic_roots(a, b, c);
        let sep = (hi - lo).abs();
        if sep <= 1e-6 * (lo.abs() + hi.abs()) {
            return Ok(()); // near-double roots: None or a pair, both fine
        }
        prop_assert!(roots.is_some(), "lost real roots {lo}, {hi}");
        let (x1, x2) = roots.unwrap();
        prop_assert!(x1 <= x2);
        for (x, r, other) in [(x1, lo, hi), (x2, hi, lo)] {
            let tol = 8.0 * EPS * r.abs() * (2.0 + 3.0 * (r.abs() + other.abs()) / sep);
            prop_assert!((x - r).abs() <= tol, "root {x} vs {r} (tol {tol})");
        }
    }

    /// No real root: `a ((x - m)^2 + k^2)` with `k` not negligible.
    #[test]
    fn no_real_roots_is_none(
        m in signed(-6.0, 6.0),
        k_rel in log_uniform(-3.0, 3.0),
        a in signed(-6.0, 6.0),
    ) {
        let k = k_rel * m.abs();
        let (b, c) = (-2.0 * a * m, a * (m * m + k * k));
        prop_assert_eq!(quadratic_roots(a, b, c), None);
    }

    /// Linear case: one root, returned twice.
    #[test]
    fn linear_has_one_root(b in signed(-6.0, 6.0), c in signed(-6.0, 6.0)) {
        let x = -c / b;
        prop_assert_eq!(quadratic_roots(0.0, b, c), Some((x, x)));
    }

    /// Scaling all coefficients by a power of two (either sign) is exact in
    /// every step, so the roots are bit-identical.
    #[test]
    fn invariant_under_power_of_two_scaling(
        a in signed(-6.0, 6.0),
        b in signed(-6.0, 6.0),
        c in signed(-6.0, 6.0),
        k in -20..20i32,
        neg in any::<bool>(),
    ) {
        let s = if neg { -(2f64.powi(k)) } else { 2f64.powi(k) };
        let bits = |r: Option<(f64, f64)>| r.map(|(x, y)| (x.to_bits(), y.to_bits()));
        prop_assert_eq!(bits(quadratic_roots(a, b, c)), bits(quadratic_roots(s * a, s * b, s * c)));
    }
}

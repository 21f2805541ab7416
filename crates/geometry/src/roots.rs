//! Real roots of a x^2 + b x + c = 0 without catastrophic cancellation.

/// Both real roots, smaller first, of `a x^2 + b x + c = 0`, computed as
/// `q = -(b + sign(b) sqrt(D)) / 2`, roots `q / a` and `c / q`.
/// Degenerate cases (a = 0: linear; no real root) are handled explicitly.
///
/// Pinned-down semantics:
/// - `a == 0`, `b != 0`: the single root `-c / b`, returned twice.
/// - `a == 0`, `b == 0`: `None` (no root, or every x is a root).
/// - `D = b^2 - 4ac < 0` (or NaN, from non-finite input): `None`.
/// - `D == 0`: the double root, returned twice.
/// - `b == 0` and `c == 0`: `(0.0, 0.0)` (here q = 0 and `c / q` would be NaN).
///
/// `sign(b)` is the sign bit of `b`, so `b` and `sqrt(D)` are always added
/// with the same sign: neither root is formed by subtracting nearly equal
/// numbers. Inputs are assumed finite with `b^2` and `4ac` representable.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        if b == 0.0 {
            return None;
        }
        let x = -c / b;
        return Some((x, x));
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 || disc.is_nan() {
        return None;
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    if q == 0.0 {
        // q = 0 only if b = 0 and D = 0, hence c = 0: a double root at 0.
        return Some((0.0, 0.0));
    }
    let (x1, x2) = (q / a, c / q);
    Some(if x1 <= x2 { (x1, x2) } else { (x2, x1) })
}

#[cfg(test)]
mod tests {
    use super::quadratic_roots;

    #[test]
    fn simple_roots_sorted() {
        assert_eq!(quadratic_roots(1.0, -3.0, 2.0), Some((1.0, 2.0)));
        assert_eq!(quadratic_roots(-1.0, 3.0, -2.0), Some((1.0, 2.0)));
        assert_eq!(quadratic_roots(1.0, 3.0, 2.0), Some((-2.0, -1.0)));
    }

    #[test]
    fn linear_and_degenerate() {
        assert_eq!(quadratic_roots(0.0, 2.0, -4.0), Some((2.0, 2.0)));
        assert_eq!(quadratic_roots(0.0, 0.0, 1.0), None);
        assert_eq!(quadratic_roots(0.0, 0.0, 0.0), None);
        assert_eq!(quadratic_roots(1.0, 0.0, 1.0), None);
        assert_eq!(quadratic_roots(1.0, 0.0, 0.0), Some((0.0, 0.0)));
        assert_eq!(quadratic_roots(1.0, -2.0, 1.0), Some((1.0, 1.0)));
        assert_eq!(quadratic_roots(1.0, 0.0, -4.0), Some((-2.0, 2.0)));
        assert_eq!(quadratic_roots(f64::NAN, 1.0, 1.0), None);
    }

    /// The naive formula loses the small root of x^2 - 1e8 x + 1 entirely.
    #[test]
    fn tiny_root_beside_huge_root_is_exact() {
        let (x1, x2) = quadratic_roots(1.0, -1e8, 1.0).unwrap();
        assert!((x1 - 1e-8).abs() <= 1e-8 * 4.0 * f64::EPSILON, "{x1}");
        assert!((x2 - 1e8).abs() <= 1e8 * 4.0 * f64::EPSILON, "{x2}");
    }
}

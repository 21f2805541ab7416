//! Real roots of a x^2 + b x + c = 0 without catastrophic cancellation.

/// Both real roots, smaller first, of `a x^2 + b x + c = 0`, computed as
/// `q = -(b + sign(b) sqrt(D)) / 2`, roots `q / a` and `c / q`.
/// Degenerate cases (a = 0: linear; no real root) are handled explicitly.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let _ = (a, b, c);
    todo!("geometry helper")
}

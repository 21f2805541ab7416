//! When two disks of equal diameter first touch.

use crate::Vec2;

/// Time from now until two disks first touch, given their relative position
/// `dr = r_i - r_j` and relative velocity `dv = v_i - v_j` at a common time.
///
/// Both disks feel the same field, so the relative motion is linear and the
/// contact is the smaller root of |dr + dv t|^2 = diameter^2. A receding pair
/// (dr . dv >= 0) never collides (`None`); an approaching pair found touching
/// or overlapping by round-off collides now (`Some(0.0)`).
///
/// With `a = dv.dv`, `b = dr.dv`, `c = dr.dr - diameter^2` (half-b form):
/// 1. `b >= 0` (receding, tangential, or `dv = 0`): `None`;
/// 2. `c <= 0` (approaching and touching/overlapping): `Some(0.0)`;
/// 3. discriminant `b^2 - a c < 0` (passes by): `None`;
///    NaN anywhere (from non-finite input) also gives `None`;
/// 4. otherwise `Some(c / (-b + sqrt(b^2 - a c)))`, the smaller root in the
///    form that adds two positive numbers, so it is finite, > 0, never NaN.
///
/// The discriminant is evaluated through Lagrange's identity as
/// `a diameter^2 - (dr x dv)^2` (equal in exact arithmetic). Its rounding
/// error scales with `|dr| diameter` rather than `|dr|^2`, so grazing
/// contacts of distant pairs are not lost to cancellation.
///
/// The result is a pure function of the inputs and bitwise symmetric under
/// swapping the pair, `f(dr, dv) == f(-dr, -dv)`: every term is a product of
/// one component of `dr` and one of `dv` (or a square), so negating both
/// leaves each product, and hence every rounding, unchanged.
#[inline]
pub fn time_to_contact_disk_disk(dr: Vec2, dv: Vec2, diameter: f64) -> Option<f64> {
    // Only the positive comparisons lead to a contact, so NaN input (which
    // fails every comparison) falls through to `None`.
    let b = dr.x * dv.x + dr.y * dv.y;
    if b < 0.0 {
        let c = (dr.x * dr.x + dr.y * dr.y) - diameter * diameter;
        if c <= 0.0 {
            return Some(0.0);
        }
        let a = dv.x * dv.x + dv.y * dv.y;
        let cross = dr.x * dv.y - dr.y * dv.x;
        let disc = a * (diameter * diameter) - cross * cross;
        if disc >= 0.0 {
            return Some(c / (disc.sqrt() - b));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::time_to_contact_disk_disk as contact;
    use crate::Vec2;

    #[test]
    fn head_on() {
        // Gap 1 closing at speed 2.
        let t = contact(Vec2::new(2.0, 0.0), Vec2::new(-2.0, 0.0), 1.0);
        assert_eq!(t, Some(0.5));
    }

    #[test]
    fn receding_tangential_and_at_rest_never_collide() {
        let dr = Vec2::new(2.0, 0.0);
        assert_eq!(contact(dr, Vec2::new(1.0, 0.0), 1.0), None);
        assert_eq!(contact(dr, Vec2::new(0.0, 1.0), 1.0), None);
        assert_eq!(contact(dr, Vec2::zeros(), 1.0), None);
        // Overlapping but separating: no collision either.
        assert_eq!(contact(Vec2::new(0.5, 0.0), Vec2::new(1.0, 0.0), 1.0), None);
    }

    #[test]
    fn approaching_overlap_collides_now() {
        let t = contact(Vec2::new(1.0 - 1e-15, 0.0), Vec2::new(-1.0, 0.3), 1.0);
        assert_eq!(t, Some(0.0));
        assert_eq!(
            contact(Vec2::new(1.0, 0.0), Vec2::new(-1.0, 0.0), 1.0),
            Some(0.0)
        );
    }

    #[test]
    fn miss() {
        // Impact parameter 1.5 > 1.
        assert_eq!(
            contact(Vec2::new(5.0, 1.5), Vec2::new(-1.0, 0.0), 1.0),
            None
        );
    }

    #[test]
    fn oblique_exact() {
        // Impact parameter 0.6: contact when the x gap is 0.8, i.e. x = 0.8.
        let t = contact(Vec2::new(3.8, 0.6), Vec2::new(-1.0, 0.0), 1.0).unwrap();
        assert!((t - 3.0).abs() <= 4.0 * f64::EPSILON, "{t}");
    }

    #[test]
    fn nan_input_never_collides() {
        let nan = Vec2::new(f64::NAN, 0.0);
        assert_eq!(contact(nan, Vec2::new(-1.0, 0.0), 1.0), None);
        assert_eq!(contact(Vec2::new(2.0, 0.0), nan, 1.0), None);
    }
}

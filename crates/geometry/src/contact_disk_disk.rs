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
/// Domain: `|dv|` above about 1.5e-154, where `dv . dv` is still a normal
/// number; below it the squares lose their digits and the contact is wrong.
/// Callers keep their pairs above it (the engine stops a gas that cools
/// that far), and within it the result is homogeneous of degree -1 in
/// `dv`, bit for bit, under scaling by powers of two.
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

/// Time at which two disks of equal diameter first touch, given their
/// relative position `dr` and velocity `dv` at time `t0` (a delayed state),
/// or `None` if they recede, pass by, or cannot touch by `horizon` (a time
/// on the clock of `t0`, normally `>= t0`: the earliest event already known).
///
/// A contact is exactly `t0 + `[`time_to_contact_disk_disk`]`(dr, dv,
/// diameter)`, the same bits; the horizon only decides which ones are
/// worth its square root. With `b = dr . dv < 0` (approaching) and
/// `c = |dr|^2 - diameter^2`, the contact is at least `c / (2 |b|)` after
/// `t0` (and at most twice that), so a pair with
/// `c > -2.000001 b (horizon - t0)` is dropped before the square root:
/// - a pair whose exact contact (of the given `dr`, `dv`) is at or before
///   the horizon is never dropped: the factor's slack over 2 (5e-7
///   relative) absorbs the rounding of `b`, `c` and the product. Only a
///   pair grazing so closely that the kernel's own rounding exceeds that
///   slack can be dropped with a rounded contact `dt <= horizon - t0`;
/// - a contact later than `2.00001 (horizon - t0)` is always dropped;
/// - in between it may go either way, and when kept it is exact;
/// - `horizon = +INFINITY` keeps every contact.
///
/// Like the kernel, the result is bitwise symmetric under `(dr, dv) ->
/// (-dr, -dv)` and never NaN for finite input. Inlined always: it is the
/// body of the engine's candidate loop.
#[inline(always)]
pub fn time_of_contact_disk_disk_before(
    dr: Vec2,
    dv: Vec2,
    t0: f64,
    diameter: f64,
    horizon: f64,
) -> Option<f64> {
    // Cheap rejections before the square root: receding pairs (and a disk
    // against itself: dr = dv = 0), and pairs that cannot touch before the
    // horizon. These are the kernel's own `b` and `c` by the same
    // operations (the same bits), which the compiler shares with it.
    let bq = dr.dot(&dv);
    if bq >= 0.0 {
        return None;
    }
    let c = dr.norm_squared() - diameter * diameter;
    if c > -2.000_001 * bq * (horizon - t0) {
        return None;
    }
    time_to_contact_disk_disk(dr, dv, diameter).map(|dt| t0 + dt)
}

#[cfg(test)]
mod tests {
    use super::time_of_contact_disk_disk_before as contact_before;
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
    fn horizon_prunes_late_contacts_only() {
        // Gap 1 closing at speed 2 from t0 = 3: contact at 3.5.
        let (dr, dv) = (Vec2::new(2.0, 0.0), Vec2::new(-2.0, 0.0));
        assert_eq!(contact_before(dr, dv, 3.0, 1.0, f64::INFINITY), Some(3.5));
        assert_eq!(contact_before(dr, dv, 3.0, 1.0, 3.5), Some(3.5));
        // c / (2 |b|) = 3 / 8: pruned once the horizon is closer than that.
        assert_eq!(
            contact_before(dr, dv, 3.0, 1.0, 3.0 + 0.375 * 1.000_001),
            Some(3.5)
        );
        assert_eq!(contact_before(dr, dv, 3.0, 1.0, 3.374), None);
        // Receding: never, whatever the horizon; touching: now.
        assert_eq!(contact_before(-dr, dv, 3.0, 1.0, f64::INFINITY), None);
        let touching = Vec2::new(1.0, 0.0);
        assert_eq!(contact_before(touching, dv, 3.0, 1.0, 3.0), Some(3.0));
    }

    #[test]
    fn nan_input_never_collides() {
        let nan = Vec2::new(f64::NAN, 0.0);
        assert_eq!(contact(nan, Vec2::new(-1.0, 0.0), 1.0), None);
        assert_eq!(contact(Vec2::new(2.0, 0.0), nan, 1.0), None);
    }
}

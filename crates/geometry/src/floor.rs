//! When a disk centre on a parabola (or a line) reaches a given height.

/// Time until a centre at height `y` with vertical velocity `vy`, falling with
/// acceleration `-g` (g >= 0; g = 0 is a straight line), comes down to height
/// `y_floor` (<= y). `None` if it never does (g = 0 and vy >= 0).
/// A centre already at or below `y_floor` by round-off while moving down
/// hits now (`Some(0.0)`); one moving up from there first flies its arc.
///
/// Pinned-down semantics, with `h = y - y_floor`:
/// - `y_floor` infinite (`-INFINITY`: no lower edge) or NaN: `None`.
/// - `g = 0`: `Some(h / -vy)` if `vy < 0` (`Some(0.0)` if also `h <= 0`),
///   else `None`; a centre at rest never arrives, even on the floor.
/// - `g > 0`, `h <= 0`, `vy <= 0`: `Some(0.0)` (at rest it starts falling).
/// - `g > 0`, `h <= 0`, `vy > 0`: the descending crossing after the arc,
///   `(vy + sqrt(vy^2 + 2 g h)) / g`. If round-off put the centre so far below
///   that its apex misses `y_floor`, the discriminant is clamped to 0 and the
///   answer is the apex time `vy / g`, where it turns down: never `Some(0.0)`,
///   so a disk just launched from the floor is not caught again at once.
/// - `g > 0`, `h > 0`: the descending root, as `(vy + sqrt(D)) / g` for
///   `vy >= 0` and as `2 h / (sqrt(D) - vy)` for `vy < 0` (`D = vy^2 + 2 g h`),
///   so that two positive numbers are always added: no cancellation.
///
/// The result is never negative and never NaN for finite `y`, `vy`, `g`.
#[inline]
pub fn time_to_floor(y: f64, vy: f64, g: f64, y_floor: f64) -> Option<f64> {
    debug_assert!(g >= 0.0, "gravity must be >= 0, got {g}");
    let h = y - y_floor;
    // Infinitely far (or NaN): no crossing, and no inf/inf below.
    if !h.is_finite() {
        return None;
    }
    if g == 0.0 {
        // Straight line, exact: no division by g.
        return if vy < 0.0 {
            Some(if h > 0.0 { h / -vy } else { 0.0 })
        } else {
            None
        };
    }
    if h <= 0.0 {
        if vy <= 0.0 {
            return Some(0.0);
        }
        let disc = (vy * vy + 2.0 * g * h).max(0.0);
        return Some((vy + disc.sqrt()) / g);
    }
    let s = (vy * vy + 2.0 * g * h).sqrt();
    Some(if vy >= 0.0 {
        (vy + s) / g
    } else {
        2.0 * h / (s - vy)
    })
}

/// Time until a rising centre at height `y` (< y_ceiling) reaches
/// `y_ceiling`, or `None` if its apex stays below it.
///
/// Pinned-down semantics, with `k = y_ceiling - y`:
/// - `vy <= 0`: `None` (with g >= 0 it never rises), wherever it is.
/// - `y_ceiling` infinite (`+INFINITY`: no upper edge) or NaN: `None`.
/// - `k <= 0` (on or past the ceiling by round-off) and `vy > 0`: `Some(0.0)`.
/// - `g = 0`: `Some(k / vy)`, exact.
/// - `g > 0`: `None` if `vy^2 - 2 g k < 0` (apex `y + vy^2 / 2g` below the
///   ceiling); an apex exactly at it counts as reaching it. Otherwise the
///   ascending root `2 k / (vy + sqrt(vy^2 - 2 g k))`, the cancellation-free
///   form of `(vy - sqrt(..)) / g`, which needs no division by g.
#[inline]
pub fn time_to_ceiling(y: f64, vy: f64, g: f64, y_ceiling: f64) -> Option<f64> {
    debug_assert!(g >= 0.0, "gravity must be >= 0, got {g}");
    if vy <= 0.0 || vy.is_nan() {
        return None;
    }
    let k = y_ceiling - y;
    if !k.is_finite() {
        return None;
    }
    if k <= 0.0 {
        return Some(0.0);
    }
    if g == 0.0 {
        return Some(k / vy);
    }
    let disc = vy * vy - 2.0 * g * k;
    if disc < 0.0 {
        return None;
    }
    Some(2.0 * k / (vy + disc.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::{time_to_ceiling, time_to_floor};

    #[test]
    fn free_fall_from_rest() {
        // h = g t^2 / 2 with g = 2, h = 4: t = 2.
        assert_eq!(time_to_floor(4.5, 0.0, 2.0, 0.5), Some(2.0));
    }

    #[test]
    fn thrown_up_then_down() {
        // y = 1 + 3t - t^2 (g = 2) reaches 1 again at t = 3.
        assert_eq!(time_to_floor(1.0, 3.0, 2.0, 1.0), Some(3.0));
        // Thrown down: 1 - 1t - t^2 = -1 at t = 1.
        assert_eq!(time_to_floor(1.0, -1.0, 2.0, -1.0), Some(1.0));
    }

    #[test]
    fn no_field_is_linear_and_exact() {
        assert_eq!(time_to_floor(3.0, -0.5, 0.0, 1.0), Some(4.0));
        assert_eq!(time_to_floor(3.0, 0.5, 0.0, 1.0), None);
        assert_eq!(time_to_floor(3.0, 0.0, 0.0, 1.0), None);
        assert_eq!(time_to_floor(1.0, 0.0, 0.0, 1.0), None);
        assert_eq!(time_to_floor(1.0 - 1e-16, -1.0, 0.0, 1.0), Some(0.0));
    }

    #[test]
    fn at_or_below_floor_moving_down_hits_now() {
        assert_eq!(time_to_floor(0.5, -1.0, 1.0, 0.5), Some(0.0));
        assert_eq!(time_to_floor(0.5, 0.0, 1.0, 0.5), Some(0.0));
        assert_eq!(time_to_floor(0.5 - 1e-16, -0.0, 1.0, 0.5), Some(0.0));
    }

    #[test]
    fn launched_from_floor_flies_full_arc() {
        assert_eq!(time_to_floor(0.5, 1.0, 1.0, 0.5), Some(2.0));
        let t = time_to_floor(0.5 - 1e-16, 1.0, 1.0, 0.5).unwrap();
        assert!(t > 2.0 - 1e-12 && t <= 2.0, "{t}");
    }

    /// Round-off below the floor with a tiny upward speed: the arc never
    /// reaches the floor again; answer the apex, never NaN and never 0.
    #[test]
    fn below_floor_with_tiny_upward_speed_gives_apex_not_nan() {
        let t = time_to_floor(0.5 - 1e-12, 1e-10, 1e-3, 0.5).unwrap();
        assert_eq!(t, 1e-10 / 1e-3);
    }

    #[test]
    fn infinite_floor_is_never_reached() {
        assert_eq!(time_to_floor(1.0, -1.0, 1.0, f64::NEG_INFINITY), None);
        assert_eq!(time_to_floor(1.0, -1.0, 0.0, f64::NEG_INFINITY), None);
    }

    #[test]
    fn ceiling() {
        // y = 1 + 3t - t^2 reaches 3 at t = 1 (rising) and t = 2.
        assert_eq!(time_to_ceiling(1.0, 3.0, 2.0, 3.0), Some(1.0));
        // Apex 1 + 9/4 = 3.25 < 3.5.
        assert_eq!(time_to_ceiling(1.0, 3.0, 2.0, 3.5), None);
        // Apex exactly at the ceiling counts: t = vy / g.
        assert_eq!(time_to_ceiling(1.0, 3.0, 2.0, 3.25), Some(1.5));
        assert_eq!(time_to_ceiling(1.0, -3.0, 2.0, 3.0), None);
        assert_eq!(time_to_ceiling(1.0, 0.0, 0.0, 3.0), None);
        assert_eq!(time_to_ceiling(1.0, 0.5, 0.0, 3.0), Some(4.0));
        assert_eq!(time_to_ceiling(3.0, 0.5, 1.0, 3.0), Some(0.0));
        assert_eq!(time_to_ceiling(3.0, -0.5, 1.0, 3.0), None);
        assert_eq!(time_to_ceiling(1.0, 0.5, 0.0, f64::INFINITY), None);
        assert_eq!(time_to_ceiling(1.0, 1e300, 1e-6, f64::INFINITY), None);
    }
}

//! Properties of `time_to_floor` and `time_to_ceiling`.
//!
//! Tolerances: a height evaluated at time `t` is rounded at the magnitude of
//! its terms, `|y| + |vy| t + g t^2`; a time error `dt` moves the height by
//! the vertical speed times `dt`, at most `(|vy| + g t) dt`. So a relative
//! time error of a few eps shows as `tol = 16 eps (|y| + |y_edge| + |vy| t +
//! g t^2)`, which is what "on the floor" is checked against.

mod common;

use common::{EPS, SAMPLES, config, gravity, height, log_uniform, samples_before, signed_or_zero};
use edisks_geometry::{time_to_ceiling, time_to_floor};
use proptest::prelude::*;

fn height_tol(y: f64, vy: f64, g: f64, edge: f64, t: f64) -> f64 {
    16.0 * EPS * (y.abs() + edge.abs() + vy.abs() * t + g * t * t)
}

/// The time is the first arrival at the floor: never below it before.
fn assert_above_until(y: f64, vy: f64, g: f64, yf: f64, t: f64) -> Result<(), TestCaseError> {
    for s in samples_before(t, SAMPLES) {
        let below = yf - height(y, vy, g, s);
        prop_assert!(
            below <= height_tol(y, vy, g, yf, s),
            "below the floor by {below} at {s} < {t}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(10_000, 0xF100_0001))]

    /// From above the floor (heights up to 1e6, speeds 1e-8..1e4, g in
    /// {0} and 1e-6..1, floors anywhere in [-1e6, 1e6]): `None` exactly for
    /// g = 0 moving up or at rest; otherwise a finite time at which the
    /// centre is on the floor, and it is never below the floor before.
    #[test]
    fn floor_hit_is_first_and_on_floor(
        yf in prop_oneof![Just(0.5), -1e6..1e6f64],
        h in log_uniform(-12.0, 6.0),
        vy in signed_or_zero(-8.0, 4.0),
        g in gravity(),
    ) {
        let y = yf + h;
        let t = time_to_floor(y, vy, g, yf);
        if g == 0.0 && vy >= 0.0 {
            prop_assert_eq!(t, None);
            return Ok(());
        }
        prop_assert!(t.is_some(), "missed the floor");
        let t = t.unwrap();
        prop_assert!(t.is_finite() && t >= 0.0, "t = {t}");
        let miss = (height(y, vy, g, t) - yf).abs();
        prop_assert!(miss <= height_tol(y, vy, g, yf, t), "off the floor by {miss} at {t}");
        // Arriving, not leaving: the vertical velocity points down.
        prop_assert!(vy - g * t <= 0.0, "crossing upward at {t}");
        assert_above_until(y, vy, g, yf, t)?;
    }

    /// At or below the floor by round-off: moving down (or at rest under
    /// gravity) hits now; moving up first flies its arc, to about 2 vy / g.
    #[test]
    fn floor_from_round_off_below(
        below in prop_oneof![Just(0.0), log_uniform(-16.0, -12.0)],
        vy in signed_or_zero(-8.0, 2.0),
        g in gravity(),
    ) {
        let yf = 0.5;
        let y = yf - below;
        let t = time_to_floor(y, vy, g, yf);
        if vy < 0.0 || (vy == 0.0 && g > 0.0) {
            prop_assert_eq!(t, Some(0.0));
        } else if g == 0.0 {
            prop_assert_eq!(t, None);
        } else {
            let t = t.unwrap();
            let arc = 2.0 * vy / g;
            prop_assert!(t > 0.0 && t <= arc * (1.0 + 4.0 * EPS), "t = {t}, full arc {arc}");
            // Shortened by at most the time to climb `below` (or the whole
            // arc when the apex misses the floor: then t is the apex time).
            prop_assert!(t >= 0.5 * arc * (1.0 - 4.0 * EPS), "t = {t}, arc {arc}");
            if vy * vy > 4.0 * g * below {
                let miss = (height(y, vy, g, t) - yf).abs();
                prop_assert!(miss <= height_tol(y, vy, g, yf, t) + below, "off by {miss}");
            }
        }
    }

    /// Moving the floor and the centre together changes the time only
    /// through the rounding of the shifted heights, divided by the impact
    /// speed `w = sqrt(vy^2 + 2 g h)`.
    #[test]
    fn floor_invariant_under_common_translation(
        h in log_uniform(-6.0, 3.0),
        vy in signed_or_zero(-3.0, 2.0),
        g in gravity(),
        shift in -1e6..1e6f64,
    ) {
        prop_assume!(!(g == 0.0 && vy >= 0.0));
        let yf = 0.5;
        let y = yf + h;
        let t0 = time_to_floor(y, vy, g, yf).unwrap();
        let t1 = time_to_floor(y + shift, vy, g, yf + shift).unwrap();
        let w = (vy * vy + 2.0 * g * h).sqrt();
        let tol = 4.0 * EPS * (y.abs() + yf.abs() + 2.0 * shift.abs()) / w + 16.0 * EPS * t0;
        prop_assert!((t1 - t0).abs() <= tol, "t0 = {t0}, t1 = {t1}, tol {tol}");
    }

    /// Flying part of the way and asking again gives the rest of the way:
    /// what the engine's delayed states rely on.
    #[test]
    fn floor_time_consistent_along_the_flight(
        h in log_uniform(-3.0, 4.0),
        vy in signed_or_zero(-3.0, 2.0),
        g in gravity(),
        frac in 0.0..0.99f64,
    ) {
        prop_assume!(!(g == 0.0 && vy >= 0.0));
        let yf = 0.5;
        let y = yf + h;
        let t = time_to_floor(y, vy, g, yf).unwrap();
        let tau = frac * t;
        let (y1, vy1) = (height(y, vy, g, tau), vy - g * tau);
        let rest = time_to_floor(y1, vy1, g, yf).unwrap();
        let w = (vy * vy + 2.0 * g * h).sqrt();
        let tol = height_tol(y, vy, g, yf, tau) / w + 16.0 * EPS * t;
        prop_assert!((tau + rest - t).abs() <= tol, "t = {t}, tau + rest = {}", tau + rest);
    }

    /// Ceiling: a rising centre below it reaches it (ascending, first
    /// crossing) iff its apex does; falling or at rest never does.
    #[test]
    fn ceiling_is_ascending_first_crossing_or_apex_below(
        k in log_uniform(-12.0, 6.0),
        vy in signed_or_zero(-8.0, 4.0),
        g in gravity(),
        yc in prop_oneof![Just(2.0), -1e6..1e6f64],
    ) {
        let y = yc - k;
        // The distance actually left after rounding y (0 if k < ulp(yc)).
        let k = yc - y;
        let t = time_to_ceiling(y, vy, g, yc);
        if vy <= 0.0 {
            prop_assert_eq!(t, None);
            return Ok(());
        }
        if k == 0.0 {
            prop_assert_eq!(t, Some(0.0));
            return Ok(());
        }
        // Apex rise vy^2 / 2g against k, with a margin for rounding of y.
        let margin = 8.0 * EPS * (y.abs() + yc.abs());
        let rise = if g > 0.0 { vy * vy / (2.0 * g) } else { f64::INFINITY };
        match t {
            None => {
                prop_assert!(rise <= k * (1.0 + 8.0 * EPS) + margin, "missed: rise {rise} > {k}");
            }
            Some(t) => {
                prop_assert!(rise >= k * (1.0 - 8.0 * EPS) - margin, "phantom: rise {rise} < {k}");
                prop_assert!(t.is_finite() && t > 0.0, "t = {t}");
                let miss = (height(y, vy, g, t) - yc).abs();
                prop_assert!(miss <= height_tol(y, vy, g, yc, t), "off the ceiling by {miss}");
                prop_assert!(vy - g * t >= -16.0 * EPS * (vy + g * t), "descending at {t}");
                for s in samples_before(t, SAMPLES) {
                    let above = height(y, vy, g, s) - yc;
                    prop_assert!(above <= height_tol(y, vy, g, yc, s), "crossed before {t} at {s}");
                }
            }
        }
    }
}

/// Huge heights with tiny gravity: the discriminant is dominated by 2 g h.
#[test]
fn floor_from_huge_height_with_tiny_gravity_is_finite() {
    for vy in [-1e4, -1.0, -1e-8, 0.0, 1e-8, 1.0, 1e4] {
        let t = time_to_floor(1e6, vy, 1e-6, 0.5).unwrap();
        assert!(t.is_finite() && t > 0.0, "vy = {vy}: t = {t}");
        let miss = (height(1e6, vy, 1e-6, t) - 0.5).abs();
        assert!(
            miss <= height_tol(1e6, vy, 1e-6, 0.5, t),
            "vy = {vy}: off by {miss}"
        );
    }
}

/// Thrown down fast from near the floor: `(vy + sqrt(D)) / g` would cancel
/// to a fraction of its digits; the `vy < 0` branch must use `2h / (...)`.
#[test]
fn fast_downward_throw_keeps_its_digits() {
    let (h, vy, g) = (1e-6, -1e3, 1e-6);
    let t = time_to_floor(h, vy, g, 0.0).unwrap();
    let expected = h / -vy; // gravity changes it by ~1e-27 s here
    assert!(
        (t - expected).abs() <= 4.0 * EPS * expected,
        "t = {t}, expected {expected}"
    );
}

/// Fast rise to a near ceiling under weak gravity: `(vy - sqrt(D)) / g`
/// would cancel; `2k / (vy + sqrt(D))` keeps full precision.
#[test]
fn fast_rise_to_near_ceiling_keeps_its_digits() {
    let (k, vy, g) = (1e-6, 1e3, 1e-6);
    let t = time_to_ceiling(-k, vy, g, 0.0).unwrap();
    let expected = k / vy;
    assert!(
        (t - expected).abs() <= 4.0 * EPS * expected,
        "t = {t}, expected {expected}"
    );
}

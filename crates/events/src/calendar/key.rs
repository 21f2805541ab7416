//! Order-preserving integer keys for f64 times, and the bucket numbering.

/// Maps a time to an `i64` whose signed order is [`f64::total_cmp`]'s order,
/// so that the calendar and the reference heap agree even on `-0.0`, and
/// comparisons on the hot path are integer ones.
#[inline]
pub(super) fn key_of(time: f64) -> i64 {
    let bits = time.to_bits() as i64;
    // Negative floats: flip every bit but the sign (as `total_cmp` does).
    bits ^ ((((bits >> 63) as u64) >> 1) as i64)
}

/// Inverse of [`key_of`] (bit for bit).
#[inline]
pub(super) fn time_of(key: i64) -> f64 {
    f64::from_bits((key ^ ((((key >> 63) as u64) >> 1) as i64)) as u64)
}

/// `floor(x)` as an `i64`, saturating at the ends of its range.
///
/// Written out because `f64::floor` is a library call on baseline x86-64;
/// all that matters for correctness is that it is monotone in `x`.
#[inline]
pub(super) fn floor_i64(x: f64) -> i64 {
    let i = x as i64;
    i.saturating_sub(i64::from((i as f64) > x))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLES: [f64; 13] = [
        f64::MIN,
        -1e300,
        -2.5,
        -1.0,
        -1e-300,
        -0.0,
        0.0,
        1e-310,
        1e-300,
        0.75,
        1.0,
        1e300,
        f64::MAX,
    ];

    #[test]
    fn keys_follow_total_order_and_round_trip() {
        for a in SAMPLES {
            assert_eq!(time_of(key_of(a)).to_bits(), a.to_bits());
            for b in SAMPLES {
                assert_eq!(key_of(a).cmp(&key_of(b)), a.total_cmp(&b), "{a} vs {b}");
            }
        }
    }

    #[test]
    fn floor_matches_std_and_saturates() {
        for x in [-3.5, -3.0, -0.5, -0.0, 0.0, 0.5, 2.0, 2.999, 1e15 + 0.5] {
            assert_eq!(floor_i64(x), x.floor() as i64, "{x}");
        }
        assert_eq!(floor_i64(1e300), i64::MAX);
        assert_eq!(floor_i64(-1e300), i64::MIN);
        assert_eq!(floor_i64(f64::INFINITY), i64::MAX);
        assert_eq!(floor_i64(f64::NEG_INFINITY), i64::MIN);
    }

    #[test]
    fn floor_is_monotone() {
        let mut prev = i64::MIN;
        let mut x = -1e20;
        while x < 1e20 {
            let f = floor_i64(x);
            assert!(f >= prev);
            prev = f;
            x = if x.abs() < 1.0 {
                x + 0.125
            } else {
                x * if x < 0.0 { 0.9 } else { 1.1 }
            };
        }
    }
}

//! The nearest periodic image of a separation: one kernel, used by the
//! collision (the prediction works with its cells' image shifts).

/// `d - p * (d / p).round()` for a separation `d` of two wrapped centres
/// (`|d| < 1.5 p`), bit for bit, without the division and the library call
/// of `round`: the quotient rounds to +-1 exactly when `|d| >= p / 2` (the
/// halving is exact, the correctly rounded division is monotone, and just
/// below p / 2 the quotient stays below 0.5), and then `p * 1.0 == p`.
#[inline(always)]
pub(crate) fn nearest_image(d: f64, p: f64) -> f64 {
    let half = 0.5 * p;
    if d >= half {
        d - p
    } else if d <= -half {
        d + p
    } else {
        // `d - p * (+-0.0)` is `d`, except that -0.0 becomes +0.0.
        d + 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::nearest_image;
    use crate::testutil::lcg;

    /// The nearest-image shift equals the division-and-round form bit for bit.
    #[test]
    fn nearest_image_matches_round() {
        let mut s = 11;
        for p in [1.0, 3.0, 80.0, 200.0, 79.823_456_7] {
            let half: f64 = 0.5 * p;
            let mut cases = vec![0.0, -0.0, half, -half, p, -p, 1.2 * p, -1.2 * p];
            for x in [half, -half] {
                cases.push(f64::from_bits(x.to_bits() - 1));
                cases.push(f64::from_bits(x.to_bits() + 1));
            }
            for _ in 0..10_000 {
                cases.push((2.8 * lcg(&mut s) - 1.4) * p);
            }
            for d in cases {
                let reference = d - p * (d / p).round();
                assert_eq!(
                    nearest_image(d, p).to_bits(),
                    reference.to_bits(),
                    "{d} {p}"
                );
            }
        }
    }
}

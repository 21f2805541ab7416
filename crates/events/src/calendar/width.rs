//! The bucket width, from the sorted pending times at a rebuild.

/// How many of the earliest entries give the typical separation.
pub(super) const SAMPLE: usize = 25;

/// Fraction of the pending entries the year (all buckets) should span, so
/// that few pushes overflow into the far heap.
pub(super) const COVER: f64 = 0.99;

/// Bounds of the width in typical front separations: at least one, so pops
/// rarely step over empty buckets; at most this many, so the bucket being
/// served stays a small heap even when the year is stretched by a tail.
const MIN_SEPARATIONS: f64 = 1.0;
const MAX_SEPARATIONS: f64 = 64.0;

/// The width is at least this fraction of the spread width (the year
/// spanning the cover), however dense the front: a cluster of near-ties at
/// the front (at N = 1e7 on a lattice, disks a rounding error from a cell
/// wall, all crossing within 1e-12) once gave a separation 1e6 times below
/// the bulk's, a year that held a handful of entries, and pops that stepped
/// over millions of empty buckets each.
const MIN_SPREAD_FRACTION: f64 = 1.0 / 64.0;

/// Widths are kept in a range whose reciprocal is finite and non-zero.
const MIN_WIDTH: f64 = 1e-290;
const MAX_WIDTH: f64 = 1e290;

/// Brown's typical separation of `front`, the earliest pending times in
/// ascending order: the mean gap, then the mean again over the gaps not
/// larger than twice the first mean, so that a few outliers (the gap before
/// a far-future entry) do not inflate it. `None` when the sample tells
/// nothing (fewer than two, all equal, or too far apart to subtract).
pub(super) fn separation(front: &[f64]) -> Option<f64> {
    let (&first, &last) = (front.first()?, front.last()?);
    let gaps = front.len().checked_sub(1).filter(|&g| g > 0)? as f64;
    let mean = (last - first) / gaps;
    if !(mean.is_finite() && mean > 0.0) {
        return None;
    }
    let (sum, count) = front
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|&g| g <= 2.0 * mean)
        .fold((0.0, 0.0), |(s, c), g| (s + g, c + 1.0));
    // Many ties then one jump leaves only zero gaps: fall back to the mean.
    Some(if sum > 0.0 { sum / count } else { mean })
}

/// The width for `buckets` buckets: the year spans `cover` (the time from
/// the earliest entry to the [`COVER`] quantile), bounded by the typical
/// front separation of `front`, and never below [`MIN_SPREAD_FRACTION`] of
/// the spread. `None` keeps the old width (all times
/// equal).
pub(super) fn choose_width(front: &[f64], cover: f64, buckets: usize) -> Option<f64> {
    let spread = Some(cover / buckets as f64).filter(|c| c.is_finite() && *c > 0.0);
    let width = match (separation(front), spread) {
        (Some(s), Some(c)) => c
            .clamp(MIN_SEPARATIONS * s, MAX_SEPARATIONS * s)
            .max(MIN_SPREAD_FRACTION * c),
        (Some(s), None) => MAX_SEPARATIONS * s,
        (None, Some(c)) => c,
        (None, None) => return None,
    };
    Some(width.clamp(MIN_WIDTH, MAX_WIDTH))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_spacing() {
        let t: Vec<f64> = (0..25).map(|i| 10.0 + 0.5 * f64::from(i)).collect();
        assert!((separation(&t).unwrap() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn an_outlier_does_not_inflate_the_separation() {
        let mut t: Vec<f64> = (0..24).map(f64::from).collect();
        t.push(1e6);
        assert!((separation(&t).unwrap() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn degenerate_samples() {
        assert_eq!(separation(&[]), None);
        assert_eq!(separation(&[1.0]), None);
        assert_eq!(separation(&[2.0, 2.0, 2.0]), None);
        assert_eq!(separation(&[-f64::MAX, f64::MAX]), None);
        // Ties then a jump: the mean gap.
        assert_eq!(separation(&[0.0, 0.0, 0.0, 0.0, 8.0]), Some(2.0));
    }

    #[test]
    fn width_spans_the_cover_within_bounds() {
        let front: Vec<f64> = (0..25).map(f64::from).collect();
        assert_eq!(choose_width(&front, 200.0, 100), Some(2.0));
        assert_eq!(choose_width(&front, 10.0, 100), Some(MIN_SEPARATIONS));
        assert_eq!(
            choose_width(&front, 1e9, 100),
            Some(1e7 * MIN_SPREAD_FRACTION)
        );
        assert_eq!(choose_width(&front, 6400.0, 100), Some(MAX_SEPARATIONS));
        assert_eq!(choose_width(&[3.0, 3.0], 50.0, 10), Some(5.0));
        assert_eq!(choose_width(&[3.0, 3.0], 0.0, 10), None);
        let w = choose_width(&[0.0, 1e-320], 1e-320, 1 << 20).unwrap();
        assert!(w > 0.0 && (1.0 / w).is_finite());
        let w = choose_width(&[-f64::MAX, f64::MAX], f64::INFINITY, 16);
        assert_eq!(w, None);
    }
}

//! Exact area of a disk inside a horizontal strip.

use std::f64::consts::{FRAC_PI_2, PI};

/// Area of a disk of radius `a` lying below the line at height `h` above
/// its centre (`h` is clamped to `[-a, a]`):
/// `a^2 (pi/2 + asin(h/a)) + h sqrt(a^2 - h^2)`.
pub fn area_below(h: f64, a: f64) -> f64 {
    // A line on or past the rim (two of a disk's three strip boundaries):
    // the clamped formula gives exactly 0 and a^2 pi there, since
    // asin(-1) = -pi/2 and asin(1) = pi/2; skip the asin call.
    if h <= -a {
        return 0.0;
    }
    if h >= a {
        return a * a * PI;
    }
    let h = h.clamp(-a, a);
    let s = (h / a).clamp(-1.0, 1.0);
    a * a * (FRAC_PI_2 + s.asin()) + h * (a * a - h * h).max(0.0).sqrt()
}

/// Area of the disk of radius `a` centred at height `yc` inside the strip
/// `[y0, y1)`: the definition `LayerGrid::for_each_piece` must reproduce
/// (it shares each boundary between two strips), kept for its tests.
#[cfg(test)]
pub fn area_in_strip(yc: f64, a: f64, y0: f64, y1: f64) -> f64 {
    (area_below(y1 - yc, a) - area_below(y0 - yc, a)).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn whole_half_and_empty() {
        assert!((area_in_strip(0.5, 0.5, 0.0, 1.0) - PI / 4.0).abs() < 1e-15);
        assert!((area_in_strip(1.0, 0.5, 0.0, 1.0) - PI / 8.0).abs() < 1e-15);
        assert!((area_in_strip(1.0, 0.5, 1.0, 2.0) - PI / 8.0).abs() < 1e-15);
        assert_eq!(area_in_strip(3.0, 0.5, 0.0, 1.0), 0.0);
    }

    #[test]
    fn circular_segment() {
        // Segment above a chord at distance h from the centre:
        // a^2 acos(h/a) - h sqrt(a^2 - h^2).
        let (a, h) = (0.5f64, 0.25f64);
        let seg = a * a * (h / a).acos() - h * (a * a - h * h).sqrt();
        assert!((area_in_strip(0.0, a, h, 10.0) - seg).abs() < 1e-15);
        assert!((area_in_strip(0.0, a, -10.0, -h) - seg).abs() < 1e-15);
        assert!((area_in_strip(0.0, a, -h, h) - (PI * a * a - 2.0 * seg)).abs() < 1e-15);
    }

    /// The formula without the rim shortcuts, as it was.
    fn area_below_formula(h: f64, a: f64) -> f64 {
        let h = h.clamp(-a, a);
        let s = (h / a).clamp(-1.0, 1.0);
        a * a * (FRAC_PI_2 + s.asin()) + h * (a * a - h * h).max(0.0).sqrt()
    }

    #[test]
    fn rim_shortcuts_equal_the_formula_bit_for_bit() {
        use crate::testutil::{rng, uniform_open};
        let mut r = rng(5);
        for &a in &[0.5f64, 0.3, 1.0, 0.123] {
            // On the rim, just inside and outside it, and far out.
            let mut hs = vec![-a, a, -2.0 * a, 2.0 * a, -1e300, 1e300];
            for &x in &[a, -a] {
                hs.push(f64::from_bits(x.to_bits() - 1));
                hs.push(f64::from_bits(x.to_bits() + 1));
            }
            hs.extend((0..1000).map(|_| 3.0 * a * (2.0 * uniform_open(&mut r) - 1.0)));
            for h in hs {
                let (new, old) = (area_below(h, a), area_below_formula(h, a));
                assert_eq!(new.to_bits(), old.to_bits(), "a {a} h {h}: {new} vs {old}");
            }
        }
    }

    #[test]
    fn strips_partition_the_disk() {
        for &yc in &[0.5f64, 0.73, 1.0, 2.31, 7.77] {
            for &t in &[0.1f64, 0.3, 1.0, 2.5] {
                let j0 = ((yc - 0.5) / t).floor() as i64;
                let j1 = ((yc + 0.5) / t).floor() as i64;
                let total: f64 = (j0..=j1)
                    .map(|j| area_in_strip(yc, 0.5, j as f64 * t, (j + 1) as f64 * t))
                    .sum();
                assert!((total - PI / 4.0).abs() < 1e-14, "yc {yc} t {t}: {total}");
            }
        }
    }
}

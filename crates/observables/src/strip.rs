//! Exact area of a disk inside a horizontal strip.

use std::f64::consts::FRAC_PI_2;

/// Area of a disk of radius `a` lying below the line at height `h` above
/// its centre (`h` is clamped to `[-a, a]`):
/// `a^2 (pi/2 + asin(h/a)) + h sqrt(a^2 - h^2)`.
pub fn area_below(h: f64, a: f64) -> f64 {
    let h = h.clamp(-a, a);
    let s = (h / a).clamp(-1.0, 1.0);
    a * a * (FRAC_PI_2 + s.asin()) + h * (a * a - h * h).max(0.0).sqrt()
}

/// Area of the disk of radius `a` centred at height `yc` inside the strip
/// `[y0, y1)`.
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

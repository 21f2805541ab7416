//! Numbers as the report prints them: a value with its error to two
//! significant digits of the error, or a value to a number of significant
//! digits. Shared by the report and the texts other files write for it.

use crate::merge::Merged;

/// A merged estimate as `mean ± error`.
pub fn pm(m: Merged) -> String {
    num_err(m.mean, m.error)
}

/// `v ± e` with the error to two significant digits.
pub fn num_err(v: f64, e: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if !(e.is_finite() && e > 0.0) {
        return sig(v, 4);
    }
    let digits = (-(e.log10().floor()) + 1.0).max(0.0) as usize;
    format!("{v:.digits$} ± {e:.digits$}")
}

/// `v` to `n` significant digits (no fewer integer digits).
pub fn sig(v: f64, n: i32) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let d = (n - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.d$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_with_errors() {
        assert_eq!(num_err(0.48123, 0.0123), "0.481 ± 0.012");
        assert_eq!(num_err(19.04, 0.5), "19.04 ± 0.50");
        assert_eq!(num_err(f64::NAN, 1.0), "n/a");
    }

    #[test]
    fn significant_digits() {
        assert_eq!(sig(0.062_83, 3), "0.0628");
        assert_eq!(sig(1234.4, 2), "1234");
        assert_eq!(sig(0.0, 3), "0");
    }
}

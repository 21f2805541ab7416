//! Special functions the fits need: the gamma function (Lanczos), the
//! regularized incomplete gamma functions, and the tails of the Gaussian and
//! stretched-exponential laws built on them.

use std::f64::consts::PI;

/// Lanczos coefficients for g = 7, n = 9 (relative error below 1e-15 for
/// positive arguments).
const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

fn lanczos_sum(z: f64) -> f64 {
    // z = x - 1
    let mut a = LANCZOS[0];
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (z + i as f64);
    }
    a
}

/// ln Gamma(x) for x > 0.
pub fn ln_gamma(x: f64) -> f64 {
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1-x) = pi / sin(pi x), x in (0, 1/2).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let z = x - 1.0;
    let t = z + LANCZOS_G + 0.5;
    0.5 * (2.0 * PI).ln() + (z + 0.5) * t.ln() - t + lanczos_sum(z).ln()
}

/// Gamma(x) for any real x that is not a pole (NaN at 0, -1, -2, ...).
pub fn gamma(x: f64) -> f64 {
    if x < 0.5 {
        if x <= 0.0 && x == x.floor() {
            return f64::NAN;
        }
        let s = (PI * x).sin();
        return PI / (s * gamma(1.0 - x));
    }
    if x > 171.7 {
        return f64::INFINITY;
    }
    let z = x - 1.0;
    let t = z + LANCZOS_G + 0.5;
    // Split the power so that t^(z+1/2) does not overflow before e^-t.
    let h = t.powf(0.5 * (z + 0.5));
    (2.0 * PI).sqrt() * h * (h * (-t).exp()) * lanczos_sum(z)
}

/// The regularized incomplete gamma functions (P(a, x), Q(a, x)) for
/// a > 0, x >= 0, each computed directly (the smaller one is never
/// obtained as 1 minus the larger, so far tails keep their digits).
pub fn incomplete_gamma(a: f64, x: f64) -> (f64, f64) {
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    if x.is_infinite() {
        return (1.0, 0.0);
    }
    let front = (a * x.ln() - x - ln_gamma(a)).exp();
    if x < a + 1.0 {
        // Series: P = front / a * sum x^n / ((a+1)...(a+n)).
        let mut term = 1.0 / a;
        let mut sum = term;
        let mut ap = a;
        for _ in 0..1000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-17 {
                break;
            }
        }
        let p = (front * sum).min(1.0);
        (p, 1.0 - p)
    } else {
        // Continued fraction for Q (modified Lentz).
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        let q = (front * h).min(1.0);
        (1.0 - q, q)
    }
}

/// P(X > z) for a standard normal X and z >= 0.
pub fn gaussian_tail(z: f64) -> f64 {
    0.5 * incomplete_gamma(0.5, 0.5 * z * z).1
}

/// P(X > x) for x >= 0 under beta/(2 x0 Gamma(1/beta)) exp(-|x/x0|^beta):
/// |X/x0|^beta is Gamma(1/beta, 1) distributed.
pub fn stretched_tail(x: f64, x0: f64, beta: f64) -> f64 {
    0.5 * incomplete_gamma(1.0 / beta, (x / x0).powf(beta)).1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn gamma_known_values() {
        // Reference values from Python's math.gamma (correctly rounded to
        // about 1 ulp) and exact factorials.
        let cases = [
            (0.1, 9.513507698668732),
            (0.25, 3.6256099082219087),
            (0.5, 1.7724538509055159),
            (1.0, 1.0),
            (1.5, 0.886226925452758),
            (2.5, 1.3293403881791372),
            (1.0 / 0.85, 0.924761817563202),
            (3.0 / 0.85, 3.433437059253139),
            (5.0 / 0.85, 98.3011613690363),
            (10.0, 362880.0),
            (20.5, 5.406242982335075e17),
            (-0.5, -3.544907701811032),
            (-1.5, 2.3632718012073544),
        ];
        for (x, g) in cases {
            let v = gamma(x);
            assert!(close(v, g, 1e-13), "Gamma({x}) = {v}, want {g}");
            if x > 0.0 {
                assert!((ln_gamma(x) - g.ln()).abs() < 1e-13 * g.ln().abs().max(1.0));
            }
        }
        for n in 1..=20u32 {
            let f: f64 = (1..n).map(f64::from).product();
            assert!(close(gamma(f64::from(n)), f, 1e-13), "{n}");
        }
        assert!(gamma(0.0).is_nan() && gamma(-3.0).is_nan());
    }

    #[test]
    #[allow(clippy::excessive_precision)] // the reference digits as printed
    fn incomplete_gamma_known_values() {
        // Reference values from mpmath at 30 digits.
        let cases = [
            (0.5, 0.3, 0.561421973919000136, 0.438578026080999864),
            (1.0 / 0.85, 2.0, 0.823498550191429326, 0.176501449808570674),
            (
                1.0 / 0.85,
                40.0,
                0.999999999999999991,
                8.8467039347198052e-18,
            ),
            (3.0, 0.5, 0.0143876779669706866, 0.985612322033029313),
            (0.5, 50.0, 1.0, 1.52397060483210521e-23),
            (5.0, 5.0, 0.559506714934787589, 0.440493285065212411),
        ];
        for (a, x, p, q) in cases {
            let (pp, qq) = incomplete_gamma(a, x);
            assert!(close(pp, p, 1e-13), "P({a},{x}) = {pp}, want {p}");
            assert!(close(qq, q, 1e-12), "Q({a},{x}) = {qq}, want {q}");
        }
    }

    #[test]
    fn gaussian_tail_is_erfc() {
        // erfc values from Python's math.erfc: tail(z) = erfc(z/sqrt2)/2.
        let s2 = std::f64::consts::SQRT_2;
        assert!(close(
            gaussian_tail(s2),
            0.5 * (1.0 - 0.8427007929497149),
            1e-13
        ));
        assert!(close(
            gaussian_tail(3.0 * s2),
            0.5 * 2.2090496998585438e-05,
            1e-12
        ));
        assert!(close(
            gaussian_tail(6.0 * s2),
            0.5 * 2.1519736712498916e-17,
            1e-12
        ));
        assert_eq!(gaussian_tail(0.0), 0.5);
    }

    #[test]
    fn stretched_tail_at_beta_one_is_laplace() {
        for x in [0.0, 0.3, 1.0, 5.0, 30.0] {
            let t = stretched_tail(x, 2.0, 1.0);
            assert!(close(t, 0.5 * (-x / 2.0f64).exp(), 1e-13), "{x}: {t}");
        }
    }
}

//! Portable ln and cos(2 pi u): the same bits on every platform.
//!
//! `f64::ln` and `f64::cos` call the platform's libm, whose last bit differs
//! between glibc, macOS and Windows. Everything else the simulation computes
//! (+, -, *, /, sqrt) is exactly rounded by IEEE 754, so these two functions
//! are all that stands between a seed and a trajectory identical everywhere.
//! They are ports of fdlibm's `e_log.c`, `k_sin.c` and `k_cos.c` (Sun
//! Microsystems, 1993: "Permission to use, copy, modify, and distribute this
//! software is freely granted, provided that this notice is preserved"),
//! using only IEEE operations; errors below 1 ulp.

// Constants as bit patterns, so that no decimal-to-binary conversion can move
// them; the decimal values are fdlibm's.
/// 6.93147180369123816490e-01, ln 2 rounded to 32 significant bits.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// 1.90821492927058770002e-10, ln 2 - LN2_HI.
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
const LG1: f64 = f64::from_bits(0x3fe5_5555_5555_5593); // 6.666666666666735130e-01
const LG2: f64 = f64::from_bits(0x3fd9_9999_9997_fa04); // 3.999999999940941908e-01
const LG3: f64 = f64::from_bits(0x3fd2_4924_9422_9359); // 2.857142874366239149e-01
const LG4: f64 = f64::from_bits(0x3fcc_71c5_1d8e_78af); // 2.222219843214978396e-01
const LG5: f64 = f64::from_bits(0x3fc7_4664_96cb_03de); // 1.818357216161805012e-01
const LG6: f64 = f64::from_bits(0x3fc3_9a09_d078_c69f); // 1.531383769920937332e-01
const LG7: f64 = f64::from_bits(0x3fc2_f112_df3e_5244); // 1.479819860511658591e-01

const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549); // -1.66666666666666324348e-01
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6); // 8.33333333332248946124e-03
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5); // -1.98412698298579493134e-04
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d); // 2.75573137070700676789e-06
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb); // -2.50507602534068634195e-08
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c); // 1.58969099521155010221e-10

const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c); // 4.16666666666666019037e-02
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177); // -1.38888888888741095749e-03
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590); // 2.48015872894767294178e-05
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad); // -2.75573143513906633035e-07
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4); // 2.08757232129817482790e-09
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4); // -1.13596475577881948265e-11

/// Natural logarithm of a positive, finite, normal `x` (fdlibm `e_log.c`).
/// The samplers only pass values in [2^-53, 1], so subnormals, zero,
/// negatives, infinities and NaN are not handled (debug-asserted).
pub(crate) fn ln(x: f64) -> f64 {
    debug_assert!(x.is_normal() && x > 0.0, "ln of {x}");
    let bits = x.to_bits();
    let mut hx = (bits >> 32) as i32;
    let lx = bits & 0xffff_ffff;
    let mut k = (hx >> 20) - 1023;
    hx &= 0x000f_ffff;
    // Normalise the mantissa to [sqrt(2)/2, sqrt(2)): keep x or halve it.
    let i = (hx + 0x95f64) & 0x10_0000;
    let m = f64::from_bits(((hx | (i ^ 0x3ff0_0000)) as u64) << 32 | lx);
    k += i >> 20;
    let f = m - 1.0;
    let dk = f64::from(k);
    if (0x000f_ffff & (2 + hx)) < 3 {
        // |f| < 2^-20: a short series suffices.
        if f == 0.0 {
            return dk * LN2_HI + dk * LN2_LO;
        }
        let r = f * f * (0.5 - (1.0 / 3.0) * f);
        return if k == 0 {
            f - r
        } else {
            dk * LN2_HI - ((r - dk * LN2_LO) - f)
        };
    }
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG2 + w * (LG4 + w * LG6));
    let t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
    let r = t2 + t1;
    let ii = (hx - 0x6147a) | (0x6b851 - hx);
    if ii > 0 {
        let hfsq = 0.5 * f * f;
        if k == 0 {
            f - (hfsq - s * (hfsq + r))
        } else {
            dk * LN2_HI - ((hfsq - (s * (hfsq + r) + dk * LN2_LO)) - f)
        }
    } else if k == 0 {
        f - s * (f - r)
    } else {
        dk * LN2_HI - ((s * (f - r) - dk * LN2_LO) - f)
    }
}

/// sin x for |x| <= pi/4 (fdlibm `__kernel_sin` with a zero tail).
fn kernel_sin(x: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x + v * (S1 + z * r)
}

/// cos x for |x| <= pi/4 (fdlibm/musl `__cos` with a zero tail).
fn kernel_cos(x: f64) -> f64 {
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + z * r)
}

/// cos(2 pi u) for u in [0, 1].
///
/// The argument is reduced in units of turns, where it is exact: with
/// t = 4u = n + f, n the nearest integer and |f| <= 1/2 (both exact for the
/// samplers' u, a multiple of 2^-53), cos(2 pi u) = cos(n pi/2 + x) with
/// x = f pi/2, |x| <= pi/4. The only rounding before the kernels is that of
/// x itself, so there is no large-argument reduction error at all.
pub(crate) fn cos_2pi(u: f64) -> f64 {
    debug_assert!((0.0..=1.0).contains(&u), "cos_2pi of {u}");
    let t = 4.0 * u;
    let n = t.round();
    let x = (t - n) * std::f64::consts::FRAC_PI_2;
    // n is in 0..=4; n = 4 is a full turn, like n = 0.
    match n as u32 & 3 {
        0 => kernel_cos(x),
        1 => -kernel_sin(x),
        2 => -kernel_cos(x),
        _ => kernel_sin(x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place (same-sign finite values).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a} vs {b}");
        a.to_bits().abs_diff(b.to_bits())
    }

    /// A cheap deterministic sequence of u64 (SplitMix64), to avoid
    /// depending on the crate's generator in its own math tests.
    fn splitmix(state: &mut u64) -> u64 {
        *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    #[test]
    fn ln_exact_points() {
        assert_eq!(ln(1.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(ln(2.0), std::f64::consts::LN_2);
        assert_eq!(ln(0.5), -std::f64::consts::LN_2);
        assert!(ulps(ln(std::f64::consts::E), 1.0) <= 1);
        let tiny = 2f64.powi(-53);
        assert!(ulps(ln(tiny), -53.0 * std::f64::consts::LN_2) <= 1);
    }

    #[test]
    fn ln_within_one_ulp_of_std() {
        let mut s = 7;
        let mut worst = 0;
        for _ in 0..200_000 {
            let r = splitmix(&mut s);
            // The samplers' grid, (k+1) 2^-53, and the interior grid near 1.
            let u = ((r >> 11) + 1) as f64 * 2f64.powi(-53);
            let v = 1.0 - ((r >> 40) as f64 + 0.5) * 2f64.powi(-52);
            // Arbitrary positive normals over a wide range of exponents.
            let w = f64::from_bits((r & 0x000f_ffff_ffff_ffff) | ((900 + (r >> 54)) << 52));
            for x in [u, v, w] {
                worst = worst.max(ulps(ln(x), x.ln()));
            }
        }
        assert!(worst <= 1, "worst ln error {worst} ulp");
    }

    #[test]
    fn cos_2pi_exact_points() {
        assert_eq!(cos_2pi(0.0), 1.0);
        assert_eq!(cos_2pi(1.0), 1.0);
        assert_eq!(cos_2pi(0.5), -1.0);
        assert_eq!(cos_2pi(0.25), 0.0);
        assert_eq!(cos_2pi(0.75), 0.0);
        assert!(ulps(cos_2pi(0.125), std::f64::consts::FRAC_1_SQRT_2) <= 1);
        assert!(ulps(cos_2pi(1.0 / 6.0), 0.5) <= 1);
    }

    #[test]
    fn cos_2pi_close_to_std() {
        // Reference: std cos/sin of the same reduced argument, so the
        // comparison measures the kernels rather than std's own reduction.
        let mut s = 11;
        let mut worst = 0;
        for _ in 0..200_000 {
            let u = ((splitmix(&mut s) >> 11) + 1) as f64 * 2f64.powi(-53);
            let t = 4.0 * u;
            let n = t.round();
            let x = (t - n) * std::f64::consts::FRAC_PI_2;
            let reference = match n as u32 & 3 {
                0 => x.cos(),
                1 => -x.sin(),
                2 => -x.cos(),
                _ => x.sin(),
            };
            let got = cos_2pi(u);
            if got != 0.0 || reference != 0.0 {
                worst = worst.max(ulps(got, reference));
            }
            // And the unreduced std value, to absolute accuracy.
            let direct = (2.0 * std::f64::consts::PI * u).cos();
            assert!((got - direct).abs() < 2e-15, "u = {u}: {got} vs {direct}");
        }
        assert!(worst <= 1, "worst cos_2pi kernel error {worst} ulp");
    }
}

//! Properties of the study's pure functions, each in isolation: seeds of
//! a plan, value names, replica merging and the three-segment cusp fit.

use edisks_study::merge::merge;
use edisks_study::phases::cusps;
use edisks_study::sweep_plan::{point_seed, value_text};
use proptest::prelude::*;

proptest! {
    /// Seeds are exact in JSON (< 2^53) and differ between points: a
    /// replica added later never reuses another point's seed.
    #[test]
    fn point_seeds_are_53_bit_and_distinct(base in any::<u64>(), n in 1usize..40, k in 1u32..6) {
        let mut seen = std::collections::BTreeSet::new();
        for i in 0..n {
            for r in 0..k {
                let s = point_seed(base, i, r);
                prop_assert!(s < 1 << 53);
                prop_assert!(seen.insert(s), "seed {s} repeated at ({i}, {r})");
            }
        }
    }

    /// A value's folder name reads back as the same number, bit for bit.
    #[test]
    fn value_text_reads_back_exactly(v in prop::num::f64::NORMAL | prop::num::f64::ZERO) {
        let t = value_text(v);
        prop_assert_eq!(t.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{}", t);
        prop_assert!(t.contains(['.', 'e', 'E']), "{} looks like an integer", t);
    }

    /// The merged mean lies within the replicas; its error is at least the
    /// combined block error and at least the spread's, and one replica
    /// keeps its own error.
    #[test]
    fn merging_never_claims_more_than_blocks_or_spread_allow(
        xs in prop::collection::vec((-1e3..1e3f64, 1e-6..10.0f64), 1..8)
    ) {
        let m = merge(&xs);
        let k = xs.len() as f64;
        let lo = xs.iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
        let hi = xs.iter().map(|x| x.0).fold(f64::NEG_INFINITY, f64::max);
        prop_assert!(m.mean >= lo - 1e-9 && m.mean <= hi + 1e-9);
        let block = xs.iter().map(|x| x.1 * x.1).sum::<f64>().sqrt() / k;
        prop_assert!(m.error >= block * (1.0 - 1e-12));
        if xs.len() >= 2 {
            let s2 = xs.iter().map(|x| (x.0 - m.mean).powi(2)).sum::<f64>() / (k - 1.0);
            prop_assert!(m.error >= (s2 / k).sqrt() * (1.0 - 1e-12));
        } else {
            prop_assert_eq!(m.error, xs[0].1);
        }
        prop_assert_eq!(m.count, xs.len());
    }

    /// Three straight segments with breaks at two grid points: the fit
    /// finds them, whatever the slopes (if they differ enough to see).
    #[test]
    fn cusps_are_found_where_three_lines_meet(
        b1 in 3usize..8, gap in 3usize..8, s0 in -2.0..2.0f64,
        d1 in prop::sample::select(vec![-1.5, -1.0, 1.0, 1.5]),
        d2 in prop::sample::select(vec![-1.5, -1.0, 1.0, 1.5]),
    ) {
        let b2 = b1 + gap;
        let n = b2 + 6;
        let slopes = [s0, s0 + d1, s0 + d1 + d2];
        let mut y = 0.0;
        let mut pts = vec![(0.0, 0.0)];
        for i in 1..n {
            let seg = if i <= b1 { 0 } else if i <= b2 { 1 } else { 2 };
            y += slopes[seg];
            pts.push((i as f64, y));
        }
        let (a, b) = cusps(&pts).expect("a fit");
        prop_assert_eq!((a, b), (b1 as f64, b2 as f64));
    }
}

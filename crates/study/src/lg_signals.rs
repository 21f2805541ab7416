//! Λ_LG, the LFP-GTP transition, from several signals (Sec. III.B, III.D,
//! III.H, IV.C): the C(R) rule of the phase classification, the second
//! cusp of A_max(Λ) and of μ(Λ), the second break of the log collision
//! rate (its two exponents, Fig. 3), and the Λ at which the hole fraction
//! reaches 1/2 ("about half of the system ... at Λ_LG", Sec. IV.C) in the
//! reading of the hole pattern that reads a condensed bed as hole-free. Each comes with an uncertainty: a cusp's is
//! the spread of the break over fits of the points redrawn within their
//! errors (a parametric bootstrap with a fixed seed, so the report is
//! reproducible); a crossing's is the shift of the crossing when the
//! signal moves by 1σ, at least half the bracketing interval.
//!
//! The cusps are fitted twice. Over the whole grid (the paper's Fig. 1 by
//! eye) a three-segment model spends breaks on whatever bends most: μ
//! levels off at 0.77 beyond Λ ≈ 800 as the bed dissolves, and its fit
//! breaks at 357.1 and 666.7 with no break near Λ_CL, so "the second
//! break" is not Λ_LG there. Ours, beside it: the fit over
//! [`CUSP_WINDOW`], the window where the study expects the phases to change
//! (where it runs its replicas), holding CP's last points, LFP and GTP's
//! first; only the window's readings enter the combined Λ_LG. This choice
//! was made after the full-grid μ fit was seen to fail, and the report
//! says so.

use crate::keys::{HoleReading, Key};
use crate::paper;
use crate::phases::{Phases, Transition, cusps};
use crate::points_data::SweepData;
use crate::sweep_plan::splitmix64;

/// One signal's estimate of Λ_LG.
#[derive(Clone, Debug, PartialEq)]
pub struct Signal {
    /// What it is, for the report.
    pub name: String,
    /// Λ_LG and its uncertainty (1σ, or half the bracket).
    pub estimate: f64,
    /// See `estimate`.
    pub error: f64,
    /// Whether it enters the combined Λ_LG (the full-grid cusp fits are
    /// shown beside their window's and do not).
    pub combined: bool,
}

/// The Λ range of the cusp fits that enter Λ_LG (ours): 175.4 to 476.2,
/// the window of issue #16 where the phases change, in which the
/// paper-length study runs two replicas per point.
pub const CUSP_WINDOW: (f64, f64) = (175.0, 477.0);

/// The hole readings whose fraction is a Λ_LG signal: those that read the
/// condensed phase as nearly free of holes (docs/observables.md: at
/// Λ = 175.4, w9 0.016 against raw 0.40 and 20-τ averaging 0.47).
const HOLE_SIGNAL_READINGS: [HoleReading; 1] = [HoleReading::W9];

/// Redraws of the points for a cusp's uncertainty.
const DRAWS: usize = 400;

/// Every signal the sweep has data for.
pub fn signals(data: &SweepData, ph: &Phases) -> Vec<Signal> {
    let mut out = Vec::new();
    if let Some(Transition {
        estimate, error, ..
    }) = ph.lg
    {
        out.push(Signal {
            name: "C(R) rule (phase classification)".into(),
            estimate,
            error,
            combined: true,
        });
    }
    let series = |key: Key, log: bool| -> Vec<(f64, f64, f64)> {
        data.groups
            .iter()
            .map(|g| {
                let m = g.get(key);
                if log {
                    (g.lambda, m.mean.ln(), m.error / m.mean)
                } else {
                    (g.lambda, m.mean, m.error)
                }
            })
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect()
    };
    for (key, log, name) in [
        (Key::AMax, false, "second cusp of A_max(Λ)"),
        (Key::Mu, false, "second cusp of μ(Λ)"),
        (
            Key::CollisionRate,
            true,
            "second break of ln(collision rate)",
        ),
    ] {
        let all = series(key, log);
        let window: Vec<_> = all
            .iter()
            .copied()
            .filter(|p| (CUSP_WINDOW.0..=CUSP_WINDOW.1).contains(&p.0))
            .collect();
        for (points, combined, range) in [
            (&window, true, "over the window 175.4 ≤ Λ ≤ 476.2, ours"),
            (&all, false, "over the whole grid, not combined"),
        ] {
            if let Some((estimate, error)) = second_break(points) {
                out.push(Signal {
                    name: format!("{name}, {range}"),
                    estimate,
                    error,
                    combined,
                });
            }
        }
    }
    // Only readings that read a condensed bed as (nearly) hole-free can
    // mark holes filling half the box: the raw rule and the time-averaged
    // ones read 0.34-0.48 in CP already (the column mean is N_h), so their
    // crossing of 1/2 says nothing about holes.
    for reading in HOLE_SIGNAL_READINGS {
        if let Some((estimate, error)) = crossing(
            &series(Key::HolesFraction(reading), false),
            paper::HOLE_FRACTION_AT_LG,
        ) {
            out.push(Signal {
                name: format!("hole fraction reaches 1/2 ({} reading)", reading.tag()),
                estimate,
                error,
                combined: true,
            });
        }
    }
    out
}

/// The second break of the best three-segment fit of `p` (x, y, σ_y, in x
/// order) and its uncertainty: the spread of that break over fits of the
/// points redrawn as y + σ_y z, at least the grid's resolution there (a
/// break falls on a grid point, so the cusp is only known to half the
/// interval between the midpoints to its neighbours, as a crossing is to
/// half its bracket).
pub fn second_break(p: &[(f64, f64, f64)]) -> Option<(f64, f64)> {
    let xy: Vec<(f64, f64)> = p.iter().map(|q| (q.0, q.1)).collect();
    let (_, best) = cusps(&xy)?;
    let mut state = 0x5eed_u64;
    let mut normal = || {
        // Box-Muller on two splitmix64 uniforms in (0, 1].
        state = splitmix64(state);
        let u = ((state >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
        state = splitmix64(state);
        let v = (state >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    let mut breaks = Vec::with_capacity(DRAWS);
    for _ in 0..DRAWS {
        let drawn: Vec<(f64, f64)> = p
            .iter()
            .map(|q| {
                (
                    q.0,
                    q.1 + if q.2.is_finite() { q.2 * normal() } else { 0.0 },
                )
            })
            .collect();
        if let Some((_, b)) = cusps(&drawn) {
            breaks.push(b);
        }
    }
    let n = breaks.len() as f64;
    let mean = breaks.iter().sum::<f64>() / n;
    let sd = (breaks.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // `cusps` never breaks at an end point, so both neighbours exist.
    let k = p.iter().position(|q| q.0 == best)?;
    let resolution = 0.25 * (p[k + 1].0 - p[k - 1].0);
    Some((best, sd.max(resolution)))
}

/// Where `p` (x, y, σ_y, in x order) first crosses `level` upward,
/// interpolated linearly, with the larger of half the bracket and the
/// shift of the crossing when y moves by ±σ_y.
pub fn crossing(p: &[(f64, f64, f64)], level: f64) -> Option<(f64, f64)> {
    let at = |shift: f64| -> Option<(f64, usize)> {
        let y = |q: &(f64, f64, f64)| q.1 + shift * if q.2.is_finite() { q.2 } else { 0.0 };
        let k = p
            .windows(2)
            .position(|w| y(&w[0]) < level && y(&w[1]) >= level)?;
        let (a, b) = (&p[k], &p[k + 1]);
        let t = (level - y(a)) / (y(b) - y(a));
        Some((a.0 + t * (b.0 - a.0), k))
    };
    let (x, k) = at(0.0)?;
    let half = 0.5 * (p[k + 1].0 - p[k].0);
    let shifts = [at(1.0), at(-1.0)]
        .iter()
        .flatten()
        .map(|(s, _)| (s - x).abs())
        .fold(0.0, f64::max);
    Some((x, half.max(shifts)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_crossing_interpolates_and_its_error_covers_the_bracket_and_the_errors() {
        let p = [(100.0, 0.2, 0.01), (200.0, 0.4, 0.01), (300.0, 0.6, 0.01)];
        let (x, e) = crossing(&p, 0.5).unwrap();
        assert!((x - 250.0).abs() < 1e-9);
        assert_eq!(e, 50.0, "half the bracket beats a 1σ shift of 5");
        // A 1σ move of 0.15 shifts the crossing by 75, beyond the bracket.
        let wide = [(100.0, 0.2, 0.15), (200.0, 0.4, 0.15), (300.0, 0.6, 0.15)];
        let (_, e) = crossing(&wide, 0.5).unwrap();
        assert!((e - 75.0).abs() < 1e-9, "{e}");
        assert!(crossing(&p, 0.9).is_none());
    }

    #[test]
    fn a_break_is_found_and_its_spread_grows_with_the_noise() {
        // Slopes 1, -2, 1 with breaks at 4 and 8.
        let line = |i: usize, s: f64| (i as f64, crate::phases::broken_line(i), s);
        let exact: Vec<_> = (0..13).map(|i| line(i, 0.0)).collect();
        // On a grid of spacing 1 the break is known to +-0.5 at best.
        assert_eq!(second_break(&exact), Some((8.0, 0.5)));
        let small: Vec<_> = (0..13).map(|i| line(i, 0.05)).collect();
        let big: Vec<_> = (0..13).map(|i| line(i, 1.5)).collect();
        let (b, es) = second_break(&small).unwrap();
        let (_, eb) = second_break(&big).unwrap();
        assert_eq!(b, 8.0);
        assert!(es == 0.5 && eb > es, "spread {es} then {eb}");
    }
}

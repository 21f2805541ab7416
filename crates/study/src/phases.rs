//! The phase of each Lambda (CP, LFP, GTP) from measured signals, and the
//! two transition points with an uncertainty.
//!
//! Rule (written into the report):
//!
//! - CP below the onset, fluidized (LFP or GTP) from it on: the onset is
//!   the lowest Lambda at which f(H_fmax) exceeds 10 by more than twice its
//!   error, the paper's "sharp rise of f ... clear evidence of the
//!   appearance of the fluidized holes" (Sec. III.B.6), from CP values of 3
//!   to 7 to about 20 in LFP. 10 is the geometric middle of the two levels
//!   (sqrt(5 x 20)); the flatness of an exponential PDF, 6, is already
//!   reached inside CP close to the transition. The phases follow each
//!   other in Lambda (the paper), and f falls again in GTP as the layer
//!   dissolves, so f marks the onset only.
//! - A fluidized point is GTP if C_vxvx(R) at H_Amax has no negative
//!   minimum inside (0, L_x/2): its minimum over R lies in the last 10 % of
//!   the range (R >= 0.9 L_x/2) and is negative (Sec. III.D, IV.C: "no
//!   negative minimum for all R less than L_x/2", C(L_x/2) < 0 above
//!   Lambda_LG). Otherwise LFP. Without the correlation table, unknown.
//! - A transition is bracketed by the last point of the lower phase below
//!   the first point of the upper one, and the first point from which
//!   every higher point is in the upper phase. If that bracket holds
//!   points of both phases (noise near the transition), the estimate is
//!   its middle and the uncertainty half its width. Otherwise the estimate
//!   is the crossing of the signal with its threshold, interpolated
//!   linearly between the two points (log f for CL, the position of the
//!   correlation minimum for LG), and its uncertainty half the bracket (the
//!   grid cannot place a sharp rise more finely) or the shift of the
//!   crossing when the two signals move by one error, whichever is larger.
//! - Cross-check (the paper's Fig. 1 cusps): the breaks of the best
//!   three-segment piecewise-linear fit of A_max(Lambda), and of mu, over
//!   the grid (breaks at grid points, least squares).

use crate::keys::Key;
use crate::merge::Merged;
use crate::points_data::{Group, SweepData};

/// The three phases (and unknown).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Condensed.
    Cp,
    /// Locally fluidized.
    Lfp,
    /// Granular turbulent.
    Gtp,
    /// Not decidable from what was measured.
    Unknown,
}

impl Phase {
    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Cp => "CP",
            Phase::Lfp => "LFP",
            Phase::Gtp => "GTP",
            Phase::Unknown => "?",
        }
    }
}

/// The CP-LFP threshold of f(H_fmax): between the CP level (3 to 7) and
/// the LFP level (about 20).
pub const F_THRESHOLD: f64 = 10.0;
/// Fraction of L_x/2 beyond which the correlation minimum counts as "at
/// L_x/2" (GTP).
pub const ARGMIN_THRESHOLD: f64 = 0.9;

/// A transition estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Highest Lambda of the lower phase next to it.
    pub below: f64,
    /// Lowest Lambda of the upper phase.
    pub above: f64,
    /// The estimate.
    pub estimate: f64,
    /// Its uncertainty.
    pub error: f64,
}

/// Everything the classification found.
#[derive(Clone, Debug)]
pub struct Phases {
    /// Per group, in the groups' order.
    pub phase: Vec<Phase>,
    /// CP-LFP.
    pub cl: Option<Transition>,
    /// LFP-GTP.
    pub lg: Option<Transition>,
    /// Breaks of the A_max fit.
    pub cusps_a: Option<(f64, f64)>,
    /// Breaks of the mu fit.
    pub cusps_mu: Option<(f64, f64)>,
    /// Lambdas whose phase is out of order (noise near a transition).
    pub out_of_order: Vec<f64>,
}

fn fluidized(g: &Group) -> Option<bool> {
    let f = g.get(Key::FlatnessMax);
    if !f.mean.is_finite() {
        return None;
    }
    let e = if f.error.is_finite() { f.error } else { 0.0 };
    Some(f.mean - 2.0 * e > F_THRESHOLD)
}

fn turbulent(g: &Group) -> Option<bool> {
    let at = g.get(Key::VxCorrArgminOverHalf).mean;
    let min = g.get(Key::VxCorrMin).mean;
    if !(at.is_finite() && min.is_finite()) {
        return None;
    }
    Some(at >= ARGMIN_THRESHOLD && min < 0.0)
}

/// Each replica of a group read alone by the same per-point tests (f's
/// onset, then the C(R) rule): its phase, or None where a test lacks data.
/// A replica below the sweep's onset but itself fluidized reads LFP/GTP,
/// so disagreement near Λ_CL shows.
pub fn replica_phases(g: &Group) -> Vec<Option<Phase>> {
    g.runs
        .iter()
        .map(|r| {
            let one = Group {
                value: g.value,
                point_value: g.point_value.clone(),
                lambda: g.lambda,
                runs: vec![r.clone()],
                merged: r
                    .scalars
                    .iter()
                    .map(|(k, &(mean, error))| {
                        (
                            k.clone(),
                            Merged {
                                mean,
                                error,
                                count: 1,
                            },
                        )
                    })
                    .collect(),
            };
            match fluidized(&one)? {
                false => Some(Phase::Cp),
                true => match turbulent(&one) {
                    Some(true) => Some(Phase::Gtp),
                    Some(false) => Some(Phase::Lfp),
                    None => None,
                },
            }
        })
        .collect()
}

/// A line of slopes 1, -2, 1 with breaks at x = 4 and 8, at x = `i` (the
/// tests' known cusps).
#[cfg(test)]
pub(crate) fn broken_line(i: usize) -> f64 {
    let x = i as f64;
    if i <= 4 {
        x
    } else if i <= 8 {
        4.0 - 2.0 * (x - 4.0)
    } else {
        -4.0 + (x - 8.0)
    }
}

/// Classifies every group of the sweep.
pub fn classify(data: &SweepData) -> Phases {
    let gs = &data.groups;
    let onset = gs.iter().position(|g| fluidized(g) == Some(true));
    let fl: Vec<Option<bool>> = gs
        .iter()
        .enumerate()
        .map(|(i, g)| match onset {
            Some(k) if i >= k => Some(true),
            _ => fluidized(g),
        })
        .collect();
    let phase: Vec<Phase> = gs
        .iter()
        .zip(&fl)
        .map(|(g, f)| match f {
            Some(false) => Phase::Cp,
            Some(true) => match turbulent(g) {
                Some(true) => Phase::Gtp,
                Some(false) => Phase::Lfp,
                None => Phase::Unknown,
            },
            None => Phase::Unknown,
        })
        .collect();
    let lam: Vec<f64> = gs.iter().map(|g| g.lambda).collect();
    let f = |g: &Group| g.get(Key::FlatnessMax);
    let cl = bracket(&fl).map(|(i, j)| {
        if j != i + 1 {
            return midpoint(lam[i], lam[j]);
        }
        let (a, b) = (f(&gs[i]), f(&gs[j]));
        let (ea, eb) = (finite_or_zero(a.error), finite_or_zero(b.error));
        transition(
            (lam[i], lam[j]),
            (a.mean.ln(), b.mean.ln()),
            ((a.mean + ea).ln(), (b.mean - eb).max(1e-9).ln()),
            ((a.mean - ea).max(1e-9).ln(), (b.mean + eb).ln()),
            F_THRESHOLD.ln(),
        )
    });
    // LG among the fluidized points only.
    let tu: Vec<Option<bool>> = gs
        .iter()
        .zip(&phase)
        .map(|(g, p)| match p {
            Phase::Cp => Some(false),
            _ => turbulent(g),
        })
        .collect();
    let lg = bracket(&tu).and_then(|(i, j)| {
        if j != i + 1 {
            return Some(midpoint(lam[i], lam[j]));
        }
        let s = |g: &Group| g.get(Key::VxCorrArgminOverHalf).mean;
        let (a, b) = (s(&gs[i]), s(&gs[j]));
        if !(a.is_finite() && b.is_finite()) {
            return None;
        }
        Some(transition(
            (lam[i], lam[j]),
            (a, b),
            (a, b),
            (a, b),
            ARGMIN_THRESHOLD,
        ))
    });
    let mut out_of_order = Vec::new();
    let rank = |p: Phase| match p {
        Phase::Cp => 0,
        Phase::Lfp => 1,
        Phase::Gtp => 2,
        Phase::Unknown => -1,
    };
    let mut best = -1;
    for (i, p) in phase.iter().enumerate() {
        let r = rank(*p);
        if r >= 0 && r < best {
            out_of_order.push(lam[i]);
        }
        best = best.max(r);
    }
    let series = |key: Key| -> Vec<(f64, f64)> {
        gs.iter()
            .map(|g| (g.lambda, g.get(key).mean))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect()
    };
    Phases {
        phase,
        cl,
        lg,
        cusps_a: cusps(&series(Key::AMax)),
        cusps_mu: cusps(&series(Key::Mu)),
        out_of_order,
    }
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() { x } else { 0.0 }
}

/// (i, j): j is the first index from which every known value is `true`;
/// i is the last `false` before the first `true` (so a mixed stretch from
/// noise near the transition widens the bracket instead of hiding in it).
fn bracket(flags: &[Option<bool>]) -> Option<(usize, usize)> {
    let known: Vec<(usize, bool)> = flags
        .iter()
        .enumerate()
        .filter_map(|(i, f)| f.map(|f| (i, f)))
        .collect();
    let last_false = known.iter().rposition(|(_, f)| !f)?;
    let (j, _) = *known.get(last_false + 1)?;
    let first_true = known.iter().position(|(_, f)| *f)?;
    let i = known[..first_true]
        .iter()
        .rposition(|(_, f)| !f)
        .map_or(known[last_false].0, |k| known[k].0);
    Some((i, j))
}

/// A bracket that holds points of both phases: its middle, half its width.
fn midpoint(a: f64, b: f64) -> Transition {
    Transition {
        below: a,
        above: b,
        estimate: 0.5 * (a + b),
        error: 0.5 * (b - a),
    }
}

/// Crossing of `level` by the line through (x.0, y.0), (x.1, y.1), with
/// the spread of the crossings of two shifted lines.
fn transition(
    x: (f64, f64),
    y: (f64, f64),
    y_early: (f64, f64),
    y_late: (f64, f64),
    level: f64,
) -> Transition {
    let cross = |y: (f64, f64)| {
        if (y.1 - y.0).abs() < 1e-300 {
            0.5 * (x.0 + x.1)
        } else {
            (x.0 + (level - y.0) / (y.1 - y.0) * (x.1 - x.0)).clamp(x.0, x.1)
        }
    };
    let estimate = cross(y);
    let spread = 0.5 * (cross(y_early) - cross(y_late)).abs();
    Transition {
        below: x.0,
        above: x.1,
        estimate,
        error: (0.5 * (x.1 - x.0)).max(spread),
    }
}

/// Least-squares line residual of points[a..=b].
fn sse(p: &[(f64, f64)]) -> f64 {
    let n = p.len() as f64;
    if p.len() < 3 {
        return 0.0;
    }
    let mx = p.iter().map(|q| q.0).sum::<f64>() / n;
    let my = p.iter().map(|q| q.1).sum::<f64>() / n;
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let syy: f64 = p.iter().map(|q| (q.1 - my).powi(2)).sum();
    if sxx == 0.0 {
        syy
    } else {
        syy - sxy * sxy / sxx
    }
}

/// The two breaks (as x values) of the best three-segment fit; each
/// segment holds at least 3 points and shares its end points.
pub fn cusps(p: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = p.len();
    if n < 7 {
        return None;
    }
    let mut best = (f64::INFINITY, 0, 0);
    for i in 2..n - 2 {
        for j in i + 2..n - 2 {
            let e = sse(&p[..=i]) + sse(&p[i..=j]) + sse(&p[j..]);
            if e < best.0 {
                best = (e, i, j);
            }
        }
    }
    (best.0.is_finite()).then(|| (p[best.1].0, p[best.2].0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brackets_take_the_last_switch() {
        let t = Some(true);
        let f = Some(false);
        assert_eq!(bracket(&[f, f, t, t]), Some((1, 2)));
        assert_eq!(bracket(&[f, t, f, None, t]), Some((0, 4)));
        assert_eq!(bracket(&[f, f, t, f, t, t]), Some((1, 4)));
        assert_eq!(bracket(&[t, t]), None);
        assert_eq!(bracket(&[f, f]), None);
    }

    #[test]
    fn crossings_interpolate_and_the_error_is_at_least_half_the_bracket() {
        let t = transition((100.0, 200.0), (0.0, 1.0), (0.0, 1.0), (0.0, 1.0), 0.25);
        assert!((t.estimate - 125.0).abs() < 1e-12);
        assert!((t.error - 50.0).abs() < 1e-12);
    }

    #[test]
    fn cusps_of_a_broken_line_are_found() {
        let p: Vec<(f64, f64)> = (0..12).map(|i| (i as f64, broken_line(i))).collect();
        assert_eq!(cusps(&p), Some((4.0, 8.0)));
    }

    #[test]
    fn replicas_are_read_alone_and_their_disagreement_shows() {
        use crate::points_data::Run;
        // Two replicas at one Λ: f(H_fmax) 20 ± 1 and 5 ± 1, both with a
        // C(R) minimum inside the range: LFP and CP. Merged they would be
        // one point; alone they differ.
        let run = |f: f64, replica: u32| {
            let scalars = [
                (Key::FlatnessMax, (f, 1.0)),
                (Key::VxCorrArgminOverHalf, (0.3, f64::NAN)),
                (Key::VxCorrMin, (-0.05, 0.01)),
            ]
            .into_iter()
            .map(|(k, v)| (k.name().into_owned(), v))
            .collect();
            Run::for_test(replica, serde_json::Value::Null, scalars)
        };
        let g = Group::for_test(250.0, vec![run(20.0, 0), run(5.0, 1)]);
        assert_eq!(replica_phases(&g), [Some(Phase::Lfp), Some(Phase::Cp)]);
    }
}

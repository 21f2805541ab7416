//! Cell-exit times as pure functions of a disk's delayed state.
//!
//! A disk that enters a cell keeps its delayed state (nothing happened to
//! it), so its exit must be computed from that state, not from the moment of
//! entry: then the predicted time is the same bits whenever it is computed,
//! which keeps restarts bit-identical.

use edisks_geometry::{Vec2, quadratic_roots};

use crate::kind::Kind;

/// Exit of a disk whose delayed state is `(r0, v0)` at time `t0` from the cell
/// `[lo, hi)` (edges may be infinite), given that it is inside at `now`.
/// Returns the absolute time (>= now) and the edge, or None if it never leaves.
#[inline]
pub(crate) fn cell_exit(
    r0: Vec2,
    v0: Vec2,
    t0: f64,
    g: f64,
    lo: Vec2,
    hi: Vec2,
    now: f64,
) -> Option<(f64, Kind)> {
    let mut best: Option<(f64, Kind)> = None;
    if v0.x > 0.0 {
        best = Some((t0 + (hi.x - r0.x) / v0.x, Kind::CrossRight));
    } else if v0.x < 0.0 {
        best = Some((t0 + (lo.x - r0.x) / v0.x, Kind::CrossLeft));
    }
    let y_exit = if g == 0.0 {
        if v0.y > 0.0 && hi.y.is_finite() {
            Some((t0 + (hi.y - r0.y) / v0.y, Kind::CrossUp))
        } else if v0.y < 0.0 && lo.y.is_finite() {
            Some((t0 + (lo.y - r0.y) / v0.y, Kind::CrossDown))
        } else {
            None
        }
    } else {
        // y(s) = y0 + vy s - g s^2 / 2: rising through hi.y at the smaller root,
        // falling through lo.y at the larger one.
        let up = if hi.y.is_finite() {
            quadratic_roots(-0.5 * g, v0.y, r0.y - hi.y)
                .map(|(s, _)| t0 + s)
                .filter(|&t| t > now)
        } else {
            None
        };
        match up {
            Some(t) => Some((t, Kind::CrossUp)),
            None if lo.y.is_finite() => {
                quadratic_roots(-0.5 * g, v0.y, r0.y - lo.y).map(|(_, s)| (t0 + s, Kind::CrossDown))
            }
            None => None,
        }
    };
    if let Some(y) = y_exit
        && best.is_none_or(|b| y.0 < b.0)
    {
        best = Some(y);
    }
    best.map(|(t, k)| (t.max(now), k))
}

//! Cell-exit times as pure functions of a disk's delayed state.
//!
//! A disk that enters a cell keeps its delayed state (nothing happened to
//! it), so its exit must be computed from that state, not from the moment of
//! entry: then the predicted time is the same bits whenever it is computed,
//! which keeps restarts bit-identical.

use edisks_geometry::{Vec2, time_to_ceiling, time_to_floor};

use crate::kind::Kind;

/// Exit of a disk whose delayed state is `(r0, v0)` at time `t0` from the cell
/// `[lo, hi)` (edges may be infinite), given that it is inside at `now`.
/// Returns the absolute time (>= now) and the edge; the time is infinite if
/// it never leaves.
///
/// Under gravity the upper edge is left at the ascending root of the parabola
/// if that lies after `now` (a disk that rose through `hi.y` since `t0` and
/// came back down entered from above: it leaves through `lo.y`), otherwise the
/// lower edge at the descending root. Both roots come from the
/// cancellation-free kernels of geometry. A state already on or past an edge
/// and moving out of it at `now` (round-off right after a crossing) exits now.
/// No Options inside: this runs once per prediction.
#[inline]
pub(crate) fn cell_exit(
    r0: Vec2,
    v0: Vec2,
    t0: f64,
    g: f64,
    lo: Vec2,
    hi: Vec2,
    now: f64,
) -> (f64, Kind) {
    let (mut t, mut kind) = if v0.x > 0.0 {
        (t0 + (hi.x - r0.x) / v0.x, Kind::CrossRight)
    } else if v0.x < 0.0 {
        (t0 + (lo.x - r0.x) / v0.x, Kind::CrossLeft)
    } else {
        (f64::INFINITY, Kind::CrossRight)
    };
    let (ty, ky) = if g == 0.0 {
        if v0.y > 0.0 && hi.y.is_finite() {
            (t0 + (hi.y - r0.y) / v0.y, Kind::CrossUp)
        } else if v0.y < 0.0 && lo.y.is_finite() {
            (t0 + (lo.y - r0.y) / v0.y, Kind::CrossDown)
        } else {
            (f64::INFINITY, Kind::CrossUp)
        }
    } else {
        // y(s) = y0 + vy s - g s^2 / 2. `time_to_ceiling` is None for an apex
        // below hi.y (and for infinite hi.y); 0 for a state past hi.y.
        let up = match time_to_ceiling(r0.y, v0.y, g, hi.y) {
            Some(s) => t0 + s,
            None => f64::NEG_INFINITY,
        };
        if up > now || (up == now && t0 == now) {
            (up, Kind::CrossUp)
        } else {
            // `time_to_floor` is None for an infinite lower edge.
            match time_to_floor(r0.y, v0.y, g, lo.y) {
                Some(s) => (t0 + s, Kind::CrossDown),
                None => (f64::INFINITY, Kind::CrossDown),
            }
        }
    };
    if ty < t {
        (t, kind) = (ty, ky);
    }
    (if t < now { now } else { t }, kind)
}

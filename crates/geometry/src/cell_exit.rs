//! When a disk centre leaves an axis-aligned cell, and through which edge.

use crate::Vec2;
use crate::floor::{time_to_ceiling, time_to_floor};

/// The edge through which a centre leaves its cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellExit {
    /// Through x = lo.x, moving left.
    Left,
    /// Through x = hi.x, moving right.
    Right,
    /// Through y = lo.y, moving down.
    Down,
    /// Through y = hi.y, moving up.
    Up,
    /// It never leaves: at rest with no field, or moving only towards
    /// infinite edges.
    Never,
}

/// Time until a centre at `r` with velocity `v` under acceleration `(0, -g)`
/// leaves the cell `[lo.x, hi.x) x [lo.y, hi.y)`, and the edge it crosses.
/// Under gravity a rising centre whose apex stays below `hi.y` turns and
/// leaves through the lower edge. Returns `(f64::INFINITY, Never)` when it
/// never leaves.
///
/// Pinned-down semantics:
/// - x is linear: `Left` at `(lo.x - x) / vx` if `vx < 0`, `Right` at
///   `(hi.x - x) / vx` if `vx > 0`, none if `vx == 0`.
/// - y is [`time_to_ceiling`] through `hi.y` (`Up`, only if the apex reaches
///   it; an apex exactly at `hi.y` counts), else [`time_to_floor`] through
///   `lo.y` (`Down`). With g = 0 that is `Up` if `vy > 0`, `Down` if `vy < 0`.
/// - A centre on or past an edge (round-off) moving outward through it exits
///   at `0.0`; one past an edge moving inward is treated as inside.
/// - `hi.y = +INFINITY` means no `Up` exit, `lo.y = -INFINITY` no `Down` exit
///   (likewise infinite x edges).
/// - The earliest candidate wins; on an exact tie the x edge wins (a corner
///   crossing then shows up as a second exit at time 0 in the next cell).
/// - Times are `>= 0`, never NaN for finite `r`, `v`, `g`.
#[inline]
pub fn time_to_cell_exit(r: Vec2, v: Vec2, g: f64, lo: Vec2, hi: Vec2) -> (f64, CellExit) {
    let (tx, ex) = if v.x < 0.0 {
        let t = if r.x <= lo.x { 0.0 } else { (lo.x - r.x) / v.x };
        (t, CellExit::Left)
    } else if v.x > 0.0 {
        let t = if r.x >= hi.x { 0.0 } else { (hi.x - r.x) / v.x };
        (t, CellExit::Right)
    } else {
        (f64::INFINITY, CellExit::Never)
    };
    let (ty, ey) = if let Some(t) = time_to_ceiling(r.y, v.y, g, hi.y) {
        (t, CellExit::Up)
    } else if let Some(t) = time_to_floor(r.y, v.y, g, lo.y) {
        (t, CellExit::Down)
    } else {
        (f64::INFINITY, CellExit::Never)
    };
    if ty < tx {
        (ty, ey)
    } else if tx < f64::INFINITY {
        (tx, ex)
    } else {
        (f64::INFINITY, CellExit::Never)
    }
}

#[cfg(test)]
mod tests {
    use super::{CellExit, time_to_cell_exit};
    use crate::Vec2;

    const LO: Vec2 = Vec2::new(0.0, 0.0);
    const HI: Vec2 = Vec2::new(2.0, 2.0);

    fn exit(r: (f64, f64), v: (f64, f64), g: f64) -> (f64, CellExit) {
        time_to_cell_exit(Vec2::new(r.0, r.1), Vec2::new(v.0, v.1), g, LO, HI)
    }

    #[test]
    fn straight_lines() {
        assert_eq!(exit((1.0, 1.0), (-0.5, 0.1), 0.0), (2.0, CellExit::Left));
        assert_eq!(exit((1.0, 1.0), (0.25, 0.1), 0.0), (4.0, CellExit::Right));
        assert_eq!(exit((1.0, 1.0), (0.1, 0.5), 0.0), (2.0, CellExit::Up));
        assert_eq!(exit((1.0, 1.0), (0.1, -0.25), 0.0), (4.0, CellExit::Down));
        assert_eq!(
            exit((1.0, 1.0), (0.0, 0.0), 0.0),
            (f64::INFINITY, CellExit::Never)
        );
    }

    #[test]
    fn tie_goes_to_x() {
        assert_eq!(exit((1.0, 1.0), (1.0, 1.0), 0.0), (1.0, CellExit::Right));
    }

    #[test]
    fn apex_below_upper_edge_exits_down() {
        // y = 1 + t - t^2/2: apex 1.5 < 2, back at 0 when t = 1 + sqrt(3).
        let (t, e) = exit((1.0, 1.0), (0.0, 1.0), 1.0);
        assert_eq!(e, CellExit::Down);
        assert!((t - (1.0 + 3f64.sqrt())).abs() < 1e-15, "{t}");
        // y = 1 + 2t - t^2/2: apex 3 > 2, reaches 2 at t = 2 - sqrt(2).
        let (t, e) = exit((1.0, 1.0), (0.0, 2.0), 1.0);
        assert_eq!(e, CellExit::Up);
        assert!((t - (2.0 - 2f64.sqrt())).abs() < 1e-15, "{t}");
    }

    #[test]
    fn at_rest_under_gravity_falls_out() {
        let (t, e) = exit((1.0, 0.5), (0.0, 0.0), 1.0);
        assert_eq!(e, CellExit::Down);
        assert_eq!(t, 1.0);
    }

    #[test]
    fn on_edge_moving_out_exits_now() {
        assert_eq!(exit((0.0, 1.0), (-1.0, 0.0), 0.0), (0.0, CellExit::Left));
        assert_eq!(exit((-1e-16, 1.0), (-1.0, 0.0), 1.0), (0.0, CellExit::Left));
        assert_eq!(exit((2.0, 1.0), (1.0, 0.0), 0.0), (0.0, CellExit::Right));
        assert_eq!(exit((1.0, 2.0), (0.0, 1.0), 1.0), (0.0, CellExit::Up));
        assert_eq!(exit((1.0, 0.0), (0.0, -1.0), 1.0), (0.0, CellExit::Down));
        assert_eq!(exit((1.0, 0.0), (0.0, 0.0), 1.0), (0.0, CellExit::Down));
        // Past the edge but moving in: treated as inside.
        assert_eq!(exit((-1e-16, 1.0), (1.0, 0.0), 0.0).1, CellExit::Right);
    }

    #[test]
    fn infinite_edges() {
        let lo = Vec2::new(0.0, f64::NEG_INFINITY);
        let hi = Vec2::new(2.0, f64::INFINITY);
        let never = (f64::INFINITY, CellExit::Never);
        let f =
            |vy: f64, g: f64| time_to_cell_exit(Vec2::new(1.0, 5.0), Vec2::new(0.0, vy), g, lo, hi);
        assert_eq!(f(1.0, 1.0), never);
        assert_eq!(f(-1.0, 1.0), never);
        assert_eq!(f(1.0, 0.0), never);
        assert_eq!(f(-1.0, 0.0), never);
        // Top row: no Up, but Down still found.
        let lo = Vec2::new(0.0, 4.0);
        let r = Vec2::new(1.0, 5.0);
        let (t, e) = time_to_cell_exit(r, Vec2::new(0.0, 1e3), 1.0, lo, hi);
        assert_eq!(e, CellExit::Down);
        assert!(t > 2e3 - 1e-9 && t < 2e3 + 1e-3, "{t}");
    }
}

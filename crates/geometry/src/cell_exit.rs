//! When a disk centre leaves an axis-aligned cell, and through which edge,
//! computed from the disk's delayed state.
//!
//! A disk that enters a cell keeps its delayed state (nothing happened to
//! it), so its exit is computed from that state, not from the moment of
//! entry: then the predicted time is the same bits whenever it is asked for,
//! which is what keeps restarts bit-identical.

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

/// Names for the edges of a cell: what [`time_of_cell_exit`] hands back. A
/// caller can name them as its own type (the engine names them as its
/// crossing events), so that the kernel, which is called out of line,
/// returns the caller's value itself: mapping a [`CellExit`] after the call
/// cost the engine about 5 instructions per exit (+0.8 % per event at
/// Lambda = 250).
pub trait CellEdges: Copy {
    /// Through x = lo.x, moving left.
    const LEFT: Self;
    /// Through x = hi.x, moving right.
    const RIGHT: Self;
    /// Through y = lo.y, moving down.
    const DOWN: Self;
    /// Through y = hi.y, moving up.
    const UP: Self;
    /// It never leaves (comes only with an infinite time).
    const NEVER: Self;
}

impl CellEdges for CellExit {
    const LEFT: CellExit = CellExit::Left;
    const RIGHT: CellExit = CellExit::Right;
    const DOWN: CellExit = CellExit::Down;
    const UP: CellExit = CellExit::Up;
    const NEVER: CellExit = CellExit::Never;
}

/// Time at which a centre whose delayed state is position `r0` and velocity
/// `v0` at time `t0`, under acceleration `(0, -g)` (g >= 0), leaves the cell
/// `[lo.x, hi.x) x [lo.y, hi.y)`, given that it is inside at time `now`
/// (`t0 <= now`; `t0 == now` asks from the present state), and the edge it
/// crosses, named as `E` ([`CellExit`], or the caller's own [`CellEdges`]).
/// Times are on the clock of `t0` and `now`: the result is `>= now`.
/// No `Option`: this runs once per prediction of the engine.
///
/// Pinned-down semantics, with `s` a duration from `t0`:
/// - x is linear: `Right` at `t0 + (hi.x - r0.x) / v0.x` if `v0.x > 0`,
///   `Left` at `t0 + (lo.x - r0.x) / v0.x` if `v0.x < 0`, none if
///   `v0.x == 0`.
/// - g = 0: `Up` at `t0 + (hi.y - r0.y) / v0.y` if `v0.y > 0` and `hi.y` is
///   finite, `Down` at `t0 + (lo.y - r0.y) / v0.y` if `v0.y < 0` and `lo.y`
///   is finite, else none.
/// - g > 0: `Up` at `up = t0 + `[`time_to_ceiling`]`(r0.y, v0.y, g, hi.y)`
///   (the ascending root; an apex exactly at `hi.y` counts) if that is after
///   `now`, or at `now` when `t0 == now` (a present state on or past `hi.y`
///   moving up). Otherwise (no ascending root, or one before `now`: a centre
///   that rose through `hi.y` since `t0` and came back down entered from
///   above) `Down` at `t0 + `[`time_to_floor`]`(r0.y, v0.y, g, lo.y)`, the
///   descending root; none if `lo.y` is infinite.
/// - The earliest of the x and y times wins; on an exact tie the x edge wins
///   (a corner crossing then shows up as a second exit at `now` in the next
///   cell).
/// - A time before `now` (a state on or past an edge, by round-off, moving
///   out through it) is returned as `now`: it exits at once.
/// - It never leaves: `(f64::INFINITY, Never)` when `v0.x == 0` and there is
///   no y time. The x edges are taken to be finite (the engine's grid is
///   periodic in x): an infinite x edge, or a time that overflows, gives an
///   infinite time with the edge it heads for. Callers test the time.
/// - For finite `r0`, `v0`, `t0`, `g`, `now` the time is never NaN.
///
/// It is a pure function of the delayed state and the cell, and does not
/// depend on `now` while the centre is inside: for every `now` in
/// `[t0, T)`, where `T` is the answer for `now = t0`, it returns the same
/// bits and the same edge.
///
/// `#[inline]`, not always: inlined at all four of the engine's prediction
/// sites it cost +34 instructions per event (the compiler keeps it out of
/// line under gravity and inlines it where g is the constant 0).
#[inline]
pub fn time_of_cell_exit<E: CellEdges>(
    r0: Vec2,
    v0: Vec2,
    t0: f64,
    g: f64,
    lo: Vec2,
    hi: Vec2,
    now: f64,
) -> (f64, E) {
    let (mut t, mut edge) = if v0.x > 0.0 {
        (t0 + (hi.x - r0.x) / v0.x, E::RIGHT)
    } else if v0.x < 0.0 {
        (t0 + (lo.x - r0.x) / v0.x, E::LEFT)
    } else {
        (f64::INFINITY, E::NEVER)
    };
    // An infinite y time never wins (`ty < t` below is strict, and the x
    // edges are finite), so its name is never seen: it is the one of the
    // branch beside it, which lets the compiler merge the selects.
    let (ty, ey) = if g == 0.0 {
        if v0.y > 0.0 && hi.y.is_finite() {
            (t0 + (hi.y - r0.y) / v0.y, E::UP)
        } else if v0.y < 0.0 && lo.y.is_finite() {
            (t0 + (lo.y - r0.y) / v0.y, E::DOWN)
        } else {
            (f64::INFINITY, E::UP)
        }
    } else {
        // y(s) = y0 + vy s - g s^2 / 2. `time_to_ceiling` is None for an apex
        // below hi.y (and for infinite hi.y); 0 for a state past hi.y.
        let up = match time_to_ceiling(r0.y, v0.y, g, hi.y) {
            Some(s) => t0 + s,
            None => f64::NEG_INFINITY,
        };
        if up > now || (up == now && t0 == now) {
            (up, E::UP)
        } else {
            // `time_to_floor` is None for an infinite lower edge.
            match time_to_floor(r0.y, v0.y, g, lo.y) {
                Some(s) => (t0 + s, E::DOWN),
                None => (f64::INFINITY, E::DOWN),
            }
        }
    };
    if ty < t {
        (t, edge) = (ty, ey);
    }
    (if t < now { now } else { t }, edge)
}

#[cfg(test)]
mod tests {
    use super::CellExit;
    use crate::Vec2;

    /// The kernel naming the edges as [`CellExit`].
    fn time_of_cell_exit(
        r0: Vec2,
        v0: Vec2,
        t0: f64,
        g: f64,
        lo: Vec2,
        hi: Vec2,
        now: f64,
    ) -> (f64, CellExit) {
        super::time_of_cell_exit(r0, v0, t0, g, lo, hi, now)
    }

    const LO: Vec2 = Vec2::new(0.0, 0.0);
    const HI: Vec2 = Vec2::new(2.0, 2.0);

    /// From the present state (`t0 = now = 0`).
    fn exit(r: (f64, f64), v: (f64, f64), g: f64) -> (f64, CellExit) {
        time_of_cell_exit(
            Vec2::new(r.0, r.1),
            Vec2::new(v.0, v.1),
            0.0,
            g,
            LO,
            HI,
            0.0,
        )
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
        let f = |vy: f64, g: f64| {
            time_of_cell_exit(Vec2::new(1.0, 5.0), Vec2::new(0.0, vy), 0.0, g, lo, hi, 0.0)
        };
        assert_eq!(f(1.0, 1.0), never);
        assert_eq!(f(-1.0, 1.0), never);
        assert_eq!(f(1.0, 0.0), never);
        assert_eq!(f(-1.0, 0.0), never);
        // Top row: no Up, but Down still found.
        let lo = Vec2::new(0.0, 4.0);
        let r = Vec2::new(1.0, 5.0);
        let (t, e) = time_of_cell_exit(r, Vec2::new(0.0, 1e3), 0.0, 1.0, lo, hi, 0.0);
        assert_eq!(e, CellExit::Down);
        assert!(t > 2e3 - 1e-9 && t < 2e3 + 1e-3, "{t}");
    }

    /// Delayed state: times are absolute, and a centre that rose through the
    /// upper edge since `t0` and came back into the cell leaves downwards.
    #[test]
    fn delayed_state_rose_through_top_and_came_back() {
        // y = 1 + 2s - s^2/2 from t0 = 10: at 2 when s = 2 -+ sqrt(2), at 0
        // when s = 2 + sqrt(6).
        let (r0, v0) = (Vec2::new(1.0, 1.0), Vec2::new(0.0, 2.0));
        let at = |now: f64| time_of_cell_exit(r0, v0, 10.0, 1.0, LO, HI, now);
        let (t, e) = at(10.0);
        assert_eq!(e, CellExit::Up);
        assert!((t - (12.0 - 2f64.sqrt())).abs() < 1e-14, "{t}");
        // Asked again later while still inside: the same bits.
        assert_eq!(at(10.5), (t, e));
        // Back in the cell after the arc above it: leaves through the bottom.
        let (t, e) = at(13.5);
        assert_eq!(e, CellExit::Down);
        assert!((t - (12.0 + 6f64.sqrt())).abs() < 1e-14, "{t}");
        // A time before `now` comes back as `now`.
        let (t, e) = time_of_cell_exit(r0, Vec2::new(-1.0, 0.0), 10.0, 0.0, LO, HI, 12.0);
        assert_eq!((t, e), (12.0, CellExit::Left));
    }
}

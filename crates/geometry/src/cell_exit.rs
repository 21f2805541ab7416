//! When a disk centre leaves an axis-aligned cell, and through which edge.

use crate::Vec2;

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
    /// It never leaves (no field and zero velocity).
    Never,
}

/// Time until a centre at `r` with velocity `v` under acceleration `(0, -g)`
/// leaves the cell `[lo.x, hi.x) x [lo.y, hi.y)`, and the edge it crosses.
/// Under gravity a rising centre whose apex stays below `hi.y` turns and
/// leaves through the lower edge. Returns `(f64::INFINITY, Never)` when it
/// never leaves.
pub fn time_to_cell_exit(r: Vec2, v: Vec2, g: f64, lo: Vec2, hi: Vec2) -> (f64, CellExit) {
    let _ = (r, v, g, lo, hi);
    todo!("geometry helper")
}

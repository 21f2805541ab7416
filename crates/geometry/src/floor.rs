//! When a disk centre on a parabola (or a line) reaches a given height.

/// Time until a centre at height `y` with vertical velocity `vy`, falling with
/// acceleration `-g` (g >= 0; g = 0 is a straight line), comes down to height
/// `y_floor` (<= y). `None` if it never does (g = 0 and vy >= 0).
/// A centre already at or below `y_floor` by round-off while moving down
/// hits now (`Some(0.0)`); one moving up from there first flies its arc.
pub fn time_to_floor(y: f64, vy: f64, g: f64, y_floor: f64) -> Option<f64> {
    let _ = (y, vy, g, y_floor);
    todo!("geometry helper")
}

/// Time until a rising centre at height `y` (< y_ceiling) reaches
/// `y_ceiling`, or `None` if its apex stays below it.
pub fn time_to_ceiling(y: f64, vy: f64, g: f64, y_ceiling: f64) -> Option<f64> {
    let _ = (y, vy, g, y_ceiling);
    todo!("geometry helper")
}

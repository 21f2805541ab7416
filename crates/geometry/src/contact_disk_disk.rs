//! When two disks of equal diameter first touch.

use crate::Vec2;

/// Time from now until two disks first touch, given their relative position
/// `dr = r_i - r_j` and relative velocity `dv = v_i - v_j` at a common time.
///
/// Both disks feel the same field, so the relative motion is linear and the
/// contact is the smaller root of |dr + dv t|^2 = diameter^2. A receding pair
/// (dr . dv >= 0) never collides (`None`); an approaching pair found touching
/// or overlapping by round-off collides now (`Some(0.0)`).
pub fn time_to_contact_disk_disk(dr: Vec2, dv: Vec2, diameter: f64) -> Option<f64> {
    let _ = (dr, dv, diameter);
    todo!("geometry helper")
}

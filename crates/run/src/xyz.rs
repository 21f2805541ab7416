//! Extended XYZ snapshots (OVITO, ASE and friends read them).

use std::io::Write;

use edisks_engine::SystemInfo;
use edisks_geometry::Vec2;

/// One frame: N lines `X id x y 0 vx vy 0 0.5` under an extended-XYZ
/// header. `X` is ASE's dummy element (number 0, mass 1: the reduced unit
/// of mass); ids count from 1, in the engine's order. The cell is L_x by
/// L_y (see [`cell_height`]); z is 0 and the cell's third axis is 1.
pub fn frame(info: &SystemInfo, time: f64, positions: &[Vec2], velocities: &[Vec2]) -> String {
    let mut s = Vec::with_capacity(64 * (positions.len() + 2));
    // Writing into a Vec cannot fail, and every piece is UTF-8.
    let _ = write_frame(&mut s, info, time, positions, velocities);
    String::from_utf8(s).unwrap_or_default()
}

/// [`frame`] streamed into `w` (buffer it), for a frame too large to hold.
pub fn write_frame(
    w: &mut impl Write,
    info: &SystemInfo,
    time: f64,
    positions: &[Vec2],
    velocities: &[Vec2],
) -> std::io::Result<()> {
    let ly = cell_height(info, positions);
    writeln!(w, "{}", positions.len())?;
    writeln!(
        w,
        "Lattice=\"{} 0 0 0 {} 0 0 0 1\" Properties=species:S:1:id:I:1:pos:R:3:velo:R:3:radius:R:1 \
         Time={} pbc=\"T {} F\"",
        info.width,
        ly,
        time,
        if info.periodic_y { "T" } else { "F" }
    )?;
    let radius = 0.5 * info.diameter;
    for (i, (p, v)) in positions.iter().zip(velocities).enumerate() {
        writeln!(
            w,
            "X {} {} {} 0 {} {} 0 {radius}",
            i + 1,
            p.x,
            p.y,
            v.x,
            v.y
        )?;
    }
    Ok(())
}

/// The cell's height: the periodic height, a lid's centre height plus a
/// radius, or in an open column the highest centre plus a diameter (so
/// the cell holds every disk).
pub fn cell_height(info: &SystemInfo, positions: &[Vec2]) -> f64 {
    if info.height.is_finite() {
        if info.periodic_y {
            info.height
        } else {
            // A lid's centre height: the lid itself is half a diameter above.
            info.height + 0.5 * info.diameter
        }
    } else {
        positions.iter().map(|p| p.y).fold(0.0, f64::max) + info.diameter
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_lines_follow_the_extended_xyz_layout() {
        let info = SystemInfo {
            n: 2,
            width: 4.0,
            height: f64::INFINITY,
            g: 0.01,
            diameter: 1.0,
            mass: 1.0,
            periodic_y: false,
        };
        let p = [Vec2::new(0.5, 0.5), Vec2::new(2.0, 3.25)];
        let v = [Vec2::new(1.0, -1.0), Vec2::new(0.0, 0.5)];
        let f = frame(&info, 12.5, &p, &v);
        let lines: Vec<&str> = f.lines().collect();
        assert_eq!(lines.len(), 4);
        assert_eq!(lines[0], "2");
        assert!(lines[1].starts_with("Lattice=\"4 0 0 0 4.25 0 0 0 1\" Properties=species:S:1:id:I:1:pos:R:3:velo:R:3:radius:R:1 Time=12.5"));
        assert_eq!(lines[3], "X 2 2 3.25 0 0 0.5 0 0.5");
    }
}

//! Trajectories: frames of every disk at exact times of production,
//! streamed to DIR/trajectory.xyz (multi-frame extended XYZ) or
//! DIR/trajectory.lammpstrj (LAMMPS text dump), and continued after a
//! resume without a duplicated or missing frame.
//!
//! Frame k is at t_k = t_production_start + k * interval. The driver stops
//! the engine at t_k (an engine time limit, which does not change the
//! trajectory: nothing happens at a stop but the clock), so positions are
//! those at t_k, not the delayed per-disk states. A checkpoint records the
//! frames written and the file's length after them; a resume cuts the file
//! back to that length (append.rs), and the frames after it are written
//! again, equal.

use std::path::Path;

use edisks_engine::SystemInfo;
use edisks_geometry::Vec2;
use serde::{Deserialize, Serialize};

use crate::append::Appended;
use crate::error::Result;
use crate::xyz;

/// `[output.trajectory]`: off unless present.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// Simulated time between frames (tau); the first frame is at the
    /// start of production.
    pub interval: f64,
    /// The file format.
    #[serde(default)]
    pub format: TrajectoryFormat,
    /// x wrapped into the box (true), or unwrapped across the periodic
    /// side walls by the disks' image counts (false).
    #[serde(default = "wrapped")]
    pub wrap: bool,
}

fn wrapped() -> bool {
    true
}

/// The formats a trajectory can be written in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TrajectoryFormat {
    /// Multi-frame extended XYZ (ASE, OVITO, VMD with a plugin).
    #[default]
    Extxyz,
    /// LAMMPS's text dump, `ITEM:` sections (OVITO, ASE, VMD, MDAnalysis).
    Lammps,
}

impl TrajectoryFormat {
    /// The file name in the run's folder.
    pub fn file_name(self) -> &'static str {
        match self {
            TrajectoryFormat::Extxyz => TRAJECTORY_XYZ,
            TrajectoryFormat::Lammps => TRAJECTORY_LAMMPS,
        }
    }
}

/// The extended-XYZ trajectory's file name.
pub const TRAJECTORY_XYZ: &str = "trajectory.xyz";
/// The LAMMPS dump's file name.
pub const TRAJECTORY_LAMMPS: &str = "trajectory.lammpstrj";

/// How far a trajectory had got at a checkpoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TrajectoryMark {
    /// Frames written.
    pub frames: u64,
    /// The file's length after them, in bytes.
    pub bytes: u64,
}

impl TrajectorySpec {
    /// Checks the values (the key is `output.trajectory.*`).
    pub fn validate(&self) -> std::result::Result<(), (&'static str, String)> {
        if !(self.interval.is_finite() && self.interval > 0.0) {
            return Err((
                "output.trajectory.interval",
                format!(
                    "output.trajectory.interval = {} is out of range: allowed is a finite number > 0",
                    self.interval
                ),
            ));
        }
        Ok(())
    }
}

/// An open trajectory file.
#[derive(Debug)]
pub struct Trajectory {
    spec: TrajectorySpec,
    file: Appended,
    frames: u64,
}

impl Trajectory {
    /// Starts the trajectory of a new production phase in `dir`.
    pub fn create(dir: &Path, spec: &TrajectorySpec) -> Result<Self> {
        let file = Appended::create(&dir.join(spec.format.file_name()))?;
        Ok(Trajectory {
            spec: spec.clone(),
            file,
            frames: 0,
        })
    }

    /// Reopens the trajectory in `dir` where a checkpoint left it: frames
    /// written after the checkpoint are cut off (they will be again).
    pub fn resume(dir: &Path, spec: &TrajectorySpec, mark: TrajectoryMark) -> Result<Self> {
        let path = dir.join(spec.format.file_name());
        let frames = (mark.frames, "frames");
        let file = Appended::resume(&path, mark.bytes, "the trajectory", frames)?;
        Ok(Trajectory {
            spec: spec.clone(),
            file,
            frames: mark.frames,
        })
    }

    /// The time of the next frame for a production that started at `start`.
    pub fn next_time(&self, start: f64) -> f64 {
        start + self.frames as f64 * self.spec.interval
    }

    /// Appends the next frame: the disks at `time`, x wrapped, with their
    /// periodic `images` for unwrapping.
    pub fn write(
        &mut self,
        info: &SystemInfo,
        time: f64,
        positions: &[Vec2],
        velocities: &[Vec2],
        images: &[i64],
    ) -> Result<()> {
        let shown = unwrap(info, positions, images, self.spec.wrap);
        let text = match self.spec.format {
            TrajectoryFormat::Extxyz => xyz::frame(info, time, &shown, velocities),
            TrajectoryFormat::Lammps => {
                lammps_frame(info, self.frames, time, &shown, velocities, self.spec.wrap)
            }
        };
        self.file.append(text.as_bytes())?;
        self.frames += 1;
        Ok(())
    }

    /// Makes the frames so far durable and returns how far they go (for a
    /// checkpoint, which must never claim more than is on disk).
    pub fn sync(&mut self) -> Result<TrajectoryMark> {
        Ok(TrajectoryMark {
            frames: self.frames,
            bytes: self.file.sync()?,
        })
    }

    /// The file name in the run's folder.
    pub fn file_name(&self) -> &'static str {
        self.spec.format.file_name()
    }
}

/// Positions as the frame shows them: wrapped as the engine keeps them, or
/// unwrapped by whole box widths.
fn unwrap(info: &SystemInfo, positions: &[Vec2], images: &[i64], wrap: bool) -> Vec<Vec2> {
    if wrap {
        return positions.to_vec();
    }
    positions
        .iter()
        .zip(images)
        .map(|(p, &k)| Vec2::new(p.x + k as f64 * info.width, p.y))
        .collect()
}

/// One LAMMPS text-dump frame. TIMESTEP is the frame index (LAMMPS's is
/// an integer step count; edisks has none), the time is in `ITEM: TIME`.
/// Columns: `id type x y z vx vy vz radius` (`xu yu zu` when unwrapped).
fn lammps_frame(
    info: &SystemInfo,
    index: u64,
    time: f64,
    positions: &[Vec2],
    velocities: &[Vec2],
    wrap: bool,
) -> String {
    use std::fmt::Write as _;
    let (lo_y, hi_y) = (0.0, xyz::cell_height(info, positions));
    let mut s = String::with_capacity(64 * (positions.len() + 9));
    let _ = writeln!(s, "ITEM: TIME\n{time}");
    let _ = writeln!(s, "ITEM: TIMESTEP\n{index}");
    let _ = writeln!(s, "ITEM: NUMBER OF ATOMS\n{}", positions.len());
    let y_bound = if info.periodic_y { "pp" } else { "ff" };
    let _ = writeln!(s, "ITEM: BOX BOUNDS pp {y_bound} pp");
    let _ = writeln!(s, "0 {}\n{lo_y} {hi_y}\n-0.5 0.5", info.width);
    let cols = if wrap { "x y z" } else { "xu yu zu" };
    let _ = writeln!(s, "ITEM: ATOMS id type {cols} vx vy vz radius");
    let radius = 0.5 * info.diameter;
    for (i, (p, v)) in positions.iter().zip(velocities).enumerate() {
        let _ = writeln!(
            s,
            "{} 1 {} {} 0 {} {} 0 {radius}",
            i + 1,
            p.x,
            p.y,
            v.x,
            v.y
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info() -> SystemInfo {
        SystemInfo {
            n: 2,
            width: 4.0,
            height: f64::INFINITY,
            g: 0.01,
            diameter: 1.0,
            mass: 1.0,
            periodic_y: false,
        }
    }

    #[test]
    fn a_lammps_frame_has_its_sections_in_order() {
        let p = [Vec2::new(0.5, 0.5), Vec2::new(2.0, 3.25)];
        let v = [Vec2::new(1.0, -1.0), Vec2::new(0.0, 0.5)];
        let f = lammps_frame(&info(), 3, 12.5, &p, &v, true);
        let lines: Vec<&str> = f.lines().collect();
        assert_eq!(
            lines[..12],
            [
                "ITEM: TIME",
                "12.5",
                "ITEM: TIMESTEP",
                "3",
                "ITEM: NUMBER OF ATOMS",
                "2",
                "ITEM: BOX BOUNDS pp ff pp",
                "0 4",
                "0 4.25",
                "-0.5 0.5",
                "ITEM: ATOMS id type x y z vx vy vz radius",
                "1 1 0.5 0.5 0 1 -1 0 0.5",
            ]
        );
        assert_eq!(lines[12], "2 1 2 3.25 0 0 0.5 0 0.5");
    }

    #[test]
    fn unwrapping_adds_whole_box_widths() {
        let p = [Vec2::new(0.5, 1.0), Vec2::new(3.5, 2.0)];
        let u = unwrap(&info(), &p, &[-2, 1], false);
        assert_eq!(u, vec![Vec2::new(-7.5, 1.0), Vec2::new(7.5, 2.0)]);
        assert_eq!(unwrap(&info(), &p, &[-2, 1], true), p.to_vec());
    }

    #[test]
    fn a_resume_cuts_the_frames_after_the_checkpoint() {
        let dir = std::env::temp_dir().join(format!("edisks-traj-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let spec = TrajectorySpec {
            interval: 1.0,
            format: TrajectoryFormat::Extxyz,
            wrap: true,
        };
        let p = [Vec2::new(0.5, 0.5), Vec2::new(2.0, 3.25)];
        let v = [Vec2::new(1.0, -1.0), Vec2::new(0.0, 0.5)];
        let mut t = Trajectory::create(&dir, &spec).unwrap();
        t.write(&info(), 0.0, &p, &v, &[0, 0]).unwrap();
        let mark = t.sync().unwrap();
        t.write(&info(), 1.0, &p, &v, &[0, 0]).unwrap();
        drop(t);
        let mut t = Trajectory::resume(&dir, &spec, mark).unwrap();
        assert_eq!(t.next_time(10.0), 11.0);
        t.write(&info(), 1.0, &p, &v, &[0, 0]).unwrap();
        let two = std::fs::read_to_string(dir.join(TRAJECTORY_XYZ)).unwrap();
        let one = xyz::frame(&info(), 0.0, &p, &v);
        assert_eq!(two, one.clone() + &xyz::frame(&info(), 1.0, &p, &v));
        // A file shorter than the checkpoint says is refused.
        std::fs::write(dir.join(TRAJECTORY_XYZ), &one[..10]).unwrap();
        let e = Trajectory::resume(&dir, &spec, t.sync().unwrap()).unwrap_err();
        assert!(e.is_input(), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

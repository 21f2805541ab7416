//! Movies of a run: its trajectory.xyz as an animated GIF (and a PNG of
//! its last frame), disks to scale and coloured by a chosen quantity, the
//! gas above the bed in a strip of its own, the time on every frame.
//!
//! The colour scale is fixed over the whole movie (not per frame), so a
//! colour means the same speed, v_x or height throughout.

use std::path::{Path, PathBuf};

use edisks_run::configuration::{XyzFrame, read_xyz_frames};
use plotters::prelude::*;

use super::disks::DiskPanel;
use super::style::{self, pe};
use crate::error::{Result, StudyError, input};

/// What the disks' colour shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Colour {
    /// |v|, from 0 to the movie's 99th percentile.
    #[default]
    Speed,
    /// v_x, symmetric about 0 (the 99th percentile of |v_x|).
    Vx,
    /// The centre's height, from 0 to the movie's 99th percentile.
    Height,
}

impl Colour {
    /// Its name in titles and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Colour::Speed => "speed",
            Colour::Vx => "vx",
            Colour::Height => "height",
        }
    }

    /// The colour named `s` (`speed`, `vx` or `height`).
    pub fn parse(s: &str) -> Option<Colour> {
        [Colour::Speed, Colour::Vx, Colour::Height]
            .into_iter()
            .find(|c| c.name() == s)
    }
}

/// How to draw the movie.
#[derive(Clone, Debug)]
pub struct MovieOptions {
    /// The quantity coloured.
    pub colour: Colour,
    /// Every how many frames of the trajectory one is drawn.
    pub every: usize,
    /// Frames per second of the GIF.
    pub fps: u32,
    /// Pixels, width and height.
    pub size: (u32, u32),
}

impl Default for MovieOptions {
    fn default() -> Self {
        MovieOptions {
            colour: Colour::Speed,
            every: 1,
            fps: 10,
            size: (1000, 560),
        }
    }
}

/// What was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Movie {
    /// The GIF.
    pub gif: PathBuf,
    /// Its last frame as a PNG.
    pub poster: PathBuf,
    /// Frames drawn.
    pub frames: usize,
}

/// Renders `run_dir`/trajectory.xyz to `gif` (and `gif` with `.png` for
/// its last frame).
pub fn movie(run_dir: &Path, gif: &Path, opts: &MovieOptions) -> Result<Movie> {
    let path = run_dir.join(edisks_run::trajectory::TRAJECTORY_XYZ);
    if !path.is_file() {
        return Err(input(format!(
            "{}: no trajectory: run the scene with [output.trajectory] (format = \"extxyz\", \
             the default) to make one",
            path.display()
        )));
    }
    let text = std::fs::read_to_string(&path)
        .map_err(|e| StudyError::io(format!("reading {}", path.display()), e))?;
    let label = path.display().to_string();
    let frames: Vec<XyzFrame> = read_xyz_frames(&text, &label)?
        .into_iter()
        .step_by(opts.every.max(1))
        .collect();
    let width = frames
        .iter()
        .find_map(|f| f.cell_x)
        .ok_or_else(|| input(format!("{label}: no Lattice: the box width is unknown")))?;
    let scale = Scale::of(&frames, opts.colour);
    style::init();
    let delay = 1000 / opts.fps.max(1);
    let root = BitMapBackend::gif(gif, opts.size, delay)
        .map_err(pe)?
        .into_drawing_area();
    for f in &frames {
        root.fill(&WHITE).map_err(pe)?;
        panel(f, width, &scale, opts.colour).draw(&root)?;
        root.present().map_err(pe)?;
    }
    drop(root);
    let poster = gif.with_extension("png");
    if let Some(last) = frames.last() {
        let root = BitMapBackend::new(&poster, opts.size).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        panel(last, width, &scale, opts.colour).draw(&root)?;
        root.present().map_err(pe)?;
    }
    Ok(Movie {
        gif: gif.to_path_buf(),
        poster,
        frames: frames.len(),
    })
}

/// The colour scale of the whole movie.
struct Scale {
    top: f64,
}

impl Scale {
    fn of(frames: &[XyzFrame], colour: Colour) -> Scale {
        let mut values: Vec<f64> = frames
            .iter()
            .flat_map(|f| quantity(f, colour))
            .filter(|v| v.is_finite())
            .map(f64::abs)
            .collect();
        values.sort_by(f64::total_cmp);
        // The 99th percentile: a few fast or high-flying gas disks do not
        // wash out the bed's colours.
        let top = values
            .get((values.len() as f64 * 0.99) as usize)
            .or(values.last())
            .copied()
            .unwrap_or(1.0);
        Scale {
            top: if top > 0.0 { top } else { 1.0 },
        }
    }

    /// A value as a shade in 0..=1.
    fn shade(&self, v: f64, colour: Colour) -> f64 {
        match colour {
            Colour::Vx => (0.5 + 0.5 * v / self.top).clamp(0.0, 1.0),
            _ => (v / self.top).clamp(0.0, 1.0),
        }
    }
}

/// The coloured quantity of each disk (NaN without velocities).
fn quantity(f: &XyzFrame, colour: Colour) -> Vec<f64> {
    let c = &f.configuration;
    match (colour, &c.v) {
        (Colour::Height, _) => c.r.iter().map(|p| p.y).collect(),
        (Colour::Speed, Some(v)) => v.iter().map(|v| v.norm()).collect(),
        (Colour::Vx, Some(v)) => v.iter().map(|v| v.x).collect(),
        (_, None) => vec![f64::NAN; c.r.len()],
    }
}

fn panel(f: &XyzFrame, width: f64, scale: &Scale, colour: Colour) -> DiskPanel {
    let time = f
        .time
        .map_or("t = ?".to_string(), |t| format!("t = {t:.1} τ"));
    // Short: the gas strip's caption adds to it. Purple low, yellow high.
    let range = match colour {
        Colour::Vx => format!("±{:.2}", scale.top),
        _ => format!("0-{:.2}", scale.top),
    };
    DiskPanel {
        title: format!("{time}, {} {range}", colour.name()),
        centres: f.configuration.r.iter().map(|p| (p.x, p.y)).collect(),
        shade: quantity(f, colour)
            .into_iter()
            .map(|v| scale.shade(v, colour))
            .collect(),
        width,
        y0: 0.0,
    }
}

//! Movies of a run: its trajectory.xyz as an animated GIF or an MP4 (and
//! a PNG of its last frame), disks to scale and coloured by a chosen
//! quantity, the gas above the bed in a strip of its own, the time on every
//! frame.
//!
//! An MP4 (an output name ending in `.mp4`) is H.264 by ffmpeg, which must
//! be on PATH: the frames are drawn into an RGB buffer and piped to it raw,
//! so no frame files are written. Without ffmpeg it is refused as bad input
//! before anything is drawn.
//!
//! The colour scale is fixed over the whole movie (not per frame), so a
//! colour means the same speed, v_x or height throughout.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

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
    /// Frames per second of the movie.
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
    /// The movie (GIF, or MP4 for a name ending in `.mp4`).
    pub file: PathBuf,
    /// Its last frame as a PNG.
    pub poster: PathBuf,
    /// Frames drawn.
    pub frames: usize,
}

/// Whether `out` names an MP4 (by its extension, in any case).
pub fn is_mp4(out: &Path) -> bool {
    out.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mp4"))
}

/// The program that encodes MP4s.
const FFMPEG: &str = "ffmpeg";

/// Renders `run_dir`/trajectory.xyz to `out`, an MP4 if its name ends in
/// `.mp4` and a GIF otherwise (and `out` with `.png` for its last frame).
pub fn movie(run_dir: &Path, out: &Path, opts: &MovieOptions) -> Result<Movie> {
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
    if is_mp4(out) {
        mp4(&frames, width, &scale, out, opts)?;
    } else {
        let delay = 1000 / opts.fps.max(1);
        let root = BitMapBackend::gif(out, opts.size, delay)
            .map_err(pe)?
            .into_drawing_area();
        for f in &frames {
            root.fill(&WHITE).map_err(pe)?;
            panel(f, width, &scale, opts.colour).draw(&root)?;
            root.present().map_err(pe)?;
        }
    }
    let poster = out.with_extension("png");
    if let Some(last) = frames.last() {
        let root = BitMapBackend::new(&poster, opts.size).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        panel(last, width, &scale, opts.colour).draw(&root)?;
        root.present().map_err(pe)?;
    }
    Ok(Movie {
        file: out.to_path_buf(),
        poster,
        frames: frames.len(),
    })
}

/// Draws `frames` into one RGB buffer each and pipes them, raw, to ffmpeg,
/// which writes `out` as H.264 (yuv420p, the pixels padded to even sizes
/// as it needs, for players that read nothing else).
fn mp4(
    frames: &[XyzFrame],
    width: f64,
    scale: &Scale,
    out: &Path,
    opts: &MovieOptions,
) -> Result<()> {
    let (w, h) = opts.size;
    let mut child = Command::new(FFMPEG)
        .args(["-hide_banner", "-nostdin", "-loglevel", "error", "-y"])
        .args(["-f", "rawvideo", "-pix_fmt", "rgb24"])
        .args([
            "-s",
            &format!("{w}x{h}"),
            "-r",
            &opts.fps.max(1).to_string(),
        ])
        .args(["-i", "pipe:0", "-an"])
        .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white"])
        .args([
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-movflags",
            "+faststart",
        ])
        .arg(out)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => input(format!(
                "{}: an MP4 needs {FFMPEG} on PATH, and there is none (Debian: \
                 apt-get install ffmpeg); or name a .gif",
                out.display()
            )),
            _ => StudyError::io(format!("starting {FFMPEG} for {}", out.display()), e),
        })?;
    // Its messages are read as they come: a full pipe would stall it.
    let mut err = child.stderr.take().expect("stderr is piped");
    let messages = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let mut stdin = child.stdin.take().expect("stdin is piped");
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    let mut written = Ok(());
    let mut drawn = Ok(());
    for f in frames {
        drawn = (|| {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(pe)?;
            panel(f, width, scale, opts.colour).draw(&root)?;
            root.present().map_err(pe)
        })();
        if drawn.is_err() {
            break;
        }
        // A write that fails means ffmpeg stopped: its own words say why.
        written = stdin.write_all(&buf);
        if written.is_err() {
            break;
        }
    }
    // ffmpeg is waited for whatever happened, so that no process is left
    // behind (a frame that failed to draw ends the movie short).
    drop(stdin);
    let status = child
        .wait()
        .map_err(|e| StudyError::io(format!("waiting for {FFMPEG}"), e))?;
    drawn?;
    let said = messages.join().unwrap_or_default();
    if !status.success() || written.is_err() {
        return Err(StudyError::Draw(format!(
            "{FFMPEG} could not write {} ({status}): {}",
            out.display(),
            said.trim()
        )));
    }
    Ok(())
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

//! The command-line face of `edisks movie`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use edisks_study::plot::movie::{self, Colour, MovieOptions};

use crate::exit;

/// `edisks movie`.
#[derive(Debug, Args)]
pub struct MovieArgs {
    /// A run folder holding trajectory.xyz (a scene with [output.trajectory]).
    run: PathBuf,
    /// The movie to write [default: RUN/movie.gif]: a name ending in .mp4
    /// writes an MP4 (H.264, needs ffmpeg on PATH), any other a GIF; its
    /// last frame goes to the same name with .png.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// The disks' colour: speed, vx or height.
    #[arg(long, default_value = "speed", value_parser = parse_colour)]
    colour: Colour,
    /// Draw every K-th frame of the trajectory.
    #[arg(long, value_name = "K", default_value_t = 1)]
    every: usize,
    /// Frames per second.
    #[arg(long, default_value_t = 10)]
    fps: u32,
    /// Width x height in pixels, e.g. 1000x560.
    #[arg(long, value_name = "WxH", default_value = "1000x560", value_parser = parse_size)]
    size: (u32, u32),
}

fn parse_colour(s: &str) -> Result<Colour, String> {
    Colour::parse(s).ok_or_else(|| format!("{s:?}: expected speed, vx or height"))
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("{s:?}: expected WIDTHxHEIGHT in pixels, e.g. 1000x560");
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if w < 200 || h < 150 {
        return Err(format!("{s:?}: at least 200x150 pixels"));
    }
    Ok((w, h))
}

/// Runs `edisks movie`: 0 done, 2 bad input, 1 a failure.
pub fn movie(a: MovieArgs) -> ExitCode {
    let out = a.out.clone().unwrap_or_else(|| a.run.join("movie.gif"));
    let opts = MovieOptions {
        colour: a.colour,
        every: a.every.max(1),
        fps: a.fps.max(1),
        size: a.size,
    };
    match movie::movie(&a.run, &out, &opts) {
        Ok(m) => {
            crate::say::say(&format!(
                "{}: {} frames ({} per s); last frame in {}",
                m.file.display(),
                m.frames,
                opts.fps,
                m.poster.display()
            ));
            ExitCode::from(exit::EXIT_OK)
        }
        Err(e) => {
            let e = anyhow::Error::from(e);
            eprintln!("error: {e:#}");
            ExitCode::from(exit::exit_status(&e))
        }
    }
}

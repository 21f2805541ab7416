//! Trajectories: frames at their exact times, nothing else changed by
//! writing them, and every frame once after a kill and a resume.

mod common;

use std::path::Path;

use common::*;

const FRAMES_EVERY: f64 = 3.0;

fn with_trajectory(scene: &str, format: &str, wrap: bool) -> String {
    format!(
        "{scene}\n[output.trajectory]\ninterval = {FRAMES_EVERY}\nformat = \"{format}\"\nwrap = {wrap}\n"
    )
}

/// The `Time=` of every extended-XYZ frame.
fn xyz_times(text: &str) -> Vec<f64> {
    text.lines()
        .filter_map(|l| l.split(" Time=").nth(1))
        .map(|t| t.split(' ').next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn a_trajectory_changes_no_result_and_frames_fall_on_their_times() {
    let dir = scratch("frames");
    let plain = write_scene(&dir, "plain.toml", SMALL);
    ok(&run(
        &dir,
        &[plain.to_str().unwrap(), "--out", "plain", "-q"],
    ));
    let traj = write_scene(&dir, "xyz.toml", &with_trajectory(SMALL, "extxyz", true));
    ok(&run(&dir, &[traj.to_str().unwrap(), "--out", "xyz", "-q"]));
    let (a, b) = (dir.join("plain"), dir.join("xyz"));
    for name in ["state.json", "final.xyz", "profiles.csv", "vx_pdf.csv"] {
        assert_eq!(
            std::fs::read(a.join(name)).ok(),
            std::fs::read(b.join(name)).ok(),
            "{name} changed when a trajectory was written"
        );
    }
    let (sa, sb) = (summary_without_wall_time(&a), summary_without_wall_time(&b));
    assert_eq!(sa["estimates"], sb["estimates"]);
    assert_eq!(sa["total"], sb["total"]);
    assert!(
        sb["files"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "trajectory.xyz")
    );
    // Frame k at t_start + k * interval, through the end of production.
    let start = sb["production"]["start_time"].as_f64().unwrap();
    let length = sb["sim_time"].as_f64().unwrap();
    let text = std::fs::read_to_string(b.join("trajectory.xyz")).unwrap();
    let times = xyz_times(&text);
    let expected = (length / FRAMES_EVERY).floor() as usize + 1;
    assert_eq!(times.len(), expected, "{times:?}");
    for (k, t) in times.iter().enumerate() {
        assert_eq!(*t, start + k as f64 * FRAMES_EVERY);
    }
    let n = sb["n"].as_u64().unwrap() as usize;
    assert_eq!(text.lines().count(), times.len() * (n + 2));
    // The last frame's header line carries ids 1..=n in order.
    let last: Vec<&str> = text.lines().rev().take(n).collect();
    assert_eq!(last[0].split(' ').nth(1), Some(n.to_string().as_str()));
}

#[test]
fn a_lammps_dump_has_one_block_per_frame_with_unwrapped_columns() {
    let dir = scratch("lammps");
    let traj = write_scene(&dir, "dump.toml", &with_trajectory(SMALL, "lammps", false));
    ok(&run(&dir, &[traj.to_str().unwrap(), "--out", "dump", "-q"]));
    let out = dir.join("dump");
    let text = std::fs::read_to_string(out.join("trajectory.lammpstrj")).unwrap();
    let s = summary(&out);
    let length = s["sim_time"].as_f64().unwrap();
    let blocks = text.matches("ITEM: TIMESTEP").count();
    assert_eq!(blocks, (length / FRAMES_EVERY).floor() as usize + 1);
    assert_eq!(
        text.matches("ITEM: ATOMS id type xu yu zu vx vy vz radius")
            .count(),
        blocks
    );
    assert!(text.contains("ITEM: BOX BOUNDS pp ff pp"));
}

#[test]
fn a_trajectory_resumed_after_sigkill_has_every_frame_once() {
    let dir = scratch("sigkill");
    let long = SMALL
        .replace(
            "production_collisions_per_particle = 200",
            "production_collisions_per_particle = 1000",
        )
        .replace(
            "relax_collisions_per_particle = 20",
            "relax_collisions_per_particle = 100",
        );
    let scene = write_scene(&dir, "long.toml", &with_trajectory(&long, "extxyz", false));
    ok(&run(
        &dir,
        &[scene.to_str().unwrap(), "--out", "reference", "-q"],
    ));
    let out = dir.join("killed");
    let child = spawn(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--out",
            "killed",
            "--checkpoint-seconds",
            "0",
            "-q",
        ],
    );
    kill_in_production(child, &out);
    ok(&run(&dir, &["--resume", "killed", "-q"]));
    assert_same_results(&dir.join("reference"), &out);
    let frames = |d: &Path| xyz_times(&std::fs::read_to_string(d.join("trajectory.xyz")).unwrap());
    assert!(frames(&out).len() > 5, "{:?}", frames(&out));
}

#[test]
fn a_trajectory_interval_out_of_range_is_refused_with_its_line() {
    let dir = scratch("bad-interval");
    let text = SMALL.to_string() + "\n[output.trajectory]\ninterval = 0\n";
    let scene = write_scene(&dir, "bad.toml", &text);
    let r = run(&dir, &[scene.to_str().unwrap(), "--out", "bad", "-q"]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let line = line_of(&text, "interval = 0");
    let e = stderr(&r);
    assert!(e.contains(&format!("bad.toml:{line}")), "{e}");
    assert!(
        e.contains("output.trajectory.interval = 0 is out of range"),
        "{e}"
    );
}

#[test]
fn a_movie_has_one_gif_frame_per_trajectory_frame() {
    let dir = scratch("movie");
    let traj = write_scene(&dir, "m.toml", &with_trajectory(SMALL, "extxyz", true));
    ok(&run(&dir, &[traj.to_str().unwrap(), "--out", "m", "-q"]));
    let text = std::fs::read_to_string(dir.join("m/trajectory.xyz")).unwrap();
    let frames = xyz_times(&text).len();
    let line = ok(&edisks(&dir)
        .args([
            "movie", "m", "--colour", "vx", "--every", "2", "--size", "400x300",
        ])
        .output()
        .unwrap());
    assert!(
        line.contains(&format!("{} frames", frames.div_ceil(2))),
        "{line}"
    );
    let gif = std::fs::read(dir.join("m/movie.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    // Image descriptors (0x2C after a graphic control block) count frames.
    let drawn = gif.windows(2).filter(|w| w == &[0x00, 0x2C]).count();
    assert!(drawn >= frames.div_ceil(2), "{drawn} image blocks");
    assert!(dir.join("m/movie.png").is_file());
    // A run without a trajectory is bad input, said so.
    let plain = write_scene(&dir, "p.toml", SMALL);
    ok(&run(&dir, &[plain.to_str().unwrap(), "--out", "p", "-q"]));
    let r = edisks(&dir).args(["movie", "p"]).output().unwrap();
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("no trajectory: run the scene with [output.trajectory]"));
}

/// Whether `program -version` runs: the program is on PATH.
fn on_path(program: &str) -> bool {
    std::process::Command::new(program)
        .arg("-version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

#[test]
fn a_movie_named_mp4_is_an_h264_mp4_and_without_ffmpeg_is_refused() {
    let dir = scratch("movie-mp4");
    let traj = write_scene(&dir, "m.toml", &with_trajectory(SMALL, "extxyz", true));
    ok(&run(&dir, &[traj.to_str().unwrap(), "--out", "m", "-q"]));
    let frames = xyz_times(&std::fs::read_to_string(dir.join("m/trajectory.xyz")).unwrap()).len();
    // No ffmpeg on PATH (an empty folder is all of it): bad input, said
    // so, and no movie written.
    let empty = dir.join("empty-path");
    std::fs::create_dir_all(&empty).unwrap();
    let r = edisks(&dir)
        .args(["movie", "m", "--out", "m/no.mp4"])
        .env("PATH", &empty)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(
        stderr(&r).contains("an MP4 needs ffmpeg on PATH, and there is none"),
        "{}",
        stderr(&r)
    );
    assert!(!dir.join("m/no.mp4").exists());
    if !on_path("ffmpeg") || !on_path("ffprobe") {
        // Written past the harness's capture, so a skip shows in the log.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED the MP4 half of a_movie_named_mp4_...: ffmpeg or ffprobe is not on \
             PATH (apt-get install ffmpeg)"
        );
        return;
    }
    let line = ok(&edisks(&dir)
        .args(["movie", "m", "--out", "m/movie.mp4", "--size", "401x301"])
        .output()
        .unwrap());
    assert!(line.contains(&format!("{frames} frames")), "{line}");
    let mp4 = std::fs::read(dir.join("m/movie.mp4")).unwrap();
    assert_eq!(&mp4[4..8], b"ftyp", "not an MP4");
    assert!(dir.join("m/movie.png").is_file());
    // ffprobe counts the frames and reads the codec and size (odd sizes
    // padded to even ones, as yuv420p needs).
    let probe = std::process::Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames",
        ])
        .args(["-of", "csv=p=0"])
        .arg(dir.join("m/movie.mp4"))
        .output()
        .unwrap();
    assert!(probe.status.success(), "{}", stderr(&probe));
    let got = String::from_utf8_lossy(&probe.stdout).trim().to_string();
    assert_eq!(got, format!("h264,402,302,{frames}"));
}

//! `edisks sweep`: every point of a sweep as its own `edisks run` child
//! process, J at a time, with the manifest as the record of what is done.
//!
//! Child processes rather than threads: a point that fails (or panics, or
//! runs out of memory) cannot take the others down, each point's folder is
//! exactly what `edisks run` writes, and a cluster can run commands.txt
//! instead of this command with the same result. Children run in their own
//! process groups, so a terminal's Ctrl-C reaches only the sweep, which
//! passes one SIGINT to each child (each writes its checkpoint and stops).
//!
//! Resuming: every child is `edisks run --idempotent`, the line of
//! commands.txt, so a point whose summary.json says complete = true is
//! never run again, one with a checkpoint continues, any other starts
//! afresh: the same rule whether this command or a scheduler runs it. After a SIGKILL of the sweep its children live on
//! (orphans): each point folder holds `sweep.pid`, and a new sweep that
//! finds that process alive stops it with SIGINT and resumes the point from
//! the checkpoint it writes.

use std::collections::VecDeque;
use std::fs::OpenOptions;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow};

use edisks_run::outdir;
use edisks_run::{self as scene_file, input};
use edisks_study::manifest::{self, Entry, Manifest, Status};
use edisks_study::sweep_plan;
use edisks_study::sweep_spec::{self, CliSweep};

use crate::signals::Signals;

/// Takes DIR/.sweep.lock, or refuses: another sweep runs in DIR.
fn lock(dir: &Path) -> Result<std::fs::File> {
    Ok(edisks_run::outdir::lock(
        dir,
        ".sweep.lock",
        "another edisks sweep is running in this folder; wait for it, \
         or stop it (its points resume when a sweep runs here again)",
    )?)
}

/// The pid of a point's running child, in its folder.
const PID_FILE: &str = "sweep.pid";
/// The child's stdout and stderr, appended per session.
const LOG_FILE: &str = "run.log";

/// Options of `edisks sweep` that are not part of the sweep.
#[derive(Clone, Debug, Default)]
pub struct SweepOptions {
    /// Worker threads (each runs one point at a time); None: all cores.
    pub jobs: Option<usize>,
    /// Write the manifest and commands.txt, run nothing.
    pub dry_run: bool,
    /// Print nothing but errors.
    pub quiet: bool,
    /// Also write DIR/sweep.slurm (a Slurm job array), and run nothing.
    pub emit_slurm: bool,
}

/// How a sweep ended.
#[derive(Debug, PartialEq, Eq)]
pub enum SweepOutcome {
    /// Every point is done.
    Done,
    /// Some points failed (their number).
    Failed(usize),
    /// Stopped by a signal; the sweep resumes when run again.
    Interrupted(i32),
}

/// Plans, records and runs a sweep.
pub fn sweep(cli: &CliSweep, opts: &SweepOptions) -> Result<SweepOutcome> {
    let spec = sweep_spec::resolve(cli)?;
    let base = scene_file::load(&spec.scene, &spec.sets)?;
    let base_seed = base.file().scene.run.seed;
    let points = sweep_plan::points(&spec, base_seed);
    // Every point's overrides are checked before anything runs: a typo in
    // an `extra` set fails now, not an hour in.
    for p in &points {
        scene_file::load(&spec.scene, &p.overrides)
            .with_context(|| format!("point {} of the sweep", p.name))?;
    }
    let dir = spec.out.clone();
    std::fs::create_dir_all(dir.join("points"))
        .map_err(|e| input(format!("{}: cannot create: {e}", dir.display())))?;
    // One sweep per folder at a time: a second would run the same points
    // twice over. The kernel drops the lock when this process ends, however.
    let _lock = lock(&dir)?;
    let manifest = Manifest::plan(
        &spec,
        &dir,
        base_seed,
        base.info().n,
        base.info().width,
        points,
    )?;
    manifest.write(&dir)?;
    manifest::write_commands(&manifest, &dir)?;
    if opts.emit_slurm {
        manifest::write_slurm(&manifest, &dir)?;
    }
    let todo: VecDeque<usize> = manifest
        .points
        .iter()
        .enumerate()
        .filter(|(_, e)| e.status != Status::Done)
        .map(|(i, _)| i)
        .collect();
    let note = |s: &str| {
        if !opts.quiet {
            eprintln!("{s}");
        }
    };
    note(&format!(
        "edisks sweep: {} points in {} ({} done, {} to run)",
        manifest.points.len(),
        dir.display(),
        manifest.points.len() - todo.len(),
        todo.len()
    ));
    if opts.dry_run || opts.emit_slurm || todo.is_empty() {
        return Ok(SweepOutcome::Done);
    }
    let jobs = opts
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, todo.len());
    let signals = Signals::install()?;
    let shared = Arc::new(Shared {
        manifest: Mutex::new(manifest),
        queue: Mutex::new(todo),
        dir: dir.clone(),
        signals,
        quiet: opts.quiet,
        exe: std::env::current_exe().context("locating the edisks program")?,
        started: Instant::now(),
    });
    let handles: Vec<_> = (0..jobs)
        .map(|_| {
            let s = Arc::clone(&shared);
            std::thread::spawn(move || s.work())
        })
        .collect();
    let mut first_error = None;
    for h in handles {
        match h.join() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                first_error.get_or_insert(e);
            }
            Err(_) => {
                first_error.get_or_insert(anyhow!("a sweep worker panicked"));
            }
        }
    }
    if let Some(e) = first_error {
        return Err(e);
    }
    let m = shared.manifest.lock().map_err(|_| anyhow!("poisoned"))?;
    let count = |s: Status| m.points.iter().filter(|e| e.status == s).count();
    note(&format!(
        "edisks sweep: {} done, {} failed, {} interrupted, {} pending ({:.0} s)",
        count(Status::Done),
        count(Status::Failed),
        count(Status::Interrupted),
        count(Status::Pending),
        shared.started.elapsed().as_secs_f64()
    ));
    if let Some(sig) = shared.signals.received() {
        return Ok(SweepOutcome::Interrupted(sig));
    }
    match count(Status::Failed) {
        0 => Ok(SweepOutcome::Done),
        n => Ok(SweepOutcome::Failed(n)),
    }
}

/// The manifest for this sweep: the existing one's entries kept (a point is
/// matched by name and must have the same overrides), statuses re-read
/// from the point folders.
struct Shared {
    manifest: Mutex<Manifest>,
    queue: Mutex<VecDeque<usize>>,
    dir: PathBuf,
    signals: Signals,
    quiet: bool,
    exe: PathBuf,
    started: Instant,
}

impl Shared {
    fn work(&self) -> Result<()> {
        loop {
            if self.signals.received().is_some() {
                return Ok(());
            }
            let Some(i) = self
                .queue
                .lock()
                .map_err(|_| anyhow!("poisoned"))?
                .pop_front()
            else {
                return Ok(());
            };
            self.run_point(i)?;
        }
    }

    fn entry(&self, i: usize) -> Result<(Manifest, Entry)> {
        let m = self.manifest.lock().map_err(|_| anyhow!("poisoned"))?;
        Ok((m.clone(), m.points[i].clone()))
    }

    fn set_status(&self, i: usize, status: Status, code: Option<i32>) -> Result<()> {
        let mut m = self.manifest.lock().map_err(|_| anyhow!("poisoned"))?;
        let e = &mut m.points[i];
        e.status = status;
        e.exit_code = code;
        if status == Status::Done {
            e.wall_seconds = manifest::read_summary(&Manifest::point_dir(&self.dir, e))
                .and_then(|s| s["wall_seconds"].as_f64());
        }
        Ok(m.write(&self.dir)?)
    }

    fn run_point(&self, i: usize) -> Result<()> {
        let (m, e) = self.entry(i)?;
        let folder = Manifest::point_dir(&self.dir, &e);
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("creating {}", folder.display()))?;
        stop_orphan(&folder);
        if manifest::read_summary(&folder).is_some_and(|s| s["complete"] == true) {
            // An orphan finished it meanwhile.
            return self.set_status(i, Status::Done, Some(0));
        }
        // The child decides (skip, resume or start) by the rule of
        // commands.txt's lines; this is only for the note.
        let resume = outdir::checkpoint_in(&folder).is_some();
        let args = manifest::run_args(&m, &self.dir, &e);
        let log = OpenOptions::new()
            .create(true)
            .append(true)
            .open(folder.join(LOG_FILE))
            .with_context(|| format!("opening {}", folder.join(LOG_FILE).display()))?;
        let mut child = Command::new(&self.exe)
            .args(&args)
            .stdin(Stdio::null())
            .stdout(log.try_clone()?)
            .stderr(log)
            .process_group(0)
            .spawn()
            .with_context(|| format!("starting {}", self.exe.display()))?;
        std::fs::write(folder.join(PID_FILE), child.id().to_string())
            .with_context(|| format!("writing {}", folder.join(PID_FILE).display()))?;
        self.set_status(i, Status::Running, None)?;
        self.note(&format!(
            "  {} {} ({})",
            if resume { "resume" } else { "start " },
            e.point.name,
            point_label(&m, &e)
        ));
        let code = self.wait(&mut child)?;
        std::fs::remove_file(folder.join(PID_FILE)).ok();
        let complete = manifest::read_summary(&folder).is_some_and(|s| s["complete"] == true);
        let status = match code {
            Some(0) if complete => Status::Done,
            _ if outdir::checkpoint_in(&folder).is_some() && !matches!(code, Some(1) | Some(2)) => {
                Status::Interrupted
            }
            _ => Status::Failed,
        };
        self.set_status(i, status, code)?;
        let elapsed = self.started.elapsed().as_secs_f64();
        self.note(&format!(
            "  {:<11} {} (exit {}; sweep at {elapsed:.0} s){}",
            format!("{status:?}").to_lowercase(),
            e.point.name,
            code.map_or("by signal".to_string(), |c| c.to_string()),
            if status == Status::Failed {
                format!("; see {}", folder.join(LOG_FILE).display())
            } else {
                String::new()
            }
        ));
        Ok(())
    }

    /// Waits for the child, passing on one SIGINT when the sweep is asked
    /// to stop.
    fn wait(&self, child: &mut Child) -> Result<Option<i32>> {
        let mut forwarded = false;
        loop {
            if let Some(st) = child.try_wait()? {
                return Ok(st.code());
            }
            if !forwarded && self.signals.received().is_some() {
                forwarded = true;
                send_sigint(child.id());
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn note(&self, s: &str) {
        if !self.quiet {
            eprintln!("{s}");
        }
    }
}

/// A point as its progress lines show it: every swept parameter with its
/// value, then its replica and seed, e.g. `gravity.g=0.004, replica 0,
/// seed 123`.
fn point_label(m: &Manifest, e: &Entry) -> String {
    let mut parts: Vec<String> = m
        .sweep
        .axes
        .iter()
        .zip(e.point.value.values())
        .map(|(a, v)| format!("{}={}", a.param, v.override_text()))
        .collect();
    parts.push(format!("replica {}", e.point.replica));
    parts.push(format!("seed {}", e.point.seed));
    parts.join(", ")
}

/// SIGINT through kill(1): no unsafe, no libc.
fn send_sigint(pid: u32) {
    Command::new("kill")
        .arg("-INT")
        .arg(pid.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .ok();
}

/// If a child of an earlier (killed) sweep still runs this point, stops it
/// with SIGINT and waits until it has written its checkpoint and exited.
fn stop_orphan(folder: &Path) {
    let Some(pid) = std::fs::read_to_string(folder.join(PID_FILE))
        .ok()
        .and_then(|s| s.trim().parse::<u32>().ok())
    else {
        return;
    };
    let alive = || {
        std::fs::read(format!("/proc/{pid}/cmdline")).is_ok_and(|c| {
            let c = String::from_utf8_lossy(&c).replace('\0', " ");
            // Zombies have an empty command line; a reused pid runs
            // something else.
            c.contains("edisks") && c.contains(&folder.display().to_string())
        })
    };
    if alive() {
        send_sigint(pid);
        let t0 = Instant::now();
        while alive() && t0.elapsed() < Duration::from_secs(600) {
            std::thread::sleep(Duration::from_millis(50));
        }
    }
    std::fs::remove_file(folder.join(PID_FILE)).ok();
}

//! The run driver: relaxation, then production, advanced in chunks between
//! which progress, signals and checkpoints are handled.
//!
//! Every decision that shapes the trajectory or the measurements is made at
//! an exact count or time: the phase switch and the end of production are
//! engine limits (collision counts, absolute times), and chunk boundaries
//! fall on multiples of `CHUNK` events counted since the start of the run.
//! The stop by accuracy (`run.until`) is judged only at those boundaries,
//! from the measurements alone (and what ended production is checkpointed).
//! So a run continued from any checkpoint takes the same path as one that
//! was never interrupted, bit for bit.

use std::path::{Path, PathBuf};
use std::time::Instant;

use edisks_engine::{EngineError, Limits, Simulation, StartKind, Stop, SystemInfo};
use edisks_observables::{Assessment, Observables, Tolerance, Verdict, judge};

use crate::configuration::read_xyz_frame;
use crate::error::{Result, RunError, input, input_at};
use crate::locate::Source;
use crate::monitor::{Monitor, Status, StopRequest};
use crate::outdir::{self, CHECKPOINT, FINAL_XYZ, LEGACY_CHECKPOINT, STATE, SUMMARY, Staging};
use crate::run_file::{self, Mark, Phase, RunStateRef, StoppedBy};
use crate::scene_file::{self, LoadedScene, SceneFile};
use crate::summary::{self, ErrorCheck, Inputs, Summary, UntilReport};
use crate::trajectory::Trajectory;
use crate::until_log::{UNTIL_LOG, UntilLog};

/// Events per chunk: small enough for a responsive progress bar and Ctrl-C,
/// large enough that the per-call cost vanishes.
const CHUNK: u64 = 1 << 16;

/// Options of a run that are not part of the scene.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Checkpoint interval in wall seconds (overrides the scene's).
    pub checkpoint_seconds: Option<f64>,
    /// Start afresh over an unfinished run.
    pub force: bool,
}

/// How a run ended.
#[derive(Debug)]
pub enum Outcome {
    /// Finished, with everything written.
    Complete(Box<Finished>),
    /// Stopped on request after writing a checkpoint.
    Interrupted(StopRequest),
    /// Nothing to do: the folder holds this scene's finished run (its
    /// summary.json).
    AlreadyComplete(PathBuf),
}

/// A finished run.
#[derive(Debug)]
pub struct Finished {
    /// The one-line result (the cli prints it on stdout).
    pub line: String,
    /// What summary.json holds.
    pub summary: Summary,
}

type Sim = Box<dyn Simulation<Observables>>;

/// Runs a scene from its start into `dir`.
pub fn run_new(
    loaded: LoadedScene,
    dir: &Path,
    opts: &Options,
    monitor: &mut dyn Monitor,
) -> Result<Outcome> {
    check_interval(opts.checkpoint_seconds)?;
    // Read the start state before touching the output folder: a bad state
    // file is bad input, and leaves nothing behind.
    let start = read_start(&loaded)?;
    let observables = Observables::new(&loaded.file().observables, &loaded.info())
        .map_err(|e| input_at(e.key(), format!("{}: {e}", loaded.at("observables"))))?;
    monitor.note(&format!(
        "edisks {}: {} disks, {} -> {}",
        env!("CARGO_PKG_VERSION"),
        loaded.info().n,
        loaded.source.label,
        dir.display()
    ));
    let sim = match &start {
        Start::Scene => edisks_engine::build(loaded.resolved(), None, observables),
        Start::State(ck, _) => edisks_engine::build(loaded.resolved(), Some(ck), observables),
        Start::Xyz(c, _) => edisks_engine::build_from(loaded.resolved(), c, observables),
    }
    .map_err(|e| engine_error(e, &loaded, start.label()))?;
    // Only now is the input known good: clear and claim the folder.
    outdir::ensure_writable(dir)?;
    let lock = outdir::lock_run(dir)?;
    outdir::prepare_fresh(dir, opts.force)?;
    let driver = Driver {
        sim,
        scene: loaded.file().clone(),
        scene_path: loaded.source.label.clone(),
        overrides: loaded.overrides.iter().map(|o| o.display()).collect(),
        info: loaded.info(),
        phase: Phase::Relax,
        production_start: None,
        wall_before: 0.0,
        production_wall: 0.0,
        session_start: Instant::now(),
        checkpoint_seconds: opts
            .checkpoint_seconds
            .or(loaded.file().scene.run.checkpoint_seconds),
        dir: dir.to_path_buf(),
        monitor,
        warned: false,
        trajectory: None,
        until_log: None,
        goals: goals(loaded.file()),
        stopped_by: None,
        _lock: lock,
    };
    driver.go()
}

/// Brings the run of `loaded` in `dir` to its end whatever the folder
/// holds, so that the same call may be repeated (a scheduler re-queues a
/// killed job): this scene's finished run is left alone, its interrupted
/// run continues from the checkpoint, and anything else starts afresh. An
/// unfinished run of another scene (or other overrides) is refused.
pub fn run_idempotent(
    loaded: LoadedScene,
    dir: &Path,
    opts: &Options,
    monitor: &mut dyn Monitor,
) -> Result<Outcome> {
    if let Some(done) = outdir::completed_scene(dir) {
        if done == *loaded.file() {
            return Ok(Outcome::AlreadyComplete(dir.join(SUMMARY)));
        }
        // Another scene's finished run: its results are replaced.
        return run_new(loaded, dir, opts, monitor);
    }
    if let Some(checkpoint) = outdir::checkpoint_in(dir) {
        let state = run_file::read_run(&checkpoint)?;
        if state.scene != *loaded.file() {
            return Err(input(format!(
                "{}: holds an unfinished run of another scene or other overrides \
                 (from {}); refusing to mix them: use another --out, or pass \
                 --force instead of --idempotent to start afresh",
                dir.display(),
                state.scene_path
            )));
        }
        return resume(dir, opts, monitor);
    }
    run_new(loaded, dir, opts, monitor)
}

/// What a new run starts from, read before anything is written.
enum Start {
    /// The scene's own placement.
    Scene,
    /// A state file, and where it was named.
    State(Box<edisks_engine::Checkpoint>, String),
    /// A frame of an XYZ file, and where it was named.
    Xyz(edisks_engine::Configuration, String),
}

impl Start {
    /// (where the start was named, what it is) for messages.
    fn label(&self) -> Option<(&str, &'static str)> {
        match self {
            Start::Scene => None,
            Start::State(_, l) => Some((l, "state")),
            Start::Xyz(_, l) => Some((l, "configuration")),
        }
    }
}

/// Reads the state or XYZ file `start.file` names (bad input, if bad).
fn read_start(loaded: &LoadedScene) -> Result<Start> {
    let file = loaded.file().scene.start.file.clone().unwrap_or_default();
    let label = format!("{}: start.file = \"{file}\"", loaded.at("start.file"));
    let path = loaded.folder().join(&file);
    match loaded.file().scene.start.kind {
        StartKind::State => Ok(Start::State(
            Box::new(run_file::read_state(&path, &label)?),
            label,
        )),
        StartKind::Xyz => {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| input(format!("{label}: cannot read {}: {e}", path.display())))?;
            let shown = path.display().to_string();
            let frame = loaded.file().scene.start.frame.unwrap_or(-1);
            let f = read_xyz_frame(&text, &shown, frame)
                .map_err(|e| input_at("start.file", format!("{label}: {e}")))?;
            if let Some(lx) = f.cell_x
                && (lx - loaded.info().width).abs() > 1e-9 * loaded.info().width
            {
                return Err(input_at(
                    "start.file",
                    format!(
                        "{label}: {shown}:{}: the cell is L_x = {lx}, the scene's box {}",
                        f.line + 1,
                        loaded.info().width
                    ),
                ));
            }
            let label = format!("{label} (frame at {shown}:{})", f.line);
            Ok(Start::Xyz(f.configuration, label))
        }
        _ => Ok(Start::Scene),
    }
}

/// Continues the run in `dir` from its checkpoint.
pub fn resume(dir: &Path, opts: &Options, monitor: &mut dyn Monitor) -> Result<Outcome> {
    check_interval(opts.checkpoint_seconds)?;
    let Some(path) = outdir::checkpoint_in(dir) else {
        return Err(input(format!(
            "{}: no {CHECKPOINT} (or {LEGACY_CHECKPOINT}) here: nothing to resume",
            dir.display()
        )));
    };
    let state = run_file::read_run(&path)?;
    let label = format!("{} (scene {})", path.display(), state.scene_path);
    let source = Source {
        label: label.clone(),
        text: String::new(),
    };
    let loaded = scene_file::validate(
        state.scene.clone(),
        source,
        Vec::new(),
        Path::new(&state.scene_path),
    )?;
    outdir::ensure_writable(dir)?;
    let lock = outdir::lock_run(dir)?;
    monitor.note(&format!(
        "edisks {}: resuming {} in phase {} at t = {}",
        env!("CARGO_PKG_VERSION"),
        dir.display(),
        state.phase.name(),
        state.engine.time_origin + state.engine.local_time
    ));
    let sim = edisks_engine::restore(loaded.resolved(), &state.engine, state.observables)
        .map_err(|e| engine_error(e, &loaded, Some((&label, "state"))))?;
    let trajectory = match (&state.scene.output.trajectory, state.trajectory) {
        (Some(spec), Some(mark)) => Some(Trajectory::resume(dir, spec, mark)?),
        _ => None,
    };
    let goals = goals(&state.scene);
    let until_log = match state.until_log {
        Some(mark) => UntilLog::resume(dir, mark)?,
        None => None,
    };
    // A checkpoint from before the log, or the log deleted, in production:
    // the log (a diagnostic) starts here rather than the run being lost.
    let until_log = match until_log {
        None if !goals.is_empty() && state.phase == Phase::Production => {
            monitor.note(&format!(
                "{UNTIL_LOG} starts at this resume: the checkpoint is older than the log, \
                 or the file is gone"
            ));
            Some(UntilLog::create(dir)?)
        }
        log => log,
    };
    let driver = Driver {
        sim,
        goals,
        stopped_by: state.stopped_by,
        scene: state.scene,
        scene_path: state.scene_path,
        overrides: state.overrides,
        info: loaded.info(),
        phase: state.phase,
        production_start: state.production_start,
        wall_before: state.wall_seconds,
        production_wall: state.production_wall_seconds,
        session_start: Instant::now(),
        checkpoint_seconds: opts.checkpoint_seconds.or(state.checkpoint_seconds),
        dir: dir.to_path_buf(),
        monitor,
        warned: false,
        trajectory,
        until_log,
        _lock: lock,
    };
    driver.go()
}

/// `run.until` as (name, tolerance), in name order.
fn goals(scene: &SceneFile) -> Vec<(String, Tolerance)> {
    scene
        .scene
        .run
        .until
        .iter()
        .flatten()
        .map(|(name, t)| {
            let tolerance = Tolerance {
                rel: t.rel(),
                abs: t.abs(),
            };
            (name.clone(), tolerance)
        })
        .collect()
}

fn check_interval(s: Option<f64>) -> Result<()> {
    match s {
        Some(s) if !(s.is_finite() && s >= 0.0) => Err(input(format!(
            "--checkpoint-seconds {s} is out of range: allowed is a finite number >= 0"
        ))),
        _ => Ok(()),
    }
}

/// Bad input found by the engine is exit 2; a failure of the run is exit 1.
fn engine_error(e: EngineError, loaded: &LoadedScene, start: Option<(&str, &str)>) -> RunError {
    match e {
        EngineError::Scene(se) => input_at(se.key(), format!("{}: {se}", loaded.at(se.key()))),
        EngineError::State(m) if start.is_some() => {
            let (at, what) = start.unwrap_or_default();
            input_at("start.file", format!("{at}: {what}: {m}"))
        }
        // Without a state file, a bad state is the placement's doing.
        EngineError::State(m) | EngineError::Placement(m) => {
            let key = ["box.n", "box.layers", "box.packing_fraction", "start.kind"]
                .into_iter()
                .find(|k| loaded.source.line_of(k).is_some())
                .unwrap_or("box");
            input_at(
                key,
                format!("{}: initial configuration: {m}", loaded.at(key)),
            )
        }
        other => RunError::Engine(other),
    }
}

struct Driver<'m> {
    sim: Sim,
    scene: SceneFile,
    scene_path: String,
    overrides: Vec<String>,
    info: SystemInfo,
    phase: Phase,
    production_start: Option<Mark>,
    wall_before: f64,
    production_wall: f64,
    session_start: Instant,
    checkpoint_seconds: Option<f64>,
    dir: PathBuf,
    monitor: &'m mut dyn Monitor,
    warned: bool,
    trajectory: Option<Trajectory>,
    /// `run.until`'s log of its checks (with `run.until`, from production).
    until_log: Option<UntilLog>,
    /// `run.until`'s estimates and their tolerances (empty without it).
    goals: Vec<(String, Tolerance)>,
    /// What ended production (with `run.until` only).
    stopped_by: Option<StoppedBy>,
    /// Held to the end: no second run writes into the folder meanwhile.
    _lock: std::fs::File,
}

impl Driver<'_> {
    fn go(mut self) -> Result<Outcome> {
        let mut last_checkpoint = Instant::now();
        loop {
            match self.phase {
                Phase::Relax => {
                    let (until_collisions, until_time) = self.relax_limits();
                    if until_collisions == u64::MAX && until_time == f64::INFINITY {
                        self.begin_production()?;
                        continue;
                    }
                    let stop = self.advance(until_collisions, until_time)?;
                    if stop != Stop::Events || self.sim.counters().collisions >= until_collisions {
                        self.begin_production()?;
                    }
                }
                Phase::Production => {
                    let (until_collisions, until_time) = self.production_limits();
                    // The next frame's time is one more time limit (infinite
                    // without a trajectory: then this is the plain run).
                    let frame_time = self.next_frame_time();
                    let t0 = Instant::now();
                    let stop = self.advance(until_collisions, until_time.min(frame_time))?;
                    self.production_wall += t0.elapsed().as_secs_f64();
                    if stop == Stop::Time && frame_time <= until_time {
                        self.write_frame(frame_time)?;
                    }
                    let ended = match stop {
                        Stop::Events => false,
                        Stop::Time => until_time <= frame_time,
                        _ => true,
                    };
                    if ended || self.sim.counters().collisions >= until_collisions {
                        self.end_production(StoppedBy::Length);
                    } else if stop == Stop::Events && self.check_accuracy()? {
                        // Only at chunk boundaries (a multiple of CHUNK
                        // events since the start of the run): the same
                        // points in a continued run, so the same stop.
                        self.end_production(StoppedBy::Accuracy);
                    }
                }
                Phase::Done => break,
            }
            let status = self.status();
            self.monitor.update(&status);
            if let Some(stop) = self.monitor.stop_requested() {
                return self.interrupt(stop);
            }
            if self
                .checkpoint_seconds
                .is_some_and(|s| last_checkpoint.elapsed().as_secs_f64() >= s)
            {
                self.write_checkpoint()?;
                last_checkpoint = Instant::now();
            }
        }
        self.finish()
    }

    fn advance(&mut self, until_collisions: u64, until_time: f64) -> Result<Stop> {
        let events = self.sim.counters().events;
        let limits = Limits {
            max_events: CHUNK - events % CHUNK,
            until_time,
            until_collisions,
        };
        self.sim.advance(limits).map_err(|error| {
            self.monitor.clear();
            RunError::Failed {
                error,
                phase: self.phase.name(),
                dir: self.dir.clone(),
            }
        })
    }

    fn n(&self) -> f64 {
        self.info.n as f64
    }

    fn relax_limits(&self) -> (u64, f64) {
        let run = &self.scene.scene.run;
        let c = run
            .relax_collisions_per_particle
            .map_or(u64::MAX, |c| (c * self.n()).round() as u64);
        (c, run.relax_time.unwrap_or(f64::INFINITY))
    }

    fn production_limits(&self) -> (u64, f64) {
        let run = &self.scene.scene.run;
        let start = self.production_start.expect("production has a start");
        let c = run
            .production_collisions_per_particle
            .map_or(u64::MAX, |c| {
                start.counters.collisions + (c * self.n()).round() as u64
            });
        let t = run
            .production_time
            .map_or(f64::INFINITY, |t| start.time + t);
        (c, t)
    }

    fn end_production(&mut self, by: StoppedBy) {
        self.phase = Phase::Done;
        if !self.goals.is_empty() {
            self.stopped_by = Some(by);
        }
    }

    /// The stop rule by accuracy: past the minimum length, every named
    /// estimate within its error on a plateau. The decision is a pure
    /// function of the simulated state; each check goes to the log, also
    /// below the minimum.
    fn check_accuracy(&mut self) -> Result<bool> {
        if self.goals.is_empty() {
            return Ok(false);
        }
        let start = self.production_start.expect("production has a start");
        let collisions = self.sim.counters().collisions - start.counters.collisions;
        let elapsed = self.sim.time() - start.time;
        let verdicts = self.verdicts();
        if let Some(log) = &mut self.until_log {
            log.write(collisions, self.info.n, elapsed, &verdicts)?;
        }
        let run = &self.scene.scene.run;
        let short = run
            .until_min_collisions_per_particle
            .is_some_and(|c| collisions < (c * self.n()).round() as u64)
            || run.until_min_time.is_some_and(|t| elapsed < t);
        Ok(!short && verdicts.iter().all(|(_, v)| v.met))
    }

    /// Each named estimate judged now.
    fn verdicts(&self) -> Vec<(String, Verdict)> {
        let obs = self.sim.observer();
        self.goals
            .iter()
            .map(|(name, t)| {
                let a = obs
                    .assess(name)
                    .unwrap_or_else(|| Assessment::unknown(f64::NAN));
                (name.clone(), judge(a, *t))
            })
            .collect()
    }

    fn mark(&self) -> Mark {
        Mark {
            time: self.sim.time(),
            counters: self.sim.counters(),
            ledger: self.sim.ledger(),
        }
    }

    fn begin_production(&mut self) -> Result<()> {
        let start = self.mark();
        self.production_start = Some(start);
        self.sim
            .start_observing(self.scene.scene.run.sample_interval);
        self.phase = Phase::Production;
        if !self.goals.is_empty() {
            self.until_log = Some(UntilLog::create(&self.dir)?);
        }
        if let Some(spec) = &self.scene.output.trajectory {
            self.trajectory = Some(Trajectory::create(&self.dir, spec)?);
            self.write_frame(start.time)?;
        }
        Ok(())
    }

    /// The files written as production goes (the trajectory, the stop
    /// rule's log), once they exist.
    fn appended_files(&self) -> Vec<String> {
        let trajectory = self.trajectory.as_ref().map(|t| t.file_name());
        let log = self.until_log.as_ref().map(|_| UNTIL_LOG);
        trajectory
            .into_iter()
            .chain(log)
            .map(String::from)
            .collect()
    }

    /// The time of the next frame (infinite without a trajectory).
    fn next_frame_time(&self) -> f64 {
        match (&self.trajectory, self.production_start) {
            (Some(t), Some(start)) => t.next_time(start.time),
            _ => f64::INFINITY,
        }
    }

    /// Appends the disks as they are now, stamped with the frame's time.
    fn write_frame(&mut self, time: f64) -> Result<()> {
        let (positions, velocities, images) = self.sim.snapshot();
        if let Some(t) = &mut self.trajectory {
            t.write(&self.info, time, &positions, &velocities, &images)?;
        }
        Ok(())
    }

    fn status(&self) -> Status {
        let counters = self.sim.counters();
        let time = self.sim.time();
        let (c0, t0, (uc, ut)) = match self.phase {
            Phase::Relax => (0, 0.0, self.relax_limits()),
            _ => {
                let s = self.production_start.expect("production has a start");
                (s.counters.collisions, s.time, self.production_limits())
            }
        };
        let mut fraction: f64 = 0.0;
        if uc != u64::MAX && uc > c0 {
            fraction = fraction.max((counters.collisions - c0) as f64 / (uc - c0) as f64);
        }
        if ut.is_finite() && ut > t0 {
            fraction = fraction.max((time - t0) / (ut - t0));
        }
        if self.phase == Phase::Done {
            fraction = 1.0;
        }
        Status {
            phase: self.phase.name(),
            events: counters.events,
            collisions: counters.collisions,
            time,
            fraction: fraction.clamp(0.0, 1.0),
        }
    }

    fn wall_seconds(&self) -> f64 {
        self.wall_before + self.session_start.elapsed().as_secs_f64()
    }

    /// Writes DIR/checkpoint.bin; Ok(false) if the state cannot be stored.
    fn write_checkpoint(&mut self) -> Result<bool> {
        let trajectory = match &mut self.trajectory {
            Some(t) => Some(t.sync()?),
            None => None,
        };
        let until_log = match &mut self.until_log {
            Some(l) => Some(l.sync()?),
            None => None,
        };
        // The disks go to the file's binary part straight from this copy;
        // the rest (observables by reference) to its JSON header.
        let mut engine = self.sim.checkpoint();
        let disks = std::mem::take(&mut engine.disks);
        let last_collision = engine.last_collision.take();
        let state = RunStateRef {
            program_version: env!("CARGO_PKG_VERSION"),
            scene_path: &self.scene_path,
            overrides: &self.overrides,
            scene: &self.scene,
            phase: self.phase,
            production_start: self.production_start,
            wall_seconds: self.wall_seconds(),
            production_wall_seconds: self.production_wall,
            checkpoint_seconds: self.checkpoint_seconds,
            engine: &engine,
            observables: self.sim.observer(),
            stopped_by: self.stopped_by,
            trajectory,
            until_log,
        };
        let header = match run_file::encode_run_header(&state) {
            Ok(header) => header,
            Err(e) => {
                if !self.warned {
                    self.warned = true;
                    self.monitor.note(&format!(
                        "warning: no checkpoint written, the run cannot be resumed: {e:#}"
                    ));
                }
                return Ok(false);
            }
        };
        let path = self.dir.join(CHECKPOINT);
        run_file::write_run(&path, &header, &disks, last_collision.as_deref())?;
        // An earlier version's checkpoint is now stale: only one may remain.
        let legacy = self.dir.join(LEGACY_CHECKPOINT);
        if legacy.is_file() {
            std::fs::remove_file(&legacy)
                .map_err(|e| RunError::io(format!("removing {}", legacy.display()), e))?;
        }
        self.monitor.checkpoint_written(&path);
        Ok(true)
    }

    fn summary(&self, complete: bool, files: Vec<String>) -> Summary {
        let obs = self.sim.observer();
        summary::summarise(Inputs {
            complete,
            phase: self.phase,
            scene_file: &self.scene_path,
            overrides: &self.overrides,
            scene: &self.scene,
            n: self.info.n,
            g: self.info.g,
            periodic_y: self.info.periodic_y,
            end: self.mark(),
            production_start: self.production_start,
            wall_seconds: self.wall_seconds(),
            production_wall_seconds: self.production_wall,
            estimates: obs.estimates(),
            error_checks: Observables::assessable(&self.scene.observables, &self.info)
                .into_iter()
                .filter_map(|name| Some((name.to_string(), ErrorCheck::new(&obs.assess(name)?))))
                .collect(),
            audit: self.sim.audit(),
            files,
            until: (!self.goals.is_empty())
                .then(|| UntilReport::new(self.stopped_by, &self.verdicts())),
        })
    }

    fn interrupt(mut self, stop: StopRequest) -> Result<Outcome> {
        let saved = self.write_checkpoint()?;
        let mut files = self.appended_files();
        if saved {
            files.push(CHECKPOINT.to_string());
        }
        let summary = self.summary(false, files);
        summary::write(&summary, &self.dir.join(SUMMARY))?;
        self.monitor.clear();
        if !saved {
            self.monitor
                .note("interrupted: the state could not be saved; the run cannot be resumed");
        } else {
            self.monitor.note(&format!(
                "interrupted by {} in the {} phase at t = {}: checkpoint written; continue with\n  edisks run --resume {}",
                stop.name,
                self.phase.name(),
                self.sim.time(),
                self.dir.display()
            ));
        }
        Ok(Outcome::Interrupted(stop))
    }

    fn finish(mut self) -> Result<Outcome> {
        self.monitor.clear();
        let mut staging = Staging::new(&self.dir);
        for table in self.sim.observer().tables() {
            let name = crate::csv::file_name(&table.name);
            if [SUMMARY, STATE, FINAL_XYZ, CHECKPOINT, LEGACY_CHECKPOINT].contains(&name.as_str()) {
                continue;
            }
            staging.write(&name, crate::csv::to_csv(&table).as_bytes())?;
        }
        // Streamed, as the state below: at large N these are the largest
        // files, and building them as strings cost more than the engine.
        let (positions, velocities, _) = self.sim.snapshot();
        let (info, time) = (self.info, self.sim.time());
        staging.write_with(FINAL_XYZ, |f| {
            let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
            crate::xyz::write_frame(&mut w, &info, time, &positions, &velocities)?;
            std::io::Write::flush(&mut w)
        })?;
        drop((positions, velocities));
        let state = self.sim.checkpoint();
        match run_file::check_state(&state) {
            Ok(()) => staging.write_with(STATE, |f| run_file::write_state(f, &state))?,
            Err(e) => self
                .monitor
                .note(&format!("warning: {STATE} not written: {e:#}")),
        }
        drop(state);
        let saved = self.write_checkpoint()?;
        let mut files: Vec<String> = staging.names().to_vec();
        files.extend(self.appended_files());
        if saved {
            files.push(CHECKPOINT.to_string());
        }
        staging.commit()?;
        let summary = self.summary(true, files);
        summary::write(&summary, &self.dir.join(SUMMARY))?;
        let c = self.sim.counters();
        let start = self.production_start.map_or(0, |m| m.counters.collisions);
        let prod = c.collisions - start;
        let wall = self.wall_seconds();
        let stopped = match self.stopped_by {
            Some(StoppedBy::Accuracy) => " (stopped by accuracy)",
            Some(StoppedBy::Length) => " (stopped by length)",
            None => "",
        };
        let line = format!(
            "{}: {} disks, {} collisions ({:.4} per disk){stopped} over t = {} in {:.1} s; results in {}",
            self.scene_path,
            self.info.n,
            prod,
            prod as f64 / self.n(),
            self.sim.time() - self.production_start.map_or(0.0, |m| m.time),
            wall,
            self.dir.join(SUMMARY).display()
        );
        Ok(Outcome::Complete(Box::new(Finished { line, summary })))
    }
}

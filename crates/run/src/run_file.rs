//! DIR/checkpoint.bin (a run that can be continued; binary, see
//! [`crate::ckfile`]) and DIR/state.json (a system state that a new scene
//! can start from, in the checksummed JSON envelope). Both are streamed to
//! the file: at a million disks neither is ever held in memory whole. The
//! JSON checkpoints of earlier versions (DIR/checkpoint.json) are still
//! read.

use std::fs::File;
use std::io::{self, BufReader, BufWriter, Read, Write};
use std::path::Path;

use edisks_engine::{Checkpoint, Counters, DiskState, Ledger};
use edisks_observables::Observables;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::ckfile::{self, FormatError};
use crate::envelope::{self, decode, decode_value};
use crate::error::{Result, RunError, input};
use crate::scene_file::SceneFile;
use crate::trajectory::TrajectoryMark;
use crate::until_log::UntilLogMark;

/// Format tag of a run checkpoint (the binary file's tag; the JSON
/// envelope's of the earlier DIR/checkpoint.json).
pub const RUN_FORMAT: &str = "edisks-run-checkpoint";
/// Format tag of DIR/state.json.
pub const STATE_FORMAT: &str = "edisks-state";

/// The phase a run is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Relaxation: nothing is measured.
    Relax,
    /// Production: observables are fed.
    Production,
    /// Finished.
    Done,
}

impl Phase {
    /// The name shown in progress and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Relax => "relax",
            Phase::Production => "production",
            Phase::Done => "done",
        }
    }
}

/// What ended the production of a run with `run.until`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StoppedBy {
    /// Every named estimate reached its error on a plateau.
    Accuracy,
    /// The maximum length (`run.production_*`) came first.
    Length,
}

/// The system's counters at an instant (the start of production).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mark {
    /// Absolute simulated time.
    pub time: f64,
    /// Event counts since the start of the run.
    pub counters: Counters,
    /// Ledgers since the start of the run.
    pub ledger: Ledger,
}

/// Everything a run needs to continue where it stood (as read back; see
/// [`RunStateRef`] for writing).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunState {
    /// Version of the program that wrote it.
    pub program_version: String,
    /// The scene file's path as given when the run started.
    pub scene_path: String,
    /// The overrides given then (already applied to `scene`).
    pub overrides: Vec<String>,
    /// The scene as run.
    pub scene: SceneFile,
    /// The phase.
    pub phase: Phase,
    /// Counters at the start of production (once it has started).
    pub production_start: Option<Mark>,
    /// Wall-clock seconds spent so far, over all sessions of the run.
    pub wall_seconds: f64,
    /// Of which in production.
    pub production_wall_seconds: f64,
    /// Checkpoint interval in wall seconds (None: only at the end).
    pub checkpoint_seconds: Option<f64>,
    /// The engine's exact state.
    pub engine: Checkpoint,
    /// The measurements so far.
    pub observables: Observables,
    /// What ended production, once it has ended (only with `run.until`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<StoppedBy>,
    /// How far the trajectory had got (absent without one, or before
    /// production).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectoryMark>,
    /// How far `run.until`'s log had got (absent without `run.until`,
    /// before production, or in a checkpoint older than the log).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_log: Option<UntilLogMark>,
}

/// [`RunState`] by reference, to write without copying the observables.
/// Its `engine` has no disks and no last-collision times: those go to the
/// binary part of the file. Field for field [`RunState`] (a test holds
/// them together).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct RunStateRef<'a> {
    /// See [`RunState`].
    pub program_version: &'a str,
    /// See [`RunState`].
    pub scene_path: &'a str,
    /// See [`RunState`].
    pub overrides: &'a [String],
    /// See [`RunState`].
    pub scene: &'a SceneFile,
    /// See [`RunState`].
    pub phase: Phase,
    /// See [`RunState`].
    pub production_start: Option<Mark>,
    /// See [`RunState`].
    pub wall_seconds: f64,
    /// See [`RunState`].
    pub production_wall_seconds: f64,
    /// See [`RunState`].
    pub checkpoint_seconds: Option<f64>,
    /// The engine's state but for its per-disk arrays.
    pub engine: &'a Checkpoint,
    /// See [`RunState`].
    pub observables: &'a Observables,
    /// See [`RunState`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<StoppedBy>,
    /// See [`RunState`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectoryMark>,
    /// See [`RunState`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub until_log: Option<UntilLogMark>,
}

/// The JSON header of a run checkpoint, checked to read back (a
/// non-finite number becomes `null` in JSON): `Err` says why it cannot be
/// stored. `state.engine` must have no disks (see [`RunStateRef`]).
pub fn encode_run_header(state: &RunStateRef<'_>) -> Result<Vec<u8>> {
    let bytes = serde_json::to_vec(state).map_err(|source| RunError::Json {
        what: "serialising the run state".into(),
        source,
    })?;
    serde_json::from_slice::<RunState>(&bytes).map_err(|source| RunError::Json {
        what: "the run state does not survive JSON (a non-finite number?)".into(),
        source,
    })?;
    Ok(bytes)
}

/// Writes a run checkpoint to `path` atomically, streamed: the `header`
/// from [`encode_run_header`], then the engine's disks and last-collision
/// times as binary records.
pub fn write_run(
    path: &Path,
    header: &[u8],
    disks: &[DiskState],
    last_collision: Option<&[f64]>,
) -> Result<()> {
    envelope::write_atomic_with(path, |f| {
        let w = BufWriter::with_capacity(1 << 20, f);
        ckfile::write(w, RUN_FORMAT, header, disks, last_collision)
    })
}

/// Reads and verifies a run checkpoint: the binary DIR/checkpoint.bin, or
/// the JSON DIR/checkpoint.json of earlier versions.
pub fn read_run(path: &Path) -> Result<RunState> {
    let label = path.display().to_string();
    match open(path)? {
        Opened::Binary(c) => {
            expect_tag(&c, &label, &[RUN_FORMAT])?;
            let mut state: RunState =
                serde_json::from_slice(&c.header).map_err(|e| unfit(&label, e))?;
            state.engine.disks = c.disks;
            state.engine.last_collision = c.last_collision;
            Ok(state)
        }
        Opened::Json(bytes) => decode(&bytes, &label, RUN_FORMAT),
    }
}

/// Checks that DIR/state.json can be written (every number survives JSON).
pub fn check_state(ck: &Checkpoint) -> Result<()> {
    let bad = |what: &str| RunError::Json {
        what: format!("the state does not survive JSON ({what})"),
        source: <serde_json::Error as serde::de::Error>::custom("a non-finite number"),
    };
    let head = serde_json::to_value(ck.head())?;
    serde_json::from_value::<Checkpoint>(head).map_err(|source| RunError::Json {
        what: "the state does not survive JSON (a non-finite number?)".into(),
        source,
    })?;
    let finite = |x: &f64| x.is_finite();
    if !ck
        .disks
        .iter()
        .all(|d| d.r.iter().chain(&d.v).chain([&d.t]).all(finite))
    {
        return Err(bad("a disk's position, velocity or time is not finite"));
    }
    if !ck.last_collision.iter().flatten().all(finite) {
        return Err(bad("a last-collision time is not finite"));
    }
    Ok(())
}

/// Writes DIR/state.json streamed into `file`: byte for byte the envelope
/// of `ck`'s canonical JSON, without building it. Check with
/// [`check_state`] first.
pub fn write_state(file: &mut File, ck: &Checkpoint) -> io::Result<()> {
    envelope::write_streamed(file, STATE_FORMAT, |w| canonical_state(ck, w))
}

/// One disk in canonical JSON: the keys in sorted order.
#[derive(Serialize)]
struct CanonicalDisk<'a> {
    cell: u32,
    image: i64,
    r: &'a [f64; 2],
    t: f64,
    v: &'a [f64; 2],
}

/// `ck`'s canonical JSON (what `to_value` then `to_string` give: compact,
/// keys sorted), written without the `Value` tree of its disks: the small
/// part as a `Value`, whose sorted keys give the order, the disks and
/// last-collision times one at a time where their keys fall.
fn canonical_state(ck: &Checkpoint, w: &mut dyn Write) -> io::Result<()> {
    let Value::Object(head) = serde_json::to_value(ck.head())? else {
        return Err(io::Error::other("a checkpoint is not a JSON object"));
    };
    w.write_all(b"{")?;
    for (i, (key, value)) in head.iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        serde_json::to_writer(&mut *w, key)?;
        w.write_all(b":")?;
        match (key.as_str(), &ck.last_collision) {
            ("disks", _) => {
                w.write_all(b"[")?;
                for (j, d) in ck.disks.iter().enumerate() {
                    if j > 0 {
                        w.write_all(b",")?;
                    }
                    let d = CanonicalDisk {
                        cell: d.cell,
                        image: d.image,
                        r: &d.r,
                        t: d.t,
                        v: &d.v,
                    };
                    serde_json::to_writer(&mut *w, &d)?;
                }
                w.write_all(b"]")?;
            }
            ("last_collision", Some(times)) => serde_json::to_writer(&mut *w, times)?,
            _ => serde_json::to_writer(&mut *w, value)?,
        }
    }
    w.write_all(b"}")
}

/// Reads a state file to start from: a state.json, or the engine state
/// inside a run's checkpoint (binary, or the JSON of earlier versions).
pub fn read_state(path: &Path, label: &str) -> Result<Checkpoint> {
    let shown = format!("{label} ({})", path.display());
    let opened = open(path).map_err(|e| input(format!("{label}: {e:#}")))?;
    let bytes = match opened {
        Opened::Binary(c) => {
            expect_tag(&c, &shown, &[RUN_FORMAT])?;
            #[derive(Deserialize)]
            struct EngineOnly {
                engine: Checkpoint,
            }
            let mut ck = serde_json::from_slice::<EngineOnly>(&c.header)
                .map_err(|e| unfit(&shown, e))?
                .engine;
            ck.disks = c.disks;
            ck.last_collision = c.last_collision;
            return Ok(ck);
        }
        Opened::Json(bytes) => bytes,
    };
    // A state.json in this program's canonical form (all it writes) reads
    // without a `Value` tree; anything else takes the general path, which
    // also names what is wrong.
    if let Some(ck) = envelope::decode_streamed(&bytes, STATE_FORMAT, canonical_state) {
        return Ok(ck);
    }
    let (format, mut payload) = decode_value(&bytes, &shown, &[STATE_FORMAT, RUN_FORMAT])?;
    if format == RUN_FORMAT {
        payload = payload
            .get_mut("engine")
            .map(Value::take)
            .unwrap_or_default();
    }
    serde_json::from_value(payload).map_err(|e| {
        input(format!(
            "{shown}: not an edisks state ({e}); refusing to use it"
        ))
    })
}

/// A file as found: binary (read and verified) or JSON (its bytes).
enum Opened {
    Binary(ckfile::Contents),
    Json(Vec<u8>),
}

/// Reads `path`, by its first bytes a binary checkpoint or JSON.
fn open(path: &Path) -> Result<Opened> {
    let label = path.display().to_string();
    let cannot = |e: io::Error| input(format!("cannot read {label}: {e}"));
    let file = File::open(path).map_err(cannot)?;
    let len = file.metadata().map_err(cannot)?.len();
    let mut r = BufReader::with_capacity(1 << 20, file);
    let mut bytes = Vec::with_capacity(ckfile::MAGIC.len());
    (&mut r)
        .take(ckfile::MAGIC.len() as u64)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.as_slice() == ckfile::MAGIC {
        let c = ckfile::read(io::Cursor::new(bytes).chain(r), len).map_err(|e| match e {
            FormatError::Io(e) => cannot(e),
            e => input(format!("{label}: {e}; refusing to use it")),
        })?;
        return Ok(Opened::Binary(c));
    }
    bytes.reserve(usize::try_from(len).unwrap_or(0));
    r.read_to_end(&mut bytes).map_err(cannot)?;
    Ok(Opened::Json(bytes))
}

fn expect_tag(c: &ckfile::Contents, label: &str, tags: &[&str]) -> Result<()> {
    if tags.contains(&c.tag.as_str()) {
        return Ok(());
    }
    Err(input(format!(
        "{label}: is a \"{}\" file, expected {}; refusing to use it",
        c.tag,
        tags.iter()
            .map(|t| format!("\"{t}\""))
            .collect::<Vec<_>>()
            .join(" or ")
    )))
}

fn unfit(label: &str, e: serde_json::Error) -> RunError {
    input(format!(
        "{label}: the checksum is right but the contents do not fit this program ({e}); refusing to use it"
    ))
}

/// Writes `bytes` to `path` atomically.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    envelope::write_atomic(path, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::envelope::encode;
    use edisks_engine::{Limits, Simulation};

    fn scene_path() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/elastic-box.toml")
    }

    /// A small box after some events, observed (so that the observables
    /// hold something), with the TC model if `tc`.
    fn system(tc: bool) -> (crate::LoadedScene, Box<dyn Simulation<Observables>>) {
        let mut sets: Vec<String> = ["box.n=60", "box.width=12.0", "box.height=12.0"]
            .map(String::from)
            .to_vec();
        if tc {
            sets.push("collisions.restitution=0.9".into());
            sets.push("collisions.tc=0.001".into());
        }
        let loaded = crate::load(&scene_path(), &sets).unwrap();
        let obs = Observables::new(&loaded.file().observables, &loaded.info()).unwrap();
        let mut sim = edisks_engine::build(loaded.resolved(), None, obs).unwrap();
        sim.start_observing(0.05);
        let limits = Limits {
            max_events: 3000,
            ..Limits::default()
        };
        sim.advance(limits).unwrap();
        (loaded, sim)
    }

    /// A fresh path: tests run in parallel, each call has its own name.
    fn temp(name: &str) -> std::path::PathBuf {
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("edisks-run-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(format!("{k}-{name}"))
    }

    #[test]
    fn streamed_state_json_is_byte_for_byte_the_old_encoding() {
        for tc in [false, true] {
            let (_, sim) = system(tc);
            let ck = sim.checkpoint();
            assert_eq!(ck.last_collision.is_some(), tc);
            check_state(&ck).unwrap();
            let path = temp(&format!("state-{tc}.json"));
            envelope::write_atomic_with(&path, |f| write_state(f, &ck)).unwrap();
            let streamed = std::fs::read(&path).unwrap();
            assert_eq!(streamed, encode(STATE_FORMAT, &ck).unwrap(), "tc = {tc}");
            // And reads back by the fast path, and by the general one.
            let fast = envelope::decode_streamed(&streamed, STATE_FORMAT, canonical_state);
            assert_eq!(fast.as_ref(), Some(&ck));
            assert_eq!(read_state(&path, "start.file").unwrap(), ck);
            std::fs::remove_file(&path).ok();
        }
    }

    #[test]
    fn a_corrupt_state_json_falls_back_and_is_refused_by_its_checksum() {
        let (_, sim) = system(false);
        let ck = sim.checkpoint();
        let path = temp("corrupt-state.json");
        envelope::write_atomic_with(&path, |f| write_state(f, &ck)).unwrap();
        let mut bytes = std::fs::read(&path).unwrap();
        let at = bytes.len() / 2
            + bytes[bytes.len() / 2..]
                .iter()
                .position(u8::is_ascii_digit)
                .unwrap();
        bytes[at] = if bytes[at] == b'1' { b'2' } else { b'1' };
        std::fs::write(&path, &bytes).unwrap();
        let e = read_state(&path, "start.file").unwrap_err();
        assert!(e.to_string().contains("checksum mismatch"), "{e}");
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn a_non_finite_disk_is_caught_before_the_state_is_written() {
        let (_, sim) = system(false);
        let mut ck = sim.checkpoint();
        ck.disks[7].v[1] = f64::INFINITY;
        assert!(check_state(&ck).is_err());
    }

    fn write_and_read(tc: bool) -> (RunState, RunState) {
        let (loaded, sim) = system(tc);
        let mut engine = sim.checkpoint();
        let disks = std::mem::take(&mut engine.disks);
        let last = engine.last_collision.take();
        let overrides = vec!["box.n=60".to_string()];
        let state = RunStateRef {
            program_version: "9.9.9",
            scene_path: "scenes/x.toml",
            overrides: &overrides,
            scene: loaded.file(),
            phase: Phase::Production,
            production_start: None,
            wall_seconds: 1.5,
            production_wall_seconds: 0.25,
            checkpoint_seconds: Some(300.0),
            engine: &engine,
            observables: sim.observer(),
            stopped_by: Some(StoppedBy::Accuracy),
            trajectory: Some(TrajectoryMark {
                frames: 3,
                bytes: 99,
            }),
            until_log: Some(UntilLogMark {
                checks: 4,
                bytes: 512,
            }),
        };
        let header = encode_run_header(&state).unwrap();
        let path = temp(&format!("checkpoint-{tc}.bin"));
        write_run(&path, &header, &disks, last.as_deref()).unwrap();
        let back = read_run(&path).unwrap();
        std::fs::remove_file(&path).ok();
        let mut expected: RunState = serde_json::from_slice(&header).unwrap();
        expected.engine = sim.checkpoint();
        (back, expected)
    }

    #[test]
    fn a_run_checkpoint_reads_back_whole() {
        for tc in [false, true] {
            let (back, expected) = write_and_read(tc);
            assert_eq!(back.engine, expected.engine, "tc = {tc}");
            // Field for field: RunStateRef wrote what RunState reads.
            assert_eq!(
                serde_json::to_value(&back).unwrap(),
                serde_json::to_value(&expected).unwrap()
            );
            assert_eq!(back.program_version, "9.9.9");
            assert_eq!(back.trajectory.map(|t| t.frames), Some(3));
            assert_eq!(back.until_log.map(|t| t.checks), Some(4));
            assert_eq!(back.stopped_by, Some(StoppedBy::Accuracy));
        }
    }

    #[test]
    fn ref_and_owned_run_states_have_the_same_fields() {
        let (back, _) = write_and_read(false);
        let owned = serde_json::to_value(&back).unwrap();
        let mut engine = back.engine.clone();
        engine.disks.clear();
        let by_ref = serde_json::to_value(RunStateRef {
            program_version: &back.program_version,
            scene_path: &back.scene_path,
            overrides: &back.overrides,
            scene: &back.scene,
            phase: back.phase,
            production_start: back.production_start,
            wall_seconds: back.wall_seconds,
            production_wall_seconds: back.production_wall_seconds,
            checkpoint_seconds: back.checkpoint_seconds,
            engine: &engine,
            observables: &back.observables,
            stopped_by: back.stopped_by,
            trajectory: back.trajectory,
            until_log: back.until_log,
        })
        .unwrap();
        let keys = |v: &Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        assert_eq!(keys(&owned), keys(&by_ref));
    }

    #[test]
    fn an_old_json_checkpoint_is_still_read() {
        let (back, _) = write_and_read(true);
        // What earlier versions wrote: the JSON envelope of the whole state.
        let path = temp("checkpoint.json");
        write(&path, &encode(RUN_FORMAT, &back).unwrap()).unwrap();
        let old = read_run(&path).unwrap();
        assert_eq!(old.engine, back.engine);
        assert_eq!(
            serde_json::to_value(&old).unwrap(),
            serde_json::to_value(&back).unwrap()
        );
        // And a state can start from either kind of checkpoint.
        assert_eq!(read_state(&path, "start.file").unwrap(), back.engine);
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn a_state_file_is_not_a_run_checkpoint() {
        let (_, sim) = system(false);
        let path = temp("not-a-run.bin");
        let header = br#"{"engine": 1}"#;
        write_run(&path, header, &sim.checkpoint().disks, None).unwrap();
        // Right framing, wrong contents: named as such.
        let e = read_run(&path).unwrap_err();
        assert!(e.to_string().contains("do not fit this program"), "{e}");
        assert!(e.is_input());
        std::fs::remove_file(&path).ok();
    }

    /// The regression of issue #19: at 1e6 disks the checkpoint and the
    /// state were built in memory (a `Value` tree and a string, ~1.3 kB
    /// per disk). Now every write is a small piece.
    #[test]
    fn checkpoint_and_state_of_many_disks_are_streamed_not_built_in_memory() {
        struct Largest(usize, usize);
        impl Write for Largest {
            fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
                self.0 = self.0.max(buf.len());
                self.1 += buf.len();
                Ok(buf.len())
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let (_, sim) = system(false);
        let one = sim.checkpoint();
        let mut ck = one.clone();
        ck.disks = one.disks.iter().cycle().take(200_000).copied().collect();
        let mut w = Largest(0, 0);
        ckfile::write(&mut w, RUN_FORMAT, b"{}", &ck.disks, None).unwrap();
        assert!(w.1 > 200_000 * ckfile::DISK_BYTES);
        assert!(w.0 <= 1 << 16, "a write of {} bytes", w.0);
        let mut w = Largest(0, 0);
        canonical_state(&ck, &mut w).unwrap();
        assert!(w.1 > 200_000 * 60);
        assert!(w.0 <= 1 << 10, "a write of {} bytes", w.0);
    }
}

//! Helpers of the cli tests: run the real binary in a scratch folder.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// A small inelastic column: 30 disks, a run of well under a second.
pub const SMALL: &str = "\
[box]
width = 10
layers = 3

[gravity]
lambda = 25

[collisions]
restitution = 0.9

[run]
seed = 7
relax_collisions_per_particle = 20
production_collisions_per_particle = 200
sample_interval = 2.0
";

/// A fresh, empty scratch folder for one test, under cargo's target
/// directory and named without the process id: each run replaces the last
/// run's folder (kept for a look after a failure), so repeated runs do not
/// pile up in /tmp (they did: 2.9 GB on the development machine).
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("edisks-cli-tests")
        .join(format!("{}-{name}", env!("CARGO_CRATE_NAME")));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a scene file and returns its path.
pub fn write_scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The edisks command, with a clean environment for comparable stderr.
pub fn edisks(cwd: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_edisks"));
    c.current_dir(cwd)
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .stdin(Stdio::null());
    c
}

/// Runs `edisks run ARGS...` in `cwd` and waits.
pub fn run(cwd: &Path, args: &[&str]) -> Output {
    edisks(cwd)
        .arg("run")
        .args(args)
        .output()
        .expect("edisks runs")
}

/// Asserts success and returns stdout.
pub fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "edisks failed: {:?}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// stderr as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Starts `edisks run ARGS...` in the background.
pub fn spawn(cwd: &Path, args: &[&str]) -> Child {
    edisks(cwd)
        .arg("run")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("edisks starts")
}

/// Sends `signal` (e.g. "INT", "KILL") to `child` with kill(1).
pub fn send_signal(child: &Child, signal: &str) {
    let st = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill runs");
    assert!(st.success(), "kill -{signal} failed");
}

/// Waits until `cond` holds (or panics after 60 s).
pub fn wait_for(what: &str, mut cond: impl FnMut() -> bool) {
    let t0 = Instant::now();
    while !cond() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The phase recorded in DIR/checkpoint.bin, if it is readable now.
pub fn checkpoint_phase(dir: &Path) -> Option<String> {
    let state = edisks_run::run_file::read_run(&dir.join("checkpoint.bin")).ok()?;
    Some(state.phase.name().to_string())
}

/// Waits for the run `child` writing into `out` to checkpoint in
/// production, then SIGKILLs it and checks the kill, not its end, stopped it.
pub fn kill_in_production(child: Child, out: &Path) {
    kill_when(child, "a production checkpoint", || {
        checkpoint_phase(out).as_deref() == Some("production")
    });
}

/// Waits for `ready` (named `what`), then SIGKILLs `child` and checks the
/// kill, not its end, stopped it.
pub fn kill_when(mut child: Child, what: &str, ready: impl FnMut() -> bool) {
    use std::os::unix::process::ExitStatusExt;
    wait_for(what, ready);
    send_signal(&child, "KILL");
    let status = child.wait().unwrap();
    assert_eq!(
        status.signal(),
        Some(9),
        "the run ended before the kill: {status:?}"
    );
}

/// Replaces DIR/checkpoint.bin by the DIR/checkpoint.json an earlier
/// version would have written for the same state.
pub fn make_legacy_checkpoint(dir: &Path) {
    let bin = dir.join("checkpoint.bin");
    let state = edisks_run::run_file::read_run(&bin).unwrap();
    let json = edisks_run::envelope::encode(edisks_run::run_file::RUN_FORMAT, &state).unwrap();
    std::fs::write(dir.join("checkpoint.json"), json).unwrap();
    std::fs::remove_file(bin).unwrap();
}

/// summary.json parsed.
pub fn summary(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json exists");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// summary.json without the wall-clock fields (which differ between runs).
pub fn summary_without_wall_time(dir: &Path) -> Value {
    let mut s = summary(dir);
    let o = s.as_object_mut().unwrap();
    o.remove("wall_seconds");
    o.remove("collisions_per_second");
    o["total"].as_object_mut().unwrap().remove("wall_seconds");
    o["production"]
        .as_object_mut()
        .unwrap()
        .remove("wall_seconds");
    s
}

/// Asserts that two finished runs gave the same results: every result file
/// byte for byte, summary.json but for wall-clock times.
pub fn assert_same_results(a: &Path, b: &Path) {
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(a), names(b), "the two runs wrote different files");
    for name in names(a) {
        if ["summary.json", "checkpoint.bin", "checkpoint.json"].contains(&name.as_str()) {
            continue;
        }
        let (x, y) = (
            std::fs::read(a.join(&name)).unwrap(),
            std::fs::read(b.join(&name)).unwrap(),
        );
        assert!(
            x == y,
            "{name} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    assert_eq!(summary_without_wall_time(a), summary_without_wall_time(b));
}

/// The 1-based line of the first line of `text` containing `needle`.
pub fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{needle:?} not in the scene"))
        + 1
}

/// 64-bit FNV-1a, to re-seal an edited checkpoint or state file.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Rewrites an envelope file after `edit` changed its payload, with a
/// valid checksum (to test what the engine says about the contents).
pub fn reseal(path: &Path, edit: impl FnOnce(&mut Value)) {
    let mut doc: Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    edit(&mut doc["payload"]);
    let canonical = serde_json::to_string(&doc["payload"]).unwrap();
    doc["checksum"] = Value::String(format!("fnv1a64:{:016x}", fnv1a64(canonical.as_bytes())));
    std::fs::write(path, serde_json::to_vec(&doc).unwrap()).unwrap();
}

/// The shipped scenes folder.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

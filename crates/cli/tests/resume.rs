//! Interrupted runs continue bit for bit: after SIGINT (clean stop) and
//! after SIGKILL (from the last periodic checkpoint).

mod common;

use std::path::Path;

use common::*;

/// Long enough to be interrupted in either phase: a relaxation over several
/// chunks of events, then a production over many more. With a strided
/// correlation, whose sample counter a checkpoint must keep (whether a
/// kill lands off the stride depends on timing here; the observables'
/// round-trip test checks the counter deterministically).
fn long_scene() -> String {
    SMALL
        .replace(
            "relax_collisions_per_particle = 20",
            "relax_collisions_per_particle = 1000",
        )
        .replace(
            "production_collisions_per_particle = 200",
            "production_collisions_per_particle = 2000",
        )
        .replace("sample_interval = 2.0", "sample_interval = 5.0")
        + "\n[observables.velocity_correlation]\nenabled = true\nstride = 3\n"
}

fn reference(dir: &Path, scene: &Path) {
    ok(&run(
        dir,
        &[scene.to_str().unwrap(), "--out", "reference", "-q"],
    ));
}

#[test]
fn resume_after_sigint_in_relaxation_is_bit_identical() {
    let dir = scratch("sigint");
    let scene = write_scene(&dir, "long.toml", &long_scene());
    reference(&dir, &scene);
    let out = dir.join("interrupted");
    let child = spawn(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--out",
            "interrupted",
            "--checkpoint-seconds",
            "0",
        ],
    );
    // The first checkpoint proves the run is under way (in relaxation).
    wait_for("the first checkpoint", || checkpoint_phase(&out).is_some());
    send_signal(&child, "INT");
    let result = child.wait_with_output().unwrap();
    assert_eq!(
        result.status.code(),
        Some(130),
        "stderr: {}",
        stderr(&result)
    );
    assert!(result.stdout.is_empty());
    assert!(stderr(&result).contains("--resume"), "{}", stderr(&result));
    let s = summary(&out);
    assert_eq!(s["complete"], false);
    // Only the checkpoint and the marked summary: nothing that looks done.
    assert!(!out.join("state.json").exists() && !out.join("final.xyz").exists());
    let phase = checkpoint_phase(&out).unwrap();
    assert_eq!(
        phase, "relax",
        "interrupted too late to test a relaxation restart"
    );
    // A fresh run into the folder would destroy the unfinished one.
    let again = run(
        &dir,
        &[scene.to_str().unwrap(), "--out", "interrupted", "-q"],
    );
    assert_eq!(again.status.code(), Some(2), "{}", stderr(&again));
    assert!(stderr(&again).contains("unfinished run"));
    ok(&run(&dir, &["--resume", "interrupted", "-q"]));
    assert_same_results(&dir.join("reference"), &out);
}

#[test]
fn resume_after_sigkill_in_production_is_bit_identical() {
    let dir = scratch("sigkill");
    let scene = write_scene(&dir, "long.toml", &long_scene());
    reference(&dir, &scene);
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
    assert!(!out.join("summary.json").exists());
    // Resume twice over (interrupting the continuation too).
    let before = std::fs::read(out.join("checkpoint.bin")).unwrap();
    let child = spawn(
        &dir,
        &["--resume", "killed", "--checkpoint-seconds", "0", "-q"],
    );
    // A new checkpoint shows the continuation is running (and handling signals).
    wait_for("a checkpoint of the continuation", || {
        std::fs::read(out.join("checkpoint.bin")).is_ok_and(|b| b != before)
    });
    send_signal(&child, "INT");
    let r = child.wait_with_output().unwrap();
    assert!(
        matches!(r.status.code(), Some(130) | Some(0)),
        "{:?} {}",
        r.status,
        stderr(&r)
    );
    if r.status.code() == Some(130) {
        ok(&run(&dir, &["--resume", "killed", "-q"]));
    }
    assert_same_results(&dir.join("reference"), &out);
    // Resuming a finished run rewrites the same results.
    ok(&run(&dir, &["--resume", "killed", "-q"]));
    assert_same_results(&dir.join("reference"), &out);
}

#[test]
fn a_second_run_into_a_folder_in_use_is_refused() {
    let dir = scratch("in-use");
    let scene = write_scene(&dir, "long.toml", &long_scene());
    let out = dir.join("busy");
    let child = spawn(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--out",
            "busy",
            "--checkpoint-seconds",
            "0",
            "-q",
        ],
    );
    wait_for("the first checkpoint", || checkpoint_phase(&out).is_some());
    // A scheduler's re-queued copy of the same line, while the first runs.
    let again = run(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--out",
            "busy",
            "--idempotent",
            "-q",
        ],
    );
    send_signal(&child, "INT");
    child.wait_with_output().unwrap();
    assert_eq!(again.status.code(), Some(2), "{}", stderr(&again));
    assert!(
        stderr(&again).contains("another edisks run is writing into this folder"),
        "{}",
        stderr(&again)
    );
}

/// A file that cannot grow (a full disk, a quota, `ulimit -f`): the run
/// stops with the error named and exit 1, its last checkpoint intact, and
/// once there is room it resumes to the uninterrupted run's results.
#[test]
fn a_write_past_the_file_size_limit_stops_cleanly_and_resumes() {
    let dir = scratch("file-limit");
    let text = SMALL.replace(
        "production_collisions_per_particle = 200",
        "production_collisions_per_particle = 1000",
    ) + "\n[output.trajectory]\ninterval = 3.0\n";
    let scene = write_scene(&dir, "grow.toml", &text);
    ok(&run(
        &dir,
        &[scene.to_str().unwrap(), "--out", "reference", "-q"],
    ));
    // 400 blocks of 512 bytes: the checkpoint fits, the trajectory outgrows it.
    let bin = env!("CARGO_BIN_EXE_edisks");
    let limited = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -f 400; exec {bin} run {} --out limited -q --checkpoint-seconds 0",
            scene.display()
        ))
        .current_dir(&dir)
        .env_remove("RUST_BACKTRACE")
        .output()
        .unwrap();
    let e = stderr(&limited);
    assert_eq!(limited.status.code(), Some(1), "{:?} {e}", limited.status);
    assert!(
        e.contains("writing limited/trajectory.xyz: File too large"),
        "{e}"
    );
    assert!(
        checkpoint_phase(&dir.join("limited")).is_some(),
        "the checkpoint is unreadable"
    );
    ok(&run(&dir, &["--resume", "limited", "-q"]));
    assert_same_results(&dir.join("reference"), &dir.join("limited"));
}

/// A run interrupted by an earlier version left DIR/checkpoint.json (the
/// JSON envelope): it resumes, bit for bit, and its checkpoint is then
/// checkpoint.bin alone.
#[test]
fn an_old_json_checkpoint_resumes_bit_identically() {
    let dir = scratch("legacy");
    let scene = write_scene(&dir, "long.toml", &long_scene());
    reference(&dir, &scene);
    let out = dir.join("old");
    let child = spawn(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--out",
            "old",
            "--checkpoint-seconds",
            "0",
            "-q",
        ],
    );
    wait_for("the first checkpoint", || checkpoint_phase(&out).is_some());
    send_signal(&child, "INT");
    let r = child.wait_with_output().unwrap();
    assert_eq!(r.status.code(), Some(130), "{}", stderr(&r));
    make_legacy_checkpoint(&out);
    ok(&run(&dir, &["--resume", "old", "-q"]));
    assert!(!out.join("checkpoint.json").exists());
    assert!(out.join("checkpoint.bin").is_file());
    assert_same_results(&dir.join("reference"), &out);
}

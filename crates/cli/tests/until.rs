//! `run.until`: the paper's scene, shrunk, stops by accuracy before its
//! maximum length, records why, and an interrupted run continued from its
//! checkpoint stops at the same event with the same results.

mod common;

use std::path::{Path, PathBuf};

use common::*;
use serde_json::Value;

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// scenes/ihshg.toml at N = 80 (N_w = 20, N_h = 4), Lambda = 250, with a
/// maximum of 20000 collisions per particle that a loose target never
/// reaches (about 2000 here: a few seconds in a test build).
const SETS: [&str; 6] = [
    "box.width=20",
    "box.layers=4",
    "run.relax_collisions_per_particle=100",
    "run.production_collisions_per_particle=20000",
    "run.until={ a_max = 0.015, mu = { rel = 0.01, abs = 1e-3 } }",
    "run.until_min_collisions_per_particle=200",
];

fn args<'a>(scene: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![scene, "--out", out];
    for s in SETS {
        v.push("--set");
        v.push(s);
    }
    v.extend_from_slice(extra);
    v
}

fn until(s: &Value) -> &Value {
    &s["until"]
}

#[test]
fn a_loose_target_stops_by_accuracy_and_resumes_to_the_same_stop() {
    let dir = scratch("until-accuracy");
    let scene = scenes_dir().join("ihshg.toml");
    let scene = scene.to_str().unwrap();
    let line = ok(&run(&dir, &args(scene, "reference", &["-q"])));
    assert!(line.contains("(stopped by accuracy)"), "{line}");
    let s = summary(&dir.join("reference"));
    let u = until(&s);
    assert_eq!(u["stopped_by"], "accuracy", "{u}");
    let cpp = s["collisions_per_particle"].as_f64().unwrap();
    assert!(
        (200.0..20000.0).contains(&cpp),
        "stopped at {cpp} collisions per particle"
    );
    for name in ["a_max", "mu"] {
        let e = &u["estimates"][name];
        let (value, error, target) = (
            e["value"].as_f64().unwrap(),
            e["error"].as_f64().unwrap(),
            e["target"].as_f64().unwrap(),
        );
        assert!(e["met"] == true && e["plateau"] == true, "{name}: {e}");
        // A plateau is read from at least 32 blocks (STOP_MIN_BLOCKS).
        assert_eq!(e["plateau_check"], "reached", "{name}: {e}");
        assert!(e["blocks"].as_u64().unwrap() >= 32, "{name}: {e}");
        assert!(e["block_size"].as_u64().unwrap() >= 1, "{name}: {e}");
        assert!(error > 0.0 && error <= target, "{name}: {e}");
        // The verdict is on the very estimate the summary reports.
        let reported = match name {
            "mu" => (s["mu"].as_f64(), s["errors"]["mu"].as_f64()),
            _ => (
                s["estimates"][name]["value"].as_f64(),
                s["estimates"][name]["error"].as_f64(),
            ),
        };
        assert_eq!(reported, (Some(value), Some(error)), "{name}");
        // The summary's own check of that error is the verdict's.
        let c = &s["error_checks"][name];
        for key in ["plateau_check", "block_size", "blocks"] {
            assert_eq!(c[key], e[key], "{name}: {key}");
        }
    }
    // a_max: relative only; mu: the looser of 1% and 1e-3.
    let a = &u["estimates"]["a_max"];
    assert_eq!(
        a["target"].as_f64().unwrap(),
        0.015 * a["value"].as_f64().unwrap()
    );
    let m = &u["estimates"]["mu"];
    assert_eq!(
        m["target"].as_f64().unwrap(),
        (0.01 * m["value"].as_f64().unwrap()).max(1e-3)
    );

    // until.csv: every check, each estimate as the rule judged it; the run
    // stopped at the first check past the minimum where all were met, and
    // the last check is the summary's verdict.
    let log = std::fs::read_to_string(dir.join("reference/until.csv")).unwrap();
    let mut lines = log.lines();
    assert_eq!(
        lines.next(),
        Some(
            "collisions,collisions_per_particle,time,name,value,error,target,plateau_check,block_size,blocks,met"
        )
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let checks: Vec<&[Vec<&str>]> = rows.chunks(2).collect();
    assert!(checks.len() >= 2, "{} checks", checks.len());
    let n = 80.0;
    for (k, check) in checks.iter().enumerate() {
        assert_eq!((check[0][3], check[1][3]), ("a_max", "mu"), "check {k}");
        assert_eq!(check[0][0], check[1][0], "check {k}");
        let cpp = check[0][0].parse::<f64>().unwrap() / n;
        let all_met = check.iter().all(|r| r[10] == "1");
        let last = k + 1 == checks.len();
        assert_eq!(
            all_met && cpp >= 200.0,
            last,
            "check {k} at {cpp} cpp: {check:?}"
        );
    }
    let final_check = checks.last().unwrap();
    assert_eq!(
        final_check[0][0].parse::<f64>().unwrap() / n,
        s["collisions_per_particle"].as_f64().unwrap()
    );
    for r in final_check.iter() {
        let e = &u["estimates"][r[3]];
        assert_eq!(r[4].parse::<f64>().ok(), e["value"].as_f64(), "{r:?}");
        assert_eq!(r[5].parse::<f64>().ok(), e["error"].as_f64(), "{r:?}");
        assert_eq!(r[6].parse::<f64>().ok(), e["target"].as_f64(), "{r:?}");
        assert_eq!(r[7], e["plateau_check"], "{r:?}");
        assert_eq!(r[9].parse::<u64>().ok(), e["blocks"].as_u64(), "{r:?}");
    }
    assert!(
        s["files"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "until.csv")
    );

    // Killed in production, continued: the same stop, the same results
    // (until.csv among them, byte for byte).
    let out = dir.join("killed");
    let child = spawn(
        &dir,
        &args(scene, "killed", &["--checkpoint-seconds", "0", "-q"]),
    );
    kill_in_production(child, &out);
    let line = ok(&run(&dir, &["--resume", "killed", "-q"]));
    assert!(line.contains("(stopped by accuracy)"), "{line}");
    assert_same_results(&dir.join("reference"), &out);
}

#[test]
fn a_resume_whose_until_log_is_gone_starts_a_new_one_that_ends_as_the_reference() {
    let dir = scratch("until-log-gone");
    let scene = scenes_dir().join("ihshg.toml");
    let scene = scene.to_str().unwrap();
    ok(&run(&dir, &args(scene, "reference", &["-q"])));
    let out = dir.join("killed");
    let child = spawn(
        &dir,
        &args(scene, "killed", &["--checkpoint-seconds", "0", "-q"]),
    );
    kill_in_production(child, &out);
    std::fs::remove_file(out.join("until.csv")).unwrap();
    let line = ok(&run(&dir, &["--resume", "killed", "-q"]));
    assert!(line.contains("(stopped by accuracy)"), "{line}");
    // The log (a diagnostic) starts again at the resume: a header, then the
    // reference's checks from there on, the same bytes.
    let (reference, rows) = new_log_rows(&dir.join("reference"), &out);
    assert!(reference.ends_with(&rows), "{rows}");
    assert_eq!(
        summary_without_wall_time(&dir.join("reference")),
        summary_without_wall_time(&out)
    );
}

#[test]
fn a_checkpoint_from_before_the_until_log_resumes_with_a_new_log() {
    let dir = scratch("until-log-old-checkpoint");
    let scene = scenes_dir().join("ihshg.toml");
    let scene = scene.to_str().unwrap();
    ok(&run(&dir, &args(scene, "reference", &["-q"])));
    let out = dir.join("killed");
    let child = spawn(
        &dir,
        &args(scene, "killed", &["--checkpoint-seconds", "0", "-q"]),
    );
    // Killed once a check is logged, so that the log on disk holds rows
    // an old checkpoint knows nothing of.
    let checkpoint = out.join("checkpoint.bin");
    kill_when(child, "a checkpoint after the first check", || {
        edisks_run::run_file::read_run(&checkpoint)
            .ok()
            .and_then(|s| s.until_log)
            .is_some_and(|m| m.checks >= 1)
    });
    // What a checkpoint of an earlier version holds: everything but the
    // log's mark; and a row past the mark, which a resume that appended
    // to the old log would keep.
    let mark = forget_until_log_mark(&checkpoint);
    let mut log = std::fs::OpenOptions::new()
        .append(true)
        .open(out.join("until.csv"))
        .unwrap();
    std::io::Write::write_all(&mut log, b"not,a,check\n").unwrap();
    drop(log);
    let line = ok(&run(&dir, &["--resume", "killed", "-q"]));
    assert!(line.contains("(stopped by accuracy)"), "{line}");
    // A new log: the header, then the reference's checks after the mark.
    let (reference, rows) = new_log_rows(&dir.join("reference"), &out);
    assert_eq!(rows, &reference[mark.bytes as usize..]);
    assert_eq!(
        summary_without_wall_time(&dir.join("reference")),
        summary_without_wall_time(&out)
    );
}

/// The until.csv of `reference` and the rows of the new log `out` started
/// (after its header, which must be the reference's; at least one row).
fn new_log_rows(reference: &Path, out: &Path) -> (String, String) {
    let reference = std::fs::read_to_string(reference.join("until.csv")).unwrap();
    let resumed = std::fs::read_to_string(out.join("until.csv")).unwrap();
    let (head, rows) = resumed.split_once('\n').unwrap();
    assert!(reference.starts_with(&format!("{head}\n")), "{head}");
    assert!(!rows.is_empty(), "{resumed}");
    (reference, rows.to_string())
}

/// Rewrites the run checkpoint at `path` without its `until_log` mark
/// and returns the mark.
fn forget_until_log_mark(path: &Path) -> edisks_run::until_log::UntilLogMark {
    use edisks_run::run_file::{RunStateRef, encode_run_header, read_run, write_run};
    let mut state = read_run(path).unwrap();
    let mark = state.until_log.take().expect("the checkpoint has a mark");
    let disks = std::mem::take(&mut state.engine.disks);
    let last_collision = state.engine.last_collision.take();
    let header = encode_run_header(&RunStateRef {
        program_version: &state.program_version,
        scene_path: &state.scene_path,
        overrides: &state.overrides,
        scene: &state.scene,
        phase: state.phase,
        production_start: state.production_start,
        wall_seconds: state.wall_seconds,
        production_wall_seconds: state.production_wall_seconds,
        checkpoint_seconds: state.checkpoint_seconds,
        engine: &state.engine,
        observables: &state.observables,
        stopped_by: state.stopped_by,
        trajectory: state.trajectory,
        until_log: None,
    })
    .unwrap();
    write_run(path, &header, &disks, last_collision.as_deref()).unwrap();
    mark
}

#[test]
fn a_target_out_of_reach_stops_at_the_maximum_length() {
    let dir = scratch("until-length");
    let scene = scenes_dir().join("ihshg.toml");
    let line = ok(&run(
        &dir,
        &args(
            scene.to_str().unwrap(),
            "short",
            &[
                "-q",
                "--set",
                "run.production_collisions_per_particle=300",
                "--set",
                "run.until={ a_max = 1e-6 }",
            ],
        ),
    ));
    assert!(line.contains("(stopped by length)"), "{line}");
    let s = summary(&dir.join("short"));
    assert_eq!(until(&s)["stopped_by"], "length");
    assert!((s["collisions_per_particle"].as_f64().unwrap() - 300.0).abs() < 0.05);
    let a = &until(&s)["estimates"]["a_max"];
    assert_eq!(a["met"], false, "{a}");
    assert!(a["error"].as_f64().unwrap() > a["target"].as_f64().unwrap());
}

#[test]
fn without_until_the_summary_has_no_until_key() {
    let dir = scratch("until-absent");
    let scene = write_scene(&dir, "small.toml", SMALL);
    ok(&run(
        &dir,
        &[scene.to_str().unwrap(), "--out", "plain", "-q"],
    ));
    let s = summary(&dir.join("plain"));
    assert!(s.get("until").is_none(), "{}", s["until"]);
    let text = std::fs::read_to_string(dir.join("plain/summary.json")).unwrap();
    // Nor in the scene it records (run.until and its minimum lengths).
    assert!(!text.contains("\"until"), "{text}");
}

#[test]
fn an_unknown_estimate_is_refused_with_its_key() {
    let dir = scratch("until-bad");
    let scene = write_scene(&dir, "small.toml", SMALL);
    let r = run(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--out",
            "bad",
            "--set",
            "run.until={ f_hfmax = 0.02 }",
        ],
    );
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let e = stderr(&r);
    assert!(
        e.contains("(--set run.until={ f_hfmax = 0.02 }): run.until.f_hfmax: not an estimate"),
        "{e}"
    );
    assert!(e.contains("flatness_max"), "{e}");
    assert!(!dir.join("bad").exists());
}

#[test]
fn a_sweep_takes_until_in_its_set_list() {
    let dir = scratch("until-sweep");
    let base = scenes_dir().join("sweeps/paper-base.toml");
    let sweep = |until: &str| {
        format!(
            "[sweep]\nscene = {:?}\nparam = \"gravity.g\"\nvalues = [0.004, 0.0015]\n\
             set = [\"box.width=20\", \"box.layers=3\", {until:?}]\n",
            base.to_str().unwrap()
        )
    };
    let good = write_scene(&dir, "good.toml", &sweep("run.until={ a_max = 0.05 }"));
    let r = edisks(&dir)
        .args([
            "sweep",
            good.to_str().unwrap(),
            "--out",
            "good",
            "--dry-run",
            "-q",
        ])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    let manifest = std::fs::read_to_string(dir.join("good/manifest.json")).unwrap();
    assert!(
        manifest.contains("run.until={ a_max = 0.05 }"),
        "{manifest}"
    );
    let bad = write_scene(&dir, "bad.toml", &sweep("run.until={ a_max = -1 }"));
    let r = edisks(&dir)
        .args([
            "sweep",
            bad.to_str().unwrap(),
            "--out",
            "bad",
            "--dry-run",
            "-q",
        ])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(
        stderr(&r).contains("run.until.a_max = -1 is out of range"),
        "{}",
        stderr(&r)
    );
}

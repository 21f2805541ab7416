//! `edisks sweep`, `report` and `plot` end to end on the shipped reduced
//! sweep (scenes/sweeps/smoke.toml): the manifest and commands.txt, an
//! interrupted sweep (SIGINT, then SIGKILL) that resumes without redoing a
//! finished point, replicas merged into sweep.csv, figures and the report.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::SystemTime;

use common::*;
use serde_json::Value;

fn smoke() -> PathBuf {
    scenes_dir().join("sweeps/smoke.toml")
}

fn edisks_cmd(cwd: &Path, args: &[&str]) -> Command {
    let mut c = edisks(cwd);
    c.args(args);
    c
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap()
}

fn done_points(dir: &Path) -> Vec<String> {
    manifest(dir)["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| {
            let s = std::fs::read(dir.join(p["dir"].as_str().unwrap()).join("summary.json"))
                .ok()
                .and_then(|b| serde_json::from_slice::<Value>(&b).ok());
            s.is_some_and(|s| s["complete"] == true)
        })
        .map(|p| p["dir"].as_str().unwrap().to_string())
        .collect()
}

/// (mtime, bytes) of every finished point's summary.json.
fn fingerprints(dir: &Path) -> BTreeMap<String, (SystemTime, Vec<u8>)> {
    done_points(dir)
        .into_iter()
        .map(|p| {
            let f = dir.join(&p).join("summary.json");
            let m = std::fs::metadata(&f).unwrap().modified().unwrap();
            (p, (m, std::fs::read(&f).unwrap()))
        })
        .collect()
}

fn sweep_args<'a>(out: &'a str, smoke: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        smoke,
        "--out",
        out,
        "--jobs",
        "2",
        "--replicas",
        "2",
    ]
}

#[test]
fn sweep_interrupt_resume_report_plot() {
    let dir = scratch("sweep");
    let smoke = smoke();
    let smoke = smoke.to_str().unwrap();
    let out = dir.join("sw");

    // Dry run: the plan only.
    let dry = edisks_cmd(
        &dir,
        &[
            "sweep",
            smoke,
            "--out",
            "dry",
            "--replicas",
            "2",
            "--dry-run",
            "-q",
        ],
    )
    .output()
    .unwrap();
    ok(&dry);
    let m = manifest(&dir.join("dry"));
    let points = m["points"].as_array().unwrap();
    assert_eq!(points.len(), 6, "3 values x 2 replicas");
    let mut seeds: Vec<u64> = points.iter().map(|p| p["seed"].as_u64().unwrap()).collect();
    seeds.sort();
    seeds.dedup();
    assert_eq!(seeds.len(), 6, "every point has its own seed");
    for p in points {
        assert_eq!(p["status"], "pending");
        let o: Vec<&str> = p["overrides"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert!(o.contains(&format!("run.seed={}", p["seed"]).as_str()));
        assert!(o.iter().any(|s| s.starts_with("gravity.g=")));
    }
    let commands = std::fs::read_to_string(dir.join("dry/commands.txt")).unwrap();
    let lines: Vec<&str> = commands.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(lines.len(), 6);
    for (l, p) in lines.iter().zip(points) {
        assert!(l.starts_with("edisks run "), "{l}");
        assert!(
            l.contains(&format!("--out dry/{}", p["dir"].as_str().unwrap())),
            "{l}"
        );
        assert!(l.contains(&format!("run.seed={}", p["seed"])), "{l}");
    }

    // Interrupt the sweep with SIGINT once a point is done and another has
    // a checkpoint.
    let out_s = out.to_str().unwrap();
    let child = edisks_cmd(&dir, &sweep_args(out_s, smoke))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for("a finished point", || {
        out.join("manifest.json").exists() && !done_points(&out).is_empty()
    });
    send_signal(&child, "INT");
    let res = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&res.stderr);
    let first = fingerprints(&out);
    assert!(!first.is_empty());
    if first.len() < 6 {
        assert_eq!(res.status.code(), Some(130), "{err}");
        assert!(err.contains("resume"), "{err}");
    }
    let statuses: Vec<String> = manifest(&out)["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["status"].as_str().unwrap().to_string())
        .collect();
    assert!(statuses.iter().all(|s| s != "running"), "{statuses:?}");

    // Run again and SIGKILL it: its children live on; the next sweep stops
    // them and resumes from their checkpoints.
    let child = edisks_cmd(&dir, &sweep_args(out_s, smoke))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    send_signal(&child, "KILL");
    let mut child = child;
    child.wait().unwrap();

    // Finish.
    let res = edisks_cmd(&dir, &sweep_args(out_s, smoke))
        .output()
        .unwrap();
    ok(&res);
    let last = fingerprints(&out);
    assert_eq!(last.len(), 6, "every point finished");
    for (p, fp) in &first {
        assert!(last[p] == *fp, "{p} was redone");
    }
    for p in manifest(&out)["points"].as_array().unwrap() {
        assert_eq!(p["status"], "done");
        assert!(
            !out.join(p["dir"].as_str().unwrap())
                .join("sweep.pid")
                .exists()
        );
    }
    // Nothing left to do: a fourth run is a no-op.
    let again = edisks_cmd(&dir, &sweep_args(out_s, smoke))
        .output()
        .unwrap();
    ok(&again);
    assert!(String::from_utf8_lossy(&again.stderr).contains("6 done, 0 to run"));
    assert_eq!(fingerprints(&out), last);

    // Report: sweep.csv with replicas merged.
    let rep = edisks_cmd(
        &dir,
        &[
            "report",
            out_s,
            "--markdown",
            "sw/report.md",
            "--figures",
            "sw/figs",
        ],
    )
    .output()
    .unwrap();
    ok(&rep);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut rows = csv.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = rows.map(|r| r.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    for key in [
        "gravity.g",
        "lambda",
        "phase",
        "replicas",
        "a_max",
        "a_max_err",
        "mu",
        "collision_rate",
        "flatness_max",
        "h_fmax",
        "fit_fixed_p",
        "floor_hit_rate",
    ] {
        assert!(header.contains(&key), "{key} not in {header:?}");
    }
    let col = |k: &str| header.iter().position(|h| *h == k).unwrap();
    // Lambda = 1/g, sorted; the merged a_max is the mean of the replicas
    // and its error the larger of sqrt(e0^2 + e1^2)/2 and |x0 - x1|/2.
    let lambdas: Vec<f64> = rows
        .iter()
        .map(|r| r[col("lambda")].parse().unwrap())
        .collect();
    assert!((lambdas[0] - 25.0).abs() < 1e-9 && (lambdas[1] - 250.0).abs() < 1e-9);
    let m = manifest(&out);
    for (row, g) in rows.iter().zip(["0.04", "0.004", "0.0015"]) {
        let summaries: Vec<serde_json::Value> = m["points"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["dir"].as_str().unwrap().contains(&format!("-g{g}-")))
            .map(|p| summary(&out.join(p["dir"].as_str().unwrap())))
            .collect();
        let reps: Vec<(f64, f64)> = summaries
            .iter()
            .map(|s| {
                let e = &s["estimates"]["a_max"];
                (e["value"].as_f64().unwrap(), e["error"].as_f64().unwrap())
            })
            .collect();
        assert_eq!(reps.len(), 2);
        let mean: f64 = row[col("a_max")].parse().unwrap();
        let err: f64 = row[col("a_max_err")].parse().unwrap();
        let want_mean = (reps[0].0 + reps[1].0) / 2.0;
        let want_err = ((reps[0].1.powi(2) + reps[1].1.powi(2)).sqrt() / 2.0)
            .max((reps[0].0 - reps[1].0).abs() / 2.0);
        assert!(
            (mean - want_mean).abs() <= 1e-12 * want_mean.abs(),
            "{mean} vs {want_mean}"
        );
        assert!(
            (err - want_err).abs() <= 1e-9 * want_err,
            "{err} vs {want_err}"
        );
        assert_eq!(row[col("replicas")], "2");
        // How many replicas' a_max errors are short of their plateau.
        let short = summaries
            .iter()
            .filter(|s| {
                s["error_checks"]["a_max"]["plateau_check"]
                    .as_str()
                    .unwrap()
                    != "reached"
            })
            .count();
        assert_eq!(row[col("a_max_no_plateau")], short.to_string());
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Phases and transition points"));
    // Two replicas per value: their differences test the error bars.
    assert!(md.contains("## Error bars against independent repeats"));
    assert!(md.contains("| A_max | 3 |"), "{md}");
    // Each run's plateau test, by estimate: 3 values of 2 replicas.
    assert!(md.contains("## Errors short of their plateau"), "{md}");
    assert!(md.contains("| a_max | 6 | "), "{md}");
    assert!(
        md.contains("figs/fig01-amax-mu.png"),
        "links are relative to the report"
    );
    for f in [
        "fig01-amax-mu.png",
        "fig01-amax-mu.svg",
        "fig05-flatness.png",
        "fig03-collision-rate.png",
    ] {
        let p = out.join("figs").join(f);
        assert!(std::fs::metadata(&p).is_ok_and(|m| m.len() > 1000), "{f}");
    }

    // Plot alone, PNG only.
    let pl = edisks_cmd(&dir, &["plot", out_s, "--figures", "sw/figs2", "--no-svg"])
        .output()
        .unwrap();
    ok(&pl);
    assert!(out.join("figs2/fig01-amax-mu.png").is_file());
    assert!(!out.join("figs2/fig01-amax-mu.svg").exists());
}

#[test]
fn bad_sweeps_are_refused_before_anything_runs() {
    let dir = scratch("sweep-bad");
    let smoke = smoke();
    let smoke = smoke.to_str().unwrap();
    let r = edisks_cmd(
        &dir,
        &[
            "sweep",
            smoke,
            "--out",
            "x",
            "--set",
            "collisions.restitution=2",
        ],
    )
    .output()
    .unwrap();
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(!dir.join("x/manifest.json").exists());
    let scene = write_scene(&dir, "s.toml", SMALL);
    let r = edisks_cmd(&dir, &["sweep", scene.to_str().unwrap(), "--out", "y"])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("no parameter"), "{}", stderr(&r));
    let r = edisks_cmd(&dir, &["report", "nowhere"]).output().unwrap();
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn every_shipped_sweep_file_plans() {
    // A typo in a shipped sweep's `set` list is found only when a point is
    // resolved; the dry run resolves every point of every sweep file.
    let dir = scratch("sweep-shipped");
    let mut planned = 0;
    for e in std::fs::read_dir(scenes_dir().join("sweeps")).unwrap() {
        let path = e.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        if !text.contains("[sweep]") {
            continue; // a base scene (paper-base.toml)
        }
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let r = edisks_cmd(
            &dir,
            &[
                "sweep",
                path.to_str().unwrap(),
                "--out",
                &stem,
                "--dry-run",
                "-q",
            ],
        )
        .output()
        .unwrap();
        assert!(
            r.status.success(),
            "{stem}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        assert!(
            !manifest(&dir.join(&stem))["points"]
                .as_array()
                .unwrap()
                .is_empty()
        );
        planned += 1;
    }
    assert!(planned >= 4, "found {planned} sweep files");
}

#[test]
fn a_packed_sweep_reports_what_the_sweep_reports() {
    // A finished smoke sweep, packed with every table kept (-> compressed
    // where large), reads back to the same sweep.csv and report (but for
    // the folder names it prints); a pack with a tiny limit drops the large
    // tables and records them; packing again keeps what is packed.
    let dir = scratch("pack");
    let smoke = smoke();
    let smoke = smoke.to_str().unwrap();
    ok(&edisks_cmd(&dir, &["sweep", smoke, "--out", "out-a", "-q"])
        .output()
        .unwrap());
    ok(&edisks_cmd(&dir, &["pack", "out-a", "out-b"])
        .output()
        .unwrap());
    let point = dir.join("out-b/points/000-g0.04-r0");
    assert!(point.join("summary.json").is_file());
    assert!(point.join("surface_pattern.csv.gz").is_file());
    for never in [
        "checkpoint.bin",
        "checkpoint.json",
        "state.json",
        "final.xyz",
    ] {
        assert!(!point.join(never).exists(), "{never} packed");
    }
    for d in ["out-a", "out-b"] {
        let md = format!("{d}/report.md");
        ok(
            &edisks_cmd(&dir, &["report", d, "--markdown", &md, "--no-figures"])
                .output()
                .unwrap(),
        );
    }
    let read = |p: &str| std::fs::read_to_string(dir.join(p)).unwrap();
    assert_eq!(read("out-a/sweep.csv"), read("out-b/sweep.csv"));
    let strip = |t: String, d: &str| t.replace(d, "DIR");
    let (a, b) = (
        strip(read("out-a/report.md"), "out-a"),
        strip(read("out-b/report.md"), "out-b"),
    );
    // The cost line reads the summaries' write times: packed, they are
    // pack.json's record of the originals, so it agrees too.
    assert_eq!(a, b);

    let tiny = edisks_cmd(
        &dir,
        &[
            "pack",
            "out-a",
            "tiny",
            "--max-mb",
            "0.001",
            "--full-at",
            "0.04",
        ],
    )
    .output()
    .unwrap();
    ok(&tiny);
    let record: Value =
        serde_json::from_slice(&std::fs::read(dir.join("tiny/pack.json")).unwrap()).unwrap();
    let dropped = record["dropped"].as_array().unwrap();
    assert!(!dropped.is_empty());
    assert!(
        dropped
            .iter()
            .all(|d| !d["point"].as_str().unwrap().contains("g0.04"))
    );
    for d in dropped {
        let p = dir
            .join("tiny")
            .join(d["point"].as_str().unwrap())
            .join(d["file"].as_str().unwrap());
        assert!(!p.exists() && !p.with_extension("csv.gz").exists());
    }
    let again = ok(&edisks_cmd(&dir, &["pack", "out-a", "tiny"])
        .output()
        .unwrap());
    assert!(
        again.contains("0 point(s) packed") && again.contains("3 already there"),
        "{again}"
    );
    let record2: Value =
        serde_json::from_slice(&std::fs::read(dir.join("tiny/pack.json")).unwrap()).unwrap();
    assert_eq!(
        record2["dropped"], record["dropped"],
        "earlier drops are kept on record"
    );
}

/// A scheduler's view: commands.txt run by xargs two at a time, the whole
/// job killed (SIGKILL) mid-sweep and every line queued again. Finished
/// points are skipped, interrupted ones continue, and the result is the
/// uninterrupted sweep's, bit for bit.
#[test]
fn commands_requeued_under_xargs_after_a_kill_give_the_uninterrupted_sweep() {
    let dir = scratch("requeue");
    let smoke = smoke();
    let smoke = smoke.to_str().unwrap();
    let reference = edisks_cmd(&dir, &sweep_args("ref", smoke)[..])
        .args(["-q"])
        .output()
        .unwrap();
    ok(&reference);
    let dry = edisks_cmd(
        &dir,
        &[
            "sweep",
            smoke,
            "--out",
            "requeued-sweep",
            "--replicas",
            "2",
            "--dry-run",
            "-q",
        ],
    )
    .output()
    .unwrap();
    ok(&dry);
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_edisks")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    // The lines as a scheduler gets them (xargs reads them from stdin).
    let commands = std::fs::read_to_string(dir.join("requeued-sweep/commands.txt")).unwrap();
    let lines: String = commands
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(dir.join("lines.txt"), lines).unwrap();
    let queue = || {
        let mut c = Command::new("xargs");
        c.args(["-d", "\n", "-P", "2", "-I", "LINE", "sh", "-c", "LINE"])
            .current_dir(&dir)
            .env("PATH", &path)
            .env_remove("RUST_BACKTRACE")
            .stdin(std::fs::File::open(dir.join("lines.txt")).unwrap())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        c
    };
    let q = dir.join("requeued-sweep");
    let mut job = queue().spawn().unwrap();
    wait_for("a finished point and another with a checkpoint", || {
        let done = done_points(&q);
        let running = manifest(&q)["points"].as_array().unwrap().iter().any(|p| {
            let d = p["dir"].as_str().unwrap();
            !done.iter().any(|x| x == d) && q.join(d).join("checkpoint.bin").is_file()
        });
        !done.is_empty() && running
    });
    // The whole job dies, as under a scheduler's kill: xargs is stopped
    // (it starts nothing more), its runs are killed (found by this test's
    // own folder in their command lines, nothing else), then xargs.
    let pid = job.id().to_string();
    Command::new("kill").args(["-STOP", &pid]).status().unwrap();
    // The lines name their folders relative to the sweep's working folder.
    let runs = "requeued-sweep/points/";
    Command::new("pkill")
        .args(["-KILL", "-f", runs])
        .status()
        .unwrap();
    job.kill().unwrap();
    job.wait().unwrap();
    let before = fingerprints(&q);
    assert!(
        before.len() < 6,
        "every point finished before the kill: {before:?}"
    );
    let again = queue().status().unwrap();
    assert!(again.success(), "the re-queued lines failed: {again:?}");
    // No point finished before the kill ran again.
    let after = fingerprints(&q);
    for (p, f) in &before {
        assert_eq!(after.get(p), Some(f), "{p} was run again");
    }
    assert_eq!(after.len(), 6);
    let reference = dir.join("ref");
    for p in after.keys() {
        let (a, b) = (reference.join(p), q.join(p));
        for e in std::fs::read_dir(&a).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            if name.ends_with(".csv") || name == "state.json" || name == "final.xyz" {
                assert!(
                    std::fs::read(a.join(&name)).unwrap() == std::fs::read(b.join(&name)).unwrap(),
                    "{p}/{name} differs from the uninterrupted sweep's"
                );
            }
        }
        assert_eq!(
            summary_without_wall_time(&a),
            summary_without_wall_time(&b),
            "{p}"
        );
    }
}

/// The Slurm array, run task by task as Slurm would (SLURM_ARRAY_TASK_ID
/// set, from another folder), finishes every point; a second sweep into a
/// folder whose sweep is running is refused.
#[test]
fn the_slurm_array_runs_every_point_and_sweeps_do_not_share_a_folder() {
    let dir = scratch("slurm");
    let smoke = smoke();
    let smoke = smoke.to_str().unwrap();
    ok(&edisks_cmd(
        &dir,
        &["sweep", smoke, "--out", "arr", "--emit", "slurm", "-q"],
    )
    .output()
    .unwrap());
    let script = std::fs::read_to_string(dir.join("arr/sweep.slurm")).unwrap();
    assert!(script.contains("#SBATCH --array=1-3"), "{script}");
    assert!(
        done_points(&dir.join("arr")).is_empty(),
        "--emit runs nothing"
    );
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_edisks")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for task in ["1", "2", "3", "2"] {
        let r = Command::new("bash")
            .arg(dir.join("arr/sweep.slurm"))
            .current_dir(std::env::temp_dir())
            .env("PATH", &path)
            .env("SLURM_ARRAY_TASK_ID", task)
            .env_remove("RUST_BACKTRACE")
            .output()
            .unwrap();
        assert!(r.status.success(), "task {task}: {}", stderr(&r));
    }
    assert_eq!(done_points(&dir.join("arr")).len(), 3);
    // While one sweep runs in a folder, another is refused there.
    let first = edisks_cmd(&dir, &sweep_args("busy", smoke))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // commands.txt is written after the lock is taken.
    wait_for("the first sweep's lock", || {
        dir.join("busy/commands.txt").is_file()
    });
    let second = edisks_cmd(&dir, &sweep_args("busy", smoke))
        .output()
        .unwrap();
    let mut first = first;
    first.wait().unwrap();
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    assert!(stderr(&second).contains("another edisks sweep is running in this folder"));
}

#[test]
fn a_grid_with_a_string_parameter_runs_reports_and_skips_finished_points() {
    let dir = scratch("sweep-grid");
    let scene = write_scene(&dir, "s.toml", SMALL);
    let scene = scene.to_str().unwrap();
    // Elastic disks, so that the specular floor keeps its energy.
    let args = [
        "sweep",
        scene,
        "--out",
        "g",
        "--jobs",
        "2",
        "--checkpoint-seconds",
        "0",
        "--set",
        "collisions.restitution=1.0",
        "--grid",
        "box.floor.rule=thermal,specular",
        "--grid",
        "gravity.lambda=25,50",
    ];
    let first = edisks_cmd(&dir, &args).output().unwrap();
    ok(&first);
    let out = dir.join("g");
    // Each point's progress lines show its values of every parameter.
    let seed2 = manifest(&out)["points"][2]["seed"].clone();
    let want = format!(
        "start  002-rulespecular-lambda25.0-r0 (box.floor.rule=specular, \
         gravity.lambda=25.0, replica 0, seed {seed2})"
    );
    assert!(stderr(&first).contains(&want), "{}", stderr(&first));
    let names: Vec<String> = manifest(&out)["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        names,
        [
            "000-rulethermal-lambda25.0-r0",
            "001-rulethermal-lambda50.0-r0",
            "002-rulespecular-lambda25.0-r0",
            "003-rulespecular-lambda50.0-r0",
        ]
    );
    let m = manifest(&out);
    assert_eq!(m["sweep"]["grid"][0]["param"], "box.floor.rule");
    assert_eq!(m["points"][2]["value"][0], "specular");
    assert_eq!(m["points"][2]["value"][1], 25.0);
    for n in &names {
        let s = summary(&out.join("points").join(n));
        assert_eq!(s["complete"], true, "{n}");
        let rule = if n.contains("specular") {
            "specular"
        } else {
            "thermal"
        };
        assert_eq!(s["scene"]["box"]["floor"]["rule"], rule, "{n}: {s}");
    }
    assert_eq!(done_points(&out).len(), 4);

    // Again, with --idempotent lines: nothing runs a second time.
    let before = fingerprints(&out);
    let again = edisks_cmd(&dir, &args).output().unwrap();
    ok(&again);
    assert!(
        stderr(&again).contains("(4 done, 0 to run)"),
        "{}",
        stderr(&again)
    );
    let commands = std::fs::read_to_string(out.join("commands.txt")).unwrap();
    let line = commands
        .lines()
        .find(|l| l.contains("002-rulespecular-lambda25.0-r0"))
        .unwrap();
    assert!(line.contains("--idempotent") && line.contains("--set box.floor.rule=specular"));
    // A line of commands.txt run again skips its finished point.
    let words: Vec<&str> = line.split_whitespace().skip(1).collect();
    ok(&edisks_cmd(&dir, &words).output().unwrap());
    assert_eq!(fingerprints(&out), before, "a finished point was run again");

    // sweep.csv: one column per parameter; the paper's figures and report
    // are refused with a reason, not a panic.
    let r = edisks_cmd(&dir, &["report", "g"]).output().unwrap();
    let line = ok(&r);
    assert!(
        line.contains("grid over box.floor.rule x gravity.lambda"),
        "{line}"
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut rows = csv.lines();
    assert!(
        rows.next()
            .unwrap()
            .starts_with("box.floor.rule,gravity.lambda,lambda,phase,replicas,"),
        "{csv}"
    );
    let firsts: Vec<String> = rows
        .map(|r| r.split(',').take(3).collect::<Vec<_>>().join(","))
        .collect();
    assert_eq!(
        firsts,
        [
            "thermal,25,25",
            "thermal,50,50",
            "specular,25,25",
            "specular,50,50"
        ]
    );
    let r = edisks_cmd(&dir, &["report", "g", "--markdown", "g/r.md"])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("--markdown"), "{}", stderr(&r));
    let r = edisks_cmd(&dir, &["plot", "g"]).output().unwrap();
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(!out.join("g/r.md").exists());
}

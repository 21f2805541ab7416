//! Runs: outputs, overrides, reproducibility, the shipped scenes.

mod common;

use common::*;
use serde_json::Value;

/// The keys summary.json promises, as plain numbers (or null when a
/// measurement is missing).
const KEYS: [&str; 19] = [
    "n",
    "collisions",
    "floor_hits",
    "events",
    "sim_time",
    "wall_seconds",
    "collisions_per_second",
    "collision_rate",
    "kinetic_energy_per_disk",
    "temperature_x",
    "temperature_y",
    "potential_energy_per_disk",
    "mu",
    "mean_height",
    "pressure_z",
    "floor_hit_rate",
    "energy_ledger_error",
    "min_pair_distance",
    "tc_activations",
];

fn check_summary(s: &Value) {
    assert_eq!(s["complete"], Value::Bool(true));
    for k in KEYS {
        let v = &s[k];
        assert!(v.is_number() || v.is_null(), "{k} = {v} is not a number");
    }
    for k in [
        "collisions",
        "events",
        "sim_time",
        "energy_ledger_error",
        "min_pair_distance",
    ] {
        assert!(s[k].is_number(), "{k} missing");
    }
    assert!(
        s["energy_ledger_error"].as_f64().unwrap() < 1e-9,
        "energy ledger: {}",
        s["energy_ledger_error"]
    );
    assert!(s["min_pair_distance"].as_f64().unwrap() > 1.0 - 1e-9);
    assert!(s["errors"].is_object() && s["estimates"].is_object() && s["total"].is_object());
}

#[test]
fn a_run_writes_summary_tables_snapshot_and_state() {
    let dir = scratch("outputs");
    let scene = write_scene(&dir, "x.toml", SMALL);
    let out = run(&dir, &[scene.to_str().unwrap(), "--out", "out", "-q"]);
    let line = ok(&out);
    assert_eq!(
        line.lines().count(),
        1,
        "stdout: one result line, got {line:?}"
    );
    assert!(
        out.stderr.is_empty(),
        "--quiet prints nothing: {}",
        stderr(&out)
    );
    let o = dir.join("out");
    let s = summary(&o);
    check_summary(&s);
    assert_eq!(s["n"], 30);
    assert_eq!(
        s["collisions"], 6000,
        "production collisions = 200 per particle"
    );
    assert_eq!(s["total"]["collisions"], 6600);
    assert_eq!(s["seed"], 7);
    // Blocked errors have their plateau test beside them, and only those
    // (a finished run has samples, so never `no_samples`).
    let checks = s["error_checks"].as_object().expect("error_checks");
    assert!(
        checks.contains_key("a_max") && checks.contains_key("mu"),
        "{checks:?}"
    );
    for (name, c) in checks {
        let error = match &s["errors"][name] {
            Value::Null => &s["estimates"][name]["error"],
            e => e,
        };
        assert!(error.is_number(), "{name}: a check without an error");
        let check = c["plateau_check"].as_str().unwrap();
        let names = [
            "no_block_size",
            "too_few_blocks",
            "still_growing",
            "few_blocks_high",
            "reached",
        ];
        assert!(names.contains(&check), "{name}: {check}");
        assert!(c["block_size"].as_u64().unwrap() >= 1, "{name}: {c}");
    }
    for f in s["files"].as_array().unwrap() {
        assert!(
            o.join(f.as_str().unwrap()).is_file(),
            "{f} listed but missing"
        );
    }
    // No temporary files left.
    for e in std::fs::read_dir(&o).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "{name} left behind");
    }
    // Every CSV has a header and rows as long as it.
    for e in std::fs::read_dir(&o).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "csv") {
            let text = std::fs::read_to_string(&p).unwrap();
            let mut lines = text.lines();
            let width = lines.next().unwrap().split(',').count();
            for l in lines {
                assert_eq!(l.split(',').count(), width, "{}", p.display());
            }
        }
    }
    // Extended XYZ: count, header, one line per disk.
    let xyz = std::fs::read_to_string(o.join("final.xyz")).unwrap();
    let lines: Vec<&str> = xyz.lines().collect();
    assert_eq!(lines[0], "30");
    assert!(lines[1].contains("Properties=species:S:1:id:I:1:pos:R:3:velo:R:3:radius:R:1"));
    assert!(lines[1].starts_with("Lattice=\"10 0 0 0 "));
    assert_eq!(lines.len(), 32);
    // The final state starts a new run.
    let next = format!("{SMALL}\n[start]\nkind = \"state\"\nfile = \"out/state.json\"\n");
    let scene2 = write_scene(&dir, "next.toml", &next);
    ok(&run(
        &dir,
        &[scene2.to_str().unwrap(), "--out", "next", "-q"],
    ));
    check_summary(&summary(&dir.join("next")));
}

#[test]
fn set_overrides_any_key_and_is_recorded() {
    let dir = scratch("set");
    let scene = write_scene(&dir, "x.toml", SMALL);
    ok(&run(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--out",
            "out",
            "-q",
            "--set",
            "run.seed=3",
            "--set",
            "gravity.lambda=50",
            "--set",
            "box.floor.rule=thermal",
            "--set",
            "box.floor.temperature=2",
            "--set",
            "start.kind=random",
        ],
    ));
    let s = summary(&dir.join("out"));
    assert_eq!(s["seed"], 3);
    assert_eq!(s["scene"]["gravity"]["lambda"], 50.0);
    assert_eq!(s["scene"]["box"]["floor"]["temperature"], 2.0);
    assert_eq!(s["scene"]["start"]["kind"], "random");
    assert_eq!(s["overrides"][0], "run.seed=3");
    assert_eq!(s["overrides"].as_array().unwrap().len(), 5);
}

#[test]
fn the_default_output_folder_is_runs_slash_the_scene_stem() {
    let dir = scratch("default-out");
    write_scene(&dir, "tiny.toml", SMALL);
    ok(&run(&dir, &["tiny.toml", "-q"]));
    assert!(dir.join("runs/tiny/summary.json").is_file());
}

#[test]
fn the_same_scene_and_seed_give_identical_outputs() {
    let dir = scratch("twice");
    let scene = write_scene(&dir, "x.toml", SMALL);
    let s = scene.to_str().unwrap();
    ok(&run(&dir, &[s, "--out", "a", "-q"]));
    ok(&run(&dir, &[s, "--out", "b", "-q"]));
    assert_same_results(&dir.join("a"), &dir.join("b"));
    // And another seed gives another trajectory.
    ok(&run(&dir, &[s, "--out", "c", "-q", "--set", "run.seed=8"]));
    assert_ne!(
        summary(&dir.join("a"))["sim_time"],
        summary(&dir.join("c"))["sim_time"]
    );
}

#[test]
fn every_shipped_scene_runs_briefly() {
    let dir = scratch("shipped");
    let cases: [(&str, &[&str]); 4] = [
        (
            "ihshg.toml",
            &[
                "box.width=10",
                "box.layers=3",
                "run.relax_collisions_per_particle=10",
                "run.production_collisions_per_particle=50",
                "run.sample_interval=50",
            ],
        ),
        (
            "elastic-box.toml",
            &[
                "box.n=100",
                "box.width=14",
                "box.height=14",
                "run.relax_collisions_per_particle=10",
                "run.production_collisions_per_particle=100",
            ],
        ),
        (
            "cooling.toml",
            &[
                "box.n=100",
                "box.width=20",
                "box.height=20",
                "run.production_time=3",
                "run.sample_interval=0.5",
            ],
        ),
        (
            "column-elastic.toml",
            &[
                "box.width=10",
                "run.relax_collisions_per_particle=10",
                "run.production_collisions_per_particle=100",
            ],
        ),
    ];
    for (file, sets) in cases {
        let scene = scenes_dir().join(file);
        let out = dir.join(file.trim_end_matches(".toml"));
        let mut args = vec![
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ];
        for s in sets {
            args.push("--set");
            args.push(s);
        }
        let t0 = std::time::Instant::now();
        ok(&run(&dir, &args));
        eprintln!("{file}: {:.2} s", t0.elapsed().as_secs_f64());
        check_summary(&summary(&out));
    }
    // The elastic box conserves energy exactly and has a virial pressure.
    let eb = summary(&dir.join("elastic-box"));
    assert!(
        eb["pressure_z"].as_f64().is_some_and(|z| z > 1.0),
        "{}",
        eb["pressure_z"]
    );
}

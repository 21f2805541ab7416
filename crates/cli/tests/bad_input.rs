//! Bad input: exit 2, a message naming the file, the key and the line, and
//! nothing left in the output folder that looks like a result.

mod common;

use std::path::Path;

use common::*;

/// Runs `text` as a scene with `extra` arguments and checks the refusal:
/// exit 2, each of `expected` in stderr, and no output folder at all.
fn refused(name: &str, text: &str, extra: &[&str], expected: &[&str]) -> String {
    let dir = scratch(name);
    let scene = write_scene(&dir, "x.toml", text);
    let out_dir = dir.join("out");
    let mut args = vec![scene.to_str().unwrap(), "--out", out_dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = run(&dir, &args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    for e in expected {
        assert!(err.contains(e), "expected {e:?} in stderr:\n{err}");
    }
    assert!(out.stdout.is_empty(), "stdout must stay empty on errors");
    assert!(!out_dir.join("summary.json").exists());
    assert!(
        !out_dir.exists(),
        "bad input must not create the output folder"
    );
    err
}

fn at(text: &str, needle: &str) -> String {
    format!("x.toml:{}: ", line_of(text, needle))
}

#[test]
fn unknown_key_names_file_line_and_key() {
    let text = SMALL.replace("seed = 7", "seed = 7\nsed = 3");
    refused(
        "unknown-key",
        &text,
        &[],
        &[&at(&text, "sed = 3"), "run.sed: unknown field `sed`"],
    );
}

#[test]
fn unknown_key_in_a_unit_floor_variant_is_refused() {
    // serde ignores extra keys of internally tagged unit variants; the
    // round-trip check catches them.
    let text = format!("{SMALL}\n[box.floor]\nrule = \"specular\"\ntemperature = 2.0\n");
    refused(
        "unknown-key-specular",
        &text,
        &[],
        &[
            &at(&text, "temperature = 2.0"),
            "box.floor.temperature: unknown key",
        ],
    );
}

#[test]
fn wrong_type_names_file_line_and_key() {
    let text = SMALL.replace("restitution = 0.9", "restitution = \"high\"");
    refused(
        "wrong-type",
        &text,
        &[],
        &[
            &at(&text, "restitution"),
            "collisions.restitution: invalid type: string \"high\"",
        ],
    );
}

#[test]
fn restitution_out_of_range_names_the_allowed_range() {
    for (i, r) in ["1.5", "0", "-0.1"].iter().enumerate() {
        let text = SMALL.replace("restitution = 0.9", &format!("restitution = {r}"));
        refused(
            &format!("restitution-{i}"),
            &text,
            &[],
            &[&format!(
                "{}collisions.restitution = {} is out of range: allowed is (0, 1]",
                at(&text, "restitution"),
                r.trim_end_matches(".0")
            )],
        );
    }
}

#[test]
fn lambda_not_positive_is_refused() {
    let text = SMALL.replace("lambda = 25", "lambda = 0");
    refused(
        "lambda",
        &text,
        &[],
        &[
            &at(&text, "lambda"),
            "gravity.lambda = 0 is out of range: allowed is a finite number > 0",
        ],
    );
}

#[test]
fn fewer_than_two_columns_is_refused() {
    let text = SMALL.replace("width = 10", "width = 1");
    refused(
        "width",
        &text,
        &[],
        &[
            &at(&text, "width"),
            "box.width = 1 is out of range",
            "N_w >= 2",
        ],
    );
}

#[test]
fn more_disks_than_fit_below_a_lid_are_refused() {
    let text = format!("{SMALL}\n[box.top]\nrule = \"lid\"\nheight = 1.5\n");
    refused(
        "too-many-lid",
        &text,
        &[],
        &[
            &at(&text, "[box]"),
            "box.n = 30 is out of range",
            "fit below the lid",
        ],
    );
}

#[test]
fn more_disks_than_fit_a_periodic_box_are_refused() {
    let text = "[box]\nkind = \"periodic\"\nn = 100\npacking_fraction = 0.95\n[run]\nproduction_time = 1\n";
    refused(
        "too-many-periodic",
        text,
        &[],
        &[
            &at(text, "packing_fraction"),
            "box.packing_fraction = 0.95 is out of range: allowed is (0, 0.9)",
        ],
    );
}

#[test]
fn a_lattice_that_cannot_be_placed_is_refused() {
    // Allowed by the ranges (< 0.9) but no lattice fits: the engine's
    // placement error is bad input too.
    let text = "[box]\nkind = \"periodic\"\nn = 110\nwidth = 10\nheight = 10\n[run]\nproduction_time = 1\n";
    refused(
        "placement",
        text,
        &[],
        &[&at(text, "n = 110"), "initial configuration"],
    );
}

#[test]
fn a_missing_production_length_is_refused() {
    let text = SMALL.replace("production_collisions_per_particle = 200\n", "");
    refused(
        "no-production",
        &text,
        &[],
        &[&at(&text, "[run]"), "run.production_time"],
    );
}

#[test]
fn a_toml_syntax_error_has_a_line() {
    let text = SMALL.replace("lambda = 25", "lambda = = 25");
    refused(
        "syntax",
        &text,
        &[],
        &[&at(&text, "lambda"), "invalid TOML"],
    );
}

#[test]
fn a_bad_override_is_named_instead_of_a_line() {
    refused(
        "set-range",
        SMALL,
        &["--set", "collisions.restitution=1.5"],
        &[
            "x.toml (--set collisions.restitution=1.5): collisions.restitution = 1.5 is out of range",
        ],
    );
    refused(
        "set-unknown",
        SMALL,
        &["--set", "run.sed=3"],
        &["(--set run.sed=3): run.sed: unknown field"],
    );
    refused(
        "set-syntax",
        SMALL,
        &["--set", "run.seed"],
        &["--set run.seed: expected key=value"],
    );
}

#[test]
fn an_unwritable_output_folder_is_refused_before_running() {
    let dir = scratch("unwritable");
    let scene = write_scene(&dir, "x.toml", SMALL);
    // A folder inside a regular file cannot be made, even by root.
    std::fs::write(dir.join("file"), b"x").unwrap();
    let out_dir = dir.join("file").join("out");
    let out = run(
        &dir,
        &[scene.to_str().unwrap(), "--out", out_dir.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the output folder is not writable"),
        "{}",
        stderr(&out)
    );
}

/// Runs SMALL into dir/first and returns the path of its state.json.
fn a_state_file(dir: &Path) -> std::path::PathBuf {
    let scene = write_scene(dir, "first.toml", SMALL);
    ok(&run(
        dir,
        &[scene.to_str().unwrap(), "--out", "first", "-q"],
    ));
    dir.join("first/state.json")
}

#[test]
fn a_state_file_that_does_not_match_or_overlaps_is_refused() {
    let dir = scratch("state-bad");
    let state = a_state_file(&dir);
    let start = "\n[start]\nkind = \"state\"\nfile = \"first/state.json\"\n";
    // 36 disks in the scene, 30 in the state.
    let text = format!("{}{start}", SMALL.replace("width = 10", "width = 12"));
    let scene = write_scene(&dir, "mismatch.toml", &text);
    let out = run(&dir, &[scene.to_str().unwrap(), "--out", "mismatch"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    let line = line_of(&text, "file = ");
    assert!(
        err.contains(&format!(
            "mismatch.toml:{line}: start.file = \"first/state.json\""
        )),
        "{err}"
    );
    assert!(err.contains("state:"), "{err}");
    assert!(!dir.join("mismatch").exists());

    // Two disks on top of each other, in a correctly sealed file.
    let overlap = dir.join("overlap.json");
    std::fs::copy(&state, &overlap).unwrap();
    reseal(&overlap, |p| {
        // Same position, velocity and local time: the same place at any time.
        for key in ["r", "v", "t"] {
            let x = p["disks"][0][key].clone();
            p["disks"][1][key] = x;
        }
    });
    let text = format!(
        "{SMALL}{}",
        start.replace("first/state.json", "overlap.json")
    );
    let scene = write_scene(&dir, "overlap.toml", &text);
    let out = run(&dir, &[scene.to_str().unwrap(), "--out", "overlap"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("start.file = \"overlap.json\"") && err.contains("overlap"),
        "{err}"
    );
    assert!(!dir.join("overlap").exists());

    // A missing state file.
    let text = format!(
        "{SMALL}{}",
        start.replace("first/state.json", "nowhere.json")
    );
    let scene = write_scene(&dir, "missing.toml", &text);
    let out = run(&dir, &[scene.to_str().unwrap(), "--out", "missing"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("nowhere.json"), "{}", stderr(&out));
}

#[test]
fn a_corrupt_or_truncated_checkpoint_is_refused() {
    let dir = scratch("corrupt");
    let scene = write_scene(&dir, "x.toml", SMALL);
    ok(&run(&dir, &[scene.to_str().unwrap(), "--out", "out", "-q"]));
    let ck = dir.join("out/checkpoint.bin");
    let good = std::fs::read(&ck).unwrap();
    // Flip one bit in the middle (the disk records).
    let mut bytes = good.clone();
    bytes[good.len() / 2] ^= 0x10;
    std::fs::write(&ck, &bytes).unwrap();
    let out = run(&dir, &["--resume", "out"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let e = stderr(&out);
    assert!(e.contains("checksum mismatch"), "{e}");
    assert!(e.contains("out/checkpoint.bin"), "{e}");
    // Truncated, as by a full disk.
    std::fs::write(&ck, &good[..good.len() / 2]).unwrap();
    let out = run(&dir, &["--resume", "out"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("corrupt or truncated"),
        "{}",
        stderr(&out)
    );
    // An earlier version's JSON checkpoint with one digit changed.
    std::fs::write(&ck, &good).unwrap();
    make_legacy_checkpoint(&dir.join("out"));
    let json = dir.join("out/checkpoint.json");
    let text = std::fs::read_to_string(&json).unwrap();
    let at = text.find("\"local_time\":").unwrap() + "\"local_time\":".len();
    let mut bytes = text.into_bytes();
    let digit = bytes[at..].iter().position(u8::is_ascii_digit).unwrap() + at;
    bytes[digit] = if bytes[digit] == b'1' { b'2' } else { b'1' };
    std::fs::write(&json, &bytes).unwrap();
    let out = run(&dir, &["--resume", "out"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("checksum mismatch"),
        "{}",
        stderr(&out)
    );
    // Nothing to resume.
    let out = run(&dir, &["--resume", "nowhere"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("nothing to resume"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn completions_and_the_man_page_come_from_the_argument_definitions() {
    let dir = scratch("completions");
    let bash = ok(&run_cmd(&dir, &["completions", "bash"]));
    for sub in ["sweep", "report", "movie", "pack"] {
        assert!(bash.contains(sub), "bash completion lacks {sub}");
    }
    assert!(bash.contains("--idempotent"));
    let man = ok(&run_cmd(&dir, &["man"]));
    assert!(
        man.starts_with(".ie") && man.contains(".TH edisks 1"),
        "{}",
        &man[..80]
    );
}

#[test]
fn output_into_a_closed_pipe_is_not_a_panic() {
    // `edisks completions bash | head -1`, with the reader gone before the
    // first write: println! and clap_complete used to panic on EPIPE.
    let dir = scratch("closed-pipe");
    for args in [
        &["completions", "bash"][..],
        &["man"][..],
        &["--version"][..],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = edisks(&dir)
            .args(args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        let err = stderr(&out);
        if args[0] != "--version" {
            assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
        }
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

fn run_cmd(cwd: &Path, args: &[&str]) -> std::process::Output {
    edisks(cwd).args(args).output().unwrap()
}

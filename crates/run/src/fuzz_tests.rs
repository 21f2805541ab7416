//! Property tests of everything a user can feed the program: no scene text,
//! override or damaged state file makes it panic, and a damaged state file
//! is either refused or reads back unchanged.

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use crate::envelope::{decode_value, encode};
use crate::scene_file::load;

const SCENES: [&str; 4] = [
    include_str!("../../../scenes/ihshg.toml"),
    include_str!("../../../scenes/elastic-box.toml"),
    include_str!("../../../scenes/cooling.toml"),
    include_str!("../../../scenes/column-elastic.toml"),
];

const KEYS: [&str; 16] = [
    "box.width",
    "box.layers",
    "box.n",
    "box.kind",
    "box.packing_fraction",
    "box.floor.rule",
    "box.floor.temperature",
    "box.top.rule",
    "box.top.height",
    "gravity.lambda",
    "gravity.g",
    "collisions.restitution",
    "collisions.tc",
    "run.seed",
    "run.sample_interval",
    "observables.vx_pdf.bins",
];

const VALUES: [&str; 16] = [
    "0",
    "-1",
    "1e400",
    "nan",
    "inf",
    "-inf",
    "0.5",
    "2",
    "18446744073709551615",
    "[1, 2]",
    "{ a = 1 }",
    "\"periodic\"",
    "true",
    "lid",
    "1e-320",
    "\"\"",
];

fn scratch(name: &str, text: &str) -> PathBuf {
    // One folder per file name: each name belongs to one test, so no other
    // thread removes the folder between its creation and the write.
    let dir = std::env::temp_dir().join(format!("edisks-fuzz-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write scene");
    path
}

/// Removes a scratch file and its folder, so that runs leave nothing in
/// the temp dir (they left a folder per run).
fn forget(path: &Path) {
    std::fs::remove_file(path).ok();
    if let Some(dir) = path.parent() {
        std::fs::remove_dir(dir).ok();
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scene_text_never_panics(which in 0usize..4, at in 0.0f64..1.0, cut in 0usize..40, insert in "[ -~\n]{0,12}") {
        let text = SCENES[which];
        let start = ((text.len() as f64 * at) as usize).min(text.len());
        let start = (0..=start).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        let end = (start + cut).min(text.len());
        let end = (end..=text.len()).find(|&i| text.is_char_boundary(i)).unwrap_or(text.len());
        let mutated = format!("{}{}{}", &text[..start], insert, &text[end..]);
        let path = scratch(&format!("m{which}.toml"), &mutated);
        let _ = load(&path, &[]);
        forget(&path);
    }

    #[test]
    fn random_overrides_never_panic(which in 0usize..4, sets in prop::collection::vec((0usize..16, 0usize..16), 1..4)) {
        let path = scratch(&format!("o{which}.toml"), SCENES[which]);
        let sets: Vec<String> = sets.iter().map(|&(k, v)| format!("{}={}", KEYS[k], VALUES[v])).collect();
        let _ = load(&path, &sets);
        forget(&path);
    }

    #[test]
    fn damaged_state_files_are_refused_or_unchanged(at in 0.0f64..1.0, byte in any::<u8>(), truncate in any::<bool>()) {
        let payload = serde_json::json!({ "disks": [[0.5, 1.25, -3.0e-7], [2.0, 1e300, 0.1]], "time": 12.5, "seed": 7 });
        let good = encode("edisks-test", &payload).expect("encode");
        let mut bad = good.clone();
        let i = ((good.len() as f64 * at) as usize).min(good.len() - 1);
        if truncate {
            bad.truncate(i);
        } else {
            bad[i] = byte;
        }
        if let Ok((_, value)) = decode_value(&bad, "state", &["edisks-test"]) {
            prop_assert_eq!(value, payload);
        }
    }
}

//! The plateau test of every blocked error of finished runs, read from
//! their checkpoints: what `summary.json`'s `error_checks` holds, for runs
//! written before it did (docs/accuracy.md, part 4).
//!
//! ```text
//! cargo run --release --example error_checks -- RUN_DIR [RUN_DIR ...]
//! ```
//!
//! Prints CSV: `run,name,value,error,plateau_check,block_size,blocks`, one
//! row per estimate of RUN_DIR/summary.json that the stop rule could name.
//! A sweep's points keep their final checkpoint; data/paper-100k does not.

use std::path::Path;

use edisks::run::run_file::read_run;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dirs: Vec<String> = std::env::args().skip(1).collect();
    if dirs.is_empty() {
        return Err("usage: error_checks RUN_DIR [RUN_DIR ...]".into());
    }
    println!("run,name,value,error,plateau_check,block_size,blocks");
    for dir in &dirs {
        let dir = Path::new(dir);
        let state = read_run(&dir.join("checkpoint.bin"))?;
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join("summary.json"))?)?;
        let mut names: Vec<&String> = summary["errors"]
            .as_object()
            .into_iter()
            .chain(summary["estimates"].as_object())
            .flat_map(|m| m.keys())
            .collect();
        names.sort();
        let run = dir.file_name().map_or_else(
            || dir.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        for name in names {
            if let Some(a) = state.observables.assess(name) {
                println!(
                    "{run},{name},{},{},{},{},{}",
                    a.value,
                    a.error,
                    a.check.name(),
                    a.block_size,
                    a.blocks
                );
            }
        }
    }
    Ok(())
}

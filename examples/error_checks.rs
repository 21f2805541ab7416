//! The plateau test of every blocked error of finished runs, read from
//! their checkpoints: what `summary.json`'s `error_checks` holds, for runs
//! written before it did (docs/accuracy.md, part 4).
//!
//! ```text
//! cargo run --release --example error_checks -- RUN_DIR [RUN_DIR ...]
//! ```
//!
//! Prints CSV: `run,name,value,error,plateau_check,block_size,blocks`, one
//! row per name the stop rule could name in that run's scene, as the
//! summary's `error_checks` takes them. A sweep's points keep their final
//! checkpoint; data/paper-100k does not.

use std::path::Path;

use edisks::observables::Observables;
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
        let info = state.scene.scene.resolve()?.info();
        let mut names = Observables::assessable(&state.scene.observables, &info);
        names.sort_unstable();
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

//! A shipped scene, run from Rust, its estimates read back: what
//! `edisks run scenes/ihshg.toml` does, shortened to a few thousand disk
//! collisions so it finishes in about a second.
//!
//! `cargo run --release -p edisks-run --example run_scene [-- OUT_DIR]`

use edisks_run::{Options, Outcome, Silent};

fn main() -> Result<(), edisks_run::RunError> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or("runs/example-run-scene".into());
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/ihshg.toml");
    // The same overrides as `--set` on the command line, checked the same way.
    let sets = [
        "box.width=20",
        "run.relax_collisions_per_particle=20",
        "run.production_collisions_per_particle=200",
    ]
    .map(String::from);
    let loaded = edisks_run::load(scene.as_ref(), &sets)?;
    let opts = Options::default();
    let Outcome::Complete(done) = edisks_run::run_new(loaded, out.as_ref(), &opts, &mut Silent)?
    else {
        unreachable!("Silent never asks to stop");
    };
    let s = &done.summary;
    println!(
        "{} disks, {} collisions, mu = {:?} +- {:?}",
        s.n, s.collisions, s.mu, s.errors["mu"]
    );
    for (key, e) in s.estimates.iter().filter(|(k, _)| k.starts_with("a_max")) {
        println!("{key} = {:?} +- {:?}", e.value, e.error);
    }
    Ok(())
}

//! A sweep over Lambda from Rust, with edisks as a dependency and no cli:
//! the study plans the points (names, seeds, manifest), each point runs in
//! this process through the run library, and the study merges them,
//! classifies the phases and reads the estimates back.
//!
//! `cargo run --release -p edisks-example-custom-sweep [-- OUT_DIR]`
//! (N = 60 disks, three values of Lambda, a few seconds).

use std::path::{Path, PathBuf};

use edisks::run::{Options, Outcome, Silent};
use edisks::study::keys::Key;
use edisks::study::manifest::Manifest;
use edisks::study::sweep_spec::{Axis, SweepSpec, SweepValue};
use edisks::study::{phases, points_data, sweep_plan};

type Error = Box<dyn std::error::Error>;

fn main() -> Result<(), Error> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or("runs/custom-sweep".into());
    let rows = sweep(Path::new(&out), &[25.0, 250.0, 666.7], 300)?;
    println!("lambda  phase  mu");
    for (lambda, phase, mu) in rows {
        println!("{lambda:6.1}  {phase:5}  {mu:.4}");
    }
    Ok(())
}

/// Runs the paper's scene, shrunk to N_w = 20, N_h = 3, at each Lambda of
/// `lambdas` for `collisions` per disk; returns (Lambda, phase, mu).
fn sweep(out: &Path, lambdas: &[f64], collisions: u32) -> Result<Vec<(f64, String, f64)>, Error> {
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/ihshg.toml");
    let spec = SweepSpec {
        sweep_file: None,
        scene,
        axes: vec![Axis {
            param: "gravity.lambda".into(),
            values: lambdas.iter().map(|&l| SweepValue::Number(l)).collect(),
        }],
        replicas: 1,
        sets: vec![
            "box.width=20".into(),
            "box.layers=3".into(),
            "run.relax_collisions_per_particle=50".into(),
            format!("run.production_collisions_per_particle={collisions}"),
        ],
        extra: Vec::new(),
        out: out.to_path_buf(),
        checkpoint_seconds: 60.0,
    };
    let base = edisks::run::load(&spec.scene, &spec.sets)?;
    let seed = base.file().scene.run.seed;
    let (n, width) = (base.info().n, base.info().width);
    let plan = sweep_plan::points(&spec, seed);
    let manifest = Manifest::plan(&spec, out, seed, n, width, plan.clone())?;
    for entry in &manifest.points {
        let loaded = edisks::run::load(&spec.scene, &entry.point.overrides)?;
        let dir = Manifest::point_dir(out, entry);
        let opts = Options {
            force: true,
            ..Options::default()
        };
        let Outcome::Complete(_) = edisks::run::run_new(loaded, &dir, &opts, &mut Silent)? else {
            return Err("a Silent run never stops early".into());
        };
    }
    // The record of the finished sweep, as `edisks sweep` leaves it.
    Manifest::plan(&spec, out, seed, n, width, plan)?.write(out)?;
    let data = points_data::load(out)?;
    let phases = phases::classify(&data);
    Ok(data
        .groups
        .iter()
        .zip(&phases.phase)
        .map(|(g, p)| (g.lambda, p.name().to_string(), g.get(Key::Mu).mean))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_without_the_cli_reads_cp_at_small_lambda_and_mu_grows() {
        let out = std::env::temp_dir().join(format!("edisks-custom-sweep-{}", std::process::id()));
        let rows = sweep(&out, &[25.0, 666.7], 100).unwrap();
        std::fs::remove_dir_all(&out).ok();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].1, "CP", "{rows:?}");
        // mu = K/U grows with the driving (the paper's Fig. 3; the
        // shipped study: 0.34 at Lambda = 175.4 to 0.52 at 285.7).
        assert!(rows[1].2 > rows[0].2, "{rows:?}");
    }
}

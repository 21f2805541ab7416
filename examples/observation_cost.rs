//! What observation costs on the points of the paper's main study
//! (issue 19, item 2): the production of a point with the observables
//! `scenes/sweeps/paper-100k.toml` gives it, against the same trajectory
//! with no observables.
//!
//! `observation_cost prepare DIR RELAX_CPP [G ...]`: for each value of
//! `gravity.g` (default the seven below), the study's point (replica 0,
//! every override of the sweep file, the study's seed) relaxed for
//! RELAX_CPP collisions per particle, written as DIR/g<G>.json.
//!
//! `observation_cost run DIR G CASE CPP [WARM_CPP]`: restores DIR/g<G>.json,
//! runs WARM_CPP (default 0) collisions per particle of production
//! unmeasured, then CPP inside `measured`, so that
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='*observation_cost*measured*' \
//!     target/release/examples/observation_cost run DIR G CASE CPP
//! ```
//!
//! counts the production alone (not the restore, not the end-of-run fits
//! and tables). A warm-up leaves out what only the first samples pay and a
//! long production amortises: each accumulator's first blocks allocate the
//! levels of their blocking (at Lambda = 400, 8 % of the engine's
//! instructions in the first 20 cpp). CASE is `engine` (observer `()`, no sampling: the run with
//! no observables), `all` (the point's observables as the study runs them)
//! or one observable alone with the point's settings for it (`nothing`,
//! `profiles`, `vx_pdf`, `correlation`, `events`, `time_series`, `surface`,
//! `holes`, `displacement`, `current`; `nothing` is the sampling and the
//! scalars every case has). It prints the wall time and a hash of the
//! final state: equal hashes over the cases show that observing leaves the
//! trajectory alone. `observation_cost cases G` lists the cases on at the
//! point; `examples/observation_cost.sh` runs them all under callgrind.

use std::path::Path;
use std::time::Instant;

use edisks::engine::{Checkpoint, Limits, Observer, Simulation, restore};
use edisks::observables::{Observables, ObservablesSpec};
use edisks::run::LoadedScene;
use edisks::study::sweep_plan::{points, value_text};
use edisks::study::sweep_spec::{CliSweep, resolve};

/// gravity.g of Lambda = 25, 100, 181.8, 250, 400, 666.7, 909.1.
const GS: [f64; 7] = [0.04, 0.01, 0.0055, 0.004, 0.0025, 0.0015, 0.0011];

const STUDY: &str = "scenes/sweeps/paper-100k.toml";

/// The study's point at `g` (replica 0), loaded with every override.
fn point(g: f64, extra: &[String]) -> LoadedScene {
    let spec = resolve(&CliSweep {
        file: STUDY.into(),
        ..CliSweep::default()
    })
    .expect("the study's sweep file");
    let p = points(&spec, 1)
        .into_iter()
        .find(|p| {
            p.replica == 0
                && p.overrides
                    .iter()
                    .any(|o| *o == format!("gravity.g={}", value_text(g)))
        })
        .unwrap_or_else(|| panic!("no point at g = {g}"));
    let mut sets = p.overrides.clone();
    sets.extend(extra.iter().cloned());
    edisks::run::load(&spec.scene, &sets).expect("the point's scene")
}

/// The point's spec with only `case` kept (the layers and blocks as given).
fn alone(full: &ObservablesSpec, case: &str) -> ObservablesSpec {
    let mut s = ObservablesSpec::nothing();
    s.layer_thickness = full.layer_thickness;
    s.max_height = full.max_height;
    s.block = full.block;
    match case {
        "nothing" => {}
        "profiles" => s.profiles = full.profiles.clone(),
        "vx_pdf" => s.vx_pdf = full.vx_pdf.clone(),
        "correlation" => s.velocity_correlation = full.velocity_correlation.clone(),
        "events" => s.events = full.events.clone(),
        "time_series" => s.time_series = full.time_series.clone(),
        "surface" => s.surface = full.surface.clone(),
        "holes" => s.holes = full.holes.clone(),
        "displacement" => s.displacement = full.displacement.clone(),
        "current" => s.current = full.current.clone(),
        _ => panic!("unknown case {case}"),
    }
    s
}

#[inline(never)]
fn measured<O: Observer>(sim: &mut dyn Simulation<O>, until_collisions: u64) {
    sim.advance(Limits {
        until_collisions,
        ..Limits::default()
    })
    .expect("production");
}

/// Runs the production, `warm` collisions per particle of it unmeasured
/// first, then `cpp` measured; prints wall time, counters and the hash.
fn produce<O: Observer>(
    case: &str,
    sim: &mut dyn Simulation<O>,
    (warm, cpp): (f64, f64),
    interval: Option<f64>,
) {
    let n = sim.info().n as f64;
    if let Some(dt) = interval {
        sim.start_observing(dt);
    }
    let warm_to = sim.counters().collisions + (warm * n).round() as u64;
    sim.advance(Limits {
        until_collisions: warm_to,
        ..Limits::default()
    })
    .expect("warm-up");
    let c0 = sim.counters();
    let t = Instant::now();
    measured(sim, c0.collisions + (cpp * n).round() as u64);
    let wall = t.elapsed().as_secs_f64();
    let c1 = sim.counters();
    let h = sim.checkpoint().state_hash();
    println!(
        "{case}: wall {wall:.3} s, {} events, {} collisions, state hash {h:016x}",
        c1.events - c0.events,
        c1.collisions - c0.collisions
    );
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage =
        "observation_cost prepare DIR RELAX_CPP [G ...] | cases G | run DIR G CASE CPP [WARM_CPP]";
    match a.get(1).map(String::as_str) {
        Some("prepare") if a.len() >= 4 => {
            let relax: f64 = a[3].parse().expect("relax cpp");
            let gs: Vec<f64> = if a.len() > 4 {
                a[4..].iter().map(|g| g.parse().expect("g")).collect()
            } else {
                GS.to_vec()
            };
            for g in gs {
                let loaded = point(g, &[]);
                let mut sim = edisks::engine::build(loaded.resolved(), None, ()).expect("build");
                let n = sim.info().n as f64;
                sim.advance(Limits {
                    until_collisions: (relax * n).round() as u64,
                    ..Limits::default()
                })
                .expect("relax");
                let json = serde_json::to_string(&sim.checkpoint()).expect("json");
                let path = Path::new(&a[2]).join(format!("g{}.json", value_text(g)));
                std::fs::write(&path, json).expect("write");
                eprintln!("{}: {:?}", path.display(), sim.counters());
            }
        }
        Some("cases") if a.len() == 3 => {
            // The cases worth running at this point: those on in its spec.
            let g: f64 = a[2].parse().expect("g");
            let f = point(g, &[]).file().observables.clone();
            let mut on = vec!["engine", "all", "nothing"];
            for (name, yes) in [
                ("profiles", f.profiles.enabled),
                ("vx_pdf", f.vx_pdf.enabled),
                ("correlation", f.velocity_correlation.enabled),
                ("events", f.events.enabled),
                ("time_series", f.time_series.enabled),
                ("surface", f.surface.is_some()),
                ("holes", f.holes.is_some()),
                ("displacement", f.displacement.is_some()),
                ("current", f.current.is_some()),
            ] {
                if yes {
                    on.push(name);
                }
            }
            println!("{}", on.join(" "));
        }
        Some("run") if a.len() == 6 || a.len() == 7 => {
            let g: f64 = a[3].parse().expect("g");
            let (case, cpp): (&str, f64) = (&a[4], a[5].parse().expect("cpp"));
            let warm: f64 = a.get(6).map_or(0.0, |w| w.parse().expect("warm cpp"));
            let path = Path::new(&a[2]).join(format!("g{}.json", value_text(g)));
            let ck: Checkpoint =
                serde_json::from_str(&std::fs::read_to_string(&path).expect("run prepare first"))
                    .expect("checkpoint");
            let loaded = point(g, &[]);
            let interval = loaded.file().scene.run.sample_interval;
            if case == "engine" {
                let mut sim = restore(loaded.resolved(), &ck, ()).expect("restore");
                return produce(case, sim.as_mut(), (warm, cpp), None);
            }
            let full = &loaded.file().observables;
            let spec = if case == "all" {
                full.clone()
            } else {
                alone(full, case)
            };
            let obs = Observables::new(&spec, &loaded.info()).expect("spec");
            // As the run driver does: the whole set, events and all.
            let mut sim = restore(loaded.resolved(), &ck, obs).expect("restore");
            produce(case, sim.as_mut(), (warm, cpp), Some(interval));
        }
        _ => eprintln!("{usage}"),
    }
}

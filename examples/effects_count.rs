//! The cases of `benches/effects.rs`, for instruction counts under callgrind
//! (repeatable on a loaded machine, unlike wall time).
//!
//! `effects_count prepare DIR`: relaxes each scene once, writes DIR/NAME.json.
//! `effects_count run DIR CASE EVENTS`: restores the case's state and runs
//! EVENTS events inside `measured`, so that
//! `valgrind --tool=callgrind --toggle-collect='*measured*'` counts only them.
//! `effects_count list`: the case names (`paper_from_tc` is the paper
//! scene run from `paper_tc`'s state: the guard's cost on one trajectory).

use edisks::engine::{
    Checkpoint, FloorSpec, Limits, Observer, Scene, Simulation, TopSpec, build, restore,
};
use edisks::observables::{Observables, ObservablesSpec, SamplesOnly};

#[path = "../benches/common/effect_scenes.rs"]
mod effect_scenes;
use effect_scenes::column;

/// (scene name, scene) for every scene the cases use.
fn scenes() -> Vec<(&'static str, Scene)> {
    let thermal = || FloorSpec::Thermal { temperature: 1.0 };
    let lid = || TopSpec::Lid { height: 60.0 };
    let open = || TopSpec::Open;
    let warm = |floor| column(Some(250.0), 1.0, None, floor, open());
    vec![
        (
            "gravity_off",
            column(None, 1.0, None, FloorSpec::Specular, lid()),
        ),
        (
            "gravity_on",
            column(Some(1e4), 1.0, None, FloorSpec::Specular, lid()),
        ),
        ("floor_specular", warm(FloorSpec::Specular)),
        (
            "floor_inelastic_rw1",
            warm(FloorSpec::Inelastic { restitution: 1.0 }),
        ),
        (
            "floor_maxwell_half",
            warm(FloorSpec::Maxwell {
                temperature: 1.0,
                accommodation: 0.5,
            }),
        ),
        ("floor_thermal", warm(thermal())),
        ("elastic", column(Some(250.0), 1.0, None, thermal(), open())),
        (
            "r_0.999",
            column(Some(250.0), 0.999, None, thermal(), open()),
        ),
        ("paper", column(Some(250.0), 0.9, None, thermal(), open())),
        (
            "paper_tc",
            column(Some(250.0), 0.9, Some(1e-7), thermal(), open()),
        ),
    ]
}

/// The paper scene (no TC guard) run from the state of `paper_tc`.
const PAPER_FROM_TC: &str = "paper_from_tc";

/// Observable cases on the paper scene: name and spec (None: `()`).
fn observable_cases() -> Vec<(&'static str, Option<ObservablesSpec>)> {
    let with = |f: fn(&mut ObservablesSpec)| {
        let mut s = ObservablesSpec::nothing();
        f(&mut s);
        Some(s)
    };
    vec![
        ("obs_unit", None),
        ("obs_none", Some(ObservablesSpec::nothing())),
        ("obs_profiles", with(|s| s.profiles.enabled = true)),
        ("obs_vx_pdf", with(|s| s.vx_pdf.enabled = true)),
        (
            "obs_correlation",
            with(|s| s.velocity_correlation.enabled = true),
        ),
        ("obs_events", with(|s| s.events.enabled = true)),
        ("obs_time_series", with(|s| s.time_series.enabled = true)),
        (
            "obs_surface",
            with(|s| s.surface = Some(Default::default())),
        ),
        ("obs_holes", with(|s| s.holes = Some(Default::default()))),
        (
            "obs_displacement",
            with(|s| s.displacement = Some(Default::default())),
        ),
        (
            "obs_current",
            with(|s| s.current = Some(Default::default())),
        ),
    ]
}

#[inline(never)]
fn measured<O: Observer>(sim: &mut dyn Simulation<O>, events: u64) {
    sim.advance(Limits {
        max_events: events,
        ..Limits::default()
    })
    .expect("run");
}

fn report<O: Observer>(case: &str, sim: &mut dyn Simulation<O>, events: u64) {
    let c0 = sim.counters();
    measured(sim, events);
    let c1 = sim.counters();
    println!(
        "{case}: {} events, {} collisions, {} crossings, {} TC activations",
        c1.events - c0.events,
        c1.collisions - c0.collisions,
        c1.cell_crossings - c0.cell_crossings,
        c1.tc_activations - c0.tc_activations
    );
}

fn load(dir: &str, name: &str) -> Checkpoint {
    let s = std::fs::read_to_string(format!("{dir}/{name}.json")).expect("run prepare first");
    serde_json::from_str(&s).expect("checkpoint")
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    match a.get(1).map(String::as_str) {
        Some("list") => {
            for (name, _) in scenes() {
                println!("{name}");
            }
            println!("{PAPER_FROM_TC}");
            for (name, _) in observable_cases() {
                println!("{name}");
            }
        }
        Some("prepare") => {
            for (name, scene) in scenes() {
                let mut sim = build(&scene, None, ()).expect("build");
                let cpp = if name.starts_with("gravity") || name.starts_with("floor") {
                    50.0
                } else {
                    100.0
                };
                sim.advance(Limits {
                    until_collisions: (cpp * 4000.0) as u64,
                    ..Limits::default()
                })
                .expect("relax");
                let json = serde_json::to_string(&sim.checkpoint()).expect("json");
                std::fs::write(format!("{}/{name}.json", a[2]), json).expect("write");
            }
        }
        Some("run") => {
            let (dir, case) = (&a[2], a[3].as_str());
            let events: u64 = a[4].parse().expect("events");
            if let Some((_, scene)) = scenes().into_iter().find(|(n, _)| *n == case) {
                let mut sim = restore(&scene, &load(dir, case), ()).expect("restore");
                return report(case, sim.as_mut(), events);
            }
            if case == PAPER_FROM_TC {
                // The paper scene from paper_tc's state: where the guard does
                // not act, the same trajectory as paper_tc, so the difference
                // of the two counts is the guard's bookkeeping alone.
                let ck = Checkpoint {
                    last_collision: None,
                    ..load(dir, "paper_tc")
                };
                let (_, paper) = scenes()
                    .into_iter()
                    .find(|(n, _)| *n == "paper")
                    .expect("the paper case");
                let mut sim = restore(&paper, &ck, ()).expect("restore");
                return report(case, sim.as_mut(), events);
            }
            let (_, spec) = observable_cases()
                .into_iter()
                .find(|(n, _)| *n == case)
                .expect("unknown case (see `list`)");
            let scene = scenes().remove(8).1;
            let ck = load(dir, "paper");
            let Some(spec) = spec else {
                let mut sim = restore(&scene, &ck, ()).expect("restore");
                sim.start_observing(1.0);
                return report(case, sim.as_mut(), events);
            };
            let info = restore(&scene, &ck, ()).expect("restore").info();
            let obs = Observables::new(&spec, &info).expect("spec");
            if obs.wants_events() {
                let mut sim = restore(&scene, &ck, obs).expect("restore");
                sim.start_observing(1.0);
                report(case, sim.as_mut(), events);
            } else {
                let mut sim = restore(&scene, &ck, SamplesOnly(obs)).expect("restore");
                sim.start_observing(1.0);
                report(case, sim.as_mut(), events);
            }
        }
        _ => eprintln!("effects_count list | prepare DIR | run DIR CASE EVENTS"),
    }
}

//! "Simulate only the effects a scene calls for": what each effect and each
//! observable costs, in events per second.
//!
//! Each pair of cases is chosen so that switching the effect off leaves the
//! dynamics statistically (nearly) the same, so the difference is the cost
//! of the effect itself:
//! - gravity: an elastic gas in a lidded column with a specular floor,
//!   g = 0 against Lambda = 1e4 (a barely stratified gas);
//! - floor rule: elastic disks at T = 1 over a thermal (T_w = 1), Maxwell,
//!   inelastic (r_w = 1) and specular floor (the same equilibrium);
//! - inelasticity: the paper's column at Lambda = 250 with r = 1 and
//!   r = 0.999;
//! - TC guard: the paper's column (r = 0.9) without and with t_c = 1e-7,
//!   both from one state: at r = 0.9 the guard almost never acts (once in
//!   the 400 000 collisions of the relaxation), so the two run the same
//!   trajectory and differ by the guard's bookkeeping on every collision;
//! - observables: the paper's column at Lambda = 250 sampled every tau,
//!   with the `()` observer, with `Observables` with nothing on, and with one
//!   measurement on at a time.

use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use edisks::engine::{
    Checkpoint, FloorSpec, Limits, Observer, Scene, Simulation, TopSpec, build, restore,
};
use edisks::observables::{Observables, ObservablesSpec, SamplesOnly};

/// Events per timed iteration.
#[path = "common/effect_scenes.rs"]
mod effect_scenes;
use effect_scenes::column;

/// The allocator the `edisks` binary runs with.
#[global_allocator]
static ALLOC: edisks::memory::HugePageAlloc = edisks::memory::HugePageAlloc;

const PER: u64 = 100_000;

fn thermal() -> FloorSpec {
    FloorSpec::Thermal { temperature: 1.0 }
}

fn paper(r: f64, tc: Option<f64>) -> Scene {
    column(Some(250.0), r, tc, thermal(), TopSpec::Open)
}

/// Relaxes `scene` for `cpp` collisions per particle and returns its state.
fn relaxed_state(scene: &Scene, cpp: f64) -> Checkpoint {
    let mut sim = build(scene, None, ()).expect("build");
    let n = sim.info().n as f64;
    sim.advance(Limits {
        until_collisions: (cpp * n) as u64,
        ..Limits::default()
    })
    .expect("relax");
    sim.checkpoint()
}

fn time_events<O: Observer>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    sim: &mut dyn Simulation<O>,
) {
    g.bench_function(id, |b| {
        b.iter_custom(|iters| {
            let t = Instant::now();
            for _ in 0..iters {
                sim.advance(Limits {
                    max_events: PER,
                    ..Limits::default()
                })
                .expect("run");
            }
            t.elapsed()
        })
    });
}

fn group<'a>(
    c: &'a mut Criterion,
    name: &str,
) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group(name);
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    g.throughput(Throughput::Elements(PER));
    g
}

/// Each scene relaxed from its own start, then timed with the `()` observer.
fn scenes(c: &mut Criterion, name: &str, cases: &[(&str, Scene)], cpp: f64) {
    let mut g = group(c, name);
    for (label, scene) in cases {
        let ck = relaxed_state(scene, cpp);
        let mut sim = restore(scene, &ck, ()).expect("restore");
        time_events(&mut g, BenchmarkId::from_parameter(label), sim.as_mut());
    }
    g.finish();
}

fn gravity(c: &mut Criterion) {
    let lid = || TopSpec::Lid { height: 60.0 };
    let specular = || FloorSpec::Specular;
    scenes(
        c,
        "effect_gravity",
        &[
            ("off", column(None, 1.0, None, specular(), lid())),
            (
                "on_lambda_1e4",
                column(Some(1e4), 1.0, None, specular(), lid()),
            ),
        ],
        50.0,
    );
}

fn floor_rule(c: &mut Criterion) {
    let f = |floor| column(Some(250.0), 1.0, None, floor, TopSpec::Open);
    scenes(
        c,
        "effect_floor_rule",
        &[
            ("specular", f(FloorSpec::Specular)),
            (
                "inelastic_rw1",
                f(FloorSpec::Inelastic { restitution: 1.0 }),
            ),
            (
                "maxwell_half",
                f(FloorSpec::Maxwell {
                    temperature: 1.0,
                    accommodation: 0.5,
                }),
            ),
            ("thermal", f(thermal())),
        ],
        50.0,
    );
}

fn inelasticity(c: &mut Criterion) {
    scenes(
        c,
        "effect_inelasticity",
        &[
            ("elastic", paper(1.0, None)),
            ("r_0.999", paper(0.999, None)),
        ],
        100.0,
    );
}

/// Both cases from one state: a guard that does not act leaves the
/// trajectory unchanged, so the two run the same events bit for bit
/// (checked here over ten timed stretches before timing) and differ only
/// by the guard's bookkeeping.
fn tc_guard(c: &mut Criterion) {
    let (off, on) = (paper(0.9, None), paper(0.9, Some(1e-7)));
    let ck_on = relaxed_state(&on, 100.0);
    let ck_off = Checkpoint {
        last_collision: None,
        ..ck_on.clone()
    };
    {
        let mut a = restore(&off, &ck_off, ()).expect("restore");
        let mut b = restore(&on, &ck_on, ()).expect("restore");
        let acted = b.counters().tc_activations;
        for sim in [&mut a, &mut b] {
            sim.advance(Limits {
                max_events: 10 * PER,
                ..Limits::default()
            })
            .expect("run");
        }
        assert_eq!(b.counters().tc_activations, acted, "the guard acted");
        assert_eq!(
            a.checkpoint().disks,
            b.checkpoint().disks,
            "trajectories differ"
        );
    }
    let mut g = group(c, "effect_tc_guard");
    let mut sim = restore(&off, &ck_off, ()).expect("restore");
    time_events(&mut g, BenchmarkId::from_parameter("off"), sim.as_mut());
    let mut sim = restore(&on, &ck_on, ()).expect("restore");
    time_events(&mut g, BenchmarkId::from_parameter("tc_1e-7"), sim.as_mut());
    g.finish();
}

fn observables(c: &mut Criterion) {
    let scene = paper(0.9, None);
    let ck = relaxed_state(&scene, 100.0);
    let mut g = group(c, "effect_observables");
    {
        let mut sim = restore(&scene, &ck, ()).expect("restore");
        sim.start_observing(1.0);
        time_events(&mut g, BenchmarkId::from_parameter("unit"), sim.as_mut());
    }
    let mut cases: Vec<(&str, ObservablesSpec)> = vec![("none", ObservablesSpec::nothing())];
    let with = |f: fn(&mut ObservablesSpec)| {
        let mut s = ObservablesSpec::nothing();
        f(&mut s);
        s
    };
    cases.push(("scalars_profiles", with(|s| s.profiles.enabled = true)));
    cases.push(("vx_pdf", with(|s| s.vx_pdf.enabled = true)));
    cases.push((
        "vx_pdf_fit",
        with(|s| {
            s.vx_pdf.enabled = true;
            s.fit.enabled = true;
            s.profiles.enabled = true;
        }),
    ));
    cases.push((
        "velocity_correlation",
        with(|s| s.velocity_correlation.enabled = true),
    ));
    cases.push(("events", with(|s| s.events.enabled = true)));
    cases.push(("time_series", with(|s| s.time_series.enabled = true)));
    cases.push(("surface", with(|s| s.surface = Some(Default::default()))));
    cases.push(("holes", with(|s| s.holes = Some(Default::default()))));
    cases.push((
        "displacement",
        with(|s| s.displacement = Some(Default::default())),
    ));
    cases.push(("current", with(|s| s.current = Some(Default::default()))));
    let info = restore(&scene, &ck, ()).expect("restore").info();
    for (label, spec) in cases {
        let obs = Observables::new(&spec, &info).expect("spec");
        if obs.wants_events() {
            let mut sim = restore(&scene, &ck, obs).expect("restore");
            sim.start_observing(1.0);
            time_events(&mut g, BenchmarkId::from_parameter(label), sim.as_mut());
        } else {
            let mut sim = restore(&scene, &ck, SamplesOnly(obs)).expect("restore");
            sim.start_observing(1.0);
            time_events(&mut g, BenchmarkId::from_parameter(label), sim.as_mut());
        }
    }
    g.finish();
}

criterion_group!(
    benches,
    gravity,
    floor_rule,
    inelasticity,
    tc_guard,
    observables
);
criterion_main!(benches);

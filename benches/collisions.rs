//! Collisions and events per second of the engine, one core, from relaxed
//! states: the paper's system (N = 4000, N_w = 200, r = 0.9, thermal floor,
//! open top) at Lambda = 181.8, 250 and 666.7, and the elastic periodic box
//! at packing fraction 0.5 with N = 4e3, 1e5 and 1e6.
//!
//! Each case is built and relaxed once (outside the measurement); the
//! iterations then continue the same steady-state run. `events` iterations
//! run a fixed number of events, `collisions` iterations a fixed number of
//! disk-disk collisions, so criterion's throughput is events/s or
//! collisions/s directly.

use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use edisks::engine::{Limits, Scene, Simulation, build};

/// The allocator the `edisks` binary runs with.
#[global_allocator]
static ALLOC: edisks::memory::HugePageAlloc = edisks::memory::HugePageAlloc;

fn column(lambda: f64) -> Scene {
    Scene::paper(lambda)
}

fn elastic_box(n: usize) -> Scene {
    Scene::periodic(n, 0.5, 1.0)
}

/// Builds `scene` and relaxes it for `cpp` collisions per particle.
fn relaxed(scene: &Scene, cpp: f64) -> Box<dyn Simulation<()>> {
    let mut sim = build(scene, None, ()).expect("build");
    let n = sim.info().n as f64;
    let t = Instant::now();
    sim.advance(Limits {
        until_collisions: (cpp * n) as u64,
        ..Limits::default()
    })
    .expect("relax");
    eprintln!(
        "  relaxed N = {} for {cpp} collisions per particle in {:.1} s",
        n,
        t.elapsed().as_secs_f64()
    );
    sim
}

/// Events and collisions per second of one relaxed system.
fn measure(c: &mut Criterion, group: &str, label: &str, sim: &mut dyn Simulation<()>, per: u64) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(4));
    g.throughput(Throughput::Elements(per));
    g.bench_function(BenchmarkId::new("events", label), |b| {
        b.iter_custom(|iters| {
            let t = Instant::now();
            for _ in 0..iters {
                sim.advance(Limits {
                    max_events: per,
                    ..Limits::default()
                })
                .expect("run");
            }
            t.elapsed()
        })
    });
    g.bench_function(BenchmarkId::new("collisions", label), |b| {
        b.iter_custom(|iters| {
            let t = Instant::now();
            for _ in 0..iters {
                let until = sim.counters().collisions + per;
                sim.advance(Limits {
                    until_collisions: until,
                    ..Limits::default()
                })
                .expect("run");
            }
            t.elapsed()
        })
    });
    g.finish();
    let a = sim.audit();
    assert!(a.min_pair_distance > 1.0 - 1e-9, "overlap: {a:?}");
}

fn paper_system(c: &mut Criterion) {
    for lambda in [181.8, 250.0, 666.7] {
        let mut sim = relaxed(&column(lambda), 300.0);
        measure(
            c,
            "paper_system_n4000",
            &format!("lambda_{lambda}"),
            sim.as_mut(),
            200_000,
        );
    }
}

fn elastic_boxes(c: &mut Criterion) {
    for (n, cpp, per) in [
        (4_000, 20.0, 200_000),
        (100_000, 5.0, 500_000),
        (1_000_000, 2.0, 1_000_000),
    ] {
        let mut sim = relaxed(&elastic_box(n), cpp);
        measure(
            c,
            "elastic_box_phi0.5",
            &format!("n_{n}"),
            sim.as_mut(),
            per,
        );
    }
}

criterion_group!(benches, paper_system, elastic_boxes);
criterion_main!(benches);

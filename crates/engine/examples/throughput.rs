//! Quick timing of the paper's system: `cargo run --release --example throughput -- LAMBDA EVENTS`.

use std::time::Instant;

use edisks_engine::{Limits, Scene, build};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let lambda: f64 = args.get(1).map_or(250.0, |s| s.parse().expect("lambda"));
    let events: u64 = args
        .get(2)
        .map_or(10_000_000, |s| s.parse().expect("events"));
    let scene = Scene::paper(lambda);
    let mut sim = build(&scene, None, ()).expect("build");
    let t0 = Instant::now();
    sim.advance(Limits {
        max_events: events / 2,
        ..Limits::default()
    })
    .expect("relax");
    let c0 = sim.counters();
    let t1 = Instant::now();
    sim.advance(Limits {
        max_events: events / 2,
        ..Limits::default()
    })
    .expect("run");
    let c1 = sim.counters();
    let dt = t1.elapsed().as_secs_f64();
    let a = sim.audit();
    println!(
        "lambda {lambda}: relax {:.1}s; {:.3e} events/s, {:.3e} collisions/s; cpp {:.1}; floor {} ; t {:.1}; audit {:?}",
        (t1 - t0).as_secs_f64(),
        (c1.events - c0.events) as f64 / dt,
        (c1.collisions - c0.collisions) as f64 / dt,
        c1.collisions as f64 / 4000.0,
        c1.floor_hits,
        sim.time(),
        a
    );
    println!("{c1:?}");
}

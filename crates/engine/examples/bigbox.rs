//! The elastic box at phi = 0.5 and large N, engine only:
//! `cargo run --release --example bigbox -- N EVENTS [SIDE]`. The box is
//! SIDE x SIDE (default sqrt(N pi / 2), phi = 0.5; `edisks run` with
//! `box.width = 3963.327` at N = 1e7 is the case of docs/perf.md, "Large N
//! end to end", whose lattice puts disks a rounding error from cell
//! walls). Prints the build time, then the event and collision rates over
//! EVENTS events.

use std::time::Instant;

use edisks_engine::{Limits, Scene, build};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map_or(1_000_000, |s| s.parse().expect("n"));
    let events: u64 = args
        .get(2)
        .map_or(2_000_000, |s| s.parse().expect("events"));
    let side: f64 = args.get(3).map_or_else(
        || (n as f64 * std::f64::consts::PI / 2.0).sqrt(),
        |s| s.parse().expect("side"),
    );
    let scene = Scene::periodic_box(n, side, side);
    let t0 = Instant::now();
    let mut sim = build(&scene, None, ()).expect("build");
    let t1 = Instant::now();
    sim.advance(Limits {
        max_events: events,
        ..Limits::default()
    })
    .expect("run");
    let dt = t1.elapsed().as_secs_f64();
    let c = sim.counters();
    println!(
        "n {n}: build {:.1}s; {:.3e} events/s, {:.3e} collisions/s over {:.1}s; t {:.4}",
        (t1 - t0).as_secs_f64(),
        c.events as f64 / dt,
        c.collisions as f64 / dt,
        dt,
        sim.time(),
    );
}

//! Repeatable profiling runs from saved relaxed states.
//!
//! `profile relax column LAMBDA CPP OUT.json`: the paper's system (N = 4000,
//! r = 0.9) relaxed for CPP collisions per particle, saved as a checkpoint.
//! `profile relax box N CPP OUT.json`: the elastic periodic box at packing
//! fraction 0.5. `profile run column LAMBDA|box N IN.json EVENTS`: restores
//! the checkpoint and runs EVENTS events (the part to measure with
//! `valgrind --tool=callgrind --toggle-collect='*sim_impl*::advance'`;
//! `'*advance*'` would also match `CalendarQueue::advance` and switch
//! counting off inside it).
//! `profile fresh column LAMBDA|box N EVENTS`: builds from the lattice and
//! runs EVENTS events, then prints the peak resident memory per disk.

use std::time::Instant;

use edisks_engine::{Checkpoint, Limits, Scene, build, restore};

#[global_allocator]
static ALLOC: edisks_memory::HugePageAlloc = edisks_memory::HugePageAlloc;

fn column(lambda: f64) -> Scene {
    Scene::paper(lambda)
}

fn elastic_box(n: usize) -> Scene {
    Scene::periodic(n, 0.5, 1.0)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage = "profile relax|run column LAMBDA|box N CPP|IN.json OUT.json|EVENTS";
    assert!(a.len() == 6 || (a.len() == 5 && a[1] == "fresh"), "{usage}");
    let mut scene = match a[2].as_str() {
        "column" => column(a[3].parse().expect("lambda")),
        "box" => elastic_box(a[3].parse().expect("n")),
        _ => panic!("{usage}"),
    };
    // EDISKS_CELL = cell size: the run starts from the synchronised state
    // of the checkpoint on a grid of that cell size.
    let cell: Option<f64> = std::env::var("EDISKS_CELL")
        .ok()
        .map(|c| c.parse().expect("cell"));
    match a[1].as_str() {
        "relax" => {
            let cpp: f64 = a[4].parse().expect("cpp");
            let mut sim = build(&scene, None, ()).expect("build");
            let n = sim.info().n as f64;
            let t = Instant::now();
            sim.advance(Limits {
                until_collisions: (cpp * n) as u64,
                ..Limits::default()
            })
            .expect("relax");
            let ck = sim.checkpoint();
            std::fs::write(&a[5], serde_json::to_string(&ck).expect("json")).expect("write");
            eprintln!(
                "relaxed in {:.1} s: {:?}",
                t.elapsed().as_secs_f64(),
                sim.counters()
            );
        }
        "run" => {
            let ck: Checkpoint =
                serde_json::from_str(&std::fs::read_to_string(&a[4]).expect("read"))
                    .expect("checkpoint");
            let events: u64 = a[5].parse().expect("events");
            let mut sim = match cell {
                Some(c) => {
                    scene.run.cell_size = c;
                    build(&scene, Some(&ck), ()).expect("build")
                }
                None => restore(&scene, &ck, ()).expect("restore"),
            };
            let c0 = sim.counters();
            let q0 = sim.queue_counts();
            let t = Instant::now();
            sim.advance(Limits {
                max_events: events,
                ..Limits::default()
            })
            .expect("run");
            let dt = t.elapsed().as_secs_f64();
            let c1 = sim.counters();
            let ev = (c1.events - c0.events) as f64;
            let col = (c1.collisions - c0.collisions) as f64;
            let cross = (c1.cell_crossings - c0.cell_crossings) as f64;
            let floor = (c1.floor_hits - c0.floor_hits) as f64;
            let q1 = sim.queue_counts();
            let stale = (q1.dropped + q1.orphaned - q0.dropped - q0.orphaned) as f64;
            println!(
                "{:.3e} events/s, {:.3e} collisions/s; per event: collisions {:.3}, crossings {:.3}, floor {:.3}, stale (dropped + orphaned) {:.3}; min pair {:.12}",
                ev / dt,
                col / dt,
                col / ev,
                cross / ev,
                floor / ev,
                stale / ev,
                sim.audit().min_pair_distance
            );
            // A hash of the final state's bits: equal hashes before and
            // after a change show that the trajectory is unchanged.
            let ck = sim.checkpoint();
            let h = ck.state_hash();
            println!("state hash {h:016x}, counters {:?}", ck.counters);
        }
        "fresh" => {
            // Built from the lattice, no checkpoint: peak RSS per disk.
            let events: u64 = a[4].parse().expect("events");
            let mut sim = build(&scene, None, ()).expect("build");
            sim.advance(Limits {
                max_events: events,
                ..Limits::default()
            })
            .expect("run");
            let n = sim.info().n as f64;
            let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
            for key in ["VmHWM", "VmRSS"] {
                if let Some(l) = status.lines().find(|l| l.starts_with(key)) {
                    let kb: f64 = l
                        .split_whitespace()
                        .nth(1)
                        .and_then(|x| x.parse().ok())
                        .unwrap_or(f64::NAN);
                    println!("{key} {kb} kB = {:.1} bytes per disk", kb * 1024.0 / n);
                }
            }
        }
        _ => panic!("{usage}"),
    }
}

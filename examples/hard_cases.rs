//! The long versions of the hard-case and done-when checks, too long for CI:
//!
//! ```sh
//! cargo run --release --example hard_cases -- all          # everything below but the 1e9 run
//! cargo run --release --example hard_cases -- elastic-box  # 1e7 events, energy to 1e-10
//! cargo run --release --example hard_cases -- paper        # N = 4000, Lambda = 250, 1e7 events
//! cargo run --release --example hard_cases -- dense-bed    # Lambda = 25, 1e8 events
//! cargo run --release --example hard_cases -- long 10      # 1e9 events, re-based every 10 tau
//! cargo run --release --example hard_cases -- long 1000    # the same, every 1000 tau: compare the rates
//! ```
//!
//! Each prints what it measured and exits non-zero if a check fails.

use std::time::Instant;

use edisks::engine::{Limits, Scene, Simulation, build};

/// Runs `events` in `chunks`, auditing after each; returns the worst values.
fn audited(sim: &mut dyn Simulation<()>, events: u64, chunks: u64, name: &str) -> (f64, f64, f64) {
    let t = Instant::now();
    let (mut min_d, mut e_err, mut p_err) = (f64::INFINITY, 0.0f64, 0.0f64);
    for _ in 0..chunks {
        sim.advance(Limits {
            max_events: events / chunks,
            ..Limits::default()
        })
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let a = sim.audit();
        assert!(a.all_finite, "{name}: non-finite state");
        min_d = min_d.min(a.min_pair_distance);
        e_err = e_err.max(a.energy_ledger_error);
        p_err = p_err.max(a.momentum_ledger_error);
    }
    let c = sim.counters();
    println!(
        "{name}: {} events, {} collisions, t = {:.1}, {:.1} s; min pair distance {:.15}, worst energy ledger {e_err:.2e}, momentum {p_err:.2e}",
        c.events,
        c.collisions,
        sim.time(),
        t.elapsed().as_secs_f64(),
        min_d
    );
    (min_d, e_err, p_err)
}

fn check(ok: bool, what: &str) -> bool {
    println!("  {} {what}", if ok { "PASS" } else { "FAIL" });
    ok
}

fn elastic(ok: &mut bool) {
    let mut sim = build(&Scene::periodic(4000, 0.5, 1.0), None, ()).expect("build");
    let (d, e, p) = audited(
        sim.as_mut(),
        10_000_000,
        20,
        "elastic box N = 4000, phi = 0.5",
    );
    *ok &= check(d >= 1.0 - 1e-9, "no overlap");
    *ok &= check(e < 1e-10, "energy conserved to 1e-10 relative");
    *ok &= check(p < 1e-10, "momentum conserved to 1e-10 relative");
}

fn paper(ok: &mut bool) {
    let mut sim = build(&Scene::paper(250.0), None, ()).expect("build");
    let (d, e, p) = audited(
        sim.as_mut(),
        10_000_000,
        20,
        "paper's system N = 4000, Lambda = 250",
    );
    *ok &= check(d >= 1.0 - 1e-9, "no overlap");
    *ok &= check(e < 1e-9 && p < 1e-9, "ledgers close to 1e-9 relative");
}

fn dense(ok: &mut bool) {
    let mut sim = build(&Scene::paper(25.0), None, ()).expect("build");
    let (d, e, p) = audited(
        sim.as_mut(),
        100_000_000,
        100,
        "dense bed N = 4000, Lambda = 25",
    );
    *ok &= check(d >= 1.0 - 1e-9, "no overlap");
    *ok &= check(e < 1e-9 && p < 1e-9, "ledgers close to 1e-9 relative");
}

/// One long run with the time origin re-based every `interval` tau: prints
/// the collision rate with a batch-means error (20 batches), so that two
/// runs with different intervals can be compared (trajectories diverge by
/// chaos; statistics must not).
fn long(interval: f64, events: u64) {
    let mut s = Scene::paper(250.0);
    s.run.rebase_interval = interval;
    let mut sim = build(&s, None, ()).expect("build");
    sim.advance(Limits {
        max_events: 10_000_000,
        ..Limits::default()
    })
    .expect("relax");
    let batches = 20;
    let mut rates = Vec::new();
    let t = Instant::now();
    for _ in 0..batches {
        let (c0, t0) = (sim.counters().collisions, sim.time());
        audited(
            sim.as_mut(),
            events / batches,
            5,
            &format!("rebase every {interval} tau"),
        );
        rates.push((sim.counters().collisions - c0) as f64 / (sim.time() - t0));
    }
    let m = rates.iter().sum::<f64>() / batches as f64;
    let var = rates.iter().map(|r| (r - m).powi(2)).sum::<f64>() / (batches - 1) as f64;
    println!(
        "long run, rebase every {interval} tau: {} events in {:.0} s, {} rebasings; collision rate {m:.3} +- {:.3} per tau",
        sim.counters().events,
        t.elapsed().as_secs_f64(),
        sim.counters().rebases,
        (var / batches as f64).sqrt()
    );
}

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let mut ok = true;
    match what.as_str() {
        "elastic-box" => elastic(&mut ok),
        "paper" => paper(&mut ok),
        "dense-bed" => dense(&mut ok),
        "long" => {
            let interval = std::env::args()
                .nth(2)
                .map_or(100.0, |a| a.parse().expect("interval"));
            let events = std::env::args()
                .nth(3)
                .map_or(1_000_000_000, |a| a.parse().expect("events"));
            long(interval, events)
        }
        "all" => {
            elastic(&mut ok);
            paper(&mut ok);
            dense(&mut ok);
        }
        other => {
            eprintln!("unknown check {other}: elastic-box, paper, dense-bed, long, all");
            std::process::exit(2);
        }
    }
    std::process::exit(if ok { 0 } else { 1 });
}

//! The long versions of the hard-case and done-when checks, too long for CI:
//!
//! ```sh
//! cargo run --release --example hard_cases -- all          # everything below but the 1e9 run
//! cargo run --release --example hard_cases -- elastic-box  # 1e7 events, energy to 1e-10
//! cargo run --release --example hard_cases -- paper        # N = 4000, Lambda = 250, 1e7 events
//! cargo run --release --example hard_cases -- dense-bed    # Lambda = 25, 1e8 events
//! cargo run --release --example hard_cases -- long         # 1e9 events, two re-basing intervals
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

fn long(ok: &mut bool) {
    // The same scene with the time origin re-based every 10 tau and every
    // 1000 tau: trajectories diverge (chaos), statistics must not.
    let mut means = Vec::new();
    for interval in [10.0, 1000.0] {
        let mut s = Scene::paper(250.0);
        s.run.rebase_interval = interval;
        let mut sim = build(&s, None, ()).expect("build");
        sim.advance(Limits {
            max_events: 10_000_000,
            ..Limits::default()
        })
        .expect("relax");
        let (c0, t0) = (sim.counters().collisions, sim.time());
        audited(
            sim.as_mut(),
            1_000_000_000,
            100,
            &format!("1e9 events, rebase every {interval} tau"),
        );
        let rate = (sim.counters().collisions - c0) as f64 / (sim.time() - t0);
        println!("  collision rate {rate:.3} per tau");
        means.push(rate);
    }
    let rel = (means[0] - means[1]).abs() / means[0];
    *ok &= check(
        rel < 0.02,
        &format!("collision rates agree within 2% ({rel:.4})"),
    );
}

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let mut ok = true;
    match what.as_str() {
        "elastic-box" => elastic(&mut ok),
        "paper" => paper(&mut ok),
        "dense-bed" => dense(&mut ok),
        "long" => long(&mut ok),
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

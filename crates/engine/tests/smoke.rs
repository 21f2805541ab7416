//! End-to-end checks of the engine on small systems.

use edisks_engine::{Limits, Scene, Simulation, build};

fn elastic_box(n: usize, phi: f64) -> Scene {
    Scene::periodic(n, phi, 1.0)
}

fn column(nw: f64, nh: f64, lambda: f64, r: f64) -> Scene {
    Scene::column(nw, nh, lambda, r)
}

/// Runs ten chunks of 50,000 events, auditing after each: no overlap, no
/// disk inside the floor, finite values, ledgers within `ledger_tol`.
fn run_audited(sim: &mut dyn Simulation<()>, ledger_tol: f64) {
    for _ in 0..10 {
        sim.advance(Limits {
            max_events: 50_000,
            ..Limits::default()
        })
        .unwrap();
        let a = sim.audit();
        assert!(a.all_finite);
        assert!(
            a.min_pair_distance > 1.0 - 1e-9,
            "overlap: {}",
            a.min_pair_distance
        );
        assert!(
            a.floor_penetration > -1e-9,
            "floor: {}",
            a.floor_penetration
        );
        assert!(
            a.energy_ledger_error < ledger_tol,
            "energy error {}",
            a.energy_ledger_error
        );
        assert!(
            a.momentum_ledger_error < ledger_tol,
            "momentum error {}",
            a.momentum_ledger_error
        );
    }
}

#[test]
fn elastic_box_conserves_energy_and_never_overlaps() {
    let mut sim = build(&elastic_box(400, 0.5), None, ()).unwrap();
    run_audited(sim.as_mut(), 1e-12);
    let c = sim.counters();
    assert!(c.collisions > 100_000, "{c:?}");
}

#[test]
fn ihshg_column_ledgers_close() {
    let mut sim = build(&column(20.0, 10.0, 50.0, 0.9), None, ()).unwrap();
    run_audited(sim.as_mut(), 1e-9);
    let c = sim.counters();
    println!("{c:?} t = {}", sim.time());
    assert!(c.floor_hits > 0 && c.collisions > 0);
}

#[test]
fn time_limit_is_met_exactly_even_when_stale_entries_precede_it() {
    let scene = elastic_box(100, 0.4);
    let mut sim = build(&scene, None, ()).unwrap();
    for k in 1..=200 {
        let t = k as f64 * 0.05;
        let stop = sim
            .advance(Limits {
                until_time: t,
                ..Limits::default()
            })
            .unwrap();
        assert_eq!(stop, edisks_engine::Stop::Time);
        assert_eq!(sim.time(), t, "overshot the limit at step {k}");
    }
}

/// Records the time of every sample, collision and wall contact in the
/// order the engine reports them.
#[derive(Default)]
struct Chronicle {
    times: Vec<(char, f64)>,
}

impl edisks_engine::Observer for Chronicle {
    const WANTS_EVENTS: bool = true;
    fn sample(&mut self, s: &edisks_engine::Snapshot<'_>) {
        self.times.push(('s', s.time));
    }
    fn collision(&mut self, c: &edisks_engine::CollisionRecord) {
        self.times.push(('c', c.time));
    }
    fn wall(&mut self, w: &edisks_engine::WallRecord) {
        self.times.push(('w', w.time));
    }
}

#[test]
fn samples_due_before_an_event_are_taken_before_it() {
    // Regression: with a stale queue entry at the head, the loop processed
    // the next valid event and only then took the samples due before it,
    // moving the disks it changed backwards along their new velocities.
    // Sampling often in a dense inelastic column makes stale heads common.
    let mut sim = build(&column(20.0, 10.0, 50.0, 0.9), None, Chronicle::default()).unwrap();
    sim.advance(Limits {
        max_events: 20_000,
        ..Limits::default()
    })
    .unwrap();
    sim.start_observing(0.003);
    sim.advance(Limits {
        max_events: 200_000,
        ..Limits::default()
    })
    .unwrap();
    let times = &sim.observer().times;
    let samples = times.iter().filter(|(k, _)| *k == 's').count();
    assert!(samples > 1000, "{samples} samples");
    for w in times.windows(2) {
        assert!(w[0].1 <= w[1].1, "{:?} reported before {:?}", w[0], w[1]);
    }
}

/// Large systems prefetch for the next events (`lookahead.rs`, from 50,000
/// disks): that path must stay exact too.
#[test]
fn large_box_with_lookahead_conserves_energy_and_never_overlaps() {
    let mut sim = build(&elastic_box(60_000, 0.5), None, ()).unwrap();
    run_audited(sim.as_mut(), 1e-12);
}

//! Hard cases stay numerically stable: no overlap, every value finite, the
//! ledgers closing, and time advancing at a bounded event rate. The long
//! versions of these runs are `cargo run --release --example hard_cases`.

mod support;

use edisks::engine::{EngineError, Limits, Observer, Simulation, Snapshot, WallRecord, build};
use support::{assert_sound, column, periodic_box, state};

/// Runs `events` in chunks, checking soundness after each; returns the
/// events processed per unit of simulated time.
fn run_checked<O: Observer>(sim: &mut dyn Simulation<O>, events: u64, what: &str) -> f64 {
    let t0 = sim.time();
    let e0 = sim.counters().events;
    for _ in 0..10 {
        sim.advance(Limits {
            max_events: events / 10,
            ..Limits::default()
        })
        .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_sound(sim, what);
    }
    let rate = (sim.counters().events - e0) as f64 / (sim.time() - t0);
    let n = sim.info().n as f64;
    // A stall shows as events piling up while time stands still.
    assert!(
        rate.is_finite() && rate < 1e5 * n,
        "{what}: {rate:e} events per tau for {n} disks"
    );
    rate
}

#[test]
fn grazing_pairs_touch_or_miss_without_overlap() {
    let scene = periodic_box(2, 50.0, 50.0);
    for (k, b) in [1.0 - 1e-12, 1.0 - 1e-15, 1.0, 1.0 + 1e-15, 0.999_999, 0.5]
        .into_iter()
        .enumerate()
    {
        let st = state(
            &scene,
            &[[10.0, 25.0], [20.0, 25.0 + b]],
            &[[1.0, 0.0], [-1.0, 0.0]],
        );
        let mut sim = build(&scene, Some(&st), ()).unwrap();
        run_checked(sim.as_mut(), 20_000, &format!("grazing case {k} (b = {b})"));
        // Below 1e-12 of grazing the contact is within round-off of a miss either way.
        assert!(
            sim.counters().collisions > 0 || b >= 1.0 - 1e-12,
            "case {k}: the pair never collided"
        );
    }
}

#[test]
fn three_disks_touching_at_once_stay_apart() {
    // An equilateral triangle already in contact, squeezed towards its centre.
    let scene = periodic_box(3, 20.0, 20.0);
    let h = 3f64.sqrt() / 2.0;
    let c = [10.0, 10.0 + h / 3.0];
    let r = [[9.5, 10.0], [10.5, 10.0], [10.0, 10.0 + h]];
    let v: Vec<[f64; 2]> = r.iter().map(|p| [c[0] - p[0], c[1] - p[1]]).collect();
    let mut sim = build(&scene, Some(&state(&scene, &r, &v)), ()).unwrap();
    run_checked(sim.as_mut(), 50_000, "touching triangle");
    assert!(sim.counters().collisions >= 3);
}

#[test]
fn newtons_cradle_of_touching_disks_passes_the_impulse() {
    let scene = periodic_box(5, 40.0, 10.0);
    let r: Vec<[f64; 2]> = (0..5).map(|k| [10.0 + k as f64, 5.0]).collect();
    let mut v = vec![[0.0, 0.0]; 5];
    v[0] = [1.0, 0.0];
    let mut sim = build(&scene, Some(&state(&scene, &r, &v)), ()).unwrap();
    sim.advance(Limits {
        until_time: 1.0,
        ..Limits::default()
    })
    .unwrap();
    assert_sound(sim.as_ref(), "cradle");
    let (_, vel, _) = sim.snapshot();
    // Elastic and equal masses: the last disk leaves with the whole velocity.
    assert!(
        (vel[4].x - 1.0).abs() < 1e-12 && vel[..4].iter().all(|u| u.x.abs() < 1e-12),
        "{vel:?}"
    );
}

#[test]
fn rows_started_exactly_in_contact_run() {
    // Rows of 19 disks at pitch exactly 1 (each touches its neighbours), with
    // a gap across the periodic edge and between rows.
    let scene = periodic_box(380, 20.0, 30.0);
    let r: Vec<[f64; 2]> = (0..380)
        .map(|k| [(k % 19) as f64 + 0.5, 1.5 * (k / 19) as f64 + 0.5])
        .collect();
    let v: Vec<[f64; 2]> = (0..380)
        .map(|k| {
            [
                ((k * 7919) % 101) as f64 / 101.0 - 0.5,
                ((k * 104_729) % 97) as f64 / 97.0 - 0.5,
            ]
        })
        .collect();
    let mut sim = build(&scene, Some(&state(&scene, &r, &v)), ()).unwrap();
    run_checked(sim.as_mut(), 200_000, "touching rows");
}

#[test]
fn jammed_ring_of_touching_disks_is_reported_not_hung() {
    // Rows exactly filling the periodic width are rigid rings: hard-disk
    // dynamics is undefined there and collisions pile up at t = 0.
    let scene = periodic_box(400, 20.0, 20.0);
    let r: Vec<[f64; 2]> = (0..400)
        .map(|k| [(k % 20) as f64 + 0.5, (k / 20) as f64 + 0.5])
        .collect();
    let v: Vec<[f64; 2]> = (0..400)
        .map(|k| {
            [
                ((k * 7919) % 101) as f64 / 101.0 - 0.5,
                ((k * 104_729) % 97) as f64 / 97.0 - 0.5,
            ]
        })
        .collect();
    let mut sim = build(&scene, Some(&state(&scene, &r, &v)), ()).unwrap();
    let err = sim
        .advance(Limits {
            max_events: 50_000_000,
            ..Limits::default()
        })
        .unwrap_err();
    assert!(matches!(err, EngineError::Collapse { .. }), "{err}");
    assert_sound(sim.as_ref(), "jammed ring");
}

#[test]
fn dense_bed_under_strong_gravity_stays_sound() {
    let mut sim = build(&column(20.0, 20.0, 25.0, 0.9, None), None, ()).unwrap();
    run_checked(sim.as_mut(), 1_000_000, "Lambda = 25 bed");
}

#[test]
fn near_close_packed_start_stays_sound() {
    // A triangular lattice of pitch 1.02: packing fraction 0.872.
    let scene = periodic_box(400, 20.0 * 1.02, 20.0 * 1.02 * 3f64.sqrt() / 2.0);
    let mut sim = build(&scene, None, ()).unwrap();
    run_checked(sim.as_mut(), 500_000, "packing fraction 0.872");
}

#[test]
fn very_weak_gravity_flights_stay_sound() {
    // Lambda = 1e5: emitted disks fly ~1e5 d above the floor and back.
    let mut sim = build(&column(10.0, 1.0, 1e5, 0.9, None), None, ()).unwrap();
    run_checked(sim.as_mut(), 20_000, "Lambda = 1e5");
    let (r, _, _) = sim.snapshot();
    let top = r.iter().map(|p| p.y).fold(0.0, f64::max);
    assert!(top > 1e3, "nobody flew high: {top}");
}

#[test]
fn rebasing_the_time_origin_changes_nothing_but_round_off() {
    // Early in a run (before chaos amplifies round-off) trajectories with
    // different re-basing intervals agree to round-off.
    let mut a_scene = column(20.0, 5.0, 50.0, 0.9, None);
    let mut b_scene = a_scene.clone();
    a_scene.run.rebase_interval = 0.01;
    b_scene.run.rebase_interval = 1e9;
    let mut a = build(&a_scene, None, ()).unwrap();
    let mut b = build(&b_scene, None, ()).unwrap();
    let t = 0.25;
    a.advance(Limits {
        until_time: t,
        ..Limits::default()
    })
    .unwrap();
    b.advance(Limits {
        until_time: t,
        ..Limits::default()
    })
    .unwrap();
    assert!(a.counters().rebases >= 20 && b.counters().rebases == 0);
    assert!(
        a.counters().collisions > 100,
        "too short to test: {:?}",
        a.counters()
    );
    assert_eq!(a.counters().collisions, b.counters().collisions);
    let (ra, _, _) = a.snapshot();
    let (rb, _, _) = b.snapshot();
    let worst = ra
        .iter()
        .zip(&rb)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "positions differ by {worst:e}");
}

#[test]
fn inelastic_collapse_is_reported_not_hung() {
    let mut sim = build(&column(4.0, 60.0, 5.0, 0.5, None), None, ()).unwrap();
    let err = sim
        .advance(Limits {
            max_events: 50_000_000,
            ..Limits::default()
        })
        .unwrap_err();
    assert!(matches!(err, EngineError::Collapse { .. }), "{err}");
    assert!(
        err.to_string().contains("collisions.tc"),
        "the message must say how to fix it: {err}"
    );
}

#[test]
fn tc_guard_keeps_a_collapsing_column_running() {
    for r in [0.5, 0.3] {
        let mut sim = build(&column(4.0, 60.0, 5.0, r, Some(1e-4)), None, ()).unwrap();
        run_checked(sim.as_mut(), 3_000_000, &format!("TC column r = {r}"));
        assert!(sim.counters().tc_activations > 0);
    }
}

#[test]
fn tiny_systems_run() {
    for n in [1usize, 2] {
        let mut s = periodic_box(n, 2.5, 2.5);
        s.domain.n = Some(n);
        let mut sim = build(&s, None, ()).unwrap();
        run_checked(sim.as_mut(), 10_000, &format!("periodic N = {n}"));
        let mut c = column(2.0, 1.0, 3.0, 0.9, None);
        c.domain.layers = Some(n as f64 / 2.0);
        let mut sim = build(&c, None, ()).unwrap();
        run_checked(sim.as_mut(), 10_000, &format!("column N = {n}"));
    }
}

/// Time-averaged height of a lone disk, and its floor returns.
#[derive(Default)]
struct LoneDisk {
    heights: Vec<f64>,
    returns: Vec<f64>,
    last_hit: Option<f64>,
}

impl Observer for LoneDisk {
    const WANTS_EVENTS: bool = true;
    fn sample(&mut self, s: &Snapshot<'_>) {
        self.heights.push(s.positions[0].y - 0.5);
    }
    fn wall(&mut self, w: &WallRecord) {
        if let Some(t) = self.last_hit {
            self.returns.push(w.time - t);
        }
        self.last_hit = Some(w.time);
    }
}

/// Mean and standard error from `blocks` block means.
fn block_mean(x: &[f64], blocks: usize) -> (f64, f64) {
    let m = x.len() / blocks;
    let means: Vec<f64> = x
        .chunks_exact(m)
        .map(|c| c.iter().sum::<f64>() / m as f64)
        .collect();
    let mean = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
    (mean, (var / blocks as f64).sqrt())
}

#[test]
fn lone_disk_over_the_thermal_floor_has_the_barometric_height_and_return_time() {
    let lambda = 10.0;
    let mut scene = column(2.0, 0.5, lambda, 0.9, None);
    scene.run.seed = 7;
    let mut sim = build(&scene, None, LoneDisk::default()).unwrap();
    sim.advance(Limits {
        max_events: 100,
        ..Limits::default()
    })
    .unwrap();
    sim.start_observing(0.5);
    let flights = 100_000;
    while sim.observer().returns.len() < flights {
        sim.advance(Limits {
            max_events: 100_000,
            ..Limits::default()
        })
        .unwrap();
    }
    assert_sound(sim.as_ref(), "lone disk");
    let obs = sim.observer();
    // Mean height above contact: kT/(m g) = Lambda d.
    let (h, h_err) = block_mean(&obs.heights, 50);
    assert!(
        (h - lambda).abs() < 4.0 * h_err,
        "mean height {h} +- {h_err}, expected {lambda}"
    );
    // Mean time between floor contacts: 2 <v_y> / g = sqrt(2 pi) Lambda tau.
    let (t, t_err) = block_mean(&obs.returns, 50);
    let expected = (2.0 * std::f64::consts::PI).sqrt() * lambda;
    assert!(
        (t - expected).abs() < 4.0 * t_err,
        "return time {t} +- {t_err}, expected {expected}"
    );
    assert!(
        h_err < 0.02 * lambda && t_err < 0.01 * expected,
        "errors too large to test: {h_err} {t_err}"
    );
}

//! A run continued from a checkpoint is bit-identical to an uninterrupted one.

use edisks_engine::{Checkpoint, Limits, Scene, build, restore};

fn column(lambda: f64, tc: Option<f64>) -> Scene {
    let mut s = Scene::column(30.0, 8.0, lambda, 0.9);
    s.collisions.tc = tc;
    s.run.rebase_interval = 7.0;
    s
}

fn periodic() -> Scene {
    let mut s = Scene::periodic(300, 0.4, 1.0);
    s.run.rebase_interval = 3.0;
    s
}

fn roundtrip(ck: &Checkpoint) -> Checkpoint {
    let s = serde_json::to_string(ck).unwrap();
    serde_json::from_str(&s).unwrap()
}

fn check(scene: &Scene, first: u64, second: u64) {
    let mut straight = build(scene, None, ()).unwrap();
    straight
        .advance(Limits {
            max_events: first,
            ..Limits::default()
        })
        .unwrap();
    straight.start_observing(0.5);
    straight
        .advance(Limits {
            max_events: second,
            ..Limits::default()
        })
        .unwrap();

    let mut part = build(scene, None, ()).unwrap();
    part.advance(Limits {
        max_events: first,
        ..Limits::default()
    })
    .unwrap();
    part.start_observing(0.5);
    part.advance(Limits {
        max_events: second / 3,
        ..Limits::default()
    })
    .unwrap();
    let ck = roundtrip(&part.checkpoint());
    drop(part);
    let mut resumed = restore(scene, &ck, ()).unwrap();
    resumed
        .advance(Limits {
            max_events: second - second / 3,
            ..Limits::default()
        })
        .unwrap();

    let a = straight.checkpoint();
    let b = resumed.checkpoint();
    assert_eq!(a.counters, b.counters);
    assert_eq!(a.disks, b.disks, "delayed states differ after resume");
    assert_eq!(a.rng, b.rng);
    assert_eq!(a.ledger, b.ledger);
    assert_eq!(a.local_time.to_bits(), b.local_time.to_bits());
}

#[test]
fn resumed_column_is_bit_identical() {
    check(&column(40.0, None), 30_000, 90_000);
}

#[test]
fn resumed_column_with_tc_is_bit_identical() {
    check(&column(40.0, Some(1e-4)), 30_000, 90_000);
}

#[test]
fn resumed_periodic_box_is_bit_identical() {
    check(&periodic(), 20_000, 60_000);
}

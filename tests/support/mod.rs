//! Scenes and states shared by the top-level tests.
#![allow(dead_code)]

use edisks::bath::{RngState, rng_from_seed};
use edisks::engine::{
    BoxKind, CHECKPOINT_FORMAT, Checkpoint, Counters, DiskState, Ledger, Scene, Simulation,
};

/// A column of `nw` x `nh` disks over a thermal floor at Lambda.
pub fn column(nw: f64, nh: f64, lambda: f64, r: f64, tc: Option<f64>) -> Scene {
    let mut s = Scene::column(nw, nh, lambda, r);
    s.collisions.tc = tc;
    s
}

/// A periodic box of the given size (elastic).
pub fn periodic_box(n: usize, width: f64, height: f64) -> Scene {
    Scene::periodic_box(n, width, height)
}

/// A state to start from: disks at `r` with velocities `v` at time 0.
pub fn state(scene: &Scene, r: &[[f64; 2]], v: &[[f64; 2]]) -> Checkpoint {
    let res = scene.resolve().expect("valid scene").geometry();
    Checkpoint {
        format: CHECKPOINT_FORMAT,
        n: r.len(),
        width: res.width,
        height: res.height.is_finite().then_some(res.height),
        g: res.g,
        periodic_y: scene.domain.kind == BoxKind::Periodic,
        restitution: scene.collisions.restitution,
        time_origin: 0.0,
        local_time: 0.0,
        next_rebase: 100.0,
        disks: r
            .iter()
            .zip(v)
            .map(|(r, v)| DiskState {
                r: *r,
                v: *v,
                t: 0.0,
                image: 0,
                cell: 0,
            })
            .collect(),
        last_collision: None,
        rng: RngState::capture(&rng_from_seed(1)),
        counters: Counters::default(),
        ledger: Ledger::default(),
        sampling: None,
        collapse_window_time: 0.0,
    }
}

/// Asserts the invariants every hard case must keep.
pub fn assert_sound<O: edisks::engine::Observer>(sim: &dyn Simulation<O>, what: &str) {
    let a = sim.audit();
    assert!(a.all_finite, "{what}: non-finite state");
    assert!(
        a.min_pair_distance >= 1.0 - 1e-9,
        "{what}: overlap, closest pair {:.15}",
        a.min_pair_distance
    );
    assert!(
        a.floor_penetration >= -1e-9,
        "{what}: disk inside the floor by {}",
        -a.floor_penetration
    );
    assert!(
        a.energy_ledger_error < 1e-9,
        "{what}: energy ledger off by {:e}",
        a.energy_ledger_error
    );
    assert!(
        a.momentum_ledger_error < 1e-9,
        "{what}: momentum ledger off by {:e}",
        a.momentum_ledger_error
    );
}

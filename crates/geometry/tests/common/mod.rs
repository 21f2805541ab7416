//! Shared helpers for the property tests: fixed-seed configs and strategies.

// Each test binary uses a different subset of these helpers.
#![allow(dead_code)]

use edisks_geometry::{Field, Gravity, Vec2};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Machine epsilon: every tolerance below is a small multiple of it times
/// the magnitude of the terms that were rounded.
pub const EPS: f64 = f64::EPSILON;

/// Points sampled along a trajectory before the reported event.
pub const SAMPLES: usize = 2000;

/// A deterministic config: fixed seed, no regression files written into the
/// source tree, so a failure reproduces on every run and machine.
pub fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 2048,
        // Some properties skip a degenerate sub-case (~1 in 6 draws).
        max_global_rejects: cases,
        ..ProptestConfig::default()
    }
}

/// `10^e` with `e` uniform in `[lo, hi]`: magnitudes over many decades.
pub fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..=hi).prop_map(|e| 10f64.powf(e))
}

/// A signed log-uniform magnitude, or exactly zero one time in eight.
pub fn signed_or_zero(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        7 => (log_uniform(lo, hi), any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m }),
    ]
}

/// Gravity: exactly 0 one time in four, else log-uniform in `[1e-6, 1]`.
pub fn gravity() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 3 => log_uniform(-6.0, 0.0)]
}

/// `n` evenly spaced times in `[0, t)`.
pub fn samples_before(t: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| t * (k as f64 / n as f64))
}

/// Position after flying `t` from `r` with `v` under `(0, -g)`, evaluated
/// by the crate's own `Gravity` flight (exact straight line for g = 0).
pub fn fly(r: Vec2, v: Vec2, g: f64, t: f64) -> Vec2 {
    Gravity { g }.position(r, v, t)
}

/// Height after flying `t` from `y` with `vy` under `-g`.
pub fn height(y: f64, vy: f64, g: f64, t: f64) -> f64 {
    fly(Vec2::new(0.0, y), Vec2::new(0.0, vy), g, t).y
}

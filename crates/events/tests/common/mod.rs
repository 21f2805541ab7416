//! Helpers shared by the integration tests (compiled into each of them).

#![allow(dead_code)]

use edisks_events::EventQueue;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// Deterministic proptest settings: fixed seed, no regression files.
pub fn config(cases: u32, seed: u64) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    }
}

/// How a pushed time is chosen, relative to `now` (the last popped time).
#[derive(Debug, Clone, Copy)]
pub enum When {
    /// One of a few fixed times: many exact ties.
    Tie(usize),
    /// `now + dt`: the hold model.
    After(f64),
    /// `+-10^e`, e uniform in [-6, 6]: twelve decades, both signs.
    Decades(f64, bool),
    /// `now +- 1e12 (1 + x)`: far future (or far past) outliers.
    Far(f64, bool),
    /// Extreme finite values.
    Extreme(usize),
}

const TIES: [f64; 6] = [0.0, -0.0, 1.0, -2.5, 1e-6, 1e6];
const EXTREMES: [f64; 8] = [
    f64::MAX,
    -f64::MAX,
    1e300,
    -1e300,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e-300,
];

impl When {
    /// The time this stands for.
    pub fn resolve(self, now: f64) -> f64 {
        let t = match self {
            When::Tie(i) => TIES[i % TIES.len()],
            When::After(dt) => now + dt,
            When::Decades(e, neg) => {
                let t = 10f64.powf(e);
                if neg { -t } else { t }
            }
            When::Far(x, past) => now + if past { -1e12 } else { 1e12 } * (1.0 + x),
            When::Extreme(i) => EXTREMES[i % EXTREMES.len()],
        };
        if t.is_finite() { t } else { now }
    }
}

/// A mix of every kind of time, mostly hold-like.
pub fn when() -> impl Strategy<Value = When> {
    prop_oneof![
        6 => (0.0..10.0f64).prop_map(When::After),
        1 => (0.0..1e-9f64).prop_map(When::After),
        2 => (0..TIES.len()).prop_map(When::Tie),
        1 => Just(When::After(0.0)),
        2 => (-6.0..6.0f64, any::<bool>()).prop_map(|(e, n)| When::Decades(e, n)),
        1 => (0.0..1.0f64, prop::bool::weighted(0.2)).prop_map(|(x, p)| When::Far(x, p)),
        1 => (0..EXTREMES.len()).prop_map(When::Extreme),
    ]
}

/// A queue operation.
#[derive(Debug, Clone, Copy)]
pub enum Op {
    Push(When),
    Pop,
    Peek,
    Clear,
}

/// Operations with pushes weighted `push` to `pop` pops.
pub fn ops(push: u32, pop: u32, len: usize) -> impl Strategy<Value = Vec<Op>> {
    let op = prop_oneof![
        push => when().prop_map(Op::Push),
        pop => Just(Op::Pop),
        pop / 8 + 1 => Just(Op::Peek),
        1 => Just(Op::Clear),
    ];
    prop::collection::vec(op, 0..len)
}

/// Times compared bit for bit (so `-0.0` differs from `0.0`).
pub fn bits<T>(e: Option<(f64, T)>) -> Option<(u64, T)> {
    e.map(|(t, x)| (t.to_bits(), x))
}

/// Runs `script` on both queues, asserting identical answers throughout,
/// then drains both.
pub fn run_both<A, B>(a: &mut A, b: &mut B, script: &[Op]) -> Result<(), TestCaseError>
where
    A: EventQueue<usize>,
    B: EventQueue<usize>,
{
    let mut now = 0.0;
    let mut id = 0;
    for &op in script {
        match op {
            Op::Push(w) => {
                let t = w.resolve(now);
                a.push(t, id);
                b.push(t, id);
                id += 1;
            }
            Op::Pop => {
                let (x, y) = (a.pop(), b.pop());
                prop_assert_eq!(bits(x), bits(y));
                if let Some((t, _)) = x {
                    now = t;
                }
            }
            Op::Peek => {
                let (x, y) = (a.peek_time(), b.peek_time());
                prop_assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits));
            }
            Op::Clear => {
                a.clear();
                b.clear();
            }
        }
        prop_assert_eq!(a.len(), b.len());
    }
    loop {
        let (x, y) = (a.pop(), b.pop());
        prop_assert_eq!(bits(x), bits(y));
        if x.is_none() {
            return Ok(());
        }
    }
}

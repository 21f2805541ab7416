//! The classic hold benchmark of priority queues: pop the earliest entry and
//! push it back at its time plus a random increment, with n entries pending.
//!
//! Payloads are the engine's 32-byte `Event<u8>`. Increments are drawn in
//! advance into a table so the generator's cost stays out of the numbers.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use edisks::events::{CalendarQueue, Event, EventQueue, HeapQueue, NO_PARTNER};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The allocator the `edisks` binary runs with.
#[global_allocator]
static ALLOC: edisks::memory::HugePageAlloc = edisks::memory::HugePageAlloc;

/// Increments drawn in advance, used cyclically.
const TABLE: usize = 1 << 16;

/// Pending-entry counts.
const SIZES: [usize; 3] = [1_000, 100_000, 1_000_000];

/// Draws one increment.
type Sampler = fn(&mut Xoshiro256PlusPlus) -> f64;

/// Increment distributions, by name.
const DISTRIBUTIONS: [(&str, Sampler); 3] = [
    // Exponential, mean 1.
    ("exponential", |r| -(1.0 - r.random::<f64>()).ln()),
    // Uniform on [0, 2).
    ("uniform", |r| 2.0 * r.random::<f64>()),
    // 95 % on [0, 0.1), 5 % on [10, 11): a dense and a sparse scale.
    ("bimodal", |r| {
        if r.random::<f64>() < 0.95 {
            0.1 * r.random::<f64>()
        } else {
            10.0 + r.random::<f64>()
        }
    }),
];

fn event(time: f64, owner: u32) -> Event<u8> {
    Event {
        time,
        owner,
        partner: NO_PARTNER,
        owner_stamp: 0,
        partner_stamp: 0,
        kind: 0,
    }
}

/// A queue holding `n` entries in the steady state of the hold model.
///
/// Each entry is an independent renewal process, so running each from far
/// in the past up to time 0 samples its equilibrium residual time exactly;
/// a fill with plain increments would instead be a transient that takes
/// ~10 n holds to relax (bimodal) and would set the calendar's width wrong.
fn steady<Q: EventQueue<Event<u8>>>(mut q: Q, n: usize, incs: &[f64]) -> (Q, usize) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(n as u64);
    for i in 0..n {
        let mut t = -50.0;
        while t < 0.0 {
            t += incs[rng.random_range(0..TABLE)];
        }
        q.push(t, event(t, i as u32));
    }
    let mut k = 0;
    for _ in 0..n.max(100_000) {
        hold(&mut q, incs, &mut k);
    }
    (q, k)
}

#[inline]
fn hold<Q: EventQueue<Event<u8>>>(q: &mut Q, incs: &[f64], k: &mut usize) {
    let (t, mut e) = q.pop().expect("hold on an empty queue");
    let t = t + incs[*k % TABLE];
    *k += 1;
    e.time = t;
    q.push(t, e);
}

fn bench_queue<Q: EventQueue<Event<u8>>>(
    c: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    make: impl Fn() -> Q,
    n: usize,
    incs: &[f64],
) {
    let (mut q, mut k) = steady(make(), n, incs);
    c.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
        b.iter(|| hold(black_box(&mut q), incs, &mut k));
    });
}

fn queue_hold(c: &mut Criterion) {
    for (dist, sample) in DISTRIBUTIONS {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x5eed_0fed_15c5);
        let incs: Vec<f64> = (0..TABLE).map(|_| sample(&mut rng)).collect();
        let mut group = c.benchmark_group(format!("hold/{dist}"));
        group.throughput(Throughput::Elements(1));
        for n in SIZES {
            bench_queue(&mut group, "calendar", CalendarQueue::new, n, &incs);
            bench_queue(&mut group, "heap", HeapQueue::new, n, &incs);
        }
        group.finish();
    }
}

criterion_group!(benches, queue_hold);
criterion_main!(benches);

//! A few large deterministic cases: the calendar against the reference heap.

use edisks_events::{CalendarQueue, EventQueue, HeapQueue};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn rng(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

/// Pops one entry from each queue and asserts they agree bit for bit.
fn pop_both(c: &mut CalendarQueue<u32>, h: &mut HeapQueue<u32>) -> Option<(f64, u32)> {
    let (x, y) = (c.pop(), h.pop());
    assert_eq!(
        x.map(|(t, i)| (t.to_bits(), i)),
        y.map(|(t, i)| (t.to_bits(), i))
    );
    x
}

fn drain_both(c: &mut CalendarQueue<u32>, h: &mut HeapQueue<u32>) {
    while pop_both(c, h).is_some() {}
    assert!(c.is_empty());
}

/// Times spread log-uniformly over twelve decades, both signs, pushed and
/// popped interleaved, then drained.
#[test]
fn twelve_decades_1e5() {
    let mut r = rng(1);
    let (mut c, mut h) = (CalendarQueue::new(), HeapQueue::new());
    for i in 0..100_000u32 {
        let t = 10f64.powf(r.random_range(-6.0..6.0));
        let t = if r.random::<f64>() < 0.3 { -t } else { t };
        c.push(t, i);
        h.push(t, i);
        if i % 3 == 0 {
            pop_both(&mut c, &mut h);
        }
    }
    drain_both(&mut c, &mut h);
}

/// 1e5 entries on a handful of distinct times: ties pop first in, first out.
#[test]
fn ties_1e5() {
    let mut r = rng(2);
    let (mut c, mut h) = (CalendarQueue::new(), HeapQueue::new());
    let times = [3.0, -1.0, 0.0, -0.0, 3.0 + 1e-15, 1e9];
    for i in 0..100_000u32 {
        let t = times[r.random_range(0..times.len())];
        c.push(t, i);
        h.push(t, i);
        if i % 4 == 0 {
            pop_both(&mut c, &mut h);
        }
    }
    drain_both(&mut c, &mut h);
}

/// The hold model: 1e5 pending, 1e6 holds (pop, push at t + exponential).
#[test]
fn hold_1e5_pending_1e6_holds() {
    let mut r = rng(3);
    let (mut c, mut h) = (CalendarQueue::new(), HeapQueue::new());
    for i in 0..100_000u32 {
        let t = -r.random::<f64>().ln();
        c.push(t, i);
        h.push(t, i);
    }
    for _ in 0..1_000_000 {
        let (t, i) = pop_both(&mut c, &mut h).unwrap();
        let t = t - (1.0 - r.random::<f64>()).ln();
        c.push(t, i);
        h.push(t, i);
    }
    drain_both(&mut c, &mut h);
}

/// Hold with 1 % of increments twelve decades larger, and a density that
/// drifts a thousandfold: exercises the far heap and re-tuning.
#[test]
fn hold_with_outliers_and_drift() {
    let mut r = rng(4);
    let (mut c, mut h) = (CalendarQueue::new(), HeapQueue::new());
    for i in 0..20_000u32 {
        let t = r.random::<f64>();
        c.push(t, i);
        h.push(t, i);
    }
    for k in 0..400_000u32 {
        let (t, i) = pop_both(&mut c, &mut h).unwrap();
        let scale = if k < 200_000 { 1.0 } else { 1e-3 };
        let dt = if r.random::<f64>() < 0.01 {
            1e12
        } else {
            scale * r.random::<f64>()
        };
        c.push(t + dt, i);
        h.push(t + dt, i);
    }
    assert!(c.stats().far > 0);
    drain_both(&mut c, &mut h);
}

/// A re-based time origin: hold near 1e7, clear, refill at negative times
/// and keep holding across zero.
#[test]
fn rebased_origin() {
    let mut r = rng(5);
    let (mut c, mut h) = (CalendarQueue::new(), HeapQueue::new());
    let mut hold = |c: &mut CalendarQueue<u32>, h: &mut HeapQueue<u32>, n: usize| {
        for _ in 0..n {
            let (t, i) = pop_both(c, h).unwrap();
            let t = t + 1e-3 * r.random::<f64>();
            c.push(t, i);
            h.push(t, i);
        }
    };
    for i in 0..10_000u32 {
        let t = 1e7 + f64::from(i) * 1e-7;
        c.push(t, i);
        h.push(t, i);
    }
    hold(&mut c, &mut h, 50_000);
    c.clear();
    h.clear();
    for i in 0..10_000u32 {
        let t = -1e-3 + f64::from(i) * 1e-7;
        c.push(t, i);
        h.push(t, i);
    }
    hold(&mut c, &mut h, 100_000);
    drain_both(&mut c, &mut h);
}

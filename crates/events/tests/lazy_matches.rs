//! The lazy scheduler gives the same answers over either queue, and the
//! answers a brute-force model of its documented semantics gives.

mod common;

use common::{When, config, when};
use edisks_events::{
    CalendarQueue, Event, EventQueue, HeapQueue, LazyScheduler, NO_PARTNER, Popped,
};
use proptest::prelude::*;

#[derive(Debug, Clone, Copy)]
enum Op {
    Schedule(When, u32, Option<u32>, u8),
    Invalidate(u32),
    Pop,
    Peek,
}

fn script(particles: u32, len: usize) -> impl Strategy<Value = Vec<Op>> {
    let p = 0..particles;
    let op = prop_oneof![
        8 => (when(), p.clone(), prop::option::weighted(0.7, p.clone()), any::<u8>())
            .prop_map(|(w, o, q, k)| Op::Schedule(w, o, q, k)),
        3 => p.prop_map(Op::Invalidate),
        6 => Just(Op::Pop),
        1 => Just(Op::Peek),
    ];
    prop::collection::vec(op, 0..len)
}

/// The documented semantics, by linear search over every pending entry.
#[derive(Debug, Default)]
struct Model {
    pending: Vec<(f64, u64, Event<u8>)>,
    counters: Vec<u32>,
    seq: u64,
}

impl Model {
    fn schedule(&mut self, time: f64, owner: u32, partner: u32, kind: u8) {
        let stamp = |p: u32| {
            if p == NO_PARTNER {
                0
            } else {
                self.counters[p as usize]
            }
        };
        let event = Event {
            time,
            owner,
            partner,
            owner_stamp: stamp(owner),
            partner_stamp: stamp(partner),
            kind,
        };
        self.pending.push((time, self.seq, event));
        self.seq += 1;
    }

    fn earliest(&self) -> Option<usize> {
        (0..self.pending.len()).min_by(|&a, &b| {
            let (x, y) = (&self.pending[a], &self.pending[b]);
            x.0.total_cmp(&y.0).then(x.1.cmp(&y.1))
        })
    }

    fn pop(&mut self) -> Option<Popped<u8>> {
        while let Some(i) = self.earliest() {
            let (_, _, e) = self.pending.remove(i);
            if e.owner_stamp != self.counters[e.owner as usize] {
                continue;
            }
            if e.partner != NO_PARTNER && e.partner_stamp != self.counters[e.partner as usize] {
                return Some(Popped::Orphaned {
                    time: e.time,
                    owner: e.owner,
                });
            }
            return Some(Popped::Valid(e));
        }
        None
    }
}

/// Popped compared with times bit for bit.
fn key(p: Option<Popped<u8>>) -> Option<(u64, Popped<u8>)> {
    p.map(|p| match p {
        Popped::Valid(e) => (e.time.to_bits(), p),
        Popped::Orphaned { time, .. } => (time.to_bits(), p),
    })
}

fn run<A, B>(particles: u32, ops: &[Op], a: A, b: B) -> Result<(), TestCaseError>
where
    A: EventQueue<Event<u8>>,
    B: EventQueue<Event<u8>>,
{
    let n = particles as usize;
    let mut a = LazyScheduler::new(n, a);
    let mut b = LazyScheduler::new(n, b);
    let mut m = Model {
        counters: vec![0; n],
        ..Model::default()
    };
    let mut now = 0.0;
    for &op in ops {
        match op {
            Op::Schedule(w, owner, partner, kind) => {
                let t = w.resolve(now);
                let partner = partner.filter(|&p| p != owner).unwrap_or(NO_PARTNER);
                a.schedule(t, owner, partner, kind);
                b.schedule(t, owner, partner, kind);
                m.schedule(t, owner, partner, kind);
            }
            Op::Invalidate(p) => {
                a.invalidate(p);
                b.invalidate(p);
                m.counters[p as usize] = m.counters[p as usize].wrapping_add(1);
            }
            Op::Pop => {
                let (x, y, z) = (a.pop(), b.pop(), m.pop());
                prop_assert_eq!(key(x), key(y));
                prop_assert_eq!(key(x), key(z));
                match x {
                    Some(Popped::Valid(e)) => now = e.time,
                    Some(Popped::Orphaned { time, .. }) => now = time,
                    None => {}
                }
            }
            Op::Peek => {
                prop_assert_eq!(
                    a.peek_time().map(f64::to_bits),
                    b.peek_time().map(f64::to_bits)
                );
            }
        }
        prop_assert_eq!(a.len(), b.len());
        prop_assert_eq!(a.len(), m.pending.len());
        prop_assert_eq!(a.counters(), &m.counters[..]);
    }
    loop {
        let (x, y, z) = (a.pop(), b.pop(), m.pop());
        prop_assert_eq!(key(x), key(y));
        prop_assert_eq!(key(x), key(z));
        if x.is_none() {
            return Ok(());
        }
    }
}

proptest! {
    #![proptest_config(config(256, 0x1a2e_5eed))]

    #[test]
    fn few_particles(particles in 1u32..6, ops in script(6, 600)) {
        let ops: Vec<Op> = ops.into_iter().map(|op| clamp(op, particles)).collect();
        run(particles, &ops, CalendarQueue::new(), HeapQueue::new())?;
    }

    #[test]
    fn many_particles(ops in script(200, 1500)) {
        run(200, &ops, CalendarQueue::new(), HeapQueue::new())?;
    }
}

/// Maps particle indices into `0..particles`.
fn clamp(op: Op, particles: u32) -> Op {
    match op {
        Op::Schedule(w, o, p, k) => Op::Schedule(w, o % particles, p.map(|p| p % particles), k),
        Op::Invalidate(p) => Op::Invalidate(p % particles),
        other => other,
    }
}

/// A deterministic collision-like run: 1e4 particles, each event
/// invalidates its particles and schedules new ones; both queues agree.
#[test]
fn collision_like_run() {
    use rand::{RngExt, SeedableRng};
    let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(6);
    let n = 10_000u32;
    let mut a = LazyScheduler::new(n as usize, CalendarQueue::new());
    let mut b = LazyScheduler::new(n as usize, HeapQueue::new());
    for p in 0..n {
        let t = r.random::<f64>();
        let q = r.random_range(0..n);
        let q = if q == p { NO_PARTNER } else { q };
        a.schedule(t, p, q, 0u8);
        b.schedule(t, p, q, 0u8);
    }
    let (mut valid, mut orphaned) = (0, 0);
    for _ in 0..200_000 {
        let (x, y) = (a.pop(), b.pop());
        assert_eq!(key(x), key(y));
        let (time, owners) = match x.expect("never runs dry") {
            Popped::Valid(e) => {
                valid += 1;
                (e.time, [e.owner, e.partner])
            }
            Popped::Orphaned { time, owner } => {
                orphaned += 1;
                (time, [owner, NO_PARTNER])
            }
        };
        for p in owners.into_iter().filter(|&p| p != NO_PARTNER) {
            a.invalidate(p);
            b.invalidate(p);
            let t = time + 1e-4 * -(1.0 - r.random::<f64>()).ln();
            let q = r.random_range(0..n);
            let q = if q == p { NO_PARTNER } else { q };
            a.schedule(t, p, q, 1);
            b.schedule(t, p, q, 1);
        }
    }
    assert!(valid > 0 && orphaned > 0);
}

//! Unit tests of the calendar's internal invariants.

use super::*;
use crate::HeapQueue;

impl<T: Copy> CalendarQueue<T> {
    /// Panics unless every structural invariant holds.
    fn check(&self) {
        let vb = |key| self.vbucket(time_of(key));
        let mut near = self.n_pending;
        for &(idx, slot) in &self.pending[..self.n_pending] {
            let v = vb(self.nodes[idx as usize].key);
            assert_eq!(self.slot(v), slot, "pending entry for the wrong bucket");
            assert!(v > self.cursor, "pending entry before the cursor");
        }
        for (slot, &head) in self.heads.iter().enumerate() {
            let mut cur = head;
            while cur != NIL {
                let n = &self.nodes[cur as usize];
                let v = vb(n.key);
                assert_eq!(self.slot(v), slot, "entry in the wrong bucket");
                assert!(v > self.cursor, "bucket entry before the cursor");
                assert!(
                    self.ahead(v) < self.heads.len() as u64,
                    "bucket entry beyond the year"
                );
                near += 1;
                cur = n.next;
            }
        }
        assert_eq!(near, self.near_len);
        let parts = self.current.len() + self.late.len() + self.near_len + self.far.len();
        assert_eq!(parts, self.len);
        for f in self.current.iter().chain(self.late.iter()) {
            assert!(vb(f.key) <= self.cursor, "current entry after the cursor");
        }
        for w in self.current.windows(2) {
            assert!(w[1].ascending(&w[0]).is_lt(), "current not sorted");
        }
        for f in self.far.iter() {
            let v = vb(f.key);
            assert!(
                v > self.cursor && self.ahead(v) >= self.heads.len() as u64,
                "far entry within the year"
            );
        }
        let far_min = self.far.peek().map_or(i64::MAX, |f| vb(f.key));
        assert_eq!(self.far_vbucket, far_min);
        for f in self.current.iter().chain(&self.late).chain(&self.far) {
            let n = &self.nodes[f.idx as usize];
            assert_eq!((n.key, n.seq), (f.key, f.seq));
        }
        let mut free = 0;
        let mut cur = self.free;
        while cur != NIL {
            free += 1;
            cur = self.nodes[cur as usize].next;
        }
        assert_eq!(free + self.len(), self.nodes.len(), "lost nodes");
        assert!(self.heads.len().is_power_of_two() && self.heads.len() >= MIN_BUCKETS);
    }
}

/// Drives both queues with the same pushes and compares every pop.
fn agree(times: &[f64]) {
    let mut c = CalendarQueue::new();
    let mut h = HeapQueue::new();
    for (i, &t) in times.iter().enumerate() {
        c.push(t, i);
        h.push(t, i);
        if i % 97 == 0 {
            c.check();
        }
        if i % 3 == 2 {
            assert_eq!(c.pop(), h.pop());
        }
    }
    c.check();
    while let Some(e) = h.pop() {
        assert_eq!(c.peek_time(), Some(e.0));
        assert_eq!(c.pop(), Some(e));
    }
    assert_eq!(c.pop(), None);
    c.check();
}

#[test]
fn pops_in_time_then_insertion_order() {
    let mut q = CalendarQueue::new();
    for (i, t) in [3.0, 1.0, 2.0, 1.0, -0.0, 0.0, 1.0].into_iter().enumerate() {
        q.push(t, i);
    }
    let order: Vec<usize> = std::iter::from_fn(|| q.pop().map(|(_, i)| i)).collect();
    assert_eq!(order, vec![4, 5, 1, 3, 6, 2, 0]);
    assert!(q.is_empty());
}

#[test]
fn empty_queue() {
    let mut q = CalendarQueue::<u8>::new();
    assert_eq!(q.pop(), None);
    assert_eq!(q.peek_time(), None);
    assert_eq!(q.len(), 0);
    q.check();
}

#[test]
fn grows_and_shrinks() {
    let mut q = CalendarQueue::new();
    for i in 0..10_000u32 {
        q.push(f64::from(i.wrapping_mul(2_654_435_761) % 10_007), i);
    }
    assert!(q.stats().buckets >= 10_000 / 2);
    q.check();
    let mut last = f64::NEG_INFINITY;
    while let Some((t, _)) = q.pop() {
        assert!(t >= last);
        last = t;
    }
    assert_eq!(q.stats().buckets, MIN_BUCKETS);
    q.check();
}

#[test]
fn far_outliers_wait_in_the_overflow_heap() {
    let mut q = CalendarQueue::new();
    for i in 0..1000 {
        q.push(f64::from(i) * 1e-3, i);
    }
    for i in 0..5 {
        q.push(1e9 + f64::from(i), 1000 + i);
    }
    q.check();
    let s = q.stats();
    assert!(s.far >= 5);
    assert!(s.width < 1e-2, "outliers inflated the width: {s:?}");
    let popped: Vec<i32> = std::iter::from_fn(|| q.pop().map(|(_, i)| i)).collect();
    assert_eq!(popped, (0..1005).collect::<Vec<_>>());
}

#[test]
fn extreme_and_negative_times() {
    let mut times = vec![
        f64::MAX,
        -f64::MAX,
        1e300,
        -1e300,
        0.0,
        -0.0,
        1e-320,
        -1e-320,
    ];
    for i in 0..200 {
        let x = f64::from(i);
        times.push(-x * 1e-3);
        times.push((x - 100.0) * 1e5);
        times.push(if i % 2 == 0 { 1e6 } else { -1e-6 });
    }
    agree(&times);
}

#[test]
fn twelve_decades() {
    let mut times = Vec::new();
    let mut x = 0.123_456_789_f64;
    for i in 0..5000 {
        x = (x * 3.987_654_321).fract();
        let t = 10f64.powf(-6.0 + 12.0 * x);
        times.push(if i % 5 == 0 { -t } else { t });
    }
    agree(&times);
}

#[test]
fn saturated_bucket_numbers() {
    // Widths near 1 put these at the ends of the i64 range.
    agree(&[
        f64::MAX,
        f64::MAX,
        1e300,
        f64::MAX,
        0.0,
        -f64::MAX,
        -f64::MAX,
        1.0,
    ]);
    let mut q = CalendarQueue::new();
    for i in 0..40 {
        q.push(f64::MAX, i);
    }
    q.push(-f64::MAX, 40);
    q.check();
    assert_eq!(q.pop(), Some((-f64::MAX, 40)));
    for i in 0..40 {
        assert_eq!(q.pop(), Some((f64::MAX, i)));
    }
    assert_eq!(q.pop(), None);
}

#[test]
fn push_into_the_past() {
    let mut q = CalendarQueue::new();
    let mut h = HeapQueue::new();
    for i in 0..500 {
        q.push(f64::from(i), i);
        h.push(f64::from(i), i);
    }
    for _ in 0..250 {
        assert_eq!(q.pop(), h.pop());
    }
    for i in 0..50 {
        let t = -1e4 + f64::from(i);
        q.push(t, 1000 + i);
        h.push(t, 1000 + i);
    }
    q.check();
    while let Some(e) = h.pop() {
        assert_eq!(q.pop(), Some(e));
    }
}

#[test]
fn direct_search_jumps_over_an_empty_year() {
    let mut q = CalendarQueue::new();
    for i in 0..100 {
        q.push(f64::from(i), i);
    }
    let year = q.stats().width * q.stats().buckets as f64;
    q.push(99.0 + 3.0 * year, 100);
    for i in 0..100 {
        assert_eq!(q.pop().map(|(_, i)| i), Some(i));
    }
    q.check();
    assert_eq!((q.stats().far, q.near_len), (1, 0));
    let jumps = q.stats().direct_searches;
    assert_eq!(q.pop().map(|(_, i)| i), Some(100));
    assert_eq!(q.stats().direct_searches, jumps + 1);
}

#[test]
fn retunes_when_the_density_drifts() {
    let mut q = CalendarQueue::new();
    for i in 0..1000 {
        q.push(f64::from(i), ());
    }
    // Same count, a thousandfold denser: every old entry is replaced by one
    // of a tight cluster far ahead, which the hold then keeps as dense.
    for i in 0..1000 {
        q.pop().unwrap();
        q.push(1e6 + f64::from(i) * 1e-3, ());
    }
    for _ in 0..20_000 {
        let t = q.pop().unwrap().0;
        q.push(t + 1.0, ());
    }
    q.check();
    let s = q.stats();
    assert!(
        s.retunes >= 1 && s.width < 0.01,
        "width did not follow the density: {s:?}"
    );
}

#[test]
fn clear_resets_ties_and_keeps_working() {
    let mut q = CalendarQueue::new();
    for i in 0..100 {
        q.push(f64::from(i % 7), i);
    }
    q.clear();
    assert!(q.is_empty());
    q.check();
    for i in 0..10 {
        q.push(5.0, i);
    }
    for i in 0..10 {
        assert_eq!(q.pop(), Some((5.0, i)));
    }
    assert_eq!(q.pop(), None);
}

#[test]
fn steady_hold_does_not_allocate_nodes() {
    let mut q = CalendarQueue::new();
    for i in 0..4096 {
        q.push(f64::from(i) * 0.25, i);
    }
    let slab = q.nodes.len();
    for _ in 0..100_000 {
        let (t, i) = q.pop().unwrap();
        q.push(t + 1024.0 * 0.25, i);
    }
    assert_eq!(q.nodes.len(), slab);
    q.check();
}

#[test]
#[should_panic(expected = "finite")]
fn rejects_infinite_times() {
    CalendarQueue::new().push(f64::INFINITY, ());
}

#[test]
fn upcoming_names_the_entries_popped_next_when_nothing_is_late() {
    let mut q = CalendarQueue::new();
    // Distinct pseudo-random times, none in the cursor's bucket at push
    // time after the first (so `late` stays empty).
    let mut x = 0x9e37_79b9_7f4a_7c15_u64;
    for i in 0..2000u32 {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        q.push(1.0 + (x >> 11) as f64 / (1u64 << 53) as f64 * 100.0, i);
    }
    let mut checked = 0;
    while !q.is_empty() {
        let ahead: Vec<u32> = (0..3).map_while(|k| q.upcoming(k).copied()).collect();
        let late = !q.late.is_empty();
        let (_, first) = q.pop().unwrap();
        if late {
            continue;
        }
        // upcoming(k) is the entry k places after the earliest.
        if let Some(&a) = ahead.get(1) {
            let popped_next = q.upcoming(0).copied();
            assert_eq!(popped_next, Some(a), "after popping {first}");
            checked += 1;
        }
        for &a in ahead.iter().skip(1) {
            assert!(a != first);
        }
    }
    // Buckets hold a few entries each, so only some pops see two ahead
    // (235 of 2000 here); the test must have checked a good number.
    assert!(checked > 100, "only {checked} checks");
}

#[test]
fn prefetch_walker_survives_clear_and_rebuild() {
    // The walker holds a node index across operations; a clear or rebuild
    // must never leave it reading out of bounds.
    // (It walks only in a large calendar: 2^17 buckets and more.)
    let mut q = CalendarQueue::new();
    for round in 0..3 {
        for i in 0..150_000u32 {
            q.push(f64::from(i % 997) * 0.037 + f64::from(round), i);
        }
        assert!(q.large);
        for _ in 0..75_000 {
            q.pop();
        }
        q.check();
        q.clear();
        for i in 0..10u32 {
            q.push(f64::from(i), i);
        }
        for _ in 0..10 {
            q.pop();
        }
    }
}

#[test]
fn deferred_links_at_large_sizes_keep_the_heap_order() {
    // Enough entries for 2^17 buckets and more, where pushes defer their
    // bucket links: a hold model (pop one, push one later) against the heap.
    let mut c = CalendarQueue::new();
    let mut h = HeapQueue::new();
    let mut x = 0x2545_f491_4f6c_dd1d_u64;
    let mut draw = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..200_000u32 {
        let t = 10.0 * draw();
        c.push(t, i);
        h.push(t, i);
    }
    assert!(c.large, "{} buckets", c.heads.len());
    c.check();
    for k in 0..300_000u32 {
        let (t, i) = h.pop().unwrap();
        assert_eq!(c.pop(), Some((t, i)));
        let later = t + 10.0 * draw();
        c.push(later, i);
        h.push(later, i);
        if k % 50_000 == 0 {
            c.check();
        }
    }
    while let Some(e) = h.pop() {
        assert_eq!(c.pop(), Some(e));
    }
    assert_eq!(c.pop(), None);
}

#[test]
fn prefetch_walker_restarts_after_a_clear_moves_time_back() {
    // A run re-bases its time origin by clearing the queue and refilling it
    // near time 0: the walker's bucket, left far ahead of the new cursor,
    // must not keep it idle until the cursor catches up again.
    let mut q = CalendarQueue::new();
    for i in 0..150_000u32 {
        q.push(1000.0 + f64::from(i % 997) * 0.037, i);
    }
    assert!(q.large);
    for _ in 0..1000 {
        q.pop();
    }
    q.clear();
    // Fewer than the buckets kept, so no rebuild resets the walker.
    for i in 0..100_000u32 {
        q.push(f64::from(i % 997) * 0.037, i);
    }
    assert!(q.large);
    q.pop();
    let lead = q.walker_bucket.wrapping_sub(q.cursor);
    assert!(
        (0..=PREFETCH_AHEAD).contains(&lead),
        "the walker stayed {lead} buckets ahead of the cursor after the clear"
    );
}

#[test]
fn a_dense_front_cluster_does_not_stall_a_large_queue() {
    // At N = 1e7 on a lattice, thousands of disks sat a rounding error from
    // a cell wall: their crossings, 1e-12 apart at the front, set the width,
    // and the year that followed held a handful of the bulk's entries, so
    // each pop stepped over tens of thousands of empty buckets until the
    // re-tuning window of 2e7 operations ended: a stall. Scaled down here:
    // 2000 near-ties, then 2e5 entries spread over [0, 2).
    let n = 200_000u32;
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut q = CalendarQueue::new();
    for i in 0..2000u32 {
        q.push(1e-9 + f64::from(i) * 4.8e-12, i);
    }
    for i in 0..n {
        q.push(2.0 * uniform(), i);
    }
    let mut last = f64::NEG_INFINITY;
    for ops in 1..=u64::from(2 * n) {
        let (t, i) = q.pop().unwrap();
        assert!(t >= last, "popped out of order");
        last = t;
        q.push(t + 2.0 * uniform(), i);
        // A re-tune may wait for up to four work units per operation of a
        // window (2 per entry); beyond that, steps mean a stall.
        let steps = q.stats().bucket_steps;
        assert!(
            steps <= 8 * u64::from(n) + 4 * ops,
            "{steps} buckets stepped over in {ops} pops: {:?}",
            q.stats()
        );
    }
    q.check();
}

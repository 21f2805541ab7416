//! The calendar queue (Brown 1988), with unsorted buckets (Paul 2007).
//!
//! An entry of time t belongs to the *virtual bucket* `v = floor(t / w)`.
//! The cursor `c` is the virtual bucket being served; the year ahead of it,
//! `c < v < c + nbuckets`, is an array of buckets, bucket `v mod nbuckets`
//! holding exactly the entries of `v` as an unsorted singly linked list.
//! The cursor's own bucket is served from `current`, sorted by (time,
//! insertion sequence) when the cursor reaches it, and from `late`, a small
//! binary heap of the entries pushed at `v <= c` since. Entries a year or
//! more ahead wait in `far`, a binary heap too, and move into their bucket
//! as the year slides forward.
//!
//! So a push is O(1) (prepend to a list, no walk), a pop takes the last
//! element of a sorted vector, and stepping the cursor loads and sorts the
//! next non-empty bucket.
//! If the buckets are all empty the cursor jumps straight to the earliest
//! far entry (Brown's direct search). Nodes live in one slab recycled
//! through a free list: steady-state operation never allocates.
//!
//! Tuning: the bucket count doubles or halves when the entry count leaves
//! [nbuckets / 4, nbuckets], and each rebuild re-estimates w (see `width`).
//! The queue also counts the work its operations do and rebuilds with a
//! fresh width when that gets high (see `tuning`), because in a simulation
//! the count stays put while the event density drifts.

mod far;
mod key;
mod rebuild;
mod sort;
mod stats;
mod tuning;
mod width;

use std::collections::BinaryHeap;

use crate::EventQueue;
use far::Far;
use key::{floor_i64, key_of, time_of};
use sort::{SMALL_BUCKET, insertion_sort_latest_first};
pub use stats::CalendarStats;
use tuning::{Tuning, far_trip};

/// End of a linked list / no node.
const NIL: u32 = u32::MAX;

/// How many buckets ahead of the cursor a node is read early.
const PREFETCH_AHEAD: i64 = 2;

/// Pushes whose bucket link waits for its head's cache line.
const PENDING: usize = 8;

/// From this bucket count (512 KiB of heads, half the L2 of the machines
/// measured) the calendar is *large*: bucket links wait for their
/// prefetched heads and pops walk the next buckets' lists ahead. Below it
/// all of that is in cache and the prefetching costs more than it saves
/// (docs/perf.md, session 3).
const LARGE_BUCKETS: usize = 1 << 17;

/// The bucket count never drops below this.
const MIN_BUCKETS: usize = 16;

/// The bucket count doubles when entries outnumber buckets and halves when
/// they number under a quarter of them: unlike sorted buckets, unsorted
/// ones make spare buckets cheap (4 bytes each).
const SHRINK_DIV: usize = 4;

/// One pending entry (or a free slot, linked through `next`).
#[derive(Debug, Clone, Copy)]
struct Node<T> {
    key: i64,
    seq: u64,
    next: u32,
    item: T,
}

/// A calendar queue with an adaptive bucket width.
///
/// Pops in exactly the order of [`HeapQueue`](crate::HeapQueue): by time
/// under [`f64::total_cmp`], equal times first in, first out. Push and pop
/// take O(1) amortised time when the density of pending times varies slowly
/// on the scale of the bucket width.
#[derive(Debug, Clone)]
pub struct CalendarQueue<T> {
    nodes: Vec<Node<T>>,
    free: u32,
    heads: Vec<u32>,
    /// `heads.len() - 1` (a power of two minus one).
    mask: u64,
    width: f64,
    inv_width: f64,
    /// Virtual bucket being served.
    cursor: i64,
    /// The cursor's bucket when it was reached, latest first.
    current: Vec<Far>,
    /// Entries pushed since with `v <= cursor`.
    late: BinaryHeap<Far>,
    /// Entries in the bucket lists.
    near_len: usize,
    /// All entries.
    len: usize,
    /// Entries with `v >= cursor + nbuckets`.
    far: BinaryHeap<Far>,
    /// Virtual bucket of the earliest far entry (`i64::MAX` when none).
    far_vbucket: i64,
    seq: u64,
    tuning: Tuning,
    stats: CalendarStats,
    /// Reused by rebuilds.
    scratch: Vec<Far>,
    /// The prefetch walker: the node whose successor it fetches next (see
    /// [`Self::walk_prefetch`]), and the virtual bucket it walks.
    walker: u32,
    walker_bucket: i64,
    /// Entries placed in a bucket of the year but not linked into its list
    /// yet, as (node, slot): see [`Self::place`].
    pending: [(u32, usize); PENDING],
    n_pending: usize,
    /// `heads.len() >= LARGE_BUCKETS`: pushes defer their links, pops walk.
    large: bool,
}

impl<T: Copy> Default for CalendarQueue<T> {
    fn default() -> Self {
        Self::with_capacity(0)
    }
}

impl<T: Copy> CalendarQueue<T> {
    /// An empty queue.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty queue with room for `capacity` entries before it allocates.
    pub fn with_capacity(capacity: usize) -> Self {
        let mut q = Self {
            nodes: Vec::with_capacity(capacity),
            free: NIL,
            heads: vec![NIL; MIN_BUCKETS],
            mask: MIN_BUCKETS as u64 - 1,
            width: 1.0,
            inv_width: 1.0,
            cursor: 0,
            current: Vec::new(),
            late: BinaryHeap::new(),
            near_len: 0,
            len: 0,
            far: BinaryHeap::new(),
            far_vbucket: i64::MAX,
            seq: 0,
            tuning: Tuning::default(),
            stats: CalendarStats::default(),
            scratch: Vec::new(),
            walker: NIL,
            walker_bucket: 0,
            pending: [(NIL, 0); PENDING],
            n_pending: 0,
            large: false,
        };
        q.reset_tuning(false);
        q
    }

    /// The current tuning and its history.
    pub fn stats(&self) -> CalendarStats {
        CalendarStats {
            buckets: self.heads.len(),
            width: self.width,
            far: self.far.len(),
            ..self.stats
        }
    }

    #[inline]
    fn vbucket(&self, time: f64) -> i64 {
        floor_i64(time * self.inv_width)
    }

    #[inline]
    fn slot(&self, vbucket: i64) -> usize {
        (vbucket as u64 & self.mask) as usize
    }

    /// How many buckets `vbucket` (not before the cursor) is ahead of it.
    /// Exact even where `cursor + nbuckets` would overflow.
    #[inline]
    fn ahead(&self, vbucket: i64) -> u64 {
        (vbucket as u64).wrapping_sub(self.cursor as u64)
    }

    /// Takes a free node (or grows the slab) and fills it.
    #[inline(always)]
    fn alloc(&mut self, key: i64, seq: u64, item: T) -> u32 {
        let node = Node {
            key,
            seq,
            next: NIL,
            item,
        };
        if self.free == NIL {
            let idx = u32::try_from(self.nodes.len())
                .ok()
                .filter(|&i| i != NIL)
                .expect("calendar queue holds at most u32::MAX - 1 entries");
            self.nodes.push(node);
            idx
        } else {
            let idx = self.free;
            self.free = self.nodes[idx as usize].next;
            self.nodes[idx as usize] = node;
            idx
        }
    }

    /// Files entry `f` of virtual bucket `v` where it belongs now.
    ///
    /// The common case, a bucket of the year ahead, is inlined into every
    /// push (a call cost about a fifth of a push); the heaps are not.
    /// Linking the node into its bucket reads the bucket's head, a random
    /// cache line at large sizes, so the link waits in `pending` (up to
    /// `PENDING` pushes, or until a bucket is loaded or the calendar
    /// rebuilt) while the line is prefetched. The lists are unsorted, so
    /// the order of linking changes nothing that is popped.
    #[inline(always)]
    fn place(&mut self, f: Far, v: i64) {
        if v > self.cursor && self.ahead(v) < self.heads.len() as u64 {
            let slot = self.slot(v);
            if self.large {
                if self.n_pending == PENDING {
                    self.link_pending();
                }
                edisks_memory::prefetch(&self.heads[slot]);
                self.pending[self.n_pending] = (f.idx, slot);
                self.n_pending += 1;
            } else {
                self.nodes[f.idx as usize].next = self.heads[slot];
                self.heads[slot] = f.idx;
            }
            self.near_len += 1;
        } else {
            self.place_in_heap(f, v);
        }
    }

    /// [`Self::place`] for entries of the cursor's bucket or beyond the year.
    #[inline(never)]
    fn place_in_heap(&mut self, f: Far, v: i64) {
        if v <= self.cursor {
            self.tuning.cost += u64::from(self.late.len().max(1).ilog2());
            self.late.push(f);
        } else {
            self.tuning.cost += far_trip(self.far.len());
            self.far.push(f);
            self.far_vbucket = self.far_vbucket.min(v);
        }
    }

    /// Links the pending entries into their buckets' lists.
    #[inline(always)]
    fn link_pending(&mut self) {
        for &(idx, slot) in &self.pending[..self.n_pending] {
            self.nodes[idx as usize].next = self.heads[slot];
            self.heads[slot] = idx;
        }
        self.n_pending = 0;
    }

    /// Moves the far entries that the year now reaches into their buckets.
    fn pull_far(&mut self) {
        while !self.far.is_empty() && self.ahead(self.far_vbucket) < self.heads.len() as u64 {
            let f = self.far.pop().expect("far_vbucket tracks the far heap");
            self.tuning.cost += far_trip(self.far.len());
            self.place(f, self.far_vbucket);
            self.far_vbucket = match self.far.peek() {
                Some(next) => self.vbucket(time_of(next.key)),
                None => i64::MAX,
            };
        }
    }

    /// Moves the list of the cursor's bucket into `current` and sorts it.
    #[inline]
    fn load_cursor_bucket(&mut self) {
        self.link_pending();
        let slot = self.slot(self.cursor);
        let mut cur = std::mem::replace(&mut self.heads[slot], NIL);
        while cur != NIL {
            let n = &self.nodes[cur as usize];
            self.current.push(Far {
                key: n.key,
                seq: n.seq,
                idx: cur,
            });
            cur = n.next;
        }
        let k = self.current.len();
        self.near_len -= k;
        self.tuning.cost += if k <= SMALL_BUCKET {
            insertion_sort_latest_first(&mut self.current)
        } else {
            self.current.sort_unstable_by(|a, b| b.ascending(a));
            (k * k.ilog2() as usize) as u64
        };
    }

    /// One step of a walk along the lists of the buckets up to
    /// `PREFETCH_AHEAD` ahead of the cursor, prefetching one node per pop:
    /// loading a bucket reads every node in it, pushed long before and
    /// cold at large sizes, and a walk one node per step keeps ahead of
    /// that (about ten nodes per bucket, several pops per bucket). A hint
    /// only: a walker led astray by recycled nodes fetches useless lines.
    #[inline(always)]
    fn walk_prefetch(&mut self) {
        if let Some(n) = self.nodes.get(self.walker as usize) {
            // Fetched one step ago, so this read should hit.
            let next = n.next;
            if let Some(m) = self.nodes.get(next as usize) {
                edisks_memory::prefetch(m);
            }
            self.walker = next;
        } else if self.walker_bucket.wrapping_sub(self.cursor) < PREFETCH_AHEAD {
            self.walker_bucket = self.walker_bucket.max(self.cursor).wrapping_add(1);
            let h = self.heads[self.slot(self.walker_bucket)];
            if let Some(m) = self.nodes.get(h as usize) {
                edisks_memory::prefetch(m);
            }
            self.walker = h;
        }
    }

    /// Makes `current` or `late` hold the earliest entry, unless the queue
    /// is empty.
    #[inline]
    fn fill_current(&mut self) -> bool {
        if !(self.current.is_empty() && self.late.is_empty()) {
            return true;
        }
        self.advance()
    }

    /// True when the earliest entry is in `late` rather than `current`.
    #[inline]
    fn late_first(&self) -> bool {
        match (self.late.peek(), self.current.last()) {
            (Some(l), Some(c)) => l.ascending(c).is_lt(),
            (late, _) => late.is_some(),
        }
    }

    /// Steps the cursor to the next non-empty bucket (or jumps to the far
    /// heap when every bucket is empty) and loads it. False when empty.
    /// Not inlined: it runs once per bucket, and keeps the pop small.
    #[inline(never)]
    fn advance(&mut self) -> bool {
        let mut steps = 0;
        while self.current.is_empty() && self.late.is_empty() {
            if self.near_len == 0 {
                if self.far.is_empty() {
                    return false;
                }
                // Direct search: nothing within a year of the cursor.
                self.stats.direct_searches += 1;
                self.cursor = self.far_vbucket;
            } else {
                // Never overflows: a bucket ahead of the cursor is in use.
                self.cursor += 1;
                steps += 1;
            }
            self.pull_far();
            self.load_cursor_bucket();
        }
        self.tuning.cost += steps;
        self.stats.bucket_steps += steps;
        // Every entry is where it belongs here, so a rebuild may run.
        self.check_cost();
        true
    }
}

impl<T: Copy> EventQueue<T> for CalendarQueue<T> {
    #[inline(always)]
    fn push(&mut self, time: f64, item: T) {
        assert!(time.is_finite(), "event time must be finite, got {time}");
        let key = key_of(time);
        let seq = self.seq;
        self.seq += 1;
        let v = self.vbucket(time);
        if self.is_empty() {
            // The walker follows the cursor, also when a refill after a
            // clear starts it earlier than before.
            self.cursor = v;
            self.walker_bucket = v;
        }
        let idx = self.alloc(key, seq, item);
        self.place(Far { key, seq, idx }, v);
        self.len += 1;
        if self.len > self.heads.len() {
            self.resize(2 * self.heads.len());
        } else {
            self.tick();
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<(f64, T)> {
        self.pop_not_after(f64::INFINITY)
    }

    /// One search for the earliest entry serves both the test and the pop.
    #[inline(always)]
    fn pop_not_after(&mut self, limit: f64) -> Option<(f64, T)> {
        if !self.fill_current() {
            return None;
        }
        let f = if self.late_first() {
            let f = *self.late.peek()?;
            if time_of(f.key) > limit {
                return None;
            }
            self.tuning.cost += u64::from(self.late.len().ilog2());
            self.late.pop()
        } else {
            let f = *self.current.last()?;
            if time_of(f.key) > limit {
                return None;
            }
            self.current.pop()
        }?;
        let node = &mut self.nodes[f.idx as usize];
        node.next = self.free;
        self.free = f.idx;
        let popped = (time_of(f.key), node.item);
        if self.large {
            self.walk_prefetch();
        }
        self.len -= 1;
        let buckets = self.heads.len();
        if self.len * SHRINK_DIV < buckets && buckets > MIN_BUCKETS {
            self.resize(buckets / 2);
        } else {
            self.tick();
        }
        Some(popped)
    }

    #[inline]
    fn peek_time(&mut self) -> Option<f64> {
        if !self.fill_current() {
            return None;
        }
        let f = if self.late_first() {
            self.late.peek()
        } else {
            self.current.last()
        };
        f.map(|f| time_of(f.key))
    }

    /// From the cursor's sorted bucket only (entries pushed into it since,
    /// in `late`, may come first: a hint, not the order).
    #[inline(always)]
    fn upcoming(&self, k: usize) -> Option<&T> {
        let i = self.current.len().checked_sub(k + 1)?;
        Some(&self.nodes[self.current[i].idx as usize].item)
    }

    #[inline]
    fn len(&self) -> usize {
        self.len
    }

    fn clear(&mut self) {
        // Keeps the bucket count and width: a refill is likely alike.
        self.nodes.clear();
        self.free = NIL;
        self.heads.fill(NIL);
        self.current.clear();
        self.late.clear();
        self.near_len = 0;
        self.len = 0;
        self.far.clear();
        self.far_vbucket = i64::MAX;
        self.seq = 0;
        self.walker = NIL;
        self.n_pending = 0;
        self.reset_tuning(false);
    }
}

#[cfg(test)]
mod tests;

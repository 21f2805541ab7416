//! Rebuilding the calendar with a new bucket count and a fresh width.

use super::key::time_of;
use super::width::{COVER, SAMPLE, choose_width};
use super::{CalendarQueue, Far, NIL};

impl<T: Copy> CalendarQueue<T> {
    /// Redistributes every entry over `buckets` buckets (a power of two)
    /// with a width re-estimated from the sorted pending times.
    ///
    /// Sorts rather than popping the old calendar empty, as Brown does, so
    /// that rebuilding a badly tuned calendar costs O(n log n), never O(n^2).
    pub(super) fn rebuild(&mut self, buckets: usize) {
        debug_assert!(buckets.is_power_of_two());
        self.stats.rebuilds += 1;
        self.link_pending();

        let mut all = std::mem::take(&mut self.scratch);
        all.clear();
        all.append(&mut self.current);
        all.extend(self.late.drain());
        all.extend(self.far.drain());
        for slot in 0..self.heads.len() {
            let mut cur = std::mem::replace(&mut self.heads[slot], NIL);
            while cur != NIL {
                let n = &self.nodes[cur as usize];
                all.push(Far {
                    key: n.key,
                    seq: n.seq,
                    idx: cur,
                });
                cur = n.next;
            }
        }
        all.sort_unstable_by(Far::ascending);

        let mut front = [0.0; SAMPLE];
        for (s, f) in front.iter_mut().zip(&all) {
            *s = time_of(f.key);
        }
        if let Some(first) = all.first() {
            let q = ((all.len() - 1) as f64 * COVER) as usize;
            let cover = time_of(all[q].key) - time_of(first.key);
            if let Some(w) = choose_width(&front[..all.len().min(SAMPLE)], cover, buckets) {
                self.width = w;
                self.inv_width = 1.0 / w;
            }
        }

        self.heads.clear();
        self.heads.resize(buckets, NIL);
        self.mask = buckets as u64 - 1;
        self.large = buckets >= super::LARGE_BUCKETS;
        self.near_len = 0;
        self.far_vbucket = i64::MAX;
        if let Some(first) = all.first() {
            self.cursor = self.vbucket(time_of(first.key));
        }
        self.walker = NIL;
        self.walker_bucket = self.cursor;
        // The cursor's bucket goes to `current` (latest first), the rest
        // where it belongs.
        let first_later = all.partition_point(|f| self.vbucket(time_of(f.key)) <= self.cursor);
        self.current.extend(all[..first_later].iter().rev());
        for &f in &all[first_later..] {
            let v = self.vbucket(time_of(f.key));
            self.place(f, v);
        }
        self.scratch = all;
    }
}

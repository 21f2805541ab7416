//! Prefetching for the events queued next: at large N every event reads
//! a few dozen cache lines at random in memory, and each read waits for
//! DRAM unless it was asked for early.
//!
//! A three-stage pipeline over the next three queue entries, one step of
//! each stage per event, each stage reading only lines the stage before
//! it fetched one event earlier: the disk records and event counters of
//! the two disks of the entry three ahead; the cell heads of the owner's
//! 3 x 3 stencil two ahead; the first disk of each of those cells for the
//! next entry. Stale entries waste a prefetch, nothing else: no value read
//! here decides anything. Deeper or wider (a fourth stage for second
//! disks, the partner's stencil too, or every stage one entry further
//! ahead) measured slower: docs/perf.md.

use edisks_events::NO_PARTNER;
use edisks_geometry::Field;
use edisks_memory::prefetch;

use crate::Observer;
use crate::boundary::Boundary;
use crate::disks::NONE;
use crate::rules::CollisionRule;
use crate::system::System;

impl<F: Field, B: Boundary, C: CollisionRule, O: Observer> System<F, B, C, O> {
    /// One step of each stage (see the module documentation).
    #[inline(always)]
    pub(crate) fn prefetch_upcoming(&self) {
        let d = &self.disks.d[..];
        if let Some((o, p)) = self.sched.upcoming(2) {
            prefetch(&d[o as usize]);
            self.sched.prefetch_counter(o);
            if p != NO_PARTNER {
                prefetch(&d[p as usize]);
                self.sched.prefetch_counter(p);
            }
        }
        if let Some((o, _)) = self.sched.upcoming(1) {
            self.for_stencil_rows(o, |row| {
                if let Some(h) = self.grid.heads().get(row) {
                    prefetch(h);
                }
            });
        }
        if let Some((o, _)) = self.sched.upcoming(0) {
            self.for_stencil_cells(o, |h| prefetch(&d[h as usize]));
        }
    }

    /// Calls `f` with the middle cell of each stencil row of disk `o` (a
    /// row's three heads share a line but at its ends).
    #[inline(always)]
    fn for_stencil_rows(&self, o: u32, mut f: impl FnMut(usize)) {
        let nx = self.grid.nx as usize;
        let c = self.disks.d[o as usize].cell as usize;
        for row in [c.wrapping_sub(nx), c, c.wrapping_add(nx)] {
            f(row);
        }
    }

    /// Calls `f` with the head disk of each non-empty stencil cell of disk
    /// `o`.
    #[inline(always)]
    fn for_stencil_cells(&self, o: u32, mut f: impl FnMut(u32)) {
        let heads = self.grid.heads();
        self.for_stencil_rows(o, |row| {
            for cell in [row.wrapping_sub(1), row, row.wrapping_add(1)] {
                if let Some(&h) = heads.get(cell)
                    && h != NONE
                {
                    f(h);
                }
            }
        });
    }
}

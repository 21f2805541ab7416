//! Prefetching for the events queued next: at large N every event reads
//! a few dozen cache lines at random in memory, and each read waits for
//! DRAM unless it was asked for early.
//!
//! A three-stage pipeline over the next three queue entries, one stage each
//! per event: the disk records of the entry three ahead, the cell heads of
//! the stencil of the entry two ahead (its record arrived one event ago),
//! and the first disk of each stencil cell of the next entry (its heads
//! arrived one event ago). Stale entries waste a prefetch, nothing else:
//! no value read here decides anything.

use edisks_events::NO_PARTNER;
use edisks_geometry::Field;
use edisks_memory::prefetch;

use crate::Observer;
use crate::boundary::Boundary;
use crate::disks::NONE;
use crate::rules::CollisionRule;
use crate::system::System;

/// Systems smaller than this fit in the caches and skip the pipeline
/// (measured: docs/perf.md, "Memory at large N").
pub(crate) const LOOKAHEAD_MIN_DISKS: usize = 50_000;

impl<F: Field, B: Boundary, C: CollisionRule, O: Observer> System<F, B, C, O> {
    /// One step of each stage (see the module documentation).
    #[inline(always)]
    pub(crate) fn prefetch_upcoming(&self) {
        let d = &self.disks.d[..];
        if let Some((o, p)) = self.sched.upcoming(2) {
            prefetch(&d[o as usize]);
            if p != NO_PARTNER {
                prefetch(&d[p as usize]);
            }
        }
        let nx = self.grid.nx as usize;
        if let Some((o, _)) = self.sched.upcoming(1) {
            let c = d[o as usize].cell as usize;
            for row in [c.wrapping_sub(nx), c, c.wrapping_add(nx)] {
                if let Some(h) = self.grid.heads().get(row) {
                    prefetch(h);
                }
            }
        }
        if let Some((o, _)) = self.sched.upcoming(0) {
            let c = d[o as usize].cell as usize;
            for row in [c.wrapping_sub(nx), c, c.wrapping_add(nx)] {
                for cell in [row.wrapping_sub(1), row, row.wrapping_add(1)] {
                    if let Some(&h) = self.grid.heads().get(cell)
                        && h != NONE
                    {
                        prefetch(&d[h as usize]);
                    }
                }
            }
        }
    }
}

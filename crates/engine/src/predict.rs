//! Predicting events: for one disk, its earliest wall contact, cell exit
//! or pair contact in the 3 x 3 cells around it, scheduled as its one
//! event. Read in call order: `predict` (from scratch), then what it
//! calls; then the two cheaper forms, `predict_after_crossing` (only the
//! newly adjacent cells) and `predict_pair` (the two disks of a
//! collision, shared cells scanned once); then the kernels.

use edisks_events::NO_PARTNER;
use edisks_geometry::{Field, Vec2, time_of_cell_exit, time_of_contact_disk_disk_before};

use crate::Observer;
use crate::boundary::Boundary;
use crate::cells::Neighbour;
use crate::disks::{BestPair, Disk, NONE};
use crate::kind::Kind;
use crate::rules::CollisionRule;
use crate::system::System;

/// The disk diameter: the unit of length.
const DIAMETER: f64 = 1.0;

impl<F: Field, B: Boundary, C: CollisionRule, O: Observer> System<F, B, C, O> {
    /// Predicts disk `i` from scratch: wall, cell edge and every partner in
    /// the 3 x 3 cells around it.
    pub fn predict(&mut self, i: u32) {
        let di = self.disks.d[i as usize];
        let (cx, cy) = self.grid.coords(di.cell);
        let (wall, horizon) = self.wall_and_exit(&di, cx, cy);
        let mut best = BestPair::NONE;
        let mut h = horizon;
        if self.grid.interior(cx, cy) {
            // Three runs of three cells, no images: the common case.
            let nx = self.grid.nx;
            let c = di.cell;
            for row in [c - nx, c, c + nx] {
                // An array, not `row - 1..=row + 1`: inclusive ranges cost
                // an extra flag test per step.
                for cell in [row - 1, row, row + 1] {
                    self.scan_cell::<false>(&di, cell, Vec2::zeros(), &mut best, &mut h);
                }
            }
        } else {
            let mut nb = [Neighbour {
                cell: 0,
                shift: Vec2::zeros(),
            }; 9];
            let count = self.grid.full_stencil(cx, cy, &mut nb);
            self.scan_shifted(&di, &nb[..count], &mut best, &mut h);
        }
        self.commit(i, best, wall);
    }

    /// The earliest wall contact or cell exit of disk `d` in cell (cx, cy),
    /// and the time of the wall contact alone: pairs later than a wall
    /// contact can be pruned (the contact changes the disk and forces a full
    /// prediction), pairs later than a cell exit cannot (the kept best pair
    /// must be exact).
    #[inline(always)]
    fn wall_and_exit(&self, d: &Disk, cx: u32, cy: u32) -> (Option<(f64, Kind)>, f64) {
        let now = self.now;
        let g = self.field.g();
        let (lo, hi) = self.grid.bounds_xy(cx, cy);
        let (mut wall_time, mut wall_kind) = (f64::INFINITY, Kind::Floor);
        if self.boundary.wall_reachable(lo.y, hi.y)
            && let Some((dt, kind)) = self.boundary.wall_event(d.r.y, d.v.y, g)
        {
            let t = d.t + dt;
            (wall_time, wall_kind) = (if t < now { now } else { t }, kind);
        }
        let (exit, exit_kind) = time_of_cell_exit::<Kind>(d.r, d.v, d.t, g, lo, hi, now);
        let best = if exit < wall_time {
            Some((exit, exit_kind))
        } else if wall_time < f64::INFINITY {
            Some((wall_time, wall_kind))
        } else {
            None
        };
        (best, wall_time)
    }

    /// Checks disk `di` (index `i`) against the disks of `cell`, whose
    /// images sit at their positions plus `shift` (only read if `SHIFTED`);
    /// updates `best` and the pruning `horizon`.
    #[inline(always)]
    fn scan_cell<const SHIFTED: bool>(
        &self,
        di: &Disk,
        cell: u32,
        shift: Vec2,
        best: &mut BestPair,
        horizon: &mut f64,
    ) {
        let disks = &self.disks.d[..];
        let mut j = self.grid.head(cell);
        while j != NONE {
            let dj = &disks[j as usize];
            // The disk itself (same image) is rejected inside as receding.
            if let Some(t) = pair_time::<F, SHIFTED>(&self.field, di, dj, shift, *horizon) {
                self.offer(t, j, best, horizon);
            }
            j = dj.next;
        }
    }

    /// Takes a contact at `t` with partner `j` into `best` if it is earlier.
    #[inline(always)]
    fn offer(&self, t: f64, j: u32, best: &mut BestPair, horizon: &mut f64) {
        // Contact times are never NaN, so a plain select does
        // (`f64::max` spends instructions on NaN handling).
        let t = if t < self.now { self.now } else { t };
        // Equal times go to the lower partner index, so the choice
        // does not depend on the order of the cell lists (which a
        // restored run rebuilds differently).
        if t < best.time || (t == best.time && j < best.partner) {
            *best = BestPair {
                time: t,
                partner: j,
                stamp: 0,
            };
            if t < *horizon {
                *horizon = t;
            }
        }
    }

    /// Checks disk `di` against a list of cells with image shifts.
    #[inline(always)]
    fn scan_shifted(&self, di: &Disk, cells: &[Neighbour], best: &mut BestPair, h: &mut f64) {
        for n in cells {
            if n.shift == Vec2::zeros() {
                self.scan_cell::<false>(di, n.cell, n.shift, best, h);
            } else {
                self.scan_cell::<true>(di, n.cell, n.shift, best, h);
            }
        }
    }

    /// Stores the best pair and schedules the earliest event.
    #[inline(always)]
    fn commit(&mut self, i: u32, mut best: BestPair, other: Option<(f64, Kind)>) {
        if best.partner != NONE {
            best.stamp = self.sched.counter(best.partner);
        }
        self.disks.d[i as usize].best = best;
        // One call site, so that the inlined push is not duplicated.
        let (t, partner, kind) = match other {
            Some((t, kind)) if t <= best.time => (t, NO_PARTNER, kind),
            _ if best.partner != NONE => (best.time, best.partner, Kind::Collision),
            _ => return,
        };
        self.sched.schedule(t, i, partner, kind);
    }

    /// After a crossing into a new cell in direction (dx, dy): only the newly
    /// adjacent cells need looking at, if the partner found before is still
    /// valid (its trajectory unchanged).
    pub(crate) fn predict_after_crossing(&mut self, i: u32, dx: i64, dy: i64) {
        let iu = i as usize;
        let old = self.disks.d[iu].best;
        if old.partner != NONE && self.sched.counter(old.partner) != old.stamp {
            return self.predict(i);
        }
        let di = self.disks.d[iu];
        let (cx, cy) = self.grid.coords(di.cell);
        let (wall, horizon) = self.wall_and_exit(&di, cx, cy);
        let mut best = old;
        let mut h = if old.time < horizon {
            old.time
        } else {
            horizon
        };
        if self.grid.interior(cx, cy) {
            // The far column or row of the new stencil, no images: three
            // cells straight from the index (the general stencil costs
            // several times the scan of three mostly empty cells).
            let (c, nx) = (di.cell, self.grid.nx);
            let edge = if dx > 0 {
                let e = c + 1;
                [e - nx, e, e + nx]
            } else if dx < 0 {
                let e = c - 1;
                [e - nx, e, e + nx]
            } else {
                let e = if dy > 0 { c + nx } else { c - nx };
                [e - 1, e, e + 1]
            };
            for cell in edge {
                self.scan_cell::<false>(&di, cell, Vec2::zeros(), &mut best, &mut h);
            }
        } else {
            let mut nb = [Neighbour {
                cell: 0,
                shift: Vec2::zeros(),
            }; 9];
            let count = self.grid.leading_edge(cx, cy, dx, dy, &mut nb);
            self.scan_shifted(&di, &nb[..count], &mut best, &mut h);
        }
        self.commit(i, best, wall);
    }

    /// Predicts the two disks of a collision just processed: the same as
    /// `predict(a); predict(b)` (the same bests, the same pushes in the
    /// same order), with the cells their stencils share scanned once.
    /// Contact puts their cells at most one apart in each direction.
    #[inline(never)]
    pub(crate) fn predict_pair(&mut self, a: u32, b: u32) {
        let da = self.disks.d[a as usize];
        let db = self.disks.d[b as usize];
        let (ax, ay) = self.grid.coords(da.cell);
        let (bx, by) = self.grid.coords(db.cell);
        if !(self.grid.interior(ax, ay) && self.grid.interior(bx, by))
            || ax.abs_diff(bx) > 1
            || ay.abs_diff(by) > 1
            || da.t != db.t
        {
            self.predict(a);
            self.predict(b);
            return;
        }
        let (wall_a, ha) = self.wall_and_exit(&da, ax, ay);
        let (wall_b, hb) = self.wall_and_exit(&db, bx, by);
        let mut best = [BestPair::NONE; 2];
        let mut h = [ha, hb];
        let p = &self.pair_stencils[(3 * (bx + 1 - ax) + (by + 1 - ay)) as usize];
        let zero = Vec2::zeros();
        for &o in &p.shared[..p.n_shared] {
            self.scan_cell_pair(&da, &db, da.cell.wrapping_add(o), &mut best, &mut h);
        }
        for &o in &p.only_a[..p.n_a] {
            let cell = da.cell.wrapping_add(o);
            self.scan_cell::<false>(&da, cell, zero, &mut best[0], &mut h[0]);
        }
        for &o in &p.only_b[..p.n_b] {
            let cell = db.cell.wrapping_add(o);
            self.scan_cell::<false>(&db, cell, zero, &mut best[1], &mut h[1]);
        }
        self.commit(a, best[0], wall_a);
        self.commit(b, best[1], wall_b);
    }

    /// [`Self::scan_cell`] for two disks `a` and `b` at once, both with
    /// state time `t0` (the two of a collision just processed), neither
    /// shifted: each candidate is moved to `t0` once for both. The
    /// arithmetic is that of `pair_time` (which moves the candidate, never
    /// the disk at the later time), so the results are the same bits.
    #[inline(always)]
    fn scan_cell_pair(
        &self,
        a: &Disk,
        b: &Disk,
        cell: u32,
        best: &mut [BestPair; 2],
        h: &mut [f64; 2],
    ) {
        let t0 = a.t;
        let disks = &self.disks.d[..];
        let mut j = self.grid.head(cell);
        while j != NONE {
            let dj = &disks[j as usize];
            if dj.t <= t0 {
                let (rj, vj) = dj.at(&self.field, t0);
                if let Some(t) =
                    time_of_contact_disk_disk_before(a.r - rj, a.v - vj, t0, DIAMETER, h[0])
                {
                    self.offer(t, j, &mut best[0], &mut h[0]);
                }
                if let Some(t) =
                    time_of_contact_disk_disk_before(b.r - rj, b.v - vj, t0, DIAMETER, h[1])
                {
                    self.offer(t, j, &mut best[1], &mut h[1]);
                }
            } else {
                // Never seen (no state is later than now); kept exact anyway.
                if let Some(t) = pair_time::<F, false>(&self.field, a, dj, Vec2::zeros(), h[0]) {
                    self.offer(t, j, &mut best[0], &mut h[0]);
                }
                if let Some(t) = pair_time::<F, false>(&self.field, b, dj, Vec2::zeros(), h[1]) {
                    self.offer(t, j, &mut best[1], &mut h[1]);
                }
            }
            j = dj.next;
        }
    }
}

/// Contact time (local) of disk `a` with the image of disk `b` at `b`'s
/// position plus `s` (`s` read only if `SHIFTED`), or None if they recede or
/// cannot touch before `horizon`.
///
/// A pure function of the two delayed states, and bitwise the same from
/// either side (`pair_time(b, a, -s) == pair_time(a, b, s)`), which keeps
/// restarts bit-identical without ordering the pair by index: the disk with
/// the earlier state time is moved to the later one (a move by 0 is exact),
/// `b - a` is exactly `-(a - b)`, the shift is applied last, and the contact
/// kernel is symmetric under `(dr, dv) -> (-dr, -dv)`.
#[inline(always)]
fn pair_time<F: Field, const SHIFTED: bool>(
    field: &F,
    a: &Disk,
    b: &Disk,
    s: Vec2,
    horizon: f64,
) -> Option<f64> {
    let (t0, mut dr, dv) = if a.t >= b.t {
        let (rb, vb) = b.at(field, a.t);
        (a.t, a.r - rb, a.v - vb)
    } else {
        let (ra, va) = a.at(field, b.t);
        (b.t, ra - b.r, va - b.v)
    };
    if SHIFTED {
        dr -= s;
    }
    time_of_contact_disk_disk_before(dr, dv, t0, DIAMETER, horizon)
}

#[cfg(test)]
mod tests {
    use super::{BestPair, Disk, NONE, pair_time};
    use crate::testutil::lcg;
    use edisks_geometry::{Gravity, NoField, Vec2};

    fn disk(s: &mut u64) -> Disk {
        Disk {
            r: Vec2::new(3.0 * lcg(s), 3.0 * lcg(s)),
            v: Vec2::new(2.0 * lcg(s) - 1.0, 2.0 * lcg(s) - 1.0),
            // Equal times are common (both just updated): make them so often.
            t: if lcg(s) < 0.3 { 0.5 } else { lcg(s) },
            next: NONE,
            cell: 0,
            best: BestPair::NONE,
        }
    }

    /// Both disks of a pair predict the very same bits, whichever is first.
    #[test]
    fn pair_time_is_bitwise_symmetric() {
        let mut s = 7;
        let mut hits = 0;
        for k in 0..200_000 {
            let (a, b) = (disk(&mut s), disk(&mut s));
            let shift = if k % 3 == 0 {
                Vec2::new(-3.0, 0.0)
            } else {
                Vec2::zeros()
            };
            let g = Gravity { g: 0.004 };
            let ab = pair_time::<_, true>(&g, &a, &b, shift, f64::INFINITY);
            let ba = pair_time::<_, true>(&g, &b, &a, -shift, f64::INFINITY);
            assert_eq!(ab.map(f64::to_bits), ba.map(f64::to_bits), "{a:?} {b:?}");
            let ab = pair_time::<_, false>(&NoField, &a, &b, shift, f64::INFINITY);
            let ba = pair_time::<_, false>(&NoField, &b, &a, shift, f64::INFINITY);
            assert_eq!(ab.map(f64::to_bits), ba.map(f64::to_bits), "{a:?} {b:?}");
            hits += usize::from(ab.is_some());
        }
        assert!(hits > 10_000, "too few contacts tested: {hits}");
        // A disk never collides with itself.
        let a = disk(&mut s);
        assert_eq!(
            pair_time::<_, false>(&NoField, &a, &a, Vec2::zeros(), f64::INFINITY),
            None
        );
    }
}

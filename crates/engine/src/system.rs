//! The event loop of one system, generic over field, boundary, pair rule
//! and observer.

use edisks_bath::Rng;
use edisks_events::{CalendarQueue, Event, LazyScheduler, NO_PARTNER, Popped};
use edisks_geometry::{Field, Vec2, time_of_cell_exit, time_of_contact_disk_disk_before};

use crate::boundary::Boundary;
use crate::cells::{Grid, Neighbour, PairStencil};
use crate::disks::{BestPair, Disk, Disks, NONE};
use crate::kind::Kind;
use crate::rules::CollisionRule;
use crate::{
    CollisionRecord, Counters, EngineError, Ledger, Observer, SampleClock, SystemInfo, WallRecord,
};

pub(crate) type Scheduler = LazyScheduler<Kind, CalendarQueue<Event<Kind>>>;

/// Events between two checks for inelastic collapse.
const COLLAPSE_WINDOW: u64 = 1 << 20;
/// Simulated time a collapse window must advance, in tau.
const COLLAPSE_MIN_ADVANCE: f64 = 1e-9;
/// The disk diameter: the unit of length.
const DIAMETER: f64 = 1.0;

/// One system of disks and everything that advances it.
pub(crate) struct System<F: Field, B: Boundary, C: CollisionRule, O: Observer> {
    pub field: F,
    pub boundary: B,
    pub rule: C,
    pub observer: O,
    pub disks: Disks,
    pub grid: Grid,
    pub sched: Scheduler,
    pub rng: Rng,
    /// Local time of the last processed event (or limit).
    pub now: f64,
    /// Absolute time of local time 0.
    pub origin: f64,
    pub next_rebase: f64,
    pub rebase_interval: f64,
    pub counters: Counters,
    pub ledger: Ledger,
    pub sampling: Option<SampleClock>,
    pub info: SystemInfo,
    pub restitution: f64,
    pub collapse_window_time: f64,
    pub last_pair: (u32, u32),
    scratch_r: Vec<Vec2>,
    scratch_v: Vec<Vec2>,
    scratch_img: Vec<i64>,
    /// `grid.pair_stencils()`, for predicting the two disks of a collision.
    pair_stencils: [PairStencil; 9],
    /// Whether to prefetch for the next events (large systems only).
    lookahead: bool,
}

impl<F: Field, B: Boundary, C: CollisionRule, O: Observer> System<F, B, C, O> {
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        field: F,
        boundary: B,
        rule: C,
        observer: O,
        disks: Disks,
        grid: Grid,
        rng: Rng,
        info: SystemInfo,
        restitution: f64,
        rebase_interval: f64,
    ) -> Self {
        let n = disks.len();
        // Room for the steady state's 1.1-1.5 entries per disk, so that the
        // slab never grows by copying during a run (a copy of a large block
        // briefly holds both: the peak memory per disk).
        let sched = LazyScheduler::new(n, CalendarQueue::with_capacity(n + n / 2));
        let pair_stencils = grid.pair_stencils();
        System {
            field,
            boundary,
            rule,
            observer,
            disks,
            grid,
            sched,
            rng,
            now: 0.0,
            origin: 0.0,
            next_rebase: rebase_interval,
            rebase_interval,
            counters: Counters::default(),
            ledger: Ledger::default(),
            sampling: None,
            info,
            restitution,
            collapse_window_time: 0.0,
            last_pair: (NONE, NONE),
            scratch_r: Vec::new(),
            scratch_v: Vec::new(),
            scratch_img: Vec::new(),
            pair_stencils,
            lookahead: n >= crate::lookahead::LOOKAHEAD_MIN_DISKS,
        }
    }

    /// Puts every disk into its stored cell and predicts all events.
    pub fn rebuild(&mut self) {
        self.sched.clear();
        for i in 0..self.disks.len() as u32 {
            self.predict(i);
        }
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

    /// Predicts the two disks of a collision just processed: the same as
    /// `predict(a); predict(b)` (the same bests, the same pushes in the
    /// same order), with the cells their stencils share scanned once.
    /// Contact puts their cells at most one apart in each direction.
    #[inline(never)]
    fn predict_pair(&mut self, a: u32, b: u32) {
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

    /// After a crossing into a new cell in direction (dx, dy): only the newly
    /// adjacent cells need looking at, if the partner found before is still
    /// valid (its trajectory unchanged).
    fn predict_after_crossing(&mut self, i: u32, dx: i64, dy: i64) {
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

    /// Emits every sample of the grid due at or before local time `t`.
    fn samples_until(&mut self, t: f64) {
        while let Some(clock) = self.sampling {
            if clock.next > t {
                break;
            }
            if O::WANTS_SAMPLES {
                self.take_sample(clock.next, clock.index);
            }
            let c = self.sampling.as_mut().expect("sampling");
            c.index += 1;
            c.next += c.interval;
        }
    }

    /// Positions (wrapped), velocities and images of all disks at local `t`.
    pub fn state_at(
        &self,
        t: f64,
        r_out: &mut Vec<Vec2>,
        v_out: &mut Vec<Vec2>,
        img_out: &mut Vec<i64>,
    ) {
        let n = self.disks.len();
        r_out.clear();
        v_out.clear();
        img_out.clear();
        let w = self.info.width;
        for i in 0..n {
            let (mut r, v) = self.disks.at(&self.field, i, t);
            let mut img = self.disks.image[i];
            // Round-off may put a centre a hair past the periodic edge before its wrap event.
            if r.x >= w {
                r.x -= w;
                img += 1;
            } else if r.x < 0.0 {
                r.x += w;
                img -= 1;
            }
            if B::PERIODIC_Y {
                let h = self.info.height;
                r.y = r.y.rem_euclid(h);
            }
            r_out.push(r);
            v_out.push(v);
            img_out.push(img);
        }
    }

    fn take_sample(&mut self, t: f64, index: u64) {
        let mut r = std::mem::take(&mut self.scratch_r);
        let mut v = std::mem::take(&mut self.scratch_v);
        let mut img = std::mem::take(&mut self.scratch_img);
        self.state_at(t, &mut r, &mut v, &mut img);
        let snap = crate::Snapshot {
            time: self.origin + t,
            index,
            positions: &r,
            velocities: &v,
            images: &img,
            info: &self.info,
        };
        self.observer.sample(&snap);
        self.scratch_r = r;
        self.scratch_v = v;
        self.scratch_img = img;
    }

    /// Runs events until a limit; the decisions depend only on the state
    /// and the limits, never on where earlier calls stopped.
    pub fn run(&mut self, limits: crate::Limits) -> Result<crate::Stop, EngineError> {
        let start_events = self.counters.events;
        loop {
            // Recomputed each time: a re-basing moves the origin.
            let until_local = limits.until_time - self.origin;
            if self.counters.collisions >= limits.until_collisions {
                return Ok(crate::Stop::Collisions);
            }
            if self.counters.events - start_events >= limits.max_events {
                return Ok(crate::Stop::Events);
            }
            // The scheduler drops stale entries inside the pop, so the entry
            // it returns may lie beyond the time limit: then it is put back
            // (or, if orphaned, re-predicted) without advancing time.
            match self.sched.pop_not_after(until_local) {
                None => {
                    // Nothing pending up to the limit (or nothing at all).
                    if !until_local.is_finite() {
                        return Err(EngineError::Integrity(
                            "no event will ever happen (every disk at rest or flying freely forever)"
                                .into(),
                        ));
                    }
                    self.samples_until(until_local);
                    self.now = self.now.max(until_local);
                    return Ok(crate::Stop::Time);
                }
                Some(Popped::Orphaned { time, owner }) => {
                    if time <= until_local {
                        self.samples_until(time);
                        self.now = self.now.max(time);
                    }
                    self.predict(owner);
                }
                Some(Popped::Valid(ev)) if ev.time > until_local => {
                    self.sched.schedule(ev.time, ev.owner, ev.partner, ev.kind);
                }
                Some(Popped::Valid(ev)) => {
                    // Samples due before the event see the states before it
                    // (taken after it, the disks it changed would be moved
                    // backwards along their new velocities).
                    self.samples_until(ev.time);
                    self.now = self.now.max(ev.time);
                    if self.lookahead {
                        self.prefetch_upcoming();
                    }
                    self.process(ev);
                    self.counters.events += 1;
                    if self.counters.events.is_multiple_of(COLLAPSE_WINDOW) {
                        self.check_collapse()?;
                    }
                    if self.now >= self.next_rebase {
                        self.rebase();
                    }
                }
            }
        }
    }

    fn check_collapse(&mut self) -> Result<(), EngineError> {
        let t = self.origin + self.now;
        let advance = t - self.collapse_window_time;
        self.collapse_window_time = t;
        if advance < COLLAPSE_MIN_ADVANCE {
            return Err(EngineError::Collapse {
                time: t,
                events: COLLAPSE_WINDOW,
                advance,
                a: self.last_pair.0,
                b: self.last_pair.1,
            });
        }
        Ok(())
    }

    fn process(&mut self, ev: Event<Kind>) {
        match ev.kind {
            Kind::Collision => self.collide(ev.owner, ev.partner),
            Kind::Floor | Kind::Lid => self.touch_wall(ev.owner, ev.kind),
            Kind::CrossLeft | Kind::CrossRight | Kind::CrossDown | Kind::CrossUp => {
                self.cross(ev.owner, ev.kind)
            }
        }
    }

    fn collide(&mut self, i: u32, j: u32) {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        let (au, bu) = (a as usize, b as usize);
        let t = self.now;
        let (ra, va) = self.disks.advance(&self.field, au, t);
        let (rb, vb) = self.disks.advance(&self.field, bu, t);
        let mut dr = ra - rb;
        let w = self.info.width;
        dr.x = nearest_image(dr.x, w);
        if B::PERIODIC_Y {
            dr.y = nearest_image(dr.y, self.info.height);
        }
        let dist = dr.norm();
        let n = dr / dist;
        let vn = n.dot(&(va - vb));
        self.sched.invalidate(a);
        self.sched.invalidate(b);
        self.last_pair = (a, b);
        if vn < 0.0 {
            let (r, tc_elastic) = self.rule.restitution(a, b, t);
            let dv = n * (0.5 * (1.0 + r) * vn);
            let va2 = va - dv;
            let vb2 = vb + dv;
            let lost = if C::DISSIPATIVE {
                let lost = 0.5 * (va.norm_squared() + vb.norm_squared())
                    - 0.5 * (va2.norm_squared() + vb2.norm_squared());
                self.ledger.dissipated += lost;
                lost
            } else {
                0.0
            };
            self.ledger.virial -= dr.dot(&dv);
            self.disks.d[au].v = va2;
            self.disks.d[bu].v = vb2;
            self.counters.collisions += 1;
            if tc_elastic {
                self.counters.tc_activations += 1;
            }
            if O::WANTS_EVENTS && self.sampling.is_some() {
                let mut pos = ra;
                pos.x = pos.x.rem_euclid(w);
                self.observer.collision(&CollisionRecord {
                    time: self.origin + t,
                    i: a,
                    j: b,
                    position_i: pos,
                    normal: n,
                    normal_speed: vn,
                    energy_lost: lost,
                    tc_elastic,
                });
            }
        }
        // Without a field a candidate's move is two multiply-adds, less than
        // the bookkeeping of the shared scan (callgrind: +1.4 % per event
        // in the elastic box); `NoField::g` is a constant, so this folds.
        if self.field.g() == 0.0 {
            self.predict(a);
            self.predict(b);
        } else {
            self.predict_pair(a, b);
        }
    }

    fn touch_wall(&mut self, i: u32, kind: Kind) {
        let iu = i as usize;
        let t = self.now;
        let (r, v) = self.disks.advance(&self.field, iu, t);
        let v_out = self.boundary.bounce(kind, v, &mut self.rng);
        let gain = 0.5 * (v_out.norm_squared() - v.norm_squared());
        let dp = v_out - v;
        if kind == Kind::Floor {
            self.ledger.floor_input += gain;
            self.counters.floor_hits += 1;
        } else {
            self.ledger.lid_input += gain;
            self.counters.lid_hits += 1;
        }
        self.ledger.wall_impulse[0] += dp.x;
        self.ledger.wall_impulse[1] += dp.y;
        self.disks.d[iu].v = v_out;
        self.sched.invalidate(i);
        if O::WANTS_EVENTS && self.sampling.is_some() {
            self.observer.wall(&WallRecord {
                time: self.origin + t,
                i,
                x: r.x.rem_euclid(self.info.width),
                v_in: v,
                v_out,
                floor: kind == Kind::Floor,
            });
        }
        self.predict(i);
    }

    fn cross(&mut self, i: u32, kind: Kind) {
        let iu = i as usize;
        let old = self.disks.d[iu].cell;
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let (mut cx, mut cy) = self.grid.coords(old);
        let mut wrap = Vec2::zeros();
        let (dx, dy) = match kind {
            Kind::CrossLeft => (-1, 0),
            Kind::CrossRight => (1, 0),
            Kind::CrossDown => (0, -1),
            _ => (0, 1),
        };
        match kind {
            Kind::CrossLeft if cx == 0 => {
                cx = nx - 1;
                wrap.x = self.info.width;
            }
            Kind::CrossLeft => cx -= 1,
            Kind::CrossRight if cx + 1 == nx => {
                cx = 0;
                wrap.x = -self.info.width;
            }
            Kind::CrossRight => cx += 1,
            Kind::CrossDown if cy == 0 => {
                cy = ny - 1;
                wrap.y = self.info.height;
            }
            Kind::CrossDown => cy -= 1,
            _ if cy + 1 == ny => {
                cy = 0;
                wrap.y = -self.info.height;
            }
            _ => cy += 1,
        }
        let new = self.grid.index(cx, cy);
        self.disks.unlink(self.grid.head_mut(old), i);
        self.disks.link(self.grid.head_mut(new), i, new);
        self.counters.cell_crossings += 1;
        if wrap != Vec2::zeros() {
            // Moving the stored position changes the disk's state bits, so its
            // partners' predictions must be redone from the new state.
            let t = self.now;
            self.disks.advance(&self.field, iu, t);
            self.disks.d[iu].r += wrap;
            if wrap.x < 0.0 {
                self.disks.image[iu] += 1;
            } else if wrap.x > 0.0 {
                self.disks.image[iu] -= 1;
            }
            self.sched.invalidate(i);
            self.predict(i);
        } else {
            self.predict_after_crossing(i, dx, dy);
        }
    }

    /// Shifts the local time origin to now so that time differences keep
    /// their digits however long the run, then predicts everything anew.
    fn rebase(&mut self) {
        let shift = self.now;
        for d in &mut self.disks.d {
            d.t -= shift;
        }
        self.rule.rebase(shift);
        if let Some(c) = self.sampling.as_mut() {
            c.next -= shift;
        }
        self.origin += shift;
        self.now = 0.0;
        self.next_rebase = self.rebase_interval;
        self.counters.rebases += 1;
        self.rebuild();
    }

    /// Kinetic plus potential energy and momentum at local `t`.
    pub fn energy_momentum_at(&self, t: f64) -> (f64, Vec2) {
        let g = self.field.g();
        let mut e = 0.0;
        let mut p = Vec2::zeros();
        for i in 0..self.disks.len() {
            let (r, v) = self.disks.at(&self.field, i, t);
            e += 0.5 * v.norm_squared() + g * r.y;
            p += v;
        }
        (e, p)
    }
}

/// `d - p * (d / p).round()` for a separation `d` of two wrapped centres
/// (`|d| < 1.5 p`), bit for bit, without the division and the library call
/// of `round`: the quotient rounds to +-1 exactly when `|d| >= p / 2` (the
/// halving is exact, the correctly rounded division is monotone, and just
/// below p / 2 the quotient stays below 0.5), and then `p * 1.0 == p`.
#[inline(always)]
fn nearest_image(d: f64, p: f64) -> f64 {
    let half = 0.5 * p;
    if d >= half {
        d - p
    } else if d <= -half {
        d + p
    } else {
        // `d - p * (+-0.0)` is `d`, except that -0.0 becomes +0.0.
        d + 0.0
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
    use edisks_geometry::{Gravity, NoField, Vec2};

    /// A small deterministic generator (no dependency needed).
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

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

    /// The nearest-image shift equals the division-and-round form bit for bit.
    #[test]
    fn nearest_image_matches_round() {
        let mut s = 11;
        for p in [1.0, 3.0, 80.0, 200.0, 79.823_456_7] {
            let half: f64 = 0.5 * p;
            let mut cases = vec![0.0, -0.0, half, -half, p, -p, 1.2 * p, -1.2 * p];
            for x in [half, -half] {
                cases.push(f64::from_bits(x.to_bits() - 1));
                cases.push(f64::from_bits(x.to_bits() + 1));
            }
            for _ in 0..10_000 {
                cases.push((2.8 * lcg(&mut s) - 1.4) * p);
            }
            for d in cases {
                let reference = d - p * (d / p).round();
                assert_eq!(
                    super::nearest_image(d, p).to_bits(),
                    reference.to_bits(),
                    "{d} {p}"
                );
            }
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

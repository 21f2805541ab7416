//! One system of disks: its type, its construction (fresh or from a
//! checkpoint), and the event loop, generic over field, boundary, pair rule
//! and observer. Read in call order: `run`, then what it calls (the event
//! handlers, the collapse check, sampling). Predicting events lives in
//! `predict.rs`, prefetching for the next events in `lookahead.rs`.

use edisks_bath::Rng;
use edisks_events::{CalendarQueue, Event, LazyScheduler, Popped};
use edisks_geometry::{Field, Vec2};

use crate::boundary::Boundary;
use crate::cells::{Grid, PairStencil};
use crate::disks::{Disks, NONE};
use crate::image::nearest_image;
use crate::kind::Kind;
use crate::rules::CollisionRule;
use crate::{
    Checkpoint, CollisionRecord, Counters, EngineError, Ledger, Observer, SampleClock, SystemInfo,
    WallRecord,
};

pub(crate) type Scheduler = LazyScheduler<Kind, CalendarQueue<Event<Kind>>>;

/// Systems smaller than this fit in the caches and skip the lookahead
/// pipeline (measured: docs/perf.md, "Session 3: memory at large N").
const LOOKAHEAD_MIN_DISKS: usize = 50_000;
/// Events between two checks for inelastic collapse.
const COLLAPSE_WINDOW: u64 = 1 << 20;
/// Simulated time a collapse window must advance, in tau.
const COLLAPSE_MIN_ADVANCE: f64 = 1e-9;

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
    /// Set by a collision below [`crate::error::SLOWEST_COLLISION`]; the
    /// loop returns it after that event, and every later `advance` at once
    /// (the system is not continued: its `next_rebase` stays at -inf).
    pub below_precision: Option<EngineError>,
    scratch_r: Vec<Vec2>,
    scratch_v: Vec<Vec2>,
    scratch_img: Vec<i64>,
    /// `grid.pair_stencils()`, for predicting the two disks of a collision.
    pub(crate) pair_stencils: [PairStencil; 9],
    /// Whether to prefetch for the next events (large systems only).
    lookahead: bool,
}

impl<F: Field, B: Boundary, C: CollisionRule, O: Observer> System<F, B, C, O> {
    /// A system ready to run: the disks linked into the cells of `grid`,
    /// every event predicted. Without `resume` it starts at local time 0
    /// with zero counters and its initial energy and momentum in the
    /// ledger; with it, it continues the checkpoint (its clock, counters,
    /// ledgers, sampling clock and collapse window; the disks, generator
    /// and rule come restored from it in the other arguments).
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
        resume: Option<&Checkpoint>,
    ) -> Self {
        let n = disks.len();
        // Room for the steady state's 1.1-1.5 entries per disk, so that the
        // slab never grows by copying during a run (a copy of a large block
        // briefly holds both: the peak memory per disk).
        let sched = LazyScheduler::new(n, CalendarQueue::with_capacity(n + n / 2));
        let pair_stencils = grid.pair_stencils();
        let mut sys = System {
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
            below_precision: None,
            scratch_r: Vec::new(),
            scratch_v: Vec::new(),
            scratch_img: Vec::new(),
            pair_stencils,
            lookahead: n >= LOOKAHEAD_MIN_DISKS,
        };
        match resume {
            Some(ck) => {
                sys.now = ck.local_time;
                sys.origin = ck.time_origin;
                sys.next_rebase = ck.next_rebase;
                sys.counters = ck.counters;
                sys.ledger = ck.ledger;
                sys.sampling = ck.sampling;
                sys.collapse_window_time = ck.collapse_window_time;
            }
            None => {
                let (e, p) = sys.energy_momentum_at(0.0);
                sys.ledger.initial_energy = e;
                sys.ledger.initial_momentum = [p.x, p.y];
            }
        }
        sys.rebuild();
        sys
    }

    /// Puts every disk into its stored cell and predicts all events.
    fn rebuild(&mut self) {
        self.sched.clear();
        for i in 0..self.disks.len() as u32 {
            self.predict(i);
        }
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
                        // A collision below the precision floor brings this
                        // branch forward (`next_rebase = -inf`): no test of
                        // its own on every event.
                        if let Some(e) = &self.below_precision {
                            return Err(e.clone());
                        }
                        self.rebase();
                    }
                }
            }
        }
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
            if vn > -crate::error::SLOWEST_COLLISION {
                self.stop_below_precision(vn, a, b);
            }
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

    /// Records the error and brings the loop's rebase test forward, so
    /// the run stops after this event.
    #[cold]
    fn stop_below_precision(&mut self, vn: f64, a: u32, b: u32) {
        self.below_precision = Some(EngineError::BelowPrecision {
            time: self.origin + self.now,
            normal_speed: vn,
            a,
            b,
        });
        self.next_rebase = f64::NEG_INFINITY;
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

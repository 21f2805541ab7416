//! The engine's only outward interface during a run: observer hooks.
//!
//! An observer is a type parameter of the system, so the no-op observer `()`
//! compiles every hook to nothing. Samples arrive on a uniform time grid
//! (never per event); the event hooks arrive per event and must be cheap.

use edisks_geometry::Vec2;

/// Fixed facts about the system that observers need to interpret samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SystemInfo {
    /// Number of disks.
    pub n: usize,
    /// Box width L_x (periodic in x).
    pub width: f64,
    /// Periodic box height, lid centre height, or infinity (open column).
    pub height: f64,
    /// Gravity g (0 without a field).
    pub g: f64,
    /// Disk diameter (1 in reduced units).
    pub diameter: f64,
    /// Disk mass (1 in reduced units).
    pub mass: f64,
    /// True for a fully periodic box (no floor).
    pub periodic_y: bool,
}

/// All disks at one instant of the sampling grid.
#[derive(Clone, Copy, Debug)]
pub struct Snapshot<'a> {
    /// Absolute simulated time since the start of the run.
    pub time: f64,
    /// Index of this sample on the grid since observing began (0, 1, 2, ...).
    pub index: u64,
    /// Centres, x wrapped into [0, L_x).
    pub positions: &'a [Vec2],
    /// Velocities.
    pub velocities: &'a [Vec2],
    /// Times each disk has crossed the periodic x boundary (right +1, left -1):
    /// the unwrapped x is `positions[i].x + images[i] as f64 * width`.
    pub images: &'a [i64],
    /// The system.
    pub info: &'a SystemInfo,
}

/// A disk-disk collision, as it happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionRecord {
    /// Absolute time.
    pub time: f64,
    /// The pair (i < j).
    pub i: u32,
    /// The pair (i < j).
    pub j: u32,
    /// Centre of i at contact (x wrapped).
    pub position_i: Vec2,
    /// Unit vector from j to i at contact.
    pub normal: Vec2,
    /// Normal relative velocity before the collision, n . (v_i - v_j) (< 0).
    pub normal_speed: f64,
    /// Kinetic energy lost in the collision (>= 0).
    pub energy_lost: f64,
    /// True if the TC guard made this collision elastic.
    pub tc_elastic: bool,
}

/// A disk touching the floor (or the lid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallRecord {
    /// Absolute time.
    pub time: f64,
    /// The disk.
    pub i: u32,
    /// Its x at contact.
    pub x: f64,
    /// Velocity before.
    pub v_in: Vec2,
    /// Velocity after.
    pub v_out: Vec2,
    /// True for the floor, false for the lid.
    pub floor: bool,
}

/// Hooks the engine calls while observing. Every method has an empty
/// default, and `()` observes nothing at no cost.
pub trait Observer {
    /// True if `collision` or `wall` do anything (lets the engine skip
    /// building records).
    const WANTS_EVENTS: bool = false;
    /// False if `sample` does nothing (lets the engine skip synchronising
    /// every disk for a snapshot nobody reads).
    const WANTS_SAMPLES: bool = true;
    /// One sample of the uniform time grid.
    fn sample(&mut self, _snapshot: &Snapshot<'_>) {}
    /// One disk-disk collision.
    fn collision(&mut self, _c: &CollisionRecord) {}
    /// One wall contact.
    fn wall(&mut self, _w: &WallRecord) {}
}

impl Observer for () {
    const WANTS_SAMPLES: bool = false;
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    const WANTS_EVENTS: bool = A::WANTS_EVENTS || B::WANTS_EVENTS;
    const WANTS_SAMPLES: bool = A::WANTS_SAMPLES || B::WANTS_SAMPLES;
    fn sample(&mut self, s: &Snapshot<'_>) {
        if A::WANTS_SAMPLES {
            self.0.sample(s);
        }
        if B::WANTS_SAMPLES {
            self.1.sample(s);
        }
    }
    fn collision(&mut self, c: &CollisionRecord) {
        if A::WANTS_EVENTS {
            self.0.collision(c);
        }
        if B::WANTS_EVENTS {
            self.1.collision(c);
        }
    }
    fn wall(&mut self, w: &WallRecord) {
        if A::WANTS_EVENTS {
            self.0.wall(w);
        }
        if B::WANTS_EVENTS {
            self.1.wall(w);
        }
    }
}

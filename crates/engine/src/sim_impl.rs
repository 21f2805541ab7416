//! The object-safe face of a generic system.

use edisks_bath::RngState;
use edisks_geometry::{Field, Vec2};

use crate::boundary::Boundary;
use crate::rules::CollisionRule;
use crate::system::System;
use crate::{
    Audit, CHECKPOINT_FORMAT, Checkpoint, Counters, DiskState, EngineError, Ledger, Limits,
    Observer, QueueCounts, SampleClock, Simulation, Stop, SystemInfo,
};

impl<F: Field, B: Boundary, C: CollisionRule, O: Observer + Send + 'static> Simulation<O>
    for System<F, B, C, O>
{
    fn info(&self) -> SystemInfo {
        self.info
    }
    fn time(&self) -> f64 {
        self.origin + self.now
    }
    fn counters(&self) -> Counters {
        self.counters
    }
    fn ledger(&self) -> Ledger {
        let mut l = self.ledger;
        l.gravity_impulse = -(self.info.n as f64) * self.field.g() * self.time();
        l
    }
    fn queue_counts(&self) -> QueueCounts {
        QueueCounts {
            dropped: self.sched.dropped(),
            orphaned: self.sched.orphaned(),
            pending: self.sched.len() as u64,
        }
    }
    fn advance(&mut self, limits: Limits) -> Result<Stop, EngineError> {
        // A system stopped below the precision floor stays stopped.
        if let Some(e) = &self.below_precision {
            return Err(e.clone());
        }
        self.run(limits)
    }
    fn start_observing(&mut self, interval: f64) {
        self.sampling = Some(SampleClock {
            interval,
            next: self.now,
            index: 0,
        });
    }
    fn stop_observing(&mut self) {
        self.sampling = None;
    }
    fn observer(&self) -> &O {
        &self.observer
    }
    fn observer_mut(&mut self) -> &mut O {
        &mut self.observer
    }
    fn audit(&self) -> Audit {
        crate::audit::audit(self)
    }
    fn snapshot(&self) -> (Vec<Vec2>, Vec<Vec2>, Vec<i64>) {
        let (mut r, mut v, mut img) = (Vec::new(), Vec::new(), Vec::new());
        self.state_at(self.now, &mut r, &mut v, &mut img);
        (r, v, img)
    }
    fn checkpoint(&self) -> Checkpoint {
        let d = &self.disks;
        Checkpoint {
            format: CHECKPOINT_FORMAT,
            n: self.info.n,
            width: self.info.width,
            height: self.info.height.is_finite().then_some(self.info.height),
            g: self.field.g(),
            periodic_y: B::PERIODIC_Y,
            restitution: self.restitution,
            time_origin: self.origin,
            local_time: self.now,
            next_rebase: self.next_rebase,
            disks: (0..d.len())
                .map(|i| {
                    let di = &d.d[i];
                    DiskState {
                        r: [di.r.x, di.r.y],
                        v: [di.v.x, di.v.y],
                        t: di.t,
                        image: d.image[i],
                        cell: di.cell,
                    }
                })
                .collect(),
            last_collision: self.rule.last_collisions(),
            rng: RngState::capture(&self.rng),
            counters: self.counters,
            ledger: self.ledger,
            sampling: self.sampling,
            collapse_window_time: self.collapse_window_time,
        }
    }
}

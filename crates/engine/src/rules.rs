//! Pair rules: what a disk-disk collision does to the normal velocity.

/// The restitution a collision gets. Implementations are chosen by the scene
/// and monomorphised, so the elastic rule does no dissipation bookkeeping.
pub(crate) trait CollisionRule: Send + 'static {
    /// False for the elastic rule: the engine then skips the energy-loss
    /// accounting (it is zero up to round-off).
    const DISSIPATIVE: bool;
    /// Restitution for a collision of `i` and `j` at local time `t`, and
    /// whether the TC guard made it elastic. Records the collision.
    fn restitution(&mut self, i: u32, j: u32, t: f64) -> (f64, bool);
    /// Shifts stored times by `-shift` (time re-basing).
    fn rebase(&mut self, _shift: f64) {}
    /// Per-disk state to checkpoint (TC: local time of the last collision).
    fn last_collisions(&self) -> Option<Vec<f64>> {
        None
    }
}

/// r = 1.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Elastic;

/// Constant normal restitution r < 1.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Inelastic {
    pub r: f64,
}

/// The TC model (Luding and McNamara 1998): a collision is elastic if either
/// partner had a disk-disk collision less than `tc` ago. Floor contacts do
/// not count: the heat bath re-emits with fresh velocities and cannot collapse.
#[derive(Clone, Debug)]
pub(crate) struct Tc {
    pub r: f64,
    pub tc: f64,
    pub last: Vec<f64>,
}

impl CollisionRule for Elastic {
    const DISSIPATIVE: bool = false;
    #[inline(always)]
    fn restitution(&mut self, _i: u32, _j: u32, _t: f64) -> (f64, bool) {
        (1.0, false)
    }
}

impl CollisionRule for Inelastic {
    const DISSIPATIVE: bool = true;
    #[inline(always)]
    fn restitution(&mut self, _i: u32, _j: u32, _t: f64) -> (f64, bool) {
        (self.r, false)
    }
}

impl CollisionRule for Tc {
    const DISSIPATIVE: bool = true;
    #[inline]
    fn restitution(&mut self, i: u32, j: u32, t: f64) -> (f64, bool) {
        let (i, j) = (i as usize, j as usize);
        let recent = t - self.last[i] < self.tc || t - self.last[j] < self.tc;
        self.last[i] = t;
        self.last[j] = t;
        if recent { (1.0, true) } else { (self.r, false) }
    }
    fn rebase(&mut self, shift: f64) {
        for t in &mut self.last {
            *t -= shift;
        }
    }
    fn last_collisions(&self) -> Option<Vec<f64>> {
        Some(self.last.clone())
    }
}

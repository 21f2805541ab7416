//! Delayed states of the disks, structure of arrays.

use edisks_geometry::{Field, Vec2};

/// Disk i was at `r[i]` with velocity `v[i]` at local time `t[i]`; its state
/// at any later time is computed on demand, so an event touches only the
/// disks it involves.
#[derive(Clone, Debug, Default)]
pub(crate) struct Disks {
    pub r: Vec<Vec2>,
    pub v: Vec<Vec2>,
    pub t: Vec<f64>,
    pub image: Vec<i64>,
    pub cell: Vec<u32>,
}

impl Disks {
    pub fn len(&self) -> usize {
        self.r.len()
    }

    /// Position and velocity of disk `i` at local time `at`.
    #[inline(always)]
    pub fn at<F: Field>(&self, field: &F, i: usize, at: f64) -> (Vec2, Vec2) {
        let dt = at - self.t[i];
        (
            field.position(self.r[i], self.v[i], dt),
            field.velocity(self.v[i], dt),
        )
    }

    /// Moves disk `i`'s delayed state to local time `at`.
    #[inline(always)]
    pub fn advance<F: Field>(&mut self, field: &F, i: usize, at: f64) -> (Vec2, Vec2) {
        let (r, v) = self.at(field, i, at);
        self.r[i] = r;
        self.v[i] = v;
        self.t[i] = at;
        (r, v)
    }
}

//! The interface every measurement implements, so that the set composes them.

use std::collections::BTreeMap;

use edisks_engine::{CollisionRecord, Snapshot, WallRecord};

use crate::{Estimate, Table};

/// One measurement: fed by samples (and events, if it wants them), it
/// reports named estimates and tables.
pub trait Accumulator {
    /// One sample of the uniform time grid.
    fn sample(&mut self, snapshot: &Snapshot<'_>);
    /// One disk-disk collision (only measurements that need events use it).
    fn collision(&mut self, _c: &CollisionRecord) {}
    /// One wall contact.
    fn wall(&mut self, _w: &WallRecord) {}
    /// Adds this measurement's scalars (name -> estimate) to `out`.
    fn estimates(&self, out: &mut BTreeMap<String, Estimate>);
    /// Adds this measurement's tables to `out`.
    fn tables(&self, out: &mut Vec<Table>);
}

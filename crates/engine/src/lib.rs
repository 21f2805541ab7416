//! The simulation engine: scenes, state, cells and the event loop.
//!
//! This crate owns the dynamics of a system of hard disks: it checks a
//! [`Scene`] once ([`Scene::resolve`]: every range, each error naming its
//! key as data) into a [`ResolvedScene`], turns that into a running system
//! whose field, boundary and collision rule are type parameters (a scene
//! without gravity flies straight lines, an elastic scene does no
//! dissipation bookkeeping), advances it event by event
//! with delayed states, a cell grid periodic in x and one scheduled event per
//! disk, keeps exact energy and momentum ledgers, and can audit itself and
//! checkpoint its exact state for a bit-identical continuation. It composes
//! geometry (flights, contact times), events (the calendar queue) and bath
//! (walls, the generator), and at large N asks memory to prefetch what the
//! next events will read. It never touches files, terminals or plots, and
//! talks to measurements only through the [`Observer`] hooks.

mod audit;
mod boundary;
mod build;
mod cells;
mod checkpoint;
mod disks;
mod error;
mod image;
mod init;
mod kind;
mod ledger;
mod lookahead;
mod observer;
mod predict;
mod presets;
mod rules;
mod scene;
mod sim_impl;
mod simulation;
mod system;
#[cfg(test)]
mod testutil;
mod validate;

pub use build::{build, build_from, restore};
pub use checkpoint::{CHECKPOINT_FORMAT, Checkpoint, DiskState, SampleClock};
pub use error::{EngineError, SLOWEST_COLLISION, SceneError};
pub use init::Configuration;
pub use ledger::{Counters, Ledger};
pub use observer::{CollisionRecord, Observer, Snapshot, SystemInfo, WallRecord};
pub use scene::{
    BoxKind, BoxSpec, CollisionSpec, ErrorTarget, FloorSpec, GravitySpec, RunSpec, Scene,
    StartKind, StartSpec, TopSpec,
};
pub use simulation::{Audit, Limits, QueueCounts, Simulation, Stop};
pub use validate::{Resolved, ResolvedScene, ToResolved};

//! The simulation engine: scenes, state, cells and the event loop.
//!
//! This crate owns the dynamics of a system of hard disks: it turns a
//! [`Scene`] into a running system whose field, boundary and collision rule
//! are type parameters (a scene without gravity flies straight lines, an
//! elastic scene does no dissipation bookkeeping), advances it event by event
//! with delayed states, a cell grid periodic in x and one scheduled event per
//! disk, keeps exact energy and momentum ledgers, and can audit itself and
//! checkpoint its exact state for a bit-identical continuation. It composes
//! geometry (flights, contact times), events (the calendar queue) and bath
//! (walls, the generator). It never touches files, terminals or plots, and
//! talks to measurements only through the [`Observer`] hooks.

mod checkpoint;
mod error;
mod observer;
mod scene;
mod simulation;
mod validate;

pub use checkpoint::{CHECKPOINT_FORMAT, Checkpoint, DiskState, SampleClock};
pub use error::{EngineError, SceneError};
pub use observer::{CollisionRecord, Observer, Snapshot, SystemInfo, WallRecord};
pub use scene::{
    BoxKind, BoxSpec, CollisionSpec, FloorSpec, GravitySpec, RunSpec, Scene, StartKind, StartSpec,
    TopSpec,
};
pub use simulation::{Audit, Counters, Ledger, Limits, Simulation, Stop};
pub use validate::Resolved;

/// Builds a system from a scene and its initial state (`start` replaces
/// the scene's `start` section when the scene starts from a state file).
pub fn build<O: Observer + Send + 'static>(
    scene: &Scene,
    start: Option<&Checkpoint>,
    observer: O,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let _ = (scene, start, observer);
    todo!("engine")
}

/// Continues a run from a checkpoint of the same scene, bit for bit.
pub fn restore<O: Observer + Send + 'static>(
    scene: &Scene,
    checkpoint: &Checkpoint,
    observer: O,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let _ = (scene, checkpoint, observer);
    todo!("engine")
}

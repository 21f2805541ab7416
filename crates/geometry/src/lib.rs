//! Geometry of hard disks in 2D: free flights and contact times.
//!
//! This crate owns the kinematics between events: straight lines when there is
//! no field, parabolas under uniform gravity, and the times at which a disk
//! meets another disk, the floor, or an edge of its cell. Every contact time is
//! the root of a quadratic solved in cancellation-free form, so the answers are
//! exact to a few ulps in well-conditioned cases and never NaN (for finite
//! input), never in the past, and never miss a contact beyond round-off in the
//! hard ones (grazing, parallel, huge coordinates, tiny gravity).
//!
//! `time_to_*` kernels take a state and return a duration from it.
//! `time_of_*` kernels take a delayed state, a state at its own time `t0`,
//! and return a time on that clock: [`time_of_cell_exit`], whose answer is
//! the same bits whenever it is asked (what keeps the engine's restarts
//! bit-identical), and [`time_of_contact_disk_disk_before`], exactly
//! `t0 +` [`time_to_contact_disk_disk`] when it answers, which skips the
//! square root of a contact that cannot come before a known horizon. These
//! are the kernels the engine runs, property-tested here (`tests/`).
//!
//! It knows nothing of particles, queues, walls or randomness, and depends
//! on no other crate of edisks.

mod cell_exit;
mod contact_disk_disk;
mod field;
mod floor;
mod roots;

pub use cell_exit::{CellEdges, CellExit, time_of_cell_exit};
pub use contact_disk_disk::{time_of_contact_disk_disk_before, time_to_contact_disk_disk};
pub use field::{Field, Gravity, NoField};
pub use floor::{time_to_ceiling, time_to_floor};
pub use roots::quadratic_roots;

/// A 2D vector of f64: positions, velocities and displacements alike.
pub type Vec2 = nalgebra::Vector2<f64>;

//! Walls and the random numbers they draw.
//!
//! This crate owns what happens when a disk touches a wall: the outgoing
//! velocity given the incoming one, for a thermal wall (Gaussian tangential
//! and Rayleigh-flux normal components, sampled exactly by Box-Muller and by
//! inversion, independent of the incoming velocity), a specular wall, an
//! inelastic wall with restitution, and a Maxwell wall with an accommodation
//! coefficient. It also owns the simulation's one random generator, a named
//! portable Xoshiro256++ seeded from the scene seed, whose state can be saved
//! and restored bit for bit. Velocities are plain `[f64; 2]` in the wall's
//! frame (component 1 along the wall normal, pointing into the system); it
//! knows nothing of disks, positions or time, and depends only on rand (with
//! rand_xoshiro, serde and thiserror).
//!
//! Every sampler draws a fixed number of 64-bit words and computes ln and cos
//! with this crate's own IEEE-only ports of fdlibm, so a seed gives the same
//! bits on every platform, not just on the one that wrote a checkpoint.

mod maxwell;
mod portable_math;
mod rng;
mod samplers;
mod specular;
mod thermal;
mod wall;

pub use maxwell::MaxwellWall;
pub use rng::{Rng, RngState, rng_from_seed};
pub use samplers::{sample_gaussian, sample_rayleigh_flux, sample_unit_interior, sample_unit_open};
pub use specular::{InelasticWall, SpecularWall};
pub use thermal::ThermalWall;
pub use wall::{WallError, WallRule};

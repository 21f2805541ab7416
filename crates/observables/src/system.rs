//! A serialisable copy of the engine's [`SystemInfo`].

use edisks_engine::SystemInfo;
use serde::{Deserialize, Serialize};

/// The facts about the system that the accumulators keep (an infinite
/// height is stored as `None`, since JSON has no infinity).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct System {
    /// Number of disks.
    pub n: usize,
    /// Box width L_x.
    pub width: f64,
    /// Periodic box height or lid height; `None` for an open column.
    pub height: Option<f64>,
    /// Gravity g.
    pub g: f64,
    /// Disk diameter.
    pub diameter: f64,
    /// Disk mass.
    pub mass: f64,
    /// Fully periodic box.
    pub periodic_y: bool,
}

impl From<&SystemInfo> for System {
    fn from(i: &SystemInfo) -> Self {
        System {
            n: i.n,
            width: i.width,
            height: i.height.is_finite().then_some(i.height),
            g: i.g,
            diameter: i.diameter,
            mass: i.mass,
            periodic_y: i.periodic_y,
        }
    }
}

//! Walls as types: a fully periodic box has none, a column has a floor rule
//! and an open top or a specular lid.

use edisks_bath::{InelasticWall, MaxwellWall, Rng, SpecularWall, ThermalWall, WallRule};
use edisks_geometry::{Vec2, time_to_ceiling, time_to_floor};

use crate::kind::Kind;

/// The boundary in y. `PeriodicBox` compiles every wall hook to nothing.
pub(crate) trait Boundary: Send + 'static {
    /// True if y is periodic.
    const PERIODIC_Y: bool;
    /// Earliest wall contact of a disk whose delayed state is `(y, vy)`,
    /// as (time from its state time, kind).
    fn wall_event(&self, y: f64, vy: f64, g: f64) -> Option<(f64, Kind)>;
    /// False if a disk in a cell spanning `[lo_y, hi_y)` must leave the cell
    /// before it can touch a wall: then [`Self::wall_event`] (a square root)
    /// need not be computed. Only the bottom row reaches the floor.
    fn wall_reachable(&self, lo_y: f64, hi_y: f64) -> bool;
    /// Outgoing velocity of a disk touching the wall `kind`.
    fn bounce(&self, kind: Kind, v: Vec2, rng: &mut Rng) -> Vec2;
}

/// Periodic in y: no walls.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PeriodicBox;

/// The floor's rule. A match per floor contact is cheap next to the contact's
/// prediction work, and keeps the number of monomorphised systems small.
#[derive(Clone, Copy, Debug)]
pub(crate) enum FloorRule {
    Thermal(ThermalWall),
    Specular(SpecularWall),
    Inelastic(InelasticWall),
    Maxwell(MaxwellWall),
}

/// A column: floor at centre height 1/2, optional lid at centre height `lid`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Column {
    pub floor: FloorRule,
    pub lid: Option<f64>,
}

/// Centre height of a disk touching the floor (d = 1).
pub(crate) const FLOOR_Y: f64 = 0.5;

impl Boundary for PeriodicBox {
    const PERIODIC_Y: bool = true;
    #[inline(always)]
    fn wall_event(&self, _y: f64, _vy: f64, _g: f64) -> Option<(f64, Kind)> {
        None
    }
    #[inline(always)]
    fn wall_reachable(&self, _lo_y: f64, _hi_y: f64) -> bool {
        false
    }
    #[inline(always)]
    fn bounce(&self, _kind: Kind, v: Vec2, _rng: &mut Rng) -> Vec2 {
        v
    }
}

impl Boundary for Column {
    const PERIODIC_Y: bool = false;
    #[inline]
    fn wall_event(&self, y: f64, vy: f64, g: f64) -> Option<(f64, Kind)> {
        let floor = time_to_floor(y, vy, g, FLOOR_Y).map(|t| (t, Kind::Floor));
        match self.lid {
            None => floor,
            Some(h) => {
                let lid = time_to_ceiling(y, vy, g, h).map(|t| (t, Kind::Lid));
                match (floor, lid) {
                    (Some(f), Some(l)) => Some(if l.0 < f.0 { l } else { f }),
                    (f, l) => f.or(l),
                }
            }
        }
    }

    #[inline(always)]
    fn wall_reachable(&self, lo_y: f64, hi_y: f64) -> bool {
        // The floor contact (centre at 1/2) lies in the bottom row, whose
        // lower edge is -infinity; a lid at centre height h can only be
        // touched from the row holding h (or one ending exactly at it).
        lo_y < FLOOR_Y || self.lid.is_some_and(|h| hi_y >= h)
    }

    fn bounce(&self, kind: Kind, v: Vec2, rng: &mut Rng) -> Vec2 {
        match kind {
            Kind::Floor => {
                let vin = [v.x, v.y];
                let out = match self.floor {
                    FloorRule::Thermal(w) => w.outgoing(vin, 1.0, rng),
                    FloorRule::Specular(w) => w.outgoing(vin, 1.0, rng),
                    FloorRule::Inelastic(w) => w.outgoing(vin, 1.0, rng),
                    FloorRule::Maxwell(w) => w.outgoing(vin, 1.0, rng),
                };
                Vec2::new(out[0], out[1])
            }
            // The lid is specular; its normal points down (frame: [t, n] with n = -y).
            _ => {
                let out = SpecularWall.outgoing([v.x, -v.y], 1.0, rng);
                Vec2::new(out[0], -out[1])
            }
        }
    }
}

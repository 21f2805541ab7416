//! Flight dynamics as types: the field a disk flies in between events.

use crate::Vec2;

/// The uniform field every disk feels between events. Implementations are
/// tiny `Copy` types so that the engine is monomorphised per field and a
/// scene without gravity does no parabola work at all.
pub trait Field: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Gravitational acceleration magnitude (acts along -y); 0 for no field.
    fn g(&self) -> f64;
    /// Position after flying for `dt` from `r` with velocity `v`.
    fn position(&self, r: Vec2, v: Vec2, dt: f64) -> Vec2;
    /// Velocity after flying for `dt` from velocity `v`.
    fn velocity(&self, v: Vec2, dt: f64) -> Vec2;
}

/// No field: straight lines.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoField;

/// Uniform gravity of magnitude `g` along -y: parabolas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gravity {
    /// Acceleration magnitude (> 0).
    pub g: f64,
}

impl Field for NoField {
    #[inline(always)]
    fn g(&self) -> f64 {
        0.0
    }
    #[inline(always)]
    fn position(&self, r: Vec2, v: Vec2, dt: f64) -> Vec2 {
        r + v * dt
    }
    #[inline(always)]
    fn velocity(&self, v: Vec2, _dt: f64) -> Vec2 {
        v
    }
}

impl Field for Gravity {
    #[inline(always)]
    fn g(&self) -> f64 {
        self.g
    }
    #[inline(always)]
    fn position(&self, r: Vec2, v: Vec2, dt: f64) -> Vec2 {
        Vec2::new(r.x + v.x * dt, r.y + (v.y - 0.5 * self.g * dt) * dt)
    }
    #[inline(always)]
    fn velocity(&self, v: Vec2, dt: f64) -> Vec2 {
        Vec2::new(v.x, v.y - self.g * dt)
    }
}

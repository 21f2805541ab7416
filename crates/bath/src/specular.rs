//! Deterministic walls: specular and inelastic reflection.

use crate::{Rng, WallError, WallRule};

/// Mirror reflection: the normal component changes sign.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpecularWall;

/// Reflection with restitution `r` in [0, 1]: v_n' = -r v_n, v_t' = v_t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InelasticWall {
    restitution: f64,
}

impl InelasticWall {
    /// An inelastic wall; `restitution` must lie in [0, 1].
    pub fn new(restitution: f64) -> Result<Self, WallError> {
        Ok(Self {
            restitution: WallError::unit_interval("restitution", restitution)?,
        })
    }
    /// The coefficient of restitution.
    pub fn restitution(&self) -> f64 {
        self.restitution
    }
}

impl WallRule for SpecularWall {
    const RANDOM: bool = false;
    /// `[v_t, -v_n]`, exactly; no draws.
    fn outgoing(&self, v_in: [f64; 2], _mass: f64, _rng: &mut Rng) -> [f64; 2] {
        [v_in[0], -v_in[1]]
    }
}

impl WallRule for InelasticWall {
    const RANDOM: bool = false;
    /// `[v_t, -r v_n]` (one rounding in the product); no draws.
    fn outgoing(&self, v_in: [f64; 2], _mass: f64, _rng: &mut Rng) -> [f64; 2] {
        [v_in[0], -self.restitution * v_in[1]]
    }
}

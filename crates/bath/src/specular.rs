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
        let _ = restitution;
        todo!("bath helper")
    }
}

impl WallRule for SpecularWall {
    const RANDOM: bool = false;
    fn outgoing(&self, _v_in: [f64; 2], _mass: f64, _rng: &mut Rng) -> [f64; 2] {
        todo!("bath helper")
    }
}

impl WallRule for InelasticWall {
    const RANDOM: bool = false;
    fn outgoing(&self, _v_in: [f64; 2], _mass: f64, _rng: &mut Rng) -> [f64; 2] {
        todo!("bath helper")
    }
}

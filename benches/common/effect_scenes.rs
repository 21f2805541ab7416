//! The paper's column with one effect changed at a time: shared by
//! `benches/effects.rs` (wall time) and `examples/effects_count.rs`
//! (callgrind instruction counts), so both measure the same cases.

use edisks::engine::{CollisionSpec, FloorSpec, GravitySpec, Scene, TopSpec};

/// The paper's column with the field (None: no gravity), restitution, TC
/// guard, floor rule and top given explicitly.
pub fn column(
    lambda: Option<f64>,
    r: f64,
    tc: Option<f64>,
    floor: FloorSpec,
    top: TopSpec,
) -> Scene {
    let mut s = Scene::paper(250.0);
    s.domain.floor = floor;
    s.domain.top = top;
    s.gravity = lambda.map(|l| GravitySpec {
        g: None,
        lambda: Some(l),
    });
    s.collisions = CollisionSpec { restitution: r, tc };
    s
}

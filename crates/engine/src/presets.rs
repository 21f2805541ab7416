//! Ready-made scenes for code (tests, benches, examples): the same defaults
//! a scene file gets, with the few parameters that matter set explicitly.

use crate::{
    BoxKind, BoxSpec, CollisionSpec, FloorSpec, GravitySpec, RunSpec, Scene, StartSpec, TopSpec,
};

impl Scene {
    /// A column `width` = N_w wide with N_h = `layers` initial layers over a
    /// thermal floor at T_w = 1, open at the top, at `lambda` = 1/g, with
    /// restitution `r` and no TC guard.
    pub fn column(width: f64, layers: f64, lambda: f64, r: f64) -> Scene {
        Scene {
            domain: BoxSpec {
                kind: BoxKind::Column,
                width: Some(width),
                height: None,
                n: None,
                layers: Some(layers),
                packing_fraction: None,
                floor: FloorSpec::Thermal { temperature: 1.0 },
                top: TopSpec::Open,
            },
            gravity: Some(GravitySpec {
                g: None,
                lambda: Some(lambda),
            }),
            collisions: CollisionSpec {
                restitution: r,
                tc: None,
            },
            start: StartSpec::default(),
            run: RunSpec::default(),
        }
    }

    /// The paper's system (r = 0.9, N_w = 200, N_h = 20) at `lambda`.
    pub fn paper(lambda: f64) -> Scene {
        Scene::column(200.0, 20.0, lambda, 0.9)
    }

    /// A square periodic box of `n` disks at packing fraction `phi`, no
    /// field, restitution `r`.
    pub fn periodic(n: usize, phi: f64, r: f64) -> Scene {
        Scene {
            domain: BoxSpec {
                kind: BoxKind::Periodic,
                width: None,
                height: None,
                n: Some(n),
                layers: None,
                packing_fraction: Some(phi),
                floor: FloorSpec::default(),
                top: TopSpec::Open,
            },
            gravity: None,
            collisions: CollisionSpec {
                restitution: r,
                tc: None,
            },
            start: StartSpec::default(),
            run: RunSpec::default(),
        }
    }

    /// A periodic box of `n` disks, `width` x `height`, elastic.
    pub fn periodic_box(n: usize, width: f64, height: f64) -> Scene {
        let mut s = Scene::periodic(n, 0.1, 1.0);
        s.domain.packing_fraction = None;
        s.domain.width = Some(width);
        s.domain.height = Some(height);
        s
    }
}

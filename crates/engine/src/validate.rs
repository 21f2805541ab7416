//! Range checks of a scene, and the quantities derived from it.

use std::borrow::Cow;

use crate::scene::{BoxKind, FloorSpec, Scene, StartKind, TopSpec};
use crate::{SceneError, SystemInfo};

/// The geometry a scene resolves to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolved {
    /// Number of disks.
    pub n: usize,
    /// Box width L_x.
    pub width: f64,
    /// Height L_y of a periodic box; the lid's centre height for a lidded
    /// column; infinity for an open column.
    pub height: f64,
    /// Gravity g (0 for no field).
    pub g: f64,
}

fn err(key: &str, value: impl std::fmt::Display, allowed: &str) -> SceneError {
    SceneError::OutOfRange {
        key: key.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}

fn positive_finite(key: &str, v: f64) -> Result<f64, SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(err(key, v, "a finite number > 0"))
    }
}

/// Most disks a scene may hold (about 256 GB of state at 256 bytes per disk).
pub(crate) const MAX_DISKS: usize = 1_000_000_000;

/// Largest box dimension, in diameters (keeps positions far from the limits
/// of f64 resolution at the disk scale).
pub(crate) const MAX_EXTENT: f64 = 1e9;

/// A scene whose every range is checked, with the geometry it resolves to
/// and the facts observers need: the value [`crate::build`],
/// [`crate::build_from`] and [`crate::restore`] run. Only
/// [`Scene::resolve`] makes one, so holding one means the checks passed,
/// once, on exactly this scene.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedScene {
    scene: Scene,
    geometry: Resolved,
    info: SystemInfo,
}

impl ResolvedScene {
    /// The scene as checked.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The geometry it resolves to.
    pub fn geometry(&self) -> Resolved {
        self.geometry
    }

    /// The facts observers need, as the built system will report them
    /// (so that observers can be made before it).
    pub fn info(&self) -> SystemInfo {
        self.info
    }

    /// The scene, giving up its checks.
    pub fn into_scene(self) -> Scene {
        self.scene
    }
}

/// What the build functions take: a [`ResolvedScene`] as it is, or a
/// [`Scene`], which they resolve first. Either way the scene is checked
/// once, by [`Scene::resolve`].
pub trait ToResolved {
    /// The resolved scene, borrowed if it is one already.
    fn to_resolved(&self) -> Result<Cow<'_, ResolvedScene>, SceneError>;
}

impl ToResolved for ResolvedScene {
    fn to_resolved(&self) -> Result<Cow<'_, ResolvedScene>, SceneError> {
        Ok(Cow::Borrowed(self))
    }
}

impl ToResolved for Scene {
    fn to_resolved(&self) -> Result<Cow<'_, ResolvedScene>, SceneError> {
        self.resolve().map(Cow::Owned)
    }
}

impl Scene {
    /// Checks every range and resolves the geometry, or names the first
    /// offending key: the one check of a scene.
    pub fn resolve(&self) -> Result<ResolvedScene, SceneError> {
        let geometry = self.geometry()?;
        let info = SystemInfo {
            n: geometry.n,
            width: geometry.width,
            height: geometry.height,
            g: geometry.g,
            diameter: 1.0,
            mass: 1.0,
            periodic_y: self.domain.kind == BoxKind::Periodic,
        };
        Ok(ResolvedScene {
            scene: self.clone(),
            geometry,
            info,
        })
    }

    fn geometry(&self) -> Result<Resolved, SceneError> {
        let b = &self.domain;
        let g = match &self.gravity {
            None => 0.0,
            Some(gs) => match (gs.g, gs.lambda) {
                (Some(_), Some(_)) => {
                    return Err(SceneError::Conflict {
                        keys: "gravity.g, gravity.lambda".into(),
                        message: "give g or lambda, not both".into(),
                    });
                }
                (Some(g), None) => {
                    if !(g.is_finite() && g >= 0.0) {
                        return Err(err("gravity.g", g, "a finite number >= 0"));
                    }
                    g
                }
                (None, Some(l)) => 1.0 / positive_finite("gravity.lambda", l)?,
                (None, None) => {
                    return Err(SceneError::Missing {
                        key: "gravity.g or gravity.lambda".into(),
                    });
                }
            },
        };
        let r = self.collisions.restitution;
        if !(r > 0.0 && r <= 1.0) {
            return Err(err("collisions.restitution", r, "(0, 1]"));
        }
        if let Some(tc) = self.collisions.tc
            && !(tc.is_finite() && tc >= 0.0)
        {
            return Err(err("collisions.tc", tc, "a finite number >= 0"));
        }
        let run = &self.run;
        positive_finite("run.sample_interval", run.sample_interval)?;
        positive_finite("run.rebase_interval", run.rebase_interval)?;
        if !(run.cell_size.is_finite() && run.cell_size >= 1.0) {
            return Err(err("run.cell_size", run.cell_size, "a finite number >= 1"));
        }
        for (key, v) in [
            (
                "run.relax_collisions_per_particle",
                run.relax_collisions_per_particle,
            ),
            ("run.relax_time", run.relax_time),
            (
                "run.production_collisions_per_particle",
                run.production_collisions_per_particle,
            ),
            ("run.production_time", run.production_time),
            ("run.checkpoint_seconds", run.checkpoint_seconds),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v >= 0.0)
            {
                return Err(err(key, v, "a finite number >= 0"));
            }
        }
        let t0 = self.start.temperature;
        if !(t0.is_finite() && t0 >= 0.0) {
            return Err(err("start.temperature", t0, "a finite number >= 0"));
        }
        if !(self.start.spacing.is_finite() && self.start.spacing > 1.0) {
            return Err(err(
                "start.spacing",
                self.start.spacing,
                "a finite number > 1",
            ));
        }
        if self.start.kind == StartKind::State && self.start.file.is_none() {
            return Err(SceneError::Missing {
                key: "start.file (start.kind = \"state\")".into(),
            });
        }
        if self.start.kind == StartKind::Xyz && self.start.file.is_none() {
            return Err(SceneError::Missing {
                key: "start.file (start.kind = \"xyz\")".into(),
            });
        }
        match &b.floor {
            FloorSpec::Thermal { temperature } => {
                positive_finite("box.floor.temperature", *temperature)?;
            }
            FloorSpec::Specular => {}
            FloorSpec::Inelastic { restitution } => {
                if !(0.0..=1.0).contains(restitution) {
                    return Err(err("box.floor.restitution", restitution, "[0, 1]"));
                }
            }
            FloorSpec::Maxwell {
                temperature,
                accommodation,
            } => {
                positive_finite("box.floor.temperature", *temperature)?;
                if !(0.0..=1.0).contains(accommodation) {
                    return Err(err("box.floor.accommodation", accommodation, "[0, 1]"));
                }
            }
        }
        match b.kind {
            BoxKind::Column => {
                let w = b.width.ok_or_else(|| SceneError::Missing {
                    key: "box.width".into(),
                })?;
                if !(w.is_finite() && w >= 2.0) {
                    return Err(err("box.width", w, "a finite number >= 2 (N_w >= 2)"));
                }
                if b.height.is_some() || b.packing_fraction.is_some() {
                    return Err(SceneError::Conflict {
                        keys: "box.height, box.packing_fraction".into(),
                        message: "a column has no height or packing fraction; use box.top".into(),
                    });
                }
                let n = match (b.n, b.layers) {
                    (Some(_), Some(_)) => {
                        return Err(SceneError::Conflict {
                            keys: "box.n, box.layers".into(),
                            message: "give n or layers, not both".into(),
                        });
                    }
                    (Some(n), None) => n,
                    (None, Some(l)) => {
                        if !(l.is_finite() && l >= 0.0) {
                            return Err(err("box.layers", l, "a finite number >= 0"));
                        }
                        (l * w).round() as usize
                    }
                    (None, None) => {
                        return Err(SceneError::Missing {
                            key: "box.n or box.layers".into(),
                        });
                    }
                };
                if n == 0 {
                    return Err(err("box.n", n, "at least 1 disk"));
                }
                let height = match &b.top {
                    TopSpec::Open => {
                        if g <= 0.0 {
                            return Err(SceneError::Conflict {
                                keys: "gravity, box.top".into(),
                                message:
                                    "an open column needs gravity (g > 0), or give box.top a lid"
                                        .into(),
                            });
                        }
                        f64::INFINITY
                    }
                    TopSpec::Lid { height } => {
                        if !(height.is_finite() && *height >= 0.5) {
                            return Err(err("box.top.height", height, "a finite number >= 0.5"));
                        }
                        *height
                    }
                };
                if height.is_finite() {
                    // Disks between y = 1/2 and the lid, on a square lattice of pitch 1.
                    let rows = (height - 0.5).floor() + 1.0;
                    let per_row = w.floor();
                    if (n as f64) > rows * per_row {
                        return Err(err("box.n", n, "at most the disks that fit below the lid"));
                    }
                }
                check_size(n, w, if height.is_finite() { height } else { 0.0 })?;
                Ok(Resolved {
                    n,
                    width: w,
                    height,
                    g,
                })
            }
            BoxKind::Periodic => {
                if g != 0.0 {
                    return Err(SceneError::Conflict {
                        keys: "box.kind, gravity".into(),
                        message: "a periodic box has no floor: remove the gravity section".into(),
                    });
                }
                if b.layers.is_some() {
                    return Err(SceneError::Conflict {
                        keys: "box.layers".into(),
                        message: "a periodic box takes n, not layers".into(),
                    });
                }
                let n = b.n.ok_or_else(|| SceneError::Missing {
                    key: "box.n".into(),
                })?;
                if n == 0 {
                    return Err(err("box.n", n, "at least 1 disk"));
                }
                let (w, h) = match (b.width, b.height, b.packing_fraction) {
                    (Some(w), Some(h), None) => (w, h),
                    (w, h, Some(phi)) => {
                        if !(phi > 0.0 && phi < 0.9) {
                            return Err(err("box.packing_fraction", phi, "(0, 0.9)"));
                        }
                        let area = n as f64 * std::f64::consts::PI / 4.0 / phi;
                        match (w, h) {
                            (None, None) => (area.sqrt(), area.sqrt()),
                            (Some(w), None) => (w, area / w),
                            (None, Some(h)) => (area / h, h),
                            (Some(_), Some(_)) => {
                                return Err(SceneError::Conflict {
                                    keys: "box.width, box.height, box.packing_fraction".into(),
                                    message: "give at most two of them".into(),
                                });
                            }
                        }
                    }
                    _ => {
                        return Err(SceneError::Missing {
                            key: "box.width and box.height, or box.packing_fraction".into(),
                        });
                    }
                };
                if !(w.is_finite() && w >= 2.0) {
                    return Err(err("box.width", w, "a finite number >= 2"));
                }
                if !(h.is_finite() && h >= 2.0) {
                    return Err(err("box.height", h, "a finite number >= 2"));
                }
                let phi = n as f64 * std::f64::consts::PI / 4.0 / (w * h);
                if phi >= 0.9 {
                    return Err(err(
                        "box.n",
                        n,
                        "fewer disks than fill the box (packing fraction < 0.9)",
                    ));
                }
                check_size(n, w, h)?;
                Ok(Resolved {
                    n,
                    width: w,
                    height: h,
                    g,
                })
            }
        }
    }
}

fn check_size(n: usize, width: f64, height: f64) -> Result<(), SceneError> {
    if n > MAX_DISKS {
        return Err(err("box.n", n, "at most 10^9 disks"));
    }
    if width > MAX_EXTENT {
        return Err(err("box.width", width, "at most 10^9 diameters"));
    }
    if height > MAX_EXTENT {
        return Err(err("box.height", height, "at most 10^9 diameters"));
    }
    Ok(())
}

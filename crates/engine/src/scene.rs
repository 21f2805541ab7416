//! The scene: everything that defines a run, in reduced units (d = m = kT_w = 1).
//!
//! These types are what a scene file deserialises into (unknown keys are
//! errors) and what `summary.json` records as the scene that was run.
//! [`Scene::resolve`] checks every range, naming the offending key, into
//! the [`crate::ResolvedScene`] that the build functions run.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// A complete description of the physics and the run (observables aside).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The container.
    #[serde(rename = "box")]
    pub domain: BoxSpec,
    /// The field; absent means no field.
    #[serde(default)]
    pub gravity: Option<GravitySpec>,
    /// Disk-disk collisions.
    #[serde(default)]
    pub collisions: CollisionSpec,
    /// The initial state.
    #[serde(default)]
    pub start: StartSpec,
    /// Lengths, sampling, seed.
    #[serde(default)]
    pub run: RunSpec,
}

/// The kind of container.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoxKind {
    /// Periodic in x, a floor at y = 0, open (or lidded) above: the paper's.
    Column,
    /// Periodic in x and y.
    Periodic,
}

/// The container and the number of disks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// `column` (default) or `periodic`.
    #[serde(default = "default_box_kind")]
    pub kind: BoxKind,
    /// Width L_x in diameters (N_w for a column). For a periodic box it may be
    /// omitted when `packing_fraction` is given (the box is then square).
    #[serde(default)]
    pub width: Option<f64>,
    /// Height L_y of a periodic box (omit with `packing_fraction`).
    #[serde(default)]
    pub height: Option<f64>,
    /// Number of disks (give `n` or `layers`).
    #[serde(default)]
    pub n: Option<usize>,
    /// N_h = N / N_w, the number of initial layers of a column.
    #[serde(default)]
    pub layers: Option<f64>,
    /// Packing fraction of a periodic box, N pi / (4 L_x L_y).
    #[serde(default)]
    pub packing_fraction: Option<f64>,
    /// What the floor of a column does.
    #[serde(default)]
    pub floor: FloorSpec,
    /// The top of a column.
    #[serde(default)]
    pub top: TopSpec,
}

fn default_box_kind() -> BoxKind {
    BoxKind::Column
}

/// The floor rule of a column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "rule", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FloorSpec {
    /// A heat bath at `temperature` (the paper's floor).
    Thermal {
        /// kT_w in units of the reference temperature.
        #[serde(default = "one")]
        temperature: f64,
    },
    /// Mirror reflection.
    Specular,
    /// Reflection with restitution in [0, 1].
    Inelastic {
        /// Normal restitution of the floor.
        restitution: f64,
    },
    /// Thermal with probability `accommodation`, specular otherwise.
    Maxwell {
        /// Wall temperature.
        #[serde(default = "one")]
        temperature: f64,
        /// Accommodation coefficient in [0, 1].
        accommodation: f64,
    },
}

impl Default for FloorSpec {
    fn default() -> Self {
        FloorSpec::Thermal { temperature: 1.0 }
    }
}

fn one() -> f64 {
    1.0
}

/// The top of a column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "rule", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TopSpec {
    /// No ceiling: disks may fly arbitrarily high (the paper's).
    #[default]
    Open,
    /// A specular lid at centre height `height` (the lid itself is at
    /// `height + 1/2`).
    Lid {
        /// Highest centre height.
        height: f64,
    },
}

/// The field, as g or as Lambda = 1/g (exactly one of them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravitySpec {
    /// Acceleration g in units of kT_w/(m d).
    #[serde(default)]
    pub g: Option<f64>,
    /// Lambda = kT_w / (m g d) = 1/g.
    #[serde(default)]
    pub lambda: Option<f64>,
}

/// Disk-disk collisions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionSpec {
    /// Normal restitution r in (0, 1]; 1 is elastic.
    #[serde(default = "one")]
    pub restitution: f64,
    /// TC model (Luding and McNamara 1998): a collision is elastic if either
    /// partner collided less than `tc` ago. Absent: no guard.
    #[serde(default)]
    pub tc: Option<f64>,
}

impl Default for CollisionSpec {
    fn default() -> Self {
        CollisionSpec {
            restitution: 1.0,
            tc: None,
        }
    }
}

/// How the initial configuration is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartKind {
    /// A loose square lattice filling rows from the bottom (column) or the
    /// whole box (periodic).
    Lattice,
    /// Random sequential placement without overlap.
    Random,
    /// A state file of an earlier run (`file`).
    State,
    /// A configuration of positions (and velocities, if given) that the
    /// caller reads from an extended XYZ file (`file`, `frame`) and hands
    /// to [`crate::build_from`].
    Xyz,
}

/// The initial state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// `lattice` (default), `random` or `state`.
    #[serde(default = "default_start_kind")]
    pub kind: StartKind,
    /// Temperature of the initial Maxwellian velocities.
    #[serde(default = "one")]
    pub temperature: f64,
    /// Lattice spacing in diameters (> 1: a loose lattice).
    #[serde(default = "default_spacing")]
    pub spacing: f64,
    /// State file for `kind = "state"`, extended XYZ file for `kind =
    /// "xyz"` (relative to the scene file).
    #[serde(default)]
    pub file: Option<String>,
    /// The frame of an XYZ file: 0 the first, -1 (the default) the last.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<i64>,
}

fn default_start_kind() -> StartKind {
    StartKind::Lattice
}

fn default_spacing() -> f64 {
    1.1
}

impl Default for StartSpec {
    fn default() -> Self {
        StartSpec {
            kind: StartKind::Lattice,
            temperature: 1.0,
            spacing: 1.1,
            file: None,
            frame: None,
        }
    }
}

/// Run lengths, sampling, checkpoints and the seed. A phase's length is given
/// in collisions per particle (disk-disk collisions / N) or in time; when both
/// are given the phase ends at whichever comes first.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Seed of the one generator (initial state and walls).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Relaxation length in collisions per particle.
    #[serde(default)]
    pub relax_collisions_per_particle: Option<f64>,
    /// Relaxation length in time tau.
    #[serde(default)]
    pub relax_time: Option<f64>,
    /// Production length in collisions per particle.
    #[serde(default)]
    pub production_collisions_per_particle: Option<f64>,
    /// Production length in time tau.
    #[serde(default)]
    pub production_time: Option<f64>,
    /// Interval of the uniform time grid on which observables are sampled.
    #[serde(default = "one")]
    pub sample_interval: f64,
    /// Wall-clock seconds between checkpoints (absent: only at the end).
    #[serde(default)]
    pub checkpoint_seconds: Option<f64>,
    /// Simulated time between re-basings of the time origin.
    #[serde(default = "default_rebase")]
    pub rebase_interval: f64,
    /// Smallest cell edge in diameters (>= 1).
    #[serde(default = "one")]
    pub cell_size: f64,
    /// Stop production by accuracy: estimate name -> target error. The
    /// production lengths above are then the maximum. The engine never
    /// reads it (the run driver does); absent, nothing is written for it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until: Option<BTreeMap<String, ErrorTarget>>,
    /// With `until`: production runs at least this many collisions per
    /// particle before accuracy may end it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_min_collisions_per_particle: Option<f64>,
    /// With `until`: production runs at least this long (tau).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_min_time: Option<f64>,
}

/// The error asked of one estimate by `run.until`: a bare number is a
/// relative error; `{ rel = .. }`, `{ abs = .. }` or both (then the looser
/// of the two, `max(rel |value|, abs)`, so that an estimate near zero can
/// still be met) spell it out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ErrorTarget {
    /// `name = 0.01`: error <= 0.01 |value|.
    Relative(f64),
    /// `name = { rel = .., abs = .. }`, at least one of them given.
    Bounds {
        /// Relative error.
        rel: Option<f64>,
        /// Absolute error, in the estimate's units.
        abs: Option<f64>,
    },
}

impl ErrorTarget {
    /// The relative part, if any.
    pub fn rel(&self) -> Option<f64> {
        match *self {
            ErrorTarget::Relative(r) => Some(r),
            ErrorTarget::Bounds { rel, .. } => rel,
        }
    }

    /// The absolute part, if any.
    pub fn abs(&self) -> Option<f64> {
        match *self {
            ErrorTarget::Relative(_) => None,
            ErrorTarget::Bounds { abs, .. } => abs,
        }
    }
}

impl Serialize for ErrorTarget {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match *self {
            ErrorTarget::Relative(r) => s.serialize_f64(r),
            ErrorTarget::Bounds { rel, abs } => {
                let len = usize::from(rel.is_some()) + usize::from(abs.is_some());
                let mut m = s.serialize_map(Some(len))?;
                if let Some(r) = rel {
                    m.serialize_entry("rel", &r)?;
                }
                if let Some(a) = abs {
                    m.serialize_entry("abs", &a)?;
                }
                m.end()
            }
        }
    }
}

// By hand rather than `untagged`: serde's untagged error ("did not match
// any variant") would not say what is expected.
impl<'de> Deserialize<'de> for ErrorTarget {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = ErrorTarget;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a relative error (a number) or a table { rel = .., abs = .. }")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<ErrorTarget, E> {
                Ok(ErrorTarget::Relative(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<ErrorTarget, E> {
                Ok(ErrorTarget::Relative(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ErrorTarget, E> {
                Ok(ErrorTarget::Relative(v as f64))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<ErrorTarget, A::Error> {
                use serde::de::Error;
                let (mut rel, mut abs) = (None, None);
                while let Some(key) = map.next_key::<String>()? {
                    let (name, slot) = match key.as_str() {
                        "rel" => ("rel", &mut rel),
                        "abs" => ("abs", &mut abs),
                        _ => return Err(A::Error::unknown_field(&key, &["rel", "abs"])),
                    };
                    if slot.is_some() {
                        return Err(A::Error::duplicate_field(name));
                    }
                    *slot = Some(map.next_value::<f64>()?);
                }
                if rel.is_none() && abs.is_none() {
                    return Err(A::Error::custom(
                        "an error target needs `rel` or `abs` (or both)",
                    ));
                }
                Ok(ErrorTarget::Bounds { rel, abs })
            }
        }
        d.deserialize_any(V)
    }
}

fn default_seed() -> u64 {
    1
}

fn default_rebase() -> f64 {
    100.0
}

impl Default for RunSpec {
    fn default() -> Self {
        RunSpec {
            seed: 1,
            relax_collisions_per_particle: None,
            relax_time: None,
            production_collisions_per_particle: None,
            production_time: None,
            sample_interval: 1.0,
            checkpoint_seconds: None,
            rebase_interval: default_rebase(),
            cell_size: 1.0,
            until: None,
            until_min_collisions_per_particle: None,
            until_min_time: None,
        }
    }
}

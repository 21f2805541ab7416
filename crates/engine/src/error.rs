//! Typed errors of the engine.

/// A scene that cannot be run, naming the key at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// A value outside its allowed range.
    #[error("{key} = {value} is out of range: allowed is {allowed}")]
    OutOfRange {
        /// Dotted key path, e.g. `collisions.restitution`.
        key: String,
        /// The value as given.
        value: String,
        /// The allowed range in words.
        allowed: String,
    },
    /// A required key is missing.
    #[error("missing key {key}")]
    Missing {
        /// Dotted key path.
        key: String,
    },
    /// Keys that contradict each other.
    #[error("{keys}: {message}")]
    Conflict {
        /// The keys involved.
        keys: String,
        /// What is wrong.
        message: String,
    },
}

impl SceneError {
    /// The first dotted key the error names (to point at its line).
    pub fn key(&self) -> &str {
        let s = match self {
            SceneError::OutOfRange { key, .. } | SceneError::Missing { key } => key.as_str(),
            SceneError::Conflict { keys, .. } => keys.as_str(),
        };
        s.split([',', ' ']).next().unwrap_or(s)
    }
}

/// Anything that stops a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A state or checkpoint that does not fit the scene, or is corrupt.
    #[error("state: {0}")]
    State(String),
    /// The initial configuration could not be made.
    #[error("initial configuration: {0}")]
    Placement(String),
    /// Inelastic collapse: events pile up while time stands still.
    #[error(
        "inelastic collapse (or a jammed configuration) detected at t = {time}: {events} events advanced time \
         by only {advance:e} tau (disks {a} and {b} were colliding); set collisions.tc (the TC model) to run \
         an inelastic scene like this"
    )]
    Collapse {
        /// Simulated time.
        time: f64,
        /// Events in the detection window.
        events: u64,
        /// Time advanced over the window.
        advance: f64,
        /// The last colliding pair.
        a: u32,
        /// The last colliding pair.
        b: u32,
    },
    /// Relative speeds below what double precision resolves: a pair
    /// collided at a normal speed under [`SLOWEST_COLLISION`], and slower
    /// pairs' contact times (which square their relative velocity) would
    /// underflow and be wrong. Either the whole gas has cooled that far, or
    /// a few disks are in inelastic collapse (their relative speeds fall
    /// geometrically, and this comes before [`EngineError::Collapse`]'s
    /// window of 2^20 events).
    #[error(
        "relative speeds below what double precision resolves at t = {time}: disks {a} and {b} collided \
         at a normal speed of {normal_speed:e} (the contact times of pairs below about 1e-154 underflow); \
         either an inelastic collapse (set collisions.tc, the TC model, to run an inelastic scene like \
         this) or a gas cooled that far (stop the run earlier or give the scene an energy input)"
    )]
    BelowPrecision {
        /// Simulated time.
        time: f64,
        /// The collision's normal speed (< 0: approaching).
        normal_speed: f64,
        /// The colliding pair.
        a: u32,
        /// The colliding pair.
        b: u32,
    },
    /// A value became non-finite or disks overlap (a bug: please report).
    #[error("integrity check failed: {0}")]
    Integrity(String),
}

/// The slowest collision the engine goes on after (|normal speed|, in
/// sqrt(kT_w/m) or the scene's unit): 2^-465, about 1.05e-140, fourteen
/// decades above the relative speeds at which geometry's contact kernel
/// underflows (|dv| ~ 1.5e-154, where dv . dv turns subnormal).
pub const SLOWEST_COLLISION: f64 = f64::from_bits((1023 - 465) << 52);

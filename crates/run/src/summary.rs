//! summary.json: the run's headline numbers as plain JSON keys (pandas:
//! `pd.json_normalize(json.load(f))`), with errors, totals and provenance.

use std::collections::BTreeMap;
use std::path::Path;

use edisks_engine::{Audit, Counters, Ledger};
use edisks_observables::{Assessment, Estimate, Verdict};
use serde::Serialize;

use crate::error::Result;
use crate::run_file::{self, Mark, Phase, StoppedBy};
use crate::scene_file::SceneFile;

/// Estimates that get a plain top-level key (value) and an `errors` entry.
pub const MAIN_ESTIMATES: [&str; 7] = [
    "kinetic_energy_per_disk",
    "temperature_x",
    "temperature_y",
    "potential_energy_per_disk",
    "mu",
    "mean_height",
    "pressure_z",
];

/// The whole file. Field order is the file's order; NaN prints as null.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// False for an interrupted run (the results are partial).
    pub complete: bool,
    /// The phase the run stopped in.
    pub phase: Phase,
    /// Program name and version.
    pub program: Program,
    /// Scene file path as given.
    pub scene_file: String,
    /// Overrides applied (`key=value`).
    pub overrides: Vec<String>,
    /// The seed.
    pub seed: u64,
    /// Number of disks.
    pub n: usize,
    /// Production: disk-disk collisions.
    pub collisions: u64,
    /// Production: collisions per particle (collisions / n).
    pub collisions_per_particle: f64,
    /// Production: floor contacts.
    pub floor_hits: u64,
    /// Production: events.
    pub events: u64,
    /// Production: simulated time.
    pub sim_time: f64,
    /// Wall-clock seconds of the whole run, over all sessions.
    pub wall_seconds: f64,
    /// Production disk-disk collisions per wall-clock second.
    pub collisions_per_second: f64,
    /// Production disk-disk collisions per unit simulated time (whole system).
    pub collision_rate: f64,
    /// Time averages from the observables (null if not measured).
    pub kinetic_energy_per_disk: Option<f64>,
    /// <m v_x^2> per disk.
    pub temperature_x: Option<f64>,
    /// <m v_y^2> per disk.
    pub temperature_y: Option<f64>,
    /// <m g y> per disk.
    pub potential_energy_per_disk: Option<f64>,
    /// K / U.
    pub mu: Option<f64>,
    /// Mean centre height.
    pub mean_height: Option<f64>,
    /// Periodic box: P A / <K> from the collision virial.
    pub pressure_z: Option<f64>,
    /// Production floor contacts per unit simulated time.
    pub floor_hit_rate: f64,
    /// Relative energy ledger error at the end (audit).
    pub energy_ledger_error: f64,
    /// Relative momentum ledger error at the end (audit).
    pub momentum_ledger_error: f64,
    /// Closest centre distance at the end (audit), in d.
    pub min_pair_distance: f64,
    /// Production collisions made elastic by the TC guard.
    pub tc_activations: u64,
    /// Standard errors of the plain estimates, by the same key.
    pub errors: BTreeMap<String, Option<f64>>,
    /// Every other estimate of the observables.
    pub estimates: BTreeMap<String, EstimateJson>,
    /// What the plateau test says of each blocked error above (those
    /// `run.until` may name), whether or not the run stops by accuracy:
    /// an error whose blocking has not reached a plateau is a lower bound.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub error_checks: BTreeMap<String, ErrorCheck>,
    /// The stop rule by accuracy, with `run.until` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub until: Option<UntilReport>,
    /// Counts over the whole run (relaxation included).
    pub total: Totals,
    /// The production phase's start.
    pub production: ProductionInfo,
    /// The energy accounts over the whole run.
    pub ledger: Ledger,
    /// The final audit.
    pub audit: Audit,
    /// Files of this run in the output folder.
    pub files: Vec<String>,
    /// The scene as run.
    pub scene: SceneFile,
}

/// Program identity.
#[derive(Debug, Serialize)]
pub struct Program {
    /// "edisks".
    pub name: &'static str,
    /// Cargo version.
    pub version: &'static str,
}

/// One estimate.
#[derive(Debug, Serialize)]
pub struct EstimateJson {
    /// The mean.
    pub value: Option<f64>,
    /// Its standard error.
    pub error: Option<f64>,
}

/// The plateau test of one blocked error, as the stop rule would read it.
#[derive(Debug, Serialize)]
pub struct ErrorCheck {
    /// `reached`, or the first condition that failed (as
    /// [`UntilEstimate::plateau_check`]).
    pub plateau_check: &'static str,
    /// Samples per block the error was read at.
    pub block_size: u64,
    /// Blocks at that size.
    pub blocks: u64,
}

impl ErrorCheck {
    /// The check of `a`.
    pub fn new(a: &Assessment) -> Self {
        ErrorCheck {
            plateau_check: a.check.name(),
            block_size: a.block_size,
            blocks: a.blocks,
        }
    }
}

/// `run.until` at the end of the run: what ended it, and each named
/// estimate as the rule judged it there (at an accuracy stop, the check
/// that stopped the run).
#[derive(Debug, Serialize)]
pub struct UntilReport {
    /// "accuracy" or "length"; null while the run is unfinished.
    pub stopped_by: Option<StoppedBy>,
    /// Estimate name -> the rule's verdict.
    pub estimates: BTreeMap<String, UntilEstimate>,
}

/// One named estimate as the stop rule judged it.
#[derive(Debug, Serialize)]
pub struct UntilEstimate {
    /// The mean.
    pub value: Option<f64>,
    /// Its block-average error.
    pub error: Option<f64>,
    /// The absolute error asked for at this value.
    pub target: Option<f64>,
    /// Whether the blocking had reached a plateau.
    pub plateau: bool,
    /// What the plateau test found: `reached`, or the first condition that
    /// failed (`no_samples`, `no_block_size`, `too_few_blocks`,
    /// `still_growing`, `few_blocks_high`; docs/accuracy.md section 4).
    pub plateau_check: &'static str,
    /// Samples per block (of the estimate's series) the error was read at.
    pub block_size: u64,
    /// Blocks at that size.
    pub blocks: u64,
    /// Error within target, on a plateau.
    pub met: bool,
}

impl UntilReport {
    /// The report of `verdicts` (name, verdict).
    pub fn new(stopped_by: Option<StoppedBy>, verdicts: &[(String, Verdict)]) -> Self {
        let estimates = verdicts
            .iter()
            .map(|(name, v)| {
                (
                    name.clone(),
                    UntilEstimate {
                        value: finite(v.value),
                        error: finite(v.error),
                        target: finite(v.allowed),
                        plateau: v.plateau,
                        plateau_check: v.check.name(),
                        block_size: v.block_size,
                        blocks: v.blocks,
                        met: v.met,
                    },
                )
            })
            .collect();
        UntilReport {
            stopped_by,
            estimates,
        }
    }
}

/// Whole-run counts.
#[derive(Debug, Serialize)]
pub struct Totals {
    /// Engine counters since the start of the run.
    #[serde(flatten)]
    pub counters: Counters,
    /// Simulated time.
    pub sim_time: f64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
}

/// Where production started.
#[derive(Debug, Serialize)]
pub struct ProductionInfo {
    /// Absolute simulated time at its start.
    pub start_time: f64,
    /// Collisions before it (relaxation).
    pub start_collisions: u64,
    /// Wall-clock seconds spent in it.
    pub wall_seconds: f64,
}

/// What the summary is made from.
#[derive(Debug)]
pub struct Inputs<'a> {
    /// Complete or interrupted.
    pub complete: bool,
    /// Phase at the end.
    pub phase: Phase,
    /// Scene path as given.
    pub scene_file: &'a str,
    /// Overrides.
    pub overrides: &'a [String],
    /// The scene as run.
    pub scene: &'a SceneFile,
    /// Number of disks.
    pub n: usize,
    /// Gravity.
    pub g: f64,
    /// True for a periodic box.
    pub periodic_y: bool,
    /// Now.
    pub end: Mark,
    /// Start of production (None: it never started).
    pub production_start: Option<Mark>,
    /// Wall seconds, whole run and production.
    pub wall_seconds: f64,
    /// Wall seconds in production.
    pub production_wall_seconds: f64,
    /// The observables' estimates.
    pub estimates: BTreeMap<String, Estimate>,
    /// The plateau test of each blocked error (name -> check).
    pub error_checks: BTreeMap<String, ErrorCheck>,
    /// The final audit.
    pub audit: Audit,
    /// Files written.
    pub files: Vec<String>,
    /// The stop rule's report (None without `run.until`).
    pub until: Option<UntilReport>,
}

/// Writes `summary` to `path` atomically: pretty JSON and a final newline.
pub fn write(summary: &Summary, path: &Path) -> Result<()> {
    let mut bytes = serde_json::to_vec_pretty(summary)?;
    bytes.push(b'\n');
    run_file::write(path, &bytes)
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Assembles the summary.
pub fn summarise(i: Inputs<'_>) -> Summary {
    let start = i.production_start.unwrap_or(i.end);
    let d = |a: u64, b: u64| a.saturating_sub(b);
    let c = &i.end.counters;
    let s = &start.counters;
    let collisions = d(c.collisions, s.collisions);
    let floor_hits = d(c.floor_hits, s.floor_hits);
    let sim_time = i.end.time - start.time;
    let per_time = |x: u64| {
        if sim_time > 0.0 {
            x as f64 / sim_time
        } else {
            f64::NAN
        }
    };
    let mut est = i.estimates;
    let mut plain: BTreeMap<&str, (Option<f64>, Option<f64>)> = BTreeMap::new();
    for key in MAIN_ESTIMATES {
        if let Some(e) = est.remove(key) {
            plain.insert(key, (finite(e.value), finite(e.error)));
        }
    }
    // Fallbacks from what the driver knows exactly, when not measured.
    if !plain.contains_key("mu")
        && let (Some((Some(k), _)), Some((Some(u), _))) = (
            plain.get("kinetic_energy_per_disk"),
            plain.get("potential_energy_per_disk"),
        )
        && *u != 0.0
    {
        plain.insert("mu", (Some(k / u), None));
    }
    if !plain.contains_key("pressure_z") && i.periodic_y && sim_time > 0.0 {
        // P A = <K> + (1 / 2t) sum r_ij . dp_i (2D virial theorem), so
        // P A / <K> = 1 + virial / (2 t <K>). Without gravity and with
        // elastic disks K is the conserved energy.
        let k_total = match plain.get("kinetic_energy_per_disk") {
            Some((Some(k), _)) => Some(k * i.n as f64),
            _ if i.g == 0.0 && i.scene.scene.collisions.restitution == 1.0 => Some(i.audit.energy),
            _ => None,
        };
        if let Some(k) = k_total.filter(|k| *k > 0.0) {
            let virial = i.end.ledger.virial - start.ledger.virial;
            plain.insert(
                "pressure_z",
                (finite(1.0 + virial / (2.0 * sim_time * k)), None),
            );
        }
    }
    let get = |k: &str| plain.get(k).and_then(|v| v.0);
    let errors = MAIN_ESTIMATES
        .iter()
        .map(|k| (k.to_string(), plain.get(k).and_then(|v| v.1)))
        .collect();
    let estimates = est
        .into_iter()
        .map(|(k, e)| {
            (
                k,
                EstimateJson {
                    value: finite(e.value),
                    error: finite(e.error),
                },
            )
        })
        .collect();
    Summary {
        complete: i.complete,
        phase: i.phase,
        program: Program {
            name: "edisks",
            version: env!("CARGO_PKG_VERSION"),
        },
        scene_file: i.scene_file.to_string(),
        overrides: i.overrides.to_vec(),
        seed: i.scene.scene.run.seed,
        n: i.n,
        collisions,
        collisions_per_particle: collisions as f64 / i.n as f64,
        floor_hits,
        events: d(c.events, s.events),
        sim_time,
        wall_seconds: i.wall_seconds,
        collisions_per_second: if i.production_wall_seconds > 0.0 {
            collisions as f64 / i.production_wall_seconds
        } else {
            f64::NAN
        },
        collision_rate: per_time(collisions),
        kinetic_energy_per_disk: get("kinetic_energy_per_disk"),
        temperature_x: get("temperature_x"),
        temperature_y: get("temperature_y"),
        potential_energy_per_disk: get("potential_energy_per_disk"),
        mu: get("mu"),
        mean_height: get("mean_height"),
        pressure_z: get("pressure_z"),
        floor_hit_rate: per_time(floor_hits),
        energy_ledger_error: i.audit.energy_ledger_error,
        momentum_ledger_error: i.audit.momentum_ledger_error,
        min_pair_distance: i.audit.min_pair_distance,
        tc_activations: d(c.tc_activations, s.tc_activations),
        errors,
        estimates,
        error_checks: i.error_checks,
        until: i.until,
        total: Totals {
            counters: i.end.counters,
            sim_time: i.end.time,
            wall_seconds: i.wall_seconds,
        },
        production: ProductionInfo {
            start_time: start.time,
            start_collisions: s.collisions,
            wall_seconds: i.production_wall_seconds,
        },
        ledger: i.end.ledger,
        audit: i.audit,
        files: i.files,
        scene: i.scene.clone(),
    }
}

//! A sweep folder read back: the manifest, every finished point's summary
//! flattened to scalars (with errors), a few scalars derived from the
//! points' tables, and the replicas of each value merged.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::error::{Result, input};
use crate::keys::{HoleReading, Key};
use crate::manifest::{Entry, Manifest};
use crate::merge::{Merged, merge};
use crate::paper;
use crate::sweep_plan::PointValue;
use crate::table::Table;
use edisks_observables::holes::{Holes, HolesSpec};
use edisks_observables::weight_for_flatness;

/// One finished run.
#[derive(Clone, Debug)]
pub struct Run {
    /// Its manifest entry.
    pub entry: Entry,
    /// Its folder.
    pub dir: PathBuf,
    /// summary.json.
    pub summary: Value,
    /// Every scalar: name -> (value, error); error NaN if unknown.
    pub scalars: BTreeMap<String, (f64, f64)>,
}

impl Run {
    /// A scalar of this run, if it has it.
    pub fn scalar(&self, key: Key) -> Option<(f64, f64)> {
        self.scalars.get(key.name().as_ref()).copied()
    }

    /// The names whose plateau test summary.json records.
    pub fn checked_errors(&self) -> impl Iterator<Item = &String> {
        self.summary["error_checks"]
            .as_object()
            .into_iter()
            .flat_map(|m| m.keys())
    }

    /// Whether the blocked error of `name` reached its plateau (None where
    /// summary.json records no check of it: not a blocked error, or a run
    /// written before `error_checks`).
    pub fn plateau_reached(&self, name: &str) -> Option<bool> {
        let check = self.summary["error_checks"][name]["plateau_check"].as_str()?;
        Some(check == "reached")
    }
}

/// The runs of one parameter value (one combination of a grid's values).
#[derive(Clone, Debug)]
pub struct Group {
    /// The parameter's value, if a number of a one-parameter sweep (NaN
    /// otherwise: see `point_value`).
    pub value: f64,
    /// The value as the sweep gave it: one per axis.
    pub point_value: PointValue,
    /// Lambda = 1/g of these runs (NaN without gravity).
    pub lambda: f64,
    /// Finished replicas.
    pub runs: Vec<Run>,
    /// Replicas merged, by scalar name.
    pub merged: BTreeMap<String, Merged>,
}

impl Group {
    /// A merged scalar (NaN if absent).
    pub fn get(&self, key: Key) -> Merged {
        self.get_named(&key.name())
    }

    /// A merged scalar by its name, for the names a run's scene chooses
    /// (the readings of h, [`crate::keys::SurfaceQuantity`]); NaN if absent.
    pub fn get_named(&self, name: &str) -> Merged {
        self.merged.get(name).copied().unwrap_or(Merged {
            mean: f64::NAN,
            error: f64::NAN,
            count: 0,
        })
    }

    /// How many of the replicas quote an error of `name` that has not
    /// reached its plateau, a lower bound (None where none records a check).
    pub fn short_of_plateau(&self, name: &str) -> Option<usize> {
        let checks: Vec<bool> = self
            .runs
            .iter()
            .filter_map(|r| r.plateau_reached(name))
            .collect();
        (!checks.is_empty()).then(|| checks.iter().filter(|reached| !**reached).count())
    }

    /// The first replica (figures of one run draw this one).
    pub fn first(&self) -> &Run {
        &self.runs[0]
    }
}

#[cfg(test)]
impl Run {
    /// Replica `replica` of a point at g = 0.004 with only `summary` and
    /// `scalars`, for the tests of what reads runs.
    pub(crate) fn for_test(
        replica: u32,
        summary: Value,
        scalars: BTreeMap<String, (f64, f64)>,
    ) -> Run {
        use crate::manifest::Status;
        use crate::sweep_plan::Point;
        use crate::sweep_spec::SweepValue;
        Run {
            entry: Entry {
                point: Point {
                    name: format!("p{replica}"),
                    index: 0,
                    value: PointValue::One(SweepValue::Number(0.004)),
                    replica,
                    seed: 1,
                    overrides: Vec::new(),
                },
                dir: String::new(),
                status: Status::Done,
                exit_code: Some(0),
                wall_seconds: None,
            },
            dir: PathBuf::new(),
            summary,
            scalars,
        }
    }
}

#[cfg(test)]
impl Group {
    /// The runs `runs` at `lambda` (value g = 1/lambda), unmerged.
    pub(crate) fn for_test(lambda: f64, runs: Vec<Run>) -> Group {
        use crate::sweep_spec::SweepValue;
        Group {
            value: 1.0 / lambda,
            point_value: PointValue::One(SweepValue::Number(1.0 / lambda)),
            lambda,
            runs,
            merged: BTreeMap::new(),
        }
    }
}

/// A whole sweep folder.
#[derive(Clone, Debug)]
pub struct SweepData {
    /// The folder.
    pub dir: PathBuf,
    /// manifest.json.
    pub manifest: Manifest,
    /// Values with at least one finished run, by increasing x.
    pub groups: Vec<Group>,
    /// Points not finished (yet).
    pub unfinished: usize,
}

impl SweepData {
    /// The group whose Lambda is `lambda` (to 0.05 %), if it finished.
    pub fn at_lambda(&self, lambda: f64) -> Option<&Group> {
        self.groups
            .iter()
            .find(|g| (g.lambda - lambda).abs() <= 5e-4 * lambda.abs())
    }

    /// L_x of the base scene.
    pub fn width(&self) -> f64 {
        self.manifest.width
    }

    /// The smallest and largest L_x of the finished runs (a sweep over
    /// box.width has several).
    pub fn point_widths(&self) -> (f64, f64) {
        let w = self.manifest.width;
        self.groups
            .iter()
            .flat_map(|g| &g.runs)
            .map(|r| point_width(&r.summary, w))
            .fold((w, w), |(lo, hi), x| (lo.min(x), hi.max(x)))
    }
}

/// Top-level summary keys that are not measurements.
const NOT_SCALARS: [&str; 2] = ["seed", "complete"];

/// Reads the sweep in `dir`.
pub fn load(dir: &Path) -> Result<SweepData> {
    let manifest = Manifest::read(dir)?.ok_or_else(|| {
        input(format!(
            "{}: no manifest.json: not a sweep folder (make one with `edisks sweep`)",
            dir.display()
        ))
    })?;
    let mut groups: Vec<Group> = Vec::new();
    let mut unfinished = 0;
    for e in &manifest.points {
        let folder = Manifest::point_dir(dir, e);
        let Some(summary) = std::fs::read(folder.join("summary.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<Value>(&b).ok())
            .filter(|s| s["complete"] == true)
        else {
            unfinished += 1;
            continue;
        };
        let mut scalars = flatten(&summary);
        // A sweep over box.width gives each point its own L_x.
        derived(&folder, point_width(&summary, manifest.width), &mut scalars);
        let lambda = lambda_of(&summary);
        scalars.insert(Key::Lambda.name().into_owned(), (lambda, f64::NAN));
        let run = Run {
            entry: e.clone(),
            dir: folder,
            summary,
            scalars,
        };
        match groups
            .iter_mut()
            .find(|g| g.point_value.same(&e.point.value))
        {
            Some(g) => g.runs.push(run),
            None => groups.push(Group {
                value: e.point.value.number(),
                point_value: e.point.value.clone(),
                lambda,
                runs: vec![run],
                merged: BTreeMap::new(),
            }),
        }
    }
    for g in &mut groups {
        g.runs.sort_by_key(|r| r.entry.point.replica);
        let mut keys: Vec<String> = g
            .runs
            .iter()
            .flat_map(|r| r.scalars.keys().cloned())
            .collect();
        keys.sort();
        keys.dedup();
        for k in keys {
            let xs: Vec<(f64, f64)> = g
                .runs
                .iter()
                .map(|r| r.scalars.get(&k).copied().unwrap_or((f64::NAN, f64::NAN)))
                .collect();
            g.merged.insert(k, merge(&xs));
        }
    }
    let x = |g: &Group| {
        if g.lambda.is_finite() {
            g.lambda
        } else {
            g.value
        }
    };
    // A grid's rows stay in the order of its points (first axis outermost).
    if !manifest.sweep.is_grid() {
        groups.sort_by(|a, b| x(a).total_cmp(&x(b)));
    }
    Ok(SweepData {
        dir: dir.to_path_buf(),
        manifest,
        groups,
        unfinished,
    })
}

/// Lambda = 1/g from the scene as run.
fn lambda_of(s: &Value) -> f64 {
    let g = &s["scene"]["gravity"];
    if let Some(l) = g["lambda"].as_f64() {
        l
    } else if let Some(g) = g["g"].as_f64().filter(|g| *g > 0.0) {
        1.0 / g
    } else {
        f64::NAN
    }
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// Every number of summary.json: the top-level keys (errors from
/// `errors`, or from the estimate of the same name: collision_rate is
/// counted exactly at the top and estimated with an error from the event
/// series), then the estimates.
pub fn flatten(s: &Value) -> BTreeMap<String, (f64, f64)> {
    let mut out = BTreeMap::new();
    let est = s["estimates"].as_object();
    if let Some(top) = s.as_object() {
        for (k, v) in top {
            if NOT_SCALARS.contains(&k.as_str()) || !(v.is_number() || v.is_null()) {
                continue;
            }
            if v.is_null() && !s["errors"].as_object().is_some_and(|e| e.contains_key(k)) {
                continue;
            }
            let mut err = num(&s["errors"][k]);
            if err.is_nan()
                && let Some(e) = est.and_then(|e| e.get(k))
            {
                err = num(&e["error"]);
            }
            out.insert(k.clone(), (num(v), err));
        }
    }
    if let Some(est) = est {
        for (k, e) in est {
            out.entry(k.clone())
                .or_insert((num(&e["value"]), num(&e["error"])));
        }
    }
    for (k, v) in [
        (Key::WallSecondsTotal, &s["total"]["wall_seconds"]),
        (Key::ProductionWallSeconds, &s["production"]["wall_seconds"]),
    ] {
        out.insert(k.name().into_owned(), (num(v), f64::NAN));
    }
    out
}

/// Scalars read from a run's tables: C_vxvx at L_x/2 and its minimum
/// (phase rule), the longest hole lifetime (Sec. IV.C).
fn derived(folder: &Path, width: f64, out: &mut BTreeMap<String, (f64, f64)>) {
    // C(R) of raw v_x (the paper's) and of v_x less the layer's mean (ours).
    for (file, keys) in [
        (
            "vx_correlation.csv",
            [Key::VxCorrHalf, Key::VxCorrMin, Key::VxCorrArgminOverHalf],
        ),
        (
            "vx_correlation_relative.csv",
            [
                Key::VxCorrRelHalf,
                Key::VxCorrRelMin,
                Key::VxCorrRelArgminOverHalf,
            ],
        ),
    ] {
        if let Some(t) = Table::read_opt(&folder.join(file)) {
            correlation_scalars(&t, width, keys, out);
        }
    }
    // p with the paper's shape held, from the measured f(H_fmax): the
    // weight at which the held law has that flatness (our reading of
    // "fitted by changing p"); its error from f's by the two-sided change.
    if let Some(&(f, fe)) = out.get(Key::FlatnessMax.name().as_ref()) {
        let (x0, beta) = (paper::HELD_X0_OVER_SIGMA_G, paper::HELD_BETA);
        if let Some(p) = weight_for_flatness(x0, beta, f) {
            let up = weight_for_flatness(x0, beta, f + fe);
            let dn = weight_for_flatness(x0, beta, f - fe);
            let err = match (up, dn) {
                (Some(u), Some(d)) => 0.5 * (u - d).abs(),
                (Some(x), None) | (None, Some(x)) => (x - p).abs(),
                (None, None) => f64::NAN,
            };
            out.insert(Key::PFromFlatness.name().into_owned(), (p, err));
        }
    }
    if let Some(t) = Table::read_opt(&folder.join("hole_lifetimes.csv"))
        && let (Some(l), Some(n)) = (t.col("lifetime"), t.col("count"))
    {
        let max = l
            .iter()
            .zip(&n)
            .filter(|(_, n)| **n > 0.0)
            .map(|(l, _)| *l)
            .fold(f64::NAN, f64::max);
        out.insert(Key::HoleLifetimeMax.name().into_owned(), (max, f64::NAN));
    }
    if let Some(t) = Table::read_opt(&folder.join("holes_pattern.csv"))
        && let Some(&(threshold, _)) = out.get(Key::HolesThreshold.name().as_ref())
    {
        hole_readings(&t, width, threshold, out);
    }
}

/// The readings of the hole pattern the report compares (Sec. III.H), each
/// as (tag, min_width in columns, time window in τ, a split ends the hole):
/// the paper's rule as written; the study's in-run cleaning (9 columns);
/// ours, counts averaged over 20 or 48 τ with a split ending the hole
/// (the paper: clusters dividing a hole shorten its life), and the same
/// over 20 τ with runs narrower than 3 columns dropped.
pub const HOLE_READINGS: [(HoleReading, usize, f64, bool); 5] = [
    (HoleReading::Raw, 1, 0.0, false),
    (HoleReading::W9, 9, 0.0, false),
    (HoleReading::T20s, 1, 20.0, true),
    (HoleReading::T48s, 1, 48.0, true),
    (HoleReading::W3t20s, 3, 20.0, true),
];

/// Each of [`HOLE_READINGS`] on a stored pattern (`time, x, count` rows,
/// the columns of one time together): [`Key::HolesFraction`],
/// [`Key::HolesCount`], [`Key::HoleLifetimeMeanOf`], [`Key::HoleLifetimeMaxOf`]
/// (completed holes only), over the pattern's span.
fn hole_readings(t: &Table, width: f64, threshold: f64, out: &mut BTreeMap<String, (f64, f64)>) {
    let (Some(time), Some(count)) = (t.col("time"), t.col("count")) else {
        return;
    };
    let n_x = time.iter().take_while(|&&x| x == time[0]).count();
    if n_x == 0 || time.len() % n_x != 0 || time.len() < 2 * n_x {
        return;
    }
    let samples = time.len() / n_x;
    let dt = (time[(samples - 1) * n_x] - time[0]) / (samples - 1) as f64;
    let counts: Vec<u32> = count.iter().map(|&c| c.max(0.0) as u32).collect();
    for (reading, min_width, window, split_ends) in HOLE_READINGS {
        let spec = HolesSpec {
            min_width,
            window: ((window / dt).round() as usize).max(1),
            split_ends,
            ..HolesSpec::default()
        };
        let mut h = Holes::of_columns(&spec, n_x, width, threshold);
        for k in 0..samples {
            h.observe(time[k * n_x], &counts[k * n_x..(k + 1) * n_x]);
        }
        let mut e = BTreeMap::new();
        h.estimates_into(&mut e);
        // The in-run reading's names, here for the pattern read again.
        let pair = |k: Key| {
            e.get(k.name().as_ref())
                .map_or((f64::NAN, f64::NAN), |x| (x.value, x.error))
        };
        let mut put = |k: Key, v| out.insert(k.name().into_owned(), v);
        put(Key::HolesFraction(reading), pair(Key::HolesFractionMean));
        put(Key::HolesCount(reading), pair(Key::HolesCountMean));
        put(
            Key::HoleLifetimeMeanOf(reading),
            pair(Key::HoleLifetimeMean),
        );
        let max = h
            .lifetime_histogram()
            .keys()
            .next_back()
            .map_or(f64::NAN, |&k| k as f64 * dt);
        put(Key::HoleLifetimeMaxOf(reading), (max, f64::NAN));
    }
}

/// C(L_x/2)/C(0), the minimum over 0 < R <= L_x/2 and where it lies, as
/// the three `keys` (half, min, argmin over half).
fn correlation_scalars(
    t: &Table,
    width: f64,
    [half, min, argmin]: [Key; 3],
    out: &mut BTreeMap<String, (f64, f64)>,
) {
    let (Some(r), Some(c), Some(ce), Some(cn)) = (
        t.col("R"),
        t.col("C"),
        t.col("C_err"),
        t.col("C_normalised"),
    ) else {
        return;
    };
    let Some(c0) = c.first().copied().filter(|c0| *c0 > 0.0) else {
        return;
    };
    if !reaches_half_width(&r, width) {
        return;
    }
    let last = r.len() - 1;
    out.insert(half.name().into_owned(), (cn[last], ce[last] / c0));
    if let Some((i, _)) = cn
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(_, v)| v.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))
    {
        out.insert(min.name().into_owned(), (cn[i], ce[i] / c0));
        out.insert(argmin.name().into_owned(), (r[i] / (width / 2.0), f64::NAN));
    }
}

/// L_x of a run from its summary's scene, else `fallback` (the base scene's).
fn point_width(summary: &Value, fallback: f64) -> f64 {
    summary["scene"]["box"]["width"]
        .as_f64()
        .filter(|w| w.is_finite() && *w > 0.0)
        .unwrap_or(fallback)
}

/// Whether a correlation table's R bins (centres `r`, row 0 the self term)
/// reach L_x/2: not so for a run with `velocity_correlation.max_distance`
/// below it, which measured neither C(L_x/2) nor the minimum up to it.
fn reaches_half_width(r: &[f64], width: f64) -> bool {
    let n = r.len();
    // Bins of equal width from R = 0: the last centre is (bins - 1/2) dr.
    n >= 2 && r[n - 1] * (n - 1) as f64 / (n as f64 - 1.5) >= 0.5 * width * (1.0 - 1e-9)
}

#[cfg(test)]
mod tests {
    use super::{flatten, load, point_width, reaches_half_width};
    use crate::keys::{Key, Source};
    use std::collections::BTreeSet;
    use std::path::Path;

    /// The committed 100k-collision study (a packed sweep folder).
    fn paper_100k() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/paper-100k")
    }

    #[test]
    fn every_key_the_study_reads_is_in_a_real_study() {
        // Summary keys from summary.json alone; derived ones once the
        // folder is read as a sweep (some only at some Λ: p from f needs
        // f above the stretched law's own, so over all points).
        let data = load(&paper_100k()).unwrap();
        let mut flat = BTreeSet::new();
        let mut read = BTreeSet::new();
        for r in data.groups.iter().flat_map(|g| &g.runs) {
            flat.extend(flatten(&r.summary).into_keys());
            read.extend(r.scalars.keys().cloned());
        }
        for k in Key::all() {
            let name = k.name().into_owned();
            match k.source() {
                Source::Summary => assert!(flat.contains(&name), "{name} not in summary.json"),
                Source::Derived => assert!(read.contains(&name), "{name} not derived"),
            }
        }
    }

    /// The R column of a correlation table: the self row, then bin centres.
    fn centres(bins: usize, dr: f64) -> Vec<f64> {
        std::iter::once(0.0)
            .chain((1..=bins).map(|r| (r as f64 - 0.5) * dr))
            .collect()
    }

    #[test]
    fn a_correlation_cut_below_half_the_width_gives_no_phase_scalars() {
        // Every pair: ceil(L_x / 2 dr) bins, for L_x / 2 = 100 and 100.3.
        assert!(reaches_half_width(&centres(100, 1.0), 200.0));
        assert!(reaches_half_width(&centres(101, 1.0), 200.6));
        assert!(reaches_half_width(&centres(143, 0.7), 200.0));
        // max_distance = 50, or 100 bins ending at 100 < 100.3.
        assert!(!reaches_half_width(&centres(50, 1.0), 200.0));
        assert!(!reaches_half_width(&centres(100, 1.0), 200.6));
        assert!(!reaches_half_width(&[0.0], 200.0));
    }

    #[test]
    fn short_of_plateau_counts_the_replicas_whose_check_failed() {
        use super::{Group, Run};
        let run = |replica, checks: &str| {
            let summary = serde_json::from_str(checks).unwrap();
            Run::for_test(replica, summary, Default::default())
        };
        let reached = r#"{"error_checks": {"a_max": {"plateau_check": "reached"}}}"#;
        let growing = r#"{"error_checks": {"a_max": {"plateau_check": "still_growing"}}}"#;
        let g = Group::for_test(250.0, vec![run(0, reached), run(1, growing)]);
        assert_eq!(g.short_of_plateau("a_max"), Some(1));
        assert_eq!(g.short_of_plateau("mu"), None, "not recorded");
        let g = Group::for_test(250.0, vec![run(0, reached), run(1, reached)]);
        assert_eq!(g.short_of_plateau("a_max"), Some(0));
        let g = Group::for_test(250.0, vec![run(0, "{}"), run(1, growing)]);
        assert_eq!(
            g.short_of_plateau("a_max"),
            Some(1),
            "one replica records it"
        );
        let names: Vec<&String> = g.runs[1].checked_errors().collect();
        assert_eq!(names, ["a_max"]);
        assert_eq!(g.runs[0].checked_errors().count(), 0);
    }

    #[test]
    fn each_point_of_a_width_sweep_is_read_with_its_own_width() {
        // Regression: C(R) minima were measured against the base scene's
        // L_x/2, which put a 400-wide point's minimum at 104.5 past 200/2.
        let summary: serde_json::Value =
            serde_json::from_str(r#"{"scene": {"box": {"width": 400.0}}}"#).unwrap();
        assert_eq!(point_width(&summary, 200.0), 400.0);
        let old: serde_json::Value = serde_json::from_str(r#"{"n": 4000}"#).unwrap();
        assert_eq!(point_width(&old, 200.0), 200.0);
    }
}

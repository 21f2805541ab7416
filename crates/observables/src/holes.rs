//! Fluidized holes (paper Sec. III.H, Fig. 15): columns of width `d` whose
//! total disk count (centres in the column, all heights) is below `N_h`.
//!
//! Per sample the disks are counted in `N_w` columns; a column with a count
//! below `threshold` (default `N_h = n / N_w`) is a hole column, and a hole
//! is a maximal run of adjacent hole columns, periodic in x (a run across
//! `x = 0` is one hole; all columns holes is one hole).
//!
//! Lifetimes: holes are tracked from one used sample to the next by overlap
//! of their columns. Every overlapping pair (previous hole, current hole)
//! is a candidate; pairs are taken greedily, older previous hole first
//! (earlier birth), then larger overlap, then lower column, and each hole on
//! either side continues at most once. So on a merge the oldest hole lives
//! on and the younger ones die; on a split the largest piece carries the
//! hole on and the other pieces are born. A current hole left unmatched is
//! born at this sample; a previous hole left unmatched died at it. The
//! lifetime is (samples from birth to death) times the sample spacing, so a
//! hole seen in a single sample lived one spacing: it resolves nothing
//! shorter than the spacing, and holes that close and reopen between two
//! samples count as one. Holes present in the first sample (birth unknown)
//! and holes alive at the end (death unknown) are censored: they are not in
//! the lifetime distribution.
//!
//! Two options read the pattern otherwise (ours, for the paper's words that
//! clusters crossing a hole shorten its life, Sec. III.H): `window` = w
//! compares the mean count of the last w used samples with the threshold
//! (a coarse-graining in time that ignores a column refilled for a moment),
//! and `split_ends` ends a hole that splits into several (every piece is
//! born) instead of letting its largest piece carry it on. [`Holes::observe`]
//! takes one sample's column counts, so a stored pattern can be read again
//! with other options after the run.

use std::collections::BTreeMap;

use edisks_engine::{Snapshot, SystemInfo};
use serde::{Deserialize, Serialize};

use crate::current::SeriesMean;
use crate::{Accumulator, Estimate, ObservablesError, Table};

/// The `[observables.holes]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HolesSpec {
    /// Number of columns `N_w`; default `round(L_x / d)` (width `d`).
    pub columns: Option<usize>,
    /// A column with fewer disks than this is a hole; default `N_h = n / N_w`.
    pub threshold: Option<f64>,
    /// Use every `stride`-th sample of the grid (for everything: pattern,
    /// counts and tracking).
    pub stride: u64,
    /// At most this many samples are stored in the pattern (the first ones);
    /// counts and lifetimes use every sample.
    pub max_samples: usize,
    /// Holes narrower than this many columns are noise: runs of fewer hole
    /// columns are dropped, then gaps of fewer columns between holes are
    /// closed (a morphological opening and closing), before holes are
    /// counted and tracked. Default 1: every run is a hole (the
    /// paper's rule). The stored pattern is always the raw counts.
    pub min_width: usize,
    /// Counts are averaged over the last `window` used samples before the
    /// threshold (default 1: each sample alone, the paper's rule).
    pub window: usize,
    /// A hole that splits into several ends there and each piece is born
    /// (default false: the largest piece carries it on).
    pub split_ends: bool,
}

impl Default for HolesSpec {
    fn default() -> Self {
        HolesSpec {
            columns: None,
            threshold: None,
            stride: 1,
            max_samples: 4096,
            min_width: 1,
            window: 1,
            split_ends: false,
        }
    }
}

impl HolesSpec {
    /// Checks ranges; keys are named `observables.holes.<key>`.
    pub fn validate(&self) -> Result<(), ObservablesError> {
        let key = |k: &str| format!("observables.holes.{k}");
        if self.columns == Some(0) {
            return Err(ObservablesError::out_of_range(key("columns"), 0, ">= 1"));
        }
        if let Some(t) = self.threshold
            && (!t.is_finite() || t <= 0.0)
        {
            return Err(ObservablesError::out_of_range(
                key("threshold"),
                t,
                "finite and > 0",
            ));
        }
        if self.stride == 0 {
            return Err(ObservablesError::out_of_range(key("stride"), 0, ">= 1"));
        }
        if self.max_samples == 0 {
            return Err(ObservablesError::out_of_range(
                key("max_samples"),
                0,
                ">= 1",
            ));
        }
        if self.min_width == 0 {
            return Err(ObservablesError::out_of_range(key("min_width"), 0, ">= 1"));
        }
        if self.window == 0 || self.window > 100_000 {
            return Err(ObservablesError::out_of_range(
                key("window"),
                self.window,
                "1 to 100000",
            ));
        }
        Ok(())
    }
}

/// A hole being tracked.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Tracked {
    /// First column (the run is periodic: it may wrap past `N_w - 1`).
    start: usize,
    /// Number of columns.
    len: usize,
    /// Index of the used sample at which it was born.
    birth: u64,
    /// Born before observing began (birth unknown).
    censored: bool,
}

/// Marks a column that is not in any hole.
const NONE: u32 = u32::MAX;

/// Fluidized holes: pattern, counts, fraction and lifetimes.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Holes {
    n_x: usize,
    width: f64,
    threshold: f64,
    stride: u64,
    max_samples: usize,
    #[serde(default = "one")]
    min_width: usize,
    #[serde(default = "one")]
    window: usize,
    #[serde(default)]
    split_ends: bool,
    /// The raw counts of the last `window - 1` used samples, oldest first
    /// (empty with a window of 1).
    #[serde(default)]
    recent: Vec<Vec<u32>>,
    /// Samples offered so far (for the stride).
    seen: u64,
    /// Samples used.
    used: u64,
    first_time: f64,
    last_time: f64,
    /// Holes of the last used sample, and for each column the index of its
    /// hole among them (or [`NONE`]).
    live: Vec<Tracked>,
    labels: Vec<u32>,
    times: Vec<f64>,
    /// `counts[n * n_x + i]`: disks in column `i` at stored sample `n`.
    counts: Vec<u32>,
    holes: SeriesMean,
    fraction: SeriesMean,
    /// Completed lifetimes: lifetime in samples -> number of holes.
    lifetimes: BTreeMap<u64, u64>,
    /// Per-sample work space.
    #[serde(skip)]
    scratch: Scratch,
}

/// Buffers reused every sample.
#[derive(Clone, Debug, Default)]
struct Scratch {
    counts: Vec<u32>,
    mask: Vec<bool>,
    gaps: Vec<(usize, usize)>,
    runs: Vec<(usize, usize)>,
    labels: Vec<u32>,
    pairs: Vec<(usize, usize, usize)>,
    next: Vec<Tracked>,
    matched_prev: Vec<bool>,
    matched_cur: Vec<bool>,
}

impl Holes {
    /// A holes accumulator for `spec` in the system `info`.
    pub fn new(spec: &HolesSpec, info: &SystemInfo) -> Self {
        let n_x = spec
            .columns
            .unwrap_or_else(|| ((info.width / info.diameter).round() as usize).max(1));
        let threshold = spec.threshold.unwrap_or(info.n as f64 / n_x as f64);
        Holes::of_columns(spec, n_x, info.width, threshold)
    }

    /// A holes accumulator over `n_x` columns of a box `width` wide with
    /// the count `threshold` (the spec's columns and threshold ignored),
    /// e.g. to read a stored pattern with [`Self::observe`].
    pub fn of_columns(spec: &HolesSpec, n_x: usize, width: f64, threshold: f64) -> Self {
        Holes {
            n_x,
            width,
            threshold,
            stride: spec.stride.max(1),
            max_samples: spec.max_samples,
            min_width: spec.min_width.max(1),
            window: spec.window.max(1),
            split_ends: spec.split_ends,
            recent: Vec::new(),
            seen: 0,
            used: 0,
            first_time: 0.0,
            last_time: 0.0,
            live: Vec::new(),
            labels: vec![NONE; n_x],
            times: Vec::new(),
            counts: Vec::new(),
            holes: SeriesMean::new(),
            fraction: SeriesMean::new(),
            lifetimes: BTreeMap::new(),
            scratch: Scratch::default(),
        }
    }

    /// The count threshold.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// Spacing of the used samples (NaN before two).
    pub fn spacing(&self) -> f64 {
        if self.used >= 2 {
            (self.last_time - self.first_time) / (self.used - 1) as f64
        } else {
            f64::NAN
        }
    }

    /// Completed lifetimes in units of samples -> number of holes.
    pub fn lifetime_histogram(&self) -> &BTreeMap<u64, u64> {
        &self.lifetimes
    }

    fn record_death(&mut self, hole: Tracked) {
        if !hole.censored {
            *self
                .lifetimes
                .entry(self.used - 1 - hole.birth)
                .or_insert(0) += 1;
        }
    }
}

fn one() -> usize {
    1
}

/// Drops runs of hole columns narrower than `w` from the periodic `mask`,
/// then closes gaps narrower than `w` between the remaining ones (a run or
/// gap spanning every column is left alone). Opening first: closing first
/// would join the scattered one-column fragments of a condensed bed, whose
/// counts straddle N_h, into one system-wide hole.
fn clean_mask(mask: &mut [bool], w: usize, scratch: &mut Vec<(usize, usize)>) {
    let n = mask.len();
    for hole in [true, false] {
        periodic_runs(|i| mask[i] == hole, n, scratch);
        for &(start, len) in scratch.iter() {
            if len < w && len < n {
                for c in start..start + len {
                    mask[c % n] = !hole;
                }
            }
        }
    }
}

/// Maximal runs `(start, len)` of `true` in `flags`, periodic.
fn periodic_runs(flags: impl Fn(usize) -> bool, n: usize, runs: &mut Vec<(usize, usize)>) {
    runs.clear();
    let mut i = 0;
    while i < n {
        if flags(i) {
            let s = i;
            while i < n && flags(i) {
                i += 1;
            }
            runs.push((s, i - s));
        } else {
            i += 1;
        }
    }
    // A run touching both edges is one run across x = 0.
    if runs.len() >= 2 && runs[0].0 == 0 {
        let last = runs[runs.len() - 1];
        if last.0 + last.1 == n {
            let first = runs.remove(0);
            let end = runs.len() - 1;
            runs[end].1 += first.1;
        }
    }
}

impl Accumulator for Holes {
    fn sample(&mut self, snapshot: &Snapshot<'_>) {
        let take = self.seen.is_multiple_of(self.stride);
        self.seen += 1;
        if !take {
            return;
        }
        let n_x = self.n_x;
        let mut counts = std::mem::take(&mut self.scratch.counts);
        counts.clear();
        counts.resize(n_x, 0);
        let cw = self.width / n_x as f64;
        for p in snapshot.positions {
            let i = ((p.x / cw).floor() as i64).rem_euclid(n_x as i64) as usize;
            counts[i] += 1;
        }
        self.observe(snapshot.time, &counts);
        self.scratch.counts = counts;
    }

    fn estimates(&self, out: &mut BTreeMap<String, Estimate>) {
        self.estimates_into(out);
    }

    fn tables(&self, out: &mut Vec<Table>) {
        self.tables_into(out);
    }
}

impl Holes {
    /// One used sample: the disks in each of the `n_x` columns at `time`.
    /// Called by the accumulator after counting, or directly with the
    /// counts of a stored pattern (the stride is not applied here).
    pub fn observe(&mut self, time: f64, counts: &[u32]) {
        let n_x = self.n_x;
        assert_eq!(counts.len(), n_x, "one count per column");
        let mut s = std::mem::take(&mut self.scratch);
        let threshold = self.threshold;
        s.mask.clear();
        if self.window > 1 {
            // The mean of this and the last window - 1 samples (fewer at
            // the start), against the threshold.
            let k = (self.recent.len() + 1) as f64;
            s.mask.extend((0..n_x).map(|i| {
                let sum: u64 =
                    self.recent.iter().map(|r| u64::from(r[i])).sum::<u64>() + u64::from(counts[i]);
                (sum as f64) < threshold * k
            }));
            self.recent.push(counts.to_vec());
            if self.recent.len() == self.window {
                self.recent.remove(0);
            }
        } else {
            s.mask
                .extend(counts.iter().map(|&c| f64::from(c) < threshold));
        }
        if self.min_width > 1 {
            clean_mask(&mut s.mask, self.min_width, &mut s.gaps);
        }
        let mask = &s.mask;
        periodic_runs(|i| mask[i], n_x, &mut s.runs);

        // Label the current holes by column.
        s.labels.clear();
        s.labels.resize(n_x, NONE);
        let mut hole_columns = 0;
        for (h, &(start, len)) in s.runs.iter().enumerate() {
            hole_columns += len;
            for c in start..start + len {
                s.labels[c % n_x] = h as u32;
            }
        }

        // Overlaps with the previous sample's holes.
        s.pairs.clear();
        if self.used > 0 {
            for (h, &(start, len)) in s.runs.iter().enumerate() {
                let first = s.pairs.len();
                for c in start..start + len {
                    let p = self.labels[c % n_x];
                    if p == NONE {
                        continue;
                    }
                    let p = p as usize;
                    match s.pairs[first..].iter_mut().find(|q| q.0 == p) {
                        Some(q) => q.2 += 1,
                        None => s.pairs.push((p, h, 1)),
                    }
                }
            }
        }
        if self.split_ends {
            // A previous hole overlapping several current ones split: it
            // continues into none of them.
            let pieces = |p: usize, pairs: &[(usize, usize, usize)]| {
                pairs.iter().filter(|q| q.0 == p).count()
            };
            let split: Vec<bool> = (0..self.live.len())
                .map(|p| pieces(p, &s.pairs) > 1)
                .collect();
            s.pairs.retain(|q| !split[q.0]);
        }
        let live = &self.live;
        s.pairs.sort_by(|a, b| {
            live[a.0]
                .birth
                .cmp(&live[b.0].birth)
                .then(b.2.cmp(&a.2))
                .then(live[a.0].start.cmp(&live[b.0].start))
                .then(a.1.cmp(&b.1))
        });
        let index = self.used;
        s.matched_prev.clear();
        s.matched_prev.resize(self.live.len(), false);
        s.matched_cur.clear();
        s.matched_cur.resize(s.runs.len(), false);
        s.next.clear();
        s.next.extend(s.runs.iter().map(|&(start, len)| Tracked {
            start,
            len,
            birth: index,
            // Holes of the first sample were born before observing.
            censored: index == 0,
        }));
        for &(p, h, _) in &s.pairs {
            if !s.matched_prev[p] && !s.matched_cur[h] {
                s.matched_prev[p] = true;
                s.matched_cur[h] = true;
                s.next[h].birth = self.live[p].birth;
                s.next[h].censored = self.live[p].censored;
            }
        }
        self.used += 1;
        for p in 0..self.live.len() {
            if !s.matched_prev[p] {
                let hole = self.live[p];
                self.record_death(hole);
            }
        }
        std::mem::swap(&mut self.live, &mut s.next);
        std::mem::swap(&mut self.labels, &mut s.labels);

        if index == 0 {
            self.first_time = time;
        }
        self.last_time = time;
        self.holes.push(s.runs.len() as f64);
        self.fraction.push(hole_columns as f64 / n_x as f64);
        if self.times.len() < self.max_samples {
            self.times.push(time);
            self.counts.extend_from_slice(counts);
        }
        self.scratch = s;
    }

    /// `holes_count_mean` (holes per sample), `holes_fraction_mean` (hole
    /// columns / `N_w`), both with block-average errors; `hole_lifetime_mean`
    /// over completed, uncensored holes with the error `sd / sqrt(count)`
    /// (holes taken as independent); `hole_lifetimes_recorded` (their
    /// number); `holes_threshold`.
    pub fn estimates_into(&self, out: &mut BTreeMap<String, Estimate>) {
        out.insert("holes_count_mean".into(), self.holes.estimate());
        out.insert("holes_fraction_mean".into(), self.fraction.estimate());
        let dt = self.spacing();
        let (mut n, mut s1, mut s2) = (0.0, 0.0, 0.0);
        for (&k, &c) in &self.lifetimes {
            let (k, c) = (k as f64, c as f64);
            n += c;
            s1 += c * k;
            s2 += c * k * k;
        }
        let (value, error) = if n > 0.0 {
            let mean = s1 / n;
            let error = if n > 1.0 {
                ((s2 - n * mean * mean).max(0.0) / (n - 1.0) / n).sqrt() * dt
            } else {
                f64::NAN
            };
            (mean * dt, error)
        } else {
            (f64::NAN, f64::NAN)
        };
        out.insert("hole_lifetime_mean".into(), Estimate { value, error });
        let plain = |value| Estimate {
            value,
            error: f64::NAN,
        };
        out.insert("hole_lifetimes_recorded".into(), plain(n));
        out.insert("holes_threshold".into(), plain(self.threshold));
    }

    /// `holes_pattern.csv` (long format: `time, x, count, hole`) and
    /// `hole_lifetimes.csv` (`lifetime, samples, count, probability,
    /// survival`; survival = fraction of holes living at least that long).
    pub fn tables_into(&self, out: &mut Vec<Table>) {
        let cw = self.width / self.n_x as f64;
        let mut rows = Vec::with_capacity(self.counts.len());
        for (n, &t) in self.times.iter().enumerate() {
            for i in 0..self.n_x {
                let c = f64::from(self.counts[n * self.n_x + i]);
                let hole = if c < self.threshold { 1.0 } else { 0.0 };
                rows.push(vec![t, (i as f64 + 0.5) * cw, c, hole]);
            }
        }
        out.push(Table {
            name: "holes_pattern.csv".to_string(),
            columns: ["time", "x", "count", "hole"].map(String::from).to_vec(),
            rows,
        });
        let total: u64 = self.lifetimes.values().sum();
        let dt = self.spacing();
        let mut remaining = total;
        let rows = self
            .lifetimes
            .iter()
            .map(|(&k, &c)| {
                let row = vec![
                    k as f64 * dt,
                    k as f64,
                    c as f64,
                    c as f64 / total as f64,
                    remaining as f64 / total as f64,
                ];
                remaining -= c;
                row
            })
            .collect();
        out.push(Table {
            name: "hole_lifetimes.csv".to_string(),
            columns: ["lifetime", "samples", "count", "probability", "survival"]
                .map(String::from)
                .to_vec(),
            rows,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_wrap() {
        let mut runs = Vec::new();
        let f = [true, false, true, true, false, true];
        periodic_runs(|i| f[i], 6, &mut runs);
        assert_eq!(runs, vec![(2, 2), (5, 2)]);
        periodic_runs(|_| true, 4, &mut runs);
        assert_eq!(runs, vec![(0, 4)]);
        periodic_runs(|_| false, 4, &mut runs);
        assert!(runs.is_empty());
    }

    #[test]
    fn narrow_fragments_go_and_specks_inside_a_hole_close() {
        let parse = |t: &str| t.bytes().map(|b| b == b'#').collect::<Vec<bool>>();
        let mut scratch = Vec::new();
        // A one-column and a two-column fragment vanish; three pieces of a
        // hole split by one-column specks become one hole; a hole across
        // x = 0 survives whole. (Pieces narrower than w inside a hole go
        // with the fragments: opening comes first.)
        let mut m = parse("##..#...##.....###.###.###....####");
        clean_mask(&mut m, 3, &mut scratch);
        assert_eq!(m, parse("##.............###########....####"));
        // w = 1 changes nothing; an all-hole or hole-free mask stays.
        let mut m = parse("#.#..#");
        clean_mask(&mut m, 1, &mut scratch);
        assert_eq!(m, parse("#.#..#"));
        for t in ["######", "......"] {
            let mut m = parse(t);
            clean_mask(&mut m, 3, &mut scratch);
            assert_eq!(m, parse(t));
        }
    }

    /// 100 samples of 30 columns (background 9 disks, threshold 5): hole A
    /// (columns 5-10, 1 disk) over samples 10-39 but refilled at sample 25
    /// alone; hole B (columns 15-24) over 50-79, split from 65 on by the
    /// refilled columns 19-20.
    fn two_holes(t: usize) -> Vec<u32> {
        let mut c = vec![9u32; 30];
        if (10..40).contains(&t) && t != 25 {
            c[5..11].fill(1);
        }
        if (50..80).contains(&t) {
            c[15..25].fill(1);
            if t >= 65 {
                c[19..21].fill(9);
            }
        }
        c
    }

    fn read(window: usize, split_ends: bool) -> (BTreeMap<u64, u64>, f64) {
        let spec = HolesSpec {
            window,
            split_ends,
            ..HolesSpec::default()
        };
        let mut h = Holes::of_columns(&spec, 30, 30.0, 5.0);
        for t in 0..100 {
            h.observe(t as f64, &two_holes(t));
        }
        let mut e = BTreeMap::new();
        h.estimates_into(&mut e);
        (
            h.lifetime_histogram().clone(),
            e["holes_fraction_mean"].value,
        )
    }

    #[test]
    fn a_window_heals_a_refilled_moment_and_split_ends_end_the_split_hole() {
        let m = |v: &[(u64, u64)]| v.iter().copied().collect::<BTreeMap<u64, u64>>();
        // The paper's rule: A dies at the refill and is born again (15 and
        // 14 samples); B lives 30 with its largest (here: lower) piece, the
        // other piece 15.
        let (l, f) = read(1, false);
        assert_eq!(l, m(&[(14, 1), (15, 2), (30, 1)]));
        assert!((f - 444.0 / 3000.0).abs() < 1e-12, "{f}");
        // Counts averaged over 3 samples: A lives its 30 samples (born and
        // dying a sample late); B as before.
        let (l, f) = read(3, false);
        assert_eq!(l, m(&[(15, 1), (30, 2)]));
        assert!((f - 450.0 / 3000.0).abs() < 1e-12, "{f}");
        // And a split ends B: 15 samples, then two pieces of 15.
        let (l, _) = read(3, true);
        assert_eq!(l, m(&[(15, 3), (30, 1)]));
        let (l, _) = read(1, true);
        assert_eq!(l, m(&[(14, 1), (15, 4)]));
    }
}

//! Block averaging (Flyvbjerg and Petersen 1989; Allen and Tildesley) of a
//! vector time series, in O(k^2 log n) storage.
//!
//! Level 0 holds the running sums of the samples themselves; level `l`
//! holds those of the means of consecutive blocks of `2^l` samples, built on
//! the fly by pairwise averaging (a pending half-block waits at each level).
//! Every level keeps the count, the sums of each component and the sums of
//! all products of pairs of components, so the standard error of any
//! smooth function of the component means is available at every block size
//! by the delta method: the error of `g(mean)` is that of the mean of the
//! linear series `w . x` with `w = grad g`, and `var(w . x)` is a quadratic
//! form in the stored second moments.
//!
//! The block size is chosen by the rule of Wolff (2004) as used by Lee,
//! Drummond and Needs (PRB 83, 245124, 2011): the smallest block size `B`
//! with `B^3 > 2 n (e_B / e_1)^4`, where `n` is the number of samples and
//! `e_B` the naive error at block size `B`. It balances the bias of too
//! short blocks (relative `~ tau / B`) against the noise of too few blocks
//! (relative `~ 1 / sqrt(2 n / B)`). When no level satisfies it (a series
//! too short for its correlation time) the largest error over the levels
//! with at least [`MIN_FALLBACK_BLOCKS`] blocks is returned (or the naive
//! one if there are none) and [`Blocking::converged`] says so.

// Index loops over small fixed-size arrays read like the formulas.
#![allow(clippy::needless_range_loop)]

use serde::{Deserialize, Serialize};

/// Largest number of components of one series (keeps `push` allocation-free).
pub const MAX_COMPONENTS: usize = 12;

/// Fewest blocks a level needs to be used as the fallback error.
pub const MIN_FALLBACK_BLOCKS: u64 = 32;

/// Fewest blocks a level needs to take part in the plateau test. Eight:
/// the error at that level is uncertain by 27%, but a growing error
/// (the share of a drift grows like the block size) shows most there.
pub const PLATEAU_MIN_BLOCKS: u64 = 8;

/// How far, in standard errors of an error at its block count, a larger
/// block size's error may exceed the chosen one before the error counts as
/// still growing. Two: a one-sided false alarm of about 2% per level,
/// which only delays a stop by a check or so.
pub const PLATEAU_Z: f64 = 2.0;

/// Fewest blocks the chosen level needs before its error may end a run
/// ([`BlockedError::plateau`]). Thirty-two: the error is then uncertain by
/// at most 1/sqrt(62) = 13%, and the two doublings above it (16 and 8
/// blocks) take part in the plateau test. With the block-size rule
/// (`B^3 > 2 n s^2`, `s = (e_B / e_1)^2` the statistical inefficiency) it
/// also asks `n >= 32 B`, that is `n >= 256 s`: a run of at least about 500
/// integrated correlation times as the run itself measures them.
pub const STOP_MIN_BLOCKS: u64 = 32;

/// The few-block test: the largest ratio `e_m / e` allowed at a level with
/// `m` blocks (index `m - 2`, `m = 2..8`), the square root of the 99%
/// quantile of chi^2 with `m - 1` degrees of freedom over `m - 1`. At two
/// blocks it is the halves test: the two halves' means may differ by at
/// most 2.58 of their combined standard errors.
const FEW_BLOCKS_RATIO: [f64; 6] = [2.576, 2.146, 1.945, 1.822, 1.737, 1.674];

/// The error of one blocked mean with what the blocking says of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockedError {
    /// The plateau-rule error (as [`Blocking::error`]).
    pub error: f64,
    /// The block size it was read at.
    pub block_size: u64,
    /// True if the block-size rule was met ([`Blocking::converged`]).
    pub rule_met: bool,
    /// True if, besides, the chosen level has at least
    /// [`STOP_MIN_BLOCKS`] blocks, no larger block size with at least
    /// [`PLATEAU_MIN_BLOCKS`] blocks has an error above it by more than
    /// [`PLATEAU_Z`] standard errors of an error, and none with 2 to 7
    /// blocks above its 99% chi^2 bound (the halves test): the error has
    /// stopped growing over the whole run.
    pub plateau: bool,
    /// Blocks at the block size it was read at.
    pub blocks: u64,
    /// What the plateau test found ([`PlateauCheck::Reached`] exactly when
    /// `plateau`): which of its conditions failed first, so that a run
    /// that never stops by accuracy says why.
    pub check: PlateauCheck,
}

/// The outcome of the plateau test of one blocked error, in the order the
/// conditions are tried.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlateauCheck {
    /// Too few samples for an error at all.
    NoSamples,
    /// The block-size rule found no block size: the run is short for the
    /// series' correlation time.
    NoBlockSize,
    /// The error was read at fewer than [`STOP_MIN_BLOCKS`] blocks.
    TooFewBlocks,
    /// A larger block size with at least [`PLATEAU_MIN_BLOCKS`] blocks has
    /// an error above it by more than [`PLATEAU_Z`] standard errors.
    StillGrowing,
    /// A block size with 2 to 7 blocks has an error above its 99% chi^2
    /// bound (the halves test).
    FewBlocksHigh,
    /// Every condition holds: the error has stopped growing.
    Reached,
}

impl PlateauCheck {
    /// A snake_case name (summary.json's `plateau_check`).
    pub fn name(self) -> &'static str {
        match self {
            PlateauCheck::NoSamples => "no_samples",
            PlateauCheck::NoBlockSize => "no_block_size",
            PlateauCheck::TooFewBlocks => "too_few_blocks",
            PlateauCheck::StillGrowing => "still_growing",
            PlateauCheck::FewBlocksHigh => "few_blocks_high",
            PlateauCheck::Reached => "reached",
        }
    }
}

/// `Reached` unless a level above `chosen` (with enough blocks) shows the error
/// still growing: e_m <= e (1 + Z / sqrt(2 (blocks_m - 1))). The noise is
/// scaled from the chosen error `e`, not from e_m, so that growth does not
/// widen its own threshold.
///
/// Besides: the chosen level has at least [`STOP_MIN_BLOCKS`] blocks (an
/// error read from fewer is too noisy, and leaves too few doublings above
/// it to see growth), and the levels with 2 to 7 blocks (the run's own
/// halves, thirds, ...) stay below [`FEW_BLOCKS_RATIO`]: a correlation
/// longer than an eighth of the run shows only there.
///
/// The conditions are tried one by one and the first that fails is
/// returned (too few blocks, then a growing level, then a high few-block
/// one).
fn plateau_check(levels: &[LevelError], chosen: usize) -> PlateauCheck {
    let e = levels[chosen].error;
    if levels[chosen].blocks < STOP_MIN_BLOCKS {
        return PlateauCheck::TooFewBlocks;
    }
    let above = &levels[chosen + 1..];
    let growing = above.iter().any(|l| {
        l.blocks >= PLATEAU_MIN_BLOCKS
            && l.error > e * (1.0 + PLATEAU_Z / (2.0 * (l.blocks as f64 - 1.0)).sqrt())
    });
    if growing {
        return PlateauCheck::StillGrowing;
    }
    let high = above.iter().any(|l| {
        (2..PLATEAU_MIN_BLOCKS).contains(&l.blocks)
            && l.error > e * FEW_BLOCKS_RATIO[l.blocks as usize - 2]
    });
    if high {
        PlateauCheck::FewBlocksHigh
    } else {
        PlateauCheck::Reached
    }
}

/// Running block sums of a `k`-component series at every block size `2^l`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Blocking {
    k: usize,
    /// Subtracted from every sample before summing (the first sample), so
    /// that the second moments do not cancel catastrophically.
    shift: Vec<f64>,
    shift_set: bool,
    /// Blocks seen at each level.
    n: Vec<u64>,
    /// `levels x k` sums of the shifted block means.
    sum: Vec<f64>,
    /// `levels x k(k+1)/2` sums of products (upper triangle, row major).
    cross: Vec<f64>,
    /// `levels x k` half-block waiting for its partner.
    pending: Vec<f64>,
    has_pending: Vec<bool>,
}

/// The naive standard error at one block size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelError {
    /// Samples per block.
    pub block_size: u64,
    /// Blocks at this level.
    pub blocks: u64,
    /// Standard error of the mean from the block means.
    pub error: f64,
    /// Its own standard error, `error / sqrt(2 (blocks - 1))`.
    pub error_of_error: f64,
}

impl Blocking {
    /// An empty accumulator of `k` components (`1 <= k <= MAX_COMPONENTS`).
    pub fn new(k: usize) -> Self {
        assert!(
            (1..=MAX_COMPONENTS).contains(&k),
            "Blocking supports 1..={MAX_COMPONENTS} components, got {k}"
        );
        Blocking {
            k,
            shift: vec![0.0; k],
            shift_set: false,
            n: Vec::new(),
            sum: Vec::new(),
            cross: Vec::new(),
            pending: Vec::new(),
            has_pending: Vec::new(),
        }
    }

    /// The state after `count` all-zero samples, built in O(log count): a
    /// series that starts late (a layer first reached at some time) was zero
    /// before.
    pub fn with_zeros(k: usize, count: u64) -> Self {
        let mut b = Blocking::new(k);
        b.shift_set = true; // shift stays 0
        let mut c = count;
        let mut level = 0;
        while c > 0 {
            b.grow_to(level);
            b.n[level] = c;
            b.has_pending[level] = c % 2 == 1;
            c /= 2;
            level += 1;
        }
        b
    }

    /// Number of components.
    pub fn components(&self) -> usize {
        self.k
    }

    /// Number of samples pushed.
    pub fn len(&self) -> u64 {
        self.n.first().copied().unwrap_or(0)
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn tri(&self) -> usize {
        self.k * (self.k + 1) / 2
    }

    fn grow_to(&mut self, level: usize) {
        while self.n.len() <= level {
            self.n.push(0);
            self.sum.extend(std::iter::repeat_n(0.0, self.k));
            self.cross.extend(std::iter::repeat_n(0.0, self.tri()));
            self.pending.extend(std::iter::repeat_n(0.0, self.k));
            self.has_pending.push(false);
        }
    }

    /// Adds one sample (`x.len() == k`).
    pub fn push(&mut self, x: &[f64]) {
        assert_eq!(x.len(), self.k, "sample has the wrong number of components");
        if !self.shift_set {
            self.shift.copy_from_slice(x);
            self.shift_set = true;
        }
        let k = self.k;
        let tri = self.tri();
        let mut cur = [0.0; MAX_COMPONENTS];
        for a in 0..k {
            cur[a] = x[a] - self.shift[a];
        }
        let mut level = 0;
        loop {
            self.grow_to(level);
            self.n[level] += 1;
            let s = &mut self.sum[level * k..(level + 1) * k];
            for a in 0..k {
                s[a] += cur[a];
            }
            let c = &mut self.cross[level * tri..(level + 1) * tri];
            let mut idx = 0;
            for a in 0..k {
                for b in a..k {
                    c[idx] += cur[a] * cur[b];
                    idx += 1;
                }
            }
            let p = &mut self.pending[level * k..(level + 1) * k];
            if self.has_pending[level] {
                for a in 0..k {
                    cur[a] = 0.5 * (p[a] + cur[a]);
                }
                self.has_pending[level] = false;
                level += 1;
            } else {
                p.copy_from_slice(&cur[..k]);
                self.has_pending[level] = true;
                break;
            }
        }
    }

    /// Mean of every component over all samples (NaN if empty).
    pub fn mean(&self) -> Vec<f64> {
        let n = self.len();
        (0..self.k)
            .map(|a| {
                if n == 0 {
                    f64::NAN
                } else {
                    self.shift[a] + self.sum[a] / n as f64
                }
            })
            .collect()
    }

    /// Mean of component `a` over all samples (NaN if empty).
    pub fn mean_of(&self, a: usize) -> f64 {
        let n = self.len();
        if n == 0 {
            f64::NAN
        } else {
            self.shift[a] + self.sum[a] / n as f64
        }
    }

    /// The naive standard error of the mean of `w . x` at every block size
    /// with at least two blocks.
    pub fn level_errors(&self, w: &[f64]) -> Vec<LevelError> {
        assert_eq!(w.len(), self.k);
        let k = self.k;
        let tri = self.tri();
        let mut out = Vec::new();
        for level in 0..self.n.len() {
            let n = self.n[level];
            if n < 2 {
                break;
            }
            let nf = n as f64;
            let s = &self.sum[level * k..(level + 1) * k];
            let c = &self.cross[level * tri..(level + 1) * tri];
            // var(w.x) = sum_ab w_a w_b (C_ab/n - m_a m_b), both triangles.
            let mut var = 0.0;
            let mut idx = 0;
            for a in 0..k {
                for b in a..k {
                    let cov = c[idx] / nf - (s[a] / nf) * (s[b] / nf);
                    let weight = if a == b { 1.0 } else { 2.0 };
                    var += weight * w[a] * w[b] * cov;
                    idx += 1;
                }
            }
            let var = var.max(0.0);
            let error = (var / (nf - 1.0)).sqrt();
            out.push(LevelError {
                block_size: 1u64 << level,
                blocks: n,
                error,
                error_of_error: error / (2.0 * (nf - 1.0)).sqrt(),
            });
        }
        out
    }

    /// The level the plateau rule picks, with whether the rule was met.
    fn choose(&self, levels: &[LevelError]) -> Option<(usize, bool)> {
        let first = levels.first()?;
        if first.error == 0.0 {
            return Some((0, true));
        }
        let n = self.len() as f64;
        for (l, e) in levels.iter().enumerate() {
            let b = e.block_size as f64;
            let ratio = e.error / first.error;
            if e.blocks >= 4 && b * b * b > 2.0 * n * ratio.powi(4) {
                return Some((l, true));
            }
        }
        let fallback = levels
            .iter()
            .enumerate()
            .filter(|(_, e)| e.blocks >= MIN_FALLBACK_BLOCKS)
            .max_by(|a, b| a.1.error.total_cmp(&b.1.error))
            .map(|(l, _)| l)
            .unwrap_or(0);
        Some((fallback, false))
    }

    /// Standard error of the mean of `w . x` by the plateau rule (NaN with
    /// fewer than two samples).
    pub fn error(&self, w: &[f64]) -> f64 {
        let levels = self.level_errors(w);
        match self.choose(&levels) {
            Some((l, _)) => levels[l].error,
            None => f64::NAN,
        }
    }

    /// Standard error of the mean of component `a`.
    pub fn error_of(&self, a: usize) -> f64 {
        let mut w = vec![0.0; self.k];
        w[a] = 1.0;
        self.error(&w)
    }

    /// True if the plateau rule found its block size for `w . x` (false:
    /// the run is short for its correlation time and the error is a lower
    /// bound).
    pub fn converged(&self, w: &[f64]) -> bool {
        let levels = self.level_errors(w);
        matches!(self.choose(&levels), Some((_, true)))
    }

    /// The plateau-rule error of the mean of `w . x` and whether it can be
    /// trusted (None with fewer than two samples): one pass over the levels,
    /// cheap enough to call at every check of a stop rule.
    pub fn assess(&self, w: &[f64]) -> Option<BlockedError> {
        let levels = self.level_errors(w);
        let (chosen, rule_met) = self.choose(&levels)?;
        let check = if rule_met {
            plateau_check(&levels, chosen)
        } else {
            PlateauCheck::NoBlockSize
        };
        Some(BlockedError {
            error: levels[chosen].error,
            block_size: levels[chosen].block_size,
            rule_met,
            plateau: check == PlateauCheck::Reached,
            blocks: levels[chosen].blocks,
            check,
        })
    }

    /// Appends `other`, a later stretch of the same series. Blocks are
    /// exact within each part; at each level the two pending half-blocks
    /// (one per part) pair up into one block that straddles the seam, which
    /// treats the parts as concatenated up to that one block per level.
    pub fn merge(&mut self, other: &Blocking) {
        assert_eq!(self.k, other.k, "merging series of different widths");
        if other.is_empty() {
            return;
        }
        if self.is_empty() && !self.shift_set {
            *self = other.clone();
            return;
        }
        let k = self.k;
        let tri = self.tri();
        // Re-express other's sums relative to our shift: y = x - t, and
        // x - s = y + d with d = t - s.
        let d: Vec<f64> = (0..k).map(|a| other.shift[a] - self.shift[a]).collect();
        let levels = other.n.len();
        self.grow_to(levels);
        let mut carry: Option<[f64; MAX_COMPONENTS]> = None;
        for level in 0..=levels {
            self.grow_to(level);
            if level < levels {
                let n = other.n[level] as f64;
                let os = &other.sum[level * k..(level + 1) * k];
                let oc = &other.cross[level * tri..(level + 1) * tri];
                let mut idx = 0;
                for a in 0..k {
                    for b in a..k {
                        self.cross[level * tri + idx] +=
                            oc[idx] + d[a] * os[b] + d[b] * os[a] + n * d[a] * d[b];
                        idx += 1;
                    }
                }
                for a in 0..k {
                    self.sum[level * k + a] += os[a] + n * d[a];
                }
                self.n[level] += other.n[level];
            }
            // Pendings at this level: ours, other's, and a carried block
            // formed one level below. Pair them up and carry any pair.
            let mut waiting: Vec<[f64; MAX_COMPONENTS]> = Vec::with_capacity(3);
            if self.has_pending[level] {
                let mut p = [0.0; MAX_COMPONENTS];
                p[..k].copy_from_slice(&self.pending[level * k..(level + 1) * k]);
                waiting.push(p);
            }
            if level < levels && other.has_pending[level] {
                let mut p = [0.0; MAX_COMPONENTS];
                for a in 0..k {
                    p[a] = other.pending[level * k + a] + d[a];
                }
                waiting.push(p);
            }
            if let Some(c) = carry.take() {
                // A carried block is a new block at this level: count it.
                self.add_block(level, &c);
                waiting.push(c);
            }
            if waiting.len() >= 2 {
                let mut m = [0.0; MAX_COMPONENTS];
                for a in 0..k {
                    m[a] = 0.5 * (waiting[0][a] + waiting[1][a]);
                }
                carry = Some(m);
                waiting.drain(..2);
            }
            if let Some(p) = waiting.first() {
                self.pending[level * k..(level + 1) * k].copy_from_slice(&p[..k]);
                self.has_pending[level] = true;
            } else {
                self.has_pending[level] = false;
            }
        }
        // A carry past the top level starts a new level.
        let mut level = levels + 1;
        while let Some(c) = carry.take() {
            self.grow_to(level);
            self.add_block(level, &c);
            if self.has_pending[level] {
                let mut m = [0.0; MAX_COMPONENTS];
                for a in 0..k {
                    m[a] = 0.5 * (self.pending[level * k + a] + c[a]);
                }
                self.has_pending[level] = false;
                carry = Some(m);
            } else {
                self.pending[level * k..(level + 1) * k].copy_from_slice(&c[..k]);
                self.has_pending[level] = true;
            }
            level += 1;
        }
    }

    fn add_block(&mut self, level: usize, x: &[f64; MAX_COMPONENTS]) {
        let k = self.k;
        let tri = self.tri();
        self.n[level] += 1;
        let mut idx = 0;
        for a in 0..k {
            self.sum[level * k + a] += x[a];
            for b in a..k {
                self.cross[level * tri + idx] += x[a] * x[b];
                idx += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{Rng, gaussian, rng};

    fn ar1(r: &mut Rng, phi: f64, n: usize) -> Vec<f64> {
        // Stationary start: x_0 ~ N(0, 1/(1-phi^2)), unit innovations.
        let mut x = gaussian(r) / (1.0 - phi * phi).sqrt();
        (0..n)
            .map(|_| {
                x = phi * x + gaussian(r);
                x
            })
            .collect()
    }

    #[test]
    fn mean_and_naive_error_of_iid_samples() {
        let mut r = rng(1);
        let mut b = Blocking::new(1);
        let n = 1 << 16;
        for _ in 0..n {
            b.push(&[3.0 + gaussian(&mut r)]);
        }
        let se = 1.0 / (n as f64).sqrt();
        assert!((b.mean_of(0) - 3.0).abs() < 4.0 * se);
        let e = b.error_of(0);
        assert!((e / se - 1.0).abs() < 0.1, "iid error {e} vs {se}");
        assert!(b.converged(&[1.0]));
    }

    #[test]
    fn ar1_error_matches_theory() {
        // True SE of the mean of an AR(1) with unit innovations:
        // sigma_x sqrt((1+phi)/(1-phi)/n), sigma_x^2 = 1/(1-phi^2).
        // With n = 2^20 and phi = 0.9 the rule picks B = 1024 (1024 blocks):
        // noise 1/sqrt(2*1023) = 2.2%, bias ~ phi/(B (1-phi)^2 19) < 0.5%;
        // 10% is over four standard deviations.
        let phi = 0.9;
        let n = 1 << 20;
        let mut r = rng(7);
        let xs = ar1(&mut r, phi, n);
        let mut b = Blocking::new(1);
        for &x in &xs {
            b.push(&[x]);
        }
        let sigma = (1.0 / (1.0 - phi * phi)).sqrt();
        let truth = sigma * ((1.0 + phi) / (1.0 - phi) / n as f64).sqrt();
        let e = b.error_of(0);
        eprintln!(
            "AR(1) phi=0.9 n=2^20: blocked {e:.5e} true {truth:.5e} ratio {:.4}",
            e / truth
        );
        assert!((e / truth - 1.0).abs() < 0.10, "ratio {}", e / truth);
        assert!(b.converged(&[1.0]));
        // The naive error underestimates by sqrt(19).
        let naive = b.level_errors(&[1.0])[0].error;
        assert!(naive < 0.3 * truth);
    }

    #[test]
    fn ratio_error_by_delta_method() {
        // y_i = 2 x_i with x iid: the ratio of means is exactly 2, error 0;
        // and w . x for two independent components adds variances.
        let mut r = rng(3);
        let mut b = Blocking::new(2);
        for _ in 0..10000 {
            let x = 5.0 + gaussian(&mut r);
            b.push(&[2.0 * x, x]);
        }
        let m = b.mean();
        let w = [1.0 / m[1], -m[0] / (m[1] * m[1])];
        assert!(b.error(&w) < 1e-12);
        let mut b = Blocking::new(2);
        for _ in 0..(1 << 14) {
            b.push(&[gaussian(&mut r), 2.0 * gaussian(&mut r)]);
        }
        let e = b.error(&[1.0, 1.0]);
        let truth = (5.0 / (1u64 << 14) as f64).sqrt();
        assert!((e / truth - 1.0).abs() < 0.12, "{e} vs {truth}");
    }

    #[test]
    fn zeros_backfill_equals_pushing_zeros() {
        for count in [0u64, 1, 2, 3, 5, 8, 13, 100] {
            let mut a = Blocking::with_zeros(3, count);
            let mut b = Blocking::new(3);
            b.shift_set = true;
            for _ in 0..count {
                b.push(&[0.0; 3]);
            }
            assert_eq!(a, b, "count {count}");
            a.push(&[1.0, 2.0, 3.0]);
            b.push(&[1.0, 2.0, 3.0]);
            assert_eq!(a, b);
        }
    }

    /// Levels of a flat error 1 from `chosen_blocks` blocks at block size
    /// 1 up, halving the block count at each doubling, down to 2 blocks.
    fn flat_levels(chosen_blocks: u64) -> Vec<LevelError> {
        let mut out = Vec::new();
        let (mut blocks, mut size) = (chosen_blocks, 1);
        while blocks >= 2 {
            out.push(LevelError {
                block_size: size,
                blocks,
                error: 1.0,
                error_of_error: 1.0 / (2.0 * (blocks as f64 - 1.0)).sqrt(),
            });
            blocks /= 2;
            size *= 2;
        }
        out
    }

    #[test]
    fn plateau_needs_enough_blocks_and_flat_few_block_levels() {
        // A flat curve from 64 blocks is a plateau; from 16 it is not (the
        // error from 16 blocks is uncertain by 18% and only one doubling
        // with 8 blocks is left above it).
        let reached = PlateauCheck::Reached;
        assert_eq!(plateau_check(&flat_levels(64), 0), reached);
        assert_eq!(plateau_check(&flat_levels(STOP_MIN_BLOCKS), 0), reached);
        assert_eq!(
            plateau_check(&flat_levels(STOP_MIN_BLOCKS / 2), 0),
            PlateauCheck::TooFewBlocks
        );
        // The few-block levels (here 4 and 2 blocks) are tested at their
        // chi^2 bounds: 1.945 at 4 blocks, 2.576 at 2 (the halves).
        for (blocks, bound) in [(4u64, 1.945), (2, 2.576)] {
            let mut levels = flat_levels(64);
            let l = levels.iter_mut().find(|l| l.blocks == blocks).unwrap();
            l.error = 0.99 * bound;
            assert_eq!(
                plateau_check(&levels, 0),
                reached,
                "{blocks} blocks below the bound"
            );
            let l = levels.iter_mut().find(|l| l.blocks == blocks).unwrap();
            l.error = 1.01 * bound;
            assert_eq!(
                plateau_check(&levels, 0),
                PlateauCheck::FewBlocksHigh,
                "{blocks} blocks above the bound"
            );
        }
        // The many-block levels keep their 2-sigma test: 1 + 2/sqrt(2*15)
        // = 1.365 at 16 blocks.
        let mut levels = flat_levels(64);
        levels[2].error = 1.4;
        assert_eq!(plateau_check(&levels, 0), PlateauCheck::StillGrowing);
    }

    #[test]
    fn merge_equals_concatenation_when_aligned() {
        // Splitting at a multiple of every block size in use makes the merge
        // exact (no pending at the seam).
        let mut r = rng(11);
        let xs = ar1(&mut r, 0.5, 4096);
        let mut whole = Blocking::new(1);
        let mut a = Blocking::new(1);
        let mut b = Blocking::new(1);
        for (i, &x) in xs.iter().enumerate() {
            whole.push(&[x]);
            if i < 2048 { a.push(&[x]) } else { b.push(&[x]) }
        }
        a.merge(&b);
        assert_eq!(a.len(), whole.len());
        let ea = a.level_errors(&[1.0]);
        let ew = whole.level_errors(&[1.0]);
        assert_eq!(ea.len(), ew.len());
        for (x, y) in ea.iter().zip(&ew) {
            assert_eq!(x.blocks, y.blocks);
            assert!((x.error - y.error).abs() < 1e-12 * y.error.max(1e-300));
        }
        assert!((a.mean_of(0) - whole.mean_of(0)).abs() < 1e-13);
    }

    #[test]
    fn merge_unaligned_keeps_counts_and_mean() {
        let mut r = rng(12);
        let xs: Vec<f64> = (0..1001).map(|_| 1.0 + gaussian(&mut r)).collect();
        let mut whole = Blocking::new(1);
        let mut a = Blocking::new(1);
        let mut b = Blocking::new(1);
        for (i, &x) in xs.iter().enumerate() {
            whole.push(&[x]);
            if i < 333 { a.push(&[x]) } else { b.push(&[x]) }
        }
        a.merge(&b);
        let ea = a.level_errors(&[1.0]);
        let ew = whole.level_errors(&[1.0]);
        for (x, y) in ea.iter().zip(&ew) {
            assert_eq!(x.blocks, y.blocks, "level block counts");
        }
        assert!((a.mean_of(0) - whole.mean_of(0)).abs() < 1e-12);
        assert!((ea[0].error - ew[0].error).abs() < 1e-12);
    }
}

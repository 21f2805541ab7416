//! Spatial velocity correlation C_vxvx(R) = <v_x(x + R) v_x(x)> within a
//! horizontal layer: the mean of v_x,i v_x,k over pairs of disks whose
//! centres lie in the same layer, binned in their minimum-image horizontal
//! distance R in [0, L_x/2]. Row R = 0 is the self term <v_x^2>.
//!
//! Every layer below a tracking height is measured (H_Amax is known only
//! at the end), plus the layers of requested heights: the cost per sample
//! is the sum over measured layers of n_layer^2 / 2 pair visits, paid on
//! every `stride`-th sample only (`with_stride`). With a largest distance
//! below L_x/2 (`with_max_distance`) a layer is swept in x order instead and
//! only the pairs closer than it are visited: n_layer x (pairs per unit
//! length) x R_max, which is what makes wide columns affordable.
//!
//! Two readings of `v_x` (DESIGN.md sec. 2, docs/observables.md): the raw
//! velocity (the paper's formula as written, and the default), and, with
//! `with_relative`, also `v_x` less the mean `v_x` of the disks in the same
//! layer in that sample (our reading, an option: it takes out a collective
//! drift of the layer, and forces the pair sum negative somewhere since the
//! deviations sum to zero). The second is the same kernel on the shifted
//! velocities, so it doubles the cost of a sample.

// Index loops over small fixed-size arrays read like the formulas.
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;

use edisks_engine::Snapshot;
use serde::{Deserialize, Serialize};

use crate::blocking::Blocking;
use crate::layers::{Layer, LayerGrid};
use crate::vx_pdf::height_label;
use crate::{Accumulator, Estimate, Table};

/// One layer: per R bin (index 0 = self term, then bins of width dr) the
/// sums of v v and of pair counts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct LayerCorrelation {
    totals: Vec<[f64; 2]>,
    scratch: Vec<[f64; 2]>,
    blocks: Vec<Blocking>,
}

impl LayerCorrelation {
    fn new(rows: usize, blocks_done: u64) -> Self {
        LayerCorrelation {
            totals: vec![[0.0; 2]; rows],
            scratch: vec![[0.0; 2]; rows],
            blocks: (0..rows)
                .map(|_| Blocking::with_zeros(2, blocks_done))
                .collect(),
        }
    }
}

/// The correlation accumulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VelocityCorrelation {
    grid: LayerGrid,
    width: f64,
    dr: f64,
    /// R bins (without the self row).
    bins: usize,
    tracked: usize,
    heights: Vec<f64>,
    block: u64,
    in_block: u64,
    blocks_done: u64,
    layers: BTreeMap<usize, LayerCorrelation>,
    /// Every `stride`-th sample offered is used (absent in the state of a
    /// run before the knob existed: 1).
    #[serde(default = "default_stride")]
    stride: u64,
    /// Samples offered so far, for the stride.
    #[serde(default)]
    seen: u64,
    /// `bins x dr` where that is below L_x/2: pairs at least this far
    /// apart are not visited (absent: every pair, up to L_x/2).
    #[serde(default)]
    cutoff: Option<f64>,
    /// Reused per-sample buffers of (x, v_x), indexed by layer.
    #[serde(skip)]
    members: Vec<Vec<(f64, f64)>>,
    /// Reused buffers of the sweep in x order (with a cutoff).
    #[serde(skip)]
    by_x: ByX,
    /// The same sums of `v_x` less the layer's mean in each sample (absent:
    /// not measured).
    #[serde(default)]
    relative: Option<BTreeMap<usize, LayerCorrelation>>,
    /// Reused buffer of one layer's (x, v_x - mean).
    #[serde(skip)]
    shifted: Vec<(f64, f64)>,
    /// Reused per-bin buffer of the one-pass relative reading.
    #[serde(skip)]
    fused: Vec<[f64; 3]>,
}

/// One layer's (x, v_x) in x order, and the bucket starts that sort it.
#[derive(Clone, Debug, Default, PartialEq)]
struct ByX {
    sorted: Vec<(f64, f64)>,
    starts: Vec<u32>,
}

impl VelocityCorrelation {
    /// Correlations in bins of `dr` for the layers below `tracked_height`
    /// and those of `heights`, with base blocks of `block` samples.
    pub fn new(
        grid: LayerGrid,
        width: f64,
        dr: f64,
        tracked_height: f64,
        heights: &[f64],
        block: u64,
    ) -> Self {
        let bins = ((0.5 * width / dr).ceil() as usize).max(1);
        let tracked = ((tracked_height / grid.thickness).ceil() as usize).min(grid.cap);
        let mut layers = BTreeMap::new();
        for &h in heights {
            if let Layer::In(j) = grid.of(h) {
                layers
                    .entry(j)
                    .or_insert_with(|| LayerCorrelation::new(bins + 1, 0));
            }
        }
        VelocityCorrelation {
            grid,
            width,
            dr,
            bins,
            tracked,
            heights: heights.to_vec(),
            block,
            in_block: 0,
            blocks_done: 0,
            layers,
            stride: 1,
            seen: 0,
            cutoff: None,
            members: Vec::new(),
            by_x: ByX::default(),
            relative: None,
            shifted: Vec::new(),
            fused: Vec::new(),
        }
    }

    /// Also measures C(R) of `v_x` less the layer's mean `v_x` in each
    /// sample (tables [`Self::relative_table_of`]). To be called before the
    /// first sample.
    pub fn with_relative(mut self) -> Self {
        let rows = self.bins + 1;
        self.relative = Some(
            self.layers
                .keys()
                .map(|&j| (j, LayerCorrelation::new(rows, 0)))
                .collect(),
        );
        self
    }

    /// The same measurement for distances below `max_distance` only,
    /// rounded up to whole bins; at or above L_x/2 it changes nothing.
    /// To be called before the first sample.
    pub fn with_max_distance(mut self, max_distance: f64) -> Self {
        let bins = ((max_distance / self.dr).ceil() as usize).max(1);
        let cutoff = bins as f64 * self.dr;
        if bins < self.bins && cutoff < 0.5 * self.width {
            self.bins = bins;
            self.cutoff = Some(cutoff);
            let layers = self.layers.values_mut();
            let relative = self.relative.iter_mut().flat_map(|r| r.values_mut());
            for l in layers.chain(relative) {
                *l = LayerCorrelation::new(bins + 1, self.blocks_done);
            }
        }
        self
    }

    /// The same measurement from every `stride`-th sample only.
    pub fn with_stride(mut self, stride: u64) -> Self {
        self.stride = stride.max(1);
        self
    }

    /// Whether layer `j` is measured: below the tracking height, or the
    /// layer of a requested height. Asked once per disk and sample, so not
    /// through the map (whose keys are the same set: its layers above the
    /// tracking height are those of `heights`), a search that cost a
    /// quarter of the sample where many disks fly above the tracking
    /// height (Lambda = 909: 0.25e6 of 0.93e6 instructions per sample).
    fn measured(&self, j: usize) -> bool {
        j < self.tracked
            || self
                .heights
                .iter()
                .any(|&h| self.grid.of(h) == Layer::In(j))
    }

    /// The table of layer `j` under `name`, if measured and non-empty.
    pub fn table_of(&self, j: usize, name: &str) -> Option<Table> {
        self.table_from(self.layers.get(&j)?, name)
    }

    /// The relative reading's table of layer `j` (C(R) of `v_x` less the
    /// layer's mean per sample), if measured and non-empty.
    pub fn relative_table_of(&self, j: usize, name: &str) -> Option<Table> {
        self.table_from(self.relative.as_ref()?.get(&j)?, name)
    }

    fn table_from(&self, l: &LayerCorrelation, name: &str) -> Option<Table> {
        let c0 = l.totals[0][0] + l.scratch[0][0];
        let n0 = l.totals[0][1] + l.scratch[0][1];
        if n0 == 0.0 {
            return None;
        }
        let self_term = c0 / n0;
        let rows = (0..=self.bins)
            .map(|r| {
                let s = l.totals[r][0] + l.scratch[r][0];
                let n = l.totals[r][1] + l.scratch[r][1];
                let c = s / n;
                let b = &l.blocks[r];
                // C = <s>/<n>: delta method on the blocked (s, n).
                let (ms, mn) = (b.mean_of(0), b.mean_of(1));
                let err = if n > 0.0 && mn > 0.0 {
                    b.error(&[1.0 / mn, -ms / (mn * mn)])
                } else {
                    f64::NAN
                };
                let radius = if r == 0 {
                    0.0
                } else {
                    (r as f64 - 0.5) * self.dr
                };
                vec![radius, c, err, c / self_term, n]
            })
            .collect();
        Some(Table {
            name: name.to_string(),
            columns: ["R", "C", "C_err", "C_normalised", "pair_count"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rows,
        })
    }

    /// Every measured, non-empty layer's table as one long table `name`:
    /// the columns of [`Self::table_of`] after `layer` (index from the
    /// floor) and `y_mid` (the layer's centre), layers bottom up.
    pub fn layers_table(&self, name: &str) -> Table {
        let mut rows = Vec::new();
        for &j in self.layers.keys() {
            if let Some(t) = self.table_of(j, name) {
                let y_mid = self.grid.mid(j);
                rows.extend(t.rows.into_iter().map(|r| {
                    let mut row = vec![j as f64, y_mid];
                    row.extend(r);
                    row
                }));
            }
        }
        Table {
            name: name.to_string(),
            columns: [
                "layer",
                "y_mid",
                "R",
                "C",
                "C_err",
                "C_normalised",
                "pair_count",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        }
    }
}

fn default_stride() -> u64 {
    1
}

/// `m` (x in [0, L_x] = [0, `w`]) into `sorted` in increasing x: a bucket
/// per disk by x (a monotone map, so the buckets are in order), then each
/// bucket, about one disk, by insertion. A comparison sort cost ~500
/// instructions per disk of a 500-disk layer, more than the pairs within
/// 25 d.
fn sort_by_x(m: &[(f64, f64)], w: f64, by_x: &mut ByX) {
    let ByX { sorted, starts } = by_x;
    let n = m.len();
    let scale = n as f64 / w;
    let bucket = |x: f64| ((x * scale) as usize).min(n - 1);
    starts.clear();
    starts.resize(n + 1, 0);
    for &(x, _) in m {
        starts[bucket(x) + 1] += 1;
    }
    for k in 0..n {
        starts[k + 1] += starts[k];
    }
    sorted.clear();
    sorted.resize(n, (0.0, 0.0));
    for &(x, v) in m {
        let k = bucket(x);
        let slot = &mut starts[k];
        sorted[*slot as usize] = (x, v);
        *slot += 1;
    }
    // starts[k] is now the end of bucket k, the start of bucket k + 1.
    let mut lo = 0;
    for k in 0..n {
        let hi = starts[k] as usize;
        for i in lo + 1..hi {
            let mut j = i;
            while j > lo && sorted[j - 1].0 > sorted[j].0 {
                sorted.swap(j - 1, j);
                j -= 1;
            }
        }
        lo = hi;
    }
}

/// One layer's sums for pairs closer than `cutoff` (< L_x/2 = `w`/2): the
/// self terms in disk order (the same bits as the full loop), then, in x
/// order, each disk with the disks ahead of it (wrapping once round the
/// ring) until `cutoff`. A pair closer than L_x/2 is closer one way round
/// only, so it is visited once, from the disk it lies ahead of.
fn sweep_within(
    m: &[(f64, f64)],
    by_x: &mut ByX,
    w: f64,
    dr: f64,
    top: f64,
    cutoff: f64,
    acc: &mut [[f64; 2]],
) {
    for &(_, va) in m {
        acc[0][0] += va * va;
        acc[0][1] += 1.0;
    }
    sort_by_x(m, w, by_x);
    let sorted = &by_x.sorted;
    let bin = |d: f64| {
        let q = d / dr;
        let q = if q < top { q } else { top };
        q as u32 as usize + 1
    };
    for (a, &(xa, va)) in sorted.iter().enumerate() {
        // Ahead within [0, L_x]: xb - xa; then past the edge, from the
        // first disk on, xb + L_x - xa, never back round to the disk itself.
        let mut wrapped = true;
        for &(xb, vb) in &sorted[a + 1..] {
            let d = xb - xa;
            if d >= cutoff {
                wrapped = false;
                break;
            }
            let cell = &mut acc[bin(d)];
            cell[0] += va * vb;
            cell[1] += 1.0;
        }
        if wrapped {
            for &(xb, vb) in &sorted[..a] {
                let d = xb + w - xa;
                if d >= cutoff {
                    break;
                }
                let cell = &mut acc[bin(d)];
                cell[0] += va * vb;
                cell[1] += 1.0;
            }
        }
    }
}

/// One layer's pair sums into `acc` (row 0 the self term, then the R
/// bins): every pair, or with a cutoff only the pairs closer than it.
#[derive(Clone, Copy, Debug)]
struct Pairs {
    w: f64,
    dr: f64,
    /// The last R bin's index less one, as a float (exact).
    top: f64,
    cutoff: Option<f64>,
}

impl Pairs {
    fn accumulate(&self, m: &[(f64, f64)], by_x: &mut ByX, acc: &mut [[f64; 2]]) {
        let Pairs { w, dr, top, cutoff } = *self;
        if let Some(cutoff) = cutoff {
            sweep_within(m, by_x, w, dr, top, cutoff, acc);
            return;
        }
        // All pairs, in the order (a, b > a) of the disks, so the sums
        // are the same to the last bit as any pair-by-pair visit in
        // this order. Binning by sorted x or prefix sums does not pay
        // here: a dense layer holds about one disk per unit length, so
        // a disk has only ~2 partners per bin of width 1.
        for (a, &(xa, va)) in m.iter().enumerate() {
            acc[0][0] += va * va;
            acc[0][1] += 1.0;
            for &(xb, vb) in &m[a + 1..] {
                let r = self.full_bin((xa - xb).abs());
                let cell = &mut acc[r];
                cell[0] += va * vb;
                cell[1] += 1.0;
            }
        }
    }

    /// Bin of two disks `d = |xa - xb|` apart (x in [0, L_x]): the minimum
    /// image and the clamped floor of [`Self::accumulate`].
    #[inline(always)]
    fn full_bin(&self, d: f64) -> usize {
        // Minimum image, the modulo's `if d > L_x/2 { w - d }`: w - d is
        // exact for d > L_x/2 (Sterbenz) and then below d; for d <= L_x/2
        // it rounds to >= L_x/2 >= d. Written as a comparison of the two
        // it is one `minsd`.
        let e = self.w - d;
        let dx = if e < d { e } else { d };
        // dx / dr >= 0, so the truncating cast is the floor; clamping
        // before it (floor is monotone) is the same as min(floor, bins -
        // 1), and a `minsd` instead of a branch.
        let q = dx / self.dr;
        let q = if q < self.top { q } else { self.top };
        q as u32 as usize + 1
    }

    /// Both readings of one layer in one pass over its pairs (no cutoff):
    /// `acc` gets the raw sums of [`Self::accumulate`], the same bits in
    /// the same order; `rel` the sums of `(v_a - mean)(v_b - mean)`, as
    /// `sum v_a v_b - mean sum (v_a + v_b) + mean^2 n` per bin from this
    /// sample's sums in `fused` (the same numbers as a second pass over the
    /// shifted velocities, to round-off, at about half its cost). The self
    /// row of `rel` is summed over the shifted velocities, as that pass did.
    fn accumulate_both(
        &self,
        m: &[(f64, f64)],
        mean: f64,
        acc: &mut [[f64; 2]],
        rel: &mut [[f64; 2]],
        fused: &mut Vec<[f64; 3]>,
    ) {
        debug_assert!(self.cutoff.is_none());
        let rows = acc.len();
        // Per bin: this sample's sum of v_a v_b, of v_a + v_b, and the
        // raw pair count before it.
        fused.clear();
        fused.extend(acc.iter().map(|c| [0.0, 0.0, c[1]]));
        for (a, &(xa, va)) in m.iter().enumerate() {
            acc[0][0] += va * va;
            acc[0][1] += 1.0;
            let sa = va - mean;
            rel[0][0] += sa * sa;
            rel[0][1] += 1.0;
            for &(xb, vb) in &m[a + 1..] {
                let r = self.full_bin((xa - xb).abs());
                let p = va * vb;
                let cell = &mut acc[r];
                cell[0] += p;
                cell[1] += 1.0;
                let f = &mut fused[r];
                f[0] += p;
                f[1] += va + vb;
            }
        }
        let mm = mean * mean;
        for r in 1..rows {
            // Counts are whole numbers far below 2^53: the difference is
            // this sample's count exactly.
            let [vv, v, before] = fused[r];
            let n = acc[r][1] - before;
            rel[r][0] += vv - mean * v + mm * n;
            rel[r][1] += n;
        }
    }
}

impl Accumulator for VelocityCorrelation {
    fn sample(&mut self, s: &Snapshot<'_>) {
        let take = self.seen.is_multiple_of(self.stride);
        self.seen += 1;
        if !take {
            return;
        }
        for m in &mut self.members {
            m.clear();
        }
        let w = self.width;
        for (p, v) in s.positions.iter().zip(s.velocities) {
            if let Layer::In(j) = self.grid.of(p.y)
                && self.measured(j)
            {
                if j >= self.members.len() {
                    self.members.resize_with(j + 1, Vec::new);
                }
                // The engine's x is in [0, L_x] (round-off can leave L_x
                // itself), where |xa - xb| <= L_x needs no modulo: at
                // exactly L_x, folding gives 0 as the modulo did. Anything
                // else is brought into [0, L_x) first.
                let x = if (0.0..=w).contains(&p.x) {
                    p.x
                } else {
                    p.x.rem_euclid(w)
                };
                self.members[j].push((x, v.x));
            }
        }
        let (dr, bins) = (self.dr, self.bins);
        // The last R bin's index less one, as a float (exact).
        let top = (bins - 1) as f64;
        let kernel = Pairs {
            w,
            dr,
            top,
            cutoff: self.cutoff,
        };
        for (j, m) in self.members.iter().enumerate() {
            if m.is_empty() {
                continue;
            }
            let blocks_done = self.blocks_done;
            let l = self
                .layers
                .entry(j)
                .or_insert_with(|| LayerCorrelation::new(bins + 1, blocks_done));
            let Some(relative) = &mut self.relative else {
                kernel.accumulate(m, &mut self.by_x, &mut l.scratch[..=bins]);
                continue;
            };
            let mean = m.iter().map(|&(_, v)| v).sum::<f64>() / m.len() as f64;
            if kernel.cutoff.is_none() {
                let r = relative
                    .entry(j)
                    .or_insert_with(|| LayerCorrelation::new(bins + 1, blocks_done));
                kernel.accumulate_both(
                    m,
                    mean,
                    &mut l.scratch[..=bins],
                    &mut r.scratch[..=bins],
                    &mut self.fused,
                );
            } else {
                kernel.accumulate(m, &mut self.by_x, &mut l.scratch[..=bins]);
                self.shifted.clear();
                self.shifted.extend(m.iter().map(|&(x, v)| (x, v - mean)));
                let l = relative
                    .entry(j)
                    .or_insert_with(|| LayerCorrelation::new(bins + 1, blocks_done));
                kernel.accumulate(&self.shifted, &mut self.by_x, &mut l.scratch[..=bins]);
            }
        }
        self.in_block += 1;
        if self.in_block == self.block {
            let inv = 1.0 / self.block as f64;
            let relative = self.relative.iter_mut().flat_map(|r| r.values_mut());
            for l in self.layers.values_mut().chain(relative) {
                for r in 0..l.scratch.len() {
                    let [a, b] = l.scratch[r];
                    l.blocks[r].push(&[a * inv, b * inv]);
                    l.totals[r][0] += a;
                    l.totals[r][1] += b;
                    l.scratch[r] = [0.0; 2];
                }
            }
            self.blocks_done += 1;
            self.in_block = 0;
        }
    }

    fn estimates(&self, _out: &mut BTreeMap<String, Estimate>) {}

    /// One vx_correlation_y<h>.csv per requested height (and, with the
    /// relative reading, vx_correlation_relative_y<h>.csv).
    fn tables(&self, out: &mut Vec<Table>) {
        for &h in &self.heights {
            if let Layer::In(j) = self.grid.of(h) {
                let label = height_label(h);
                if let Some(t) = self.table_of(j, &format!("vx_correlation_{label}.csv")) {
                    out.push(t);
                }
                let name = format!("vx_correlation_relative_{label}.csv");
                if let Some(t) = self.relative_table_of(j, &name) {
                    out.push(t);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{column_info, gaussian, rng, uniform_open};
    use edisks_geometry::Vec2;
    use proptest::prop_assert;
    use proptest::prop_assert_eq;
    use std::f64::consts::TAU;

    /// Layers one diameter thick in an open column.
    fn unit_layers() -> LayerGrid {
        LayerGrid {
            thickness: 1.0,
            cap: 100,
            periodic: false,
        }
    }

    /// The pair sums as first written: the modulo per pair, every pair
    /// (a, b > a) of a layer in disk order, all samples in one block.
    fn brute_force(
        snaps: &[(Vec<Vec2>, Vec<Vec2>)],
        width: f64,
        dr: f64,
        layers: usize,
    ) -> Vec<Vec<[f64; 2]>> {
        let bins = ((0.5 * width / dr).ceil() as usize).max(1);
        brute_force_within(snaps, width, dr, layers, bins, f64::INFINITY)
    }

    /// Random snapshots of `n` disks in `layers` layers of a box of width
    /// `width`, x from `x_of`.
    fn random_snapshots(
        n: usize,
        layers: usize,
        samples: usize,
        seed: u64,
        x_of: impl Fn(f64) -> f64,
    ) -> Vec<(Vec<Vec2>, Vec<Vec2>)> {
        let mut r = rng(seed);
        (0..samples)
            .map(|_| {
                let pos = (0..n)
                    .map(|_| {
                        let x = x_of(uniform_open(&mut r));
                        Vec2::new(x, layers as f64 * (1.0 - uniform_open(&mut r)))
                    })
                    .collect();
                let vel = (0..n).map(|_| Vec2::new(gaussian(&mut r), 0.0)).collect();
                (pos, vel)
            })
            .collect()
    }

    /// One snapshot's positions and velocities.
    type Snap = (Vec<Vec2>, Vec<Vec2>);

    /// Feeds `snaps` to `c` in order, as samples 0, 1, 2, ...
    fn feed<'a>(c: &mut VelocityCorrelation, snaps: impl IntoIterator<Item = &'a Snap>) {
        for (t, (pos, vel)) in snaps.into_iter().enumerate() {
            let info = column_info(pos.len(), c.width);
            let images = vec![0i64; info.n];
            c.sample(&Snapshot {
                time: t as f64,
                index: t as u64,
                positions: pos,
                velocities: vel,
                images: &images,
                info: &info,
            });
        }
    }

    /// Feeds `snaps` to a correlation of every layer below `layers`, all in
    /// one base block, and returns its per-layer sums.
    fn measured_sums(
        snaps: &[(Vec<Vec2>, Vec<Vec2>)],
        width: f64,
        dr: f64,
        layers: usize,
    ) -> Vec<Vec<[f64; 2]>> {
        let mut c = VelocityCorrelation::new(unit_layers(), width, dr, layers as f64, &[], 1 << 20);
        feed(&mut c, snaps);
        (0..layers).map(|j| c.layers[&j].scratch.clone()).collect()
    }

    #[test]
    fn pair_sums_without_the_modulo_equal_the_modulo_bit_for_bit() {
        // x in [0, L_x], both edges included (the engine can hand over
        // exactly L_x after round-off); dr = 0.7 does not divide L_x / 2.
        let width = 23.0;
        for &dr in &[1.0, 0.7, 5.0] {
            let mut snaps = random_snapshots(120, 3, 6, 11, |u| width * u);
            let (pos, _) = &mut snaps[0];
            pos[0].x = width;
            pos[1].x = 0.0;
            pos[2].x = 0.5 * width;
            pos[3].x = width;
            for p in &mut pos[..4] {
                p.y = 0.5;
            }
            let got = measured_sums(&snaps, width, dr, 3);
            let want = brute_force(&snaps, width, dr, 3);
            for (j, (g, w)) in got.iter().zip(&want).enumerate() {
                for (r, (g, w)) in g.iter().zip(w).enumerate() {
                    assert_eq!(
                        (g[0].to_bits(), g[1]),
                        (w[0].to_bits(), w[1]),
                        "dr {dr} layer {j} bin {r}: {g:?} vs {w:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_layers_table_holds_each_measured_layer_as_its_own_table() {
        // Layers 0 and 1 tracked, layer 3 requested, layer 2 neither.
        let width = 17.0;
        let snaps = random_snapshots(80, 4, 5, 17, |u| width * u);
        let mut c = VelocityCorrelation::new(unit_layers(), width, 1.0, 2.0, &[3.5], 2);
        feed(&mut c, &snaps);
        let all = c.layers_table("all.csv");
        assert_eq!(all.columns[..2], ["layer", "y_mid"]);
        let mut expect = Vec::new();
        for j in [0usize, 1, 3] {
            let t = c.table_of(j, "one.csv").unwrap();
            assert_eq!(all.columns[2..], t.columns[..]);
            for r in t.rows {
                let mut row = vec![j as f64, j as f64 + 0.5];
                row.extend(r);
                expect.push(row);
            }
        }
        assert_eq!(all.rows.len(), 3 * (9 + 1));
        for (a, b) in all.rows.iter().zip(&expect) {
            assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
    }

    #[test]
    fn a_requested_height_above_the_tracked_layers_is_measured_alone() {
        // Layer 0 tracked, layer 2 requested (y = 2.5), layer 1 neither.
        let width = 19.0;
        let snaps = random_snapshots(90, 3, 5, 13, |u| width * u);
        let mut c = VelocityCorrelation::new(unit_layers(), width, 1.0, 1.0, &[2.5], 1 << 20);
        feed(&mut c, &snaps);
        let want = brute_force(&snaps, width, 1.0, 3);
        assert_eq!(c.layers.keys().copied().collect::<Vec<_>>(), vec![0, 2]);
        for j in [0, 2] {
            let got = &c.layers[&j].scratch;
            assert!(
                got.iter()
                    .zip(&want[j])
                    .all(|(g, w)| g[0].to_bits() == w[0].to_bits() && g[1] == w[1])
            );
        }
    }

    #[test]
    fn a_stride_uses_every_kth_sample_and_old_states_read_as_stride_one() {
        let width = 21.0;
        let snaps = random_snapshots(70, 2, 12, 14, |u| width * u);
        let new = || VelocityCorrelation::new(unit_layers(), width, 1.0, 2.0, &[], 2);
        let mut strided = new().with_stride(3);
        feed(&mut strided, &snaps);
        // Samples 0, 3, 6, 9: two blocks of two.
        let mut every = new();
        feed(&mut every, snaps.iter().step_by(3));
        assert_eq!(strided.blocks_done, 2);
        assert_eq!(strided.layers, every.layers);
        // A state written before the knob existed has neither field.
        let mut json = serde_json::to_value(&every).unwrap();
        let map = json.as_object_mut().unwrap();
        assert!(map.remove("stride").is_some() && map.remove("seen").is_some());
        let old: VelocityCorrelation = serde_json::from_value(json).unwrap();
        assert_eq!((old.stride, old.seen), (1, 0));
    }

    /// [`brute_force`] for pairs closer than `cutoff` only, in `bins` bins
    /// (the last one also takes the pairs beyond it, up to L_x/2).
    fn brute_force_within(
        snaps: &[Snap],
        width: f64,
        dr: f64,
        layers: usize,
        bins: usize,
        cutoff: f64,
    ) -> Vec<Vec<[f64; 2]>> {
        let mut out = vec![vec![[0.0; 2]; bins + 1]; layers];
        for (pos, vel) in snaps {
            for (j, acc) in out.iter_mut().enumerate() {
                let m: Vec<(f64, f64)> = pos
                    .iter()
                    .zip(vel)
                    .filter(|(p, _)| p.y.floor() as usize == j)
                    .map(|(p, v)| (p.x, v.x))
                    .collect();
                for (a, &(xa, va)) in m.iter().enumerate() {
                    acc[0][0] += va * va;
                    acc[0][1] += 1.0;
                    for &(xb, vb) in &m[a + 1..] {
                        let mut dx = (xa - xb).abs() % width;
                        if dx > 0.5 * width {
                            dx = width - dx;
                        }
                        if dx < cutoff {
                            let r = ((dx / dr) as usize).min(bins - 1) + 1;
                            acc[r][0] += va * vb;
                            acc[r][1] += 1.0;
                        }
                    }
                }
            }
        }
        out
    }

    /// The snapshots with each disk's v_x less the mean v_x of its unit
    /// layer in that sample: the relative reading as first written.
    fn shifted_by_layer_means(snaps: &[Snap], layers: usize) -> Vec<Snap> {
        snaps
            .iter()
            .map(|(pos, vel)| {
                let mut sum = vec![0.0; layers];
                let mut count = vec![0usize; layers];
                for (p, v) in pos.iter().zip(vel) {
                    let j = p.y.floor() as usize;
                    sum[j] += v.x;
                    count[j] += 1;
                }
                let vel = pos
                    .iter()
                    .zip(vel)
                    .map(|(p, v)| {
                        let j = p.y.floor() as usize;
                        Vec2::new(v.x - sum[j] / count[j] as f64, v.y)
                    })
                    .collect();
                (pos.clone(), vel)
            })
            .collect()
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

        /// The one-pass relative reading against a second pass over the
        /// shifted velocities: the same pair counts exactly, the same sums
        /// to round-off of the pair products' magnitudes; the raw reading
        /// beside it keeps its bits.
        #[test]
        fn the_one_pass_relative_reading_equals_a_pass_over_shifted_velocities(
            n in 2usize..150,
            samples in 1usize..5,
            seed in 0u64..1000,
            width in 5.0f64..60.0,
            dr in 0.3f64..4.0,
            drift in -2.0f64..2.0,
        ) {
            let layers = 3;
            let mut snaps = random_snapshots(n, layers, samples, seed, |u| width * u);
            for (_, vel) in &mut snaps {
                for v in vel.iter_mut() {
                    v.x += drift;
                }
            }
            let mut c = VelocityCorrelation::new(unit_layers(), width, dr, layers as f64, &[], 1 << 20)
                .with_relative();
            feed(&mut c, &snaps);
            let bins = c.bins;
            let raw = brute_force(&snaps, width, dr, layers);
            let shifted = shifted_by_layer_means(&snaps, layers);
            let rel = brute_force(&shifted, width, dr, layers);
            // The scale of each bin's terms: sum |v_a v_b| over its pairs.
            let abs_snaps: Vec<Snap> = snaps
                .iter()
                .map(|(p, v)| (p.clone(), v.iter().map(|v| Vec2::new(v.x.abs(), 0.0)).collect()))
                .collect();
            let scale = brute_force(&abs_snaps, width, dr, layers);
            for j in 0..layers {
                let Some(got_raw) = c.layers.get(&j) else {
                    prop_assert!(raw[j].iter().all(|b| b[1] == 0.0));
                    continue;
                };
                let got_rel = &c.relative.as_ref().unwrap()[&j];
                for r in 0..=bins {
                    prop_assert_eq!(got_raw.scratch[r][0].to_bits(), raw[j][r][0].to_bits());
                    prop_assert_eq!(got_raw.scratch[r][1], raw[j][r][1]);
                    prop_assert_eq!(got_rel.scratch[r][1], rel[j][r][1]);
                    let (g, w) = (got_rel.scratch[r][0], rel[j][r][0]);
                    if r == 0 {
                        prop_assert_eq!(g.to_bits(), w.to_bits());
                    }
                    let tol = 1e-13 * (scale[j][r][0] + rel[j][r][1]);
                    prop_assert!((g - w).abs() <= tol, "layer {} bin {}: {} vs {} (tol {})", j, r, g, w, tol);
                }
            }
        }
    }

    #[test]
    fn a_max_distance_visits_exactly_the_pairs_closer_than_it() {
        // Edges included as in the bit-for-bit test; max_distance 5 with
        // dr = 0.7 rounds up to 8 bins (cutoff 5.6); dr = 1 gives 5 bins.
        let width = 23.0;
        for &(dr, max_distance, bins) in &[(0.7, 5.0, 8usize), (1.0, 5.0, 5), (1.0, 11.0, 11)] {
            let mut snaps = random_snapshots(120, 3, 6, 21, |u| width * u);
            let (pos, _) = &mut snaps[0];
            pos[0].x = width;
            pos[1].x = 0.0;
            pos[2].x = 0.3;
            pos[3].x = width - 0.3;
            for p in &mut pos[..4] {
                p.y = 0.5;
            }
            let mut c = VelocityCorrelation::new(unit_layers(), width, dr, 3.0, &[], 1 << 20)
                .with_max_distance(max_distance);
            assert_eq!(c.bins, bins);
            feed(&mut c, &snaps);
            let want = brute_force_within(&snaps, width, dr, 3, bins, bins as f64 * dr);
            for j in 0..3 {
                let got = &c.layers[&j].scratch;
                assert_eq!(got.len(), bins + 1);
                // The self term is summed in disk order, as without a cutoff.
                assert_eq!(got[0][0].to_bits(), want[j][0][0].to_bits());
                for (r, (g, w)) in got.iter().zip(&want[j]).enumerate() {
                    assert_eq!(g[1], w[1], "dr {dr} layer {j} bin {r}: pair counts");
                    // Summed in x order: equal to round-off only.
                    assert!(
                        (g[0] - w[0]).abs() <= 1e-12 * w[1].max(1.0),
                        "dr {dr} layer {j} bin {r}: {g:?} vs {w:?}"
                    );
                }
                assert!(got[1..].iter().all(|g| g[1] > 0.0), "every bin has pairs");
            }
        }
    }

    #[test]
    fn the_bucket_sort_orders_by_x_like_a_comparison_sort() {
        // Clusters, repeats, both edges and a single disk.
        let w = 13.0;
        let mut r = rng(24);
        for n in [1usize, 2, 5, 40, 300] {
            let mut m: Vec<(f64, f64)> = (0..n)
                .map(|i| {
                    let x = match i % 5 {
                        0 => 0.0,
                        1 => w,
                        2 => 0.25 * w * uniform_open(&mut r),
                        3 => 4.0,
                        _ => w * uniform_open(&mut r),
                    };
                    (x, i as f64)
                })
                .collect();
            m.rotate_left(n / 3);
            let mut by_x = ByX::default();
            sort_by_x(&m, w, &mut by_x);
            let sorted = by_x.sorted;
            let mut want = m.clone();
            want.sort_by(|a, b| a.0.total_cmp(&b.0));
            assert!(sorted.windows(2).all(|p| p[0].0 <= p[1].0), "n {n}");
            let xs = |v: &[(f64, f64)]| v.iter().map(|p| p.0.to_bits()).collect::<Vec<_>>();
            assert_eq!(xs(&sorted), xs(&want), "n {n}");
            let mut tags: Vec<u64> = sorted.iter().map(|p| p.1 as u64).collect();
            tags.sort_unstable();
            assert_eq!(
                tags,
                (0..n as u64).collect::<Vec<_>>(),
                "n {n}: a permutation"
            );
        }
    }

    #[test]
    fn a_max_distance_of_half_the_width_or_more_changes_nothing() {
        let width = 23.0;
        let snaps = random_snapshots(100, 2, 5, 22, |u| width * u);
        let new = || VelocityCorrelation::new(unit_layers(), width, 0.7, 2.0, &[1.5], 2);
        let mut all = new();
        feed(&mut all, &snaps);
        for max_distance in [11.5, 11.6, 1e9] {
            let mut c = new().with_max_distance(max_distance);
            assert_eq!(c.cutoff, None);
            feed(&mut c, &snaps);
            assert_eq!(c, all);
        }
    }

    #[test]
    fn a_max_distance_survives_a_checkpoint_and_old_states_read_as_none() {
        let width = 21.0;
        let snaps = random_snapshots(70, 2, 8, 23, |u| width * u);
        let new = || {
            VelocityCorrelation::new(unit_layers(), width, 1.0, 2.0, &[], 2).with_max_distance(4.0)
        };
        let mut straight = new();
        feed(&mut straight, &snaps);
        let mut first = new();
        feed(&mut first, &snaps[..3]);
        let json = serde_json::to_string(&first).unwrap();
        let mut resumed: VelocityCorrelation = serde_json::from_str(&json).unwrap();
        for (t, (pos, vel)) in snaps.iter().enumerate().skip(3) {
            let info = column_info(pos.len(), width);
            resumed.sample(&Snapshot {
                time: t as f64,
                index: t as u64,
                positions: pos,
                velocities: vel,
                images: &vec![0i64; info.n],
                info: &info,
            });
        }
        assert_eq!(resumed.layers, straight.layers);
        assert_eq!(resumed.cutoff, Some(4.0));
        let mut json = serde_json::to_value(new()).unwrap();
        assert!(json.as_object_mut().unwrap().remove("cutoff").is_some());
        let old: VelocityCorrelation = serde_json::from_value(json).unwrap();
        assert_eq!(old.cutoff, None);
    }

    #[test]
    fn positions_outside_the_box_are_wrapped_like_the_modulo() {
        // Not from the engine, but the modulo took any x: disks a box or
        // two to either side land in the same bins, sums to round-off.
        let width = 17.0;
        let snaps = random_snapshots(80, 2, 4, 12, |u| width * (5.0 * u - 2.0));
        let got = measured_sums(&snaps, width, 1.0, 2);
        let want = brute_force(&snaps, width, 1.0, 2);
        for (g, w) in got.iter().flatten().zip(want.iter().flatten()) {
            assert_eq!(g[1], w[1], "pair counts");
            // The sum's scale: about (2/pi) per pair for Gaussian v_x.
            assert!(
                (g[0] - w[0]).abs() <= 1e-12 * w[1].max(1.0),
                "{g:?} vs {w:?}"
            );
        }
    }

    #[test]
    fn cosine_wave_gives_its_correlation() {
        // 20 disks spaced 1 on a ring of width 20, v_x = A cos(k x + theta)
        // with a random phase per sample: every pair at distance m gives
        // mean A^2/2 cos(k m) exactly (the sum over a uniform ring of the
        // cross term vanishes), so C(m) = A^2/2 cos(k m), C(0) = A^2/2.
        let width = 20.0;
        let n = 20;
        let k = TAU / width;
        let amp = 0.7;
        let info = column_info(n, width);
        let grid = unit_layers();
        // dr = 0.37 keeps the integer distances off the bin edges.
        let mut c = VelocityCorrelation::new(grid, width, 0.37, 1.0, &[0.5], 4);
        let mut r = rng(9);
        let pos: Vec<Vec2> = (0..n).map(|i| Vec2::new(i as f64, 0.5)).collect();
        let images = vec![0i64; n];
        for t in 0..64 {
            let th = TAU * uniform_open(&mut r);
            let vel: Vec<Vec2> = pos
                .iter()
                .map(|p| Vec2::new(amp * (k * p.x + th).cos(), 0.0))
                .collect();
            c.sample(&Snapshot {
                time: t as f64,
                index: t,
                positions: &pos,
                velocities: &vel,
                images: &images,
                info: &info,
            });
        }
        let mut tables = Vec::new();
        c.tables(&mut tables);
        assert_eq!(tables.len(), 1);
        let t = &tables[0];
        assert_eq!(t.name, "vx_correlation_y0.5.csv");
        assert!((t.rows[0][1] - 0.5 * amp * amp).abs() < 1e-12);
        let mut seen = 0;
        for row in &t.rows[1..] {
            if row[4] == 0.0 {
                continue;
            }
            let m = (row[0] / 1.0).round(); // the one distance in the bin
            assert!((row[0] - m).abs() <= 0.5 * 0.37 + 1e-12);
            assert!(
                (row[1] - 0.5 * amp * amp * (k * m).cos()).abs() < 1e-12,
                "R {m}: {}",
                row[1]
            );
            assert!((row[3] - (k * m).cos()).abs() < 1e-12);
            seen += 1;
        }
        assert_eq!(seen, 10, "distances 1..=10");
        // Pairs per sample: 20 at each distance 1..9, 10 at distance 10.
        let total: f64 = t.rows[1..].iter().map(|r| r[4]).sum();
        assert_eq!(total, 64.0 * 190.0);
    }

    #[test]
    fn a_drifting_layer_reads_its_drift_raw_and_minus_one_over_n_relative() {
        // One layer of n disks; each sample every disk has v = V + e, V a
        // common drift (sd s_v) and e independent noise (sd s). Raw C(R > 0)
        // = s_v^2 at every R; relative (v less the layer's mean) C(R > 0) =
        // -s^2 / n and C(0) = s^2 (1 - 1/n), whatever the drift. With and
        // without a cutoff: the relative reading runs the same kernel.
        let (n, width, samples) = (40usize, 40.0, 4000usize);
        let (s_v, s) = (0.3, 1.0);
        for cutoff in [None, Some(8.0)] {
            let mut r = rng(5);
            let mut c = VelocityCorrelation::new(unit_layers(), width, 2.0, 1.0, &[0.5], 100)
                .with_relative();
            if let Some(d) = cutoff {
                c = c.with_max_distance(d);
            }
            let snaps: Vec<Snap> = (0..samples)
                .map(|_| {
                    let drift = s_v * gaussian(&mut r);
                    let pos = (0..n)
                        .map(|_| Vec2::new(width * uniform_open(&mut r), 0.5))
                        .collect();
                    let vel = (0..n)
                        .map(|_| Vec2::new(drift + s * gaussian(&mut r), 0.0))
                        .collect();
                    (pos, vel)
                })
                .collect();
            feed(&mut c, &snaps);
            let raw = c.table_of(0, "raw.csv").unwrap();
            let rel = c.relative_table_of(0, "rel.csv").unwrap();
            assert_eq!(raw.rows.len(), rel.rows.len());
            let nf = n as f64;
            let within = |got: f64, err: f64, want: f64, what: &str| {
                assert!(err > 0.0 && err.is_finite(), "{what}: error {err}");
                assert!(
                    (got - want).abs() < 4.0 * err,
                    "{what}: {got} +- {err}, want {want} (cutoff {cutoff:?})"
                );
            };
            within(
                rel.rows[0][1],
                rel.rows[0][2],
                s * s * (1.0 - 1.0 / nf),
                "rel C(0)",
            );
            within(
                raw.rows[0][1],
                raw.rows[0][2],
                s_v * s_v + s * s,
                "raw C(0)",
            );
            for (a, b) in raw.rows[1..].iter().zip(&rel.rows[1..]) {
                assert_eq!(a[4], b[4], "the same pairs in both readings");
                within(a[1], a[2], s_v * s_v, &format!("raw C({})", a[0]));
                within(b[1], b[2], -s * s / nf, &format!("rel C({})", b[0]));
            }
            // Tables of the requested height come in both readings.
            let mut tables = Vec::new();
            c.tables(&mut tables);
            let names: Vec<_> = tables.iter().map(|t| t.name.as_str()).collect();
            assert_eq!(
                names,
                [
                    "vx_correlation_y0.5.csv",
                    "vx_correlation_relative_y0.5.csv"
                ]
            );
        }
    }
}

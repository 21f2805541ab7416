//! Spatial velocity correlation C_vxvx(R) = <v_x(x + R) v_x(x)> within a
//! horizontal layer: the mean of v_x,i v_x,k over pairs of disks whose
//! centres lie in the same layer, binned in their minimum-image horizontal
//! distance R in [0, L_x/2]. Row R = 0 is the self term <v_x^2>.
//!
//! Every layer below a tracking height is measured (H_Amax is known only
//! at the end), plus the layers of requested heights: the cost per sample
//! is the sum over measured layers of n_layer^2 / 2 pair visits.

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
    /// Reused per-sample buffers of (x, v_x) by layer.
    #[serde(skip)]
    members: BTreeMap<usize, Vec<(f64, f64)>>,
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
            members: BTreeMap::new(),
        }
    }

    fn measured(&self, j: usize) -> bool {
        j < self.tracked || self.layers.contains_key(&j)
    }

    /// The table of layer `j` under `name`, if measured and non-empty.
    pub fn table_of(&self, j: usize, name: &str) -> Option<Table> {
        let l = self.layers.get(&j)?;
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
}

impl Accumulator for VelocityCorrelation {
    fn sample(&mut self, s: &Snapshot<'_>) {
        for m in self.members.values_mut() {
            m.clear();
        }
        for (p, v) in s.positions.iter().zip(s.velocities) {
            if let Layer::In(j) = self.grid.of(p.y)
                && self.measured(j)
            {
                self.members.entry(j).or_default().push((p.x, v.x));
            }
        }
        let (w, half, dr, bins) = (self.width, 0.5 * self.width, self.dr, self.bins);
        for (&j, m) in &self.members {
            if m.is_empty() {
                continue;
            }
            let blocks_done = self.blocks_done;
            let l = self
                .layers
                .entry(j)
                .or_insert_with(|| LayerCorrelation::new(bins + 1, blocks_done));
            for (a, &(xa, va)) in m.iter().enumerate() {
                l.scratch[0][0] += va * va;
                l.scratch[0][1] += 1.0;
                for &(xb, vb) in &m[a + 1..] {
                    let mut dx = (xa - xb).abs() % w;
                    if dx > half {
                        dx = w - dx;
                    }
                    let r = ((dx / dr) as usize).min(bins - 1) + 1;
                    l.scratch[r][0] += va * vb;
                    l.scratch[r][1] += 1.0;
                }
            }
        }
        self.in_block += 1;
        if self.in_block == self.block {
            let inv = 1.0 / self.block as f64;
            for l in self.layers.values_mut() {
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

    /// One vx_correlation_y<h>.csv per requested height.
    fn tables(&self, out: &mut Vec<Table>) {
        for &h in &self.heights {
            if let Layer::In(j) = self.grid.of(h)
                && let Some(t) =
                    self.table_of(j, &format!("vx_correlation_{}.csv", height_label(h)))
            {
                out.push(t);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{rng, uniform_open};
    use edisks_engine::SystemInfo;
    use edisks_geometry::Vec2;
    use std::f64::consts::TAU;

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
        let info = SystemInfo {
            n,
            width,
            height: f64::INFINITY,
            g: 0.01,
            diameter: 1.0,
            mass: 1.0,
            periodic_y: false,
        };
        let grid = LayerGrid {
            thickness: 1.0,
            cap: 100,
            periodic: false,
        };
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
}

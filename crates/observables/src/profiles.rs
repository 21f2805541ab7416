//! Height profiles in horizontal layers: packing fraction A(y) (exact strip
//! areas), number density, raw temperatures T_x(y), T_y(y) and flatness
//! f(y) = <v_x^4>/<v_x^2>^2; and the derived A_max, H_Amax, f(H_fmax),
//! H_fmax.
//!
//! Each layer accumulates, per sample, the five sums (area inside the
//! layer, centres in the layer, sum v_x^2, sum v_y^2, sum v_x^4 of those
//! centres). Sums over `block` samples form a base block whose mean is fed
//! to a [`Blocking`]; ratios (T, f) are ratios of time-summed moments and
//! their errors come from the delta method on the blocked sums. Layers are
//! created on first reach; a late layer's earlier blocks are zeros.

// Index loops over small fixed-size arrays read like the formulas.
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;

use edisks_engine::Snapshot;
use serde::{Deserialize, Serialize};

use crate::blocking::Blocking;
use crate::layers::{Layer, LayerGrid, ceil_i64};
use crate::{Accumulator, Assessment, Estimate, Table};

const AREA: usize = 0;
const COUNT: usize = 1;
const VX2: usize = 2;
const VY2: usize = 3;
const VX4: usize = 4;
const W: usize = 5;

/// The block-averaged estimates of the profiles the stop rule can name
/// (the heights' errors are a quantisation, not a blocked error).
pub const ASSESSABLE: [&str; 5] = [
    "a_max",
    "flatness_at_h_amax",
    "flatness_max",
    "packing_fraction_at_h_fmax",
    "profile_overflow_fraction",
];

/// A layer's quantities, in the order of [`Profiles::linear`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Quantity {
    PackingFraction,
    NumberDensity,
    TemperatureX,
    TemperatureY,
    Flatness,
}

/// Thresholds of the H_fmax search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatnessSearch {
    /// Minimum A / A_max of a candidate layer (contiguous run around H_Amax).
    pub min_fraction: f64,
    /// Minimum disk-samples in a candidate layer.
    pub min_count: u64,
}

/// The profile accumulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Profiles {
    grid: LayerGrid,
    width: f64,
    radius: f64,
    block: u64,
    search: FlatnessSearch,
    samples: u64,
    in_block: u64,
    blocks_done: u64,
    /// Per layer, sums over all completed blocks.
    totals: Vec<[f64; W]>,
    /// Per layer, sums over the current block.
    scratch: Vec<[f64; W]>,
    /// Per layer, blocked base-block means.
    blocks: Vec<Blocking>,
    /// Per sample, the fraction of disks centred above the cap.
    overflow: Blocking,
}

/// One layer's results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayerValues {
    /// Packing fraction A.
    pub packing_fraction: Estimate,
    /// Centres per unit area.
    pub number_density: Estimate,
    /// <v_x^2> (m = 1) of centres in the layer.
    pub temperature_x: Estimate,
    /// <v_y^2>.
    pub temperature_y: Estimate,
    /// <v_x^4>/<v_x^2>^2.
    pub flatness: Estimate,
    /// Disk-samples with centre in the layer.
    pub count: f64,
}

/// A_max, H_Amax, f(H_fmax), H_fmax and their layers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremes {
    /// Layer of maximum A.
    pub amax_layer: usize,
    /// A_max.
    pub a_max: Estimate,
    /// H_Amax, the middle of that layer.
    pub h_amax: Estimate,
    /// Layer of maximum f among the candidates, if any.
    pub fmax_layer: Option<usize>,
    /// f(H_fmax).
    pub f_max: Estimate,
    /// H_fmax.
    pub h_fmax: Estimate,
    /// A(H_fmax).
    pub a_at_fmax: Estimate,
}

impl Profiles {
    /// Profiles on `grid` of a box of width `width` with disks of radius
    /// `radius`, base blocks of `block` samples.
    pub fn new(
        grid: LayerGrid,
        width: f64,
        radius: f64,
        block: u64,
        search: FlatnessSearch,
    ) -> Self {
        Profiles {
            grid,
            width,
            radius,
            block,
            search,
            samples: 0,
            in_block: 0,
            blocks_done: 0,
            totals: Vec::new(),
            scratch: Vec::new(),
            blocks: Vec::new(),
            overflow: Blocking::new(1),
        }
    }

    fn ensure(&mut self, j: usize) {
        while self.scratch.len() <= j {
            self.scratch.push([0.0; W]);
            self.totals.push([0.0; W]);
            self.blocks.push(Blocking::with_zeros(W, self.blocks_done));
        }
    }

    /// Number of layers reached so far.
    pub fn layers(&self) -> usize {
        self.scratch.len()
    }

    /// The values of layer `j`'s five quantities (packing fraction,
    /// number density, T_x, T_y, flatness, in the order of [`Quantity`])
    /// and the weights of the linear series whose blocked errors are theirs.
    fn linear(&self, j: usize) -> ([f64; 5], [[f64; W]; 5]) {
        let n = self.samples as f64;
        let mut m = [0.0; W];
        for (a, x) in m.iter_mut().enumerate() {
            *x = (self.totals[j][a] + self.scratch[j][a]) / n;
        }
        let norm = 1.0 / (self.width * self.grid.thickness);
        let mut values = [0.0; 5];
        let mut ws = [[0.0; W]; 5];
        values[Quantity::PackingFraction as usize] = m[AREA] * norm;
        ws[Quantity::PackingFraction as usize][AREA] = norm;
        values[Quantity::NumberDensity as usize] = m[COUNT] * norm;
        ws[Quantity::NumberDensity as usize][COUNT] = norm;
        let c = m[COUNT];
        for (q, a) in [(Quantity::TemperatureX, VX2), (Quantity::TemperatureY, VY2)] {
            let w = &mut ws[q as usize];
            w[a] = 1.0 / c;
            w[COUNT] = -m[a] / (c * c);
            values[q as usize] = m[a] / c;
        }
        // f = m4 c / m2^2.
        let (m2, m4) = (m[VX2], m[VX4]);
        let w = &mut ws[Quantity::Flatness as usize];
        w[VX4] = c / (m2 * m2);
        w[COUNT] = m4 / (m2 * m2);
        w[VX2] = -2.0 * m4 * c / (m2 * m2 * m2);
        values[Quantity::Flatness as usize] = m4 * c / (m2 * m2);
        (values, ws)
    }

    /// Results of layer `j` (NaN where a layer saw no centre).
    pub fn layer(&self, j: usize) -> LayerValues {
        let b = &self.blocks[j];
        let (values, ws) = self.linear(j);
        let e = |q: Quantity| Estimate {
            value: values[q as usize],
            error: if ws[q as usize].iter().all(|x| x.is_finite()) {
                b.error(&ws[q as usize])
            } else {
                f64::NAN
            },
        };
        LayerValues {
            packing_fraction: e(Quantity::PackingFraction),
            number_density: e(Quantity::NumberDensity),
            temperature_x: e(Quantity::TemperatureX),
            temperature_y: e(Quantity::TemperatureY),
            flatness: e(Quantity::Flatness),
            count: self.totals[j][COUNT] + self.scratch[j][COUNT],
        }
    }

    /// Quantity `q` of layer `j` with its plateau flag. The blocking runs
    /// over base blocks of `block` samples; the block size is given in
    /// samples, as every other series gives it.
    fn assess_layer(&self, j: usize, q: Quantity) -> Assessment {
        let (values, ws) = self.linear(j);
        let w = &ws[q as usize];
        if w.iter().all(|x| x.is_finite()) {
            let mut a = Assessment::new(values[q as usize], self.blocks[j].assess(w));
            a.block_size *= self.block;
            a
        } else {
            Assessment::unknown(values[q as usize])
        }
    }

    /// Estimate `name` (one of [`ASSESSABLE`]) with its plateau flag, for
    /// the stop rule: the extremes' layers are found as for the summary.
    pub fn assess(&self, name: &str) -> Option<Assessment> {
        if name == "profile_overflow_fraction" {
            return (!self.overflow.is_empty() && !self.grid.periodic)
                .then(|| Assessment::new(self.overflow.mean_of(0), self.overflow.assess(&[1.0])));
        }
        let x = self.extremes()?;
        let (j, q) = match name {
            "a_max" => (x.amax_layer, Quantity::PackingFraction),
            "flatness_at_h_amax" => (x.amax_layer, Quantity::Flatness),
            "flatness_max" => (x.fmax_layer?, Quantity::Flatness),
            "packing_fraction_at_h_fmax" => (x.fmax_layer?, Quantity::PackingFraction),
            _ => return None,
        };
        Some(self.assess_layer(j, q))
    }

    /// The uncertainty of the height of a maximum at layer `best` of the
    /// values `v`: the quantisation t/sqrt(12) in quadrature with half the
    /// spread of the layers tied with it (within two combined errors).
    fn height_error(&self, v: &[Estimate], best: usize, candidates: &[usize]) -> f64 {
        let top = v[best];
        let mut spread: f64 = 0.0;
        for &j in candidates {
            let e = (top.error.powi(2) + v[j].error.powi(2)).sqrt();
            if top.value - v[j].value <= 2.0 * e {
                spread = spread.max((self.grid.mid(j) - self.grid.mid(best)).abs());
            }
        }
        let t = self.grid.thickness;
        (t * t / 12.0 + 0.25 * spread * spread).sqrt()
    }

    /// A_max, H_Amax and the flatness maximum (None before any sample).
    pub fn extremes(&self) -> Option<Extremes> {
        if self.samples == 0 || self.layers() == 0 {
            return None;
        }
        let rows: Vec<LayerValues> = (0..self.layers()).map(|j| self.layer(j)).collect();
        let a: Vec<Estimate> = rows.iter().map(|r| r.packing_fraction).collect();
        let amax_layer = (0..a.len()).max_by(|&i, &j| a[i].value.total_cmp(&a[j].value))?;
        let a_max = a[amax_layer];
        let all: Vec<usize> = (0..a.len()).collect();
        let h_amax = Estimate {
            value: self.grid.mid(amax_layer),
            error: self.height_error(&a, amax_layer, &all),
        };
        // Candidates: the contiguous run of layers around H_Amax with
        // A >= min_fraction A_max, holding at least min_count disk-samples.
        let floor = self.search.min_fraction * a_max.value;
        let mut lo = amax_layer;
        while lo > 0 && a[lo - 1].value >= floor {
            lo -= 1;
        }
        let mut hi = amax_layer;
        while hi + 1 < a.len() && a[hi + 1].value >= floor {
            hi += 1;
        }
        let candidates: Vec<usize> = (lo..=hi)
            .filter(|&j| {
                rows[j].count >= self.search.min_count as f64 && rows[j].flatness.value.is_finite()
            })
            .collect();
        let f: Vec<Estimate> = rows.iter().map(|r| r.flatness).collect();
        let fmax_layer = candidates
            .iter()
            .copied()
            .max_by(|&i, &j| f[i].value.total_cmp(&f[j].value));
        let nan = Estimate {
            value: f64::NAN,
            error: f64::NAN,
        };
        let (f_max, h_fmax, a_at_fmax) = match fmax_layer {
            Some(j) => (
                f[j],
                Estimate {
                    value: self.grid.mid(j),
                    error: self.height_error(&f, j, &candidates),
                },
                a[j],
            ),
            None => (nan, nan, nan),
        };
        Some(Extremes {
            amax_layer,
            a_max,
            h_amax,
            fmax_layer,
            f_max,
            h_fmax,
            a_at_fmax,
        })
    }
}

impl Accumulator for Profiles {
    fn sample(&mut self, s: &Snapshot<'_>) {
        let mut above = 0usize;
        for (p, v) in s.positions.iter().zip(s.velocities) {
            let grid = self.grid;
            let j = match grid.of(p.y) {
                Layer::In(j) => j,
                Layer::Above => {
                    above += 1;
                    continue;
                }
            };
            // Make room for every layer the disk overlaps (a periodic grid
            // is complete from the start).
            let top = ceil_i64((p.y + self.radius) / grid.thickness) - 1;
            let top = (top.max(j as i64) as usize).min(grid.cap - 1);
            self.ensure(if grid.periodic { grid.cap - 1 } else { top });
            let vx2 = v.x * v.x;
            let row = &mut self.scratch[j];
            row[COUNT] += 1.0;
            row[VX2] += vx2;
            row[VY2] += v.y * v.y;
            row[VX4] += vx2 * vx2;
            let scratch = &mut self.scratch;
            grid.for_each_piece(p.y, self.radius, |k, area| {
                if k < scratch.len() {
                    scratch[k][AREA] += area;
                }
            });
        }
        let n = s.positions.len().max(1) as f64;
        self.overflow.push(&[above as f64 / n]);
        self.samples += 1;
        self.in_block += 1;
        if self.in_block == self.block {
            let inv = 1.0 / self.block as f64;
            for j in 0..self.scratch.len() {
                let mut mean = [0.0; W];
                for a in 0..W {
                    mean[a] = self.scratch[j][a] * inv;
                    self.totals[j][a] += self.scratch[j][a];
                }
                self.blocks[j].push(&mean);
                self.scratch[j] = [0.0; W];
            }
            self.blocks_done += 1;
            self.in_block = 0;
        }
    }

    fn estimates(&self, out: &mut BTreeMap<String, Estimate>) {
        if !self.overflow.is_empty() && !self.grid.periodic {
            out.insert(
                "profile_overflow_fraction".into(),
                Estimate {
                    value: self.overflow.mean_of(0),
                    error: self.overflow.error_of(0),
                },
            );
        }
        let Some(x) = self.extremes() else { return };
        out.insert("a_max".into(), x.a_max);
        out.insert("h_amax".into(), x.h_amax);
        out.insert(
            "flatness_at_h_amax".into(),
            self.layer(x.amax_layer).flatness,
        );
        if x.fmax_layer.is_some() {
            out.insert("flatness_max".into(), x.f_max);
            out.insert("h_fmax".into(), x.h_fmax);
            out.insert("packing_fraction_at_h_fmax".into(), x.a_at_fmax);
        }
    }

    fn tables(&self, out: &mut Vec<Table>) {
        if self.samples == 0 {
            return;
        }
        let columns = [
            "y_low",
            "y_mid",
            "packing_fraction",
            "packing_fraction_err",
            "number_density",
            "number_density_err",
            "temperature_x",
            "temperature_x_err",
            "temperature_y",
            "temperature_y_err",
            "flatness",
            "flatness_err",
            "count",
        ];
        let rows = (0..self.layers())
            .map(|j| {
                let v = self.layer(j);
                vec![
                    self.grid.low(j),
                    self.grid.mid(j),
                    v.packing_fraction.value,
                    v.packing_fraction.error,
                    v.number_density.value,
                    v.number_density.error,
                    v.temperature_x.value,
                    v.temperature_x.error,
                    v.temperature_y.value,
                    v.temperature_y.error,
                    v.flatness.value,
                    v.flatness.error,
                    v.count,
                ]
            })
            .collect();
        out.push(Table {
            name: "profiles.csv".into(),
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{column_info, gaussian, laplace, rng};
    use edisks_engine::SystemInfo;
    use edisks_geometry::Vec2;
    use std::f64::consts::PI;

    fn grid() -> LayerGrid {
        LayerGrid {
            thickness: 1.0,
            cap: 2000,
            periodic: false,
        }
    }

    fn search() -> FlatnessSearch {
        FlatnessSearch {
            min_fraction: 0.05,
            min_count: 10,
        }
    }

    fn feed(p: &mut Profiles, info: &SystemInfo, pos: &[Vec2], vel: &[Vec2], t: u64) {
        let images = vec![0i64; pos.len()];
        p.sample(&Snapshot {
            time: t as f64,
            index: t,
            positions: pos,
            velocities: vel,
            images: &images,
            info,
        });
    }

    #[test]
    fn lattice_rows_give_exact_areas_and_maximum() {
        // Width 10: 8 disks centred at y = 0.5 (layer 0: 8 pi/4 / 10),
        // 10 at y = 1.5 (layer 1: pi/4, the maximum), 10 at y = 3.0 (half in
        // layer 2, half in layer 3: pi/8 each).
        let width = 10.0;
        let mut pos = Vec::new();
        for i in 0..8 {
            pos.push(Vec2::new(i as f64 + 0.5, 0.5));
        }
        for i in 0..10 {
            pos.push(Vec2::new(i as f64, 1.5));
        }
        for i in 0..10 {
            pos.push(Vec2::new(i as f64 + 0.25, 3.0));
        }
        let inf = column_info(pos.len(), width);
        let vel: Vec<Vec2> = (0..pos.len())
            .map(|i| Vec2::new(0.1 * (i % 3) as f64 - 0.1, 0.2))
            .collect();
        let mut p = Profiles::new(grid(), width, 0.5, 4, search());
        for t in 0..10 {
            feed(&mut p, &inf, &pos, &vel, t);
        }
        let want = [0.8 * PI / 4.0, PI / 4.0, PI / 8.0, PI / 8.0];
        assert_eq!(p.layers(), 4);
        for (j, w) in want.iter().enumerate() {
            let a = p.layer(j).packing_fraction;
            assert!((a.value - w).abs() < 1e-14, "layer {j}: {} vs {w}", a.value);
            assert!(a.error.abs() < 1e-12, "a frozen lattice has no error");
        }
        assert!((p.layer(0).number_density.value - 0.8).abs() < 1e-14);
        // Centres at y = 3.0 belong to layer 3.
        assert!((p.layer(3).number_density.value - 1.0).abs() < 1e-14);
        assert_eq!(p.layer(2).count, 0.0);
        let x = p.extremes().unwrap();
        assert_eq!(x.amax_layer, 1);
        assert!((x.a_max.value - PI / 4.0).abs() < 1e-14);
        assert_eq!(x.h_amax.value, 1.5);
        let mut est = BTreeMap::new();
        p.estimates(&mut est);
        assert_eq!(est["h_amax"].value, 1.5);
        assert_eq!(est["profile_overflow_fraction"].value, 0.0);
        let mut tables = Vec::new();
        p.tables(&mut tables);
        assert_eq!(tables[0].rows.len(), 4);
        assert_eq!(tables[0].rows[1][2], p.layer(1).packing_fraction.value);
    }

    /// Flatness of iid v_x in one layer: `draw` gives v_x.
    fn layer_flatness(
        seed: u64,
        draw: fn(&mut crate::testutil::Rng) -> f64,
    ) -> (Estimate, Estimate) {
        let mut r = rng(seed);
        let width = 100.0;
        let n = 100;
        let pos: Vec<Vec2> = (0..n).map(|i| Vec2::new(i as f64, 0.5)).collect();
        let inf = column_info(n, width);
        // Base blocks of one sample: 4000 blocks, so the plateau rule's
        // block (32 samples, 125 blocks) leaves a 6% noise on the error.
        let mut p = Profiles::new(grid(), width, 0.5, 1, search());
        let mut vel = vec![Vec2::new(0.0, 0.0); n];
        for t in 0..4000 {
            for v in vel.iter_mut() {
                *v = Vec2::new(draw(&mut r), 0.3 * gaussian(&mut r));
            }
            feed(&mut p, &inf, &pos, &vel, t);
        }
        let l = p.layer(0);
        (l.flatness, l.temperature_y)
    }

    #[test]
    fn gaussian_flatness_is_three() {
        let (f, ty) = layer_flatness(21, gaussian);
        eprintln!("Gaussian flatness {:.4} +- {:.4}", f.value, f.error);
        assert!((f.value - 3.0).abs() < 4.0 * f.error, "{f:?}");
        // 4e5 iid draws: the error of f is sqrt(24/n) = 0.00775; 25% is
        // four times the noise of the blocked estimate.
        assert!((f.error / 0.00775 - 1.0).abs() < 0.25, "{f:?}");
        assert!((ty.value - 0.09).abs() < 4.0 * ty.error);
    }

    #[test]
    fn laplace_flatness_is_six() {
        let (f, _) = layer_flatness(22, laplace);
        eprintln!("Laplace flatness {:.4} +- {:.4}", f.value, f.error);
        assert!((f.value - 6.0).abs() < 4.0 * f.error, "{f:?}");
    }

    #[test]
    fn overflow_counts_centres_above_the_cap() {
        let width = 4.0;
        let pos = [
            Vec2::new(0.0, 0.5),
            Vec2::new(1.0, 0.5),
            Vec2::new(2.0, 10.5),
            Vec2::new(3.0, 0.5),
        ];
        let vel = [Vec2::new(0.0, 0.0); 4];
        let inf = column_info(4, width);
        let g = LayerGrid {
            thickness: 1.0,
            cap: 10,
            periodic: false,
        };
        let mut p = Profiles::new(g, width, 0.5, 3, search());
        for t in 0..7 {
            feed(&mut p, &inf, &pos, &vel, t);
        }
        let mut est = BTreeMap::new();
        p.estimates(&mut est);
        assert_eq!(est["profile_overflow_fraction"].value, 0.25);
        assert_eq!(p.layers(), 1);
        assert!((p.layer(0).packing_fraction.value - 3.0 * PI / 16.0).abs() < 1e-14);
    }

    #[test]
    fn late_layers_are_backfilled_with_zeros() {
        let width = 2.0;
        let inf = column_info(1, width);
        let mut p = Profiles::new(grid(), width, 0.5, 2, search());
        let vel = [Vec2::new(1.0, 0.0)];
        for t in 0..8 {
            let y = if t < 4 { 0.5 } else { 5.5 };
            feed(&mut p, &inf, &[Vec2::new(0.0, y)], &vel, t);
        }
        assert_eq!(p.layers(), 6);
        let a0 = p.layer(0).packing_fraction.value;
        let a5 = p.layer(5).packing_fraction.value;
        assert!((a0 - PI / 16.0).abs() < 1e-15 && (a5 - PI / 16.0).abs() < 1e-15);
        assert_eq!(p.blocks[5].len(), 4);
    }
}

//! Surface height `h(x_i, t)` of the condensed layer, its spatio-temporal
//! pattern (paper Sec. III.G, Fig. 14) and, from the pattern, the dynamical
//! structure factor (see [`crate::structure_factor`]).
//!
//! The paper does not define `h`. Our reading (DESIGN.md sec. 2): per
//! column, the height where the column's area fraction, coming down from
//! above, first reaches half of the packing fraction of the bed. Per sample
//! the box is cut into `N_gx` columns of width `L_x / N_gx` (centres `x_i =
//! (L_x/N_gx)/2 + (i-1) L_x/N_gx` as in the paper) and layers of thickness
//! `layer` from the floor; each cell gets the exact area of every disk
//! inside it (circle-rectangle intersection, periodic in x), divided by the
//! cell area, and is then averaged over `smoothing` neighbouring columns.
//! With a threshold `theta = ratio * A_ref`, a column's surface is its
//! highest layer with `A >= theta`, interpolated linearly towards the layer
//! above it. The scan runs down from the top because the bed is loose near
//! the floor (region (i) of the paper, A rising from ~0.1 at the floor to
//! A_max over ~15 layers at Lambda = 100): a scan up from the floor stops
//! at the first loose cell inside the bed and read a 22-layer bed as 7.5 d
//! thick with an rms of 8 d. The horizontal average keeps single fliers
//! above the bed (one disk fills 0.785 of a `d x d` cell) from reading as
//! surface. A column with no layer reaching `theta` has `h = 0`; a surface
//! above the top of the grid reads as the top (`max_height`).
//!
//! The reference `A_ref` (option `reference`):
//! - `profile_max` (default): the maximum over layers of the horizontally
//!   averaged profile `A(y)`, accumulated over every sample so far
//!   (including the current one): the running `A_max` of the paper. One
//!   sample's profile, averaged over all columns, already estimates `A_max`
//!   well, so early samples are only slightly off the final reference.
//! - `column_max`: the column's own densest layer in that sample; needs no
//!   history but is noisy, since a cell of `d x d` holds a disk or two.
//! - `fixed`: `reference_fraction` (default 0.8, close to the `A_max` of the
//!   condensed phase), for comparing runs with one threshold.

use std::collections::BTreeMap;

use edisks_engine::{Snapshot, SystemInfo};
use serde::{Deserialize, Serialize};

use std::f64::consts::FRAC_PI_2;

use crate::current::SeriesMean;
use crate::layers::floor_i64;
use crate::structure_factor::{StructureFactor, StructureFactorSpec};
use crate::{Accumulator, Estimate, ObservablesError, Table};

/// Which packing fraction the surface threshold is a fraction of.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceReference {
    /// Running maximum of the horizontally averaged profile `A(y)`.
    #[default]
    ProfileMax,
    /// The column's own maximum in the sample.
    ColumnMax,
    /// `reference_fraction`.
    Fixed,
}

/// The `[observables.surface]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceSpec {
    /// Number of columns `N_gx`; default `round(L_x / d)` (width `d`).
    pub columns: Option<usize>,
    /// Layer thickness; default `d`.
    pub layer: Option<f64>,
    /// Top of the layer grid; default `max(3 N_h, 10) d`, `N_h = n d / L_x`.
    pub max_height: Option<f64>,
    /// Reference packing fraction of the threshold.
    pub reference: SurfaceReference,
    /// `A_ref` for `reference = "fixed"`.
    pub reference_fraction: f64,
    /// `theta = ratio * A_ref`. Default one half: our reading (the paper
    /// does not define h; DESIGN.md sec. 2).
    pub ratio: f64,
    /// Cells are averaged over this many neighbouring columns (odd, >= 1;
    /// 1: no averaging) before the threshold is applied.
    pub smoothing: usize,
    /// Use every `stride`-th sample of the grid.
    pub stride: u64,
    /// At most this many samples are stored in the pattern (the first ones);
    /// the mean and rms use every sample.
    pub max_samples: usize,
    /// The structure factor of the stored pattern.
    pub structure_factor: StructureFactorSpec,
    /// Other readings of `h` from the same cells, each with its own
    /// roughness and S(k, omega) peak (estimates `surface_<tag>_...`; no
    /// pattern table). Our readings, for comparing definitions of `h`,
    /// which the paper does not give.
    pub readings: Vec<SurfaceReading>,
}

/// One more reading of the surface height (`observables.surface.readings`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SurfaceReading {
    /// The highest layer reaching `ratio` of the reference after averaging
    /// over `smoothing` columns (as the main reading).
    Threshold {
        /// theta / A_ref, in (0, 1).
        ratio: f64,
        /// Columns averaged (odd, >= 1).
        smoothing: usize,
    },
    /// The height the column's disks would fill at the reference packing:
    /// `sum_j A(x_i, y_j) layer / A_ref` (a smooth column count).
    Count,
}

impl SurfaceReading {
    /// The tag in estimate names: `r0.3_s3`, `count`.
    pub fn tag(&self) -> String {
        match *self {
            SurfaceReading::Threshold { ratio, smoothing } => format!("r{ratio}_s{smoothing}"),
            SurfaceReading::Count => "count".into(),
        }
    }
}

impl Default for SurfaceSpec {
    fn default() -> Self {
        SurfaceSpec {
            columns: None,
            layer: None,
            max_height: None,
            reference: SurfaceReference::ProfileMax,
            reference_fraction: 0.8,
            ratio: 0.5,
            smoothing: 3,
            stride: 1,
            max_samples: 4096,
            structure_factor: StructureFactorSpec::default(),
            readings: Vec::new(),
        }
    }
}

impl SurfaceSpec {
    /// Checks ranges; keys are named `observables.surface.<key>`.
    pub fn validate(&self) -> Result<(), ObservablesError> {
        let key = |k: &str| format!("observables.surface.{k}");
        if self.columns == Some(0) {
            return Err(ObservablesError::out_of_range(key("columns"), 0, ">= 1"));
        }
        for (name, v) in [("layer", self.layer), ("max_height", self.max_height)] {
            if let Some(v) = v
                && (!v.is_finite() || v <= 0.0)
            {
                return Err(ObservablesError::out_of_range(
                    key(name),
                    v,
                    "finite and > 0",
                ));
            }
        }
        if !(self.reference_fraction > 0.0 && self.reference_fraction <= 1.0) {
            return Err(ObservablesError::out_of_range(
                key("reference_fraction"),
                self.reference_fraction,
                "in (0, 1]",
            ));
        }
        if !(self.ratio > 0.0 && self.ratio < 1.0) {
            return Err(ObservablesError::out_of_range(
                key("ratio"),
                self.ratio,
                "in (0, 1)",
            ));
        }
        if self.smoothing.is_multiple_of(2) {
            return Err(ObservablesError::out_of_range(
                key("smoothing"),
                self.smoothing,
                "an odd integer >= 1",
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
        for r in &self.readings {
            if let SurfaceReading::Threshold { ratio, smoothing } = *r {
                if !(ratio > 0.0 && ratio < 1.0) {
                    return Err(ObservablesError::out_of_range(
                        key("readings.ratio"),
                        ratio,
                        "in (0, 1)",
                    ));
                }
                if smoothing.is_multiple_of(2) {
                    return Err(ObservablesError::out_of_range(
                        key("readings.smoothing"),
                        smoothing,
                        "an odd integer >= 1",
                    ));
                }
            }
        }
        self.structure_factor.validate()
    }
}

/// One other reading's record: its pattern (for S(k, omega)) and series.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Extra {
    reading: SurfaceReading,
    heights: Vec<f64>,
    mean: SeriesMean,
    roughness2: SeriesMean,
}

/// The surface height on `N_gx` columns, sample by sample.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Surface {
    n_x: usize,
    n_layers: usize,
    width: f64,
    layer: f64,
    radius: f64,
    reference: SurfaceReference,
    reference_fraction: f64,
    ratio: f64,
    smoothing: usize,
    stride: u64,
    max_samples: usize,
    spectrum: StructureFactorSpec,
    /// Samples offered so far (for the stride).
    seen: u64,
    /// Samples used.
    used: u64,
    /// Sum over used samples of each layer's area fraction `A(y_j)`.
    profile_sum: Vec<f64>,
    /// Threshold of the last sample (reported).
    last_threshold: f64,
    times: Vec<f64>,
    /// `heights[n * n_x + i] = h(x_i, t_n)`.
    heights: Vec<f64>,
    mean: SeriesMean,
    roughness2: SeriesMean,
    /// The other readings (absent in states from before they existed).
    #[serde(default)]
    extra: Vec<Extra>,
    /// Per-sample work space: area fraction of each cell, column-major.
    #[serde(skip)]
    cells: Vec<f64>,
    /// Per-disk work space: quadrant areas at the corners of its cells.
    #[serde(skip)]
    corners: Vec<f64>,
    /// Per-sample work space: one column averaged over its neighbours.
    #[serde(skip)]
    smoothed: Vec<f64>,
    /// Per-sample work space: the heights of one sample.
    #[serde(skip)]
    row: Vec<f64>,
}

impl Surface {
    /// A surface accumulator for `spec` in the system `info`.
    pub fn new(spec: &SurfaceSpec, info: &SystemInfo) -> Self {
        let d = info.diameter;
        let n_x = spec
            .columns
            .unwrap_or_else(|| ((info.width / d).round() as usize).max(1));
        let layer = spec.layer.unwrap_or(d);
        let n_h = info.n as f64 * d / info.width;
        let max_height = spec.max_height.unwrap_or((3.0 * n_h).max(10.0) * d);
        let n_layers = ((max_height / layer).ceil() as usize).max(1);
        Surface {
            n_x,
            n_layers,
            width: info.width,
            layer,
            radius: 0.5 * d,
            reference: spec.reference,
            reference_fraction: spec.reference_fraction,
            ratio: spec.ratio,
            smoothing: spec.smoothing.min(n_x.saturating_sub(1) | 1),
            stride: spec.stride.max(1),
            max_samples: spec.max_samples,
            spectrum: spec.structure_factor.clone(),
            seen: 0,
            used: 0,
            profile_sum: vec![0.0; n_layers],
            last_threshold: 0.0,
            times: Vec::new(),
            heights: Vec::new(),
            mean: SeriesMean::new(),
            roughness2: SeriesMean::new(),
            extra: spec
                .readings
                .iter()
                .map(|&reading| Extra {
                    reading: match reading {
                        SurfaceReading::Threshold { ratio, smoothing } => {
                            SurfaceReading::Threshold {
                                ratio,
                                smoothing: smoothing.min(n_x.saturating_sub(1) | 1),
                            }
                        }
                        SurfaceReading::Count => SurfaceReading::Count,
                    },
                    heights: Vec::new(),
                    mean: SeriesMean::new(),
                    roughness2: SeriesMean::new(),
                })
                .collect(),
            cells: Vec::new(),
            corners: Vec::new(),
            smoothed: Vec::new(),
            row: Vec::new(),
        }
    }

    /// Number of columns `N_gx`.
    pub fn columns(&self) -> usize {
        self.n_x
    }

    /// Column centre `x_i` (0-based `i`).
    pub fn x(&self, i: usize) -> f64 {
        (i as f64 + 0.5) * self.width / self.n_x as f64
    }

    /// Times of the stored pattern.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The stored pattern, `heights()[n * columns() + i] = h(x_i, t_n)`.
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// `S(k, omega)` of the stored pattern (`None` if disabled or fewer than
    /// two samples are stored). The sample spacing is taken as uniform:
    /// `(t_last - t_first) / (n_t - 1)`.
    pub fn structure_factor(&self) -> Option<StructureFactor> {
        if !self.spectrum.enabled {
            return None;
        }
        StructureFactor::of_record(
            &self.spectrum,
            &self.times,
            &self.heights,
            self.n_x,
            self.width,
        )
    }

    /// Deposits the exact area of every disk into the cells.
    fn fill_cells(&mut self, snapshot: &Snapshot<'_>) {
        let (n_x, n_layers) = (self.n_x, self.n_layers);
        self.cells.clear();
        self.cells.resize(n_x * n_layers, 0.0);
        let cw = self.width / n_x as f64;
        let lh = self.layer;
        let r = self.radius;
        let top = n_layers as f64 * lh;
        let mut corners = std::mem::take(&mut self.corners);
        let mut chords: Vec<(f64, f64, f64)> = Vec::with_capacity(4);
        for p in snapshot.positions {
            if p.y - r >= top || p.y + r <= 0.0 {
                continue;
            }
            // `floor_i64` is `floor() as i64` without the library call
            // (x86-64 before SSE4.1 has no rounding instruction).
            let i0 = floor_i64((p.x - r) / cw);
            let i1 = floor_i64((p.x + r) / cw);
            let j0 = floor_i64((p.y - r) / lh).max(0) as usize;
            let j1 = (floor_i64((p.y + r) / lh).max(0) as usize).min(n_layers - 1);
            // Quadrant areas at the cell corners (relative to the centre),
            // each shared by up to four cells: (ni + 1) (nj + 1) evaluations
            // instead of 4 ni nj, from one chord primitive per grid line.
            let (ni, nj) = ((i1 - i0 + 1) as usize, j1 - j0 + 1);
            chords.clear();
            for b in 0..=nj {
                let v = (j0 + b) as f64 * lh - p.y;
                let (w, pw) = chord_at_height(v, r);
                chords.push((v, w, pw));
            }
            corners.clear();
            for a in 0..=ni {
                let u = (i0 + a as i64) as f64 * cw - p.x;
                let pu = if u > -r {
                    chord_primitive(u.min(r), r)
                } else {
                    0.0
                };
                for &(v, w, pw) in chords.iter() {
                    corners.push(quadrant_area_from(u, pu, v, w, pw, r));
                }
            }
            let f = |a: usize, b: usize| corners[a * (nj + 1) + b];
            for a in 0..ni {
                // The column index wraps (periodic in x).
                let col = (i0 + a as i64).rem_euclid(n_x as i64) as usize;
                for b in 0..nj {
                    let area = f(a + 1, b + 1) - f(a, b + 1) - f(a + 1, b) + f(a, b);
                    self.cells[col * n_layers + j0 + b] += area;
                }
            }
        }
        self.corners = corners;
        let inv = 1.0 / (cw * lh);
        for c in &mut self.cells {
            *c *= inv;
        }
    }
}

impl Surface {
    /// One sample's heights for threshold `ratio` of the reference after
    /// averaging the cells over `smoothing` columns, into `row`; returns
    /// the last column's threshold.
    fn threshold_row(
        &mut self,
        ratio: f64,
        smoothing: usize,
        reference: Reference,
        row: &mut Vec<f64>,
    ) -> f64 {
        let (n_x, n_layers) = (self.n_x, self.n_layers);
        row.clear();
        let mut theta = 0.0;
        let half = (smoothing / 2) as i64;
        let inv_w = 1.0 / smoothing as f64;
        self.smoothed.resize(n_layers, 0.0);
        for i in 0..n_x {
            self.smoothed.fill(0.0);
            for k in -half..=half {
                let c = (i as i64 + k).rem_euclid(n_x as i64) as usize;
                let col = &self.cells[c * n_layers..(c + 1) * n_layers];
                for (s, &a) in self.smoothed.iter_mut().zip(col) {
                    *s += a * inv_w;
                }
            }
            let col = &self.smoothed;
            theta = ratio
                * match reference.kind {
                    SurfaceReference::ProfileMax => reference.profile_max,
                    SurfaceReference::ColumnMax => col.iter().fold(0.0_f64, |a, &b| a.max(b)),
                    SurfaceReference::Fixed => reference.fixed,
                };
            row.push(column_height(col, theta, self.layer));
        }
        theta
    }

    /// One sample's smooth column counts as heights: the column's disk
    /// area per unit width over the running A_max.
    fn count_row(&self, profile_max: f64, row: &mut Vec<f64>) {
        let n_layers = self.n_layers;
        row.clear();
        row.extend((0..self.n_x).map(|i| {
            let col = &self.cells[i * n_layers..(i + 1) * n_layers];
            let area: f64 = col.iter().sum::<f64>() * self.layer;
            if profile_max > 0.0 {
                area / profile_max
            } else {
                0.0
            }
        }));
    }
}

/// What a threshold is a fraction of, for one sample.
#[derive(Clone, Copy, Debug)]
struct Reference {
    kind: SurfaceReference,
    fixed: f64,
    profile_max: f64,
}

/// The root of a mean square, its error by the delta method.
fn rms_of(w2: Estimate) -> Estimate {
    let rms = w2.value.max(0.0).sqrt();
    Estimate {
        value: rms,
        error: if rms > 0.0 {
            w2.error / (2.0 * rms)
        } else {
            f64::NAN
        },
    }
}

/// The mean over columns of `row` and the mean square of its deviations.
fn mean_and_roughness2(row: &[f64]) -> (f64, f64) {
    let n = row.len() as f64;
    let mean = row.iter().sum::<f64>() / n;
    let w2 = row.iter().map(|h| (h - mean) * (h - mean)).sum::<f64>() / n;
    (mean, w2)
}

/// `int_0^x sqrt(r^2 - X^2) dX` for `|x| <= r`.
fn chord_primitive(x: f64, r: f64) -> f64 {
    // On or past the rim (the right edge of most disks' last column): the
    // formula's sqrt is 0 and asin(+-1) = +-pi/2 exactly, so skip the call.
    if x >= r {
        return 0.5 * (r * r * FRAC_PI_2);
    }
    if x <= -r {
        return 0.5 * (r * r * -FRAC_PI_2);
    }
    let c = (r * r - x * x).max(0.0).sqrt();
    0.5 * (x * c + r * r * (x / r).clamp(-1.0, 1.0).asin())
}

/// Area of the part of the disk of radius `r` centred at the origin with
/// `X <= u` and `Y <= v`. A rectangle's area follows by inclusion-exclusion.
#[cfg(test)]
fn quadrant_area(u: f64, v: f64, r: f64) -> f64 {
    let (w, pw) = chord_at_height(v, r);
    quadrant_area_from(u, chord_primitive(u.min(r), r), v, w, pw, r)
}

/// For a height `v`, the half-width `w = sqrt(r^2 - v^2)` of the chord
/// there and `p(w)` (0 when |v| >= r, where no chord is cut).
fn chord_at_height(v: f64, r: f64) -> (f64, f64) {
    if v.abs() >= r {
        return (0.0, 0.0);
    }
    let w = (r * r - v * v).sqrt();
    (w, chord_primitive(w, r))
}

/// [`quadrant_area`] from precomputed `pu = p(min(u, r))` and the chord at
/// `v` ([`chord_at_height`]), where `p` is [`chord_primitive`]: a disk cut
/// by a grid needs `p` once per grid line, not four times per cell corner.
/// `p` is odd, so `p(-w) = -pw`, and `p(-r) = -pi r^2 / 4`.
fn quadrant_area_from(u: f64, pu: f64, v: f64, w: f64, pw: f64, r: f64) -> f64 {
    if u <= -r || v <= -r {
        return 0.0;
    }
    let u = u.min(r);
    let p_minus_r = -0.25 * std::f64::consts::PI * r * r;
    if v >= r {
        // Every chord lies wholly below v.
        return 2.0 * (pu - p_minus_r);
    }
    // For |X| > w the chord's half-length is below |v|: wholly below v if
    // v >= 0, wholly above if v < 0. For |X| <= w it is cut at v.
    let mut area = 0.0;
    if v >= 0.0 {
        let left = if u <= -w { pu } else { -pw };
        area += 2.0 * (left - p_minus_r);
        if u > w {
            area += 2.0 * (pu - pw);
        }
    }
    if u > -w {
        let (b, pb) = if u <= w { (u, pu) } else { (w, pw) };
        area += v * (b + w) + pb + pw;
    }
    area
}

impl Accumulator for Surface {
    fn sample(&mut self, snapshot: &Snapshot<'_>) {
        let take = self.seen.is_multiple_of(self.stride);
        self.seen += 1;
        if !take {
            return;
        }
        self.fill_cells(snapshot);
        let (n_x, n_layers) = (self.n_x, self.n_layers);
        self.used += 1;
        for j in 0..n_layers {
            let layer_sum: f64 = (0..n_x).map(|i| self.cells[i * n_layers + j]).sum();
            self.profile_sum[j] += layer_sum / n_x as f64;
        }
        let profile_max =
            self.profile_sum.iter().fold(0.0_f64, |a, &b| a.max(b)) / self.used as f64;
        let reference = Reference {
            kind: self.reference,
            fixed: self.reference_fraction,
            profile_max,
        };
        let mut row = std::mem::take(&mut self.row);
        let theta = self.threshold_row(self.ratio, self.smoothing, reference, &mut row);
        self.last_threshold = theta;
        let (mean, w2) = mean_and_roughness2(&row);
        self.mean.push(mean);
        self.roughness2.push(w2);
        let store = self.times.len() < self.max_samples;
        if store {
            self.times.push(snapshot.time);
            self.heights.extend_from_slice(&row);
        }
        for k in 0..self.extra.len() {
            match self.extra[k].reading {
                SurfaceReading::Threshold { ratio, smoothing } => {
                    self.threshold_row(ratio, smoothing, reference, &mut row);
                }
                SurfaceReading::Count => self.count_row(profile_max, &mut row),
            }
            let (mean, w2) = mean_and_roughness2(&row);
            let e = &mut self.extra[k];
            e.mean.push(mean);
            e.roughness2.push(w2);
            if store {
                e.heights.extend_from_slice(&row);
            }
        }
        self.row = row;
    }

    /// `surface_height_mean` (mean over columns and samples),
    /// `surface_height_rms` (root mean square of `h - mean_x h` over columns,
    /// averaged over samples: the roughness), `surface_threshold` (`theta`
    /// of the last sample; with `column_max`, of its last column), and from
    /// the stored pattern `sk_omega_peak_k`, `sk_omega_peak_omega`,
    /// `sk_omega_peak_s` and `sk_omega_peak_direction` (+1 towards +x). With
    /// one segment the errors are NaN (the resolution is the grid `2 pi /
    /// L_x`, `2 pi / T`); with several, those of [`crate::structure_factor`].
    fn estimates(&self, out: &mut BTreeMap<String, Estimate>) {
        out.insert("surface_height_mean".into(), self.mean.estimate());
        out.insert(
            "surface_height_rms".into(),
            rms_of(self.roughness2.estimate()),
        );
        out.insert(
            "surface_threshold".into(),
            Estimate {
                value: self.last_threshold,
                error: f64::NAN,
            },
        );
        if let Some(peak) = self.structure_factor().and_then(|s| s.peak()) {
            for (name, value, error) in [
                ("sk_omega_peak_k", peak.k, peak.k_err),
                ("sk_omega_peak_omega", peak.omega, peak.omega_err),
                ("sk_omega_peak_s", peak.s, peak.s_err),
                ("sk_omega_peak_direction", peak.direction, f64::NAN),
            ] {
                out.insert(name.into(), Estimate { value, error });
            }
        }
        // The other readings: surface_<tag>_height_mean, _height_rms,
        // _sk_omega_peak_k and _sk_omega_peak_omega.
        for e in &self.extra {
            let tag = e.reading.tag();
            out.insert(format!("surface_{tag}_height_mean"), e.mean.estimate());
            out.insert(
                format!("surface_{tag}_height_rms"),
                rms_of(e.roughness2.estimate()),
            );
            let sf = self.spectrum.enabled.then(|| {
                StructureFactor::of_record(
                    &self.spectrum,
                    &self.times,
                    &e.heights,
                    self.n_x,
                    self.width,
                )
            });
            if let Some(peak) = sf.flatten().and_then(|s| s.peak()) {
                out.insert(
                    format!("surface_{tag}_sk_omega_peak_k"),
                    Estimate {
                        value: peak.k,
                        error: peak.k_err,
                    },
                );
                out.insert(
                    format!("surface_{tag}_sk_omega_peak_omega"),
                    Estimate {
                        value: peak.omega,
                        error: peak.omega_err,
                    },
                );
            }
        }
    }

    /// `surface_pattern.csv` (long format: `time, x, h`) and
    /// `structure_factor.csv`.
    fn tables(&self, out: &mut Vec<Table>) {
        let mut rows = Vec::with_capacity(self.heights.len());
        for (n, &t) in self.times.iter().enumerate() {
            for i in 0..self.n_x {
                rows.push(vec![t, self.x(i), self.heights[n * self.n_x + i]]);
            }
        }
        out.push(Table {
            name: "surface_pattern.csv".to_string(),
            columns: ["time", "x", "h"].map(String::from).to_vec(),
            rows,
        });
        if let Some(s) = self.structure_factor() {
            out.push(s.table());
        }
    }
}

/// The surface of one column of area fractions `col` (layers of thickness
/// `layer` from the floor) for threshold `theta`: the highest layer at or
/// above `theta`, interpolated between its centre and the centre above.
fn column_height(col: &[f64], theta: f64, layer: f64) -> f64 {
    let Some(j) = col.iter().rposition(|&a| a > 0.0 && a >= theta) else {
        return 0.0;
    };
    match col.get(j + 1) {
        Some(&below) => {
            let above = col[j];
            (j as f64 + 0.5 + (above - theta) / (above - below)) * layer
        }
        None => col.len() as f64 * layer,
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use edisks_geometry::Vec2;

    fn rect_area(x0: f64, x1: f64, y0: f64, y1: f64, r: f64) -> f64 {
        quadrant_area(x1, y1, r) - quadrant_area(x0, y1, r) - quadrant_area(x1, y0, r)
            + quadrant_area(x0, y0, r)
    }

    /// `chord_primitive` as first written, without the rim shortcuts.
    fn chord_primitive_formula(x: f64, r: f64) -> f64 {
        let c = (r * r - x * x).max(0.0).sqrt();
        0.5 * (x * c + r * r * (x / r).clamp(-1.0, 1.0).asin())
    }

    proptest::proptest! {
        /// The rim shortcuts give the formula's bits, on the rim, one ulp
        /// either side of it, past it and anywhere inside.
        #[test]
        fn chord_primitive_shortcuts_equal_the_formula_bit_for_bit(
            r in 0.05f64..3.0,
            t in -1.5f64..1.5,
        ) {
            let mut xs = vec![t * r];
            for e in [r, -r] {
                xs.extend([e, f64::from_bits(e.to_bits() - 1), f64::from_bits(e.to_bits() + 1)]);
            }
            for x in xs {
                let (new, old) = (chord_primitive(x, r), chord_primitive_formula(x, r));
                proptest::prop_assert_eq!(new.to_bits(), old.to_bits(), "x {} r {}", x, r);
            }
        }

        /// The floor without the library call is the library's floor.
        #[test]
        fn floor_i64_is_the_floor(x in -1e6f64..1e6, k in -3i64..3) {
            for y in [x, k as f64, k as f64 - 1e-300, f64::from_bits((k as f64).to_bits() + 1)] {
                proptest::prop_assert_eq!(floor_i64(y), y.floor() as i64, "{}", y);
                proptest::prop_assert_eq!(floor_i64(y).max(0) as usize, y.floor().max(0.0) as usize);
                proptest::prop_assert_eq!(floor_i64(y).max(0) as usize, y.floor() as usize);
            }
        }
    }

    #[test]
    fn disk_area_sums_over_cells() {
        let r = 0.5;
        // A disk at an odd offset, cut by a fine grid: the pieces add up.
        let (cx, cy) = (0.137, -0.291);
        let mut total = 0.0;
        let h = 0.23;
        for i in -5..5 {
            for j in -5..5 {
                let (xa, ya) = (i as f64 * h - cx, j as f64 * h - cy);
                total += rect_area(xa, xa + h, ya, ya + h, r);
            }
        }
        assert!((total - PI * r * r).abs() < 1e-12, "{total}");
        // Half and quarter disks.
        assert!((rect_area(0.0, 1.0, -1.0, 1.0, r) - PI * r * r / 2.0).abs() < 1e-14);
        assert!((rect_area(0.0, 1.0, 0.0, 1.0, r) - PI * r * r / 4.0).abs() < 1e-14);
        assert!((rect_area(-1.0, 0.0, -1.0, 0.0, r) - PI * r * r / 4.0).abs() < 1e-14);
        // A strip of half-width 0.25 through the centre: 2 (p(.25) - p(-.25)).
        let strip = 2.0 * (chord_primitive(0.25, r) - chord_primitive(-0.25, r));
        assert!((rect_area(-0.25, 0.25, -1.0, 1.0, r) - strip).abs() < 1e-14);
        assert!((rect_area(-1.0, 1.0, -0.25, 0.25, r) - strip).abs() < 1e-14);
    }

    /// The direct form (four chord primitives per corner), as a reference.
    fn quadrant_area_direct(u: f64, v: f64, r: f64) -> f64 {
        if u <= -r || v <= -r {
            return 0.0;
        }
        let u = u.min(r);
        let p = |x: f64| chord_primitive(x, r);
        if v >= r {
            return 2.0 * (p(u) - p(-r));
        }
        let w = (r * r - v * v).max(0.0).sqrt();
        let mut area = 0.0;
        if v >= 0.0 {
            area += 2.0 * (p(u.min(-w)) - p(-r));
            if u > w {
                area += 2.0 * (p(u) - p(w));
            }
        }
        if u > -w {
            let b = u.min(w);
            area += v * (b + w) + p(b) - p(-w);
        }
        area
    }

    #[test]
    fn precomputed_primitives_give_the_direct_quadrant_area() {
        use crate::testutil::{rng, uniform_open};
        let mut g = rng(11);
        for _ in 0..100_000 {
            let (u, v) = (
                1.4 * uniform_open(&mut g) - 0.7,
                1.4 * uniform_open(&mut g) - 0.7,
            );
            let (a, b) = (quadrant_area(u, v, 0.5), quadrant_area_direct(u, v, 0.5));
            assert!((a - b).abs() < 1e-15, "({u}, {v}): {a} vs {b}");
        }
        for (u, v) in [
            (0.5, 0.5),
            (-0.5, 0.2),
            (0.2, -0.5),
            (0.0, 0.0),
            (0.5, -0.1),
        ] {
            assert!((quadrant_area(u, v, 0.5) - quadrant_area_direct(u, v, 0.5)).abs() < 1e-15);
        }
    }

    #[test]
    fn shared_corner_areas_equal_the_per_cell_areas() {
        // fill_cells evaluates quadrant areas once per cell corner; the
        // reference cuts every disk by every cell on its own (cells of
        // 0.7 x 0.45, so a disk spans up to 3 x 4 cells, some across x = 0).
        use crate::testutil::{rng, uniform_open};
        let info = crate::testutil::column_info(60, 14.0);
        let spec = SurfaceSpec {
            columns: Some(20),
            layer: Some(0.45),
            max_height: Some(9.0),
            ..SurfaceSpec::default()
        };
        let mut surf = Surface::new(&spec, &info);
        let mut g = rng(5);
        let pos: Vec<Vec2> = (0..info.n)
            .map(|_| {
                Vec2::new(
                    14.0 * uniform_open(&mut g),
                    0.5 + 7.0 * uniform_open(&mut g),
                )
            })
            .collect();
        let vel = vec![Vec2::zeros(); info.n];
        let images = vec![0; info.n];
        surf.fill_cells(&Snapshot {
            time: 0.0,
            index: 0,
            positions: &pos,
            velocities: &vel,
            images: &images,
            info: &info,
        });
        let (cw, lh) = (0.7, 0.45);
        let mut total = 0.0;
        for i in 0..20 {
            for j in 0..20 {
                let mut expect = 0.0;
                for p in &pos {
                    for shift in [-14.0, 0.0, 14.0] {
                        let xa = i as f64 * cw - (p.x + shift);
                        let ya = j as f64 * lh - p.y;
                        let q = |x, y| quadrant_area_direct(x, y, 0.5);
                        expect += q(xa + cw, ya + lh) - q(xa, ya + lh) - q(xa + cw, ya) + q(xa, ya);
                    }
                }
                let got = surf.cells[i * 20 + j] * cw * lh;
                assert!(
                    (got - expect).abs() < 1e-12,
                    "cell ({i}, {j}): {got} vs {expect}"
                );
                total += got;
            }
        }
        assert!((total - info.n as f64 * PI / 4.0).abs() < 1e-10, "{total}");
    }

    #[test]
    fn column_height_interpolates() {
        assert_eq!(column_height(&[0.1, 0.2, 0.1], 0.4, 1.0), 0.0);
        // Dilute cushion, bed of three layers at 0.8, then empty.
        let h = column_height(&[0.2, 0.8, 0.8, 0.8, 0.0, 0.0], 0.4, 1.0);
        assert!((h - 4.0).abs() < 1e-12, "{h}");
        assert_eq!(column_height(&[0.9, 0.9], 0.4, 2.0), 4.0);
    }

    #[test]
    fn loose_cell_inside_the_bed_is_not_the_surface() {
        // Regression: the scan up from the floor stopped at the first loose
        // cell inside the bed (here layer 2), reading a 6-layer bed as 2.5.
        let h = column_height(&[0.2, 0.8, 0.3, 0.8, 0.8, 0.8, 0.0, 0.0], 0.4, 1.0);
        assert!((h - 6.0).abs() < 1e-12, "{h}");
    }
}

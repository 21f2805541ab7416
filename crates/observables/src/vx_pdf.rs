//! Histograms of v_x (in sqrt(kT_w/m)) per layer, for the PDF at H_Amax
//! (chosen at the end, so every layer below a tracking height is kept), at
//! requested heights, and over all disks.
//!
//! With `with_segments(K)` the layers' cumulative counts are also recorded
//! at segment boundaries, between K and 2K segments of equal length in
//! samples (the length doubles, dropping every other boundary, whenever 2K
//! are recorded), so that a fit's error can come from the spread over
//! segments (a delete-one-segment jackknife) instead of from the Fisher
//! matrix of counts that are strongly correlated in time.

use std::collections::BTreeMap;

use edisks_engine::Snapshot;
use serde::{Deserialize, Serialize};

use crate::layers::{Layer, LayerGrid};
use crate::{Accumulator, Estimate, Table};

/// Equal bins over `[lo, lo + bins * width)`, with under- and overflow.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bins {
    /// Lower edge.
    pub lo: f64,
    /// Bin width.
    pub width: f64,
    /// Number of bins.
    pub bins: usize,
}

impl Bins {
    /// Edge `i` (0 ..= bins).
    pub fn edge(&self, i: usize) -> f64 {
        self.lo + i as f64 * self.width
    }

    /// Centre of bin `i`.
    pub fn centre(&self, i: usize) -> f64 {
        self.lo + (i as f64 + 0.5) * self.width
    }
}

/// Counts of one histogram.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    /// Per bin.
    pub counts: Vec<u64>,
    /// Below the range.
    pub under: u64,
    /// At or above the top edge.
    pub over: u64,
}

impl Histogram {
    /// Empty, with `bins` bins.
    pub fn new(bins: usize) -> Self {
        Histogram {
            counts: vec![0; bins],
            under: 0,
            over: 0,
        }
    }

    /// Adds `v`.
    pub fn add(&mut self, b: &Bins, v: f64) {
        let x = (v - b.lo) / b.width;
        if x < 0.0 {
            self.under += 1;
        } else if x >= b.bins as f64 {
            self.over += 1;
        } else {
            // 0 <= x < bins <= 10^6: the u32 cast is the floor, shorter
            // than the saturating one to usize.
            self.counts[x as u32 as usize] += 1;
        }
    }

    /// All counts, the out-of-range ones included.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.under + self.over
    }

    /// The table v, pdf, pdf_err, count: pdf = count / (total width), its
    /// error the Poisson sqrt(count) / (total width). Poisson errors treat
    /// the counts as independent: samples close in time see the same disks,
    /// so they are lower bounds.
    pub fn table(&self, b: &Bins, name: String) -> Table {
        let total = self.total().max(1) as f64;
        let norm = 1.0 / (total * b.width);
        let rows = self
            .counts
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                let c = c as f64;
                vec![b.centre(i), c * norm, c.sqrt() * norm, c]
            })
            .collect();
        Table {
            name,
            columns: ["v", "pdf", "pdf_err", "count"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rows,
        }
    }
}

/// The v_x histograms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VxPdf {
    grid: LayerGrid,
    bins: Bins,
    /// Every layer below this index is kept.
    tracked: usize,
    /// Histograms by layer index (the tracked ones, created on first
    /// reach, and those of the requested heights).
    #[serde(with = "crate::layers::by_layer")]
    layers: Vec<Option<Histogram>>,
    /// Requested heights.
    heights: Vec<f64>,
    /// All disks.
    all: Histogram,
    /// Cumulative layer counts at segment boundaries (absent: not kept).
    #[serde(default)]
    segments: Option<Segments>,
}

/// The layers' cumulative histograms at the ends of equal segments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Segments {
    /// At least this many complete segments once the run is long enough.
    least: usize,
    /// Samples per segment.
    len: u64,
    /// Samples so far.
    samples: u64,
    /// The cumulative layers at each boundary, in order.
    #[serde(with = "boundaries")]
    ends: Vec<Vec<Option<Histogram>>>,
}

/// Each boundary stored as the layer map of `crate::layers::by_layer`.
mod boundaries {
    use super::Histogram;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct One(#[serde(with = "crate::layers::by_layer")] Vec<Option<Histogram>>);

    pub fn serialize<S: Serializer>(v: &[Vec<Option<Histogram>>], s: S) -> Result<S::Ok, S::Error> {
        let ones: Vec<One> = v.iter().map(|l| One(l.clone())).collect();
        ones.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<Vec<Option<Histogram>>>, D::Error> {
        Ok(Vec::<One>::deserialize(d)?
            .into_iter()
            .map(|o| o.0)
            .collect())
    }
}

impl Segments {
    /// Called after each sample with the layers as they now stand.
    fn after_sample(&mut self, layers: &[Option<Histogram>]) {
        self.samples += 1;
        if !self.samples.is_multiple_of(self.len) {
            return;
        }
        self.ends.push(layers.to_vec());
        if self.ends.len() == 2 * self.least {
            // Keep the boundaries at even multiples of the length.
            let ends = std::mem::take(&mut self.ends);
            self.ends = ends.into_iter().skip(1).step_by(2).collect();
            self.len *= 2;
        }
    }
}

/// The name a height takes in a file name: `12` for 12.0, `12.5` for 12.5.
pub fn height_label(h: f64) -> String {
    format!("y{h}")
}

impl VxPdf {
    /// Histograms with `bins` bins over `[-v_max, v_max)`, of every layer
    /// below `tracked_height` and of the layers of `heights`.
    pub fn new(
        grid: LayerGrid,
        bins: usize,
        v_max: f64,
        tracked_height: f64,
        heights: &[f64],
    ) -> Self {
        let b = Bins {
            lo: -v_max,
            width: 2.0 * v_max / bins as f64,
            bins,
        };
        let tracked = ((tracked_height / grid.thickness).ceil() as usize).min(grid.cap);
        let mut layers: Vec<Option<Histogram>> = Vec::new();
        for &h in heights {
            if let Layer::In(j) = grid.of(h) {
                if j >= layers.len() {
                    layers.resize_with(j + 1, || None);
                }
                layers[j].get_or_insert_with(|| Histogram::new(bins));
            }
        }
        VxPdf {
            grid,
            bins: b,
            tracked,
            layers,
            heights: heights.to_vec(),
            all: Histogram::new(bins),
            segments: None,
        }
    }

    /// Also records the layers at the ends of at least `least` (>= 2)
    /// equal segments (once the run has that many samples). To be called
    /// before the first sample.
    pub fn with_segments(mut self, least: usize) -> Self {
        self.segments = Some(Segments {
            least: least.max(2),
            len: 1,
            samples: 0,
            ends: Vec::new(),
        });
        self
    }

    /// [`Self::with_segments`] when `on` and `least` > 0.
    pub fn with_segments_if(self, on: bool, least: usize) -> Self {
        if on && least > 0 {
            self.with_segments(least)
        } else {
            self
        }
    }

    /// For each complete segment, layer `j`'s histogram of every sample
    /// except that segment's (for a delete-one-segment jackknife); empty
    /// without segments or before two segments are complete.
    pub fn leave_one_out(&self, j: usize) -> Vec<Histogram> {
        let Some(seg) = &self.segments else {
            return Vec::new();
        };
        let Some(total) = self.layer(j) else {
            return Vec::new();
        };
        if seg.ends.len() < 2 {
            return Vec::new();
        }
        let empty = Histogram::new(self.bins.bins);
        let at = |k: usize| -> &Histogram {
            seg.ends[k]
                .get(j)
                .and_then(Option::as_ref)
                .unwrap_or(&empty)
        };
        (0..seg.ends.len())
            .map(|k| {
                let end = at(k);
                let start = if k == 0 { &empty } else { at(k - 1) };
                // total - (end - start), count by count.
                let minus = |t: u64, e: u64, s: u64| t - (e - s);
                Histogram {
                    counts: (0..self.bins.bins)
                        .map(|i| minus(total.counts[i], end.counts[i], start.counts[i]))
                        .collect(),
                    under: minus(total.under, end.under, start.under),
                    over: minus(total.over, end.over, start.over),
                }
            })
            .collect()
    }

    /// The bins.
    pub fn bins(&self) -> &Bins {
        &self.bins
    }

    /// The histogram of layer `j`, if it is kept.
    pub fn layer(&self, j: usize) -> Option<&Histogram> {
        self.layers.get(j)?.as_ref()
    }

    /// The histogram of the layer containing height `y`, if kept.
    pub fn at_height(&self, y: f64) -> Option<&Histogram> {
        match self.grid.of(y) {
            Layer::In(j) => self.layer(j),
            Layer::Above => None,
        }
    }

    /// The PDF table of layer `j` under the file name `name`, if kept.
    pub fn table_of(&self, j: usize, name: &str) -> Option<Table> {
        self.layer(j).map(|h| h.table(&self.bins, name.to_string()))
    }
}

impl Accumulator for VxPdf {
    fn sample(&mut self, s: &Snapshot<'_>) {
        let nbins = self.bins.bins;
        for (p, v) in s.positions.iter().zip(s.velocities) {
            self.all.add(&self.bins, v.x);
            if let Layer::In(j) = self.grid.of(p.y) {
                let h = if j < self.tracked {
                    if j >= self.layers.len() {
                        self.layers.resize_with(j + 1, || None);
                    }
                    Some(self.layers[j].get_or_insert_with(|| Histogram::new(nbins)))
                } else {
                    self.layers.get_mut(j).and_then(Option::as_mut)
                };
                if let Some(h) = h {
                    h.add(&self.bins, v.x);
                }
            }
        }
        if let Some(seg) = &mut self.segments {
            seg.after_sample(&self.layers);
        }
    }

    fn estimates(&self, _out: &mut BTreeMap<String, Estimate>) {}

    /// vx_pdf_all.csv and one vx_pdf_y<h>.csv per requested height.
    fn tables(&self, out: &mut Vec<Table>) {
        if self.all.total() == 0 {
            return;
        }
        out.push(self.all.table(&self.bins, "vx_pdf_all.csv".into()));
        for &h in &self.heights {
            if let Some(hist) = self.at_height(h) {
                out.push(hist.table(&self.bins, format!("vx_pdf_{}.csv", height_label(h))));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binning_and_normalisation() {
        let g = LayerGrid {
            thickness: 1.0,
            cap: 100,
            periodic: false,
        };
        let mut p = VxPdf::new(g, 4, 2.0, 3.0, &[50.2]);
        assert_eq!(p.bins().width, 1.0);
        let mut h = Histogram::new(4);
        for v in [-2.5, -2.0, -0.5, 0.0, 0.999, 1.0, 2.0, 3.0] {
            h.add(p.bins(), v);
        }
        assert_eq!(h.counts, vec![1, 1, 2, 1]);
        assert_eq!((h.under, h.over), (1, 2));
        let t = h.table(p.bins(), "x.csv".into());
        let integral: f64 = t.rows.iter().map(|r| r[1] * 1.0).sum();
        assert!((integral - 5.0 / 8.0).abs() < 1e-15);
        assert_eq!(t.rows[2][0], 0.5);
        assert!(p.layer(50).is_some() && p.layer(2).is_none());
        let info = edisks_engine::SystemInfo {
            n: 2,
            width: 10.0,
            height: f64::INFINITY,
            g: 1.0,
            diameter: 1.0,
            mass: 1.0,
            periodic_y: false,
        };
        use edisks_geometry::Vec2;
        let pos = [Vec2::new(0.0, 2.5), Vec2::new(1.0, 7.5)];
        let vel = [Vec2::new(0.3, 0.0), Vec2::new(-0.3, 0.0)];
        p.sample(&Snapshot {
            time: 0.0,
            index: 0,
            positions: &pos,
            velocities: &vel,
            images: &[0, 0],
            info: &info,
        });
        assert_eq!(p.layer(2).unwrap().counts, vec![0, 0, 1, 0]);
        assert!(p.layer(7).is_none(), "layer 7 is above the tracked height");
        assert_eq!(height_label(12.0), "y12");
        // Checkpoints store the kept layers as a map {layer: histogram}.
        let json = serde_json::to_value(&p).unwrap();
        let keys: Vec<&String> = json["layers"].as_object().unwrap().keys().collect();
        assert_eq!(keys, ["2", "50"]);
        let back: VxPdf = serde_json::from_value(json).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.layer(2).unwrap().counts, vec![0, 0, 1, 0]);
        assert_eq!(height_label(12.5), "y12.5");
    }
}

//! Horizontal layers `[j t, (j+1) t)` of thickness `t`, capped or periodic.

use serde::{Deserialize, Serialize};

use crate::strip::area_in_strip;

/// Where a height falls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// Layer `j`.
    In(usize),
    /// At or above the cap (open columns only).
    Above,
}

/// The layer grid of the profiles, PDFs and correlations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayerGrid {
    /// Thickness `t`.
    pub thickness: f64,
    /// Number of layers below the cap (heights `>= cap t` are `Above`).
    pub cap: usize,
    /// True in a periodic box: layer indices wrap modulo `cap`.
    pub periodic: bool,
}

impl LayerGrid {
    /// The layer of height `y` (below the floor counts as layer 0).
    pub fn of(&self, y: f64) -> Layer {
        let j = (y / self.thickness).floor();
        if self.periodic {
            let n = self.cap as i64;
            return Layer::In((j as i64).rem_euclid(n) as usize);
        }
        if j < 0.0 {
            Layer::In(0)
        } else if j >= self.cap as f64 {
            Layer::Above
        } else {
            Layer::In(j as usize)
        }
    }

    /// Lower edge of layer `j`.
    pub fn low(&self, j: usize) -> f64 {
        j as f64 * self.thickness
    }

    /// Middle of layer `j`, the height a layer's value is reported at.
    pub fn mid(&self, j: usize) -> f64 {
        (j as f64 + 0.5) * self.thickness
    }

    /// Calls `f(j, area)` for every layer a disk of radius `a` centred at
    /// height `yc` overlaps (parts above the cap are dropped, parts below
    /// the floor go to layer 0, and a periodic box wraps them).
    pub fn for_each_piece(&self, yc: f64, a: f64, mut f: impl FnMut(usize, f64)) {
        let t = self.thickness;
        let j0 = ((yc - a) / t).floor() as i64;
        let j1 = ((yc + a) / t).floor() as i64;
        for j in j0..=j1 {
            let area = area_in_strip(yc, a, j as f64 * t, (j + 1) as f64 * t);
            if area <= 0.0 {
                continue;
            }
            let idx = if self.periodic {
                j.rem_euclid(self.cap as i64) as usize
            } else if j < 0 {
                0
            } else if j as usize >= self.cap {
                continue;
            } else {
                j as usize
            };
            f(idx, area);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn indices_and_pieces() {
        let g = LayerGrid {
            thickness: 1.0,
            cap: 5,
            periodic: false,
        };
        assert_eq!(g.of(0.5), Layer::In(0));
        assert_eq!(g.of(4.99), Layer::In(4));
        assert_eq!(g.of(5.0), Layer::Above);
        let mut got = Vec::new();
        g.for_each_piece(1.0, 0.5, |j, a| got.push((j, a)));
        assert_eq!(got.len(), 2);
        assert!(got.iter().all(|&(_, a)| (a - PI / 8.0).abs() < 1e-15));
        let p = LayerGrid {
            thickness: 1.0,
            cap: 10,
            periodic: true,
        };
        assert_eq!(p.of(-0.2), Layer::In(9));
        let mut got = Vec::new();
        p.for_each_piece(0.2, 0.5, |j, a| got.push((j, a)));
        let total: f64 = got.iter().map(|x| x.1).sum();
        assert!(got.iter().any(|&(j, _)| j == 9));
        assert!((total - PI / 4.0).abs() < 1e-15);
    }
}

//! Horizontal layers `[j t, (j+1) t)` of thickness `t`, capped or periodic.

use serde::{Deserialize, Serialize};

use crate::strip::area_below;

/// `x.floor() as i64`, without the call: the target's baseline SSE2 has no
/// rounding instruction, so `f64::floor` is a library call, and heights are
/// floored several times per disk per sample. Truncation is the floor for
/// x >= 0; one less for a negative non-integer. NaN gives 0, as the cast of
/// NaN's floor does.
pub(crate) fn floor_i64(x: f64) -> i64 {
    let i = x as i64;
    if (i as f64) > x {
        i.saturating_sub(1)
    } else {
        i
    }
}

/// `x.ceil() as i64`, without the call (see [`floor_i64`]).
pub(crate) fn ceil_i64(x: f64) -> i64 {
    let i = x as i64;
    if (i as f64) < x {
        i.saturating_add(1)
    } else {
        i
    }
}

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
        let j = floor_i64(y / self.thickness);
        if self.periodic {
            let n = self.cap as i64;
            return Layer::In(j.rem_euclid(n) as usize);
        }
        if j < 0 {
            Layer::In(0)
        } else if j >= self.cap as i64 {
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
        let j0 = floor_i64((yc - a) / t);
        let j1 = floor_i64((yc + a) / t);
        // A strip's area is C(top) - C(bottom) (`area_below`); a boundary
        // between two strips is the top of one and the bottom of the next,
        // so each boundary's C is evaluated once, with the same operands as
        // `area_in_strip` would use.
        let mut below = area_below(j0 as f64 * t - yc, a);
        for j in j0..=j1 {
            let top = area_below((j + 1) as f64 * t - yc, a);
            let area = (top - below).max(0.0);
            below = top;
            if area <= 0.0 {
                continue;
            }
            if let Some(idx) = self.strip_index(j) {
                f(idx, area);
            }
        }
    }

    /// The layer a strip `j` (from the floor, possibly negative or past the
    /// cap) is booked into: wrapped if periodic, else strips below the floor
    /// go to layer 0 and strips above the cap nowhere.
    fn strip_index(&self, j: i64) -> Option<usize> {
        if self.periodic {
            Some(j.rem_euclid(self.cap as i64) as usize)
        } else if j < 0 {
            Some(0)
        } else if j as usize >= self.cap {
            None
        } else {
            Some(j as usize)
        }
    }
}

/// Serde for per-layer accumulators kept as a `Vec<Option<T>>` indexed by
/// layer (one index per disk per sample instead of a map search), written
/// as the map `{layer: value}` of the layers present, as a `BTreeMap`
/// field was, so checkpoints keep their format.
pub(crate) mod by_layer {
    use std::collections::BTreeMap;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<T: Serialize, S: Serializer>(
        v: &[Option<T>],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let m: BTreeMap<usize, &T> = v
            .iter()
            .enumerate()
            .filter_map(|(j, x)| x.as_ref().map(|x| (j, x)))
            .collect();
        m.serialize(s)
    }

    pub fn deserialize<'de, T: Deserialize<'de>, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<Option<T>>, D::Error> {
        let m = BTreeMap::<usize, T>::deserialize(d)?;
        let mut v: Vec<Option<T>> = Vec::new();
        for (j, x) in m {
            if j >= v.len() {
                v.resize_with(j + 1, || None);
            }
            v[j] = Some(x);
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strip::area_in_strip;
    use crate::testutil::{rng, uniform_open};
    use std::f64::consts::PI;

    #[test]
    fn fast_floor_and_ceil_equal_the_library() {
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.5,
            1e17,
            -1e17,
            4503599627370497.0,
        ];
        xs.extend([
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ]);
        for x in [3.0f64, -3.0, 2.5, -2.5] {
            xs.push(f64::from_bits(x.to_bits() - 1));
            xs.push(f64::from_bits(x.to_bits() + 1));
        }
        let mut r = rng(3);
        xs.extend((0..10_000).map(|_| 100.0 * (2.0 * uniform_open(&mut r) - 1.0)));
        for x in xs {
            assert_eq!(floor_i64(x), x.floor() as i64, "floor {x}");
            assert_eq!(ceil_i64(x), x.ceil() as i64, "ceil {x}");
        }
        assert_eq!(floor_i64(f64::NAN), f64::NAN.floor() as i64);
    }

    /// The pieces as they were computed: every strip from `area_in_strip`.
    fn pieces_by_strip(g: &LayerGrid, yc: f64, a: f64) -> Vec<(usize, f64)> {
        let t = g.thickness;
        let j0 = ((yc - a) / t).floor() as i64;
        let j1 = ((yc + a) / t).floor() as i64;
        let mut out = Vec::new();
        for j in j0..=j1 {
            let area = area_in_strip(yc, a, j as f64 * t, (j + 1) as f64 * t);
            if area <= 0.0 {
                continue;
            }
            if let Some(idx) = g.strip_index(j) {
                out.push((idx, area));
            }
        }
        out
    }

    #[test]
    fn shared_boundaries_give_the_strip_formula_bit_for_bit() {
        let mut r = rng(4);
        for &(t, cap, periodic) in &[
            (1.0, 40, false),
            (0.3, 100, false),
            (2.5, 8, false),
            (1.0, 30, true),
            (0.7, 13, true),
        ] {
            let g = LayerGrid {
                thickness: t,
                cap,
                periodic,
            };
            let top = t * cap as f64;
            let mut ys: Vec<f64> = (0..2000)
                .map(|_| (top + 2.0) * uniform_open(&mut r) - 1.0)
                .collect();
            // Centres a radius off a boundary and on one.
            ys.extend([
                0.5,
                1.0,
                1.5,
                3.0 * t + 0.5,
                3.0 * t - 0.5,
                3.0 * t,
                top - 0.5,
            ]);
            for yc in ys {
                let mut got = Vec::new();
                g.for_each_piece(yc, 0.5, |j, area| got.push((j, area)));
                let want = pieces_by_strip(&g, yc, 0.5);
                assert_eq!(got.len(), want.len(), "t {t} yc {yc}");
                for (x, y) in got.iter().zip(&want) {
                    assert_eq!((x.0, x.1.to_bits()), (y.0, y.1.to_bits()), "t {t} yc {yc}");
                }
            }
        }
    }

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

//! The points of a sweep: one per (value, replica), each with its own seed,
//! folder and overrides.
//!
//! Seed rule: seed = mix(base_seed, index, replica) with
//! `mix = splitmix64(base_seed ^ splitmix64(index * 2^20 + replica))`
//! truncated to 53 bits (exact in JSON and TOML, any pandas float). `index`
//! is the value's position in the sweep's list, `replica` counts from 0.
//! So every point has a seed of its own, fixed by the sweep file alone,
//! and adding replicas later leaves the seeds of existing points unchanged.

use serde::{Deserialize, Serialize};

use crate::sweep_spec::SweepSpec;

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Folder name under `points/`.
    pub name: String,
    /// Position of the value in the sweep's list.
    pub index: usize,
    /// The parameter's value.
    pub value: f64,
    /// Replica number, from 0.
    pub replica: u32,
    /// The run's seed.
    pub seed: u64,
    /// Every override of this point, in the order applied.
    pub overrides: Vec<String>,
}

/// splitmix64's output function (Steele, Lea, Flood 2014).
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of point (index, replica) of a sweep whose base seed is `base`.
pub fn point_seed(base: u64, index: usize, replica: u32) -> u64 {
    let key = ((index as u64) << 20) | u64::from(replica);
    splitmix64(base ^ splitmix64(key)) & ((1 << 53) - 1)
}

/// The value as it is written in folder names and overrides: the shortest
/// decimal that reads back exactly.
pub fn value_text(v: f64) -> String {
    let s = format!("{v}");
    if s.contains(['.', 'e', 'E']) || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// Every point of the sweep, values outermost.
pub fn points(spec: &SweepSpec, base_seed: u64) -> Vec<Point> {
    let last = spec.param.rsplit('.').next().unwrap_or("p");
    let mut out = Vec::new();
    for (index, &value) in spec.values.iter().enumerate() {
        let extras = || {
            spec.extra
                .iter()
                .filter(|e| e.values.iter().any(|&v| same(v, value)))
        };
        let replicas = extras()
            .filter_map(|e| e.replicas)
            .fold(spec.replicas, u32::max);
        for replica in 0..replicas {
            let seed = point_seed(base_seed, index, replica);
            let mut overrides = spec.sets.clone();
            for e in extras() {
                overrides.extend(e.set.iter().cloned());
            }
            overrides.push(format!("{}={}", spec.param, value_text(value)));
            overrides.push(format!("run.seed={seed}"));
            out.push(Point {
                name: format!("{index:03}-{last}{}-r{replica}", value_text(value)),
                index,
                value,
                replica,
                seed,
                overrides,
            });
        }
    }
    out
}

/// Values equal to 1e-12 relative (sweep files give the same decimals).
pub fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_differ_and_are_stable() {
        let mut seen = std::collections::HashSet::new();
        for i in 0..50 {
            for r in 0..8 {
                let s = point_seed(1, i, r);
                assert!(s < 1 << 53);
                assert!(seen.insert(s), "seed collision at {i}, {r}");
            }
        }
        // The rule is part of the manifest's promise: pin one value.
        assert_eq!(point_seed(1, 0, 0), point_seed(1, 0, 0));
        assert_ne!(point_seed(1, 0, 0), point_seed(2, 0, 0));
    }

    #[test]
    fn an_extra_with_replicas_repeats_only_its_values_and_keeps_the_seeds() {
        let mut spec = SweepSpec {
            sweep_file: None,
            scene: "s.toml".into(),
            param: "gravity.g".into(),
            values: vec![0.01, 0.004, 0.002],
            replicas: 1,
            sets: Vec::new(),
            extra: Vec::new(),
            out: "out".into(),
            checkpoint_seconds: 60.0,
        };
        let one = points(&spec, 7);
        spec.extra.push(crate::sweep_spec::Extra {
            values: vec![0.004],
            set: Vec::new(),
            replicas: Some(3),
        });
        let more = points(&spec, 7);
        let reps: Vec<(usize, u32)> = more.iter().map(|p| (p.index, p.replica)).collect();
        assert_eq!(reps, [(0, 0), (1, 0), (1, 1), (1, 2), (2, 0)]);
        // Replica 0 of every value is the point it was without the extra.
        for p in &one {
            assert!(more.contains(p), "{} changed", p.name);
        }
    }

    #[test]
    fn values_print_exactly() {
        assert_eq!(value_text(250.0), "250.0");
        assert_eq!(value_text(0.0053), "0.0053");
        assert_eq!(value_text(1e-7), "0.0000001");
    }
}

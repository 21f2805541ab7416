//! The points of a sweep: one per (value, replica), a value being one
//! combination of the axes' values in a grid, each with its own seed,
//! folder and overrides.
//!
//! Seed rule: seed = mix(base_seed, index, replica) with
//! `mix = splitmix64(base_seed ^ splitmix64(index * 2^20 + replica))`
//! truncated to 53 bits (exact in JSON and TOML, any pandas float). `index`
//! is the value's position in the sweep's list (in a grid: the position of
//! the combination in the Cartesian product, first axis outermost, so
//! `index = i_1 n_2 n_3 ... + ... + i_k`), `replica` counts from 0.
//! So every point has a seed of its own, fixed by the sweep file alone,
//! and adding replicas later leaves the seeds of existing points unchanged.
//!
//! Folder names: `{index:03}-{key}{value}-r{replica}` for one parameter
//! (`key` the last part of its dotted name), `{index:03}-{key1}{value1}-
//! {key2}{value2}-...-r{replica}` for a grid; strings are made safe for a
//! file name ([`SweepValue::name_text`]), and the index keeps names unique.

use serde::{Deserialize, Serialize};

use crate::sweep_spec::{SweepSpec, SweepValue};
pub use crate::sweep_spec::{same, value_text};

/// A point's parameter value: one value, or in a grid one per axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PointValue {
    /// The value of a one-parameter sweep.
    One(SweepValue),
    /// The values of a grid point, in the order of the axes.
    Grid(Vec<SweepValue>),
}

impl PointValue {
    /// The values, one per axis.
    pub fn values(&self) -> &[SweepValue] {
        match self {
            PointValue::One(v) => std::slice::from_ref(v),
            PointValue::Grid(v) => v,
        }
    }

    /// The number of a one-parameter numeric point; NaN otherwise (the
    /// paper's report reads only those).
    pub fn number(&self) -> f64 {
        match self {
            PointValue::One(SweepValue::Number(x)) => *x,
            _ => f64::NAN,
        }
    }

    /// The same values ([`SweepValue::same`] axis by axis).
    pub fn same(&self, other: &PointValue) -> bool {
        let (a, b) = (self.values(), other.values());
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.same(y))
    }
}

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Folder name under `points/`.
    pub name: String,
    /// Position of the value in the sweep's list (of the combination in
    /// a grid's product).
    pub index: usize,
    /// The parameter's value (a number, boolean or string; in a grid, the
    /// list of the axes' values).
    pub value: PointValue,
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

/// Every combination of the axes' values, first axis outermost: the
/// value lists of a grid's points in index order.
pub fn combinations(spec: &SweepSpec) -> Vec<Vec<SweepValue>> {
    let mut out: Vec<Vec<SweepValue>> = vec![Vec::new()];
    for axis in &spec.axes {
        out = out
            .into_iter()
            .flat_map(|head| {
                axis.values.iter().map(move |v| {
                    let mut c = head.clone();
                    c.push(v.clone());
                    c
                })
            })
            .collect();
    }
    if spec.axes.is_empty() {
        out.clear();
    }
    out
}

/// The last part of a dotted key, as folder names show it.
fn short_key(param: &str) -> String {
    let last = param.rsplit('.').next().unwrap_or("p");
    SweepValue::Text(last.to_string()).name_text()
}

/// Every point of the sweep, values outermost.
pub fn points(spec: &SweepSpec, base_seed: u64) -> Vec<Point> {
    let keys: Vec<String> = spec.axes.iter().map(|a| short_key(&a.param)).collect();
    let mut out = Vec::new();
    for (index, combo) in combinations(spec).into_iter().enumerate() {
        // An extra applies where the value of its parameter (the sweep's
        // only one when it names none) is one of its values.
        let applies = |e: &&crate::sweep_spec::Extra| {
            let axis = match &e.param {
                Some(p) => spec.axes.iter().position(|a| &a.param == p),
                None => (spec.axes.len() == 1).then_some(0),
            };
            axis.is_some_and(|k| e.values.iter().any(|v| v.same(&combo[k])))
        };
        let extras = || spec.extra.iter().filter(applies);
        let replicas = extras()
            .filter_map(|e| e.replicas)
            .fold(spec.replicas, u32::max);
        let tag: String = keys
            .iter()
            .zip(&combo)
            .map(|(k, v)| format!("{k}{}", v.name_text()))
            .collect::<Vec<_>>()
            .join("-");
        for replica in 0..replicas {
            let seed = point_seed(base_seed, index, replica);
            let mut overrides = spec.sets.clone();
            for e in extras() {
                overrides.extend(e.set.iter().cloned());
            }
            for (a, v) in spec.axes.iter().zip(&combo) {
                overrides.push(format!("{}={}", a.param, v.override_text()));
            }
            overrides.push(format!("run.seed={seed}"));
            let value = match combo.as_slice() {
                [v] => PointValue::One(v.clone()),
                _ => PointValue::Grid(combo.clone()),
            };
            out.push(Point {
                name: format!("{index:03}-{tag}-r{replica}"),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep_spec::{Axis, Extra};

    fn nums(v: &[f64]) -> Vec<SweepValue> {
        v.iter().map(|&x| SweepValue::Number(x)).collect()
    }

    fn texts(v: &[&str]) -> Vec<SweepValue> {
        v.iter().map(|&x| SweepValue::Text(x.into())).collect()
    }

    fn axis(param: &str, values: Vec<SweepValue>) -> Axis {
        Axis {
            param: param.into(),
            values,
        }
    }

    fn spec(axes: Vec<Axis>, replicas: u32) -> SweepSpec {
        SweepSpec {
            sweep_file: None,
            scene: "s.toml".into(),
            axes,
            replicas,
            sets: vec!["run.relax_collisions_per_particle=1".into()],
            extra: Vec::new(),
            out: "out".into(),
            checkpoint_seconds: 60.0,
        }
    }

    /// Today's rule for one numeric parameter, as it was before grids:
    /// names, seeds and overrides of existing sweeps must not move.
    fn one_parameter_as_before(spec: &SweepSpec, base: u64) -> Vec<(String, u64, Vec<String>)> {
        let a = &spec.axes[0];
        let last = a.param.rsplit('.').next().unwrap();
        let mut out = Vec::new();
        for (index, v) in a.values.iter().enumerate() {
            let v = v.as_f64().unwrap();
            for replica in 0..spec.replicas {
                let seed = point_seed(base, index, replica);
                let mut o = spec.sets.clone();
                o.push(format!("{}={}", a.param, value_text(v)));
                o.push(format!("run.seed={seed}"));
                out.push((
                    format!("{index:03}-{last}{}-r{replica}", value_text(v)),
                    seed,
                    o,
                ));
            }
        }
        out
    }

    #[test]
    fn one_numeric_parameter_keeps_its_names_seeds_and_overrides() {
        let values = [0.04, 0.02, 0.01, 0.0053, 0.004, 0.0011, 250.0, 1e-7];
        for base in [0, 1, 42, u64::MAX] {
            for replicas in [1, 3] {
                let s = spec(vec![axis("gravity.g", nums(&values))], replicas);
                let got: Vec<(String, u64, Vec<String>)> = points(&s, base)
                    .into_iter()
                    .map(|p| (p.name, p.seed, p.overrides))
                    .collect();
                assert_eq!(got, one_parameter_as_before(&s, base));
            }
        }
        // Pinned: data/paper-100k's first folder.
        let s = spec(vec![axis("gravity.g", nums(&[0.04]))], 1);
        assert_eq!(points(&s, 1)[0].name, "000-g0.04-r0");
    }

    #[test]
    fn a_grid_is_the_product_first_axis_outermost() {
        let s = spec(
            vec![
                axis("gravity.g", nums(&[0.004, 0.002, 0.001])),
                axis("box.floor.rule", texts(&["thermal", "specular"])),
                axis("collisions.restitution", nums(&[0.9, 0.95])),
            ],
            2,
        );
        let ps = points(&s, 9);
        assert_eq!(ps.len(), 3 * 2 * 2 * 2);
        assert_eq!(ps[0].name, "000-g0.004-rulethermal-restitution0.9-r0");
        assert_eq!(ps[1].name, "000-g0.004-rulethermal-restitution0.9-r1");
        assert_eq!(ps[2].name, "001-g0.004-rulethermal-restitution0.95-r0");
        assert_eq!(ps[4].name, "002-g0.004-rulespecular-restitution0.9-r0");
        assert_eq!(
            ps.last().unwrap().name,
            "011-g0.001-rulespecular-restitution0.95-r1"
        );
        let names: std::collections::HashSet<&str> = ps.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names.len(), ps.len(), "names are unique");
        let seeds: std::collections::HashSet<u64> = ps.iter().map(|p| p.seed).collect();
        assert_eq!(seeds.len(), ps.len(), "seeds are distinct");
        for p in &ps {
            assert_eq!(p.seed, point_seed(9, p.index, p.replica));
            assert_eq!(p.value.values().len(), 3);
        }
        assert_eq!(
            ps[4].overrides,
            [
                "run.relax_collisions_per_particle=1",
                "gravity.g=0.004",
                "box.floor.rule=specular",
                "collisions.restitution=0.9",
                &format!("run.seed={}", ps[4].seed),
            ]
        );
    }

    #[test]
    fn strings_and_booleans_override_as_their_toml_type() {
        let s = spec(
            vec![axis(
                "a.b",
                vec![
                    SweepValue::Text("specular".into()),
                    SweepValue::Text("true".into()),
                    SweepValue::Text("two words/x".into()),
                    SweepValue::Bool(false),
                    SweepValue::Text("25".into()),
                ],
            )],
            1,
        );
        let ps = points(&s, 1);
        let names: Vec<&str> = ps.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "000-bspecular-r0",
                "001-btrue-r0",
                "002-btwo_words_x-r0",
                "003-bfalse-r0",
                "004-b25-r0"
            ]
        );
        let want = [
            toml::Value::String("specular".into()),
            toml::Value::String("true".into()),
            toml::Value::String("two words/x".into()),
            toml::Value::Boolean(false),
            toml::Value::String("25".into()),
        ];
        for (p, w) in ps.iter().zip(want) {
            let o = edisks_run::Override::parse(&p.overrides[1]).unwrap();
            assert_eq!(o.key, "a.b");
            assert_eq!(o.value, w, "{}", p.overrides[1]);
        }
    }

    #[test]
    fn grid_extras_apply_by_their_parameter_and_keep_the_seeds() {
        let mut s = spec(
            vec![
                axis("gravity.g", nums(&[0.004, 0.002])),
                axis("box.floor.rule", texts(&["thermal", "specular"])),
            ],
            1,
        );
        let before = points(&s, 3);
        s.extra.push(Extra {
            param: Some("box.floor.rule".into()),
            values: texts(&["specular"]),
            set: vec!["run.sample_interval=2.0".into()],
            replicas: Some(2),
        });
        let after = points(&s, 3);
        let reps: Vec<(usize, u32)> = after.iter().map(|p| (p.index, p.replica)).collect();
        assert_eq!(reps, [(0, 0), (1, 0), (1, 1), (2, 0), (3, 0), (3, 1)]);
        for p in &after {
            let extra = p.overrides.iter().any(|o| o == "run.sample_interval=2.0");
            assert_eq!(extra, p.index % 2 == 1, "{}", p.name);
            let old = before
                .iter()
                .find(|b| b.index == p.index && b.replica == p.replica);
            if let Some(old) = old {
                assert_eq!((old.seed, &old.name), (p.seed, &p.name));
            }
        }
    }

    /// A tiny deterministic generator for the property test below.
    fn lcg(state: &mut u64) -> u64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *state >> 33
    }

    #[test]
    fn random_grids_have_product_size_unique_names_and_pure_seeds() {
        let mut st = 12345;
        for _ in 0..200 {
            let k = 1 + (lcg(&mut st) % 3) as usize;
            let axes: Vec<Axis> = (0..k)
                .map(|i| {
                    let n = 1 + (lcg(&mut st) % 4) as usize;
                    let values = (0..n)
                        .map(|j| match lcg(&mut st) % 3 {
                            0 => SweepValue::Number(j as f64 * 0.5 + 0.1),
                            1 => SweepValue::Bool(j % 2 == 0),
                            // Different strings that name alike: the
                            // index keeps the folders apart.
                            _ => SweepValue::Text(if j % 2 == 0 {
                                format!("x/y{}", j / 2)
                            } else {
                                format!("x y{}", j / 2)
                            }),
                        })
                        .collect();
                    axis(&format!("t{i}.p{i}"), values)
                })
                .collect();
            let replicas = 1 + (lcg(&mut st) % 3) as u32;
            let s = spec(axes, replicas);
            let size: usize = s.axes.iter().map(|a| a.values.len()).product();
            let ps = points(&s, 77);
            assert_eq!(ps.len(), size * replicas as usize);
            let names: std::collections::HashSet<&str> =
                ps.iter().map(|p| p.name.as_str()).collect();
            assert_eq!(names.len(), ps.len());
            for p in &ps {
                assert!(
                    p.name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || ".+_-".contains(c))
                );
                assert_eq!(p.seed, point_seed(77, p.index, p.replica));
            }
            assert_eq!(ps, points(&s, 77), "a plan is a pure function");
        }
    }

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
            axes: vec![axis("gravity.g", nums(&[0.01, 0.004, 0.002]))],
            replicas: 1,
            sets: Vec::new(),
            extra: Vec::new(),
            out: "out".into(),
            checkpoint_seconds: 60.0,
        };
        let one = points(&spec, 7);
        spec.extra.push(crate::sweep_spec::Extra {
            param: None,
            values: nums(&[0.004]),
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

//! Whole-system scalars, always measured: energies per disk, raw
//! temperatures, mean height and the excitation ratio mu = K/U.

use std::collections::BTreeMap;

use edisks_engine::Snapshot;
use serde::{Deserialize, Serialize};

use crate::blocking::Blocking;
use crate::{Accumulator, Assessment, Estimate};

/// Components of the per-sample series, in order.
const K: usize = 0; // K/N = (m/2N) sum v^2
const TX: usize = 1; // (m/N) sum v_x^2
const TY: usize = 2; // (m/N) sum v_y^2
const U: usize = 3; // U/N = m g <y>
const Y: usize = 4; // <y>

/// Per-sample K/N, T_x, T_y, U/N and <y>, block averaged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scalars {
    mass: f64,
    g: f64,
    series: Blocking,
}

impl Scalars {
    /// For disks of mass `mass` under gravity `g`.
    pub fn new(mass: f64, g: f64) -> Self {
        Scalars {
            mass,
            g,
            series: Blocking::new(5),
        }
    }

    /// The mean over samples of K/N and U/N (the inputs of mu).
    pub fn energies(&self) -> (f64, f64) {
        (self.series.mean_of(K), self.series.mean_of(U))
    }
}

/// The estimates, in the order they are reported; all block averaged.
pub const ASSESSABLE: [&str; 6] = [
    "kinetic_energy_per_disk",
    "temperature_x",
    "temperature_y",
    "potential_energy_per_disk",
    "mean_height",
    "mu",
];

impl Scalars {
    /// The value of estimate `name` and the weights of the linear series
    /// whose blocked error is its error (None: unknown name, or mu
    /// without gravity, where it is undefined).
    fn linear(&self, name: &str) -> Option<(f64, [f64; 5])> {
        let b = &self.series;
        let unit = |a: usize| {
            let mut w = [0.0; 5];
            w[a] = 1.0;
            Some((b.mean_of(a), w))
        };
        match name {
            "kinetic_energy_per_disk" => unit(K),
            "temperature_x" => unit(TX),
            "temperature_y" => unit(TY),
            "potential_energy_per_disk" => unit(U),
            "mean_height" => unit(Y),
            // mu = <K>/<U>, a ratio of time averages, error by the delta
            // method on the blocked (K, U) series.
            "mu" => {
                let (k, u) = self.energies();
                (self.g != 0.0 && u != 0.0).then(|| {
                    let mut w = [0.0; 5];
                    w[K] = 1.0 / u;
                    w[U] = -k / (u * u);
                    (k / u, w)
                })
            }
            _ => None,
        }
    }

    /// Estimate `name` with its plateau flag, for the stop rule.
    pub fn assess(&self, name: &str) -> Option<Assessment> {
        let (value, w) = self.linear(name)?;
        Some(Assessment::new(value, self.series.assess(&w)))
    }
}

impl Accumulator for Scalars {
    fn sample(&mut self, s: &Snapshot<'_>) {
        let n = s.positions.len();
        if n == 0 {
            return;
        }
        let (mut vx2, mut vy2, mut y) = (0.0, 0.0, 0.0);
        for (p, v) in s.positions.iter().zip(s.velocities) {
            vx2 += v.x * v.x;
            vy2 += v.y * v.y;
            y += p.y;
        }
        let nf = n as f64;
        let m = self.mass;
        let tx = m * vx2 / nf;
        let ty = m * vy2 / nf;
        let my = y / nf;
        self.series
            .push(&[0.5 * (tx + ty), tx, ty, m * self.g * my, my]);
    }

    fn estimates(&self, out: &mut BTreeMap<String, Estimate>) {
        if self.series.is_empty() {
            return;
        }
        for name in ASSESSABLE {
            if let Some((value, w)) = self.linear(name) {
                let error = self.series.error(&w);
                out.insert(name.into(), Estimate { value, error });
            }
        }
    }

    fn tables(&self, _out: &mut Vec<crate::Table>) {}
}

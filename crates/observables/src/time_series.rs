//! Per-sample time series of the energies (and, with the ledger, the
//! cumulative energy flows), for watching relaxation: timeseries.csv.

use std::collections::BTreeMap;

use edisks_engine::{CollisionRecord, Snapshot, WallRecord};
use serde::{Deserialize, Serialize};

use crate::system::System;
use crate::{Accumulator, Estimate, Table};

/// The time-series accumulator. Rows are kept in memory: choose `stride`
/// so that samples / stride rows fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    mass: f64,
    g: f64,
    stride: u64,
    ledger: bool,
    seen: u64,
    floor_in: f64,
    lid_in: f64,
    lost: f64,
    collisions: f64,
    rows: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// Every `stride`-th sample; cumulative flows if `ledger`.
    pub fn new(system: &System, stride: u64, ledger: bool) -> Self {
        TimeSeries {
            mass: system.mass,
            g: system.g,
            stride,
            ledger,
            seen: 0,
            floor_in: 0.0,
            lid_in: 0.0,
            lost: 0.0,
            collisions: 0.0,
            rows: Vec::new(),
        }
    }
}

impl Accumulator for TimeSeries {
    fn sample(&mut self, s: &Snapshot<'_>) {
        let keep = self.seen.is_multiple_of(self.stride);
        self.seen += 1;
        if !keep {
            return;
        }
        let m = self.mass;
        let (mut kx, mut ky, mut y) = (0.0, 0.0, 0.0);
        for (p, v) in s.positions.iter().zip(s.velocities) {
            kx += 0.5 * m * v.x * v.x;
            ky += 0.5 * m * v.y * v.y;
            y += p.y;
        }
        let n = s.positions.len().max(1) as f64;
        let mut row = vec![s.time, kx + ky, m * self.g * y, kx, ky, y / n];
        if self.ledger {
            row.extend([self.floor_in, self.lid_in, self.lost, self.collisions]);
        }
        self.rows.push(row);
    }

    fn collision(&mut self, c: &CollisionRecord) {
        self.lost += c.energy_lost;
        self.collisions += 1.0;
    }

    fn wall(&mut self, w: &WallRecord) {
        let de = 0.5
            * self.mass
            * (w.v_out.x * w.v_out.x + w.v_out.y * w.v_out.y
                - w.v_in.x * w.v_in.x
                - w.v_in.y * w.v_in.y);
        if w.floor {
            self.floor_in += de;
        } else {
            self.lid_in += de;
        }
    }

    fn estimates(&self, _out: &mut BTreeMap<String, Estimate>) {}

    fn tables(&self, out: &mut Vec<Table>) {
        let mut columns = vec![
            "time",
            "kinetic_energy",
            "potential_energy",
            "kinetic_energy_x",
            "kinetic_energy_y",
            "mean_height",
        ];
        if self.ledger {
            columns.extend([
                "floor_energy_in",
                "lid_energy_in",
                "collision_energy_lost",
                "collisions",
            ]);
        }
        out.push(Table {
            name: "timeseries.csv".into(),
            columns: columns.iter().map(|s| s.to_string()).collect(),
            rows: self.rows.clone(),
        });
    }
}

//! Event-level measurements: collision rate and frequency, collision
//! averages of the normal speed, the TC-guard fraction, the floor's power
//! and hit rate, the collisional loss rate, and in a periodic box without
//! gravity the reduced pressure from the collision virial.
//!
//! Events are summed over each interval of the sampling grid and every
//! interval's rates (sum / dt) form one sample of a blocked series, so the
//! errors are block averages like every other. Events before the first
//! sample and after the last are not counted (the observed time is first to
//! last sample).
//!
//! Virial pressure (2D, hard disks of diameter d, restitution r per
//! collision): P A = <K> + (1 / 2t) sum_coll r_ij . Dp_i, with r_ij = d n at
//! contact and Dp_i = m (1 + r)/2 |v_n| n, so
//! Z = P A / (N T) = 1 + (1/(2 <K> t)) sum_coll m d (1 + r)/2 |v_n|,
//! T = <K>/N. The restitution of each collision is read off its record,
//! r = sqrt(1 - 4 dE / (m v_n^2)) (dE = (m/4)(1 - r^2) v_n^2 for equal
//! masses), so TC-elastic collisions count with r = 1.

// Index loops over small fixed-size arrays read like the formulas.
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;

use edisks_engine::{CollisionRecord, Snapshot, WallRecord};
use serde::{Deserialize, Serialize};

use crate::blocking::Blocking;
use crate::system::System;
use crate::{Accumulator, Assessment, Estimate, Table};

const COLL: usize = 0;
const VN: usize = 1;
const VN2: usize = 2;
const VIRIAL: usize = 3;
const LOST: usize = 4;
const FLOOR_E: usize = 5;
const FLOOR_N: usize = 6;
const LID_E: usize = 7;
const LID_N: usize = 8;
const TC: usize = 9;
const KIN: usize = 10;
const W: usize = 11;

/// The event accumulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Events {
    system: System,
    started: bool,
    t_first: f64,
    t_prev: f64,
    /// Sums over the current interval (KIN unused here).
    interval: [f64; W],
    series: Blocking,
}

impl Events {
    /// For the system `system`.
    pub fn new(system: System) -> Self {
        Events {
            system,
            started: false,
            t_first: 0.0,
            t_prev: 0.0,
            interval: [0.0; W],
            series: Blocking::new(W),
        }
    }

    /// Time observed: first to last sample.
    pub fn observed_time(&self) -> f64 {
        self.t_prev - self.t_first
    }
}

/// The estimates the stop rule can name (the lid's exist only with a lid
/// that is hit, which a scene check cannot know).
pub const ASSESSABLE: [&str; 9] = [
    "collision_rate",
    "collision_frequency_per_disk",
    "collision_loss_rate",
    "floor_power",
    "floor_hit_rate",
    "mean_normal_speed",
    "mean_normal_speed_sq",
    "tc_elastic_fraction",
    "pressure_z",
];

impl Events {
    /// The value of estimate `name` and the weights of the linear series
    /// whose blocked error is its error (None: unknown, or not defined
    /// here: the lid's without lid hits, ratios without collisions, the
    /// pressure outside a periodic box without gravity).
    fn linear(&self, name: &str) -> Option<(f64, [f64; W])> {
        let m = self.series.mean();
        let lin = |a: usize, scale: f64| {
            let mut w = [0.0; W];
            w[a] = scale;
            Some((m[a] * scale, w))
        };
        let ratio = |a: usize, c: usize| {
            (m[c] > 0.0).then(|| {
                let mut w = [0.0; W];
                w[a] = 1.0 / m[c];
                w[c] = -m[a] / (m[c] * m[c]);
                (m[a] / m[c], w)
            })
        };
        let n = self.system.n as f64;
        match name {
            "collision_rate" => lin(COLL, 1.0),
            "collision_frequency_per_disk" => lin(COLL, 1.0 / n),
            "collision_loss_rate" => lin(LOST, 1.0),
            "floor_power" => lin(FLOOR_E, 1.0),
            "floor_hit_rate" => lin(FLOOR_N, 1.0),
            "lid_power" if m[LID_N] > 0.0 => lin(LID_E, 1.0),
            "lid_hit_rate" if m[LID_N] > 0.0 => lin(LID_N, 1.0),
            "mean_normal_speed" => ratio(VN, COLL),
            "mean_normal_speed_sq" => ratio(VN2, COLL),
            "tc_elastic_fraction" => ratio(TC, COLL),
            "pressure_z" if self.system.periodic_y && self.system.g == 0.0 && m[KIN] > 0.0 => {
                // Z = 1 + <virial rate> / (2 <K>).
                let mut w = [0.0; W];
                w[VIRIAL] = 0.5 / m[KIN];
                w[KIN] = -0.5 * m[VIRIAL] / (m[KIN] * m[KIN]);
                Some((1.0 + 0.5 * m[VIRIAL] / m[KIN], w))
            }
            _ => None,
        }
    }

    /// Estimate `name` with its plateau flag, for the stop rule.
    pub fn assess(&self, name: &str) -> Option<Assessment> {
        if self.series.len() < 2 {
            return None;
        }
        let (value, w) = self.linear(name)?;
        Some(Assessment::new(value, self.series.assess(&w)))
    }
}

impl Accumulator for Events {
    fn sample(&mut self, s: &Snapshot<'_>) {
        let m = self.system.mass;
        let kin: f64 = 0.5
            * m
            * s.velocities
                .iter()
                .map(|v| v.x * v.x + v.y * v.y)
                .sum::<f64>();
        if self.started {
            let dt = s.time - self.t_prev;
            if dt > 0.0 {
                let mut x = [0.0; W];
                for a in 0..W {
                    x[a] = self.interval[a] / dt;
                }
                x[KIN] = kin;
                self.series.push(&x);
            }
        } else {
            self.started = true;
            self.t_first = s.time;
        }
        self.interval = [0.0; W];
        self.t_prev = s.time;
    }

    fn collision(&mut self, c: &CollisionRecord) {
        if !self.started {
            return;
        }
        let (m, d) = (self.system.mass, self.system.diameter);
        let vn = c.normal_speed.abs();
        let vn2 = vn * vn;
        let r = if vn2 > 0.0 {
            (1.0 - 4.0 * c.energy_lost / (m * vn2)).max(0.0).sqrt()
        } else {
            1.0
        };
        let x = &mut self.interval;
        x[COLL] += 1.0;
        x[VN] += vn;
        x[VN2] += vn2;
        x[VIRIAL] += m * d * 0.5 * (1.0 + r) * vn;
        x[LOST] += c.energy_lost;
        if c.tc_elastic {
            x[TC] += 1.0;
        }
    }

    fn wall(&mut self, w: &WallRecord) {
        if !self.started {
            return;
        }
        let de = 0.5
            * self.system.mass
            * (w.v_out.x * w.v_out.x + w.v_out.y * w.v_out.y
                - w.v_in.x * w.v_in.x
                - w.v_in.y * w.v_in.y);
        let (e, n) = if w.floor {
            (FLOOR_E, FLOOR_N)
        } else {
            (LID_E, LID_N)
        };
        self.interval[e] += de;
        self.interval[n] += 1.0;
    }

    fn estimates(&self, out: &mut BTreeMap<String, Estimate>) {
        let b = &self.series;
        if b.len() < 2 {
            return;
        }
        out.insert(
            "events_observed_time".into(),
            Estimate {
                value: self.observed_time(),
                error: 0.0,
            },
        );
        for name in ASSESSABLE.iter().chain(&["lid_power", "lid_hit_rate"]) {
            if let Some((value, w)) = self.linear(name) {
                let error = b.error(&w);
                out.insert(name.to_string(), Estimate { value, error });
            }
        }
    }

    fn tables(&self, _out: &mut Vec<Table>) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use edisks_engine::SystemInfo;
    use edisks_geometry::Vec2;

    fn snapshot_at(e: &mut Events, info: &SystemInfo, t: f64, vel: &[Vec2]) {
        let pos = vec![Vec2::new(0.0, 0.0); vel.len()];
        let images = vec![0i64; vel.len()];
        e.sample(&Snapshot {
            time: t,
            index: 0,
            positions: &pos,
            velocities: vel,
            images: &images,
            info,
        });
    }

    #[test]
    fn synthetic_stream_gives_known_rates_and_pressure() {
        // N = 100 disks with K = N T, T = 1 (every |v|^2 = 2); per unit time
        // 50 collisions with |v_n| = 2 and r = 0.9 (dE = (1/4)(0.19)(4) =
        // 0.19): virial rate = 50 * 0.95 * 2 = 95, Z = 1 + 95/(2*100) = 1.475.
        let info = SystemInfo {
            n: 100,
            width: 10.0,
            height: 10.0,
            g: 0.0,
            diameter: 1.0,
            mass: 1.0,
            periodic_y: true,
        };
        let mut e = Events::new(System::from(&info));
        let vel = vec![Vec2::new(1.0, 1.0); 100];
        // Ignored: before the first sample.
        e.collision(&coll(-1.0, 2.0, 0.0));
        snapshot_at(&mut e, &info, 0.0, &vel);
        for step in 0..20 {
            let t0 = step as f64;
            for c in 0..50 {
                let t = t0 + (c as f64 + 0.5) / 50.0;
                e.collision(&coll(t, 2.0, 0.19));
            }
            e.wall(&WallRecord {
                time: t0 + 0.5,
                i: 0,
                x: 1.0,
                v_in: Vec2::new(0.0, -1.0),
                v_out: Vec2::new(0.0, 2.0),
                floor: true,
            });
            snapshot_at(&mut e, &info, t0 + 1.0, &vel);
        }
        let mut est = BTreeMap::new();
        e.estimates(&mut est);
        let z = est["pressure_z"];
        assert!((z.value - 1.475).abs() < 1e-12, "{z:?}");
        assert!(z.error < 1e-12);
        assert!((est["collision_rate"].value - 50.0).abs() < 1e-12);
        assert!((est["collision_frequency_per_disk"].value - 0.5).abs() < 1e-12);
        assert!((est["mean_normal_speed"].value - 2.0).abs() < 1e-12);
        assert!((est["mean_normal_speed_sq"].value - 4.0).abs() < 1e-12);
        assert!((est["collision_loss_rate"].value - 50.0 * 0.19).abs() < 1e-12);
        assert!((est["floor_power"].value - 1.5).abs() < 1e-12);
        assert_eq!(est["floor_hit_rate"].value, 1.0);
        assert_eq!(est["events_observed_time"].value, 20.0);
        assert!(!est.contains_key("lid_power"));
        // Elastic stream: Z = 1 + 50*2/(2*100) = 1.5.
        let mut e = Events::new(System::from(&info));
        snapshot_at(&mut e, &info, 0.0, &vel);
        for step in 0..4 {
            for c in 0..50 {
                e.collision(&coll(step as f64 + c as f64 / 50.0, 2.0, 0.0));
            }
            snapshot_at(&mut e, &info, step as f64 + 1.0, &vel);
        }
        let mut est = BTreeMap::new();
        e.estimates(&mut est);
        assert!((est["pressure_z"].value - 1.5).abs() < 1e-12);
    }

    fn coll(t: f64, vn: f64, lost: f64) -> CollisionRecord {
        CollisionRecord {
            time: t,
            i: 0,
            j: 1,
            position_i: Vec2::new(0.0, 0.0),
            normal: Vec2::new(1.0, 0.0),
            normal_speed: -vn,
            energy_lost: lost,
            tc_elastic: false,
        }
    }
}

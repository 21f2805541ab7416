//! Would neighbour lists with a box skin pay for the paper's system?
//!
//! `skin_estimate LAMBDA STATE.json` restores a relaxed state of the paper's
//! column (from `profile relax column LAMBDA CPP STATE.json`), samples all
//! centres every 0.005 tau for 20 tau, and counts per collision:
//! - the unit-cell crossings (calibration: the engine's own crossing count
//!   must come out alike), which are events of today's cell method;
//! - the box exits a neighbour-list method would have: each disk anchored at
//!   a centre, re-anchored when it leaves the square of half-width `s`
//!   around it;
//! - the list sizes (other anchors whose boxes come within one diameter)
//!   against today's candidates (other disks in the 3 x 3 unit cells).
//!
//! Sampling misses excursions shorter than a step (so it undercounts),
//! and its unit cells go on above the engine's grid, whose top row is one
//! tall cell (so it overcounts there): by the calibration the sampled
//! crossings come out within a few per cent of the engine's, 2-7 % high.
//! docs/perf.md, "Session 4", has the numbers.

use std::collections::HashMap;

use edisks_engine::{Checkpoint, Limits, Scene, Simulation, restore};
use edisks_geometry::Vec2;

const STEP: f64 = 0.005;
const STEPS: usize = 4000;
/// Lists are counted every this many steps.
const LIST_EVERY: usize = 200;
const SKINS: [f64; 6] = [0.05, 0.1, 0.15, 0.2, 0.3, 0.5];

/// Unwrapped centres.
fn centres(sim: &dyn Simulation<()>, width: f64) -> (Vec<Vec2>, Vec<Vec2>) {
    let (p, _, im) = sim.snapshot();
    let u = p
        .iter()
        .zip(&im)
        .map(|(p, &i)| Vec2::new(p.x + i as f64 * width, p.y))
        .collect();
    (u, p)
}

/// Sum over disks of the others within `reach` cells of side `side` around
/// each (`points` wrapped in x), kept if `keep(d)` for their separation.
fn neighbours(
    points: &[Vec2],
    width: f64,
    side: f64,
    reach: i64,
    keep: impl Fn(Vec2) -> bool,
) -> usize {
    let key = |p: Vec2| ((p.x / side).floor() as i64, (p.y / side).floor() as i64);
    let columns = ((width / side).floor() as i64).max(1);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, &p) in points.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let mut count = 0;
    for (i, &p) in points.iter().enumerate() {
        let (cx, cy) = key(p);
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                let Some(v) = grid.get(&((cx + dx).rem_euclid(columns), cy + dy)) else {
                    continue;
                };
                for &j in v.iter().filter(|&&j| j != i) {
                    let mut d = (p - points[j]).abs();
                    if d.x > 0.5 * width {
                        d.x = width - d.x;
                    }
                    count += usize::from(keep(d));
                }
            }
        }
    }
    count
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    assert!(a.len() == 3, "skin_estimate LAMBDA STATE.json");
    let lambda: f64 = a[1].parse().expect("lambda");
    let ck: Checkpoint =
        serde_json::from_str(&std::fs::read_to_string(&a[2]).expect("read")).expect("checkpoint");
    let mut sim = restore(&Scene::paper(lambda), &ck, ()).expect("restore");
    let (width, n) = (sim.info().width, sim.info().n);
    let cell = |p: Vec2| (p.x.floor() as i64, p.y.floor() as i64);
    let (start, _) = centres(sim.as_ref(), width);
    let mut anchors = vec![start.clone(); SKINS.len()];
    let mut exits = [0usize; SKINS.len()];
    let mut cells: Vec<_> = start.iter().map(|&p| cell(p)).collect();
    let mut crossings = 0;
    let (mut candidates, mut lists, mut samples) = (0, [0usize; SKINS.len()], 0);
    let (c0, t0) = (sim.counters(), sim.time());
    for k in 1..=STEPS {
        sim.advance(Limits {
            until_time: t0 + k as f64 * STEP,
            ..Limits::default()
        })
        .expect("run");
        let (u, wrapped) = centres(sim.as_ref(), width);
        for i in 0..n {
            let c = cell(u[i]);
            crossings += usize::from(c != cells[i]);
            cells[i] = c;
            for (s, &skin) in SKINS.iter().enumerate() {
                let d = (u[i] - anchors[s][i]).abs();
                if d.x > skin || d.y > skin {
                    exits[s] += 1;
                    anchors[s][i] = u[i];
                }
            }
        }
        if k % LIST_EVERY == 0 {
            samples += 1;
            candidates += neighbours(&wrapped, width, 1.0, 1, |_| true);
            for (s, &skin) in SKINS.iter().enumerate() {
                let an: Vec<Vec2> = anchors[s]
                    .iter()
                    .map(|p| Vec2::new(p.x.rem_euclid(width), p.y))
                    .collect();
                // Boxes within one diameter: the gap between the squares.
                lists[s] += neighbours(&an, width, 1.0 + 2.0 * skin, 1, |d| {
                    let gx = (d.x - 2.0 * skin).max(0.0);
                    let gy = (d.y - 2.0 * skin).max(0.0);
                    gx * gx + gy * gy <= 1.0
                });
            }
        }
    }
    let c1 = sim.counters();
    let col = (c1.collisions - c0.collisions) as f64;
    let per_disk = |x: usize| x as f64 / (samples * n) as f64;
    println!(
        "Lambda = {lambda}: {col} collisions in {} tau; crossings per collision: engine {:.3}, sampled {:.3}",
        STEP * STEPS as f64,
        (c1.cell_crossings - c0.cell_crossings) as f64 / col,
        crossings as f64 / col
    );
    println!(
        "candidates per disk in its 3 x 3 unit cells: {:.2}",
        per_disk(candidates)
    );
    for (s, &skin) in SKINS.iter().enumerate() {
        println!(
            "skin {skin}: box exits per collision {:.3}, list size {:.2}",
            exits[s] as f64 / col,
            per_disk(lists[s])
        );
    }
}

//! Initial configurations: loose lattices, random placement, or a state.

use edisks_bath::{Rng, sample_gaussian, sample_unit_open};
use edisks_geometry::Vec2;

use crate::{Checkpoint, EngineError, Resolved, Scene, StartKind};

/// Positions and velocities to start from.
pub(crate) struct Placement {
    pub r: Vec<Vec2>,
    pub v: Vec<Vec2>,
}

/// Makes the initial state of `scene`, drawing from `rng`.
pub(crate) fn place(
    scene: &Scene,
    res: &Resolved,
    start: Option<&Checkpoint>,
    rng: &mut Rng,
) -> Result<Placement, EngineError> {
    let periodic = res.height.is_finite() && scene.domain.kind == crate::BoxKind::Periodic;
    let r = match (scene.start.kind, start) {
        (_, Some(ck)) => return from_state(ck, res),
        (StartKind::State, None) => {
            return Err(EngineError::State(
                "start.kind = \"state\" but no state was given".into(),
            ));
        }
        (StartKind::Lattice, None) => {
            if periodic {
                periodic_lattice(res)?
            } else {
                column_lattice(res, scene.start.spacing)?
            }
        }
        (StartKind::Random, None) => random(res, periodic, rng)?,
    };
    let sigma = scene.start.temperature.sqrt();
    let mut v: Vec<Vec2> = (0..res.n)
        .map(|_| Vec2::new(sample_gaussian(rng, sigma), sample_gaussian(rng, sigma)))
        .collect();
    if periodic && res.n > 1 {
        // A periodic box conserves momentum: start at rest as a whole.
        let mean = v.iter().sum::<Vec2>() / res.n as f64;
        for vi in &mut v {
            *vi -= mean;
        }
    }
    Ok(Placement { r, v })
}

/// Rows of `floor(width / spacing)` disks from the floor up, spacing apart.
fn column_lattice(res: &Resolved, spacing: f64) -> Result<Vec<Vec2>, EngineError> {
    let per_row = (res.width / spacing).floor().max(1.0) as usize;
    let dx = res.width / per_row as f64;
    let y0 = 0.5 + 0.5 * (spacing - 1.0);
    let mut r = Vec::with_capacity(res.n);
    for k in 0..res.n {
        let (row, col) = (k / per_row, k % per_row);
        // Odd rows shifted by half a pitch: a looser start for the same height.
        let shift = if row % 2 == 1 { 0.5 * dx } else { 0.0 };
        let y = y0 + row as f64 * spacing;
        if y > res.height {
            return Err(EngineError::Placement(format!(
                "{} disks do not fit below the lid at {} on a lattice of spacing {spacing}",
                res.n, res.height
            )));
        }
        r.push(Vec2::new(
            (col as f64 * dx + 0.5 * dx + shift) % res.width,
            y,
        ));
    }
    Ok(r)
}

/// The triangular or square lattice with the largest nearest distance.
fn periodic_lattice(res: &Resolved) -> Result<Vec<Vec2>, EngineError> {
    let (w, h, n) = (res.width, res.height, res.n);
    let mut best: Option<(f64, usize, usize, bool)> = None;
    let nx_guess = ((n as f64 * w / h).sqrt()).ceil() as usize;
    for nx in nx_guess.saturating_sub(nx_guess / 2 + 1).max(1)..=(2 * nx_guess + 2) {
        let ny = n.div_ceil(nx);
        let (sx, sy) = (w / nx as f64, h / ny as f64);
        for tri in [false, true] {
            if tri && ny % 2 == 1 {
                continue; // a triangular lattice needs an even number of rows to be periodic
            }
            // Triangular: same row, adjacent (shifted) row, next same-shift row.
            let dmin = if tri {
                sx.min((0.25 * sx * sx + sy * sy).sqrt()).min(2.0 * sy)
            } else {
                sx.min(sy)
            };
            if best.is_none_or(|b| dmin > b.0) {
                best = Some((dmin, nx, ny, tri));
            }
        }
    }
    let (dmin, nx, ny, tri) = best.expect("at least one lattice");
    if dmin <= 1.0 + 1e-9 {
        return Err(EngineError::Placement(format!(
            "{n} disks do not fit on a lattice in a {w} x {h} box (nearest distance {dmin:.4}); use start.kind = \"random\" or a larger box"
        )));
    }
    let (sx, sy) = (w / nx as f64, h / ny as f64);
    let mut r = Vec::with_capacity(n);
    'rows: for row in 0..ny {
        for col in 0..nx {
            if r.len() == n {
                break 'rows;
            }
            let shift = if tri && row % 2 == 1 { 0.5 * sx } else { 0.0 };
            r.push(Vec2::new(
                (col as f64 + 0.5) * sx + shift,
                (row as f64 + 0.5) * sy,
            ));
        }
    }
    Ok(r)
}

/// Random sequential addition, checked against a coarse grid.
fn random(res: &Resolved, periodic: bool, rng: &mut Rng) -> Result<Vec<Vec2>, EngineError> {
    let w = res.width;
    let (y_lo, h) = if periodic {
        (0.0, res.height)
    } else {
        // A loose random bed: packing fraction about 0.35 from the floor up.
        let h = (res.n as f64 * std::f64::consts::PI / 4.0 / 0.35 / w).max(1.0);
        (0.5, h.min(res.height - 0.5).max(0.0))
    };
    let nx = (w.floor() as usize).max(1);
    let ny = ((h.max(1.0)).ceil() as usize).max(1);
    let (cw, ch) = (w / nx as f64, h.max(1.0) / ny as f64);
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
    let mut r: Vec<Vec2> = Vec::with_capacity(res.n);
    let max_attempts = 1000 * res.n + 10_000;
    let mut attempts = 0;
    while r.len() < res.n {
        attempts += 1;
        if attempts > max_attempts {
            return Err(EngineError::Placement(format!(
                "random placement placed only {} of {} disks; use start.kind = \"lattice\"",
                r.len(),
                res.n
            )));
        }
        let p = Vec2::new(
            sample_unit_open(rng) * w % w,
            y_lo + sample_unit_open(rng) * h,
        );
        let cx = ((p.x / cw) as usize).min(nx - 1);
        let cy = (((p.y - y_lo) / ch) as usize).min(ny - 1);
        let mut ok = true;
        'check: for dy in -1i64..=1 {
            let y = cy as i64 + dy;
            let y = if periodic {
                y.rem_euclid(ny as i64)
            } else if y < 0 || y >= ny as i64 {
                continue;
            } else {
                y
            };
            for dx in -1i64..=1 {
                let x = (cx as i64 + dx).rem_euclid(nx as i64);
                for &k in &grid[y as usize * nx + x as usize] {
                    let mut d = p - r[k as usize];
                    d.x -= w * (d.x / w).round();
                    if periodic {
                        d.y -= res.height * (d.y / res.height).round();
                    }
                    if d.norm_squared() < 1.0 + 1e-6 {
                        ok = false;
                        break 'check;
                    }
                }
            }
        }
        if ok {
            grid[cy * nx + cx].push(r.len() as u32);
            r.push(p);
        }
    }
    Ok(r)
}

/// Disks of an earlier run's state, synchronised to its time.
fn from_state(ck: &Checkpoint, res: &Resolved) -> Result<Placement, EngineError> {
    if ck.n != res.n || ck.disks.len() != res.n {
        return Err(EngineError::State(format!(
            "the state has {} disks, the scene {}",
            ck.disks.len(),
            res.n
        )));
    }
    if (ck.width - res.width).abs() > 1e-12 * res.width {
        return Err(EngineError::State(format!(
            "the state's width is {}, the scene's {}",
            ck.width, res.width
        )));
    }
    let g = ck.g;
    let mut r = Vec::with_capacity(res.n);
    let mut v = Vec::with_capacity(res.n);
    for d in &ck.disks {
        let dt = ck.local_time - d.t;
        let mut p = Vec2::new(d.r[0] + d.v[0] * dt, d.r[1] + (d.v[1] - 0.5 * g * dt) * dt);
        p.x = p.x.rem_euclid(res.width);
        if ck.height.is_some()
            && res.height.is_finite()
            && !ck.disks.is_empty()
            && periodic_state(ck)
        {
            p.y = p.y.rem_euclid(res.height);
        }
        if res.height.is_finite() && p.y > res.height + 1e-9 && ck.height.is_some() {
            return Err(EngineError::State(
                "a disk of the state lies above the scene's box".into(),
            ));
        }
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(EngineError::State(
                "the state holds a non-finite position".into(),
            ));
        }
        r.push(p);
        v.push(Vec2::new(d.v[0], d.v[1] - g * dt));
    }
    Ok(Placement { r, v })
}

/// True if the state comes from a periodic box (no gravity, finite height).
fn periodic_state(ck: &Checkpoint) -> bool {
    ck.g == 0.0 && ck.periodic_y
}

//! Initial configurations: loose lattices, random placement, or a state.

use edisks_bath::{Rng, sample_gaussian, sample_unit_open};
use edisks_geometry::Vec2;

use crate::{Checkpoint, EngineError, Resolved, Scene, StartKind};

/// Positions and velocities to start from.
pub(crate) struct Placement {
    pub r: Vec<Vec2>,
    pub v: Vec<Vec2>,
}

/// A configuration given by the caller (`start.kind = "xyz"`): disk
/// centres in reduced units, and velocities or none (then drawn as for a
/// lattice, Maxwellian at `start.temperature`).
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// Centres, in the order of the disks.
    pub r: Vec<Vec2>,
    /// Velocities, one per disk, if given.
    pub v: Option<Vec<Vec2>>,
}

/// What a build starts from, besides the scene's own placements.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Given<'a> {
    /// Nothing: the scene's lattice or random placement.
    Nothing,
    /// An earlier run's state.
    State(&'a Checkpoint),
    /// A configuration the caller read.
    Configuration(&'a Configuration),
}

/// Makes the initial state of `scene`, drawing from `rng`.
pub(crate) fn place(
    scene: &Scene,
    res: &Resolved,
    start: Given<'_>,
    rng: &mut Rng,
) -> Result<Placement, EngineError> {
    let periodic = res.height.is_finite() && scene.domain.kind == crate::BoxKind::Periodic;
    let mut given_v = None;
    let r = match (scene.start.kind, start) {
        (_, Given::State(ck)) => return from_state(ck, res),
        (_, Given::Configuration(c)) => {
            check_configuration(c, res, periodic)?;
            given_v = c.v.clone();
            c.r.clone()
        }
        (StartKind::State, Given::Nothing) => {
            return Err(EngineError::State(
                "start.kind = \"state\" but no state was given".into(),
            ));
        }
        (StartKind::Xyz, Given::Nothing) => {
            return Err(EngineError::State(
                "start.kind = \"xyz\" but no configuration was given".into(),
            ));
        }
        (StartKind::Lattice, Given::Nothing) => {
            if periodic {
                periodic_lattice(res)?
            } else {
                column_lattice(res, scene.start.spacing)?
            }
        }
        (StartKind::Random, Given::Nothing) => random(res, periodic, rng)?,
    };
    if let Some(v) = given_v {
        return Ok(Placement { r, v });
    }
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
    // Rows are ceil(h) to a height h, so they may be lower than a diameter
    // (columns, floor(w), never are): look as many rows away as a diameter
    // spans. Only placements closer than the check's own margin (1 + 5e-7)
    // to a disk two rows away are refused in addition, so a start that was
    // valid before is drawn the same unless it had such a pair.
    let reach_y = (1.0 / ch).ceil() as i64;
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
        'check: for dy in -reach_y..=reach_y {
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

/// Refuses a configuration that does not fit the box, naming the disks
/// (ids from 1, in the file's order): wrong count, non-finite values, a
/// centre outside the box or below the floor contact, overlapping pairs.
fn check_configuration(
    c: &Configuration,
    res: &Resolved,
    periodic: bool,
) -> Result<(), EngineError> {
    let fail = |m: String| Err(EngineError::State(m));
    if c.r.len() != res.n {
        return fail(format!(
            "the configuration has {} disks, the scene {} (box.n or box.layers)",
            c.r.len(),
            res.n
        ));
    }
    if let Some(v) = &c.v
        && let Some(i) = v.iter().position(|v| !(v.x.is_finite() && v.y.is_finite()))
    {
        return fail(format!("disk {} has a non-finite velocity", i + 1));
    }
    if c.v.as_ref().is_some_and(|v| v.len() != c.r.len()) {
        return fail("the configuration has more or fewer velocities than disks".into());
    }
    let floor = if periodic {
        0.0
    } else {
        crate::boundary::FLOOR_Y
    };
    let top = if res.height.is_finite() {
        res.height
    } else {
        f64::INFINITY
    };
    for (i, p) in c.r.iter().enumerate() {
        let id = i + 1;
        if !(p.x.is_finite() && p.y.is_finite()) {
            return fail(format!("disk {id} has a non-finite position"));
        }
        if !(0.0..res.width).contains(&p.x) {
            return fail(format!(
                "disk {id} at x = {} is outside the box (0 <= x < {})",
                p.x, res.width
            ));
        }
        if p.y < floor - 1e-9 {
            return fail(format!(
                "disk {id} at y = {} is below the floor (centres at y >= {floor})",
                p.y
            ));
        }
        if p.y > top + 1e-9 {
            return fail(format!(
                "disk {id} at y = {} is above the box (centres at y <= {top})",
                p.y
            ));
        }
    }
    if let Some((a, b, d)) = first_overlap(&c.r, res.width, periodic.then_some(res.height)) {
        return fail(format!(
            "disks {} and {} overlap (centres {d:.12} d apart, 1 - {:.1e}); \
             a file written with few digits (ASE writes 8 decimals) rounds touching \
             disks into overlap: write at least 12 significant digits",
            a + 1,
            b + 1,
            1.0 - d
        ));
    }
    Ok(())
}

/// The first overlapping pair (by the lower index) and its distance, found
/// on a grid of unit cells (O(N)); x periodic, y periodic when `height`.
fn first_overlap(r: &[Vec2], width: f64, height: Option<f64>) -> Option<(usize, usize, f64)> {
    use std::collections::HashMap;
    let cell = |p: &Vec2| (p.x.floor() as i64, p.y.floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in r.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i);
    }
    let (nx, ny) = (width.ceil() as i64, height.map(|h| h.ceil() as i64));
    let mut found: Option<(usize, usize, f64)> = None;
    for (i, p) in r.iter().enumerate() {
        let (cx, cy) = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                let (mut kx, mut ky) = (cx + dx, cy + dy);
                kx = kx.rem_euclid(nx);
                if let Some(ny) = ny {
                    ky = ky.rem_euclid(ny);
                }
                for &j in grid.get(&(kx, ky)).map_or(&[][..], Vec::as_slice) {
                    if j <= i {
                        continue;
                    }
                    let mut d = r[j] - p;
                    d.x -= width * (d.x / width).round();
                    if let Some(h) = height {
                        d.y -= h * (d.y / h).round();
                    }
                    let dist = d.norm();
                    if dist < 1.0 - 1e-9 && found.is_none_or(|f| (i, j) < (f.0, f.1)) {
                        found = Some((i, j, dist));
                    }
                }
            }
        }
    }
    found
}

/// True if the state comes from a periodic box (no gravity, finite height).
fn periodic_state(ck: &Checkpoint) -> bool {
    ck.g == 0.0 && ck.periodic_y
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column of 4 x 2 = 8 disks, and a loose configuration of them.
    fn column() -> (Scene, Resolved, Vec<Vec2>) {
        let scene = Scene::column(4.0, 2.0, 25.0, 0.9);
        let res = scene.resolve().unwrap().geometry();
        let r = (0..8)
            .map(|k| Vec2::new(0.5 + (k % 4) as f64, 0.6 + 1.5 * (k / 4) as f64))
            .collect();
        (scene, res, r)
    }

    fn refusal(r: Vec<Vec2>, v: Option<Vec<Vec2>>) -> String {
        let (_, res, _) = column();
        match check_configuration(&Configuration { r, v }, &res, false) {
            Err(EngineError::State(m)) => m,
            other => panic!("not refused: {other:?}"),
        }
    }

    #[test]
    fn a_configuration_that_fits_is_placed_as_given_with_drawn_velocities() {
        let (scene, res, r) = column();
        let c = Configuration {
            r: r.clone(),
            v: None,
        };
        let mut rng = edisks_bath::rng_from_seed(1);
        let p = place(&scene, &res, Given::Configuration(&c), &mut rng).unwrap();
        assert_eq!(p.r, r);
        assert_eq!(p.v.len(), 8);
        let v = vec![Vec2::new(1.0, 2.0); 8];
        let c = Configuration {
            r,
            v: Some(v.clone()),
        };
        let p = place(&scene, &res, Given::Configuration(&c), &mut rng).unwrap();
        assert_eq!(p.v, v);
    }

    #[test]
    fn a_configuration_that_does_not_fit_names_its_disks() {
        let (_, _, r) = column();
        let mut over = r.clone();
        over[6] = Vec2::new(over[1].x + 0.3, over[1].y + 0.2);
        assert!(refusal(over, None).starts_with("disks 2 and 7 overlap"));
        // Across the periodic side walls too.
        let mut wrap = r.clone();
        wrap[0] = Vec2::new(0.1, 0.6);
        wrap[3] = Vec2::new(3.8, 0.6);
        assert!(refusal(wrap, None).starts_with("disks 1 and 4 overlap"));
        let mut low = r.clone();
        low[4].y = 0.2;
        assert!(refusal(low, None).starts_with("disk 5 at y = 0.2 is below the floor"));
        let mut out = r.clone();
        out[2].x = 4.0;
        assert!(refusal(out, None).starts_with("disk 3 at x = 4 is outside the box"));
        assert!(
            refusal(r[..7].to_vec(), None)
                .starts_with("the configuration has 7 disks, the scene 8")
        );
        let mut nan = vec![Vec2::zeros(); 8];
        nan[5].x = f64::NAN;
        assert_eq!(refusal(r, Some(nan)), "disk 6 has a non-finite velocity");
    }
}

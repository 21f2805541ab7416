//! From a scene to a running system: the one place where the scene's
//! choices become type parameters.

use edisks_bath::{InelasticWall, MaxwellWall, Rng, SpecularWall, ThermalWall, rng_from_seed};
use edisks_geometry::{Field, Gravity, NoField};

use crate::boundary::{Boundary, Column, FloorRule, PeriodicBox};
use crate::cells::Grid;
use crate::disks::Disks;
use crate::init::{Configuration, Given, Placement, place};
use crate::rules::{CollisionRule, Elastic, Inelastic, Tc};
use crate::system::System;
use crate::{
    CHECKPOINT_FORMAT, Checkpoint, EngineError, FloorSpec, Observer, Resolved, ResolvedScene,
    Simulation, SystemInfo, ToResolved, TopSpec,
};

/// Cells in a column's grid, at most, per disk: above the grid the top row's
/// cells extend to infinity, so this bounds memory without losing contacts.
const COLUMN_CELLS_PER_DISK: f64 = 16.0;

/// Last-collision time of a disk that never collided: finite, so that
/// checkpoints stay valid JSON, and far enough in the past for any t_c.
const NEVER_COLLIDED: f64 = -1e300;

struct Parts<O> {
    res: Resolved,
    disks: Disks,
    rng: Rng,
    observer: O,
    info: SystemInfo,
    scene: ResolvedScene,
    resume: Option<Checkpoint>,
}

/// Builds a system from a scene (a [`ResolvedScene`], or a
/// [`crate::Scene`] resolved here) and, optionally, a state to start from.
pub fn build<S: ToResolved + ?Sized, O: Observer + Send + 'static>(
    scene: &S,
    start: Option<&Checkpoint>,
    observer: O,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let given = start.map_or(Given::Nothing, Given::State);
    build_given(scene.to_resolved()?.into_owned(), given, observer)
}

/// Builds a system of `scene` whose disks start as `configuration` says
/// (`start.kind = "xyz"`: the caller has read the file). A configuration
/// that does not fit the box is refused with the disks it concerns.
pub fn build_from<S: ToResolved + ?Sized, O: Observer + Send + 'static>(
    scene: &S,
    configuration: &Configuration,
    observer: O,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let scene = scene.to_resolved()?.into_owned();
    build_given(scene, Given::Configuration(configuration), observer)
}

fn build_given<O: Observer + Send + 'static>(
    scene: ResolvedScene,
    start: Given<'_>,
    observer: O,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let res = scene.geometry();
    let mut rng = rng_from_seed(scene.scene().run.seed);
    let Placement { r, v } = place(scene.scene(), &res, start, &mut rng)?;
    let disks = Disks::new(
        &r,
        &v,
        &vec![0.0; res.n],
        vec![0; res.n],
        &vec![u32::MAX; res.n],
    );
    // Copied into the disks: freed before the queue is built, which is the
    // peak of a build (32 bytes per disk less).
    drop((r, v));
    let parts = Parts {
        res,
        disks,
        rng,
        observer,
        info: scene.info(),
        scene,
        resume: None,
    };
    let sim = dispatch(parts)?;
    let a = sim.audit();
    if a.min_pair_distance < 1.0 - 1e-9 || a.floor_penetration < -1e-9 || !a.all_finite {
        return Err(EngineError::State(format!(
            "the initial state overlaps: closest pair at {:.12} d, lowest centre {:.3e} below the floor contact",
            a.min_pair_distance,
            (-a.floor_penetration).max(0.0)
        )));
    }
    Ok(sim)
}

/// Continues from a checkpoint of the same scene, bit for bit.
pub fn restore<S: ToResolved + ?Sized, O: Observer + Send + 'static>(
    scene: &S,
    ck: &Checkpoint,
    observer: O,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let resolved = scene.to_resolved()?.into_owned();
    let (res, info, scene) = (resolved.geometry(), resolved.info(), resolved.scene());
    if ck.format != CHECKPOINT_FORMAT {
        return Err(EngineError::State(format!(
            "checkpoint format {} (this program reads {CHECKPOINT_FORMAT})",
            ck.format
        )));
    }
    let matches = ck.n == res.n
        && ck.disks.len() == res.n
        && ck.width == res.width
        && ck.g == res.g
        && ck.restitution == scene.collisions.restitution
        && ck.periodic_y == info.periodic_y
        && ck.height == res.height.is_finite().then_some(res.height);
    if !matches {
        return Err(EngineError::State(
            "the checkpoint does not belong to this scene (n, box, gravity or restitution differ)"
                .into(),
        ));
    }
    if scene.collisions.tc.is_some() != ck.last_collision.is_some() {
        return Err(EngineError::State(
            "the checkpoint and the scene disagree on the TC model".into(),
        ));
    }
    let finite = ck
        .disks
        .iter()
        .all(|d| d.r.iter().chain(&d.v).chain([&d.t]).all(|x| x.is_finite()));
    let disks = Disks::from_states(&ck.disks);
    if !finite {
        return Err(EngineError::State(
            "the checkpoint holds non-finite values".into(),
        ));
    }
    let parts = Parts {
        res,
        disks,
        rng: ck.rng.restore(),
        observer,
        info,
        scene: resolved,
        // What the rest of the build reads of the checkpoint: not its
        // disks (a copy of them was 56 bytes per disk at the peak).
        resume: Some(Checkpoint {
            last_collision: ck.last_collision.clone(),
            ..ck.head()
        }),
    };
    dispatch(parts)
}

fn dispatch<O: Observer + Send + 'static>(
    p: Parts<O>,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    if p.res.g > 0.0 {
        with_field(Gravity { g: p.res.g }, p)
    } else {
        with_field(NoField, p)
    }
}

fn with_field<F: Field, O: Observer + Send + 'static>(
    field: F,
    p: Parts<O>,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    if p.info.periodic_y {
        return with_boundary(field, PeriodicBox, p);
    }
    let wall_err = |e: edisks_bath::WallError| {
        EngineError::Scene(crate::SceneError::OutOfRange {
            key: "box.floor".into(),
            value: e.to_string(),
            allowed: "see the floor rule's documentation".into(),
        })
    };
    let floor = match p.scene.scene().domain.floor {
        FloorSpec::Thermal { temperature } => {
            FloorRule::Thermal(ThermalWall::new(temperature).map_err(wall_err)?)
        }
        FloorSpec::Specular => FloorRule::Specular(SpecularWall),
        FloorSpec::Inelastic { restitution } => {
            FloorRule::Inelastic(InelasticWall::new(restitution).map_err(wall_err)?)
        }
        FloorSpec::Maxwell {
            temperature,
            accommodation,
        } => FloorRule::Maxwell(MaxwellWall::new(temperature, accommodation).map_err(wall_err)?),
    };
    let lid = match p.scene.scene().domain.top {
        TopSpec::Open => None,
        TopSpec::Lid { height } => Some(height),
    };
    with_boundary(field, Column { floor, lid }, p)
}

fn with_boundary<F: Field, B: Boundary, O: Observer + Send + 'static>(
    field: F,
    boundary: B,
    p: Parts<O>,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let r = p.scene.scene().collisions.restitution;
    match p.scene.scene().collisions.tc {
        Some(tc) => {
            let last = match &p.resume {
                Some(ck) => ck.last_collision.clone().unwrap_or_default(),
                None => vec![NEVER_COLLIDED; p.res.n],
            };
            finish(field, boundary, Tc { r, tc, last }, p)
        }
        None if r == 1.0 => finish(field, boundary, Elastic, p),
        None => finish(field, boundary, Inelastic { r }, p),
    }
}

fn finish<F: Field, B: Boundary, C: CollisionRule, O: Observer + Send + 'static>(
    field: F,
    boundary: B,
    rule: C,
    p: Parts<O>,
) -> Result<Box<dyn Simulation<O>>, EngineError> {
    let Parts {
        res,
        mut disks,
        rng,
        observer,
        info,
        scene,
        resume,
    } = p;
    // A dilute or very wide box gets larger cells, so that the grid never
    // holds more than a few cells per disk (memory stays O(N)).
    let budget = COLUMN_CELLS_PER_DISK * res.n as f64 + 1024.0;
    let area = if info.periodic_y {
        res.width * res.height
    } else {
        res.width
    };
    let cell_size = scene.scene().run.cell_size.max(if info.periodic_y {
        (area / budget).sqrt()
    } else {
        area / budget
    });
    let grid_height = if info.periodic_y {
        res.height
    } else {
        // Cover the bed and a generous atmosphere, within the cell budget.
        let nx = (res.width / cell_size).floor().max(1.0);
        let budget_rows = (COLUMN_CELLS_PER_DISK * res.n as f64 / nx).max(4.0);
        let bed = res.n as f64 / res.width + 2.0;
        let wanted = (bed * 4.0 + 10.0 * (1.0 / res.g.max(1e-300)).min(1e4)).max(8.0);
        let mut h = wanted.min(budget_rows * (res.width / nx));
        if res.height.is_finite() {
            h = h.min(res.height + 1.0);
        }
        h.max(2.0)
    };
    let periodic_height = info.periodic_y.then_some(res.height);
    let mut grid = Grid::new(res.width, periodic_height, grid_height, cell_size);
    for i in 0..disks.len() {
        let cell = if resume.is_none() {
            grid.cell_of(disks.d[i].r)
        } else {
            disks.d[i].cell
        };
        if cell as usize >= (grid.nx * grid.ny) as usize {
            return Err(EngineError::State(format!(
                "disk {i} lies in cell {cell} outside the grid"
            )));
        }
        disks.link(grid.head_mut(cell), i as u32, cell);
    }
    let sys = System::assemble(
        field,
        boundary,
        rule,
        observer,
        disks,
        grid,
        rng,
        info,
        scene.scene().collisions.restitution,
        scene.scene().run.rebase_interval,
        resume.as_ref(),
    );
    Ok(Box::new(sys))
}

//! Property tests of the engine's exactness on random small scenes (N 1-50,
//! random restitution, Lambda or g, box, floor and top rules, start kind,
//! TC guard, re-basing interval, cell size and seed): no overlap and no
//! disk through a wall, finite states, energy and momentum ledgers closing
//! (checked by the engine's audit and, independently, from its snapshot),
//! a checkpoint round trip (JSON) that continues bit for bit, elastic
//! periodic boxes keeping their kinetic energy to round-off, and invalid
//! scenes refused with an error rather than a panic.
//!
//! Proptest runs from a fixed seed and writes no regression files, so every
//! run checks the same cases.

use std::f64::consts::PI;

use edisks_engine::{
    BoxKind, BoxSpec, Checkpoint, CollisionSpec, EngineError, FloorSpec, GravitySpec, Limits,
    RunSpec, SLOWEST_COLLISION, Scene, Simulation, StartKind, StartSpec, Stop, TopSpec, build,
    restore,
};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

// ------------------------------------------------------------- config

/// A deterministic config: fixed seed, no regression files.
fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        // Each case runs a simulation: keep shrinking bounded.
        max_shrink_iters: 256,
        // A lattice that does not fit a small random box is skipped.
        max_global_rejects: 4 * cases,
        ..ProptestConfig::default()
    }
}

/// Closest approach allowed between two centres (d = 1), and how far a
/// centre may be past a wall contact: round-off, never more.
const CONTACT_TOL: f64 = 1e-9;
/// Relative error allowed of the ledgers (the audit's and ours).
const LEDGER_TOL: f64 = 1e-9;

// ------------------------------------------------------------- strategies

/// `10^e` with `e` uniform in `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..=hi).prop_map(|e| 10f64.powf(e))
}

/// Restitution in [0.5, 1], exactly 1 one time in four.
fn restitution() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(1.0), 3 => 0.5..1.0f64]
}

/// The TC guard: absent three times in four.
fn tc() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![3 => Just(None), 1 => log_uniform(-6.0, -3.0).prop_map(Some)]
}

fn start_spec() -> impl Strategy<Value = StartSpec> {
    (
        prop_oneof![Just(StartKind::Lattice), Just(StartKind::Random)],
        log_uniform(-0.7, 0.5),
        1.02..1.6f64,
    )
        .prop_map(|(kind, temperature, spacing)| StartSpec {
            kind,
            temperature,
            spacing,
            file: None,
            frame: None,
        })
}

/// Seed, a re-basing interval from 0.05 (re-bases often) to 100 (the
/// default), and a cell edge of 1 (the default) or larger.
fn run_spec() -> impl Strategy<Value = RunSpec> {
    (
        any::<u64>(),
        log_uniform(-1.3, 2.0),
        prop_oneof![3 => Just(1.0), 1 => 1.0..3.0f64],
    )
        .prop_map(|(seed, rebase_interval, cell_size)| RunSpec {
            seed,
            rebase_interval,
            cell_size,
            ..RunSpec::default()
        })
}

/// A periodic box of 1-50 disks at packing fraction 0.02-0.45 (before the
/// 2.05 x 2.05 minimum), aspect ratio 1/2-2, no field.
fn periodic_scene_with(r: impl Strategy<Value = f64>) -> impl Strategy<Value = Scene> {
    (
        1usize..=50,
        log_uniform(-1.7, -0.35),
        log_uniform(-0.3, 0.3),
        r,
        tc(),
        start_spec(),
        run_spec(),
    )
        .prop_map(|(n, phi, aspect, restitution, tc, start, run)| {
            let area = n as f64 * PI / 4.0 / phi;
            // Sides of at least 2 (the engine's minimum), but not exactly
            // 2: two disks would then close a straight ring around the box,
            // which an inelastic box collapses onto (a jammed ring; the
            // engine reports it after 2^20 events, far beyond these runs).
            let w = (area * aspect).sqrt().max(2.05);
            let h = (area / w).max(2.05);
            Scene {
                domain: BoxSpec {
                    kind: BoxKind::Periodic,
                    width: Some(w),
                    height: Some(h),
                    n: Some(n),
                    layers: None,
                    packing_fraction: None,
                    floor: FloorSpec::default(),
                    top: TopSpec::Open,
                },
                gravity: None,
                collisions: CollisionSpec { restitution, tc },
                start,
                run,
            }
        })
}

fn periodic_scene() -> impl Strategy<Value = Scene> {
    periodic_scene_with(restitution())
}

/// The field of a column: Lambda over 0.5-10^4 (mostly below 100, where
/// a bed forms), or g over 10^-4-2, or none
/// (as an absent section or as g = 0; the column then gets a lid).
fn column_gravity() -> impl Strategy<Value = Option<GravitySpec>> {
    prop_oneof![
        3 => log_uniform(-0.3, 2.0).prop_map(|l| Some(GravitySpec { g: None, lambda: Some(l) })),
        1 => log_uniform(2.0, 4.0).prop_map(|l| Some(GravitySpec { g: None, lambda: Some(l) })),
        1 => log_uniform(-4.0, 0.3).prop_map(|g| Some(GravitySpec { g: Some(g), lambda: None })),
        1 => Just(None),
        1 => Just(Some(GravitySpec { g: Some(0.0), lambda: None })),
    ]
}

fn floor_spec() -> impl Strategy<Value = FloorSpec> {
    prop_oneof![
        3 => log_uniform(-0.3, 0.3).prop_map(|temperature| FloorSpec::Thermal { temperature }),
        1 => Just(FloorSpec::Specular),
        1 => (0.5..=1.0f64).prop_map(|restitution| FloorSpec::Inelastic { restitution }),
        1 => (log_uniform(-0.3, 0.3), 0.2..=1.0f64).prop_map(|(temperature, accommodation)| {
            FloorSpec::Maxwell { temperature, accommodation }
        }),
    ]
}

/// A column of 1-50 disks, 2.05-20 wide, with any floor rule, open or lidded.
///
/// Generated so that the dynamics is well defined for thousands of events:
/// an open top needs gravity and a lid is set high enough for the start;
/// under gravity a floor that takes energy out but puts none in (an
/// inelastic floor, or inelastic disks over a specular one) lets the bed
/// come to rest on it, an infinity of ever shorter bounces (inelastic
/// collapse, which the engine reports rather than runs), so there the
/// inelastic floor becomes elastic, and inelastic disks over a specular
/// floor get the TC guard; so does a bed tall and inelastic enough to
/// collapse over any floor.
fn column_scene() -> impl Strategy<Value = Scene> {
    (
        // Not exactly 2 wide: see `periodic_scene_with`.
        (1usize..=50, 2.05..20.0f64, column_gravity(), floor_spec()),
        (any::<bool>(), log_uniform(-1.0, 1.5)),
        (restitution(), tc(), start_spec(), run_spec()),
    )
        .prop_map(
            |((n, w, gravity, mut floor), (lid, extra), (restitution, mut tc, start, run))| {
                let g = match &gravity {
                    Some(GravitySpec { g: Some(g), .. }) => *g,
                    Some(GravitySpec {
                        lambda: Some(l), ..
                    }) => 1.0 / l,
                    _ => 0.0,
                };
                let top = if lid || g == 0.0 {
                    // Above the lattice start and the random start's bed.
                    let per_row = (w / start.spacing).floor().max(1.0);
                    let rows = (n as f64 / per_row).ceil();
                    let lattice_top = 0.5 * (start.spacing + 1.0) + (rows - 1.0) * start.spacing;
                    let bed = (n as f64 * PI / 4.0 / 0.35 / w).max(1.0);
                    TopSpec::Lid {
                        height: lattice_top.max(bed + 1.5) + extra,
                    }
                } else {
                    TopSpec::Open
                };
                // A tall inelastic bed (or a long narrow channel) collapses
                // (Bernu and Mazighi: roughly when layers (1 - r) exceed 1).
                if n as f64 / w * (1.0 - restitution) > 1.0 && tc.is_none() {
                    tc = Some(1e-4);
                }
                if g > 0.0 {
                    if let FloorSpec::Inelastic { restitution } = &mut floor {
                        *restitution = 1.0;
                    }
                    if matches!(floor, FloorSpec::Specular | FloorSpec::Inelastic { .. })
                        && restitution < 1.0
                        && tc.is_none()
                    {
                        tc = Some(1e-4);
                    }
                }
                Scene {
                    domain: BoxSpec {
                        kind: BoxKind::Column,
                        width: Some(w),
                        height: None,
                        n: Some(n),
                        layers: None,
                        packing_fraction: None,
                        floor,
                        top,
                    },
                    gravity,
                    collisions: CollisionSpec { restitution, tc },
                    start,
                    run,
                }
            },
        )
}

/// Either kind of box.
fn small_scene() -> impl Strategy<Value = Scene> {
    prop_oneof![periodic_scene(), column_scene()]
}

// ------------------------------------------------------------- helpers

/// Builds the scene, or rejects the case if its start does not fit (a
/// lattice in a small box can be too tight whatever the packing fraction)
/// or hits the known overlap of random starts: any other error fails the
/// property.
fn build_or_reject(scene: &Scene) -> Result<Box<dyn Simulation<()>>, TestCaseError> {
    match build(scene, None, ()) {
        Ok(sim) => Ok(sim),
        Err(EngineError::Placement(m)) => Err(TestCaseError::reject(m)),
        Err(e) => Err(TestCaseError::fail(format!("valid scene refused: {e}"))),
    }
}

fn events(n: u64) -> Limits {
    Limits {
        max_events: n,
        ..Limits::default()
    }
}

/// Lid centre height of a column (infinity for an open one).
fn lid_of(scene: &Scene) -> f64 {
    match scene.domain.top {
        TopSpec::Lid { height } if scene.domain.kind == BoxKind::Column => height,
        _ => f64::INFINITY,
    }
}

/// Sum of the disks' speeds now: the momentum scale.
fn speed_sum(sim: &dyn Simulation<()>) -> f64 {
    let (_, v, _) = sim.snapshot();
    v.iter().map(|u| u.x.hypot(u.y)).sum()
}

/// Checks the state now, from the audit and independently from the
/// snapshot: finite, no pair closer than a diameter (nearest periodic
/// image), no centre past the floor or lid contact, positions wrapped into
/// the box, and E(t) = E(0) + inputs - dissipated, P(t) = P(0) + impulses.
///
/// `speeds0` is [`speed_sum`] at the start. The momentum ledger is judged
/// against the larger of the speeds then and now: a dissipative system that
/// cools by many decades keeps the round-off of its early collisions (and
/// of the start's zero mean) in P, which is then large next to the current
/// speeds alone. The audit's own figure is scaled by the current speeds
/// only, so it is checked while they are within a factor 1000 of the start
/// (see the ignored `the_audit_s_momentum_error_stays_small_in_a_cooled_box`).
fn check_sound(sim: &dyn Simulation<()>, scene: &Scene, speeds0: f64) -> Result<(), TestCaseError> {
    let info = sim.info();
    let a = sim.audit();
    prop_assert!(a.all_finite, "audit: non-finite state");
    prop_assert!(
        a.min_pair_distance >= 1.0 - CONTACT_TOL,
        "audit: overlap, closest pair at {:.15}",
        a.min_pair_distance
    );
    prop_assert!(
        a.floor_penetration >= -CONTACT_TOL,
        "audit: a centre {:e} inside the floor",
        -a.floor_penetration
    );
    prop_assert!(
        a.energy_ledger_error < LEDGER_TOL,
        "audit: energy ledger off by {:e}",
        a.energy_ledger_error
    );
    let (r, v, _) = sim.snapshot();
    let speeds: f64 = v.iter().map(|u| u.x.hypot(u.y)).sum();
    if speeds >= 1e-3 * speeds0 {
        prop_assert!(
            a.momentum_ledger_error < LEDGER_TOL,
            "audit: momentum ledger off by {:e}",
            a.momentum_ledger_error
        );
    }

    prop_assert_eq!(r.len(), info.n);
    let (w, h, g) = (info.width, info.height, info.g);
    for (i, (p, u)) in r.iter().zip(&v).enumerate() {
        prop_assert!(
            p.x.is_finite() && p.y.is_finite() && u.x.is_finite() && u.y.is_finite(),
            "disk {} non-finite: r = {:?}, v = {:?}",
            i,
            p,
            u
        );
        prop_assert!(
            (0.0..w).contains(&p.x),
            "disk {} x = {} outside [0, {})",
            i,
            p.x,
            w
        );
        if info.periodic_y {
            prop_assert!(
                (0.0..h).contains(&p.y),
                "disk {} y = {} outside [0, {})",
                i,
                p.y,
                h
            );
        } else {
            prop_assert!(
                p.y >= 0.5 - CONTACT_TOL,
                "disk {} below the floor: {}",
                i,
                p.y
            );
            prop_assert!(
                p.y <= lid_of(scene) + CONTACT_TOL,
                "disk {} above the lid: {} > {}",
                i,
                p.y,
                lid_of(scene)
            );
        }
    }
    let mut closest = f64::INFINITY;
    for i in 0..r.len() {
        for j in i + 1..r.len() {
            let mut dx = r[i].x - r[j].x;
            dx -= w * (dx / w).round();
            let mut dy = r[i].y - r[j].y;
            if info.periodic_y {
                dy -= h * (dy / h).round();
            }
            closest = closest.min(dx.hypot(dy));
        }
    }
    prop_assert!(
        closest >= 1.0 - CONTACT_TOL,
        "snapshot: overlap, closest pair at {:.15}",
        closest
    );

    let l = sim.ledger();
    let energy: f64 = r
        .iter()
        .zip(&v)
        .map(|(p, u)| 0.5 * (u.x * u.x + u.y * u.y) + g * p.y)
        .sum();
    let expected = l.initial_energy + l.floor_input + l.lid_input - l.dissipated;
    let scale = energy
        .abs()
        .max(l.initial_energy.abs())
        .max(l.floor_input.abs())
        .max(l.dissipated.abs());
    prop_assert!(
        (energy - expected).abs() <= LEDGER_TOL * scale,
        "snapshot: E = {:e}, ledger says {:e} (scale {:e})",
        energy,
        expected,
        scale
    );
    let (px, py) = v.iter().fold((0.0, 0.0), |(x, y), u| (x + u.x, y + u.y));
    let ex = l.initial_momentum[0] + l.wall_impulse[0];
    let ey = l.initial_momentum[1] + l.wall_impulse[1] + l.gravity_impulse;
    let p_scale = speeds
        .max(speeds0)
        .max(l.wall_impulse[0].abs() + l.wall_impulse[1].abs())
        .max(l.gravity_impulse.abs())
        .max(f64::MIN_POSITIVE);
    prop_assert!(
        (px - ex).abs() + (py - ey).abs() <= LEDGER_TOL * p_scale,
        "snapshot: P = ({:e}, {:e}), ledger says ({:e}, {:e})",
        px,
        py,
        ex,
        ey
    );
    Ok(())
}

/// The checkpoint as JSON (float_roundtrip: distinct bits, distinct text).
fn json(ck: &Checkpoint) -> String {
    serde_json::to_string(ck).expect("a checkpoint serialises")
}

/// Relative kinetic-energy error allowed of an elastic box after
/// `collisions` collisions: 10^-12, or 4 epsilon per collision once that is
/// larger (in a box of a few disks with thousands of collisions each).
///
/// The error is not a random walk but a drift upwards: an elastic
/// collision changes the energy by exactly vn^2 (|n|^2 - 1) for the normal
/// n = dr / |dr| it computed (plus unbiased roundings of the velocities),
/// and a vector divided by its rounded length has |n|^2 - 1 = +0.17
/// epsilon on average. So E grows by about 0.6 epsilon of the pair's
/// energy per collision (measured: 0.6 epsilon E per collision at N = 3,
/// 0.1 at N = 10, 0.03 at N = 40), a pair's energy being at most E.
fn energy_tol(collisions: u64) -> f64 {
    (4.0 * f64::EPSILON * collisions as f64).max(1e-12)
}

/// Most disk-disk collisions to run a scene that cools (see [`cools`]):
/// a collision keeps at least r^2 of the kinetic energy (it loses at most
/// (1 - r^2) of the pair's energy of relative motion), so after
/// `150 / -ln r` collisions the energy is at least e^-300 ~ 1e-130 of the
/// start's and speeds stay above 1e-65, far from the 1e-154 where the
/// contact kernel underflows (the ignored
/// `a_box_cooled_below_1e_154_never_overlaps`).
fn collision_cap(scene: &Scene) -> u64 {
    if !cools(scene) {
        return u64::MAX;
    }
    let mut r = scene.collisions.restitution;
    if let FloorSpec::Inelastic { restitution } = scene.domain.floor {
        // The floor takes up to the same share of a disk's vertical energy.
        r = r.min(restitution);
    }
    let cap = 150.0 / -r.ln();
    if cap.is_finite() {
        cap as u64
    } else {
        u64::MAX
    }
}

/// True if the scene loses energy with nothing to put it back: its speeds
/// then fall by decades in a few thousand events.
fn cools(scene: &Scene) -> bool {
    let input = scene.domain.kind == BoxKind::Column
        && matches!(
            scene.domain.floor,
            FloorSpec::Thermal { .. } | FloorSpec::Maxwell { .. }
        );
    let floor_loses = scene.domain.kind == BoxKind::Column
        && matches!(scene.domain.floor, FloorSpec::Inelastic { restitution } if restitution < 1.0);
    !input && (scene.collisions.restitution < 1.0 || floor_loses)
}

/// Runs both systems to the same limits and compares them bit for bit:
/// how they stopped, time, counters, ledgers, snapshots, checkpoints.
fn advance_both(
    straight: &mut dyn Simulation<()>,
    resumed: &mut dyn Simulation<()>,
    limits: Limits,
    leg: usize,
) -> Result<(), TestCaseError> {
    let a = straight.advance(limits);
    let b = resumed.advance(limits);
    prop_assert_eq!(&a, &b, "leg {}: the runs stopped differently", leg);
    prop_assert!(a.is_ok(), "leg {}: {:?}", leg, a);
    prop_assert_eq!(straight.time().to_bits(), resumed.time().to_bits());
    prop_assert_eq!(straight.counters(), resumed.counters());
    prop_assert_eq!(straight.ledger(), resumed.ledger());
    prop_assert_eq!(
        snapshot_bits(straight),
        snapshot_bits(resumed),
        "leg {}: snapshots differ",
        leg
    );
    prop_assert_eq!(
        json(&straight.checkpoint()),
        json(&resumed.checkpoint()),
        "leg {}: checkpoints differ",
        leg
    );
    Ok(())
}

/// Positions, velocities and images of a snapshot as bits.
fn snapshot_bits(sim: &dyn Simulation<()>) -> Vec<(u64, u64, u64, u64, i64)> {
    let (r, v, img) = sim.snapshot();
    r.iter()
        .zip(&v)
        .zip(&img)
        .map(|((p, u), k)| {
            (
                p.x.to_bits(),
                p.y.to_bits(),
                u.x.to_bits(),
                u.y.to_bits(),
                *k,
            )
        })
        .collect()
}

// ------------------------------------------------------------- properties

/// Chunks of events between audits, and events per chunk.
const CHUNKS: u64 = 8;
const CHUNK: u64 = 1500;

proptest! {
    #![proptest_config(config(192, 0x5eed_0001))]

    /// Random small scenes of either box kind run thousands of events with
    /// every check of [`check_sound`] holding after each chunk, time moving
    /// forward (or, for inelastic disks without the TC guard, an inelastic
    /// collapse reported as such), the walls' and collisions' accounts of
    /// the right sign, and a periodic box (no walls) conserving its total
    /// momentum. A scene that cools without bound stops at
    /// [`collision_cap`].
    #[test]
    fn random_small_scenes_never_overlap_and_close_their_ledgers(scene in small_scene()) {
        let mut sim = build_or_reject(&scene)?;
        let speeds0 = speed_sum(sim.as_ref());
        check_sound(sim.as_ref(), &scene, speeds0)?;
        let periodic = scene.domain.kind == BoxKind::Periodic;
        let elastic = scene.collisions.restitution == 1.0;
        let (_, v0, _) = sim.snapshot();
        let p0 = v0.iter().fold((0.0, 0.0), |(x, y), u| (x + u.x, y + u.y));
        let p_scale: f64 = v0.iter().map(|u| u.x.hypot(u.y)).sum();
        let mut t = sim.time();
        let mut dissipated = 0.0;
        let cap = collision_cap(&scene);
        // Inelastic disks without the TC guard may collapse (the generator
        // keeps the obvious cases away, not every one).
        let may_collapse = scene.collisions.restitution < 1.0 && scene.collisions.tc.is_none();
        for k in 1..=CHUNKS {
            let limits = Limits {
                until_collisions: cap,
                ..events(CHUNK)
            };
            let stop = sim.advance(limits);
            let capped = stop == Ok(Stop::Collisions);
            prop_assert!(stop == Ok(Stop::Events) || capped, "chunk {}: {:?}", k, stop);
            if capped {
                prop_assert_eq!(sim.counters().collisions, cap);
            } else {
                prop_assert_eq!(sim.counters().events, k * CHUNK);
            }
            check_sound(sim.as_ref(), &scene, speeds0)?;
            if sim.time() == t && may_collapse {
                // Inelastic collapse (a ring of disks around the periodic
                // x, a stack on a nearly specular floor): the engine must
                // report it within two windows of 2^20 events, soundly.
                let stop = sim.advance(events(3 << 20));
                // A pair collapsing geometrically may first fall below the
                // precision floor, which is reported as such.
                prop_assert!(
                    matches!(
                        stop,
                        Err(EngineError::Collapse { .. } | EngineError::BelowPrecision { .. })
                    ),
                    "time stood still at {} but no collapse was reported: {:?}", t, stop
                );
                check_sound(sim.as_ref(), &scene, speeds0)?;
                return Ok(());
            }
            prop_assert!(sim.time() > t, "time stood still: {} after chunk {}", t, k);
            t = sim.time();
            let c = sim.counters();
            prop_assert!(c.tc_activations <= c.collisions);
            let l = sim.ledger();
            let e_scale = l.initial_energy.abs().max(l.floor_input.abs());
            prop_assert!(
                l.dissipated >= dissipated - energy_tol(c.collisions) * e_scale,
                "dissipation went back: {:e} -> {:e}", dissipated, l.dissipated
            );
            dissipated = l.dissipated;
            if scene.collisions.tc.is_none() {
                prop_assert_eq!(c.tc_activations, 0);
            }
            if elastic {
                if scene.collisions.tc.is_none() {
                    // The elastic rule keeps no account at all.
                    prop_assert_eq!(l.dissipated, 0.0, "an elastic scene dissipated");
                } else {
                    // The TC rule accounts every collision: round-off only
                    // (a drift, see `energy_tol`).
                    prop_assert!(
                        l.dissipated.abs() <= energy_tol(c.collisions) * e_scale,
                        "{:e} after {} collisions", l.dissipated, c.collisions
                    );
                }
            }
            // The lid is specular: v_y -> -v_y changes no energy, bit for bit.
            prop_assert_eq!(l.lid_input, 0.0);
            match scene.domain.floor {
                _ if periodic => {
                    prop_assert_eq!(l.floor_input, 0.0);
                    prop_assert_eq!(l.wall_impulse, [0.0, 0.0]);
                    prop_assert_eq!(c.floor_hits + c.lid_hits, 0);
                    let (_, v, _) = sim.snapshot();
                    let p = v.iter().fold((0.0, 0.0), |(x, y), u| (x + u.x, y + u.y));
                    prop_assert!(
                        (p.0 - p0.0).abs() + (p.1 - p0.1).abs() <= 1e-12 * p_scale,
                        "periodic box: momentum {:?} -> {:?}", p0, p
                    );
                }
                FloorSpec::Specular => prop_assert_eq!(l.floor_input, 0.0),
                FloorSpec::Inelastic { .. } => prop_assert!(l.floor_input <= 0.0),
                _ => {}
            }
            if capped {
                break;
            }
        }
    }

}

proptest! {
    #![proptest_config(config(128, 0x5eed_0004))]

    /// Runs k events, saves the checkpoint as JSON, restores it into a new
    /// system (up to three times in a row), runs both on by the same events
    /// and then to the same time, and compares them bit for bit: the
    /// checkpoints' JSON, the snapshots' bits, time, counters, ledgers.
    #[test]
    fn a_checkpoint_round_trip_continues_bit_for_bit(
        scene in small_scene(),
        first in 0u64..3000,
        legs in proptest::collection::vec((1u64..2000, 0.0..2.0f64), 1..=3),
        observe in proptest::option::of(log_uniform(-2.0, 0.5)),
    ) {
        let mut straight = build_or_reject(&scene)?;
        straight.advance(events(first)).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // The sampling clock is part of the state, so observe sometimes; but
        // not in a scene that cools without bound, where flights and hence
        // the sample grid between two events grow without bound too.
        if let Some(dt) = observe.filter(|_| !cools(&scene)) {
            straight.start_observing(dt);
        }
        let mut ck = straight.checkpoint();
        for (leg, (more, dt)) in legs.into_iter().enumerate() {
            let text = json(&ck);
            let back: Checkpoint = serde_json::from_str(&text).expect("a checkpoint parses");
            prop_assert_eq!(&json(&back), &text, "JSON round trip changed the checkpoint");
            let mut resumed = match restore(&scene, &back, ()) {
                Ok(s) => s,
                Err(e) => return Err(TestCaseError::fail(format!("restore refused: {e}"))),
            };
            prop_assert_eq!(&json(&resumed.checkpoint()), &text, "restored state differs");
            prop_assert_eq!(snapshot_bits(resumed.as_ref()), snapshot_bits(straight.as_ref()));
            advance_both(straight.as_mut(), resumed.as_mut(), events(more), leg)?;
            // To a time (the state is then synchronised to it), capped: a
            // dissipative system near collapse may crawl.
            let until = Limits {
                until_time: straight.time() + dt,
                max_events: 4000,
                ..Limits::default()
            };
            advance_both(straight.as_mut(), resumed.as_mut(), until, leg)?;
            ck = resumed.checkpoint();
        }
        prop_assert!(straight.counters().events > first);
    }

}

proptest! {
    #![proptest_config(config(64, 0x5eed_0005))]

    /// An elastic periodic box without a field: the kinetic energy (summed
    /// here from the snapshot) stays at its start value to 1e-12 relative
    /// (or 4 epsilon per collision, see `energy_tol`), so does the audit's
    /// ledger error, and nothing is dissipated.
    #[test]
    fn elastic_periodic_scenes_conserve_energy_exactly_to_round_off(
        scene in periodic_scene_with(Just(1.0)).prop_map(|mut s| {
            s.collisions.tc = None;
            s
        }),
    ) {
        let mut sim = build_or_reject(&scene)?;
        let kinetic = |sim: &dyn Simulation<()>| -> f64 {
            let (_, v, _) = sim.snapshot();
            v.iter().map(|u| 0.5 * (u.x * u.x + u.y * u.y)).sum()
        };
        let e0 = kinetic(sim.as_ref());
        prop_assert!(e0 > 0.0);
        for _ in 0..CHUNKS {
            prop_assert_eq!(sim.advance(events(CHUNK)), Ok(Stop::Events));
            let e = kinetic(sim.as_ref());
            let c = sim.counters().collisions;
            let tol = energy_tol(c);
            prop_assert!(
                (e - e0).abs() <= tol * e0,
                "E = {:e} from {:e}: {:e} relative after {} collisions (allowed {:e})",
                e, e0, (e - e0).abs() / e0, c, tol
            );
            let a = sim.audit();
            prop_assert!(a.energy_ledger_error <= tol, "{:e}", a.energy_ledger_error);
            prop_assert!(a.min_pair_distance >= 1.0 - CONTACT_TOL);
            prop_assert_eq!(sim.ledger().dissipated, 0.0);
        }
        if scene.domain.n.unwrap_or(0) >= 2 {
            prop_assert!(sim.counters().collisions > 0, "{:?}", sim.counters());
        }
    }
}

// ------------------------------------------------------------- refusals

/// One key of a valid scene set to a value out of range, or in conflict
/// with another key, or (`Fine`) to an awkward but valid value.
#[derive(Clone, Debug)]
enum Mutation {
    None,
    Restitution(f64),
    Tc(f64),
    Width(Option<f64>),
    Height(f64),
    NoN,
    ZeroN,
    TooManyDisks,
    Layers(f64),
    PackingFraction(f64),
    BothGAndLambda,
    G(f64),
    Lambda(f64),
    GravityInAPeriodicBox,
    NoGravityUnderAnOpenTop,
    LidHeight(f64),
    FloorTemperature(f64),
    FloorRestitution(f64),
    Accommodation(f64),
    StartTemperature(f64),
    Spacing(f64),
    StateWithoutFile,
    SampleInterval(f64),
    RebaseInterval(f64),
    CellSize(f64),
    RelaxTime(f64),
    /// Valid: disks start at rest.
    ColdStart,
}

/// A value no positive, finite key accepts.
fn bad() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(-0.0),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    use Mutation as M;
    prop_oneof![
        4 => Just(M::None),
        1 => prop_oneof![bad(), Just(1.0 + 1e-15), Just(1.5)].prop_map(M::Restitution),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1e-9)].prop_map(M::Tc),
        1 => proptest::option::of(prop_oneof![bad(), Just(1.999)]).prop_map(M::Width),
        1 => prop_oneof![bad(), Just(1.999)].prop_map(M::Height),
        1 => Just(M::NoN),
        1 => Just(M::ZeroN),
        1 => Just(M::TooManyDisks),
        1 => (0.0..5.0f64).prop_map(M::Layers),
        1 => (0.01..0.5f64).prop_map(M::PackingFraction),
        1 => Just(M::BothGAndLambda),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0)].prop_map(M::G),
        1 => bad().prop_map(M::Lambda),
        1 => Just(M::GravityInAPeriodicBox),
        1 => Just(M::NoGravityUnderAnOpenTop),
        1 => prop_oneof![bad(), Just(0.499)].prop_map(M::LidHeight),
        1 => bad().prop_map(M::FloorTemperature),
        1 => prop_oneof![Just(f64::NAN), Just(-0.1), Just(1.1)].prop_map(M::FloorRestitution),
        1 => prop_oneof![Just(f64::NAN), Just(-0.1), Just(1.1)].prop_map(M::Accommodation),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0)]
            .prop_map(M::StartTemperature),
        1 => prop_oneof![bad(), Just(1.0), Just(0.5)].prop_map(M::Spacing),
        1 => Just(M::StateWithoutFile),
        1 => bad().prop_map(M::SampleInterval),
        1 => bad().prop_map(M::RebaseInterval),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(0.999)].prop_map(M::CellSize),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0)].prop_map(M::RelaxTime),
        1 => Just(M::ColdStart),
    ]
}

/// Applies `m` to a valid scene; returns the key the refusal must name
/// (the first dotted key of [`edisks_engine::SceneError::key`]), or `None`
/// if the scene stays valid (some mutations only break one box kind).
fn mutate(scene: &mut Scene, m: &Mutation) -> Option<&'static str> {
    use Mutation as M;
    let column = scene.domain.kind == BoxKind::Column;
    let d = &mut scene.domain;
    match *m {
        M::None => None,
        M::Restitution(r) => {
            scene.collisions.restitution = r;
            Some("collisions.restitution")
        }
        M::Tc(tc) => {
            scene.collisions.tc = Some(tc);
            Some("collisions.tc")
        }
        M::Width(w) => {
            d.width = w;
            Some("box.width")
        }
        M::Height(h) => {
            d.height = Some(h);
            Some("box.height")
        }
        M::NoN => {
            d.n = None;
            Some("box.n")
        }
        M::ZeroN => {
            d.n = Some(0);
            Some("box.n")
        }
        M::TooManyDisks => match (column, d.top.clone()) {
            (false, _) => {
                let area = d.width.unwrap() * d.height.unwrap();
                d.n = Some((0.9 * area * 4.0 / PI).ceil() as usize + 1);
                Some("box.n")
            }
            (true, TopSpec::Lid { height }) => {
                let fit = ((height - 0.5).floor() + 1.0) * d.width.unwrap().floor();
                d.n = Some(fit as usize + 1);
                Some("box.n")
            }
            // An open column holds any number of disks.
            (true, TopSpec::Open) => None,
        },
        M::Layers(l) => {
            d.layers = Some(l);
            Some(if column { "box.n" } else { "box.layers" })
        }
        M::PackingFraction(phi) => {
            d.packing_fraction = Some(phi);
            Some(if column { "box.height" } else { "box.width" })
        }
        M::BothGAndLambda => {
            scene.gravity = Some(GravitySpec {
                g: Some(1.0),
                lambda: Some(1.0),
            });
            Some("gravity.g")
        }
        M::G(g) => {
            scene.gravity = Some(GravitySpec {
                g: Some(g),
                lambda: None,
            });
            Some("gravity.g")
        }
        M::Lambda(l) => {
            scene.gravity = Some(GravitySpec {
                g: None,
                lambda: Some(l),
            });
            Some("gravity.lambda")
        }
        M::GravityInAPeriodicBox if !column => {
            scene.gravity = Some(GravitySpec {
                g: None,
                lambda: Some(10.0),
            });
            Some("box.kind")
        }
        M::NoGravityUnderAnOpenTop if column => {
            scene.gravity = None;
            d.top = TopSpec::Open;
            Some("gravity")
        }
        M::GravityInAPeriodicBox | M::NoGravityUnderAnOpenTop => None,
        M::LidHeight(h) if column => {
            d.top = TopSpec::Lid { height: h };
            Some("box.top.height")
        }
        M::LidHeight(_) => None,
        M::FloorTemperature(t) => {
            d.floor = FloorSpec::Thermal { temperature: t };
            Some("box.floor.temperature")
        }
        M::FloorRestitution(restitution) => {
            d.floor = FloorSpec::Inelastic { restitution };
            Some("box.floor.restitution")
        }
        M::Accommodation(accommodation) => {
            d.floor = FloorSpec::Maxwell {
                temperature: 1.0,
                accommodation,
            };
            Some("box.floor.accommodation")
        }
        M::StartTemperature(t) => {
            scene.start.temperature = t;
            Some("start.temperature")
        }
        M::Spacing(s) => {
            scene.start.spacing = s;
            Some("start.spacing")
        }
        M::StateWithoutFile => {
            scene.start.kind = StartKind::State;
            scene.start.file = None;
            Some("start.file")
        }
        M::SampleInterval(v) => {
            scene.run.sample_interval = v;
            Some("run.sample_interval")
        }
        M::RebaseInterval(v) => {
            scene.run.rebase_interval = v;
            Some("run.rebase_interval")
        }
        M::CellSize(v) => {
            scene.run.cell_size = v;
            Some("run.cell_size")
        }
        M::RelaxTime(v) => {
            scene.run.relax_time = Some(v);
            Some("run.relax_time")
        }
        M::ColdStart => {
            scene.start.temperature = 0.0;
            None
        }
    }
}

proptest! {
    #![proptest_config(config(256, 0x5eed_0002))]

    /// A valid scene with one key set out of range or in conflict: `build`
    /// refuses it with the scene error `resolve` gives, naming that key,
    /// and never panics. Unchanged (or awkward but valid) it is built, or
    /// refused only for its start, and then starts sound and runs.
    #[test]
    fn invalid_scenes_are_refused_with_an_error_not_a_panic(
        mut scene in small_scene(),
        m in mutation(),
    ) {
        let key = mutate(&mut scene, &m);
        let resolved = scene.resolve();
        let built = build(&scene, None, ());
        match (key, &resolved) {
            (Some(key), Err(e)) => prop_assert_eq!(e.key(), key, "{}", e),
            (Some(key), Ok(_)) => prop_assert!(false, "{:?} accepted ({} should be refused)", m, key),
            (None, Err(e)) => prop_assert!(false, "{:?} refused: {}", m, e),
            (None, Ok(_)) => {}
        }
        match built {
            Err(EngineError::Scene(e)) => {
                prop_assert_eq!(Err(e), resolved.map(|_| ()), "build and resolve disagree");
            }
            Err(EngineError::Placement(_)) => prop_assert!(resolved.is_ok()),
            // The known bug of `random_starts_never_overlap`, caught by build.
            Err(EngineError::State(m))
                if scene.start.kind == StartKind::Random && m.contains("initial state overlaps") =>
            {
                prop_assert!(resolved.is_ok());
            }
            Err(e) => prop_assert!(false, "unexpected refusal: {}", e),
            Ok(mut sim) => {
                prop_assert!(resolved.is_ok());
                let speeds0 = speed_sum(sim.as_ref());
                check_sound(sim.as_ref(), &scene, speeds0)?;
                match sim.advance(events(200)) {
                    Ok(_) => check_sound(sim.as_ref(), &scene, speeds0)?,
                    // Disks at rest without a field never meet anything.
                    Err(EngineError::Integrity(msg))
                        if scene.start.temperature == 0.0 && sim.info().g == 0.0 =>
                    {
                        prop_assert!(msg.contains("no event"), "{}", msg);
                    }
                    Err(e) => prop_assert!(false, "{}", e),
                }
            }
        }
    }
}

// ------------------------------------------------------------- the checks bite

/// True if a check failed.
fn fails(r: Result<(), TestCaseError>) -> bool {
    r.is_err()
}

/// The checks of these properties catch a state that breaks them: an
/// overlapping pair, a disk inside the floor, an energy or momentum ledger
/// off by 10^-6, and a continuation from a checkpoint with one velocity
/// off by 10^-12 (a last-bit change may vanish: a disk that meets the
/// thermal floor before it has moved a position's ulp forgets it).
#[test]
fn the_checks_catch_a_corrupted_state() {
    let restored = |scene: &Scene, ck: &Checkpoint| restore(scene, ck, ()).unwrap();
    let mut column = Scene::column(6.0, 3.0, 10.0, 0.9);
    column.domain.layers = None;
    column.domain.n = Some(18);
    let periodic = Scene::periodic(20, 0.3, 0.8);
    for scene in [&column, &periodic] {
        let mut sim = build(scene, None, ()).unwrap();
        sim.advance(events(3000)).unwrap();
        let speeds0 = speed_sum(sim.as_ref());
        let ck = sim.checkpoint();
        let sound = restored(scene, &ck);
        assert!(!fails(check_sound(sound.as_ref(), scene, speeds0)));

        // Disk 1 half a diameter from disk 0, moving with it, in its cell.
        let mut bad = ck.clone();
        let d0 = bad.disks[0];
        bad.disks[1] = d0;
        bad.disks[1].r[0] = (d0.r[0] + 0.5) % bad.width;
        let sim = restored(scene, &bad);
        assert!(sim.audit().min_pair_distance < 0.6);
        assert!(fails(check_sound(sim.as_ref(), scene, speeds0)));

        let mut bad = ck.clone();
        bad.ledger.initial_energy += 1e-6 * ck.ledger.initial_energy.abs();
        assert!(fails(check_sound(
            restored(scene, &bad).as_ref(),
            scene,
            speeds0
        )));

        let mut bad = ck.clone();
        bad.ledger.initial_momentum[0] += 1e-6 * speeds0;
        assert!(fails(check_sound(
            restored(scene, &bad).as_ref(),
            scene,
            speeds0
        )));

        let mut bad = ck.clone();
        bad.disks[3].v[1] *= 1.0 + 1e-12;
        let mut straight = restored(scene, &ck);
        let mut resumed = restored(scene, &bad);
        assert!(fails(advance_both(
            straight.as_mut(),
            resumed.as_mut(),
            events(1000),
            0
        )));
    }

    // A disk pushed into the floor of the column.
    let mut sim = build(&column, None, ()).unwrap();
    sim.advance(events(3000)).unwrap();
    let speeds0 = speed_sum(sim.as_ref());
    let mut bad = sim.checkpoint();
    let lowest = (0..bad.disks.len())
        .min_by(|&i, &j| bad.disks[i].r[1].total_cmp(&bad.disks[j].r[1]))
        .unwrap();
    bad.disks[lowest].r[1] = 0.3;
    let sim = restored(&column, &bad);
    assert!(sim.audit().floor_penetration < 0.0);
    assert!(fails(check_sound(sim.as_ref(), &column, speeds0)));
}

// ------------------------------------------------- faults found and fixed

// Each of these failed until session 11 (they were kept, ignored, as the
// record of a known fault); the properties above no longer step around the
// random start's fault in `build_or_reject`.

/// The audit's momentum ledger error divided |P - P(0) - impulses| by the
/// current speeds (and impulses) only. A dissipative periodic box cools by
/// many decades in a few thousand events while P keeps the round-off of its
/// start (the zero mean of the initial velocities) and of its early
/// collisions, so the figure grew without bound although P is conserved
/// to round-off of the initial speeds. The audit now also scales it by
/// sqrt(2 N E) of the energy ledger's largest term, a bound of the speeds
/// the run has had.
#[test]
fn the_audit_s_momentum_error_stays_small_in_a_cooled_box() {
    let mut scene = Scene::periodic_box(3, 2.3, 2.3);
    scene.collisions.restitution = 0.5;
    scene.run.seed = 0;
    let mut sim = build(&scene, None, ()).unwrap();
    let speeds0 = speed_sum(sim.as_ref());
    sim.advance(events(4000)).unwrap();
    let a = sim.audit();
    let (_, v, _) = sim.snapshot();
    let p = v.iter().fold((0.0, 0.0), |(x, y), u| (x + u.x, y + u.y));
    println!(
        "speeds {speeds0:e} -> {:e}, P = {p:?}, ledger P(0) = {:?}, audit error {:e}",
        speed_sum(sim.as_ref()),
        sim.ledger().initial_momentum,
        a.momentum_ledger_error
    );
    assert!(
        a.momentum_ledger_error < LEDGER_TOL,
        "audit: momentum ledger off by {:e}",
        a.momentum_ledger_error
    );
}

proptest! {
    #![proptest_config(config(256, 0x5eed_0003))]

    /// A random start never overlaps. It did: `init.rs` checked a new disk
    /// against the 3 x 3 cells around its own, but makes `ceil(h)` rows of
    /// cells over a height `h`, each less than a diameter high, so a disk
    /// two rows away could lie closer than 1 unchecked, and `build`'s
    /// own audit then refused the valid scene ("the initial state
    /// overlaps"). It now looks as many rows away as a diameter spans.
    /// Cases found: a column 11.9657 wide of 16 disks (bed
    /// height 3.0009: 4 rows of 0.75), Lambda 1, seed 6182028118252619264,
    /// closest pair 0.9719; a periodic 7.8898 x 6.0354 box of 24 disks (7
    /// rows of 0.862), seed 1079559001847056233, closest pair 0.9904.
    #[test]
    fn random_starts_never_overlap(
        scene in small_scene().prop_map(|mut s| {
            s.start.kind = StartKind::Random;
            s
        }),
    ) {
        match build(&scene, None, ()) {
            Ok(_) | Err(EngineError::Placement(_)) => {}
            Err(e) => prop_assert!(false, "{}", e),
        }
    }
}

/// A freely cooling box never overlaps, however cold: it stops first. It
/// did overlap once the relative speeds fell below about 1.5e-154: their
/// squares (`dv . dv`, the cross product squared) in geometry's contact
/// kernel were then subnormal and lost their digits, the predicted
/// contacts went wrong and the pair overlapped. Minimal case found (from
/// the main property): a periodic 2.05 x 3.3511 box of 2 disks, r = 0.5,
/// lattice start, seed 1125363770752591139, re-basing every 1: after 4175
/// events (913 collisions, t = 1.4e157, |v| = 1.7e-157) the closest pair
/// was at 1 - 9e-12, after 4333 at 0.47, and the engine ran on without a
/// word. Scaling slow pairs in the kernel cost 2-3 % of every event
/// (callgrind, session 11), so the engine instead stops with
/// `BelowPrecision` at the first collision slower than
/// `SLOWEST_COLLISION` (1.05e-140), fourteen decades before; later
/// `advance` calls return the same error. The main
/// properties keep inelastic scenes without an energy input well above
/// this (see `collision_cap`).
#[test]
fn a_box_cooled_below_precision_stops_before_it_overlaps() {
    let mut scene = Scene::periodic_box(2, 2.05, 3.351111054801872);
    scene.collisions.restitution = 0.5;
    scene.run.seed = 1125363770752591139;
    scene.run.rebase_interval = 1.0;
    let mut sim = build(&scene, None, ()).unwrap();
    let mut stopped = None;
    for _ in 0..50 {
        let step = sim.advance(events(100));
        let a = sim.audit();
        assert!(
            a.min_pair_distance >= 1.0 - CONTACT_TOL,
            "overlap after {:?}: closest pair at {:.15}, t = {:e}",
            sim.counters(),
            a.min_pair_distance,
            sim.time()
        );
        if let Err(e) = step {
            stopped = Some(e);
            break;
        }
    }
    match &stopped {
        Some(EngineError::BelowPrecision { normal_speed, .. }) => {
            assert!(*normal_speed < 0.0 && *normal_speed > -SLOWEST_COLLISION);
        }
        other => panic!("the box cooled by 1e314 without stopping: {other:?}"),
    }
    // Stopped for good: a caller that goes on gets the same error.
    let done = sim.counters().events;
    assert_eq!(sim.advance(events(100)).err(), stopped);
    assert_eq!(sim.counters().events, done);
}

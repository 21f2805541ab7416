//! Properties of `time_of_cell_exit`.
//!
//! Most properties ask from the present state (`t0 = now = 0`, where times
//! are durations); the last ones ask from delayed states, as the engine does.
//!
//! The oracle is a brute-force search over the four edges with the generic
//! `quadratic_roots` (first root >= 0 at which the motion points outward).
//! Two situations are decided by round-off and have two defensible answers,
//! so the edge (not the sampling checks) is compared only away from them:
//! an apex within round-off of the upper edge (tangent), and an x exit and
//! a y exit within round-off of each other (corner).

mod common;

use common::{EPS, SAMPLES, config, fly, gravity, log_uniform, samples_before, signed_or_zero};
use edisks_geometry::{CellExit, Vec2, quadratic_roots, time_of_cell_exit};
use proptest::prelude::*;

const INF: f64 = f64::INFINITY;

/// The exit from the delayed state `(r0, v0)` at `t0`, asked at `now`.
fn exit_from(r0: Vec2, v0: Vec2, t0: f64, g: f64, lo: Vec2, hi: Vec2, now: f64) -> (f64, CellExit) {
    time_of_cell_exit(r0, v0, t0, g, lo, hi, now)
}

/// The exit from the present state: `t0 = now = 0`.
fn exit_now(r: Vec2, v: Vec2, g: f64, lo: Vec2, hi: Vec2) -> (f64, CellExit) {
    exit_from(r, v, 0.0, g, lo, hi, 0.0)
}

/// A cell `[lo, hi)` of size 0.1..10 with its corner at the origin or
/// anywhere up to 1e6, a centre strictly inside it, and which y edges are
/// infinite (0: none, 1: top, 2: bottom, 3: both).
fn cell() -> impl Strategy<Value = (Vec2, Vec2, Vec2)> {
    let corner = || prop_oneof![Just(0.0), -1e6..1e6f64];
    (
        corner(),
        corner(),
        log_uniform(-1.0, 1.0),
        log_uniform(-1.0, 1.0),
        0.0..0.999999f64,
        0.0..0.999999f64,
        0..4u8,
    )
        .prop_map(|(x0, y0, w, h, fx, fy, open)| {
            let lo = Vec2::new(x0, y0);
            let hi = Vec2::new(x0 + w, y0 + h);
            let r = Vec2::new(x0 + fx * w, y0 + fy * h);
            let lo_y = if open & 2 != 0 { -INF } else { lo.y };
            let hi_y = if open & 1 != 0 { INF } else { hi.y };
            (Vec2::new(lo.x, lo_y), Vec2::new(hi.x, hi_y), r)
        })
        .prop_filter("centre inside after rounding", |(lo, hi, r)| {
            lo < r && r < hi
        })
}

fn velocity() -> impl Strategy<Value = Vec2> {
    (signed_or_zero(-8.0, 4.0), signed_or_zero(-8.0, 4.0)).prop_map(|(x, y)| Vec2::new(x, y))
}

fn oracle(r: Vec2, v: Vec2, g: f64, lo: Vec2, hi: Vec2) -> (f64, CellExit) {
    let mut best = (INF, CellExit::Never);
    let mut offer = |t: f64, e: CellExit| {
        if t >= 0.0 && t < best.0 {
            best = (t, e);
        }
    };
    if v.x < 0.0 {
        offer((lo.x - r.x) / v.x, CellExit::Left);
    }
    if v.x > 0.0 {
        offer((hi.x - r.x) / v.x, CellExit::Right);
    }
    for (edge, exit, out) in [(hi.y, CellExit::Up, 1.0), (lo.y, CellExit::Down, -1.0)] {
        if !edge.is_finite() {
            continue;
        }
        // The first root ahead at which the motion points out of the cell.
        let first_out = quadratic_roots(-0.5 * g, v.y, r.y - edge).and_then(|(t1, t2)| {
            [t1, t2]
                .into_iter()
                .find(|&t| t >= 0.0 && out * (v.y - g * t) >= 0.0)
        });
        if let Some(t) = first_out {
            offer(t, exit);
        }
    }
    best
}

/// Magnitude of the finite coordinates involved: sets the rounding scale.
fn scale(r: Vec2, lo: Vec2, hi: Vec2) -> f64 {
    [r.x, r.y, lo.x, lo.y, hi.x, hi.y]
        .iter()
        .filter(|c| c.is_finite())
        .map(|c| c.abs())
        .sum()
}

/// Rounding of a position flown for `s`.
fn pos_tol(sc: f64, v: Vec2, g: f64, s: f64) -> f64 {
    16.0 * EPS * (sc + v.norm() * s + g * s * s)
}

/// Outward speed through the edge at the exit time.
fn exit_speed(v: Vec2, g: f64, t: f64, e: CellExit) -> f64 {
    match e {
        CellExit::Left | CellExit::Right => v.x.abs(),
        _ => (v.y - g * t).abs(),
    }
}

/// Is this case within round-off of a tangent apex or of a corner?
fn ambiguous(r: Vec2, v: Vec2, g: f64, lo: Vec2, hi: Vec2) -> bool {
    let sc = scale(r, lo, hi);
    let tangent = v.y > 0.0 && g > 0.0 && hi.y.is_finite() && {
        let rise = v.y * v.y / (2.0 * g);
        (r.y + rise - hi.y).abs() <= 1e-9 * (rise + sc)
    };
    let x_only = exit_now(r, v, g, Vec2::new(lo.x, -INF), Vec2::new(hi.x, INF)).0;
    let y_only = exit_now(r, v, g, Vec2::new(-INF, lo.y), Vec2::new(INF, hi.y)).0;
    let corner = x_only.is_finite() && (x_only - y_only).abs() <= 1e-9 * (x_only + sc / v.norm());
    tangent || corner
}

proptest! {
    #![proptest_config(config(10_000, 0xCE11_0001))]

    /// The exit agrees with the brute-force oracle; the trajectory stays in
    /// the cell until the reported time, is on the reported edge then, and
    /// moves outward through it.
    #[test]
    fn exit_is_first_crossing_and_matches_oracle(
        (lo, hi, r) in cell(),
        v in velocity(),
        g in gravity(),
    ) {
        let (t, e) = exit_now(r, v, g, lo, hi);
        let (t_o, e_o) = oracle(r, v, g, lo, hi);
        let sc = scale(r, lo, hi);
        prop_assert!(t >= 0.0 && !t.is_nan(), "t = {t}");
        let amb = ambiguous(r, v, g, lo, hi);
        if !amb {
            prop_assert_eq!(e, e_o, "ours t = {}, oracle t = {}", t, t_o);
        }
        if e == CellExit::Never {
            prop_assert_eq!(t, INF);
            prop_assert!(v.x == 0.0 && (amb || e_o == CellExit::Never));
            return Ok(());
        }
        prop_assert!(t.is_finite(), "{e:?} at {t}");
        if !amb {
            let tol = pos_tol(sc, v, g, t) / exit_speed(v, g, t, e) + 16.0 * EPS * t;
            prop_assert!((t - t_o).abs() <= tol, "t = {t}, oracle {t_o}, tol {tol}");
        }
        for s in samples_before(t, SAMPLES) {
            let p = fly(r, v, g, s);
            let tol = pos_tol(sc, v, g, s);
            prop_assert!(p.x >= lo.x - tol && p.x <= hi.x + tol, "left in x at {s} < {t}");
            prop_assert!(p.y >= lo.y - tol && p.y <= hi.y + tol, "left in y at {s} < {t}");
        }
        let p = fly(r, v, g, t);
        let tol = pos_tol(sc, v, g, t);
        let vy = v.y - g * t;
        let tol_v = 16.0 * EPS * (v.y.abs() + g * t);
        match e {
            CellExit::Left => prop_assert!(v.x < 0.0 && (p.x - lo.x).abs() <= tol),
            CellExit::Right => prop_assert!(v.x > 0.0 && (p.x - hi.x).abs() <= tol),
            CellExit::Up => prop_assert!(vy >= -tol_v && (p.y - hi.y).abs() <= tol, "y {} vy {vy}", p.y),
            CellExit::Down => prop_assert!(vy <= tol_v && (p.y - lo.y).abs() <= tol, "y {} vy {vy}", p.y),
            CellExit::Never => unreachable!(),
        }
    }

    /// Rising with the apex below the upper edge (by a relative margin of at
    /// least 1e-9) exits Down; with the apex above it, Up.
    #[test]
    fn apex_decides_between_up_and_down(
        (lo, hi, r) in cell().prop_filter("finite y edges", |(lo, hi, _)| lo.y.is_finite() && hi.y.is_finite()),
        g in log_uniform(-6.0, 0.0),
        margin in log_uniform(-9.0, 0.0),
        above in any::<bool>(),
    ) {
        let room = hi.y - r.y;
        let apex_rise = if above { room * (1.0 + margin) } else { room * (1.0 - margin) };
        let v = Vec2::new(0.0, (2.0 * g * apex_rise).sqrt());
        let (t, e) = exit_now(r, v, g, lo, hi);
        prop_assert_eq!(e, if above { CellExit::Up } else { CellExit::Down });
        let edge = if above { hi.y } else { lo.y };
        let miss = (fly(r, v, g, t).y - edge).abs();
        prop_assert!(miss <= pos_tol(scale(r, lo, hi), v, g, t), "off the edge by {miss}");
    }

    /// Moving the cell and the centre together changes the time only by the
    /// rounding of the shifted coordinates over the exit speed.
    #[test]
    fn invariant_under_common_translation(
        (lo, hi, r) in cell().prop_filter("cell near the origin", |(lo, _, _)| lo.x == 0.0),
        v in velocity(),
        g in gravity(),
        shift in (-1e6..1e6f64, -1e6..1e6f64),
    ) {
        let shift = Vec2::new(shift.0, shift.1);
        let (t0, e0) = exit_now(r, v, g, lo, hi);
        let (t1, e1) = exit_now(r + shift, v, g, lo + shift, hi + shift);
        if ambiguous(r, v, g, lo, hi) || e0 == CellExit::Never {
            prop_assert!(e1 == e0 || ambiguous(r, v, g, lo, hi), "{e0:?} became {e1:?}");
            return Ok(());
        }
        prop_assert_eq!(e0, e1);
        let sc = scale(r, lo, hi) + 3.0 * (shift.x.abs() + shift.y.abs());
        let tol = pos_tol(sc, v, g, t0) / exit_speed(v, g, t0, e0) + 16.0 * EPS * t0;
        prop_assert!((t1 - t0).abs() <= tol, "t0 = {t0}, t1 = {t1}, tol {tol}");
    }

    /// Mirroring x swaps Left and Right and leaves the time bit-identical.
    #[test]
    fn mirror_in_x_is_exact(
        (lo, hi, r) in cell(),
        v in velocity(),
        g in gravity(),
    ) {
        let (t, e) = exit_now(r, v, g, lo, hi);
        let m = |p: Vec2| Vec2::new(-p.x, p.y);
        let (tm, em) = exit_now(m(r), m(v), g, Vec2::new(-hi.x, lo.y), Vec2::new(-lo.x, hi.y));
        let swapped = match e {
            CellExit::Left => CellExit::Right,
            CellExit::Right => CellExit::Left,
            other => other,
        };
        prop_assert_eq!(em, swapped);
        prop_assert_eq!(tm.to_bits(), t.to_bits());
    }

    /// Flying part of the way and asking again gives the rest of the way
    /// through the same edge: what the engine's delayed states rely on.
    #[test]
    fn consistent_along_the_flight(
        (lo, hi, r) in cell(),
        v in velocity(),
        g in gravity(),
        frac in 0.0..0.99f64,
    ) {
        let (t, e) = exit_now(r, v, g, lo, hi);
        prop_assume!(t.is_finite() && !ambiguous(r, v, g, lo, hi));
        let tau = frac * t;
        let (r1, v1) = (fly(r, v, g, tau), Vec2::new(v.x, v.y - g * tau));
        let (rest, e1) = exit_now(r1, v1, g, lo, hi);
        let sc = scale(r, lo, hi);
        let tol = pos_tol(sc, v, g, t) / exit_speed(v, g, t, e) + 16.0 * EPS * t;
        prop_assert!((tau + rest - t).abs() <= tol, "t = {t}, tau + rest = {}", tau + rest);
        if !ambiguous(r1, v1, g, lo, hi) {
            prop_assert_eq!(e, e1);
        }
    }
}

/// A time on the engine's local clock: exactly 0 one time in four, else up
/// to 1e3 (a rebase interval's worth).
fn clock() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 3 => log_uniform(-3.0, 3.0)]
}

proptest! {
    #![proptest_config(config(10_000, 0xCE11_0002))]

    /// The answer from a delayed state does not depend on when it is asked:
    /// for every `now` between the state time and the exit, the same bits
    /// and the same edge. This is what lets the engine re-predict a disk
    /// from its unchanged state (after a crossing, a restart) and schedule
    /// the very same event.
    #[test]
    fn delayed_answer_is_the_same_bits_whenever_asked(
        (lo, hi, r) in cell(),
        v in velocity(),
        g in gravity(),
        t0 in clock(),
        frac in prop_oneof![Just(0.0), 0.0..1.0f64],
    ) {
        let (t, e) = exit_from(r, v, t0, g, lo, hi, t0);
        prop_assert!(t >= t0 && !t.is_nan(), "t = {t}, t0 = {t0}");
        prop_assume!(t.is_finite() && t > t0);
        let now = t0 + frac * (t - t0);
        prop_assume!(now < t);
        let (t1, e1) = exit_from(r, v, t0, g, lo, hi, now);
        prop_assert_eq!(e1, e, "asked at {}", now);
        prop_assert_eq!(t1.to_bits(), t.to_bits(), "t = {}, asked at {} gives {}", t, now, t1);
    }

    /// From a delayed state `tau` in the past (flown back from a present
    /// state inside the cell, so it may lie outside it, above it, or have
    /// risen through the upper edge and come back down since), the exit is
    /// `now` plus the oracle's exit from the present state, through the same
    /// edge: only the rounding of the flight separates the two.
    #[test]
    fn delayed_state_matches_oracle_from_present(
        (lo, hi, p) in cell(),
        v_now in velocity(),
        g in gravity(),
        t0 in clock(),
        tau in prop_oneof![Just(0.0), log_uniform(-6.0, 2.0)],
    ) {
        // The delayed state: flown back along the same parabola by tau.
        let (r0, v0) = (fly(p, v_now, g, -tau), Vec2::new(v_now.x, v_now.y + g * tau));
        let now = t0 + tau;
        // The present state as the engine would fly it from the delayed one.
        let dt = now - t0;
        let (p1, v1) = (fly(r0, v0, g, dt), Vec2::new(v0.x, v0.y - g * dt));
        prop_assume!(lo < p1 && p1 < hi);
        let sc = scale(r0, lo, hi) + scale(p1, lo, hi);
        // Away from the edges: a centre within round-off of one at `now` is
        // in or out by round-off.
        let margin = pos_tol(sc, v0, g, tau) * 1e3;
        prop_assume!(
            p1.x - lo.x > margin && hi.x - p1.x > margin
                && p1.y - lo.y > margin && hi.y - p1.y > margin
        );
        prop_assume!(!ambiguous(p1, v1, g, lo, hi));
        let (t, e) = exit_from(r0, v0, t0, g, lo, hi, now);
        let (s_o, e_o) = oracle(p1, v1, g, lo, hi);
        prop_assert_eq!(e, e_o, "t = {}, oracle now + {}", t, s_o);
        prop_assert!(t >= now && !t.is_nan(), "t = {t}, now = {now}");
        if e == CellExit::Never {
            prop_assert_eq!(t, INF);
            return Ok(());
        }
        let total = tau + s_o;
        let tol = pos_tol(sc, v0, g, total) / exit_speed(v0, g, total, e)
            + 16.0 * EPS * (t0.abs() + total);
        prop_assert!(
            (t - (now + s_o)).abs() <= tol,
            "t = {t}, oracle {}, tol {tol}", now + s_o
        );
    }
}

/// Top row of cells: `hi.y = INFINITY` must not produce NaN from inf - inf
/// or inf / inf, and a falling centre still leaves through the bottom.
#[test]
fn top_row_with_infinite_ceiling_has_no_nan() {
    let (lo, hi) = (Vec2::new(0.0, 10.0), Vec2::new(1.0, INF));
    for vy in [-1e4, -1.0, 0.0, 1.0, 1e4] {
        for g in [0.0, 1e-6, 1.0] {
            let (t, e) = exit_now(Vec2::new(0.5, 1e6), Vec2::new(0.0, vy), g, lo, hi);
            assert!(!t.is_nan(), "vy {vy} g {g}");
            let down = vy < 0.0 || g > 0.0;
            assert_eq!(
                e,
                if down {
                    CellExit::Down
                } else {
                    CellExit::Never
                },
                "vy {vy} g {g}"
            );
        }
    }
}

/// Bottom-unbounded cell: `lo.y = -INFINITY` gives no Down exit, not NaN.
#[test]
fn infinite_floor_edge_has_no_nan() {
    let (lo, hi) = (Vec2::new(0.0, -INF), Vec2::new(1.0, 2.0));
    for vy in [-1e4, -1.0, 0.0, 1.0] {
        let (t, e) = exit_now(Vec2::new(0.5, 1.0), Vec2::new(0.0, vy), 1.0, lo, hi);
        assert_eq!((t, e), (INF, CellExit::Never), "vy {vy}");
    }
}

//! Properties of `time_to_contact_disk_disk`, and of the horizon-pruned
//! delayed-state form the engine calls, `time_of_contact_disk_disk_before`.
//!
//! Geometry of the generated pairs: the relative velocity is `dv = s u`
//! (unit `u`), the relative position `dr = -l u + p n` (`n` normal to `u`),
//! so `p` is the impact parameter and, when `p < d`, contact happens after
//! flying the path gap `gap = l - sqrt(d^2 - p^2)`, at `t = gap / s`.
//!
//! Well-conditioned (the residual and ulp tests): `p <= 0.9 d`, so the normal
//! approach speed at contact is at least `sqrt(1 - 0.81) s > 0.43 s`;
//! `s` in `[1e-3, 1e3]`; `gap` in `[1e-6 d, 100 d]` (and `>= 0.1 d` for the
//! ulp test, where `c = |dr|^2 - d^2` is not dominated by its own rounding).

mod common;

use common::{EPS, SAMPLES, config, log_uniform, samples_before};
use edisks_geometry::{
    Vec2, time_of_contact_disk_disk_before as contact_before, time_to_contact_disk_disk as contact,
};
use proptest::prelude::*;
use std::f64::consts::TAU;

/// Lower bound of `sqrt(1 - 0.9^2)`: normal speed per relative speed.
const NORMAL_FRACTION: f64 = 0.43;

/// A pair with impact parameter `p`, path gap `gap`, relative speed `s`.
fn pair(d: f64, p: f64, gap: f64, s: f64, phi: f64) -> (Vec2, Vec2) {
    let u = Vec2::new(phi.cos(), phi.sin());
    let n = Vec2::new(-u.y, u.x);
    let l = (d * d - p * p).max(0.0).sqrt() + gap;
    (-l * u + p * n, s * u)
}

fn distance(dr: Vec2, dv: Vec2, t: f64) -> f64 {
    (dr + dv * t).norm()
}

/// Rounding bound for evaluating `|dr + dv t| - d` in f64.
fn eval_tol(dr: Vec2, dv: Vec2, d: f64, t: f64) -> f64 {
    8.0 * EPS * (dr.norm() + dv.norm() * t + d)
}

/// Asserts that no contact happens on `[0, t)`: sampled distances never dip
/// below `d` beyond round-off. Distance is convex in time, so a missed
/// earlier root would show as an interval of negative gap before `t`.
fn assert_no_contact_before(dr: Vec2, dv: Vec2, d: f64, t: f64) -> Result<(), TestCaseError> {
    for s in samples_before(t, SAMPLES) {
        let gap = distance(dr, dv, s) - d;
        prop_assert!(
            gap >= -eval_tol(dr, dv, d, s),
            "contact at {s} before {t}: gap {gap}"
        );
    }
    Ok(())
}

/// Asserts that there is no contact at any time `>= 0`: the distance is
/// convex with its minimum at `t* = -b/a` (or at 0 when receding), so the
/// minimum plus a sampled horizon of `4 t*` covers the whole future.
fn assert_never_touches(dr: Vec2, dv: Vec2, d: f64, slack: f64) -> Result<(), TestCaseError> {
    let a = dv.dot(&dv);
    let b = dr.dot(&dv);
    let t_star = if a > 0.0 && b < 0.0 { -b / a } else { 0.0 };
    let tol = |s: f64| eval_tol(dr, dv, d, s) + slack;
    let min_gap = distance(dr, dv, t_star) - d;
    prop_assert!(
        min_gap >= -tol(t_star),
        "missed contact: closest gap {min_gap} at {t_star}"
    );
    let horizon = if t_star > 0.0 {
        4.0 * t_star
    } else {
        10.0 * (dr.norm() + d) / dv.norm().max(1e-300)
    };
    for s in samples_before(horizon, SAMPLES) {
        let gap = distance(dr, dv, s) - d;
        prop_assert!(gap >= -tol(s), "missed contact at {s}: gap {gap}");
    }
    Ok(())
}

// --- A double-double reference for the ulp test -----------------------------

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// An unevaluated sum `hi + lo` with about 106 bits.
#[derive(Clone, Copy)]
struct Dd(f64, f64);

impl Dd {
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.0, o.0);
        let (h, l) = two_sum(s, e + self.1 + o.1);
        Dd(h, l)
    }
    fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.0, o.0);
        let (h, l) = two_sum(p, e + self.0 * o.1 + self.1 * o.0);
        Dd(h, l)
    }
}

/// `|dr + dv t|^2 - d^2` to about 1e-30 relative of its terms.
fn residual_dd(dr: Vec2, dv: Vec2, d: f64, t: f64) -> f64 {
    let comp = |x: f64, v: f64| {
        let (p, e) = two_prod(v, t);
        Dd(x, 0.0).add(Dd(p, e))
    };
    let (x, y) = (comp(dr.x, dv.x), comp(dr.y, dv.y));
    let (d2, d2e) = two_prod(d, d);
    let r = x.mul(x).add(y.mul(y)).add(Dd(-d2, -d2e));
    r.0 + r.1
}

/// One Newton step on the accurately evaluated residual from `t`.
fn reference_root(dr: Vec2, dv: Vec2, d: f64, t: f64) -> f64 {
    let slope = 2.0 * (dr + dv * t).dot(&dv);
    t - residual_dd(dr, dv, d, t) / slope
}

// --- Properties --------------------------------------------------------------

proptest! {
    #![proptest_config(config(10_000, 0xD15C_0001))]

    /// Well-conditioned: the time is the analytic `gap / s`, the distance
    /// there is `d` to 1e-12 relative, and no contact comes earlier.
    #[test]
    fn well_conditioned_contact_is_first_and_exact(
        d in log_uniform(-2.0, 2.0),
        beta in 0.0..=0.9f64,
        gap_rel in log_uniform(-6.0, 2.0),
        s in log_uniform(-3.0, 3.0),
        phi in 0.0..TAU,
    ) {
        let gap = gap_rel * d;
        let (dr, dv) = pair(d, beta * d, gap, s, phi);
        let t = contact(dr, dv, d);
        prop_assert!(t.is_some(), "missed a head-on-ish contact");
        let t = t.unwrap();
        prop_assert!(t.is_finite() && t > 0.0, "t = {t}");
        let miss = (distance(dr, dv, t) - d).abs();
        prop_assert!(miss <= 1e-12 * d, "distance off by {miss} (d = {d})");
        // Construction rounds dr by ~eps |dr|; that moves the contact by at
        // most that over the normal speed.
        let expected = gap / s;
        let tol = 8.0 * EPS * (dr.norm() + d) / (NORMAL_FRACTION * s) + 8.0 * EPS * expected;
        prop_assert!((t - expected).abs() <= tol, "t = {t}, expected {expected}");
        assert_no_contact_before(dr, dv, d, t)?;
    }

    /// Well-conditioned with a gap >= 0.1 d: within 16 ulps of the root of
    /// the exactly evaluated quadratic (double-double Newton reference).
    #[test]
    fn well_conditioned_contact_within_ulps_of_reference(
        d in log_uniform(-2.0, 2.0),
        beta in 0.0..=0.9f64,
        gap_rel in log_uniform(-1.0, 2.0),
        s in log_uniform(-3.0, 3.0),
        phi in 0.0..TAU,
    ) {
        let (dr, dv) = pair(d, beta * d, gap_rel * d, s, phi);
        let t = contact(dr, dv, d).unwrap();
        let t_ref = reference_root(dr, dv, d, t);
        let ulps = (t - t_ref).abs() / (EPS * t_ref);
        prop_assert!(ulps <= 16.0, "{ulps} ulps off: t = {t}, reference {t_ref}");
    }

    /// Swapping the pair negates dr and dv: the answer is bit-identical,
    /// whatever the geometry (overlapping, receding, grazing, missing).
    #[test]
    fn symmetric_under_swap_bitwise(
        ri in (-1e6..1e6f64, -1e6..1e6f64),
        off in (-3.0..3.0f64, -3.0..3.0f64),
        vi in (-1e4..1e4f64, -1e4..1e4f64),
        dvv in (-10.0..10.0f64, -10.0..10.0f64),
        scale in log_uniform(-8.0, 0.0),
        d in 0.5..2.0f64,
    ) {
        let ri = Vec2::new(ri.0, ri.1);
        let rj = ri + Vec2::new(off.0, off.1);
        let vi = Vec2::new(vi.0, vi.1);
        let vj = vi + Vec2::new(dvv.0, dvv.1) * scale;
        let fwd = contact(ri - rj, vi - vj, d).map(f64::to_bits);
        let bwd = contact(rj - ri, vj - vi, d).map(f64::to_bits);
        prop_assert_eq!(fwd, bwd);
        let neg = contact(-(ri - rj), -(vi - vj), d).map(f64::to_bits);
        prop_assert_eq!(fwd, neg);
    }

    /// A common translation and a common velocity boost change the answer
    /// only through the rounding of the shifted coordinates.
    #[test]
    fn invariant_under_translation_and_boost(
        rj in (-100.0..100.0f64, -100.0..100.0f64),
        shift in (-100.0..100.0f64, -100.0..100.0f64),
        vj in (-100.0..100.0f64, -100.0..100.0f64),
        boost in (-100.0..100.0f64, -100.0..100.0f64),
        beta in 0.0..=0.9f64,
        gap in log_uniform(-1.0, 1.0),
        s in log_uniform(-1.0, 2.0),
        phi in 0.0..TAU,
    ) {
        let d = 1.0;
        let (dr0, dv0) = pair(d, beta, gap, s, phi);
        let (rj, vj) = (Vec2::new(rj.0, rj.1), Vec2::new(vj.0, vj.1));
        let (shift, boost) = (Vec2::new(shift.0, shift.1), Vec2::new(boost.0, boost.1));
        let (ri, vi) = (rj + dr0, vj + dv0);
        let t0 = contact(ri - rj, vi - vj, d).unwrap();
        let t1 = contact((ri + shift) - (rj + shift), (vi + boost) - (vj + boost), d).unwrap();
        // Shifting rounds each coordinate by eps |coordinate|; a position
        // error moves the contact by itself over the normal speed, a
        // velocity error by itself times t over the normal speed.
        let dpos = 4.0 * EPS * (ri.norm() + rj.norm() + 2.0 * shift.norm());
        let dvel = 4.0 * EPS * (vi.norm() + vj.norm() + 2.0 * boost.norm());
        let tol = (dpos + dvel * t0) / (NORMAL_FRACTION * s) + 16.0 * EPS * t0;
        prop_assert!((t1 - t0).abs() <= tol, "t0 = {t0}, t1 = {t1}, tol {tol}");
    }

    /// Grazing: impact parameter `d (1 - delta)`, delta in [1e-15, 1e-9],
    /// any speed in [1e-8, 1e4], approach from up to 100 d. A contact with
    /// delta >= 1e-12 is always found; a reported one is the first and on
    /// the contact circle; a rejected one truly misses (up to round-off).
    #[test]
    fn grazing_contacts_are_found_and_first(
        d in 0.5..2.0f64,
        delta_exp in -15.0..-9.0f64,
        gap_rel in log_uniform(-3.0, 2.0),
        s in log_uniform(-8.0, 4.0),
        phi in 0.0..TAU,
    ) {
        let delta = 10f64.powf(delta_exp);
        let (dr, dv) = pair(d, d * (1.0 - delta), gap_rel * d, s, phi);
        match contact(dr, dv, d) {
            Some(t) => {
                prop_assert!(t.is_finite() && t >= 0.0, "t = {t}");
                let miss = (distance(dr, dv, t) - d).abs();
                prop_assert!(miss <= eval_tol(dr, dv, d, t), "distance off by {miss}");
                assert_no_contact_before(dr, dv, d, t)?;
            }
            None => {
                prop_assert!(delta < 1e-12, "missed a grazing contact, delta = {delta}");
                assert_never_touches(dr, dv, d, 2.0 * delta * d)?;
            }
        }
    }

    /// Any geometry (touching, overlapping, receding, missing), relative
    /// speeds from 1e-8 to 1e4: never NaN, never in the past; `Some(0)` only
    /// for an approaching pair at or inside contact; `None` only if the pair
    /// recedes or never comes within `d`; a positive time is the first contact.
    #[test]
    fn any_geometry_first_contact_or_none(
        dr in (-4.0..4.0f64, -4.0..4.0f64),
        dir in 0.0..TAU,
        s in log_uniform(-8.0, 4.0),
        d in 0.5..2.0f64,
    ) {
        let dr = Vec2::new(dr.0, dr.1);
        let dv = s * Vec2::new(dir.cos(), dir.sin());
        let b = dr.dot(&dv);
        let c = dr.dot(&dr) - d * d;
        match contact(dr, dv, d) {
            Some(0.0) => {
                prop_assert!(b < 0.0 && c <= 0.0, "collided now with b = {b}, c = {c}");
            }
            Some(t) => {
                prop_assert!(t.is_finite() && t > 0.0 && b < 0.0 && c > 0.0, "t = {t}");
                let miss = (distance(dr, dv, t) - d).abs();
                prop_assert!(miss <= eval_tol(dr, dv, d, t), "distance off by {miss}");
                assert_no_contact_before(dr, dv, d, t)?;
            }
            None if c <= 0.0 => prop_assert!(b >= 0.0, "overlapping approaching pair ignored"),
            None => assert_never_touches(dr, dv, d, 0.0)?,
        }
    }

    /// Nearly tangential approach: `dv` at a tiny angle `eps` off the
    /// tangent of the line of centres, separation `D`. The pair meets iff
    /// `D cos(eps) < d`; both sides are decided correctly away from 1e-9.
    #[test]
    fn nearly_tangential_motion_is_classified(
        dist_rel in prop_oneof![(1e-9..1e-3f64).prop_map(|x| 1.0 + x), 1.0..3.0f64],
        eps_exp in -12.0..-1.0f64,
        s in log_uniform(-8.0, 4.0),
        phi in 0.0..TAU,
        d in 0.5..2.0f64,
    ) {
        let angle = 10f64.powf(eps_exp);
        let r_hat = Vec2::new(phi.cos(), phi.sin());
        let tangent = Vec2::new(-r_hat.y, r_hat.x);
        let dr = dist_rel * d * r_hat;
        let dv = s * (tangent * angle.cos() - r_hat * angle.sin());
        let p_rel = dist_rel * angle.cos();
        let t = contact(dr, dv, d);
        if p_rel < 1.0 - 1e-9 {
            prop_assert!(t.is_some(), "missed: p/d = {p_rel}");
        }
        if p_rel > 1.0 + 1e-9 {
            prop_assert!(t.is_none(), "phantom contact: p/d = {p_rel}, t = {t:?}");
        }
        if let Some(t) = t {
            prop_assert!(t.is_finite() && t >= 0.0);
            assert_no_contact_before(dr, dv, d, t)?;
        }
    }

    /// Nearly parallel flights at coordinates up to 1e6 and speeds up to 1e4
    /// with a relative velocity down to 1e-8 of the common one: the reported
    /// time brings the two absolute trajectories to distance `d`.
    #[test]
    fn nearly_parallel_flights_at_large_coordinates(
        rj in (-1e6..1e6f64, -1e6..1e6f64),
        vj_mag in log_uniform(-2.0, 4.0),
        vj_dir in 0.0..TAU,
        rel in log_uniform(-8.0, -1.0),
        beta in 0.0..0.99f64,
        gap in log_uniform(-3.0, 1.0),
        phi in 0.0..TAU,
    ) {
        let d = 1.0;
        let rj = Vec2::new(rj.0, rj.1);
        let vj = vj_mag * Vec2::new(vj_dir.cos(), vj_dir.sin());
        let (dr0, dv0) = pair(d, beta, gap, rel * vj_mag, phi);
        let (ri, vi) = (rj + dr0, vj + dv0);
        let (dr, dv) = (ri - rj, vi - vj);
        let t = contact(dr, dv, d);
        prop_assert!(t.is_some(), "missed contact");
        let t = t.unwrap();
        prop_assert!(t.is_finite() && t > 0.0);
        // Absolute trajectories, each rounded at its own magnitude.
        let (pi, pj) = (ri + vi * t, rj + vj * t);
        let tol = 8.0 * EPS * (ri.norm() + rj.norm() + (vi.norm() + vj.norm()) * t)
            + eval_tol(dr, dv, d, t);
        let miss = ((pi - pj).norm() - d).abs();
        prop_assert!(miss <= tol, "absolute distance off by {miss}, tol {tol}");
        assert_no_contact_before(dr, dv, d, t)?;
    }
}

// --- The horizon-pruned delayed-state form -----------------------------------

/// A time on the engine's local clock: exactly 0 one time in four, else up
/// to 1e3 (a rebase interval's worth).
fn clock() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 3 => log_uniform(-3.0, 3.0)]
}

/// A horizon `h` after `t0`: exactly 0, anything from 1e-9 to 1e3, or none.
fn horizon_after() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        6 => log_uniform(-9.0, 3.0),
        1 => Just(f64::INFINITY),
    ]
}

/// What the pruned form must answer, given the kernel's answer: `None` or
/// exactly `t0 + kernel`, bit for bit.
fn check_pruned(
    dr: Vec2,
    dv: Vec2,
    t0: f64,
    d: f64,
    horizon: f64,
) -> Result<Option<f64>, TestCaseError> {
    let full = contact(dr, dv, d);
    let pruned = contact_before(dr, dv, t0, d, horizon);
    if let Some(t) = pruned {
        prop_assert_eq!(
            Some(t.to_bits()),
            full.map(|dt| (t0 + dt).to_bits()),
            "pruned answer is not t0 + kernel"
        );
    }
    if full.is_none() {
        prop_assert_eq!(pruned, None);
    }
    if horizon == f64::INFINITY {
        prop_assert_eq!(pruned.map(f64::to_bits), full.map(|dt| (t0 + dt).to_bits()));
    }
    Ok(full)
}

proptest! {
    #![proptest_config(config(10_000, 0xD15C_0002))]

    /// Any geometry, any horizon: the answer is `None` or the kernel's,
    /// exactly; an infinite horizon keeps everything; a contact later than
    /// twice the horizon (with 1e-5 slack) is always dropped; and a dropped
    /// pair does not come within `d` before the horizon (up to round-off of
    /// the distance): the prune never loses a contact it should keep.
    #[test]
    fn pruned_is_kernel_or_beyond_horizon(
        dr in (-4.0..4.0f64, -4.0..4.0f64),
        dir in 0.0..TAU,
        s in log_uniform(-8.0, 4.0),
        d in 0.5..2.0f64,
        t0 in clock(),
        h in horizon_after(),
    ) {
        let dr = Vec2::new(dr.0, dr.1);
        let dv = s * Vec2::new(dir.cos(), dir.sin());
        let horizon = t0 + h;
        let full = check_pruned(dr, dv, t0, d, horizon)?;
        let pruned = contact_before(dr, dv, t0, d, horizon);
        let hz = horizon - t0;
        if let (Some(dt), None) = (full, pruned) {
            prop_assert!(dt > hz, "dropped a contact at {dt} before the horizon {hz}");
            // Nothing touches before the horizon: sampled up to it (or to
            // the kernel's contact, beyond which it is the kernel's claim).
            for s in samples_before(hz.min(dt), SAMPLES) {
                let gap = distance(dr, dv, s) - d;
                prop_assert!(gap >= -eval_tol(dr, dv, d, s), "contact at {s} < {hz}: gap {gap}");
            }
        }
        if let Some(dt) = full
            && dt > 2.00001 * hz
        {
            prop_assert_eq!(pruned, None, "kept a contact at {} beyond twice {}", dt, hz);
        }
    }

    /// Well-conditioned pairs (impact parameter <= 0.9 d) with the horizon
    /// placed around their contact, at `t0` up to 1e3: kept exactly when the
    /// contact is at or before the horizon as the kernel sees it
    /// (`dt <= horizon - t0`), dropped when it is later than twice that.
    #[test]
    fn pruned_keeps_contacts_up_to_the_horizon(
        d in log_uniform(-2.0, 2.0),
        beta in 0.0..=0.9f64,
        gap_rel in log_uniform(-6.0, 2.0),
        s in log_uniform(-3.0, 3.0),
        phi in 0.0..TAU,
        t0 in clock(),
        ratio in prop_oneof![Just(1.0), Just(0.5), 0.3..3.0f64],
    ) {
        let (dr, dv) = pair(d, beta * d, gap_rel * d, s, phi);
        let dt = contact(dr, dv, d).unwrap();
        let horizon = t0 + ratio * dt;
        let full = check_pruned(dr, dv, t0, d, horizon)?;
        prop_assert_eq!(full, Some(dt));
        let pruned = contact_before(dr, dv, t0, d, horizon);
        let hz = horizon - t0;
        if dt <= hz {
            prop_assert_eq!(pruned.map(f64::to_bits), Some((t0 + dt).to_bits()), "dropped");
        }
        if dt > 2.00001 * hz {
            prop_assert_eq!(pruned, None);
        }
        // The horizon at the contact's own rounded time, as the engine's
        // best pair sets it: kept whenever the rounding did not move the
        // horizon below the contact.
        let at = contact_before(dr, dv, t0, d, t0 + dt);
        if dt <= (t0 + dt) - t0 {
            prop_assert_eq!(at, Some(t0 + dt));
        }
    }

    /// Swapping the pair is bitwise symmetric for the pruned form too.
    #[test]
    fn pruned_symmetric_under_swap_bitwise(
        dr in (-4.0..4.0f64, -4.0..4.0f64),
        dv in (-10.0..10.0f64, -10.0..10.0f64),
        scale in log_uniform(-8.0, 0.0),
        d in 0.5..2.0f64,
        t0 in clock(),
        h in horizon_after(),
    ) {
        let (dr, dv) = (Vec2::new(dr.0, dr.1), Vec2::new(dv.0, dv.1) * scale);
        let fwd = contact_before(dr, dv, t0, d, t0 + h).map(f64::to_bits);
        let bwd = contact_before(-dr, -dv, t0, d, t0 + h).map(f64::to_bits);
        prop_assert_eq!(fwd, bwd);
    }
}

/// A regression guard for the hot-path early exits: a far pair that grazes
/// at 1e-12 relative would be lost to cancellation in `b^2 - a c` at
/// |dr| = 1e4 d; Lagrange's form of the discriminant keeps it.
#[test]
fn distant_grazing_pair_is_not_lost_to_cancellation() {
    let d = 1.0;
    let (dr, dv) = pair(d, d * (1.0 - 1e-10), 1e4, 1.0, 0.3);
    let t = contact(dr, dv, d).expect("grazing contact lost");
    assert!((distance(dr, dv, t) - d).abs() <= eval_tol(dr, dv, d, t));
}

proptest! {
    #![proptest_config(config(512, 0x5eed_5105))]

    /// Slow pairs within the kernel's domain: the contact time is
    /// homogeneous of degree -1 in `dv`, and scaling `dv` by a power of two
    /// is exact, so a pair slowed by 2^-k touches exactly 2^k times later,
    /// bit for bit, down to |dv| ~ 3e-152 (k < 500). Below |dv| ~ 1.5e-154
    /// the squares of `dv` are subnormal and this fails (k = 538 for a unit
    /// speed): the engine stops a gas before it gets there
    /// (`a_box_cooled_below_precision_stops_before_it_overlaps`).
    #[test]
    fn a_slowed_pair_touches_exactly_as_much_later(
        p in 0.0..0.99f64,
        gap in log_uniform(-3.0, 2.0),
        s in log_uniform(-1.0, 1.0),
        phi in 0.0..TAU,
        k in 0i32..500,
    ) {
        let d = 1.0;
        let (dr, dv) = pair(d, p, gap, s, phi);
        let down = f64::from_bits(((1023 - k) as u64) << 52);
        let fast = contact(dr, dv, d).expect("the generated pair meets");
        let slow = contact(dr, dv * down, d).expect("the slowed pair meets");
        prop_assert_eq!((slow * down).to_bits(), fast.to_bits(), "k = {}", k);
    }
}

//! Specular, inelastic and Maxwell walls, and parameter validation.

mod common;

use common::{rng, z_mean};
use edisks_bath::{
    InelasticWall, MaxwellWall, Rng, RngState, SpecularWall, ThermalWall, WallError, WallRule,
    sample_unit_open,
};
use proptest::{prop_assert, proptest};
use rand::Rng as _;

const V_INS: [[f64; 2]; 5] = [
    [0.3, -1.7],
    [-2.0, -1e-12],
    [0.0, -0.0],
    [1e8, -3.3e-5],
    [-0.1, -0.9],
];

/// The words a wall consumed on one contact from `r`, which it advances.
fn contact_words<W: WallRule>(wall: &W, v_in: [f64; 2], r: &mut Rng) -> ([f64; 2], usize) {
    let before = r.clone();
    let out = wall.outgoing(v_in, 1.0, r);
    let after = RngState::capture(r);
    let mut probe = before;
    let n = (0..=8)
        .find(|_| {
            let same = RngState::capture(&probe) == after;
            probe.next_u64();
            same
        })
        .expect("more than 8 draws");
    (out, n)
}

#[test]
fn specular_is_exact_and_draws_nothing() {
    let mut r = rng(31);
    for v in V_INS {
        let (out, n) = contact_words(&SpecularWall, v, &mut r);
        assert_eq!(out.map(f64::to_bits), [v[0], -v[1]].map(f64::to_bits));
        assert_eq!(n, 0);
    }
    const { assert!(!<SpecularWall as WallRule>::RANDOM) };
}

#[test]
fn inelastic_is_exact_and_draws_nothing() {
    let mut r = rng(32);
    for restitution in [0.0, 0.5, 0.9, 1.0] {
        let wall = InelasticWall::new(restitution).unwrap();
        assert_eq!(wall.restitution(), restitution);
        for v in V_INS {
            let (out, n) = contact_words(&wall, v, &mut r);
            assert_eq!(out[0].to_bits(), v[0].to_bits());
            assert_eq!(out[1], -restitution * v[1]);
            assert!(out[1] >= 0.0);
            assert_eq!(n, 0);
        }
    }
    let elastic = InelasticWall::new(1.0).unwrap();
    for v in V_INS {
        assert_eq!(
            elastic.outgoing(v, 1.0, &mut r),
            SpecularWall.outgoing(v, 1.0, &mut r)
        );
    }
    const { assert!(!<InelasticWall as WallRule>::RANDOM) };
}

#[test]
fn maxwell_thermal_fraction_is_the_accommodation() {
    // A specular outcome reproduces [vt, -vn] exactly; a thermal one does
    // so with probability zero. Binomial standard error sqrt(a (1 - a) / n).
    let n = 1_000_000;
    for (seed, alpha) in [(33, 0.3), (34, 0.9)] {
        let wall = MaxwellWall::new(1.2, alpha).unwrap();
        let mut r = rng(seed);
        let v_in = [0.4, -1.1];
        let thermal: Vec<f64> = (0..n)
            .map(|_| {
                let out = wall.outgoing(v_in, 1.0, &mut r);
                f64::from(out != [v_in[0], -v_in[1]])
            })
            .collect();
        let z = z_mean(&thermal, alpha, alpha * (1.0 - alpha));
        println!("maxwell alpha = {alpha}: thermal fraction z = {z:+.3}");
        assert!(z.abs() < 4.0, "alpha {alpha}: z = {z}");
    }
}

#[test]
fn maxwell_draws_the_coin_first_then_three_if_thermal() {
    let wall = MaxwellWall::new(0.8, 0.5).unwrap();
    let thermal = ThermalWall::new(0.8).unwrap();
    let mut r = rng(35);
    let v_in = [0.25, -0.5];
    for _ in 0..10_000 {
        // Replay the documented recipe on a copy of the generator.
        let mut replay = r.clone();
        let expected = if sample_unit_open(&mut replay) <= 0.5 {
            thermal.outgoing(v_in, 1.0, &mut replay)
        } else {
            [0.25, 0.5]
        };
        let (out, n) = contact_words(&wall, v_in, &mut r);
        assert_eq!(out, expected);
        assert_eq!(RngState::capture(&r), RngState::capture(&replay));
        assert_eq!(n, if out == [0.25, 0.5] { 1 } else { 4 });
    }
    const { assert!(<MaxwellWall as WallRule>::RANDOM) };
}

#[test]
fn maxwell_limits_are_specular_and_thermal() {
    let v_in = [0.7, -0.2];
    let mut r = rng(36);
    let never = MaxwellWall::new(1.0, 0.0).unwrap();
    let always = MaxwellWall::new(1.0, 1.0).unwrap();
    let thermal = ThermalWall::new(1.0).unwrap();
    for _ in 0..1000 {
        let (out, n) = contact_words(&never, v_in, &mut r);
        assert_eq!((out, n), ([0.7, 0.2], 1));
        let mut replay = r.clone();
        replay.next_u64();
        let (out, n) = contact_words(&always, v_in, &mut r);
        assert_eq!((out, n), (thermal.outgoing(v_in, 1.0, &mut replay), 4));
    }
    assert_eq!(always.temperature(), 1.0);
    assert_eq!(always.accommodation(), 1.0);
}

#[test]
fn constructors_validate_and_name_the_parameter() {
    let name = |e: WallError| match e {
        WallError::OutOfRange { name, .. } => name,
    };
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(name(ThermalWall::new(bad).unwrap_err()), "temperature");
        assert_eq!(name(MaxwellWall::new(bad, 0.5).unwrap_err()), "temperature");
    }
    for bad in [-1e-300, 1.0 + f64::EPSILON, f64::NAN, f64::INFINITY, -0.5] {
        assert_eq!(name(InelasticWall::new(bad).unwrap_err()), "restitution");
        assert_eq!(
            name(MaxwellWall::new(1.0, bad).unwrap_err()),
            "accommodation"
        );
    }
    assert!(ThermalWall::new(f64::MIN_POSITIVE).is_ok());
    assert!(InelasticWall::new(0.0).is_ok() && InelasticWall::new(1.0).is_ok());
    assert!(MaxwellWall::new(3.0, 0.0).is_ok() && MaxwellWall::new(3.0, 1.0).is_ok());
    let message = ThermalWall::new(-2.0).unwrap_err().to_string();
    assert!(
        message.contains("temperature") && message.contains("-2"),
        "{message}"
    );
}

proptest! {
    #[test]
    fn maxwell_emits_into_the_system(
        seed: u64,
        alpha in 0.0f64..=1.0,
        vt in -1e3f64..1e3,
        vn in -1e3f64..-1e-300,
    ) {
        let wall = MaxwellWall::new(1.0, alpha).unwrap();
        let mut r = rng(seed);
        for _ in 0..50 {
            let out = wall.outgoing([vt, vn], 1.0, &mut r);
            prop_assert!(out[0].is_finite() && out[1] > 0.0);
        }
    }
}

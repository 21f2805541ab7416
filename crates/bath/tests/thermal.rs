//! The thermal wall: the emitted distribution, its energy flux, its
//! independence of the incoming velocity, and its draw count.

mod common;

use common::{
    correlation, ks_critical, ks_distance, normal_cdf, rayleigh_cdf, rng, z_mean, z_moment,
};
use edisks_bath::{RngState, ThermalWall, WallRule};
use proptest::{prop_assert, proptest};
use rand::Rng as _;
use std::f64::consts::PI;

const N: usize = 1_000_000;
const N_KS: usize = 100_000;
const Z_MAX: f64 = 4.0;
// A temperature and mass away from 1, so that a T/m mix-up shows.
const T: f64 = 2.5;
const MASS: f64 = 0.7;

fn emitted(seed: u64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let wall = ThermalWall::new(T).unwrap();
    let mut r = rng(seed);
    (0..n)
        .map(|i| {
            // A varying incoming velocity, which must not matter.
            let v_in = [(i % 7) as f64 - 3.0, -((i % 5) as f64)];
            let [vt, vn] = wall.outgoing(v_in, MASS, &mut r);
            (vt, vn)
        })
        .unzip()
}

fn check_z(what: &str, z: f64) {
    println!("{what}: z = {z:+.3}");
    assert!(z.abs() < Z_MAX, "{what}: z = {z}");
}

#[test]
fn mean_emitted_energy_is_three_halves_kt() {
    // E = m (vt^2 + vn^2) / 2: mean T/2 + T = 1.5 T; variance
    // (m^2/4)(var vt^2 + var vn^2) = (m^2/4)(2 + 4)(T/m)^2 = 1.5 T^2.
    // A half-Gaussian normal component would give 1.0 T: z near -400.
    let (vt, vn) = emitted(21, N);
    let energy: Vec<f64> = vt
        .iter()
        .zip(&vn)
        .map(|(a, b)| 0.5 * MASS * (a * a + b * b))
        .collect();
    check_z(
        "emitted energy / 1.5 kT",
        z_mean(&energy, 1.5 * T, 1.5 * T * T),
    );
}

#[test]
fn components_have_the_bath_moments() {
    let (vt, vn) = emitted(22, N);
    let s2 = T / MASS;
    check_z("thermal <vt>", z_moment(&vt, 1, 0.0, s2));
    check_z("thermal <vt^2>", z_moment(&vt, 2, s2, 3.0 * s2 * s2));
    check_z(
        "thermal <vn>",
        z_moment(&vn, 1, (PI / 2.0 * s2).sqrt(), 2.0 * s2),
    );
    check_z("thermal <vn^2>", z_moment(&vn, 2, 2.0 * s2, 8.0 * s2 * s2));
}

#[test]
fn components_follow_the_bath_laws() {
    let (vt, vn) = emitted(23, N_KS);
    let sigma = (T / MASS).sqrt();
    let crit = ks_critical(N_KS, 1e-3);
    let dt = ks_distance(&vt, |x| normal_cdf(x, sigma));
    let dn = ks_distance(&vn, |x| rayleigh_cdf(x, sigma));
    println!("thermal KS: D_t = {dt:.3e}, D_n = {dn:.3e} (critical {crit:.3e})");
    assert!(dt < crit && dn < crit);
}

#[test]
fn components_are_uncorrelated() {
    // Under independence the sample correlation has standard error 1/sqrt(n).
    let (vt, vn) = emitted(24, N);
    let root_n = (N as f64).sqrt();
    let vt2: Vec<f64> = vt.iter().map(|x| x * x).collect();
    check_z("corr(vt, vn)", correlation(&vt, &vn) * root_n);
    check_z("corr(vt^2, vn)", correlation(&vt2, &vn) * root_n);
    let m = N - 1;
    let lag = (m as f64).sqrt();
    check_z("corr(vt_i, vt_i+1)", correlation(&vt[..m], &vt[1..]) * lag);
    check_z("corr(vn_i, vn_i+1)", correlation(&vn[..m], &vn[1..]) * lag);
    check_z("corr(vn_i, vt_i+1)", correlation(&vn[..m], &vt[1..]) * lag);
}

#[test]
fn outgoing_ignores_the_incoming_velocity() {
    let wall = ThermalWall::new(T).unwrap();
    let mut r = rng(25);
    for _ in 0..1000 {
        let reference = wall.outgoing([0.0, -1.0], MASS, &mut r.clone());
        for v_in in [
            [5.0, -0.0],
            [-1e3, -1e-9],
            [0.3, -40.0],
            [f64::NAN, f64::NAN],
        ] {
            let got = wall.outgoing(v_in, MASS, &mut r.clone());
            assert_eq!(got.map(f64::to_bits), reference.map(f64::to_bits));
        }
        r.next_u64();
    }
}

#[test]
fn three_draws_per_contact() {
    let wall = ThermalWall::new(T).unwrap();
    let mut r = rng(26);
    for _ in 0..1000 {
        let mut expected = r.clone();
        (0..3).for_each(|_| {
            expected.next_u64();
        });
        wall.outgoing([1.0, -1.0], MASS, &mut r);
        assert_eq!(RngState::capture(&r), RngState::capture(&expected));
    }
    const { assert!(<ThermalWall as WallRule>::RANDOM) };
}

#[test]
fn mass_scales_the_velocity_as_one_over_sqrt_m() {
    // Same draws, masses 1 and 4: velocities exactly in ratio 2 (powers of 2
    // keep T/m and sqrt exact).
    let wall = ThermalWall::new(1.0).unwrap();
    let mut r = rng(27);
    for _ in 0..1000 {
        let light = wall.outgoing([0.0, -1.0], 1.0, &mut r.clone());
        let heavy = wall.outgoing([0.0, -1.0], 4.0, &mut r);
        assert_eq!(light, heavy.map(|v| 2.0 * v));
    }
}

proptest! {
    #[test]
    fn emitted_velocity_is_finite_and_leaves_the_wall(
        seed: u64,
        temperature in 1e-6f64..1e6,
        mass in 1e-6f64..1e6,
        vt in -1e6f64..1e6,
        vn in -1e6f64..=0.0,
    ) {
        let wall = ThermalWall::new(temperature).unwrap();
        let mut r = rng(seed);
        for _ in 0..100 {
            let out = wall.outgoing([vt, vn], mass, &mut r);
            prop_assert!(out[0].is_finite() && out[1].is_finite());
            prop_assert!(out[1] > 0.0, "normal component {}", out[1]);
        }
    }
}

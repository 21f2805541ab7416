//! The samplers against their exact laws: moments of 1e6 draws within 4
//! exact standard errors, Kolmogorov-Smirnov on 1e5 draws at the 1e-3
//! level, ranges, draw counts and pinned values.

mod common;

use common::{
    correlation, ks_critical, ks_distance, normal_cdf, rayleigh_cdf, rng, z_mean, z_moment,
};
use edisks_bath::{
    Rng, RngState, sample_gaussian, sample_rayleigh_flux, sample_unit_interior, sample_unit_open,
};
use std::f64::consts::PI;

const N_MOMENTS: usize = 1_000_000;
const N_KS: usize = 100_000;
const Z_MAX: f64 = 4.0;
const KS_ALPHA: f64 = 1e-3;

fn draws(seed: u64, n: usize, mut f: impl FnMut(&mut Rng) -> f64) -> Vec<f64> {
    let mut r = rng(seed);
    (0..n).map(|_| f(&mut r)).collect()
}

fn check_z(what: &str, z: f64) {
    println!("{what}: z = {z:+.3}");
    assert!(z.abs() < Z_MAX, "{what}: z = {z}");
}

fn check_ks(what: &str, samples: &[f64], cdf: impl Fn(f64) -> f64) {
    let d = ks_distance(samples, cdf);
    let crit = ks_critical(samples.len(), KS_ALPHA);
    println!("{what}: KS D = {d:.3e} (critical {crit:.3e})");
    assert!(d < crit, "{what}: KS D = {d} >= {crit}");
}

/// How many 64-bit words `f` consumes, checked to be the same every call.
fn words_drawn(f: impl Fn(&mut Rng)) -> usize {
    use rand::Rng as _;
    let mut counts = Vec::new();
    for seed in 0..50 {
        let mut used = rng(seed);
        f(&mut used);
        let mut reference = rng(seed);
        let n = (0..10)
            .find(|_| {
                let same = RngState::capture(&reference) == RngState::capture(&used);
                reference.next_u64();
                same
            })
            .expect("more than 10 draws");
        counts.push(n);
    }
    assert!(counts.iter().all(|&c| c == counts[0]), "{counts:?}");
    counts[0]
}

#[test]
fn unit_open_moments_and_range() {
    let u = draws(1, N_MOMENTS, sample_unit_open);
    assert!(u.iter().all(|&x| x > 0.0 && x <= 1.0));
    check_z("unit_open mean", z_mean(&u, 0.5, 1.0 / 12.0));
    let centred: Vec<f64> = u.iter().map(|x| (x - 0.5) * (x - 0.5)).collect();
    // E (u - 1/2)^2 = 1/12, E (u - 1/2)^4 = 1/80.
    check_z(
        "unit_open variance",
        z_mean(&centred, 1.0 / 12.0, 1.0 / 80.0 - 1.0 / 144.0),
    );
    check_ks("unit_open", &u[..N_KS], |x| x.clamp(0.0, 1.0));
}

#[test]
fn unit_interior_moments_and_range() {
    let u = draws(2, N_MOMENTS, sample_unit_interior);
    assert!(u.iter().all(|&x| x > 0.0 && x < 1.0));
    check_z("unit_interior mean", z_mean(&u, 0.5, 1.0 / 12.0));
    let centred: Vec<f64> = u.iter().map(|x| (x - 0.5) * (x - 0.5)).collect();
    check_z(
        "unit_interior variance",
        z_mean(&centred, 1.0 / 12.0, 1.0 / 80.0 - 1.0 / 144.0),
    );
    check_ks("unit_interior", &u[..N_KS], |x| x.clamp(0.0, 1.0));
}

#[test]
fn unit_grids_are_exact() {
    use rand::Rng as _;
    // The extreme words map to the ends of the grids.
    let mut r = rng(3);
    let word = r.clone().next_u64();
    let u = sample_unit_open(&mut r);
    assert_eq!(u, ((word >> 11) + 1) as f64 / 2f64.powi(53));
    assert_eq!(((u64::MAX >> 11) + 1) as f64 / 2f64.powi(53), 1.0);
    let v = sample_unit_interior(&mut rng(3));
    assert_eq!(v, (2 * (word >> 12) + 1) as f64 / 2f64.powi(53));
}

#[test]
fn gaussian_moments() {
    let sigma = 1.7;
    let s2 = sigma * sigma;
    let v = draws(4, N_MOMENTS, |r| sample_gaussian(r, sigma));
    assert!(v.iter().all(|x| x.is_finite()));
    // E v^2k = (2k-1)!! sigma^2k: 1, 3, 15, 105.
    check_z("gaussian <v>", z_moment(&v, 1, 0.0, s2));
    check_z("gaussian <v^2>", z_moment(&v, 2, s2, 3.0 * s2 * s2));
    check_z(
        "gaussian <v^4>",
        z_moment(&v, 4, 3.0 * s2 * s2, 105.0 * s2.powi(4)),
    );
    check_z("gaussian <v^3>", z_moment(&v, 3, 0.0, 15.0 * s2.powi(3)));
}

#[test]
fn gaussian_ks() {
    let sigma = 0.8;
    let v = draws(5, N_KS, |r| sample_gaussian(r, sigma));
    check_ks("gaussian", &v, |x| normal_cdf(x, sigma));
}

#[test]
fn gaussian_draws_are_serially_uncorrelated() {
    let v = draws(6, N_MOMENTS, |r| sample_gaussian(r, 1.0));
    let n = v.len() - 1;
    let rho = correlation(&v[..n], &v[1..]);
    check_z("gaussian lag-1 correlation", rho * (n as f64).sqrt());
    let sq: Vec<f64> = v.iter().map(|x| x * x).collect();
    let rho2 = correlation(&sq[..n], &sq[1..]);
    check_z("gaussian^2 lag-1 correlation", rho2 * (n as f64).sqrt());
}

#[test]
fn rayleigh_moments_and_range() {
    let sigma = 0.6;
    let s2 = sigma * sigma;
    let v = draws(7, N_MOMENTS, |r| sample_rayleigh_flux(r, sigma));
    assert!(v.iter().all(|&x| x > 0.0 && x.is_finite()));
    // E v^k = sigma^k 2^(k/2) Gamma(1 + k/2): sqrt(pi/2), 2, 8, and 384 for k = 8.
    let m1 = sigma * (PI / 2.0).sqrt();
    check_z("rayleigh <v>", z_moment(&v, 1, m1, 2.0 * s2));
    check_z("rayleigh <v^2>", z_moment(&v, 2, 2.0 * s2, 8.0 * s2 * s2));
    check_z(
        "rayleigh <v^4>",
        z_moment(&v, 4, 8.0 * s2 * s2, 384.0 * s2.powi(4)),
    );
}

#[test]
fn rayleigh_ks() {
    let sigma = 2.3;
    let v = draws(8, N_KS, |r| sample_rayleigh_flux(r, sigma));
    check_ks("rayleigh", &v, |x| rayleigh_cdf(x, sigma));
}

#[test]
fn draw_counts() {
    assert_eq!(
        words_drawn(|r| {
            let _ = sample_unit_open(r);
        }),
        1
    );
    assert_eq!(
        words_drawn(|r| {
            let _ = sample_unit_interior(r);
        }),
        1
    );
    assert_eq!(
        words_drawn(|r| {
            let _ = sample_gaussian(r, 1.0);
        }),
        2
    );
    assert_eq!(
        words_drawn(|r| {
            let _ = sample_rayleigh_flux(r, 1.0);
        }),
        1
    );
}

#[test]
fn seed_1_values_are_pinned() {
    // Regression values, bit for bit: a change of generator, grid, or of the
    // portable ln / cos breaks them (and would break old checkpoints' runs).
    let mut r = rng(1);
    let got = [
        sample_unit_open(&mut r).to_bits(),
        sample_gaussian(&mut r, 1.0).to_bits(),
        sample_rayleigh_flux(&mut r, 1.0).to_bits(),
        sample_gaussian(&mut r, 1.0).to_bits(),
    ];
    assert_eq!(got, PINNED, "{got:#018x?}");
}

const PINNED: [u64; 4] = [
    0x3fe9_f8ba_0fed_e079, // u = 0.8116121588818849
    0x3fe3_c14f_5d97_2985, // 0.6173474147738466
    0x3fe8_7c3c_0d9e_0f55, // 0.7651653543439162
    0xbff8_c857_d73b_c80b, // -1.5489118964728757
];

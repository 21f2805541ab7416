//! Property tests of the observables' public API against closed forms:
//! the two-component flatness (Gaussian 3, Laplace 6, mixtures, moments of
//! the density, the measured flatness of a layer), the two-component
//! maximum-likelihood fit (parameters and errors over the parameter
//! space), the dynamical structure factor (Parseval, shifts in x and t,
//! travelling waves) and block-average errors of AR(1) series.
//!
//! Random draws inside a case come from a Xoshiro256++ seeded by the case;
//! the statistical properties also run proptest from a fixed seed, so every
//! run checks the same cases (thresholds are several standard deviations,
//! so a failure points at the code, not at bad luck).

use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

use edisks_engine::{Observer, Snapshot, SystemInfo};
use edisks_geometry::Vec2;
use edisks_observables::structure_factor::{
    MeanRemoval, StructureFactor, StructureFactorSpec, TimeWindow,
};
use edisks_observables::{
    Bins, Blocking, Estimate, Held, Histogram, Observables, ObservablesSpec, TwoComponent, fit,
    flatness, gamma,
};
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, RngSeed};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus as Rng;

// ------------------------------------------------------------- helpers

fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// Uniform in (0, 1].
fn uniform_open(r: &mut Rng) -> f64 {
    1.0 - r.random::<f64>()
}

/// Standard normal (Box-Muller, one of the pair).
fn gaussian(r: &mut Rng) -> f64 {
    let u = uniform_open(r);
    let v: f64 = r.random();
    (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
}

/// Gamma(shape, 1) (Marsaglia and Tsang; shape < 1 by boosting).
fn gamma_draw(r: &mut Rng, shape: f64) -> f64 {
    if shape < 1.0 {
        let u = uniform_open(r);
        return gamma_draw(r, shape + 1.0) * u.powf(1.0 / shape);
    }
    let d = shape - 1.0 / 3.0;
    let c = 1.0 / (9.0 * d).sqrt();
    loop {
        let x = gaussian(r);
        let v = 1.0 + c * x;
        if v <= 0.0 {
            continue;
        }
        let v = v * v * v;
        if uniform_open(r).ln() < 0.5 * x * x + d - d * v + d * v.ln() {
            return d * v;
        }
    }
}

/// A draw from p phi_S + (1 - p) phi_G: |x/x0|^beta of the stretched part
/// is Gamma(1/beta, 1).
fn two_component_draw(r: &mut Rng, law: &TwoComponent) -> f64 {
    if r.random::<f64>() < law.p {
        let x0 = law.x0_over_sigma_g * law.sigma_g;
        let m = x0 * gamma_draw(r, 1.0 / law.beta).powf(1.0 / law.beta);
        if r.random::<bool>() { m } else { -m }
    } else {
        law.sigma_g * gaussian(r)
    }
}

/// A proptest configuration of `cases` cases drawn from a fixed seed.
fn fixed(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        rng_seed: RngSeed::Fixed(seed),
        ..cases_of(cases)
    }
}

/// `cases` cases, failures saved under `proptest-regressions/` (the
/// default looks for a lib.rs beside this file and finds none).
fn cases_of(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/properties.txt",
        ))),
        ..ProptestConfig::default()
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ------------------------------------------------------------ flatness

/// The full-line moments (int phi, int x^2 phi, int x^4 phi) of the law's
/// density by the trapezoid rule in u = ln x (the integrand is smooth and
/// decays doubly exponentially at both ends, so the rule converges
/// geometrically; the cusp of beta < 1 at x = 0 is x^beta = e^(beta u),
/// smooth in u).
fn density_moments(law: &TwoComponent) -> [f64; 3] {
    let s = law.sigma_g;
    let x0 = law.x0_over_sigma_g * s;
    let lo = (1e-13 * s).ln();
    let hi = (60.0 * s).max(x0 * 150f64.powf(1.0 / law.beta)).ln();
    let steps = ((hi - lo) / 2e-3).ceil() as usize;
    let h = (hi - lo) / steps as f64;
    let mut m = [0.0; 3];
    for j in 0..=steps {
        let x = (lo + j as f64 * h).exp();
        let end = if j == 0 || j == steps { 0.5 } else { 1.0 };
        let w = 2.0 * end * h * x * law.density(x);
        m[0] += w;
        m[1] += w * x * x;
        m[2] += w * x.powi(4);
    }
    m
}

proptest! {
    #![proptest_config(cases_of(128))]

    #[test]
    fn a_gaussian_alone_has_flatness_three_whatever_the_shape(
        x0 in 0.1f64..10.0,
        beta in 0.2f64..5.0,
    ) {
        let f = flatness(x0, beta, 0.0);
        prop_assert!((f - 3.0).abs() < 1e-12, "f = {}", f);
    }

    #[test]
    fn a_laplace_alone_has_flatness_six_whatever_its_width(x0 in 0.05f64..20.0) {
        let f = flatness(x0, 1.0, 1.0);
        prop_assert!((f - 6.0).abs() < 1e-12, "f = {}", f);
    }

    #[test]
    fn the_stretched_part_alone_has_a_flatness_free_of_its_width(
        x0 in 0.05f64..20.0,
        y0 in 0.05f64..20.0,
        beta in 0.3f64..4.0,
    ) {
        // Scale invariance: phi_S(x) dx is a function of x / x0 only, so
        // its flatness G(5/b) G(1/b) / G(3/b)^2 does not depend on x0.
        let (f, g) = (flatness(x0, beta, 1.0), flatness(y0, beta, 1.0));
        let closed = gamma(5.0 / beta) * gamma(1.0 / beta) / gamma(3.0 / beta).powi(2);
        prop_assert!(relative(f, closed) < 1e-12, "{} vs {}", f, closed);
        prop_assert!(relative(g, closed) < 1e-12, "{} vs {}", g, closed);
        // The same through the law: sigma_G is absent from the flatness.
        let law = |sigma_g| TwoComponent { sigma_g, x0_over_sigma_g: x0, beta, p: 1.0 };
        prop_assert_eq!(law(0.01).flatness(), law(3.0).flatness());
    }

    #[test]
    fn mixtures_with_a_laplace_or_a_gaussian_have_their_closed_form_flatness(
        x0 in 0.1f64..5.0,
        p in 0.0f64..=1.0,
    ) {
        // beta = 1: a Laplace of scale x0 (moments 2 x0^2, 24 x0^4) with a
        // unit Gaussian (1, 3).
        let q = 1.0 - p;
        let laplace = (24.0 * p * x0.powi(4) + 3.0 * q) / (2.0 * p * x0 * x0 + q).powi(2);
        let f = flatness(x0, 1.0, p);
        prop_assert!(relative(f, laplace) < 1e-12, "{} vs {}", f, laplace);
        // beta = 2: a Gaussian of variance v = x0^2 / 2 with a unit one,
        // f = 3 (p v^2 + q) / (p v + q)^2.
        let v = 0.5 * x0 * x0;
        let two = 3.0 * (p * v * v + q) / (p * v + q).powi(2);
        let f = flatness(x0, 2.0, p);
        prop_assert!(relative(f, two) < 1e-12, "{} vs {}", f, two);
    }
}

proptest! {
    #![proptest_config(cases_of(48))]

    #[test]
    fn the_flatness_formula_is_the_fourth_moment_ratio_of_the_density(
        sigma_g in 0.01f64..2.0,
        x0 in 0.8f64..3.0,
        beta in 0.5f64..1.5,
        p in 0.0f64..=1.0,
    ) {
        let law = TwoComponent { sigma_g, x0_over_sigma_g: x0, beta, p };
        let [m0, m2, m4] = density_moments(&law);
        prop_assert!((m0 - 1.0).abs() < 1e-9, "density integrates to {}", m0);
        let numeric = m4 / (m2 * m2);
        let f = flatness(x0, beta, p);
        prop_assert!(relative(numeric, f) < 1e-6, "numeric {} formula {}", numeric, f);
    }
}

/// The flatness of layer 0 that [`Observables`] measures from `samples`
/// snapshots of `n` disks resting in it, with v_x from `vx`.
fn measured_flatness(samples: usize, n: usize, mut vx: impl FnMut() -> f64) -> Estimate {
    let info = SystemInfo {
        n,
        width: n as f64,
        height: f64::INFINITY,
        g: 0.01,
        diameter: 1.0,
        mass: 1.0,
        periodic_y: false,
    };
    let mut spec = ObservablesSpec::nothing();
    spec.profiles.enabled = true;
    spec.block = 1;
    let mut obs = Observables::new(&spec, &info).expect("valid spec");
    let pos: Vec<Vec2> = (0..n).map(|i| Vec2::new(i as f64 + 0.5, 0.5)).collect();
    let images = vec![0; n];
    let mut vel = vec![Vec2::zeros(); n];
    for t in 0..samples {
        for v in vel.iter_mut() {
            *v = Vec2::new(vx(), 0.0);
        }
        obs.sample(&Snapshot {
            time: t as f64,
            index: t as u64,
            positions: &pos,
            velocities: &vel,
            images: &images,
            info: &info,
        });
    }
    let est: BTreeMap<String, Estimate> = obs.estimates();
    est["flatness_at_h_amax"]
}

proptest! {
    #![proptest_config(fixed(8, 11))]

    #[test]
    fn the_measured_flatness_is_invariant_under_scaling_the_velocities(
        seed in any::<u64>(),
        c in 0.01f64..100.0,
        beta in 0.7f64..1.2,
        p in 0.1f64..0.6,
    ) {
        let law = TwoComponent { sigma_g: 0.05, x0_over_sigma_g: 1.7, beta, p };
        let (mut r, mut s) = (rng(seed), rng(seed));
        let f = measured_flatness(200, 50, || two_component_draw(&mut r, &law));
        let g = measured_flatness(200, 50, || c * two_component_draw(&mut s, &law));
        prop_assert!(relative(g.value, f.value) < 1e-12, "{:?} vs {:?}", g, f);
        prop_assert!(relative(g.error, f.error) < 1e-8, "{:?} vs {:?}", g, f);
    }

    #[test]
    fn the_measured_flatness_of_two_component_draws_is_the_formula(
        seed in any::<u64>(),
        x0 in 1.3f64..2.2,
        beta in 0.7f64..1.2,
        p in 0.0f64..0.6,
    ) {
        // 4e5 iid draws: the blocked error is close to the iid one, and
        // the estimate is within five of it of the formula.
        let law = TwoComponent { sigma_g: 0.05, x0_over_sigma_g: x0, beta, p };
        let mut r = rng(seed);
        let f = measured_flatness(4000, 100, || two_component_draw(&mut r, &law));
        let want = law.flatness();
        prop_assert!(f.error > 0.0 && f.error < 0.1 * want, "{:?}", f);
        prop_assert!(
            (f.value - want).abs() < 5.0 * f.error,
            "measured {:?}, formula {}", f, want
        );
    }
}

// ---------------------------------------------------------------- fit

/// `draws` samples of `law` binned like the crate's own fit tests.
fn histogram(law: &TwoComponent, seed: u64, draws: usize) -> (Histogram, Bins) {
    let b = Bins {
        lo: -2.0,
        width: 4.0 / 801.0,
        bins: 801,
    };
    let mut h = Histogram::new(b.bins);
    let mut r = rng(seed);
    for _ in 0..draws {
        h.add(&b, two_component_draw(&mut r, law));
    }
    (h, b)
}

/// The z-scores (fitted - true) / error of the four parameters.
fn z_scores(law: &TwoComponent, seed: u64, draws: usize) -> [f64; 4] {
    let (h, b) = histogram(law, seed, draws);
    let f = fit(&h, &b, Held::None).expect("enough counts");
    let (got, truth) = (f.law.to_array(), law.to_array());
    let mut z = [0.0; 4];
    for i in 0..4 {
        assert!(
            f.errors[i].is_finite() && f.errors[i] > 0.0,
            "error {i} of {law:?}: {:?}",
            f.errors
        );
        z[i] = (got[i] - truth[i]) / f.errors[i];
    }
    z
}

fn law_strategy() -> impl Strategy<Value = TwoComponent> {
    (0.03f64..0.06, 1.3f64..2.2, 0.7f64..1.2, 0.15f64..0.6).prop_map(|(s, x, b, p)| TwoComponent {
        sigma_g: s,
        x0_over_sigma_g: x,
        beta: b,
        p,
    })
}

proptest! {
    #![proptest_config(fixed(6, 23))]

    #[test]
    fn the_free_fit_recovers_random_parameters_within_its_errors(
        law in law_strategy(),
        seed in any::<u64>(),
    ) {
        let z = z_scores(&law, seed, 200_000);
        eprintln!("{law:?}: z {z:.2?}");
        for (i, zi) in z.iter().enumerate() {
            prop_assert!(zi.abs() < 5.0, "parameter {} of {:?}: z = {:?}", i, law, z);
        }
    }
}

proptest! {
    #![proptest_config(fixed(2, 29))]

    #[test]
    fn the_fit_errors_cover_the_spread_of_repeats(law in law_strategy()) {
        // 8 repeats x 4 parameters: with right errors the rms z-score is 1
        // within about 0.125 (chi^2 with 32 degrees of freedom); [0.6, 1.6]
        // fails errors off by a factor of about 2.
        let mut sum = 0.0;
        for rep in 0..8 {
            sum += z_scores(&law, 1000 + rep, 200_000).iter().map(|z| z * z).sum::<f64>();
        }
        let rms = (sum / 32.0).sqrt();
        eprintln!("{law:?}: rms z over 8 repeats x 4 parameters {rms:.3}");
        prop_assert!((0.6..1.6).contains(&rms), "{:?}: rms z = {}", law, rms);
    }
}

// ---------------------------------------------------- structure factor

/// Random heights on `n_x` columns and `n_t` times, with a mean and a
/// static profile so that mean removal matters.
fn noise_record(seed: u64, n_x: usize, n_t: usize) -> Vec<f64> {
    let mut r = rng(seed);
    let profile: Vec<f64> = (0..n_x).map(|_| gaussian(&mut r)).collect();
    let mut h = Vec::with_capacity(n_x * n_t);
    for _ in 0..n_t {
        for p in &profile {
            h.push(20.0 + p + gaussian(&mut r));
        }
    }
    h
}

fn window_of(hann: bool) -> TimeWindow {
    if hann {
        TimeWindow::Hann
    } else {
        TimeWindow::None
    }
}

fn removal_of(column: bool) -> MeanRemoval {
    if column {
        MeanRemoval::Column
    } else {
        MeanRemoval::Global
    }
}

/// The whole grid: every k up to N_gx / 2 and every omega up to Nyquist.
fn full_spec(window: TimeWindow, subtract: MeanRemoval, segments: usize) -> StructureFactorSpec {
    StructureFactorSpec {
        k_max_index: usize::MAX,
        omega_max_index: None,
        window,
        subtract,
        segments,
        ..StructureFactorSpec::default()
    }
}

/// Every stored value S(k_m, omega_l), m = 0..=m_max, l = -l_max..=l_max.
fn all_values(s: &StructureFactor, m_max: usize) -> Vec<f64> {
    let l = s.omega_max_index() as i64;
    (0..=m_max)
        .flat_map(|m| (-l..=l).map(move |l| (m, l)))
        .map(|(m, l)| s.s(m, l))
        .collect()
}

proptest! {
    #![proptest_config(cases_of(64))]

    #[test]
    fn the_structure_factor_sums_to_the_windowed_variance_parseval(
        seed in any::<u64>(),
        n_x in 2usize..40,
        n_t in 4usize..150,
        segments in 1usize..4,
        hann in any::<bool>(),
        column in any::<bool>(),
        dt in 0.01f64..10.0,
        width in 1.0f64..100.0,
    ) {
        // Over the full grid (m in 0..n_x, l in 0..n_s), Parseval gives
        // sum S = dt / (2 pi <w^2>) sum_{n, i} (w_n dh)^2 per segment, and
        // S is the mean over segments. Real h has S(-k, -w) = S(k, w), so
        // the full sum is that of `folded` over l = 0..=n_s/2, with every
        // 0 < m < n_x/2 counted twice.
        let n_s = n_t / segments;
        prop_assume!(n_s >= 2);
        let h = noise_record(seed, n_x, n_t);
        let spec = full_spec(window_of(hann), removal_of(column), segments);
        let s = StructureFactor::compute(&spec, &h, n_x, width, dt).unwrap();
        prop_assert_eq!(s.segments(), segments);
        prop_assert_eq!(s.omega_max_index(), n_s / 2);
        let mut sum = 0.0;
        for m in 0..=n_x / 2 {
            let twice = if m == 0 || 2 * m == n_x { 1.0 } else { 2.0 };
            for l in 0..=n_s / 2 {
                sum += twice * s.folded(m, l);
            }
        }
        // The expectation, independently.
        let used = &h[..n_s * segments * n_x];
        let mut offsets = vec![0.0; n_x];
        if column {
            for row in used.chunks_exact(n_x) {
                for (o, x) in offsets.iter_mut().zip(row) {
                    *o += x / (n_s * segments) as f64;
                }
            }
        } else {
            offsets.fill(used.iter().sum::<f64>() / used.len() as f64);
        }
        let w: Vec<f64> = (0..n_s)
            .map(|n| if hann { 0.5 * (1.0 - (TAU * n as f64 / n_s as f64).cos()) } else { 1.0 })
            .collect();
        let w2 = w.iter().map(|x| x * x).sum::<f64>() / n_s as f64;
        let mut power = 0.0;
        for (row_index, row) in used.chunks_exact(n_x).enumerate() {
            let wn = w[row_index % n_s];
            for (x, o) in row.iter().zip(&offsets) {
                power += (wn * (x - o)).powi(2);
            }
        }
        let want = dt / (2.0 * PI * w2) * power / segments as f64;
        prop_assert!(relative(sum, want) < 1e-9, "sum {} vs {}", sum, want);
        // Every value is a power.
        prop_assert!(all_values(&s, n_x / 2).iter().all(|v| *v >= 0.0));
    }

    #[test]
    fn the_structure_factor_is_invariant_under_circular_shifts_in_x(
        seed in any::<u64>(),
        n_x in 2usize..40,
        n_t in 4usize..100,
        shift in 0usize..40,
        segments in 1usize..4,
        hann in any::<bool>(),
        column in any::<bool>(),
        offset in -50.0f64..50.0,
    ) {
        // x is periodic: rolling every row by `shift` columns multiplies
        // each Fourier coefficient by a phase. A constant added to h is
        // removed with the mean. Neither changes any |.|^2.
        prop_assume!(n_t / segments >= 2);
        let h = noise_record(seed, n_x, n_t);
        let mut g = h.clone();
        for (a, b) in g.chunks_exact_mut(n_x).zip(h.chunks_exact(n_x)) {
            for i in 0..n_x {
                a[(i + shift) % n_x] = b[i] + offset;
            }
        }
        let spec = full_spec(window_of(hann), removal_of(column), segments);
        let s = StructureFactor::compute(&spec, &h, n_x, 10.0, 0.5).unwrap();
        let t = StructureFactor::compute(&spec, &g, n_x, 10.0, 0.5).unwrap();
        let (a, b) = (all_values(&s, n_x / 2), all_values(&t, n_x / 2));
        let top = a.iter().cloned().fold(0.0, f64::max);
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            prop_assert!((x - y).abs() <= 1e-9 * top, "cell {}: {} vs {}", i, x, y);
        }
    }

    #[test]
    fn the_structure_factor_is_invariant_under_circular_shifts_in_t(
        seed in any::<u64>(),
        n_x in 2usize..32,
        n_s in 2usize..60,
        segments in 1usize..4,
        shift in 0usize..200,
        column in any::<bool>(),
        hann in any::<bool>(),
    ) {
        // The periodogram treats each segment as one period: with one
        // segment and no window, rolling the record by any number of
        // samples only changes phases. With a window (which is not
        // shift-invariant) or several segments, rolling by whole segments
        // permutes the segments, and S is their mean. What is not exact
        // (a shift by part of a segment under a window) is not asserted.
        let n_t = n_s * segments;
        let h = noise_record(seed, n_x, n_t);
        let by = if segments == 1 && !hann { shift % n_t } else { (shift % segments) * n_s };
        let mut g = vec![0.0; h.len()];
        for n in 0..n_t {
            let to = (n + by) % n_t;
            g[to * n_x..(to + 1) * n_x].copy_from_slice(&h[n * n_x..(n + 1) * n_x]);
        }
        let spec = full_spec(window_of(hann), removal_of(column), segments);
        let s = StructureFactor::compute(&spec, &h, n_x, 3.0, 0.25).unwrap();
        let t = StructureFactor::compute(&spec, &g, n_x, 3.0, 0.25).unwrap();
        let (a, b) = (all_values(&s, n_x / 2), all_values(&t, n_x / 2));
        let top = a.iter().cloned().fold(0.0, f64::max);
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            prop_assert!((x - y).abs() <= 1e-9 * top, "cell {} (shift {}): {} vs {}", i, by, x, y);
        }
        if segments > 1 {
            // The errors over segments are permutation-invariant too.
            for m in 0..=n_x / 2 {
                for l in 0..=n_s / 2 {
                    let (x, y) = (s.folded_error(m, l), t.folded_error(m, l));
                    prop_assert!((x - y).abs() <= 1e-9 * top, "error ({}, {}): {} vs {}", m, l, x, y);
                }
            }
        }
    }

    #[test]
    fn a_travelling_wave_is_found_at_its_grid_point_and_direction(
        n_x in 3usize..48,
        n_s in 4usize..64,
        segments in 1usize..4,
        m_frac in 0.0f64..1.0,
        l_frac in 0.0f64..1.0,
        forward in any::<bool>(),
        hann in any::<bool>(),
        amplitude in 0.1f64..10.0,
        phase in 0.0f64..TAU,
        h0 in -100.0f64..100.0,
        t0 in 0.0f64..1e3,
        dt in 0.01f64..5.0,
        width in 1.0f64..200.0,
    ) {
        // h = h0 + A cos(k_m x_i -+ w t_n + phase) with 0 < m < N_gx/2 and
        // 0 < l < n_s/2 (away from the Nyquist cells, where the direction
        // is not defined). The wave's frequency is a grid frequency of each
        // segment, so it is periodic in every one of them.
        prop_assume!((n_x - 1) / 2 >= 1 && (n_s - 1) / 2 >= 1);
        let m = 1 + (m_frac * ((n_x - 1) / 2) as f64) as usize;
        let l = 1 + (l_frac * ((n_s - 1) / 2) as f64) as usize;
        let m = m.min((n_x - 1) / 2);
        let l = l.min((n_s - 1) / 2);
        let sign = if forward { 1.0 } else { -1.0 };
        let n_t = n_s * segments;
        let k = TAU * m as f64 / width;
        let omega = TAU * l as f64 / (n_s as f64 * dt);
        let times: Vec<f64> = (0..n_t).map(|n| t0 + n as f64 * dt).collect();
        let mut h = Vec::with_capacity(n_x * n_t);
        for &t in &times {
            for i in 0..n_x {
                let x = (i as f64 + 0.5) * width / n_x as f64;
                h.push(h0 + amplitude * (k * x - sign * omega * (t - t0) + phase).cos());
            }
        }
        let spec = full_spec(window_of(hann), MeanRemoval::Global, segments);
        let s = StructureFactor::of_record(&spec, &times, &h, n_x, width).unwrap();
        let p = s.peak().unwrap();
        prop_assert_eq!((p.m, p.l), (m, l));
        prop_assert_eq!(p.direction, sign);
        prop_assert!(relative(p.k, k) < 1e-12, "k {} vs {}", p.k, k);
        prop_assert!(relative(p.omega, omega) < 1e-9, "omega {} vs {}", p.omega, omega);
        // All the power of the stored half (m >= 0) of the spectrum,
        // dt A^2 N_gx n_s / (8 pi), is in the wave: in its one cell without
        // a window; with the Hann window in it and its two neighbours in
        // omega, in the ratio 4 : 1 : 1 (a neighbour past the Nyquist
        // frequency wraps round to the other sign).
        let total = dt * amplitude * amplitude * (n_x * n_s) as f64 / (8.0 * PI);
        let signed = sign as i64 * l as i64;
        let n = n_s as i64;
        let wrap = |x: i64| x.rem_euclid(n);
        let expected = |mm: usize, x: i64| -> f64 {
            if mm != m {
                return 0.0;
            }
            let cell = wrap(x);
            if !hann {
                return if cell == wrap(signed) { total } else { 0.0 };
            }
            let mut e = 0.0;
            if cell == wrap(signed) {
                e += total * 4.0 / 6.0;
            }
            for side in [signed - 1, signed + 1] {
                if cell == wrap(side) {
                    e += total / 6.0;
                }
            }
            e
        };
        let l_max = s.omega_max_index() as i64;
        prop_assert_eq!(l_max, n / 2);
        for mm in 0..=n_x / 2 {
            for x in -l_max..=l_max {
                let (got, want) = (s.s(mm, x), expected(mm, x));
                prop_assert!(
                    (got - want).abs() < 1e-9 * total,
                    "S({}, {}) = {} vs {}", mm, x, got, want
                );
            }
        }
        let want = expected(m, signed) + expected(m, -signed);
        prop_assert!(relative(p.s, want) < 1e-9, "peak {} vs {}", p.s, want);
        if segments > 1 {
            // Identical segments: no spread, only the grid's quantisation.
            prop_assert!(p.s_err < 1e-9 * total, "s_err {}", p.s_err);
            let dk = TAU / width;
            prop_assert!(relative(p.k_err, dk / 12f64.sqrt()) < 1e-9);
        }
    }
}

// ------------------------------------------------------------ blocking

/// The blocked error, the naive (level-0) error and whether the plateau
/// rule converged, for a unit-variance AR(1) series
/// x_t = a x_{t-1} + sqrt(1 - a^2) e_t started in its stationary law.
fn blocked_ar1(seed: u64, a: f64, n: usize) -> (f64, f64, bool) {
    let mut r = rng(seed);
    let c = (1.0 - a * a).sqrt();
    let mut x = gaussian(&mut r);
    let mut b = Blocking::new(1);
    for _ in 0..n {
        b.push(&[x]);
        x = a * x + c * gaussian(&mut r);
    }
    let naive = b.level_errors(&[1.0])[0].error;
    (b.error_of(0), naive, b.converged(&[1.0]))
}

/// The standard error of the mean of n samples of that series,
/// sqrt((1 + a)/(1 - a) / n) to O(1/n^2).
fn ar1_truth(a: f64, n: usize) -> f64 {
    let nf = n as f64;
    let tau = (1.0 + a) / (1.0 - a) - 2.0 * a * (1.0 - a.powi(n as i32)) / (nf * (1.0 - a).powi(2));
    (tau / nf).sqrt()
}

fn check_ar1(seed: u64, a: f64, n: usize) -> Result<(), TestCaseError> {
    let (e, naive, converged) = blocked_ar1(seed, a, n);
    let truth = ar1_truth(a, n);
    let ratio = e / truth;
    eprintln!(
        "AR(1) a = {a:.3}, n = {n}: blocked/true {ratio:.3}, naive/true {:.3}",
        naive / truth
    );
    prop_assert!(converged, "a = {}: the plateau rule did not converge", a);
    prop_assert!(
        (0.7..1.4).contains(&ratio),
        "a = {}: blocked {:.4e}, true {:.4e}, ratio {:.3}",
        a,
        e,
        truth,
        ratio
    );
    // The naive error is sigma / sqrt(n) with sigma = 1 ...
    let iid = 1.0 / (n as f64).sqrt();
    prop_assert!(relative(naive, iid) < 0.05, "naive {} vs {}", naive, iid);
    // ... which the same band rejects once a > 0.35: the check can fail.
    if a > 0.35 {
        prop_assert!(
            naive / truth < 0.7,
            "a = {}: naive/true {}",
            a,
            naive / truth
        );
    }
    Ok(())
}

#[test]
fn blocking_errors_of_ar1_series_at_fixed_correlations_match_theory() {
    for (seed, a) in [(1, 0.0), (2, 0.5), (3, 0.9), (4, 0.97)] {
        check_ar1(seed, a, 1 << 18).unwrap();
    }
}

proptest! {
    #![proptest_config(fixed(6, 31))]

    #[test]
    fn blocking_errors_of_ar1_series_match_theory_over_correlation_times(
        a in 0.0f64..0.97,
        log2_n in 16u32..=18,
        seed in any::<u64>(),
    ) {
        check_ar1(seed, a, 1 << log2_n)?;
    }
}

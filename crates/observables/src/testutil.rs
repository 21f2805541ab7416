//! Synthetic draws for the tests (fixed seeds; no distribution crate).

use edisks_engine::SystemInfo;
use rand::{RngExt, SeedableRng};

/// The generator of every test.
pub type Rng = rand_xoshiro::Xoshiro256PlusPlus;

/// A generator with a fixed seed.
pub fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// A uniform draw in (0, 1].
pub fn uniform_open(r: &mut Rng) -> f64 {
    1.0 - r.random::<f64>()
}

/// A standard normal draw (Box-Muller; one of the pair is discarded, which
/// keeps the state trivially serialisable and costs nothing that matters).
pub fn gaussian(r: &mut Rng) -> f64 {
    let u = uniform_open(r);
    let v: f64 = r.random();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// A Laplace draw with unit scale (density exp(-|x|)/2).
pub fn laplace(r: &mut Rng) -> f64 {
    let e = -uniform_open(r).ln();
    if r.random::<bool>() { e } else { -e }
}

/// A Gamma(shape, 1) draw (Marsaglia and Tsang 2000; shape < 1 by boosting).
pub fn gamma(r: &mut Rng, shape: f64) -> f64 {
    if shape < 1.0 {
        let u = uniform_open(r);
        return gamma(r, shape + 1.0) * u.powf(1.0 / shape);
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
        let u = uniform_open(r);
        if u.ln() < 0.5 * x * x + d - d * v + d * v.ln() {
            return d * v;
        }
    }
}

/// A draw from the stretched exponential beta/(2 x0 Gamma(1/beta))
/// exp(-|x/x0|^beta): |x/x0|^beta is Gamma(1/beta, 1).
pub fn stretched(r: &mut Rng, x0: f64, beta: f64) -> f64 {
    let g = gamma(r, 1.0 / beta);
    let m = x0 * g.powf(1.0 / beta);
    if r.random::<bool>() { m } else { -m }
}

/// A draw from p phi_S + (1 - p) phi_G.
pub fn two_component(r: &mut Rng, sigma_g: f64, x0: f64, beta: f64, p: f64) -> f64 {
    if r.random::<f64>() < p {
        stretched(r, x0, beta)
    } else {
        sigma_g * gaussian(r)
    }
}

/// An open column of `n` unit disks, `width` wide, under g = 0.01: the
/// system most unit tests measure.
pub fn column_info(n: usize, width: f64) -> SystemInfo {
    SystemInfo {
        n,
        width,
        height: f64::INFINITY,
        g: 0.01,
        diameter: 1.0,
        mass: 1.0,
        periodic_y: false,
    }
}

//! Spatio-temporal observables on synthetic configurations with known
//! answers: surface height, S(k, omega), fluidized holes, displacements,
//! band currents, and exact checkpoint round-trips.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use edisks_engine::{Snapshot, SystemInfo};
use edisks_geometry::Vec2;
use edisks_observables::current::{Current, CurrentSpec};
use edisks_observables::displacement::{Displacement, DisplacementSpec};
use edisks_observables::holes::{Holes, HolesSpec};
use edisks_observables::structure_factor::{StructureFactor, StructureFactorSpec, TimeWindow};
use edisks_observables::surface::{Surface, SurfaceReading, SurfaceReference, SurfaceSpec};
use edisks_observables::{Accumulator, Estimate, Table};

/// SplitMix64: a fixed-seed generator for the noise (no rand dependency).
struct Mix(u64);
impl Mix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [-a, a).
    fn sym(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next() - 1.0)
    }
}

fn system(n: usize, width: f64) -> SystemInfo {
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

/// Feeds one configuration to an accumulator.
fn feed<A: Accumulator>(
    acc: &mut A,
    info: &SystemInfo,
    time: f64,
    index: u64,
    pos: &[Vec2],
    vel: &[Vec2],
    images: &[i64],
) {
    acc.sample(&Snapshot {
        time,
        index,
        positions: pos,
        velocities: vel,
        images,
        info,
    });
}

fn feed_still<A: Accumulator>(acc: &mut A, info: &SystemInfo, time: f64, index: u64, pos: &[Vec2]) {
    let vel = vec![Vec2::zeros(); pos.len()];
    let images = vec![0; pos.len()];
    feed(acc, info, time, index, pos, &vel, &images);
}

fn estimates<A: Accumulator>(acc: &A) -> BTreeMap<String, Estimate> {
    let mut out = BTreeMap::new();
    acc.estimates(&mut out);
    out
}

fn tables<A: Accumulator>(acc: &A) -> Vec<Table> {
    let mut out = Vec::new();
    acc.tables(&mut out);
    out
}

fn table<'a>(tables: &'a [Table], name: &str) -> &'a Table {
    tables
        .iter()
        .find(|t| t.name == name)
        .unwrap_or_else(|| panic!("no table {name}"))
}

/// Columns of disks stacked squarely (centres at x_i, 0.5, 1.5, ...): each
/// d x d cell of a column holds exactly one disk, area fraction pi/4.
fn stacks(heights: &[usize]) -> Vec<Vec2> {
    let mut p = Vec::new();
    for (i, &h) in heights.iter().enumerate() {
        for j in 0..h {
            p.push(Vec2::new(i as f64 + 0.5, j as f64 + 0.5));
        }
    }
    p
}

// ---------------------------------------------------------------- S(k, w)

/// A travelling wave `h = h0 + A cos(k0 x - w0 t) + noise` on the grid.
fn wave(n_x: usize, n_t: usize, dt: f64, m0: usize, l0: usize, sign: f64, noise: f64) -> Vec<f64> {
    let width = n_x as f64;
    let (k0, w0) = (
        2.0 * PI * m0 as f64 / width,
        2.0 * PI * l0 as f64 / (n_t as f64 * dt),
    );
    let mut rng = Mix(7);
    let mut h = Vec::with_capacity(n_x * n_t);
    for n in 0..n_t {
        let t = n as f64 * dt;
        for i in 0..n_x {
            let x = i as f64 + 0.5;
            h.push(15.0 + 2.0 * (k0 * x - sign * w0 * t).cos() + rng.sym(noise));
        }
    }
    h
}

#[test]
fn travelling_wave_recovers_its_peak() {
    let (n_x, n_t, dt, m0, l0) = (64, 256, 2.0, 3, 7);
    for window in [TimeWindow::None, TimeWindow::Hann] {
        let spec = StructureFactorSpec {
            window,
            ..StructureFactorSpec::default()
        };
        for sign in [1.0, -1.0] {
            let h = wave(n_x, n_t, dt, m0, l0, sign, 1.0);
            let s = StructureFactor::compute(&spec, &h, n_x, n_x as f64, dt).unwrap();
            let p = s.peak().unwrap();
            assert_eq!((p.m, p.l), (m0, l0), "{window:?} {sign}");
            assert_eq!(p.direction, sign);
            assert!((p.k - 2.0 * PI * 3.0 / 64.0).abs() < 1e-15);
            assert!((p.omega - 2.0 * PI * 7.0 / 512.0).abs() < 1e-15);
        }
    }
    // Normalisation: a noiseless wave of amplitude A has
    // S(k0, w0) = dt A^2 N_gx n_t / (8 pi), and nothing elsewhere.
    let h = wave(n_x, n_t, dt, m0, l0, 1.0, 0.0);
    let s =
        StructureFactor::compute(&StructureFactorSpec::default(), &h, n_x, n_x as f64, dt).unwrap();
    let expect = dt * 4.0 * (n_x * n_t) as f64 / (8.0 * PI);
    let got = s.s(m0, l0 as i64);
    assert!((got / expect - 1.0).abs() < 1e-10, "{got} vs {expect}");
    assert!(s.s(m0, -(l0 as i64)) < 1e-18 * expect);
    assert!(s.s(m0 + 1, l0 as i64) < 1e-18 * expect);
    let t = s.table();
    assert_eq!(
        t.columns,
        [
            "k",
            "omega",
            "s",
            "s_err",
            "s_plus",
            "s_plus_err",
            "s_minus",
            "s_minus_err"
        ]
    );
    assert_eq!(t.rows.len(), 21 * 129);
    // One segment: the paper's periodogram, no errors.
    let p = s.peak().unwrap();
    assert!(p.s_err.is_nan() && p.k_err.is_nan() && p.omega_err.is_nan());
    assert!(t.rows.iter().all(|r| r[3].is_nan()));
}

#[test]
fn identical_segments_keep_the_wave_and_leave_only_the_grid_error() {
    // A noiseless wave whose period divides each segment: every segment's
    // periodogram is the same, at l0 / K on the coarser grid.
    let (n_x, n_t, dt, m0, l0, k) = (64, 256, 2.0, 3, 8, 4);
    let h = wave(n_x, n_t, dt, m0, l0, -1.0, 0.0);
    let spec = StructureFactorSpec {
        segments: k,
        ..StructureFactorSpec::default()
    };
    let s = StructureFactor::compute(&spec, &h, n_x, n_x as f64, dt).unwrap();
    assert_eq!(s.segments(), k);
    let p = s.peak().unwrap();
    assert_eq!((p.m, p.l, p.direction), (m0, l0 / k, -1.0));
    let n_s = n_t / k;
    let expect = dt * 4.0 * (n_x * n_s) as f64 / (8.0 * PI);
    assert!((p.s / expect - 1.0).abs() < 1e-10, "{} vs {expect}", p.s);
    assert!(p.s_err < 1e-10 * expect, "{}", p.s_err);
    // No scatter between segments: the position errors are the grid's.
    let (dk, dw) = (2.0 * PI / n_x as f64, 2.0 * PI / (n_s as f64 * dt));
    assert!((p.k_err - dk / 12f64.sqrt()).abs() < 1e-15);
    assert!((p.omega_err - dw / 12f64.sqrt()).abs() < 1e-15);
    // A remainder of samples is dropped, and too many segments give none.
    let mut longer = h.clone();
    longer.extend_from_slice(&h[..3 * n_x]);
    let t = StructureFactor::compute(&spec, &longer, n_x, n_x as f64, dt).unwrap();
    assert_eq!(t, s);
    let too_many = StructureFactorSpec {
        segments: n_t,
        ..StructureFactorSpec::default()
    };
    assert!(StructureFactor::compute(&too_many, &h, n_x, n_x as f64, dt).is_none());
}

#[test]
fn segment_errors_of_white_noise_match_its_known_spectrum() {
    // h = uniform noise of variance a^2 / 3 in every cell: E S(k, w) =
    // dt a^2 / (6 pi) at every (k, w), and the folded S + S(-w) of
    // 0 < l < n_s / 2 is a sum of two exponentials: mean 2 E S, variance
    // 2 (E S)^2. So K s_err^2 estimates that variance without bias.
    let (n_x, n_t, dt, a, k) = (64, 2048, 0.5, 1.0, 16);
    let mut rng = Mix(11);
    let h: Vec<f64> = (0..n_x * n_t).map(|_| 10.0 + rng.sym(a)).collect();
    let spec = StructureFactorSpec {
        segments: k,
        ..StructureFactorSpec::default()
    };
    let s = StructureFactor::compute(&spec, &h, n_x, n_x as f64, dt).unwrap();
    let e_s = dt * a * a / (6.0 * PI);
    let n_s = n_t / k;
    let t = s.table();
    let cells: Vec<&Vec<f64>> = t
        .rows
        .iter()
        .filter(|r| r[0] > 0.0 && r[1] > 0.0 && r[1] < PI / dt * (1.0 - 1.0 / n_s as f64))
        .collect();
    let n = cells.len() as f64;
    assert_eq!(cells.len(), 20 * (n_s / 2 - 1));
    // The mean folded S: each cell's mean of K has sd 2 E S / sqrt(2 K).
    let mean_s = cells.iter().map(|r| r[2]).sum::<f64>() / n;
    let se = 2.0 * e_s / (2.0 * k as f64).sqrt() / n.sqrt();
    assert!(
        (mean_s - 2.0 * e_s).abs() < 4.0 * se,
        "{mean_s} vs {}",
        2.0 * e_s
    );
    // K s_err^2 per cell is the sample variance of K values of a Gamma(2)
    // variable: relative sd sqrt(excess kurtosis / K + 2 / (K - 1)), with
    // excess kurtosis 3.
    let var = 2.0 * e_s * e_s;
    let ratio = cells
        .iter()
        .map(|r| k as f64 * r[3] * r[3] / var)
        .sum::<f64>()
        / n;
    let kf = k as f64;
    let sd = (3.0 / kf + 2.0 / (kf - 1.0)).sqrt() / n.sqrt();
    assert!((ratio - 1.0).abs() < 4.0 * sd, "{ratio} (sd {sd})");
    // The plus and minus halves: each exponential, sd = mean.
    let ratio_plus = cells
        .iter()
        .map(|r| kf * r[5] * r[5] / (e_s * e_s))
        .sum::<f64>()
        / n;
    let sd_plus = (6.0 / kf + 2.0 / (kf - 1.0)).sqrt() / n.sqrt();
    assert!(
        (ratio_plus - 1.0).abs() < 4.0 * sd_plus,
        "{ratio_plus} (sd {sd_plus})"
    );
}

#[test]
fn surface_of_a_moving_wave_of_stacks() {
    // End to end: columns of stacked disks whose heights follow a wave;
    // the surface reads each column's height exactly and S finds the wave.
    let (n_x, n_t, dt, m0, l0) = (32usize, 64usize, 1.5, 2usize, 5usize);
    let info = system(12 * n_x, n_x as f64);
    // Each column read alone (no averaging over neighbours).
    let spec = SurfaceSpec {
        smoothing: 1,
        ..SurfaceSpec::default()
    };
    let mut surf = Surface::new(&spec, &info);
    let (k0, w0) = (
        2.0 * PI * m0 as f64 / n_x as f64,
        2.0 * PI * l0 as f64 / (n_t as f64 * dt),
    );
    let mut truth = Vec::new();
    for n in 0..n_t {
        let t = n as f64 * dt;
        let hs: Vec<usize> = (0..n_x)
            .map(|i| (12.0 + 4.0 * (k0 * (i as f64 + 0.5) - w0 * t).cos()).round() as usize)
            .collect();
        truth.extend(hs.iter().map(|&h| h as f64));
        feed_still(&mut surf, &info, 100.0 + t, n as u64, &stacks(&hs));
    }
    let max_err = surf
        .heights()
        .iter()
        .zip(&truth)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(max_err < 1e-9, "max |h - n| = {max_err}");
    let e = estimates(&surf);
    assert!((e["sk_omega_peak_k"].value - k0).abs() < 1e-12);
    assert!((e["sk_omega_peak_omega"].value - w0).abs() < 1e-12);
    assert_eq!(e["sk_omega_peak_direction"].value, 1.0);
    let mean = truth.iter().sum::<f64>() / truth.len() as f64;
    assert!((e["surface_height_mean"].value - mean).abs() < 1e-9);
    // The threshold: half of the profile maximum pi/4 (every layer below the
    // lowest column top is full).
    assert!((e["surface_threshold"].value - PI / 8.0).abs() < 1e-12);
    let ts = tables(&surf);
    assert_eq!(table(&ts, "surface_pattern.csv").rows.len(), n_x * n_t);
    assert!(ts.iter().any(|t| t.name == "structure_factor.csv"));
}

// ---------------------------------------------------------------- surface

/// A triangular bed of `rows` rows of `per_row` disks spaced `a` apart
/// (box width `per_row * a`), its lowest centres at `y_base`, over a dilute
/// gas (one disk every fourth spacing at y = 1).
fn hex_bed(per_row: usize, a: f64, rows: usize, y_base: f64) -> Vec<Vec2> {
    let width = per_row as f64 * a;
    let mut p = Vec::new();
    for r in 0..rows {
        let shift = if r % 2 == 1 { 0.5 } else { 0.0 };
        for i in 0..per_row {
            p.push(Vec2::new(
                ((i as f64 + 0.25 + shift) * a) % width,
                y_base + r as f64 * a * 3f64.sqrt() / 2.0,
            ));
        }
    }
    for i in (0..per_row).step_by(4) {
        p.push(Vec2::new((i as f64 + 0.5) * a, 1.0));
    }
    p
}

#[test]
fn flat_bed_height_within_one_layer() {
    // A slightly loose bed (spacing 1.03) on 41 columns of width 0.995:
    // incommensurate, so every column cuts the bed differently.
    let (per_row, a, rows, base) = (40, 1.03, 10, 3.5);
    let bed = hex_bed(per_row, a, rows, base);
    let info = system(bed.len(), per_row as f64 * a);
    let top = base + (rows - 1) as f64 * a * 3f64.sqrt() / 2.0 + 0.5;
    for reference in [
        SurfaceReference::ProfileMax,
        SurfaceReference::ColumnMax,
        SurfaceReference::Fixed,
    ] {
        let spec = SurfaceSpec {
            reference,
            ..SurfaceSpec::default()
        };
        let mut surf = Surface::new(&spec, &info);
        assert_eq!(surf.columns(), 41);
        for n in 0..4 {
            feed_still(&mut surf, &info, n as f64, n, &bed);
        }
        let e = estimates(&surf);
        let h = e["surface_height_mean"].value;
        let rms = e["surface_height_rms"].value;
        let worst = surf
            .heights()
            .iter()
            .map(|h| (h - top).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{reference:?}: h = {h:.4} (top {top:.4}), rms {rms:.4}, worst {worst:.4}, theta {:.4}",
            e["surface_threshold"].value
        );
        assert!(worst < 0.5, "{reference:?}: worst |h - top| = {worst}");
        assert!(rms > 0.0 && rms < 0.5, "{reference:?}: rms = {rms}");
    }
    // Square stacks, each column read alone: exactly the stack height.
    let hs = [5, 7, 7, 6, 5, 5, 8, 9];
    let info = system(hs.iter().sum(), hs.len() as f64);
    let spec = SurfaceSpec {
        smoothing: 1,
        ..SurfaceSpec::default()
    };
    let mut surf = Surface::new(&spec, &info);
    feed_still(&mut surf, &info, 0.0, 0, &stacks(&hs));
    for (h, &n) in surf.heights().iter().zip(&hs) {
        assert!((h - n as f64).abs() < 1e-12, "{h} vs {n}");
    }
}

#[test]
fn lone_flier_above_the_bed_is_not_the_surface() {
    // A flat stack bed 6 high on 16 columns and one disk flying at y = 12.5
    // over column 7: read alone, that column's surface jumps to the flier
    // (a disk fills 0.785 of its d x d cell); averaged over 3 columns the
    // flier's cell holds 0.26 < theta = 0.39 and every column reads 6.
    let mut disks = stacks(&[6; 16]);
    disks.push(Vec2::new(7.5, 12.5));
    let info = system(disks.len(), 16.0);
    for (smoothing, flier_column) in [(1, 13.0), (3, 6.0)] {
        let spec = SurfaceSpec {
            smoothing,
            ..SurfaceSpec::default()
        };
        let mut surf = Surface::new(&spec, &info);
        feed_still(&mut surf, &info, 0.0, 0, &disks);
        for (i, h) in surf.heights().iter().enumerate() {
            let expect = if i == 7 { flier_column } else { 6.0 };
            assert!(
                (h - expect).abs() < 1e-12,
                "smoothing {smoothing}, column {i}: {h}"
            );
        }
    }
}

// ---------------------------------------------------------------- holes

/// 20 columns of width 1 holding 80 disks; the columns in `holes` are
/// empty, the others share the disks (>= 4 each, so N_h = 4 marks holes).
fn bed_with_holes(holes: &[usize]) -> Vec<Vec2> {
    let full: Vec<usize> = (0..20).filter(|c| !holes.contains(c)).collect();
    let mut counts = [0usize; 20];
    for k in 0..80 {
        counts[full[k % full.len()]] += 1;
    }
    let mut p = Vec::new();
    for (c, &k) in counts.iter().enumerate() {
        for j in 0..k {
            p.push(Vec2::new(c as f64 + 0.5, j as f64 + 0.5));
        }
    }
    p
}

#[test]
fn known_holes_counts_fraction_and_lifetimes() {
    let info = system(80, 20.0);
    let mut holes = Holes::new(&HolesSpec::default(), &info);
    assert_eq!(holes.threshold(), 4.0);
    let dt = 0.5;
    for n in 0..10u64 {
        let mut empty = Vec::new();
        if n <= 7 {
            empty.extend([5, 6, 7]); // from the first sample: censored
        }
        if (3..=6).contains(&n) {
            empty.extend([14, 15]); // 4 samples
        }
        if (2..=4).contains(&n) {
            empty.extend([19, 0]); // across x = 0: one hole, 3 samples
        }
        feed_still(
            &mut holes,
            &info,
            10.0 + n as f64 * dt,
            n,
            &bed_with_holes(&empty),
        );
    }
    let e = estimates(&holes);
    // Holes per sample: 1 1 2 3 3 2 2 1 0 0.
    assert!((e["holes_count_mean"].value - 1.5).abs() < 1e-12);
    // Hole columns: 3 3 5 7 7 5 5 3 0 0 of 20.
    assert!((e["holes_fraction_mean"].value - 38.0 / 200.0).abs() < 1e-12);
    assert_eq!(e["hole_lifetimes_recorded"].value, 2.0);
    assert!((e["hole_lifetime_mean"].value - 1.75).abs() < 1e-12);
    assert_eq!(
        holes
            .lifetime_histogram()
            .iter()
            .map(|(&k, &c)| (k, c))
            .collect::<Vec<_>>(),
        vec![(3, 1), (4, 1)]
    );
    let ts = tables(&holes);
    let pat = table(&ts, "holes_pattern.csv");
    assert_eq!(pat.rows.len(), 200);
    let hole_cells: f64 = pat.rows.iter().map(|r| r[3]).sum();
    assert_eq!(hole_cells, 38.0);
    let life = table(&ts, "hole_lifetimes.csv");
    assert_eq!(
        life.rows,
        vec![vec![1.5, 3.0, 1.0, 0.5, 1.0], vec![2.0, 4.0, 1.0, 0.5, 0.5]]
    );
}

#[test]
fn holes_merge_into_the_oldest_and_split_to_the_largest() {
    let info = system(80, 20.0);
    let mut holes = Holes::new(&HolesSpec::default(), &info);
    let frames: [&[usize]; 7] = [
        &[],
        &[2, 3],                // A born at 1
        &[2, 3, 7, 8],          // B born at 2
        &[2, 3, 4, 5, 6, 7, 8], // A and B merge: A (older) lives on, B dies (1 sample... born 2, gone 3)
        &[2, 3, 4, 6, 7],       // split: {2,3,4} is the larger piece (A); {6,7} is born at 4
        &[],                    // A dies (born 1, gone 5: 4 samples); C dies (born 4: 1 sample)
        &[],
    ];
    for (n, empty) in frames.iter().enumerate() {
        feed_still(
            &mut holes,
            &info,
            n as f64,
            n as u64,
            &bed_with_holes(empty),
        );
    }
    let h: Vec<(u64, u64)> = holes
        .lifetime_histogram()
        .iter()
        .map(|(&k, &c)| (k, c))
        .collect();
    assert_eq!(h, vec![(1, 2), (4, 1)]);
    let e = estimates(&holes);
    assert!((e["hole_lifetime_mean"].value - 2.0).abs() < 1e-12);
}

// ---------------------------------------------------------------- displacement

#[test]
fn uniform_shift_gives_exact_displacements() {
    let width = 10.0;
    let n = 50;
    let info = system(n, width);
    let spec = DisplacementSpec {
        start: 0.9,
        times: vec![3.0, 1.0, 7.5],
    };
    let mut disp = Displacement::new(&spec, &info);
    let mut rng = Mix(3);
    let start: Vec<(f64, f64)> = (0..n)
        .map(|_| (rng.next() * width, 0.5 + 20.0 * rng.next()))
        .collect();
    let (vx, vy) = (3.7, -0.4);
    let dt = 0.3;
    let vel = vec![Vec2::new(vx, vy); n];
    for k in 0..40u64 {
        let t = 5.0 + k as f64 * dt;
        let elapsed = k as f64 * dt;
        let mut pos = Vec::new();
        let mut img = Vec::new();
        for &(x, y) in &start {
            let ux = x + vx * elapsed;
            let image = (ux / width).floor();
            pos.push(Vec2::new(ux - image * width, y + vy * elapsed));
            img.push(image as i64);
        }
        feed(&mut disp, &info, t, k, &pos, &vel, &img);
    }
    let ts = tables(&disp);
    assert_eq!(ts.len(), 3);
    // start 0.9 = 3 dt (on the grid up to round-off): origin at t = 5.9.
    let e = estimates(&disp);
    assert!((e["displacement_start_time"].value - 5.9).abs() < 1e-12);
    // 1.0 -> first sample at or after: 4 dt = 1.2; 3.0 = 10 dt; 7.5 = 25 dt.
    for (name, elapsed) in [
        ("displacement_t1.csv", 1.2),
        ("displacement_t3.csv", 3.0),
        ("displacement_t7.5.csv", 7.5),
    ] {
        let t = table(&ts, name);
        assert_eq!(t.columns, ["x0", "y0", "dx", "dy", "elapsed"]);
        assert_eq!(t.rows.len(), n);
        for (row, &(x, y)) in t.rows.iter().zip(&start) {
            assert!(
                (row[4] - elapsed).abs() < 1e-9,
                "{name}: elapsed {}",
                row[4]
            );
            assert!((row[2] - vx * row[4]).abs() < 1e-9, "{name}: dx {}", row[2]);
            assert!((row[3] - vy * row[4]).abs() < 1e-9, "{name}: dy {}", row[3]);
            let x_start = (x + vx * 0.9) % width;
            assert!((row[0] - x_start).abs() < 1e-9 && (row[1] - (y + vy * 0.9)).abs() < 1e-9);
        }
    }
    // 7.5 tau at 3.7 per tau crosses the width 10 box more than twice.
    assert!(vx * 7.5 > 2.0 * width);
}

// ---------------------------------------------------------------- current

#[test]
fn band_current_has_the_band_mean_velocity() {
    let width = 20.0;
    let n = 200;
    let info = system(n, width); // N_h = 10: default band [1, 10)
    let spec = CurrentSpec {
        window: Some(2.0),
        ..CurrentSpec::default()
    };
    let mut cur = Current::new(&spec, &info);
    assert_eq!(cur.band(), (1.0, 10.0));
    let mut rng = Mix(11);
    let u = 0.3;
    let dt = 0.25;
    let samples = 400;
    let (mut sum_in, mut n_in_total) = (0.0, 0usize);
    for k in 0..samples {
        let mut pos = Vec::new();
        let mut vel = Vec::new();
        for i in 0..n {
            let y = 0.5 + 20.0 * rng.next();
            pos.push(Vec2::new(i as f64 % width, y));
            let in_band = (1.0..10.0).contains(&y);
            // Outside the band everything runs fast; inside, u plus noise.
            let v = if in_band { u + rng.sym(0.5) } else { 5.0 };
            if in_band {
                sum_in += v;
                n_in_total += 1;
            }
            vel.push(Vec2::new(v, -u));
        }
        feed(&mut cur, &info, k as f64 * dt, k, &pos, &vel, &[0; 200]);
    }
    let e = estimates(&cur);
    let jx = e["current_x_mean"];
    eprintln!("current_x_mean = {} +- {}", jx.value, jx.error);
    // About 90 band disks per sample, noise sd 0.29: error ~ 0.29/sqrt(36000).
    assert!((jx.value - u).abs() < 5.0 * 0.29 / (n_in_total as f64).sqrt() + 1e-12);
    assert!(jx.error > 0.0 && jx.error < 0.005);
    assert!((e["current_y_mean"].value + u).abs() < 1e-12);
    let ts = tables(&cur);
    assert_eq!(table(&ts, "current.csv").rows.len(), samples as usize);
    // Windows of 2 tau = 8 samples: 50 windows; the particle-weighted mean
    // over all windows is the mean over all band disks.
    let w = table(&ts, "current_windowed.csv");
    assert_eq!(w.rows.len(), 50);
    assert!(w.rows.iter().all(|r| r[3] == 8.0));
    assert!((w.rows[0][0] - 1.0).abs() < 1e-12);
    let weighted: f64 = w.rows.iter().map(|r| r[1] * r[4] * r[3]).sum::<f64>() / n_in_total as f64;
    assert!((weighted - sum_in / n_in_total as f64).abs() < 1e-12);
    assert_eq!(cur.windowed(100.0).rows.len(), 1);
}

// ---------------------------------------------------------------- serde

/// Serialises, restores, and checks that the copy serialises identically
/// and then evolves bit for bit like the original.
fn round_trip<A>(mut a: A, more: impl Fn(&mut A, u64))
where
    A: Accumulator + serde::Serialize + serde::de::DeserializeOwned,
{
    let json = serde_json::to_string(&a).unwrap();
    let mut b: A = serde_json::from_str(&json).unwrap();
    assert_eq!(json, serde_json::to_string(&b).unwrap());
    for k in 0..5 {
        more(&mut a, k);
        more(&mut b, k);
    }
    assert_eq!(
        format!("{:?}", estimates(&a)),
        format!("{:?}", estimates(&b))
    );
    assert_eq!(format!("{:?}", tables(&a)), format!("{:?}", tables(&b)));
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

#[test]
fn accumulators_round_trip_exactly() {
    let info = system(80, 20.0);
    let mut rng = Mix(5);
    let configs: Vec<(Vec<Vec2>, Vec<Vec2>, Vec<i64>)> = (0..12)
        .map(|_| {
            let p = (0..80)
                .map(|_| Vec2::new(20.0 * rng.next(), 0.5 + 8.0 * rng.next()))
                .collect();
            let v = (0..80)
                .map(|_| Vec2::new(rng.sym(1.0), rng.sym(1.0)))
                .collect();
            let i = (0..80).map(|_| (rng.sym(3.0)) as i64).collect();
            (p, v, i)
        })
        .collect();
    let step = |k: u64| {
        let (p, v, i) = &configs[k as usize];
        (
            0.1 + 0.7 * k as f64,
            p.as_slice(),
            v.as_slice(),
            i.as_slice(),
        )
    };
    macro_rules! check {
        ($acc:expr) => {{
            let mut acc = $acc;
            for k in 0..7 {
                let (t, p, v, i) = step(k);
                feed(&mut acc, &info, t, k, p, v, i);
            }
            round_trip(acc, |a, k| {
                let (t, p, v, i) = step(k + 7);
                feed(a, &info, t, k + 7, p, v, i);
            });
        }};
    }
    check!(Surface::new(&SurfaceSpec::default(), &info));
    check!(Holes::new(
        &HolesSpec {
            threshold: Some(5.0),
            ..HolesSpec::default()
        },
        &info
    ));
    check!(Current::new(&CurrentSpec::default(), &info));
    check!(Displacement::new(
        &DisplacementSpec {
            start: 1.0,
            times: vec![2.0, 4.5, 6.0],
        },
        &info
    ));
}

#[test]
fn specs_default_and_reject_unknown_keys() {
    let s: SurfaceSpec = serde_json::from_str("{}").unwrap();
    assert_eq!(s, SurfaceSpec::default());
    let s: SurfaceSpec =
        serde_json::from_str(r#"{"reference": "fixed", "structure_factor": {"window": "hann"}}"#)
            .unwrap();
    assert_eq!(s.reference, SurfaceReference::Fixed);
    assert_eq!(s.structure_factor.window, TimeWindow::Hann);
    assert!(serde_json::from_str::<SurfaceSpec>(r#"{"colums": 3}"#).is_err());
    assert!(serde_json::from_str::<HolesSpec>(r#"{"treshold": 3}"#).is_err());
    assert!(serde_json::from_str::<CurrentSpec>(r#"{"y_lo": 3}"#).is_err());
    assert!(serde_json::from_str::<DisplacementSpec>(r#"{"time": [1]}"#).is_err());
    assert_eq!(
        serde_json::from_str::<DisplacementSpec>("{}")
            .unwrap()
            .times,
        [100.0, 200.0, 300.0, 400.0]
    );
    for spec in [
        SurfaceSpec::default().validate(),
        HolesSpec::default().validate(),
        CurrentSpec::default().validate(),
        DisplacementSpec::default().validate(),
    ] {
        assert!(spec.is_ok());
    }
    let msg = |e: edisks_observables::ObservablesError| e.to_string();
    let bad = SurfaceSpec {
        ratio: 1.5,
        ..SurfaceSpec::default()
    };
    assert!(msg(bad.validate().unwrap_err()).contains("observables.surface.ratio"));
    let bad = SurfaceSpec {
        structure_factor: StructureFactorSpec {
            k_max_index: 0,
            ..StructureFactorSpec::default()
        },
        ..SurfaceSpec::default()
    };
    assert!(
        msg(bad.validate().unwrap_err())
            .contains("observables.surface.structure_factor.k_max_index")
    );
    let bad = SurfaceSpec {
        structure_factor: StructureFactorSpec {
            segments: 0,
            ..StructureFactorSpec::default()
        },
        ..SurfaceSpec::default()
    };
    assert!(
        msg(bad.validate().unwrap_err()).contains("observables.surface.structure_factor.segments")
    );
    let bad = CurrentSpec {
        y_high: Some(0.5),
        ..CurrentSpec::default()
    };
    assert!(msg(bad.validate().unwrap_err()).contains("observables.current.y_high"));
    let bad = HolesSpec {
        stride: 0,
        ..HolesSpec::default()
    };
    assert!(msg(bad.validate().unwrap_err()).contains("observables.holes.stride"));
    let bad = DisplacementSpec {
        times: vec![-1.0],
        ..DisplacementSpec::default()
    };
    assert!(msg(bad.validate().unwrap_err()).contains("observables.displacement.times"));
}

#[test]
fn the_other_readings_of_h_read_square_stacks_and_leave_the_main_one_alone() {
    // Square stacks (each disk fills pi/4 of its d x d cell): every
    // column's profile is pi/4 up to its stack height, and a threshold
    // reading interpolates from the top layer's centre to the empty one
    // above, so it reads the height + 1/2 - ratio; the count reading (the
    // column's disk area over A_max = pi/4) reads it exactly. The main
    // reading's pattern is the same with or without the others.
    let hs = [5, 7, 7, 6, 5, 5, 8, 9];
    let info = system(hs.iter().sum(), hs.len() as f64);
    let plain = SurfaceSpec {
        smoothing: 1,
        ..SurfaceSpec::default()
    };
    let spec = SurfaceSpec {
        readings: vec![
            SurfaceReading::Threshold {
                ratio: 0.3,
                smoothing: 1,
            },
            SurfaceReading::Threshold {
                ratio: 0.7,
                smoothing: 1,
            },
            SurfaceReading::Count,
        ],
        ..plain.clone()
    };
    let mut a = Surface::new(&plain, &info);
    let mut b = Surface::new(&spec, &info);
    for n in 0..3 {
        feed_still(&mut a, &info, n as f64, n, &stacks(&hs));
        feed_still(&mut b, &info, n as f64, n, &stacks(&hs));
    }
    assert_eq!(a.heights(), b.heights());
    let e = estimates(&b);
    let mean = hs.iter().sum::<usize>() as f64 / hs.len() as f64;
    let rms = (hs.iter().map(|&h| (h as f64 - mean).powi(2)).sum::<f64>() / hs.len() as f64).sqrt();
    for (tag, offset) in [("r0.3_s1", 0.2), ("r0.7_s1", -0.2), ("count", 0.0)] {
        let h = e[&format!("surface_{tag}_height_mean")].value;
        let w = e[&format!("surface_{tag}_height_rms")].value;
        assert!(
            (h - mean - offset).abs() < 1e-9,
            "{tag}: mean {h} vs {mean} + {offset}"
        );
        assert!((w - rms).abs() < 1e-9, "{tag}: rms {w} vs {rms}");
        assert!(
            e.contains_key(&format!("surface_{tag}_sk_omega_peak_k")),
            "{tag}"
        );
    }
    // An even smoothing is refused, with its key.
    let bad = SurfaceSpec {
        readings: vec![SurfaceReading::Threshold {
            ratio: 0.5,
            smoothing: 2,
        }],
        ..SurfaceSpec::default()
    };
    let err = bad.validate().unwrap_err().to_string();
    assert!(
        err.contains("observables.surface.readings.smoothing"),
        "{err}"
    );
}

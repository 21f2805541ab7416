//! Tests of the composed set: the spec as TOML, validation, what is built,
//! and the exact serde round trip of a filled [`Observables`].

use std::collections::BTreeMap;

use edisks_engine::{CollisionRecord, Observer, Snapshot, SystemInfo, WallRecord};
use edisks_geometry::Vec2;

use crate::testutil::{gaussian, rng, uniform_open};
use crate::{Estimate, Observables, ObservablesError, ObservablesSpec, SamplesOnly};

fn bed() -> SystemInfo {
    crate::testutil::column_info(60, 10.0)
}

fn spec(toml_text: &str) -> ObservablesSpec {
    toml::from_str(toml_text).unwrap()
}

/// Feeds `samples` random states (a loose bed of 6 rows with a few fliers)
/// and events between them.
fn run(o: &mut Observables, info: &SystemInfo, seed: u64, t0: u64, samples: u64) {
    let mut r = rng(seed);
    let n = info.n;
    let images = vec![0i64; n];
    for s in t0..t0 + samples {
        let pos: Vec<Vec2> = (0..n)
            .map(|i| {
                let row = (i / 10) as f64;
                let fly = if i % 17 == 0 {
                    20.0 * uniform_open(&mut r)
                } else {
                    0.0
                };
                Vec2::new(
                    (i % 10) as f64 + 0.3 * uniform_open(&mut r),
                    0.5 + 0.9 * row + fly,
                )
            })
            .collect();
        let vel: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(0.1 * gaussian(&mut r), 0.1 * gaussian(&mut r)))
            .collect();
        let time = s as f64 * 0.5;
        for c in 0..5 {
            let vn = 0.1 + uniform_open(&mut r);
            o.collision(&CollisionRecord {
                time: time - 0.1 * c as f64,
                i: 1,
                j: 2,
                position_i: Vec2::new(1.0, 1.0),
                normal: Vec2::new(0.0, 1.0),
                normal_speed: -vn,
                energy_lost: 0.25 * 0.19 * vn * vn,
                tc_elastic: c == 0,
            });
        }
        o.wall(&WallRecord {
            time,
            i: 0,
            x: 0.5,
            v_in: Vec2::new(0.1, -0.2),
            v_out: Vec2::new(gaussian(&mut r), uniform_open(&mut r)),
            floor: true,
        });
        o.sample(&Snapshot {
            time,
            index: s,
            positions: &pos,
            velocities: &vel,
            images: &images,
            info,
        });
    }
}

fn all_on() -> ObservablesSpec {
    spec(
        r#"
        block = 4
        [vx_pdf]
        bins = 81
        v_max = 0.5
        heights = [2.5]
        [fit]
        segments = 2
        [velocity_correlation]
        enabled = true
        heights = [0.5]
        stride = 3
        all_layers = true
        relative = true
        [events]
        enabled = true
        [time_series]
        enabled = true
        stride = 3
        [surface]
        [holes]
        [displacement]
        [current]
        "#,
    )
}

fn same(a: &BTreeMap<String, Estimate>, b: &BTreeMap<String, Estimate>) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|((ka, ea), (kb, eb))| {
            ka == kb
                && ea.value.to_bits() == eb.value.to_bits()
                && ea.error.to_bits() == eb.error.to_bits()
        })
}

#[test]
fn empty_section_means_defaults_and_unknown_keys_fail() {
    assert_eq!(spec(""), ObservablesSpec::default());
    let d = ObservablesSpec::default();
    assert!(d.profiles.enabled && d.vx_pdf.enabled && d.fit.enabled);
    assert!(!d.velocity_correlation.enabled && !d.events.enabled && !d.time_series.enabled);
    assert!(!d.wants_events());
    assert!(toml::from_str::<ObservablesSpec>("pdf_bins = 3").is_err());
    assert!(toml::from_str::<ObservablesSpec>("[vx_pdf]\nbinz = 3").is_err());
}

#[test]
fn out_of_range_values_name_their_dotted_key() {
    let info = bed();
    let cases = [
        ("layer_thickness = 0.0", "observables.layer_thickness"),
        ("block = 0", "observables.block"),
        ("[vx_pdf]\nbins = 0", "observables.vx_pdf.bins"),
        ("[vx_pdf]\nenabled = false", "observables.fit.enabled"),
        ("[fit]\nfixed_beta = 0.0", "observables.fit.fixed_beta"),
        (
            "[velocity_correlation]\nenabled = true\nbin_width = 6.0",
            "observables.velocity_correlation.bin_width",
        ),
        (
            "[velocity_correlation]\nenabled = true\nstride = 0",
            "observables.velocity_correlation.stride",
        ),
        (
            "[velocity_correlation]\nenabled = true\nmax_distance = -1.0",
            "observables.velocity_correlation.max_distance",
        ),
        (
            "[time_series]\nstride = 0",
            "observables.time_series.stride",
        ),
        (
            "[profiles]\nflatness_min_fraction = 2.0",
            "observables.profiles.flatness_min_fraction",
        ),
    ];
    for (text, key) in cases {
        match Observables::new(&spec(text), &info) {
            Err(ObservablesError::OutOfRange { key: k, .. }) => assert_eq!(k, key, "{text}"),
            other => panic!("{text}: {other:?}"),
        }
    }
    let periodic = SystemInfo {
        periodic_y: true,
        height: 10.0,
        g: 0.0,
        ..bed()
    };
    let e = Observables::new(&spec("layer_thickness = 11.0"), &periodic).unwrap_err();
    assert!(e.to_string().contains("observables.layer_thickness"));
    // A thickness that does not divide the height is rounded to one that does.
    assert!(Observables::new(&spec("layer_thickness = 3.0"), &periodic).is_ok());
}

#[test]
fn unrequested_measurements_are_not_built() {
    let info = bed();
    let s = spec("[profiles]\nenabled = false\n[vx_pdf]\nenabled = false\n[fit]\nenabled = false");
    let mut o = Observables::new(&s, &info).unwrap();
    assert!(!o.wants_events());
    run(&mut o, &info, 1, 0, 20);
    let json = serde_json::to_value(&o).unwrap();
    for k in [
        "profiles",
        "vx_pdf",
        "correlation",
        "events",
        "time_series",
        "surface",
        "holes",
        "displacement",
        "current",
    ] {
        assert!(json[k].is_null(), "{k} was built");
    }
    let est = o.estimates();
    assert!(est.contains_key("kinetic_energy_per_disk") && est.contains_key("mu"));
    assert!(!est.contains_key("a_max"));
    assert!(o.tables().is_empty());
}

#[test]
fn filled_observables_round_trip_exactly_and_continue_identically() {
    let info = bed();
    let mut o = Observables::new(&all_on(), &info).unwrap();
    assert!(o.wants_events());
    run(&mut o, &info, 5, 0, 157);
    let text = serde_json::to_string(&o).unwrap();
    let mut back: Observables = serde_json::from_str(&text).unwrap();
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
    assert!(same(&o.estimates(), &back.estimates()));
    assert_eq!(o.tables().len(), back.tables().len());
    // Continuing both from the same events gives bit-identical results.
    run(&mut o, &info, 6, 157, 50);
    run(&mut back, &info, 6, 157, 50);
    assert!(same(&o.estimates(), &back.estimates()));
    let (ta, tb) = (o.tables(), back.tables());
    for (a, b) in ta.iter().zip(&tb) {
        assert_eq!(a.name, b.name);
        assert!(
            a.rows
                .iter()
                .flatten()
                .zip(b.rows.iter().flatten())
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
    }
    // The wrapper serialises as the observer itself.
    let wrapped = SamplesOnly(back);
    assert_eq!(
        serde_json::to_string(&wrapped).unwrap(),
        serde_json::to_string(&o).unwrap()
    );
}

#[test]
fn every_table_and_key_is_reported() {
    let info = bed();
    let mut o = Observables::new(&all_on(), &info).unwrap();
    run(&mut o, &info, 8, 0, 400);
    let names: Vec<String> = o.tables().iter().map(|t| t.name.clone()).collect();
    for want in [
        "profiles.csv",
        "vx_pdf_all.csv",
        "vx_pdf_y2.5.csv",
        "vx_pdf_hamax.csv",
        "vx_pdf_fit.csv",
        "vx_correlation_y0.5.csv",
        "vx_correlation.csv",
        "vx_correlation_layers.csv",
        "timeseries.csv",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "missing {want} in {names:?}"
        );
    }
    for t in o.tables() {
        assert!(
            t.rows.iter().all(|r| r.len() == t.columns.len()),
            "{}",
            t.name
        );
    }
    // The spatio-temporal sections, present, are built and report.
    let json = serde_json::to_value(&o).unwrap();
    for k in ["surface", "holes", "displacement", "current"] {
        assert!(!json[k].is_null(), "{k} not built");
    }
    eprintln!("tables: {names:?}");
    let est = o.estimates();
    for k in [
        "kinetic_energy_per_disk",
        "temperature_x",
        "temperature_y",
        "potential_energy_per_disk",
        "mu",
        "mean_height",
        "a_max",
        "h_amax",
        "flatness_at_h_amax",
        "profile_overflow_fraction",
        "collision_rate",
        "collision_frequency_per_disk",
        "mean_normal_speed",
        "floor_power",
        "fit_fixed_p",
        "fit_fixed_sigma_g",
        "fit_fixed_flatness",
        "fit_height",
    ] {
        assert!(est.contains_key(k), "missing {k}");
    }
    // mu is the ratio of the time averages.
    let mu = est["mu"].value;
    let ratio = est["kinetic_energy_per_disk"].value / est["potential_energy_per_disk"].value;
    assert!((mu - ratio).abs() < 1e-12 * ratio);
    // T_x + T_y = 2 K/N (m = 1).
    let k = est["kinetic_energy_per_disk"].value;
    assert!((est["temperature_x"].value + est["temperature_y"].value - 2.0 * k).abs() < 1e-12);
    // The densest layer of the bed rows (spacing 0.9 from 0.5) is below 6.
    assert!(est["h_amax"].value < 6.0);
}

#[test]
fn no_mu_without_gravity() {
    let info = SystemInfo {
        periodic_y: true,
        height: 10.0,
        g: 0.0,
        ..bed()
    };
    let mut o = Observables::new(&spec("[events]\nenabled = true"), &info).unwrap();
    run(&mut o, &info, 3, 0, 30);
    let est = o.estimates();
    assert!(!est.contains_key("mu"));
    assert_eq!(est["potential_energy_per_disk"].value, 0.0);
    assert!(est.contains_key("pressure_z"));
    assert!(!est.contains_key("profile_overflow_fraction"));
}

#[test]
fn observers_are_send_and_static() {
    fn check<T: Observer + Send + 'static>() {}
    check::<Observables>();
    check::<SamplesOnly>();
    const { assert!(<Observables as Observer>::WANTS_EVENTS) };
    const { assert!(!<SamplesOnly as Observer>::WANTS_EVENTS) };
}

/// The fits are kept between the summary and the tables; a sample taken
/// after them must drop them, or a report after more samples would show
/// the fits of fewer.
#[test]
fn fits_kept_for_the_report_are_redone_after_a_sample() {
    let info = bed();
    let mut asked = Observables::new(&all_on(), &info).unwrap();
    let mut fresh = Observables::new(&all_on(), &info).unwrap();
    run(&mut asked, &info, 8, 0, 120);
    run(&mut fresh, &info, 8, 0, 120);
    let before = asked.estimates();
    assert!(same(&before, &asked.estimates()), "asked twice");
    run(&mut asked, &info, 9, 120, 200);
    run(&mut fresh, &info, 9, 120, 200);
    let (after, want) = (asked.estimates(), fresh.estimates());
    assert!(same(&after, &want));
    assert_ne!(
        before["fit_fixed_sigma_g"].value.to_bits(),
        after["fit_fixed_sigma_g"].value.to_bits(),
        "the new samples should move the fit"
    );
    let fit_rows = |o: &Observables| {
        o.tables()
            .into_iter()
            .find(|t| t.name == "vx_pdf_fit.csv")
            .map(|t| t.rows)
    };
    assert_eq!(fit_rows(&asked), fit_rows(&fresh));
}

/// `samples` snapshots of `n` disks in the layer at y = 0.5, each disk's
/// v_x drawn from the paper's two-component law and kept for `hold`
/// samples: counts correlated in time, `hold` samples per independent draw.
fn held_draws(o: &mut Observables, seed: u64, n: usize, samples: u64, hold: u64) {
    let info = crate::testutil::column_info(n, 1000.0);
    let mut r = rng(seed);
    let images = vec![0i64; n];
    let pos: Vec<Vec2> = (0..n).map(|i| Vec2::new(i as f64 + 0.5, 0.5)).collect();
    let mut vel = vec![Vec2::zeros(); n];
    for s in 0..samples {
        if s % hold == 0 {
            for v in &mut vel {
                v.x = crate::testutil::two_component(&mut r, 0.048, 0.048 * 1.7, 0.85, 0.25);
            }
        }
        o.sample(&Snapshot {
            time: s as f64,
            index: s,
            positions: &pos,
            velocities: &vel,
            images: &images,
            info: &info,
        });
    }
}

#[test]
fn fit_errors_from_segments_cover_the_spread_of_repeats_of_correlated_counts() {
    // Each draw is held for 16 samples, so the Fisher errors (counts taken
    // as independent) are 4 times too small; the jackknife over 4 to 8
    // segments of ~100 samples sees the real spread. Over 10 repeats the
    // ratio spread / error is 1 within ~0.25 (10 repeats, errors from 4-8
    // segments each): [0.6, 1.6] passes that and fails the Fisher errors.
    let spec = spec(
        r#"
        [vx_pdf]
        bins = 81
        v_max = 0.5
        [fit]
        height = 0.5
        segments = 4
        [velocity_correlation]
        enabled = false
        "#,
    );
    let info = crate::testutil::column_info(200, 1000.0);
    let names = ["fit_sigma_g", "fit_p", "fit_fixed_p"];
    let mut values = vec![Vec::new(); names.len()];
    let (mut jack, mut fisher) = (vec![0.0; names.len()], vec![0.0; names.len()]);
    let repeats = 10;
    for rep in 0..repeats {
        let mut o = Observables::new(&spec, &info).unwrap();
        held_draws(&mut o, 300 + rep, 200, 600, 16);
        let e = o.estimates();
        let k = e["fit_segments"].value;
        assert!((4.0..8.0).contains(&k), "{k} segments");
        for (i, name) in names.iter().enumerate() {
            values[i].push(e[*name].value);
            jack[i] += e[*name].error.powi(2) / repeats as f64;
            fisher[i] += e[&format!("{name}_fisher")].error.powi(2) / repeats as f64;
        }
    }
    for (i, name) in names.iter().enumerate() {
        let v = &values[i];
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
        let (j, f) = (sd / jack[i].sqrt(), sd / fisher[i].sqrt());
        eprintln!("{name}: spread / jackknife error {j:.2}, spread / Fisher error {f:.2}");
        assert!(
            (0.6..1.6).contains(&j),
            "{name}: spread / jackknife error = {j}"
        );
        assert!(
            f > 2.0,
            "{name}: the Fisher error should miss the correlation ({f})"
        );
    }
}

#[test]
fn every_assessable_name_is_reported_with_the_summary_value_and_error() {
    // The stop rule reads its estimates one by one; they must be the very
    // numbers the summary reports (bit for bit), for every name it allows.
    let info = bed();
    let spec = all_on();
    let mut o = Observables::new(&spec, &info).unwrap();
    assert!(o.assess("a_max").is_none(), "nothing measured yet");
    run(&mut o, &info, 9, 0, 300);
    let est = o.estimates();
    let names = Observables::assessable(&spec, &info);
    assert!(names.contains(&"a_max") && names.contains(&"collision_rate"));
    assert!(names.contains(&"mu") && !names.contains(&"pressure_z"));
    for name in &names {
        let a = o
            .assess(name)
            .unwrap_or_else(|| panic!("{name} not assessed"));
        let e = est[*name];
        assert_eq!(a.value.to_bits(), e.value.to_bits(), "{name}");
        assert_eq!(a.error.to_bits(), e.error.to_bits(), "{name}");
        // Regression: the profiles' block sizes counted base blocks of
        // `observables.block` samples. Every block size counts samples.
        let (samples, base) = (300, spec.block);
        assert!(a.blocks > 0, "{name}: no blocks");
        assert!(
            a.block_size * a.blocks <= samples && a.block_size * (a.blocks + 1) + base > samples,
            "{name}: {} blocks of {} samples of {samples}",
            a.blocks,
            a.block_size
        );
    }
    for other in ["h_amax", "fit_flatness", "events_observed_time", "nope"] {
        assert!(
            !names.contains(&other) && o.assess(other).is_none(),
            "{other}"
        );
    }
    // Without the measurements, their names are not offered.
    let bare = ObservablesSpec {
        profiles: crate::ProfilesSpec {
            enabled: false,
            ..Default::default()
        },
        ..ObservablesSpec::default()
    };
    let names = Observables::assessable(&bare, &info);
    assert!(!names.contains(&"a_max") && !names.contains(&"collision_rate"));
    assert!(names.contains(&"kinetic_energy_per_disk"));
}

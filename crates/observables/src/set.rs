//! The set of observables a scene asks for, as one engine observer.
//!
//! Only requested measurements are built (each is an `Option`), so one not
//! asked for costs nothing. Results that need two measurements (the PDF,
//! fit and correlation at H_Amax, which the profiles find) are put together
//! here at report time.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use edisks_engine::{CollisionRecord, Observer, Snapshot, SystemInfo, WallRecord};
use serde::{Deserialize, Serialize};

use crate::correlation::VelocityCorrelation;
use crate::current::Current;
use crate::displacement::Displacement;
use crate::events::Events;
use crate::fit::{FitResult, Held, fit};
use crate::holes::Holes;
use crate::layers::{Layer, LayerGrid};
use crate::profiles::{FlatnessSearch, Profiles};
use crate::scalars::Scalars;
use crate::spec::default_tracked_height;
use crate::surface::Surface;
use crate::system::System;
use crate::time_series::TimeSeries;
use crate::two_component::TwoComponent;
use crate::vx_pdf::VxPdf;
use crate::{Accumulator, Assessment, Estimate, ObservablesError, ObservablesSpec, Table};

/// Every requested measurement, fed by the engine.
///
/// Its [`Observer::WANTS_EVENTS`] is true, and the event hooks return at
/// once unless an event-level measurement was asked for; when
/// [`Observables::wants_events`] is false, wrap it in [`SamplesOnly`] so
/// that the engine does not even build the event records.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Observables {
    system: System,
    spec: ObservablesSpec,
    grid: LayerGrid,
    scalars: Scalars,
    profiles: Option<Profiles>,
    vx_pdf: Option<VxPdf>,
    correlation: Option<VelocityCorrelation>,
    events: Option<Events>,
    time_series: Option<TimeSeries>,
    // ---- spatio-temporal observables (own files; on when their section
    // is present). ----
    surface: Option<Surface>,
    holes: Option<Holes>,
    displacement: Option<Displacement>,
    current: Option<Current>,
    /// The two PDF fits, once asked for since the last sample: the summary
    /// and the tables both need them, and each fit costs as much as a few
    /// hundred samples (1.6e9 instructions at Lambda = 909).
    #[serde(skip)]
    fits: OnceLock<Option<Fits>>,
}

/// The same observer with the event hooks compiled out
/// (`WANTS_EVENTS = false`), for runs whose measurements need no events.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(transparent)]
pub struct SamplesOnly(pub Observables);

/// The two fits of the PDF at one layer.
#[derive(Clone, Debug)]
struct Fits {
    layer: usize,
    free: Option<FitResult>,
    fixed: Option<FitResult>,
    /// Jackknife errors over segments of (sigma_G, x0/sigma_G, beta, p,
    /// flatness), free and held fit, and the number of segments.
    jackknife: Option<Jackknife>,
}

#[derive(Clone, Copy, Debug)]
struct Jackknife {
    segments: usize,
    free: [f64; 5],
    fixed: [f64; 5],
}

/// The delete-one-group jackknife error of each of the `K` leave-one-out
/// values `v[k][i]`: sqrt((K - 1) / K sum_k (v_k - mean)^2); NaN where a
/// fit failed.
fn jackknife_errors(v: &[Option<[f64; 5]>]) -> [f64; 5] {
    let k = v.len() as f64;
    let mut out = [f64::NAN; 5];
    if v.iter().any(Option::is_none) || v.len() < 2 {
        return out;
    }
    let v: Vec<[f64; 5]> = v.iter().flatten().copied().collect();
    for (i, o) in out.iter_mut().enumerate() {
        let mean = v.iter().map(|x| x[i]).sum::<f64>() / k;
        let ss: f64 = v.iter().map(|x| (x[i] - mean).powi(2)).sum();
        *o = ((k - 1.0) / k * ss).sqrt();
    }
    out
}

fn fit_values(r: &FitResult) -> [f64; 5] {
    let a = r.law.to_array();
    [a[0], a[1], a[2], a[3], r.flatness.value]
}

impl Observables {
    /// The measurements `spec` asks for, for the system `info`.
    pub fn new(spec: &ObservablesSpec, info: &SystemInfo) -> Result<Self, ObservablesError> {
        spec.validate(info)?;
        let system = System::from(info);
        let t = spec.layer_thickness;
        let grid = if info.periodic_y {
            // Layers must tile the periodic height: use the nearest thickness
            // that divides it (a box made from a packing fraction has an
            // irrational height).
            let layers = (info.height / t).round().max(1.0);
            LayerGrid {
                thickness: info.height / layers,
                cap: layers as usize,
                periodic: true,
            }
        } else {
            LayerGrid {
                thickness: t,
                cap: (spec.max_height / t).ceil() as usize,
                periodic: false,
            }
        };
        let tracked = default_tracked_height(info);
        let profiles = spec.profiles.enabled.then(|| {
            Profiles::new(
                grid,
                info.width,
                0.5 * info.diameter,
                spec.block,
                FlatnessSearch {
                    min_fraction: spec.profiles.flatness_min_fraction,
                    min_count: spec.profiles.flatness_min_count,
                },
            )
        });
        let v = &spec.vx_pdf;
        let mut pdf_heights = v.heights.clone();
        if let Some(h) = spec.fit.height.filter(|_| spec.fit.enabled)
            && !pdf_heights.contains(&h)
        {
            pdf_heights.push(h);
        }
        let vx_pdf = v.enabled.then(|| {
            VxPdf::new(
                grid,
                v.bins,
                v.v_max,
                v.max_height.unwrap_or(tracked),
                &pdf_heights,
            )
            .with_segments_if(spec.fit.enabled, spec.fit.segments)
        });
        let c = &spec.velocity_correlation;
        let correlation = c.enabled.then(|| {
            let v = VelocityCorrelation::new(
                grid,
                info.width,
                c.bin_width,
                c.max_height.unwrap_or(tracked),
                &c.heights,
                spec.block,
            )
            .with_stride(c.stride);
            let v = match c.max_distance {
                Some(r) => v.with_max_distance(r),
                None => v,
            };
            if c.relative { v.with_relative() } else { v }
        });
        let events = spec.events.enabled.then(|| Events::new(system));
        let ts = &spec.time_series;
        let time_series = ts
            .enabled
            .then(|| TimeSeries::new(&system, ts.stride, ts.ledger));
        Ok(Observables {
            system,
            spec: spec.clone(),
            grid,
            scalars: Scalars::new(info.mass, info.g),
            profiles,
            vx_pdf,
            correlation,
            events,
            time_series,
            surface: spec.surface.as_ref().map(|s| Surface::new(s, info)),
            holes: spec.holes.as_ref().map(|s| Holes::new(s, info)),
            displacement: spec
                .displacement
                .as_ref()
                .map(|s| Displacement::new(s, info)),
            current: spec.current.as_ref().map(|s| Current::new(s, info)),
            fits: OnceLock::new(),
        })
    }

    /// True if some requested measurement uses the per-event hooks; if
    /// false, hand the engine [`SamplesOnly`] instead.
    pub fn wants_events(&self) -> bool {
        self.events.is_some()
            || self
                .time_series
                .as_ref()
                .is_some_and(|_| self.spec.time_series.ledger)
    }

    /// The layer of H_Amax, once the profiles have a sample.
    fn amax_layer(&self) -> Option<usize> {
        self.profiles.as_ref()?.extremes().map(|x| x.amax_layer)
    }

    fn fits(&self) -> Option<&Fits> {
        self.fits.get_or_init(|| self.fit_now()).as_ref()
    }

    fn fit_now(&self) -> Option<Fits> {
        if !self.spec.fit.enabled {
            return None;
        }
        let pdf = self.vx_pdf.as_ref()?;
        let layer = match self.spec.fit.height {
            Some(h) => match self.grid.of(h) {
                Layer::In(j) => j,
                Layer::Above => return None,
            },
            None => self.amax_layer()?,
        };
        let hist = pdf.layer(layer)?;
        let held = Held::Shape {
            x0_over_sigma_g: self.spec.fit.fixed_x0_over_sigma_g,
            beta: self.spec.fit.fixed_beta,
        };
        let parts = pdf.leave_one_out(layer);
        let jackknife = (!parts.is_empty()).then(|| {
            let over = |held: Held| -> [f64; 5] {
                let v: Vec<_> = parts
                    .iter()
                    .map(|h| fit(h, pdf.bins(), held).map(|r| fit_values(&r)))
                    .collect();
                jackknife_errors(&v)
            };
            Jackknife {
                segments: parts.len(),
                free: over(Held::None),
                fixed: over(held),
            }
        });
        Some(Fits {
            layer,
            free: fit(hist, pdf.bins(), Held::None),
            fixed: fit(hist, pdf.bins(), held),
            jackknife,
        })
    }

    /// The estimates a stop rule by accuracy may name for `spec` on the
    /// system `info`: those with a blocked error that the measurements
    /// asked for will report (fits, heights and counts excluded).
    pub fn assessable(spec: &ObservablesSpec, info: &SystemInfo) -> Vec<&'static str> {
        let mut out: Vec<&'static str> = crate::scalars::ASSESSABLE
            .into_iter()
            .filter(|&n| n != "mu" || info.g != 0.0)
            .collect();
        if spec.profiles.enabled {
            out.extend(
                crate::profiles::ASSESSABLE
                    .into_iter()
                    .filter(|&n| n != "profile_overflow_fraction" || !info.periodic_y),
            );
        }
        if spec.events.enabled {
            out.extend(
                crate::events::ASSESSABLE
                    .into_iter()
                    .filter(|&n| n != "pressure_z" || (info.periodic_y && info.g == 0.0)),
            );
        }
        out
    }

    /// Estimate `name` as the stop rule sees it (value, error, plateau),
    /// computed for that one name: cheap enough to ask at every check of a
    /// run. None before the measurement has data, or for a name it does
    /// not report (see [`Observables::assessable`]).
    pub fn assess(&self, name: &str) -> Option<Assessment> {
        if let Some(a) = self.scalars.assess(name) {
            return Some(a);
        }
        if let Some(a) = self.profiles.as_ref().and_then(|p| p.assess(name)) {
            return Some(a);
        }
        self.events.as_ref().and_then(|e| e.assess(name))
    }

    /// Time-averaged scalars with errors, by name (e.g. `kinetic_energy_per_disk`).
    pub fn estimates(&self) -> BTreeMap<String, Estimate> {
        let mut out = BTreeMap::new();
        self.scalars.estimates(&mut out);
        if let Some(p) = &self.profiles {
            p.estimates(&mut out);
        }
        if let Some(e) = &self.events {
            e.estimates(&mut out);
        }
        if let Some(f) = self.fits() {
            self.fit_estimates(f, &mut out);
        }
        self.spatio_temporal(|a| a.estimates(&mut out));
        out
    }

    fn fit_estimates(&self, f: &Fits, out: &mut BTreeMap<String, Estimate>) {
        let exact = |v: f64| Estimate {
            value: v,
            error: 0.0,
        };
        out.insert("fit_height".into(), exact(self.grid.mid(f.layer)));
        if let Some(p) = &self.profiles
            && f.layer < p.layers()
        {
            out.insert("fit_measured_flatness".into(), p.layer(f.layer).flatness);
        }
        // With segments the errors are the jackknife's; the Fisher errors
        // stay beside them as `<name>_fisher` (their ratio is the
        // statistical inefficiency the Fisher matrix leaves out).
        let jack = f.jackknife;
        if let Some(j) = jack {
            out.insert("fit_segments".into(), exact(j.segments as f64));
        }
        let mut put = |name: &str, value: f64, fisher: f64, jackknifed: Option<f64>| {
            let error = jackknifed.unwrap_or(fisher);
            out.insert(name.to_string(), Estimate { value, error });
            if jackknifed.is_some() {
                let error = fisher;
                out.insert(format!("{name}_fisher"), Estimate { value, error });
            }
        };
        if let Some(r) = &f.free {
            let a = r.law.to_array();
            for (i, name) in ["fit_sigma_g", "fit_x0_over_sigma_g", "fit_beta", "fit_p"]
                .iter()
                .enumerate()
            {
                put(name, a[i], r.errors[i], jack.map(|j| j.free[i]));
            }
            let fl = r.flatness;
            put("fit_flatness", fl.value, fl.error, jack.map(|j| j.free[4]));
        }
        if let Some(r) = &f.fixed {
            let jf = |i: usize| jack.map(|j| j.fixed[i]);
            put("fit_fixed_sigma_g", r.law.sigma_g, r.errors[0], jf(0));
            put("fit_fixed_p", r.law.p, r.errors[3], jf(3));
            let fl = r.flatness;
            put("fit_fixed_flatness", fl.value, fl.error, jf(4));
        }
    }

    /// Every table of results (profiles, PDFs, correlations, patterns, spectra).
    pub fn tables(&self) -> Vec<Table> {
        let mut out = Vec::new();
        if let Some(p) = &self.profiles {
            p.tables(&mut out);
        }
        let amax = self.amax_layer();
        if let Some(pdf) = &self.vx_pdf {
            pdf.tables(&mut out);
            if let Some(t) = amax.and_then(|j| pdf.table_of(j, "vx_pdf_hamax.csv")) {
                out.push(t);
            }
        }
        if let Some(f) = self.fits()
            && let Some(t) = self.fit_table(f)
        {
            out.push(t);
        }
        if let Some(c) = &self.correlation {
            c.tables(&mut out);
            if let Some(t) = amax.and_then(|j| c.table_of(j, "vx_correlation.csv")) {
                out.push(t);
            }
            let name = "vx_correlation_relative.csv";
            if let Some(t) = amax.and_then(|j| c.relative_table_of(j, name)) {
                out.push(t);
            }
            if self.spec.velocity_correlation.all_layers {
                out.push(c.layers_table("vx_correlation_layers.csv"));
            }
        }
        if let Some(ts) = &self.time_series {
            ts.tables(&mut out);
        }
        self.spatio_temporal(|a| a.tables(&mut out));
        out
    }

    /// vx_pdf_fit.csv: measured and fitted bin averages of the PDF.
    fn fit_table(&self, f: &Fits) -> Option<Table> {
        let pdf = self.vx_pdf.as_ref()?;
        let hist = pdf.layer(f.layer)?;
        let b = pdf.bins();
        let total = hist.total() as f64;
        let per_bin = |law: Option<TwoComponent>| -> Vec<f64> {
            let mut pr = Vec::new();
            match law {
                Some(l) => l.bin_probabilities(b.lo, b.width, b.bins, &mut pr),
                None => pr = vec![f64::NAN; b.bins + 2],
            }
            pr.iter().map(|q| q / b.width).collect()
        };
        let free = f.free.as_ref().map(|r| r.law);
        let fit_pdf = per_bin(free);
        let fixed_pdf = per_bin(f.fixed.as_ref().map(|r| r.law));
        // The two parts of the free fit, each with its weight.
        let gauss = per_bin(free.map(|l| TwoComponent { p: 0.0, ..l }));
        let stretched = per_bin(free.map(|l| TwoComponent { p: 1.0, ..l }));
        let p = free.map_or(f64::NAN, |l| l.p);
        let rows = (0..b.bins)
            .map(|i| {
                vec![
                    b.centre(i),
                    hist.counts[i] as f64 / (total * b.width),
                    fit_pdf[i],
                    fixed_pdf[i],
                    (1.0 - p) * gauss[i],
                    p * stretched[i],
                ]
            })
            .collect();
        Some(Table {
            name: "vx_pdf_fit.csv".into(),
            columns: [
                "v",
                "pdf",
                "fit",
                "fixed_fit",
                "gaussian_part",
                "stretched_part",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            rows,
        })
    }

    /// Calls `f` on each spatio-temporal accumulator that was built.
    fn spatio_temporal(&self, mut f: impl FnMut(&dyn Accumulator)) {
        if let Some(a) = &self.surface {
            f(a);
        }
        if let Some(a) = &self.holes {
            f(a);
        }
        if let Some(a) = &self.displacement {
            f(a);
        }
        if let Some(a) = &self.current {
            f(a);
        }
    }

    /// The system these observables were built for.
    pub fn system(&self) -> &System {
        &self.system
    }
}

impl Observer for Observables {
    const WANTS_EVENTS: bool = true;

    fn sample(&mut self, s: &Snapshot<'_>) {
        self.fits.take();
        self.scalars.sample(s);
        if let Some(p) = &mut self.profiles {
            p.sample(s);
        }
        if let Some(p) = &mut self.vx_pdf {
            p.sample(s);
        }
        if let Some(c) = &mut self.correlation {
            c.sample(s);
        }
        if let Some(e) = &mut self.events {
            e.sample(s);
        }
        if let Some(t) = &mut self.time_series {
            t.sample(s);
        }
        if let Some(a) = &mut self.surface {
            a.sample(s);
        }
        if let Some(a) = &mut self.holes {
            a.sample(s);
        }
        if let Some(a) = &mut self.displacement {
            a.sample(s);
        }
        if let Some(a) = &mut self.current {
            a.sample(s);
        }
    }

    fn collision(&mut self, c: &CollisionRecord) {
        if let Some(e) = &mut self.events {
            e.collision(c);
        }
        if let Some(t) = &mut self.time_series {
            t.collision(c);
        }
    }

    fn wall(&mut self, w: &WallRecord) {
        if let Some(e) = &mut self.events {
            e.wall(w);
        }
        if let Some(t) = &mut self.time_series {
            t.wall(w);
        }
    }
}

impl Observer for SamplesOnly {
    const WANTS_EVENTS: bool = false;

    fn sample(&mut self, s: &Snapshot<'_>) {
        self.0.sample(s);
    }
}

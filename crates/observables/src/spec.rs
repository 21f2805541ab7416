//! The `[observables]` section of a scene: what to measure and how.
//!
//! Every key has a default, so an empty section measures the cheap things
//! (scalars, profiles, the v_x PDFs and their fit); the expensive or
//! event-level ones are off unless asked for. Unknown keys are errors.

use edisks_engine::SystemInfo;
use serde::{Deserialize, Serialize};

use crate::ObservablesError;
use crate::current::CurrentSpec;
use crate::displacement::DisplacementSpec;
use crate::holes::HolesSpec;
use crate::surface::SurfaceSpec;

/// The `[observables]` section of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObservablesSpec {
    /// Thickness of the horizontal layers of every profile (d). Default 1.
    pub layer_thickness: f64,
    /// Height above which layers are not kept (a disk centred higher counts
    /// in the overflow fraction). Default 2000 d. Ignored in periodic boxes.
    pub max_height: f64,
    /// Samples per base block of the per-layer accumulators, whose block
    /// means are then block-averaged (the scalars block single samples).
    /// Default 16.
    pub block: u64,
    /// Height profiles A(y), n(y), T_x(y), T_y(y), f(y).
    pub profiles: ProfilesSpec,
    /// Histograms of v_x per layer.
    pub vx_pdf: VxPdfSpec,
    /// The two-component fit of the v_x PDF.
    pub fit: FitSpec,
    /// The spatial velocity correlation C_vxvx(R).
    pub velocity_correlation: CorrelationSpec,
    /// Event-level measurements (collision rate, virial pressure, ledgers).
    pub events: EventsSpec,
    /// Per-sample time series of the energies.
    pub time_series: TimeSeriesSpec,
    // ---- spatio-temporal observables: each is on when its section is
    // present (`[observables.surface]`, even empty, turns it on). ----
    /// Surface height h(x, t) and S(k, omega) (`surface.rs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surface: Option<SurfaceSpec>,
    /// Fluidized holes (`holes.rs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub holes: Option<HolesSpec>,
    /// Displacement fields (`displacement.rs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub displacement: Option<DisplacementSpec>,
    /// Horizontally averaged current in a band (`current.rs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub current: Option<CurrentSpec>,
}

impl Default for ObservablesSpec {
    fn default() -> Self {
        ObservablesSpec {
            layer_thickness: 1.0,
            max_height: 2000.0,
            block: 16,
            profiles: ProfilesSpec::default(),
            vx_pdf: VxPdfSpec::default(),
            fit: FitSpec::default(),
            velocity_correlation: CorrelationSpec::default(),
            events: EventsSpec::default(),
            time_series: TimeSeriesSpec::default(),
            surface: None,
            holes: None,
            displacement: None,
            current: None,
        }
    }
}

/// `[observables.profiles]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProfilesSpec {
    /// Default true.
    pub enabled: bool,
    /// H_fmax is searched only in the contiguous run of layers around
    /// H_Amax whose A is at least this fraction of A_max. Default 0.05.
    pub flatness_min_fraction: f64,
    /// ... and which hold at least this many disk-samples. Default 1000.
    pub flatness_min_count: u64,
}

impl Default for ProfilesSpec {
    fn default() -> Self {
        ProfilesSpec {
            enabled: true,
            flatness_min_fraction: 0.05,
            flatness_min_count: 1000,
        }
    }
}

/// `[observables.vx_pdf]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VxPdfSpec {
    /// Default true.
    pub enabled: bool,
    /// Number of bins over `[-v_max, v_max)`. Default 801 (width 0.005:
    /// about ten bins per sigma_G = 0.048).
    pub bins: usize,
    /// Half-range in sqrt(kT_w/m). Default 2. Outside counts as under- or
    /// overflow (kept, and used by the fit).
    pub v_max: f64,
    /// Every layer below this height gets a histogram, so that the one at
    /// H_Amax (known only at the end) is there. Default: 2 N d / L_x.
    pub max_height: Option<f64>,
    /// Extra heights whose layer's PDF is reported (vx_pdf_y<h>.csv).
    pub heights: Vec<f64>,
}

impl Default for VxPdfSpec {
    fn default() -> Self {
        VxPdfSpec {
            enabled: true,
            bins: 801,
            v_max: 2.0,
            max_height: None,
            heights: Vec::new(),
        }
    }
}

/// `[observables.fit]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitSpec {
    /// Default true (needs vx_pdf).
    pub enabled: bool,
    /// Height of the layer whose PDF is fitted. Default: H_Amax.
    pub height: Option<f64>,
    /// x0/sigma_G of the held fit. Default 1.7 (the paper's Lambda = 250).
    pub fixed_x0_over_sigma_g: f64,
    /// beta of the held fit. Default 0.85.
    pub fixed_beta: f64,
    /// With K >= 2, the fits' errors come from a delete-one-segment
    /// jackknife over K to 2K equal segments of the run (the spread of the
    /// fit over time), not from the Fisher matrix of the counts, which
    /// treats time-correlated samples as independent. Default 0: Fisher.
    pub segments: usize,
}

impl Default for FitSpec {
    fn default() -> Self {
        FitSpec {
            enabled: true,
            height: None,
            fixed_x0_over_sigma_g: 1.7,
            fixed_beta: 0.85,
            segments: 0,
        }
    }
}

/// `[observables.velocity_correlation]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CorrelationSpec {
    /// Default false (costs O(n_layer^2) per sample and layer).
    pub enabled: bool,
    /// Width of the R bins (d). Default 1.
    pub bin_width: f64,
    /// Every layer below this height is measured, so that H_Amax can be
    /// chosen at the end. Default: 2 N d / L_x.
    pub max_height: Option<f64>,
    /// Largest R measured (d), rounded up to whole bins: pairs farther
    /// apart are never visited, so a sample costs O(n_layer R_max) instead
    /// of O(n_layer^2) (for wide columns). Default: L_x/2 (every pair).
    pub max_distance: Option<f64>,
    /// Extra heights whose layer's correlation is reported.
    pub heights: Vec<f64>,
    /// Use every `stride`-th sample of the grid (the costliest measurement
    /// per sample; docs/perf.md gives what a stride saves and costs in
    /// error). Default 1.
    pub stride: u64,
    /// Also write every measured layer's C(R) as one long table,
    /// `vx_correlation_layers.csv` (the layers are measured anyway, so that
    /// H_Amax can be chosen at the end). Default false.
    pub all_layers: bool,
    /// Also measure C(R) of v_x less the layer's mean v_x in each sample
    /// (our reading beside the paper's raw one; doubles the cost), written
    /// as `vx_correlation_relative.csv` at H_Amax. Default false.
    pub relative: bool,
}

impl Default for CorrelationSpec {
    fn default() -> Self {
        CorrelationSpec {
            enabled: false,
            bin_width: 1.0,
            max_height: None,
            max_distance: None,
            heights: Vec::new(),
            stride: 1,
            all_layers: false,
            relative: false,
        }
    }
}

/// `[observables.events]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EventsSpec {
    /// Default false (makes the observer take every event).
    pub enabled: bool,
}

/// `[observables.time_series]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeSeriesSpec {
    /// Default false.
    pub enabled: bool,
    /// Keep every `stride`-th sample. Default 1.
    pub stride: u64,
    /// Add the cumulative energy-ledger columns (floor input, collision
    /// loss, collision count); makes the observer take every event.
    /// Default true.
    pub ledger: bool,
}

impl Default for TimeSeriesSpec {
    fn default() -> Self {
        TimeSeriesSpec {
            enabled: false,
            stride: 1,
            ledger: true,
        }
    }
}

/// Out of range at `observables.<key>`.
fn out_of_range(key: &str, value: impl std::fmt::Display, allowed: &str) -> ObservablesError {
    ObservablesError::out_of_range(format!("observables.{key}"), value, allowed)
}

fn positive(key: &str, v: f64) -> Result<(), ObservablesError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(out_of_range(key, v, "a finite number > 0"))
    }
}

fn heights(key: &str, hs: &[f64]) -> Result<(), ObservablesError> {
    for &h in hs {
        if !(h.is_finite() && h >= 0.0) {
            return Err(out_of_range(key, h, "finite heights >= 0"));
        }
    }
    Ok(())
}

impl ObservablesSpec {
    /// A spec that measures nothing but the always-on scalars (every
    /// optional measurement off): the baseline for cost comparisons.
    pub fn nothing() -> Self {
        let mut s = ObservablesSpec::default();
        s.profiles.enabled = false;
        s.vx_pdf.enabled = false;
        s.fit.enabled = false;
        s.velocity_correlation.enabled = false;
        s.events.enabled = false;
        s.time_series.enabled = false;
        s.surface = None;
        s.holes = None;
        s.displacement = None;
        s.current = None;
        s
    }

    /// Checks every value against its range for the system `info`.
    pub fn validate(&self, info: &SystemInfo) -> Result<(), ObservablesError> {
        positive("layer_thickness", self.layer_thickness)?;
        positive("max_height", self.max_height)?;
        if !info.periodic_y && self.max_height / self.layer_thickness > 1e6 {
            return Err(out_of_range(
                "max_height",
                self.max_height,
                "at most 10^6 layers (max_height / layer_thickness)",
            ));
        }
        if info.periodic_y && self.layer_thickness > info.height {
            return Err(out_of_range(
                "layer_thickness",
                self.layer_thickness,
                "at most the periodic box height",
            ));
        }
        if self.block == 0 {
            return Err(out_of_range("block", self.block, "an integer >= 1"));
        }
        let p = &self.profiles;
        if !(0.0..=1.0).contains(&p.flatness_min_fraction) {
            return Err(out_of_range(
                "profiles.flatness_min_fraction",
                p.flatness_min_fraction,
                "0 to 1",
            ));
        }
        let v = &self.vx_pdf;
        if v.bins == 0 || v.bins > 1_000_000 {
            return Err(out_of_range("vx_pdf.bins", v.bins, "1 to 10^6"));
        }
        positive("vx_pdf.v_max", v.v_max)?;
        if let Some(h) = v.max_height {
            positive("vx_pdf.max_height", h)?;
        }
        heights("vx_pdf.heights", &v.heights)?;
        let f = &self.fit;
        if f.enabled && !v.enabled {
            return Err(out_of_range(
                "fit.enabled",
                true,
                "false unless observables.vx_pdf.enabled = true",
            ));
        }
        if let Some(h) = f.height {
            heights("fit.height", &[h])?;
        }
        positive("fit.fixed_x0_over_sigma_g", f.fixed_x0_over_sigma_g)?;
        if !(f.fixed_beta.is_finite() && (0.1..=10.0).contains(&f.fixed_beta)) {
            return Err(out_of_range("fit.fixed_beta", f.fixed_beta, "0.1 to 10"));
        }
        if f.segments == 1 || f.segments > 1000 {
            return Err(out_of_range(
                "fit.segments",
                f.segments,
                "0 (off) or 2 to 1000",
            ));
        }
        let c = &self.velocity_correlation;
        positive("velocity_correlation.bin_width", c.bin_width)?;
        if c.enabled && c.bin_width > 0.5 * info.width {
            return Err(out_of_range(
                "velocity_correlation.bin_width",
                c.bin_width,
                "at most L_x/2",
            ));
        }
        if let Some(h) = c.max_height {
            positive("velocity_correlation.max_height", h)?;
        }
        if let Some(r) = c.max_distance {
            positive("velocity_correlation.max_distance", r)?;
        }
        heights("velocity_correlation.heights", &c.heights)?;
        if c.stride == 0 {
            return Err(out_of_range(
                "velocity_correlation.stride",
                0,
                "an integer >= 1",
            ));
        }
        if self.time_series.stride == 0 {
            return Err(out_of_range("time_series.stride", 0, "an integer >= 1"));
        }
        if let Some(s) = &self.surface {
            s.validate()?;
        }
        if let Some(s) = &self.holes {
            s.validate()?;
        }
        if let Some(s) = &self.displacement {
            s.validate()?;
        }
        if let Some(s) = &self.current {
            s.validate()?;
        }
        Ok(())
    }

    /// True if the measurements asked for need the per-event hooks.
    pub fn wants_events(&self) -> bool {
        self.events.enabled || (self.time_series.enabled && self.time_series.ledger)
    }
}

/// The default height below which every layer is tracked: twice the height
/// of the packed bed, 2 N d / L_x.
pub fn default_tracked_height(info: &SystemInfo) -> f64 {
    (2.0 * info.n as f64 * info.diameter / info.width).max(info.diameter)
}

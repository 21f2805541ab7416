//! The report's second reading of S(k, omega) at one Lambda: the stored
//! surface pattern averaged over segments, so that each frequency has an
//! error and one can say whether S has a resolved peak at omega > 0 or
//! whether the single periodogram's omega_max only marks the grid.

use edisks_observables::structure_factor::{StructureFactor, StructureFactorSpec};

use crate::format::num_err;
use crate::table::Table;

/// What the segment average of one pattern shows, for the report.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentedPeak {
    /// Segments averaged.
    pub segments: usize,
    /// The frequency spacing 2 pi / T_s.
    pub domega: f64,
    /// The peak's k.
    pub k: f64,
    /// `(omega, S, error)` at that k, from the lowest frequency up.
    pub along_omega: Vec<(f64, f64, f64)>,
    /// The frequencies from the lowest up whose S is within 2 sigma of
    /// the largest (`(lowest, highest)`).
    pub plateau: (f64, f64),
}

/// S(k, omega) of the `time, x, h` pattern `t` on a box of width `width`,
/// averaged over `segments` (default window and mean removal).
pub fn segmented_peak(t: &Table, width: f64, segments: usize) -> Option<SegmentedPeak> {
    let (it, ih) = (t.index("time")?, t.index("h")?);
    let rows: Option<Vec<(f64, f64)>> = t
        .rows
        .iter()
        .map(|r| Some((*r.get(it)?, *r.get(ih)?)))
        .collect();
    let (times, heights, n_x) = StructureFactor::record_of_rows(rows?)?;
    let spec = StructureFactorSpec {
        segments,
        ..StructureFactorSpec::default()
    };
    let s = StructureFactor::of_record(&spec, &times, &heights, n_x, width)?;
    let peak = s.peak()?;
    let along_omega: Vec<(f64, f64, f64)> = (1..=s.omega_max_index())
        .map(|l| (s.omega(l), s.folded(peak.m, l), s.folded_error(peak.m, l)))
        .collect();
    let (_, s_max, e_max) = along_omega
        .iter()
        .copied()
        .find(|&(w, _, _)| w == peak.omega)?;
    let within = |&(_, v, e): &(f64, f64, f64)| (v - s_max).abs() <= 2.0 * e.hypot(e_max);
    let lowest = along_omega.iter().position(within)?;
    let highest = lowest
        + along_omega[lowest..]
            .iter()
            .take_while(|p| within(p))
            .count()
        - 1;
    Some(SegmentedPeak {
        segments: s.segments(),
        domega: s.omega(1),
        k: peak.k,
        plateau: (along_omega[lowest].0, along_omega[highest].0),
        along_omega,
    })
}

impl SegmentedPeak {
    /// One paragraph for the report, comparing with the paper's `omega`.
    pub fn describe(&self, paper_omega: f64) -> String {
        let shown: Vec<String> = self
            .along_omega
            .iter()
            .take(4)
            .map(|&(w, s, e)| format!("{} at ω = {w:.4}", num_err(s, e)))
            .collect();
        let (lo, hi) = self.plateau;
        let half = 0.5 * self.domega;
        let inside = paper_omega >= lo - half && paper_omega <= hi + half;
        let resolved = if lo <= self.domega * 1.5 {
            "S does not rise from the lowest frequency: there is no resolved peak at ω > 0, and the single periodogram's ω_max marks the grid, not a frequency of the surface"
        } else {
            "S rises from the lowest frequencies to a resolved peak"
        };
        format!(
            "Averaged over {} segments of the record (frequency spacing {:.4}; `observables.surface.structure_factor.segments`), the folded S at k = {:.4} is {}. Within 2σ of its largest value from ω = {lo:.4} to {hi:.4}: {resolved}. The paper's ω = {paper_omega} lies {} that range (± half a spacing).",
            self.segments,
            self.domega,
            self.k,
            shown.join(", "),
            if inside { "inside" } else { "outside" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A `time, x, h` table of a wave cos(k x - w t) plus a little noise.
    fn pattern(n_x: usize, n_t: usize, dt: f64, m0: usize, w0: f64, noise: f64) -> Table {
        let mut state = 1u64;
        let mut rows = Vec::new();
        for n in 0..n_t {
            for i in 0..n_x {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                let (x, t) = (i as f64 + 0.5, n as f64 * dt);
                let k0 = 2.0 * PI * m0 as f64 / n_x as f64;
                rows.push(vec![t, x, 10.0 + (k0 * x - w0 * t).cos() + noise * u]);
            }
        }
        Table {
            header: vec!["time".into(), "x".into(), "h".into()],
            rows,
        }
    }

    #[test]
    fn a_wave_between_the_grid_frequencies_is_a_resolved_peak_at_its_frequency() {
        let (n_x, n_t, dt) = (32, 1024, 1.0);
        // Segments of 128 samples: spacing 2 pi / 128; the wave at l = 5.
        let w0 = 2.0 * PI * 5.0 / 128.0;
        let p = segmented_peak(&pattern(n_x, n_t, dt, 2, w0, 0.5), n_x as f64, 8).unwrap();
        assert_eq!(p.segments, 8);
        assert!((p.k - 2.0 * PI * 2.0 / 32.0).abs() < 1e-12);
        assert_eq!(p.plateau, (w0, w0));
        let text = p.describe(w0);
        assert!(
            text.contains("resolved peak") && !text.contains("no resolved"),
            "{text}"
        );
        assert!(text.contains("lies inside"), "{text}");
        assert!(p.describe(3.0 * w0).contains("lies outside"));
    }

    #[test]
    fn a_static_profile_plus_noise_has_no_resolved_peak() {
        // No wave moves: at every k, S is flat in omega within its errors,
        // so the plateau starts at the lowest frequency.
        let (n_x, n_t, dt) = (32, 1024, 1.0);
        let p = segmented_peak(&pattern(n_x, n_t, dt, 2, 0.0, 1.0), n_x as f64, 8).unwrap();
        assert!((p.plateau.0 - p.domega).abs() < 1e-15, "{:?}", p.plateau);
        assert!(p.describe(0.5).contains("no resolved peak"));
    }
}

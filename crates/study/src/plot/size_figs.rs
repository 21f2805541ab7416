//! The size study (Sec. IV.A): Fig. 16, the v_x PDF at Lambda = 250 for
//! N_w = 200 and each larger size with the paper's fits (beta = 0.85 and
//! 0.82) and its inset (flatness against p for both beta), and Fig. 17,
//! the hole patterns of each larger size (the paper's at N_w = 400), and
//! (ours, not in the paper) C_vxvx(R) of each larger size beside N_w =
//! 200's, where the C(R) rule reads the phases differently.

use edisks_observables::TwoComponent;

use super::figure::{Figure, Panel};
use super::runs_figs::{correlation_curve, hole_figure, paper_sigma, pdf_sigma};
use super::xy::{Kind, Series, XyPanel};
use crate::paper::{self, lambda};
use crate::points_data::SweepData;
use crate::table::Table;

/// The paper's two β of the fit at Λ = 250: N_w = 200 and (its text's)
/// N_w = 400.
const BETAS: [f64; 2] = [paper::HELD_BETA, paper::BETA_400_TEXT];

/// Figs. 16 and 17 from the main sweep and the size sweeps (none: no
/// figures).
pub fn size_figures(main: &SweepData, sizes: &[SweepData]) -> Vec<Figure> {
    let mut out = Vec::new();
    if sizes.is_empty() {
        return out;
    }
    let mut s = Vec::new();
    for (i, d) in std::iter::once(main).chain(sizes).enumerate() {
        let Some(g) = d.at_lambda(lambda::LFP) else {
            continue;
        };
        let Some(t) = Table::read_opt(&g.first().dir.join("vx_pdf_hamax.csv")) else {
            continue;
        };
        let (Some(v), Some(p)) = (t.col("v"), t.col("pdf")) else {
            continue;
        };
        let sigma = pdf_sigma(&v, &p);
        let pts: Vec<(f64, f64)> = v
            .iter()
            .zip(&p)
            .filter(|(_, p)| **p > 0.0)
            .map(|(v, p)| (v / sigma, p * sigma))
            .collect();
        s.push(Series::xy(
            format!("ours, N_w = {:.0}", d.width()),
            Kind::Points,
            i,
            &pts,
        ));
    }
    // The paper's curves take the colours after those of the sizes.
    let first = s.len();
    let p = paper::P_250.value;
    for (k, beta) in BETAS.into_iter().enumerate() {
        let col = first + k;
        let law = TwoComponent {
            sigma_g: paper::SIGMA_G_250.value,
            x0_over_sigma_g: paper::HELD_X0_OVER_SIGMA_G,
            beta,
            p,
        };
        let ps = paper_sigma(&law);
        let curve: Vec<(f64, f64)> = (0..=400)
            .map(|i| -6.0 + 12.0 * i as f64 / 400.0)
            .map(|x| (x, law.density(x * ps) * ps))
            .collect();
        s.push(Series::xy(
            format!("paper's fit, β = {beta}, p = {p}"),
            Kind::Line,
            col,
            &curve,
        ));
    }
    if !s.is_empty() {
        let widths: Vec<String> = std::iter::once(main)
            .chain(sizes)
            .map(|d| format!("{:.0}", d.width()))
            .collect();
        let p = XyPanel {
            title: format!(
                "Fig. 16: Λ = {}, v_x PDF at H_Amax, N_w = {}",
                lambda::LFP,
                widths.join(", ")
            ),
            x_label: "v_x / σ".into(),
            y_label: "σ · PDF".into(),
            y_log: true,
            x_range: Some((-6.0, 6.0)),
            y_range: Some((1e-5, 10.0)),
            series: s,
            ..XyPanel::default()
        };
        out.push(Figure {
            name: "fig16-size-pdf".into(),
            panels: vec![Panel::Xy(p), Panel::Xy(flatness_inset(first))],
            columns: 2,
            panel_size: (1000, 720),
            vector: true,
        });
    }
    for size in sizes {
        out.extend(correlation_across_sizes(main, size));
        out.extend(hole_figure(
            size,
            &format!("fig17-hole-pattern-{:.0}", size.width()),
            17,
            &lambda::SIZE_HOLES,
        ));
    }
    out
}

/// The inset of Fig. 16: the two-component law's flatness against the
/// weight p for the paper's beta = 0.85 and 0.82 (x0/sigma_G = 1.7), in
/// the colours of the main panel's curves (from `first_colour`).
fn flatness_inset(first_colour: usize) -> XyPanel {
    let x0 = paper::HELD_X0_OVER_SIGMA_G;
    let series = BETAS
        .into_iter()
        .enumerate()
        .map(|(k, beta)| {
            let col = first_colour + k;
            let pts: Vec<(f64, f64)> = (1..=100)
                .map(|i| i as f64 / 100.0)
                .map(|p| (p, edisks_observables::flatness(x0, beta, p)))
                .collect();
            Series::xy(format!("β = {beta}"), Kind::Line, col, &pts)
        })
        .collect();
    XyPanel {
        title: format!("Fig. 16 inset: flatness of the two-component law, x0/σ_G = {x0}"),
        x_label: "p".into(),
        y_label: "f".into(),
        series,
        ..XyPanel::default()
    }
}

/// C_vxvx(R)/C(0) at H_Amax of a size sweep beside the main sweep's, one
/// panel per Λ the size sweep measured it at (none: no figure). The C(R)
/// rule reads the phase from where the minimum lies against L_x/2, so the
/// two boxes' curves side by side show why its reading moves with N_w.
pub fn correlation_across_sizes(main: &SweepData, size: &SweepData) -> Option<Figure> {
    // Errors at every 8th R (every 16th in the wider box), as Fig. 10.
    let curve = |d: &SweepData, l: f64, step: usize| {
        let t = Table::read_opt(&d.at_lambda(l)?.first().dir.join("vx_correlation.csv"))?;
        correlation_curve(&t, step)
    };
    let widths = [main.width(), size.width()];
    let mut panels = Vec::new();
    for g in &size.groups {
        let mut s = Vec::new();
        for (k, d) in [main, size].into_iter().enumerate() {
            let Some((pts, bars)) = curve(d, g.lambda, 8 << k) else {
                continue;
            };
            s.push(Series::xy(
                format!("N_w = {:.0} (L_x/2 = {:.0})", widths[k], widths[k] / 2.0),
                Kind::Line,
                k,
                &pts,
            ));
            s.push(Series::new("", Kind::Points, k, bars));
        }
        // Only where both boxes measured it.
        if s.len() < 4 {
            continue;
        }
        s.push(Series::xy(
            "",
            Kind::Reference,
            7,
            &[(0.0, 0.0), (size.width() / 2.0, 0.0)],
        ));
        panels.push(Panel::Xy(XyPanel {
            title: format!("Λ = {:.1}: C_vxvx(R) at H_Amax", g.lambda),
            x_label: "R (d)".into(),
            y_label: "C_vxvx(R) / C_vxvx(0)".into(),
            series: s,
            ..XyPanel::default()
        }));
    }
    (!panels.is_empty()).then(|| Figure {
        name: format!("fig10-correlation-{:.0}", size.width()),
        panels,
        columns: 3,
        panel_size: (700, 520),
        vector: true,
    })
}

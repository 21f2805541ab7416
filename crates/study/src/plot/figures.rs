//! The paper's figures built from a sweep: scalars against Lambda (Figs. 1,
//! 3, 5, 7, 8, 9) here, figures of single runs' tables in `runs_figs`.
//! Each figure is returned with its name; a figure whose data are missing
//! (a Lambda not in the sweep, a measurement not switched on) is left out.

use super::figure::{Figure, Panel};
use super::xy::{Kind, Series, XyPanel};
use crate::keys::Key;
use crate::paper::{self, lambda};
use crate::phases::{Phase, Phases};
use crate::points_data::SweepData;

pub use super::runs_figs::run_figures;

/// Lambda axis label.
pub const LAMBDA: &str = "Λ = kT_w/(m g d)";

/// (Lambda, mean, error) of a merged scalar over the sweep.
pub fn column(data: &SweepData, key: Key) -> Vec<(f64, f64, f64)> {
    data.groups
        .iter()
        .map(|g| {
            let m = g.get(key);
            (g.lambda, m.mean, m.error)
        })
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

fn vline(x: f64, y: (f64, f64), label: &str) -> Series {
    Series::xy(label, Kind::Reference, 7, &[(x, y.0), (x, y.1)])
}

fn hline(y: f64, x: (f64, f64), label: &str) -> Series {
    Series::xy(label, Kind::Reference, 7, &[(x.0, y), (x.1, y)])
}

fn x_span(data: &SweepData) -> (f64, f64) {
    let xs: Vec<f64> = data
        .groups
        .iter()
        .map(|g| g.lambda)
        .filter(|x| x.is_finite())
        .collect();
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() {
        let pad = 0.04 * (hi - lo).max(1.0);
        (lo - pad, hi + pad)
    } else {
        (0.0, 1.0)
    }
}

fn xy(title: &str, y_label: &str, series: Vec<Series>) -> XyPanel {
    XyPanel {
        title: title.into(),
        x_range: None,
        x_label: LAMBDA.into(),
        y_label: y_label.into(),
        series,
        ..XyPanel::default()
    }
}

fn figure(name: &str, panels: Vec<XyPanel>, columns: usize) -> Figure {
    Figure {
        name: name.into(),
        panels: panels.into_iter().map(Panel::Xy).collect(),
        columns,
        panel_size: (1000, 720),
        vector: true,
    }
}

/// Least-squares line y = a + b x.
pub fn line_fit(p: &[(f64, f64)]) -> Option<(f64, f64)> {
    if p.len() < 2 {
        return None;
    }
    let n = p.len() as f64;
    let mx = p.iter().map(|q| q.0).sum::<f64>() / n;
    let my = p.iter().map(|q| q.1).sum::<f64>() / n;
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    if sxx == 0.0 {
        return None;
    }
    let b = sxy / sxx;
    Some((my - b * mx, b))
}

/// Exponential fits rate = exp(a + b Lambda) of the collision rate over the
/// points of `phase`: (a, b, Lambda range).
pub fn rate_fit(data: &SweepData, phases: &Phases, phase: Phase) -> Option<(f64, f64, f64, f64)> {
    let p: Vec<(f64, f64)> = data
        .groups
        .iter()
        .zip(&phases.phase)
        .filter(|(_, ph)| **ph == phase)
        .map(|(g, _)| (g.lambda, g.get(Key::CollisionRate).mean))
        .filter(|p| p.1 > 0.0)
        .map(|(x, y)| (x, y.ln()))
        .collect();
    let (a, b) = line_fit(&p)?;
    let lo = p.iter().map(|q| q.0).fold(f64::INFINITY, f64::min);
    let hi = p.iter().map(|q| q.0).fold(f64::NEG_INFINITY, f64::max);
    Some((a, b, lo, hi))
}

/// Every sweep-level figure.
pub fn sweep_figures(data: &SweepData, phases: &Phases) -> Vec<Figure> {
    let span = x_span(data);
    let cl = paper::LAMBDA_CL;
    let lg = paper::LAMBDA_LG;
    let mut out: Vec<Figure> = Vec::new();

    // Fig. 1: A_max and mu.
    let a = column(data, Key::AMax);
    let mu = column(data, Key::Mu);
    if !a.is_empty() {
        let mut pa = xy(
            "Fig. 1: maximum packing fraction",
            "A_max",
            vec![
                Series::new("A_max (ours)", Kind::LinePoints, 0, a),
                vline(cl, (0.0, 1.0), &format!("paper Λ_CL = {cl}, Λ_LG = {lg}")),
                vline(lg, (0.0, 1.0), ""),
                Series::xy(
                    format!("paper A({lg}) ≈ {}", paper::A_AT_LG.value),
                    Kind::Points,
                    1,
                    &[(lg, paper::A_AT_LG.value)],
                ),
            ],
        );
        pa.y_range = Some((0.0, 1.0));
        let top = mu.iter().map(|p| p.1).fold(0.0, f64::max) * 1.1;
        let mut pm = xy(
            "Fig. 1: excitation ratio μ = K/U",
            "μ",
            vec![
                Series::new("μ (ours)", Kind::LinePoints, 2, mu),
                vline(cl, (0.0, top), "paper Λ_CL, Λ_LG"),
                vline(lg, (0.0, top), ""),
            ],
        );
        pm.y_range = Some((0.0, top.max(0.1)));
        pm.legend_low = true;
        out.push(figure("fig01-amax-mu", vec![pa, pm], 2));
    }

    // Fig. 3: collision rate, log-linear, with exponential fits.
    let rate = column(data, Key::CollisionRate);
    if !rate.is_empty() {
        let mut s = vec![Series::new("C_total/T_total (ours)", Kind::Points, 0, rate)];
        for (ph, col) in [(Phase::Lfp, 1), (Phase::Gtp, 2)] {
            if let Some((a, b, lo, hi)) = rate_fit(data, phases, ph) {
                let pts: Vec<(f64, f64)> = (0..=40)
                    .map(|i| lo + (hi - lo) * i as f64 / 40.0)
                    .map(|x| (x, (a + b * x).exp()))
                    .collect();
                s.push(Series::xy(
                    format!("{} fit: exp({:.3e} Λ)", ph.name(), b),
                    Kind::Line,
                    col,
                    &pts,
                ));
            }
        }
        let mut p = xy(
            "Fig. 3: collision rate",
            "collisions per τ (whole system)",
            s,
        );
        p.y_log = true;
        out.push(figure("fig03-collision-rate", vec![p], 1));
    }

    // Fig. 5: f(H_fmax) with lines at 3 and 6.
    let f = column(data, Key::FlatnessMax);
    if !f.is_empty() {
        // From 0, so that the reference lines at 3 and 6 are in view.
        let top = f
            .iter()
            .map(|p| p.1 + if p.2.is_finite() { p.2 } else { 0.0 })
            .fold(6.0, f64::max)
            * 1.08;
        let mut p = xy(
            "Fig. 5: flatness f(H_fmax)",
            "f(H_fmax) = <v_x⁴>/<v_x²>²",
            vec![
                Series::new("f(H_fmax) (ours)", Kind::LinePoints, 0, f),
                hline(3.0, span, "Gaussian f = 3, exponential f = 6"),
                hline(6.0, span, ""),
                Series::xy(
                    format!("paper f({}) ≈ {:.1}", lambda::LFP, paper::F_250.value),
                    Kind::Points,
                    1,
                    &[(lambda::LFP, paper::F_250.value)],
                ),
            ],
        );
        p.x_range = Some(span);
        p.y_range = Some((0.0, top));
        out.push(figure("fig05-flatness", vec![p], 1));
    }

    // Fig. 7: weight p of the stretched component.
    let p_fixed = column(data, Key::FitFixedP);
    let p250 = (lambda::LFP, paper::P_250.value);
    let p476 = (lambda::P_GTP, paper::P_476.value);
    if !p_fixed.is_empty() {
        let mut p = xy(
            "Fig. 7: weight p of the stretched exponential",
            "p",
            vec![
                Series::new(
                    format!(
                        "p, x0/σ_G = {} and β = {} held (ours)",
                        paper::HELD_X0_OVER_SIGMA_G,
                        paper::HELD_BETA
                    ),
                    Kind::LinePoints,
                    0,
                    p_fixed,
                ),
                Series::new(
                    "p, all four free (ours)",
                    Kind::Points,
                    2,
                    column(data, Key::FitP),
                ),
                Series::new(
                    "p, shape held, from f(H_fmax) (our reading of the paper's)",
                    Kind::LinePoints,
                    3,
                    column(data, Key::PFromFlatness),
                ),
                Series::xy(
                    format!("paper: {} ({}), {} ({})", p250.1, p250.0, p476.1, p476.0),
                    Kind::Points,
                    1,
                    &[p250, p476],
                ),
                hline(
                    paper::P_PLATEAU.value,
                    span,
                    &format!("paper plateau p ≈ {}", paper::P_PLATEAU.value),
                ),
            ],
        );
        p.y_range = Some((0.0, 1.0));
        p.x_range = Some(span);
        p.legend_left = true;
        out.push(figure("fig07-weight-p", vec![p], 1));
    }

    // Fig. 8: H_fmax and H_Amax.
    let hf = column(data, Key::HFmax);
    if !hf.is_empty() {
        let mut p = xy(
            "Fig. 8: heights of the maxima",
            "height (d)",
            vec![
                Series::new("H_Amax", Kind::LinePoints, 0, column(data, Key::HAmax)),
                Series::new("H_fmax", Kind::LinePoints, 1, hf),
                vline(cl, (0.0, 30.0), "paper Λ_CL"),
            ],
        );
        p.legend_low = true;
        out.push(figure("fig08-heights", vec![p], 1));
    }

    // Fig. 9: A_max and A(H_fmax) in CP.
    let cp: Vec<usize> = phases
        .phase
        .iter()
        .enumerate()
        .filter(|(_, p)| **p == Phase::Cp)
        .map(|(i, _)| i)
        .collect();
    if !cp.is_empty() {
        let pick = |key: Key| -> Vec<(f64, f64, f64)> {
            cp.iter()
                .map(|&i| {
                    let g = &data.groups[i];
                    let m = g.get(key);
                    (g.lambda, m.mean, m.error)
                })
                .filter(|p| p.1.is_finite())
                .collect()
        };
        let xs: Vec<f64> = cp.iter().map(|&i| data.groups[i].lambda).collect();
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mut p = xy(
            "Fig. 9: packing fractions in CP",
            "packing fraction",
            vec![
                Series::new("A_max", Kind::LinePoints, 0, pick(Key::AMax)),
                Series::new(
                    "A(H_fmax)",
                    Kind::LinePoints,
                    1,
                    pick(Key::PackingFractionAtHFmax),
                ),
                hline(
                    paper::A_HFMAX_CP.value,
                    (lo, hi),
                    &format!(
                        "paper: A(H_fmax) ≈ {} (Alder point)",
                        paper::A_HFMAX_CP.value
                    ),
                ),
            ],
        );
        p.y_range = Some((0.5, 1.0));
        p.legend_low = true;
        out.push(figure("fig09-cp-packing", vec![p], 1));
    }

    // Fig. 14 companion: the S(k, omega) peak frequency and the surface
    // roughness in CP (critical slowing down, large fluctuations).
    let om = column(data, Key::SkOmegaPeakOmega);
    if !om.is_empty() {
        let mut p1 = xy(
            "S(k, ω) peak frequency (CP)",
            "ω_max (1/τ)",
            vec![
                Series::new("ω_max (ours)", Kind::LinePoints, 0, om),
                Series::xy(
                    format!(
                        "paper ω ≈ {} at {}",
                        paper::SK_PEAK_OMEGA.value,
                        lambda::SK_PAPER
                    ),
                    Kind::Points,
                    1,
                    &[(lambda::SK_PAPER, paper::SK_PEAK_OMEGA.value)],
                ),
            ],
        );
        p1.legend_left = true;
        let mut pk = xy(
            "S(k, ω) peak wavenumber (CP)",
            "k_max (1/d)",
            vec![
                Series::new(
                    "k_max (ours)",
                    Kind::LinePoints,
                    0,
                    column(data, Key::SkOmegaPeakK),
                ),
                Series::xy(
                    format!("paper k ≈ 2π/(L_x/2) at {}", lambda::SK_PAPER),
                    Kind::Points,
                    1,
                    &[(lambda::SK_PAPER, 4.0 * std::f64::consts::PI / data.width())],
                ),
            ],
        );
        pk.legend_left = true;
        let p2 = xy(
            "surface roughness (CP)",
            "rms of h − <h>_x (d)",
            vec![Series::new(
                "ours",
                Kind::LinePoints,
                2,
                column(data, Key::SurfaceHeightRms),
            )],
        );
        out.push(figure("fig14b-surface-peak", vec![p1, pk, p2], 3));
    }
    // One Lambda axis for every figure over the whole sweep (Fig. 9 and the
    // CP companion keep their own).
    for f in &mut out {
        if f.name == "fig09-cp-packing" || f.name == "fig14b-surface-peak" {
            continue;
        }
        for p in &mut f.panels {
            if let Panel::Xy(p) = p {
                p.x_range = Some(span);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::line_fit;

    #[test]
    fn lines_fit_exactly() {
        let (a, b) = line_fit(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]).unwrap();
        assert!((a - 1.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12);
    }
}

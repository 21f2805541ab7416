//! Figures drawn from single runs' tables (the first replica at each
//! Lambda the paper shows): v_x PDFs (Figs. 4, 6), C_vxvx(R) (Fig. 10),
//! the current (Fig. 13), the surface and hole patterns (Figs. 14, 15),
//! snapshots (Fig. 2) and displacement fields (Figs. 11, 12).

use std::path::Path;

use edisks_observables::TwoComponent;

use super::arrows::ArrowPanel;
use super::disks::DiskPanel;
use super::figure::{Figure, Panel};
use super::heat::HeatPanel;
use super::xy::{Kind, Series, XyPanel};
use crate::keys::Key;
use crate::paper::{self, lambda};
use crate::points_data::{Group, SweepData};
use crate::table::Table;

fn table(g: &Group, name: &str) -> Option<Table> {
    Table::read_opt(&g.first().dir.join(name))
}

fn lam(l: f64) -> String {
    format!("Λ = {l:.1}")
}

fn fig(name: &str, panels: Vec<Panel>, columns: usize, size: (u32, u32)) -> Figure {
    Figure {
        name: name.into(),
        panels,
        columns,
        panel_size: size,
        // Every figure has its SVG too (disks, arrows and pattern cells
        // make those of Figs. 2, 11, 12, 14, 15 and 17 1 to 3 MB each).
        vector: true,
    }
}

/// Every figure of single runs that has its data.
pub fn run_figures(data: &SweepData) -> Vec<Figure> {
    let mut out = Vec::new();
    out.extend(fig04(data));
    out.extend(fig06(data));
    out.extend(fig10(data));
    out.extend(fig13(data));
    out.extend(fig14(data));
    out.extend(fig15(data));
    out.extend(fig02(data));
    out.extend(fig11_12(data));
    out
}

/// (v, pdf) of a PDF table with pdf > 0.
/// The Gaussian of a PDF's centre: ln p = a - v^2 / (2 s2) fitted by least
/// squares (in v^2, through the bins with ln p within 1 of its peak, i.e.
/// |v| within about 1.4 sigma of a Gaussian centre); (a, s2). Drawn beside
/// the PDF it shows whether the centre is Gaussian (the paper's Fig. 4
/// inset) and where the tails leave it.
fn gaussian_centre(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    let peak = pts.iter().map(|p| p.1).fold(0.0, f64::max);
    if peak <= 0.0 {
        return None;
    }
    let near: Vec<(f64, f64)> = pts
        .iter()
        .filter(|p| p.1 > 0.0 && p.1.ln() > peak.ln() - 1.0)
        .map(|p| (p.0 * p.0, p.1.ln()))
        .collect();
    if near.len() < 3 {
        return None;
    }
    let n = near.len() as f64;
    let (mx, my) = (
        near.iter().map(|q| q.0).sum::<f64>() / n,
        near.iter().map(|q| q.1).sum::<f64>() / n,
    );
    let sxx: f64 = near.iter().map(|q| (q.0 - mx).powi(2)).sum();
    let sxy: f64 = near.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let slope = sxy / sxx;
    (slope < 0.0).then(|| (my - slope * mx, -0.5 / slope))
}

fn fig04(data: &SweepData) -> Option<Figure> {
    let mut s = Vec::new();
    for (i, l) in [lambda::CP, lambda::LFP, lambda::GTP]
        .into_iter()
        .enumerate()
    {
        let Some(t) = data.at_lambda(l).and_then(|g| table(g, "vx_pdf_hamax.csv")) else {
            continue;
        };
        // Every bin, empty ones as 0: the log axis breaks the line there
        // instead of bridging the single counts of the far tails.
        let (Some(v), Some(p)) = (t.col("v"), t.col("pdf")) else {
            continue;
        };
        let pts: Vec<(f64, f64)> = v.into_iter().zip(p).collect();
        s.push(Series::xy(lam(l), Kind::Line, i, &pts));
        if let Some((a, s2)) = gaussian_centre(&pts) {
            let g: Vec<(f64, f64)> = pts
                .iter()
                .map(|&(v, _)| (v, (a - v * v / (2.0 * s2)).exp()))
                .filter(|&(_, y)| y > 1e-6)
                .collect();
            s.push(Series::xy(
                format!("Gaussian of the centre at {}, σ = {:.3}", lam(l), s2.sqrt()),
                Kind::Reference,
                i,
                &g,
            ));
        }
    }
    if s.is_empty() {
        return None;
    }
    let p = XyPanel {
        title: "Fig. 4: v_x PDF at H_Amax".into(),
        x_label: "v_x (√(kT_w/m))".into(),
        y_label: "PDF".into(),
        y_log: true,
        x_range: Some((-1.0, 1.0)),
        series: s,
        ..XyPanel::default()
    };
    Some(fig("fig04-vx-pdf", vec![Panel::Xy(p)], 1, (1000, 720)))
}

/// sigma = sqrt(<v^2>) of a binned PDF.
pub fn pdf_sigma(v: &[f64], p: &[f64]) -> f64 {
    let (mut m0, mut m2) = (0.0, 0.0);
    for (v, p) in v.iter().zip(p) {
        if p.is_finite() {
            m0 += p;
            m2 += p * v * v;
        }
    }
    (m2 / m0).sqrt()
}

fn fig06(data: &SweepData) -> Option<Figure> {
    let mut panels = Vec::new();
    for (l, paper_p) in [
        (lambda::LFP, paper::P_250.value),
        (lambda::P_GTP, paper::P_476.value),
    ] {
        let Some(g) = data.at_lambda(l) else { continue };
        let Some(t) = table(g, "vx_pdf_fit.csv") else {
            continue;
        };
        let (Some(v), Some(pdf), Some(fit), Some(fixed)) =
            (t.col("v"), t.col("pdf"), t.col("fit"), t.col("fixed_fit"))
        else {
            continue;
        };
        // The paper scales by the standard deviation sigma of the PDF.
        let sigma = pdf_sigma(&v, &pdf);
        let scaled = |ys: &[f64]| -> Vec<(f64, f64)> {
            v.iter()
                .zip(ys)
                .filter(|(_, y)| **y > 0.0)
                .map(|(v, y)| (v / sigma, y * sigma))
                .collect()
        };
        let paper = TwoComponent {
            sigma_g: paper::SIGMA_G_250.value,
            x0_over_sigma_g: paper::HELD_X0_OVER_SIGMA_G,
            beta: paper::HELD_BETA,
            p: paper_p,
        };
        // The paper's curve in the paper's own scaling: its sigma.
        let ps = paper_sigma(&paper);
        let paper_curve: Vec<(f64, f64)> = (0..=400)
            .map(|i| -6.0 + 12.0 * i as f64 / 400.0)
            .map(|x| (x, paper.density(x * ps) * ps))
            .collect();
        let fp = g.get(Key::FitFixedP).mean;
        let p = XyPanel {
            title: format!("Fig. 6: {}, PDF at H_Amax and fits", lam(l)),
            x_label: "v_x / σ".into(),
            y_label: "σ · PDF".into(),
            y_log: true,
            x_range: Some((-6.0, 6.0)),
            y_range: Some((1e-5, 10.0)),
            series: vec![
                Series::xy("ours", Kind::Points, 0, &scaled(&pdf)),
                Series::xy("fit, all free", Kind::Line, 2, &scaled(&fit)),
                Series::xy(
                    format!(
                        "fit, p = {fp:.3} (x0/σ_G = {}, β = {})",
                        paper::HELD_X0_OVER_SIGMA_G,
                        paper::HELD_BETA
                    ),
                    Kind::Line,
                    1,
                    &scaled(&fixed),
                ),
                Series::xy(
                    format!("paper's fit (p = {paper_p})"),
                    Kind::Reference,
                    7,
                    &paper_curve,
                ),
            ],
            ..XyPanel::default()
        };
        panels.push(Panel::Xy(p));
    }
    (!panels.is_empty()).then(|| fig("fig06-pdf-fits", panels, 2, (1000, 720)))
}

/// sigma of the two-component law: sqrt of its second moment.
pub fn paper_sigma(t: &TwoComponent) -> f64 {
    let (mut m0, mut m2) = (0.0, 0.0);
    let h = 1e-4;
    for i in -40000..=40000 {
        let x = i as f64 * h;
        let d = t.density(x);
        m0 += d * h;
        m2 += d * x * x * h;
    }
    (m2 / m0).sqrt()
}

fn fig10(data: &SweepData) -> Option<Figure> {
    let mut s = Vec::new();
    for (i, l) in lambda::CORRELATION.into_iter().enumerate() {
        // Error bars at every 8th R so that six curves stay readable.
        let Some((pts, bars)) = data
            .at_lambda(l)
            .and_then(|g| table(g, "vx_correlation.csv"))
            .and_then(|t| correlation_curve(&t, 8))
        else {
            continue;
        };
        s.push(Series::xy(lam(l), Kind::Line, i, &pts));
        s.push(Series::new("", Kind::Points, i, bars));
    }
    if s.is_empty() {
        return None;
    }
    let half = data.width() / 2.0;
    s.push(Series::xy(
        "",
        Kind::Reference,
        7,
        &[(0.0, 0.0), (half, 0.0)],
    ));
    let p = XyPanel {
        title: "Fig. 10: C_vxvx(R) at H_Amax".into(),
        x_label: "R (d)".into(),
        y_label: "C_vxvx(R) / C_vxvx(0)".into(),
        series: s,
        ..XyPanel::default()
    };
    Some(fig(
        "fig10-velocity-correlation",
        vec![Panel::Xy(p)],
        1,
        (1000, 720),
    ))
}

/// A curve's points and its error bars (x, y, error).
pub type CurveWithErrors = (Vec<(f64, f64)>, Vec<(f64, f64, f64)>);

/// C/C(0) against R from a `vx_correlation.csv` table (R = 0 left out),
/// and its errors at every `step`-th R (C(0)'s own error is far smaller;
/// NaN where the table has no errors); None without R or C_normalised.
pub fn correlation_curve(t: &Table, step: usize) -> Option<CurveWithErrors> {
    let (r, c) = (t.col("R")?, t.col("C_normalised")?);
    let c0 = t
        .col("C")
        .and_then(|c| c.first().copied())
        .unwrap_or(f64::NAN);
    let err = t.col("C_err").unwrap_or_else(|| vec![f64::NAN; r.len()]);
    let bars = (1..r.len())
        .step_by(step)
        .map(|k| (r[k], c[k], err[k] / c0))
        .collect();
    let pts = r.into_iter().zip(c).skip(1).collect();
    Some((pts, bars))
}

/// The current averaged over windows of Delta t = N / collision rate.
fn windowed(t: &Table, dt: f64) -> Vec<(f64, f64)> {
    let (Some(time), Some(jx), Some(n)) = (t.col("time"), t.col("j_x"), t.col("n_in_band")) else {
        return Vec::new();
    };
    let Some(&t0) = time.first() else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let (mut sum, mut cnt, mut w) = (0.0, 0.0, 0usize);
    for i in 0..time.len() {
        let k = ((time[i] - t0) / dt) as usize;
        if k != w {
            if cnt > 0.0 {
                out.push(((w as f64 + 0.5) * dt, sum / cnt));
            }
            (sum, cnt, w) = (0.0, 0.0, k);
        }
        if jx[i].is_finite() && n[i] > 0.0 {
            sum += jx[i] * n[i];
            cnt += n[i];
        }
    }
    out
}

fn fig13(data: &SweepData) -> Option<Figure> {
    let mut panels = Vec::new();
    for l in [lambda::BED, lambda::CP_II] {
        let Some(g) = data.at_lambda(l) else { continue };
        let Some(t) = table(g, "current.csv") else {
            continue;
        };
        let n = g.first().scalar(Key::N).map_or(f64::NAN, |v| v.0);
        let rate = g.get(Key::CollisionRate).mean;
        // The paper's window N / rate, but never shorter than the
        // sampling interval (dense beds collide ~15,000 times per tau).
        let dt_sample = g.first().summary["scene"]["run"]["sample_interval"]
            .as_f64()
            .unwrap_or(1.0);
        let dt = (n / rate).max(dt_sample);
        let pts = windowed(&t, dt);
        if pts.is_empty() {
            continue;
        }
        let end = pts.last().map_or(0.0, |p| p.0);
        let p = XyPanel {
            title: format!(
                "Fig. 13: {}, current in the band 1 ≤ y < N_h (Δt = {dt:.2} τ)",
                lam(l)
            ),
            x_label: "t (τ)".into(),
            y_label: "j_x (√(kT_w/m))".into(),
            series: vec![
                Series::xy("", Kind::Line, 0, &pts),
                Series::xy("", Kind::Reference, 7, &[(0.0, 0.0), (end, 0.0)]),
            ],
            ..XyPanel::default()
        };
        panels.push(Panel::Xy(p));
    }
    // The feedback time's reading (crate::feedback): C_jj(t)/C_jj(0).
    let mut series = Vec::new();
    let mut end: f64 = 0.0;
    for (c, l) in [lambda::BED, lambda::CP_II].into_iter().enumerate() {
        let Some(times) = data.at_lambda(l).and_then(crate::feedback::current_times) else {
            continue;
        };
        // At most ~2000 points per curve (a 10^5-τ run has ~25,000 lags).
        let step = times.curve.len().div_ceil(2000).max(1);
        let pts: Vec<(f64, f64)> = times
            .curve
            .iter()
            .enumerate()
            .step_by(step)
            .map(|(i, r)| (i as f64 * times.dt, *r))
            .collect();
        end = end.max(pts.last().map_or(0.0, |p| p.0));
        series.push(Series::xy(
            format!("{} (first zero {:.0} τ)", lam(l), times.first_zero.value),
            Kind::Line,
            c,
            &pts,
        ));
    }
    if !series.is_empty() {
        series.push(Series::xy(
            "",
            Kind::Reference,
            7,
            &[(0.0, 0.0), (end, 0.0)],
        ));
        panels.push(Panel::Xy(XyPanel {
            title: "Fig. 13 (ours): autocorrelation of j_x, C_jj(t)/C_jj(0), to its first zero"
                .into(),
            x_label: "t (τ)".into(),
            y_label: "C_jj(t)/C_jj(0)".into(),
            series,
            ..XyPanel::default()
        }));
    }
    (!panels.is_empty()).then(|| fig("fig13-current", panels, 1, (1400, 520)))
}

/// A long table (time, x, value) as a grid: rows of equal time, columns by
/// x, coarsened to at most `max_rows` rows and `max_cols` columns (cell
/// means; a figure panel is ~600 pixels wide, so N_w = 1000 columns would
/// only bloat the SVG), first `t_span` of time only.
fn grid(
    t: &Table,
    value: &str,
    width: f64,
    t_span: f64,
    max_rows: usize,
    max_cols: usize,
) -> Option<HeatPanel> {
    let (time, x, v) = (t.col("time")?, t.col("x")?, t.col(value)?);
    let t0 = *time.first()?;
    let mut times: Vec<f64> = Vec::new();
    for &tt in &time {
        if times.last() != Some(&tt) {
            times.push(tt);
        }
    }
    let nx = time.iter().take_while(|&&tt| tt == t0).count();
    if nx == 0 {
        return None;
    }
    let rows = times.iter().take_while(|&&tt| tt - t0 <= t_span).count();
    let merge = rows.div_ceil(max_rows).max(1);
    let ny = rows.div_ceil(merge);
    let merge_x = nx.div_ceil(max_cols.max(1)).max(1);
    let n_cols = nx.div_ceil(merge_x);
    let mut sum = vec![0.0; n_cols * ny];
    let mut cnt = vec![0.0; n_cols * ny];
    let dx = width / nx as f64;
    for i in 0..(rows * nx).min(time.len()) {
        let row = i / nx / merge;
        let col = (((x[i] / dx).floor() as usize).min(nx - 1) / merge_x).min(n_cols - 1);
        if v[i].is_finite() {
            sum[row * n_cols + col] += v[i];
            cnt[row * n_cols + col] += 1.0;
        }
    }
    let nx = n_cols;
    let values: Vec<f64> = sum
        .iter()
        .zip(&cnt)
        .map(|(s, c)| if *c > 0.0 { s / c } else { f64::NAN })
        .collect();
    let t_end = times[rows.min(times.len()) - 1] - t0;
    Some(HeatPanel {
        x: (0.0, width),
        y: (0.0, t_end.max(1e-9)),
        nx,
        ny,
        values,
        x_label: "x (d)".into(),
        y_label: "t (τ)".into(),
        ..HeatPanel::default()
    })
}

fn fig14(data: &SweepData) -> Option<Figure> {
    let mut panels = Vec::new();
    for l in [lambda::BED, lambda::CP_SURFACE, lambda::SURFACE] {
        let Some(g) = data.at_lambda(l) else { continue };
        let Some(t) = table(g, "surface_pattern.csv") else {
            continue;
        };
        let Some(mut p) = grid(&t, "h", data.width(), 2000.0, 125, 400) else {
            continue;
        };
        // Colour range: the central 96 % of the heights shown.
        let mut vs: Vec<f64> = p.values.iter().copied().filter(|v| v.is_finite()).collect();
        vs.sort_by(f64::total_cmp);
        if vs.is_empty() {
            continue;
        }
        let (a, b) = (vs[vs.len() / 50], vs[vs.len() - 1 - vs.len() / 50]);
        p.range = (a, b);
        p.title = format!("Fig. 14: {}", lam(l));
        p.bar_label = "h (d)".into();
        panels.push(Panel::Heat(p));
    }
    (!panels.is_empty()).then(|| fig("fig14-surface-pattern", panels, 3, (640, 640)))
}

/// The hole patterns of `lambdas` (Figs. 15 and 17).
pub fn hole_figure(data: &SweepData, name: &str, fig_no: u32, lambdas: &[f64]) -> Option<Figure> {
    let mut panels = Vec::new();
    for &l in lambdas {
        let Some(g) = data.at_lambda(l) else { continue };
        let Some(t) = table(g, "holes_pattern.csv") else {
            continue;
        };
        let Some(mut p) = grid(&t, "hole", data.width(), 10240.0, 400, 400) else {
            continue;
        };
        p.binary = true;
        p.range = (0.0, 1.0);
        p.title = format!(
            "Fig. {fig_no}: {}, N_w = {:.0}, fluidized holes (black)",
            lam(l),
            data.width()
        );
        panels.push(Panel::Heat(p));
    }
    let n = panels.len();
    (n > 0).then(|| fig(name, panels, n.min(3), (640, 760)))
}

fn fig15(data: &SweepData) -> Option<Figure> {
    hole_figure(data, "fig15-hole-pattern", 15, &lambda::HOLES)
}

/// Positions (x wrapped) of a displacement table at its end, and at its
/// start.
fn positions(t: &Table, width: f64, at_end: bool) -> Vec<(f64, f64)> {
    let (Some(x0), Some(y0), Some(dx), Some(dy)) =
        (t.col("x0"), t.col("y0"), t.col("dx"), t.col("dy"))
    else {
        return Vec::new();
    };
    (0..x0.len())
        .map(|i| {
            if at_end {
                ((x0[i] + dx[i]).rem_euclid(width), y0[i] + dy[i])
            } else {
                (x0[i], y0[i])
            }
        })
        .collect()
}

fn fig02(data: &SweepData) -> Vec<Figure> {
    let mut out = Vec::new();
    for (tag, l) in [("a", lambda::CP), ("b", lambda::LFP), ("c", lambda::GTP)] {
        let Some(g) = data.at_lambda(l) else { continue };
        let dir = &g.first().dir;
        let mut panels = Vec::new();
        let first = Table::read_opt(&dir.join("displacement_t100.csv"));
        if let Some(t) = &first {
            panels.push((0.0, positions(t, data.width(), false)));
            panels.push((100.0, positions(t, data.width(), true)));
        }
        if let Some(t) = Table::read_opt(&dir.join("displacement_t200.csv")) {
            panels.push((200.0, positions(&t, data.width(), true)));
        }
        if panels.is_empty() {
            // Only the final snapshot.
            if let Some(p) = read_xyz(&dir.join("final.xyz")) {
                panels.push((f64::NAN, p));
            }
        }
        if panels.is_empty() {
            continue;
        }
        let ps = panels
            .into_iter()
            .enumerate()
            .map(|(i, (t, c))| {
                Panel::Disks(DiskPanel {
                    title: if t.is_finite() {
                        format!("Fig. 2 {tag}{}: {}, t = t0 + {t:.0} τ", i + 1, lam(l))
                    } else {
                        format!("Fig. 2 {tag}: {}, final state", lam(l))
                    },
                    shade: Vec::new(),
                    centres: c,
                    width: data.width(),
                    y0: 0.0,
                })
            })
            .collect();
        out.push(fig(&format!("fig02{tag}-snapshots"), ps, 1, (1000, 440)));
    }
    out
}

/// Centres from an extended XYZ file (columns: species x y z ...).
fn read_xyz(path: &Path) -> Option<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines();
    let n: usize = lines.next()?.trim().parse().ok()?;
    lines.next()?;
    Some(
        lines
            .take(n)
            .filter_map(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                Some((f.get(1)?.parse().ok()?, f.get(2)?.parse().ok()?))
            })
            .collect(),
    )
}

fn arrows(t: &Table) -> Vec<Arrow> {
    let (Some(x0), Some(y0), Some(dx), Some(dy)) =
        (t.col("x0"), t.col("y0"), t.col("dx"), t.col("dy"))
    else {
        return Vec::new();
    };
    (0..x0.len())
        .map(|i| (x0[i], y0[i], dx[i], dy[i]))
        .collect()
}

/// One disk's (x0, y0, dx, dy).
type Arrow = (f64, f64, f64, f64);

/// The displacements of the point at `l` over `t`, the top of its bed
/// (99th percentile of the start heights + 3 d; a few disks fly far
/// higher) and the bed's mean horizontal displacement (the collective
/// drift: the mean dx of the disks starting below that top).
fn displacements(data: &SweepData, l: f64, t: f64) -> Option<(Vec<Arrow>, f64, f64)> {
    let g = data.at_lambda(l)?;
    let tab = Table::read_opt(&g.first().dir.join(format!("displacement_t{t:.0}.csv")))?;
    let a = arrows(&tab);
    if a.is_empty() {
        return None;
    }
    let mut ys: Vec<f64> = a.iter().map(|p| p.1).collect();
    ys.sort_by(f64::total_cmp);
    let top = ys[(ys.len() * 99) / 100] + 3.0;
    let bed: Vec<f64> = a.iter().filter(|p| p.1 <= top).map(|p| p.2).collect();
    let drift = bed.iter().sum::<f64>() / bed.len() as f64;
    Some((a, top, drift))
}

/// The bed's collective drift at `l` over `t` (mean dx of the bed's
/// disks) and the rms of dx about it, for the report.
pub fn bed_drift(data: &SweepData, l: f64, t: f64) -> Option<(f64, f64)> {
    let (a, top, drift) = displacements(data, l, t)?;
    let d: Vec<f64> = a
        .iter()
        .filter(|p| p.1 <= top)
        .map(|p| p.2 - drift)
        .collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    Some((drift, rms))
}

/// One panel of displacement arrows; with `relative`, each less the bed's
/// mean displacement (ours: the paper draws raw displacements, and a
/// drift of the whole bed then paints every panel one way).
fn arrow_panel(data: &SweepData, l: f64, t: f64, fig_no: &str, relative: bool) -> Option<Panel> {
    let (mut a, top, drift) = displacements(data, l, t)?;
    let title = if relative {
        for p in &mut a {
            p.2 -= drift;
        }
        format!(
            "Fig. {fig_no}: {}, over {t:.0} τ less the bed's mean dx = {drift:+.2} d (ours)",
            lam(l)
        )
    } else {
        format!(
            "Fig. {fig_no}: {}, displacements over {t:.0} τ (dark: rightward)",
            lam(l)
        )
    };
    Some(Panel::Arrows(ArrowPanel {
        title,
        arrows: a,
        width: data.width(),
        y: (0.0, top),
    }))
}

fn fig11_12(data: &SweepData) -> Vec<Figure> {
    let mut out = Vec::new();
    let p11: Vec<Panel> = lambda::BED_TIMES
        .into_iter()
        .filter_map(|t| arrow_panel(data, lambda::BED, t, "11", false))
        .collect();
    if !p11.is_empty() {
        out.push(fig("fig11-displacement", p11, 1, (1000, 320)));
    }
    let p11b: Vec<Panel> = lambda::BED_TIMES
        .into_iter()
        .filter_map(|t| arrow_panel(data, lambda::BED, t, "11", true))
        .collect();
    if !p11b.is_empty() {
        out.push(fig("fig11b-displacement-relative", p11b, 1, (1000, 320)));
    }
    let p12: Vec<Panel> = lambda::DISPLACEMENTS
        .into_iter()
        .zip(["12a", "12b", "12c"])
        .filter_map(|((l, t), n)| arrow_panel(data, l, t, n, false))
        .collect();
    if !p12.is_empty() {
        out.push(fig("fig12-displacement", p12, 1, (1000, 320)));
    }
    out
}

//! Curves and points with error bars, linear or logarithmic axes, a legend.

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;

use super::style::{self, pe, title_style};
use crate::error::Result;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A line through the points.
    Line,
    /// Markers (with error bars when given).
    Points,
    /// Both.
    LinePoints,
    /// A thin grey reference line.
    Reference,
}

/// One data series: (x, y, y error) with NaN error for none.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// The points.
    pub points: Vec<(f64, f64, f64)>,
    /// Line, points or both.
    pub kind: Kind,
    /// Palette index.
    pub color: usize,
}

impl Series {
    /// A series from points with errors.
    pub fn new(
        label: impl Into<String>,
        kind: Kind,
        color: usize,
        points: Vec<(f64, f64, f64)>,
    ) -> Self {
        Series {
            label: label.into(),
            points,
            kind,
            color,
        }
    }

    /// A series from (x, y) without errors.
    pub fn xy(label: impl Into<String>, kind: Kind, color: usize, xy: &[(f64, f64)]) -> Self {
        Series::new(
            label,
            kind,
            color,
            xy.iter().map(|&(x, y)| (x, y, f64::NAN)).collect(),
        )
    }
}

/// An x-y panel.
#[derive(Clone, Debug, Default)]
pub struct XyPanel {
    /// Title above the panel.
    pub title: String,
    /// x axis label (with units).
    pub x_label: String,
    /// y axis label (with units).
    pub y_label: String,
    /// Logarithmic x.
    pub x_log: bool,
    /// Logarithmic y.
    pub y_log: bool,
    /// The data.
    pub series: Vec<Series>,
    /// Fixed x range (else from the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (else from the data).
    pub y_range: Option<(f64, f64)>,
    /// Legend in the lower right instead of the upper right.
    pub legend_low: bool,
    /// Legend on the left instead of the right.
    pub legend_left: bool,
}

/// `r` contains `v`, ends included (a reference line may end on the frame).
fn inside(r: &std::ops::Range<f64>, v: f64) -> bool {
    v >= r.start.min(r.end) && v <= r.end.max(r.start)
}

/// Short tick labels: 0.004, 25, 1e+04.
pub fn tick(v: f64) -> String {
    let a = v.abs();
    // Round-off at a tick on zero (3e-18) reads as zero.
    if a < 1e-12 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

impl XyPanel {
    fn bounds(&self, pick: impl Fn(&(f64, f64, f64)) -> [f64; 2], log: bool) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for s in &self.series {
            if s.kind == Kind::Reference {
                continue;
            }
            for p in &s.points {
                for v in pick(p) {
                    if v.is_finite() && (!log || v > 0.0) {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                }
            }
        }
        if !lo.is_finite() {
            return if log { (0.1, 10.0) } else { (0.0, 1.0) };
        }
        if log {
            let (l, h) = (lo.log10(), hi.log10());
            let pad = ((h - l) * 0.05).max(0.05);
            (10f64.powf(l - pad), 10f64.powf(h + pad))
        } else {
            let pad = ((hi - lo) * 0.06).max(1e-9 * hi.abs().max(1.0));
            (lo - pad, hi + pad)
        }
    }

    /// Draws the panel into `area`.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let (x0, x1) = self
            .x_range
            .unwrap_or_else(|| self.bounds(|p| [p.0, p.0], self.x_log));
        let (y0, y1) = self.y_range.unwrap_or_else(|| {
            self.bounds(
                |p| {
                    let e = if p.2.is_finite() { p.2 } else { 0.0 };
                    [p.1 - e, p.1 + e]
                },
                self.y_log,
            )
        });
        let mut b = ChartBuilder::on(area);
        b.margin(18)
            .margin_right(30)
            .x_label_area_size(68)
            .y_label_area_size(100);
        if !self.title.is_empty() {
            b.caption(&self.title, title_style());
        }
        match (self.x_log, self.y_log) {
            (false, false) => {
                let mut c = b.build_cartesian_2d(x0..x1, y0..y1).map_err(pe)?;
                self.fill(&mut c, y0)
            }
            (false, true) => {
                let mut c = b
                    .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                    .map_err(pe)?;
                self.fill(&mut c, y0)
            }
            (true, false) => {
                let mut c = b
                    .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                    .map_err(pe)?;
                self.fill(&mut c, y0)
            }
            (true, true) => {
                let mut c = b
                    .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                    .map_err(pe)?;
                self.fill(&mut c, y0)
            }
        }
    }

    fn fill<'a, DB, X, Y>(
        &self,
        c: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
        y_floor: f64,
    ) -> Result<()>
    where
        DB: DrawingBackend + 'a,
        X: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let fx = |v: &f64| tick(*v);
        let fy = |v: &f64| tick(*v);
        c.configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .axis_desc_style((style::FONT, style::LABEL))
            .label_style((style::FONT, style::TICK))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_labels(7)
            .y_labels(7)
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(210, 210, 210))
            .draw()
            .map_err(pe)?;
        let (xr, yr) = (c.x_range(), c.y_range());
        let mut any_label = false;
        for s in &self.series {
            let col = if s.kind == Kind::Reference {
                RGBColor(110, 110, 110)
            } else {
                style::color(s.color)
            };
            let drawable = |p: &(f64, f64, f64)| {
                p.0.is_finite()
                    && p.1.is_finite()
                    && (!self.y_log || p.1 > 0.0)
                    && (!self.x_log || p.0 > 0.0)
            };
            let pts: Vec<(f64, f64, f64)> = s.points.iter().copied().filter(drawable).collect();
            let line = matches!(s.kind, Kind::Line | Kind::LinePoints | Kind::Reference);
            let marks = matches!(s.kind, Kind::Points | Kind::LinePoints);
            let width = if s.kind == Kind::Reference { 2 } else { 3 };
            if line {
                // A point that cannot be drawn (NaN, or <= 0 on a log axis:
                // an empty bin) breaks the line rather than being bridged.
                for run in s.points.split(|p| !drawable(p)) {
                    let clipped: Vec<(f64, f64)> = run
                        .iter()
                        .map(|p| (p.0, p.1))
                        .filter(|p| inside(&xr, p.0) && inside(&yr, p.1))
                        .collect();
                    c.draw_series(LineSeries::new(clipped, col.stroke_width(width)))
                        .map_err(pe)?;
                }
            }
            if marks {
                // Points outside the axes are not drawn (plotters would
                // pile them up on the frame).
                let pts: Vec<(f64, f64, f64)> = pts
                    .iter()
                    .copied()
                    .filter(|p| xr.contains(&p.0) && yr.contains(&p.1))
                    .collect();
                let radius = if pts.len() > 60 { 3 } else { 6 };
                let bars: Vec<(f64, f64, f64)> = pts
                    .iter()
                    .copied()
                    .filter(|p| p.2.is_finite() && p.2 > 0.0)
                    .collect();
                c.draw_series(bars.iter().map(|&(x, y, e)| {
                    let lo = if self.y_log {
                        (y - e).max(y_floor)
                    } else {
                        y - e
                    };
                    ErrorBar::new_vertical(x, lo, y, y + e, col.stroke_width(2), 10)
                }))
                .map_err(pe)?;
                c.draw_series(
                    pts.iter()
                        .map(|&(x, y, _)| Circle::new((x, y), radius, col.filled())),
                )
                .map_err(pe)?;
            }
            if !s.label.is_empty() {
                any_label = true;
                // An invisible series carries the legend entry.
                c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    .map_err(pe)?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| {
                        if marks && !line {
                            Circle::new((x + 12, y), 6, col.filled()).into_dyn()
                        } else {
                            PathElement::new(vec![(x, y), (x + 24, y)], col.stroke_width(width))
                                .into_dyn()
                        }
                    });
            }
        }
        if any_label {
            let pos = match (self.legend_low, self.legend_left) {
                (false, false) => SeriesLabelPosition::UpperRight,
                (true, false) => SeriesLabelPosition::LowerRight,
                (false, true) => SeriesLabelPosition::UpperLeft,
                (true, true) => SeriesLabelPosition::LowerLeft,
            };
            c.configure_series_labels()
                .position(pos)
                .label_font((style::FONT, style::LEGEND))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(150, 150, 150))
                .margin(12)
                .draw()
                .map_err(pe)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::tick;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(25.0), "25");
        assert_eq!(tick(0.004), "0.004");
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(20000.0), "20000");
        assert_eq!(tick(200000.0), "2e5");
    }
}

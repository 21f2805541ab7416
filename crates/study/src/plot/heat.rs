//! A scalar field on a regular grid (x across, time up), drawn as cells:
//! the spatio-temporal patterns of Figs. 14, 15 and 17. Values are binned
//! into a few colour levels and equal neighbours along x are merged into
//! one rectangle, which keeps the SVG small (a binary hole pattern becomes
//! a few thousand rectangles instead of half a million).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, pe, title_style};
use super::xy::tick;
use crate::error::Result;

/// A field `values[row * nx + col]`, row = time index.
#[derive(Clone, Debug, Default)]
pub struct HeatPanel {
    /// Title.
    pub title: String,
    /// x label.
    pub x_label: String,
    /// y label.
    pub y_label: String,
    /// x extent of the grid.
    pub x: (f64, f64),
    /// y extent of the grid.
    pub y: (f64, f64),
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// The field (NaN: left white).
    pub values: Vec<f64>,
    /// Colour range.
    pub range: (f64, f64),
    /// Two levels, black at or above the middle of `range` (holes).
    pub binary: bool,
    /// A colour bar at the right, labelled so (empty: none).
    pub bar_label: String,
}

const LEVELS: usize = 16;

impl HeatPanel {
    fn level(&self, v: f64) -> Option<usize> {
        if !v.is_finite() {
            return None;
        }
        let (a, b) = self.range;
        let t = if b > a { (v - a) / (b - a) } else { 0.5 };
        if self.binary {
            return Some(usize::from(t >= 0.5));
        }
        Some(((t.clamp(0.0, 1.0) * LEVELS as f64) as usize).min(LEVELS - 1))
    }

    fn color(&self, level: usize) -> RGBColor {
        if self.binary {
            if level == 1 { BLACK } else { WHITE }
        } else {
            style::colormap((level as f64 + 0.5) / LEVELS as f64)
        }
    }

    /// Draws the panel, with its colour bar when it has one.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        if self.binary || self.bar_label.is_empty() {
            return self.draw_field(area);
        }
        let (w, _) = area.dim_in_pixel();
        let (field, bar) = area.split_horizontally(w.saturating_sub(150));
        self.draw_field(&field)?;
        self.draw_bar(&bar)
    }

    /// The colour levels against the values they stand for.
    fn draw_bar<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let (a, b) = self.range;
        let top = if b > a { b } else { a + 1.0 };
        let mut ch = ChartBuilder::on(area);
        ch.margin(18)
            .margin_top(if self.title.is_empty() { 18 } else { 58 })
            .margin_right(10)
            .x_label_area_size(68)
            .y_label_area_size(80);
        let mut c = ch.build_cartesian_2d(0.0..1.0, a..top).map_err(pe)?;
        let f = |v: &f64| tick(*v);
        c.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.bar_label.as_str())
            .axis_desc_style((style::FONT, style::LABEL))
            .label_style((style::FONT, style::TICK))
            .y_label_formatter(&f)
            .y_labels(6)
            .draw()
            .map_err(pe)?;
        let dv = (top - a) / LEVELS as f64;
        c.draw_series((0..LEVELS).map(|l| {
            let lo = a + l as f64 * dv;
            Rectangle::new([(0.0, lo), (1.0, lo + dv)], self.color(l).filled())
        }))
        .map_err(pe)?;
        Ok(())
    }

    fn draw_field<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut b = ChartBuilder::on(area);
        b.margin(18)
            .margin_right(30)
            .x_label_area_size(68)
            .y_label_area_size(110);
        if !self.title.is_empty() {
            b.caption(&self.title, title_style());
        }
        let mut c = b
            .build_cartesian_2d(self.x.0..self.x.1, self.y.0..self.y.1)
            .map_err(pe)?;
        let f = |v: &f64| tick(*v);
        c.configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .axis_desc_style((style::FONT, style::LABEL))
            .label_style((style::FONT, style::TICK))
            .x_label_formatter(&f)
            .y_label_formatter(&f)
            .x_labels(6)
            .y_labels(6)
            .draw()
            .map_err(pe)?;
        if self.nx == 0 || self.ny == 0 || self.values.len() < self.nx * self.ny {
            return Ok(());
        }
        let dx = (self.x.1 - self.x.0) / self.nx as f64;
        let dy = (self.y.1 - self.y.0) / self.ny as f64;
        let mut rects = Vec::new();
        for row in 0..self.ny {
            let vals = &self.values[row * self.nx..(row + 1) * self.nx];
            let mut start = 0;
            while start < self.nx {
                let lv = self.level(vals[start]);
                let mut end = start + 1;
                while end < self.nx && self.level(vals[end]) == lv {
                    end += 1;
                }
                // White cells are the background: not drawn.
                if let Some(l) = lv
                    && !(self.binary && l == 0)
                {
                    let y = self.y.0 + row as f64 * dy;
                    rects.push(Rectangle::new(
                        [
                            (self.x.0 + start as f64 * dx, y),
                            (self.x.0 + end as f64 * dx, y + dy),
                        ],
                        self.color(l).filled(),
                    ));
                }
                start = end;
            }
        }
        c.draw_series(rects).map_err(pe)?;
        Ok(())
    }
}

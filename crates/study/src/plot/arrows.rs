//! Displacement fields (Figs. 11, 12): one segment per disk from its
//! initial centre to where it went, dark for rightward motion (the paper's
//! convention), light for leftward, at equal aspect ratio.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, pe, title_style};
use super::xy::tick;
use crate::error::Result;

/// A displacement field.
#[derive(Clone, Debug, Default)]
pub struct ArrowPanel {
    /// Title.
    pub title: String,
    /// (x0, y0, dx, dy) per disk.
    pub arrows: Vec<(f64, f64, f64, f64)>,
    /// L_x.
    pub width: f64,
    /// y range shown.
    pub y: (f64, f64),
}

impl ArrowPanel {
    /// Draws the panel.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut b = ChartBuilder::on(area);
        b.margin(18)
            .margin_right(30)
            .x_label_area_size(60)
            .y_label_area_size(80);
        if !self.title.is_empty() {
            b.caption(&self.title, title_style());
        }
        let mut c = b
            .build_cartesian_2d(0.0..self.width, self.y.0..self.y.1)
            .map_err(pe)?;
        let f = |v: &f64| tick(*v);
        c.configure_mesh()
            .disable_mesh()
            .x_desc("x (d)")
            .y_desc("y (d)")
            .axis_desc_style((style::FONT, style::LABEL))
            .label_style((style::FONT, style::TICK))
            .x_label_formatter(&f)
            .y_label_formatter(&f)
            .draw()
            .map_err(pe)?;
        let right = RGBColor(20, 20, 90);
        let left = RGBColor(240, 130, 110);
        c.draw_series(
            self.arrows
                .iter()
                .filter(|a| a.1 >= self.y.0 && a.1 <= self.y.1)
                .map(|&(x, y, dx, dy)| {
                    let col = if dx >= 0.0 { right } else { left };
                    PathElement::new(vec![(x, y), (x + dx, y + dy)], col.stroke_width(2))
                }),
        )
        .map_err(pe)?;
        Ok(())
    }
}

//! Disks drawn to scale (Fig. 2): circles of diameter 1 in a panel with
//! equal aspect ratio (the panel's y range follows from its x range and
//! its pixel size).

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::xy::tick;
use super::{pe, style, title_style};

/// A snapshot.
#[derive(Clone, Debug, Default)]
pub struct DiskPanel {
    /// Title.
    pub title: String,
    /// Centres (x wrapped into [0, L_x)).
    pub centres: Vec<(f64, f64)>,
    /// |v| or any shade in 0..=1 per disk (NaN: one colour).
    pub shade: Vec<f64>,
    /// L_x.
    pub width: f64,
    /// Lowest y shown.
    pub y0: f64,
}

impl DiskPanel {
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
        // Equal aspect: the plotting area's pixels decide the y extent.
        let (w, h) = area.dim_in_pixel();
        let plot_w = (w as f64 - 18.0 - 30.0 - 80.0).max(10.0);
        let title_h = if self.title.is_empty() { 0.0 } else { 40.0 };
        let plot_h = (h as f64 - 36.0 - 60.0 - title_h).max(10.0);
        let y1 = self.y0 + self.width * plot_h / plot_w;
        let mut c = b
            .build_cartesian_2d(0.0..self.width, self.y0..y1)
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
        let px_per_d = plot_w / self.width;
        let r = ((px_per_d * 0.5).round() as i32).max(1);
        c.draw_series(
            self.centres
                .iter()
                .enumerate()
                .filter(|(_, p)| p.1 <= y1 + 1.0)
                .map(|(i, &p)| {
                    let s = self.shade.get(i).copied().unwrap_or(f64::NAN);
                    let col = if s.is_finite() {
                        style::colormap(s)
                    } else {
                        style::color(0)
                    };
                    Circle::new(p, r, col.filled())
                }),
        )
        .map_err(pe)?;
        Ok(())
    }
}

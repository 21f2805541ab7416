//! Disks drawn to scale (Fig. 2): circles of diameter 1 in a panel with
//! equal aspect ratio (the panel's y range follows from its x range and
//! its pixel size). Disks above that range (the gas over a fluidized bed)
//! are not dropped: a strip above the bed shows them all, with its own,
//! compressed y axis (a broken axis).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, pe, title_style};
use super::xy::tick;
use crate::error::Result;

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
    /// Draws the panel: the bed to scale, and the disks above it in a
    /// strip of their own when there are any.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let (w, h) = area.dim_in_pixel();
        if !self.centres.iter().any(|p| p.1 > self.top_of((w, h), true)) {
            return self.draw_bed(area, true);
        }
        let strip_h = h * 2 / 5;
        let bed_top = self.top_of((w, h - strip_h), false);
        let above: Vec<(f64, f64)> = self
            .centres
            .iter()
            .copied()
            .filter(|p| p.1 > bed_top)
            .collect();
        let (strip, bed) = area.split_vertically(strip_h);
        self.draw_gas(&strip, &above, bed_top)?;
        self.draw_bed(&bed, false)
    }

    /// The top of the equal-aspect bed in an area of `w x h` pixels, with
    /// the title above it or not.
    fn top_of(&self, (w, h): (u32, u32), titled: bool) -> f64 {
        let plot_w = (w as f64 - 18.0 - 30.0 - 80.0).max(10.0);
        let title_h = if titled && !self.title.is_empty() {
            40.0
        } else {
            0.0
        };
        let plot_h = (h as f64 - 36.0 - 60.0 - title_h).max(10.0);
        self.y0 + self.width * plot_h / plot_w
    }

    /// The disks above the bed panel, y compressed, as dots.
    fn draw_gas<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        above: &[(f64, f64)],
        bottom: f64,
    ) -> Result<()> {
        let top = above.iter().map(|p| p.1).fold(bottom, f64::max) + 1.0;
        let mut b = ChartBuilder::on(area);
        b.margin(18)
            .margin_right(30)
            .margin_bottom(0)
            .x_label_area_size(0)
            .y_label_area_size(80);
        let title = format!(
            "{}; above y = {bottom:.0}: {} disks (y compressed)",
            self.title,
            above.len()
        );
        b.caption(title, title_style());
        let mut c = b
            .build_cartesian_2d(0.0..self.width, bottom..top)
            .map_err(pe)?;
        let f = |v: &f64| tick(*v);
        c.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc("y (d)")
            .axis_desc_style((style::FONT, style::LABEL))
            .label_style((style::FONT, style::TICK))
            .y_label_formatter(&f)
            .y_labels(4)
            .draw()
            .map_err(pe)?;
        c.draw_series(
            above
                .iter()
                .map(|&p| Circle::new(p, 2, style::color(0).filled())),
        )
        .map_err(pe)?;
        Ok(())
    }

    /// The bed, to scale, from `y0` up to the equal-aspect top.
    fn draw_bed<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        titled: bool,
    ) -> Result<()> {
        let y1 = self.top_of(area.dim_in_pixel(), titled);
        let mut b = ChartBuilder::on(area);
        b.margin(18)
            .margin_right(30)
            .x_label_area_size(60)
            .y_label_area_size(80);
        if titled && !self.title.is_empty() {
            b.caption(&self.title, title_style());
        }
        // Equal aspect: the plotting area's pixels decide the y extent.
        let (w, _) = area.dim_in_pixel();
        let plot_w = (w as f64 - 18.0 - 30.0 - 80.0).max(10.0);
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
                .filter(|(_, p)| p.1 <= y1)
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

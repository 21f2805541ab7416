//! A figure: its panels in a grid, drawn with plotters into a PNG and an
//! SVG of the same layout.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::arrows::ArrowPanel;
use super::disks::DiskPanel;
use super::heat::HeatPanel;
use super::style::{self, pe};
use super::xy::XyPanel;
use crate::error::{Result, StudyError};

/// One panel of a figure.
#[derive(Clone, Debug)]
pub enum Panel {
    /// Curves and points.
    Xy(XyPanel),
    /// A scalar field on a grid (spatio-temporal patterns).
    Heat(HeatPanel),
    /// Disks drawn to scale.
    Disks(DiskPanel),
    /// Displacement arrows.
    Arrows(ArrowPanel),
}

/// A figure: panels in a grid, and its size in pixels (PNG; the SVG uses
/// the same numbers as its user units).
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem, e.g. `fig01-amax-mu`.
    pub name: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Width, height of one panel.
    pub panel_size: (u32, u32),
    /// Also written as SVG (not for thousands of disks or arrows: the
    /// PNG says the same in a tenth of the bytes).
    pub vector: bool,
}

impl Figure {
    fn size(&self) -> (u32, u32) {
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        (
            self.panel_size.0 * cols as u32,
            self.panel_size.1 * rows as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(pe)?;
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            match panel {
                Panel::Xy(p) => p.draw(area)?,
                Panel::Heat(p) => p.draw(area)?,
                Panel::Disks(p) => p.draw(area)?,
                Panel::Arrows(p) => p.draw(area)?,
            }
        }
        root.present().map_err(pe)
    }

    /// Writes `dir/<name>.png` and, if `svg`, `dir/<name>.svg`.
    pub fn save(&self, dir: &Path, svg: bool) -> Result<Vec<PathBuf>> {
        style::init();
        std::fs::create_dir_all(dir)
            .map_err(|e| StudyError::io(format!("creating {}", dir.display()), e))?;
        let size = self.size();
        let png = dir.join(format!("{}.png", self.name));
        {
            let root = BitMapBackend::new(&png, size).into_drawing_area();
            self.draw(&root)?;
        }
        let mut out = vec![png];
        if svg && self.vector {
            let path = dir.join(format!("{}.svg", self.name));
            {
                let root = SVGBackend::new(&path, size).into_drawing_area();
                self.draw(&root)?;
            }
            out.push(path);
        }
        Ok(out)
    }
}

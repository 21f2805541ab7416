//! Figures: a grid of panels drawn with plotters into a PNG and an SVG of
//! the same layout. Panels are plain data (xy plots, images, disk
//! snapshots, arrow fields), so the figure code builds data and
//! figure.rs draws it. This file only names the parts.

mod arrows;
mod disks;
mod figure;
pub mod figures;
mod heat;
pub mod movie;
mod runs_figs;
pub mod size_figs;
pub mod style;
mod xy;

pub use arrows::ArrowPanel;
pub use disks::DiskPanel;
pub use figure::{Figure, Panel};
pub use heat::HeatPanel;
pub use runs_figs::bed_drift;
pub use style::{pe, title_style};
pub use xy::XyPanel;

//! Fonts, sizes, colours and the title style shared by every panel (and
//! plotters' errors as ours). The font is DejaVu Sans,
//! embedded (crates/study/assets, with its licence), so figures look the same
//! on any machine and need no system fonts.

use std::sync::Once;

use plotters::prelude::IntoFont;
use plotters::style::{FontStyle, RGBColor, TextStyle, register_font};

use crate::error::StudyError;

/// The family name figures ask for.
pub const FONT: &str = "sans-serif";
/// Axis labels and captions (pixels at the PNG's size).
pub const LABEL: u32 = 26;
/// Tick labels.
pub const TICK: u32 = 20;
/// Panel titles.
pub const TITLE: u32 = 26;
/// Legend entries.
pub const LEGEND: u32 = 19;

static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the embedded font once per process.
pub fn init() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            // The bytes are a valid TTF (committed); failure would only
            // mean unlabelled figures, never wrong numbers.
            register_font(FONT, style, FONT_BYTES).ok();
        }
    });
}

/// Series colours: distinguishable, also in greyscale order.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 140, 70),
    RGBColor(150, 60, 170),
    RGBColor(230, 140, 0),
    RGBColor(0, 160, 170),
    RGBColor(120, 80, 40),
    RGBColor(90, 90, 90),
];

/// The i-th series colour.
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// A perceptually ordered map from 0..=1 to colour (viridis-like; five
/// anchors, linear between).
pub fn colormap(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    let i = (x.floor() as usize).min(3);
    let f = x - i as f64;
    let (a, b) = (A[i], A[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A panel title in the shared style.
pub fn title_style() -> TextStyle<'static> {
    (FONT, TITLE).into_font().into()
}

/// Turns a plotters error into ours.
pub fn pe<E: std::fmt::Debug>(e: E) -> StudyError {
    StudyError::Draw(format!("{e:?}"))
}

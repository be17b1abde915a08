//! Figures: line and scatter charts with error bars as SVG and PNG (plotters, with the DejaVu
//! Sans font shipped in `assets/fonts`), foam panels and an animated GIF of a shear cycle.

pub mod chart;
pub mod foam;
pub mod heatmap;

use std::sync::Once;

pub use chart::{Chart, Figure, Series, Style};

/// DejaVu Sans (Bitstream Vera licence, `assets/fonts/LICENSE-DejaVu.txt`).
pub static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The family name charts ask for.
pub const FAMILY: &str = "sans-serif";

/// Registers the shipped font under [`FAMILY`] once per process.
pub fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in and known to parse; failure would leave text undrawn, not
        // the program wrong, so it is not an error path.
        let _ = plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, FONT);
    });
}

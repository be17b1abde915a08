//! Figures: line and scatter charts with error bars as SVG and PNG (plotters, with the DejaVu
//! Sans font shipped in `assets/fonts`), foam panels and an animated GIF of a shear cycle.

pub mod chart;
pub mod flow;
pub mod foam;
pub mod heatmap;
pub mod raster;
pub mod run;
pub mod slices;
pub mod solid_run;

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, IntoDrawingArea, SVGBackend};

use crate::error::{FrothError, Result};
use crate::io::{image::encode_png, write_atomic};
use raster::PngBackend;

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

/// Draws a figure of `size` pixels twice, into `<stem>.svg` and `<stem>.png`: `svg` and `png`
/// are the same generic drawing function, one per backend.
pub(crate) fn write_svg_and_png(
    stem: &Path,
    (w, h): (u32, u32),
    svg: impl for<'b> FnOnce(DrawingArea<SVGBackend<'b>, Shift>) -> std::result::Result<(), String>,
    png: impl for<'b> FnOnce(DrawingArea<PngBackend<'b>, Shift>) -> std::result::Result<(), String>,
) -> Result<()> {
    ensure_font();
    let fail = |m: String| {
        FrothError::io(
            format!("cannot draw {}", stem.display()),
            std::io::Error::other(m),
        )
    };
    let mut text = String::new();
    svg(SVGBackend::with_string(&mut text, (w, h)).into_drawing_area()).map_err(fail)?;
    // The SVG names the font the PNG is drawn with, so a viewer that has it shows the same
    // glyphs.
    let text = text.replace(
        "font-family=\"sans-serif\"",
        "font-family=\"DejaVu Sans, sans-serif\"",
    );
    write_atomic(&stem.with_extension("svg"), text.as_bytes())?;
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    png(PngBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area()).map_err(fail)?;
    write_atomic(
        &stem.with_extension("png"),
        &encode_png(w as usize, h as usize, &rgb)?,
    )
}

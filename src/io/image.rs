//! Foam pictures: bubbles in pale colours, the cavity blue, every wall between two cells drawn.

use crate::cells::{kind, Cells};
use crate::error::{FrothError, Result};
use crate::lattice::Grid;

const WALL_RGB: [u8; 3] = [30, 30, 40];
/// The line between two cells (the 3D slices draw it too).
pub const BOUNDARY_RGB: [u8; 3] = WALL_RGB;
pub const CAVITY_RGB: [u8; 3] = [90, 150, 225];

/// A pale, stable colour per bubble id.
pub fn bubble_rgb(id: u32) -> [u8; 3] {
    let mut h = (id as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    h ^= h >> 29;
    let c = |s: u32| 200 + ((h >> s) & 0x3f) as u8 % 50;
    [c(0), c(8), c(16)]
}

/// RGB pixels of the foam, `scale` pixels per site, image top = lattice top row.
pub fn render_rgb(grid: &Grid, cells: &Cells, scale: usize) -> (usize, usize, Vec<u8>) {
    render_rgb_with(grid, scale, &|id| {
        if cells.kind(id) == kind::CAVITY {
            CAVITY_RGB
        } else {
            bubble_rgb(id)
        }
    })
}

/// [`render_rgb`] with each cell filled by `fill(id)` (walls between cells drawn dark).
pub fn render_rgb_with(
    grid: &Grid,
    scale: usize,
    fill: &dyn Fn(u32) -> [u8; 3],
) -> (usize, usize, Vec<u8>) {
    let (w, h) = (grid.width(), grid.height());
    let (pw, ph) = (w * scale, h * scale);
    let mut px = vec![0u8; pw * ph * 3];
    for y in 0..h {
        for x in 0..w {
            let id = grid.get(x, y);
            let base = fill(id);
            let right_differs = grid.neighbor(x, y, 1, 0) != id;
            let up_differs = y + 1 < h && grid.get(x, y + 1) != id;
            let row0 = (h - 1 - y) * scale;
            for j in 0..scale {
                for i in 0..scale {
                    let edge = (right_differs && i == scale - 1) || (up_differs && j == 0);
                    let rgb = if edge && scale > 1 { WALL_RGB } else { base };
                    let p = ((row0 + j) * pw + x * scale + i) * 3;
                    px[p..p + 3].copy_from_slice(&rgb);
                }
            }
        }
    }
    (pw, ph, px)
}

/// Encodes RGB pixels as PNG bytes.
pub fn encode_png(width: usize, height: usize, rgb: &[u8]) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width as u32, height as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // fdeflate's coder tuned for PNG: zlib's level 6 took 12 % of the default run's
        // instructions (its 21 snapshots), for files half the size.
        enc.set_compression(png::Compression::Fast);
        let to_io = |e: png::EncodingError| {
            FrothError::io("cannot encode png", std::io::Error::other(e.to_string()))
        };
        let mut writer = enc.write_header().map_err(to_io)?;
        writer.write_image_data(rgb).map_err(to_io)?;
    }
    Ok(out)
}

/// The foam as PNG bytes.
pub fn foam_png(grid: &Grid, cells: &Cells, scale: usize) -> Result<Vec<u8>> {
    let (w, h, px) = render_rgb(grid, cells, scale);
    encode_png(w, h, &px)
}

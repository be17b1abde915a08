//! Labelled foam images: one flat colour per bubble, the cavity/medium in a colour of its own.

use std::path::Path;

use super::npy::Labels;
use crate::error::{FrothError, Result};

/// Reads a PNG whose every pixel is the colour of its cell. Pixels of `cavity_rgb` become id 0;
/// other colours become ids 1, 2, … in order of first appearance from the bottom-left pixel.
/// The top image row is the lattice's top row (y = height − 1).
pub fn read_png_labels(path: &Path, cavity_rgb: [u8; 3]) -> Result<Labels> {
    let bytes = std::fs::read(path).map_err(|e| FrothError::Input {
        path: path.to_path_buf(),
        message: format!("cannot read: {e}"),
    })?;
    decode_png_labels(&bytes, cavity_rgb).map_err(|message| FrothError::Input {
        path: path.to_path_buf(),
        message,
    })
}

/// Decodes PNG bytes into labels; the error says what is wrong with the image.
pub fn decode_png_labels(bytes: &[u8], cavity_rgb: [u8; 3]) -> std::result::Result<Labels, String> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder
        .read_info()
        .map_err(|e| format!("not a readable PNG image: {e}"))?;
    let (w, h) = {
        let info = reader.info();
        (info.width as usize, info.height as usize)
    };
    if w == 0 || h == 0 || w.saturating_mul(h) > 1 << 30 {
        return Err(format!("image size {w}×{h} is not usable"));
    }
    let mut buf = vec![0u8; reader.output_buffer_size().ok_or("image too large")?];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("truncated or corrupt PNG data: {e}"))?;
    let channels = match frame.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err("indexed colour was not expanded".into()),
    };
    let stride = frame.line_size;
    let mut colours: std::collections::HashMap<[u8; 3], u32> = std::collections::HashMap::new();
    colours.insert(cavity_rgb, 0);
    let mut ids = vec![0u32; w * h];
    for y in 0..h {
        let row = &buf[(h - 1 - y) * stride..(h - 1 - y) * stride + w * channels];
        for x in 0..w {
            let p = &row[x * channels..(x + 1) * channels];
            let rgb = if channels >= 3 {
                [p[0], p[1], p[2]]
            } else {
                [p[0]; 3]
            };
            let next = colours.len() as u32;
            ids[y * w + x] = *colours.entry(rgb).or_insert(next);
        }
    }
    Ok(Labels {
        width: w,
        height: h,
        ids,
    })
}

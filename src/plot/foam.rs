//! Foam pictures for figures: a row of labelled panels (PNG, and SVG embedding the same
//! pixels) and an animated GIF.

use std::path::Path;

use plotters::prelude::*;

use super::{ensure_font, FAMILY};
use crate::error::{FrothError, Result};
use crate::io::{image::encode_png, write_atomic};

/// An RGB image, row-major, top row first.
#[derive(Debug, Clone)]
pub struct Rgb {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<u8>,
}

const TITLE_H: usize = 30;
const GAP: usize = 10;

/// Standard base64 (RFC 4648) of `bytes`, for images embedded in SVG.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes `<stem>.png` and `<stem>.svg`: the panels side by side, each under its title.
pub fn write_panels(panels: &[(String, Rgb)], stem: &Path) -> Result<()> {
    ensure_font();
    let w: usize = panels.iter().map(|(_, p)| p.width + GAP).sum::<usize>() + GAP;
    let h = TITLE_H + panels.iter().map(|(_, p)| p.height).max().unwrap_or(0) + GAP;
    let mut canvas = vec![255u8; w * h * 3];
    let mut x0 = GAP;
    let mut svg_images = String::new();
    for (title, p) in panels {
        for y in 0..p.height {
            let dst = ((TITLE_H + y) * w + x0) * 3;
            canvas[dst..dst + p.width * 3]
                .copy_from_slice(&p.pixels[y * p.width * 3..(y + 1) * p.width * 3]);
        }
        let png = encode_png(p.width, p.height, &p.pixels)?;
        svg_images.push_str(&format!(
            "<text x=\"{}\" y=\"21\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"16\" text-anchor=\"middle\">{}</text>\n<image x=\"{x0}\" y=\"{TITLE_H}\" width=\"{}\" height=\"{}\" href=\"data:image/png;base64,{}\"/>\n",
            x0 + p.width / 2,
            escape(title),
            p.width,
            p.height,
            base64(&png)
        ));
        x0 += p.width + GAP;
    }
    {
        let root = super::raster::PngBackend::with_buffer(&mut canvas, (w as u32, h as u32))
            .into_drawing_area();
        let mut x0 = GAP;
        for (title, p) in panels {
            let style = TextStyle::from((FAMILY, 16).into_font()).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Top,
                ),
            );
            root.draw_text(title, &style, ((x0 + p.width / 2) as i32, 7))
                .map_err(|e| {
                    FrothError::io(
                        format!("cannot draw {}", stem.display()),
                        std::io::Error::other(format!("{e:?}")),
                    )
                })?;
            x0 += p.width + GAP;
        }
        root.present().map_err(|e| {
            FrothError::io(
                format!("cannot draw {}", stem.display()),
                std::io::Error::other(format!("{e:?}")),
            )
        })?;
    }
    write_atomic(&stem.with_extension("png"), &encode_png(w, h, &canvas)?)?;
    let svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{svg_images}</svg>\n"
    );
    write_atomic(&stem.with_extension("svg"), svg.as_bytes())
}

/// Writes an animated GIF of `frames` (all the same size), `delay_cs` hundredths of a second
/// each, looping forever.
pub fn write_gif(frames: &[Rgb], delay_cs: u16, path: &Path) -> Result<()> {
    let Some(first) = frames.first() else {
        return Err(FrothError::Init(
            "an animation needs at least one frame".into(),
        ));
    };
    let fail = |e: &dyn std::fmt::Display| {
        FrothError::io(
            format!("cannot encode {}", path.display()),
            std::io::Error::other(e.to_string()),
        )
    };
    let mut bytes = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut bytes, first.width as u16, first.height as u16, &[])
            .map_err(|e| fail(&e))?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(|e| fail(&e))?;
        for f in frames {
            let mut frame =
                gif::Frame::from_rgb_speed(f.width as u16, f.height as u16, &f.pixels, 20);
            frame.delay = delay_cs;
            enc.write_frame(&frame).map_err(|e| fail(&e))?;
        }
    }
    write_atomic(path, &bytes)
}

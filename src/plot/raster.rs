//! The PNG drawing backend: plotters' bitmap backend with the text drawn by us.
//!
//! plotters' own glyph rasterizer (its `ab_glyph` feature) puts every glyph's outline at the
//! pen position, ignoring the glyph's left side bearing and rounding the pen to whole pixels, so
//! letters sit unevenly: "0.001" read "0. 001", "fit" read "fi t". Here each glyph is placed
//! where the font says, at its fractional pen position; the layout (width, height, anchors,
//! rotation) stays plotters' own, so a chart is laid out as before and as in its SVG.

use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, ScaleFont};
use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use super::FONT;

/// The shipped font, parsed once.
fn font() -> &'static FontRef<'static> {
    static PARSED: OnceLock<FontRef<'static>> = OnceLock::new();
    PARSED.get_or_init(|| FontRef::try_from_slice(FONT).expect("the shipped font parses"))
}

/// The pixels of `text` at `size` as (x, y, coverage), x from the pen's start, y from the
/// top of plotters' layout box (whose baseline lies `size / 2` below its top).
pub fn glyph_pixels(text: &str, size: f32) -> Vec<(i32, i32, f32)> {
    let font = font();
    let scaled = font.as_scaled(size);
    let mut caret = 0f32;
    let mut prev = None;
    let mut out = Vec::new();
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            caret += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(size, point(caret, size / 2.0));
        if let Some(outline) = font.outline_glyph(glyph) {
            let b = outline.px_bounds();
            outline.draw(|x, y, coverage| {
                if coverage > 0.0 {
                    out.push((
                        b.min.x as i32 + x as i32,
                        b.min.y as i32 + y as i32,
                        coverage,
                    ));
                }
            });
        }
        caret += scaled.h_advance(id);
        prev = Some(id);
    }
    out
}

/// The characters of `text` the shipped font has no glyph for (drawn as an empty box).
pub fn missing_glyphs(text: &str) -> Vec<char> {
    let font = font();
    text.chars()
        .filter(|&c| !c.is_whitespace() && font.glyph_id(c).0 == 0)
        .collect()
}

/// [`BitMapBackend`] drawing text with [`glyph_pixels`].
pub struct PngBackend<'a>(BitMapBackend<'a>);

impl<'a> PngBackend<'a> {
    /// Draws into `buf`, `size` pixels of RGB.
    pub fn with_buffer(buf: &'a mut [u8], size: (u32, u32)) -> Self {
        Self(BitMapBackend::with_buffer(buf, size))
    }
}

type Drawn<'a> = Result<(), DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>>;

impl<'a> DrawingBackend for PngBackend<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn<'a> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Drawn<'a> {
        self.0.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn<'a> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn<'a> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn<'a> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn<'a> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn<'a> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn<'a> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Drawn<'a> {
        self.0.blit_bitmap(pos, size, src)
    }

    /// As plotters' default `draw_text` (the same layout box, anchor and rotation), with the
    /// glyphs from [`glyph_pixels`].
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Drawn<'a> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        for (x, y, coverage) in glyph_pixels(text, style.size() as f32) {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                let c = BackendColor {
                    alpha: color.alpha * f64::from(coverage.min(1.0)),
                    rgb: color.rgb,
                };
                self.0.draw_pixel((x, y), c)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// plotters drew every glyph from the pen's position; a glyph with a left side bearing
    /// ("." and "i" have a wide one) starts that far right of it.
    #[test]
    fn glyphs_keep_their_side_bearings() {
        let first_ink = |t: &str| glyph_pixels(t, 40.0).iter().map(|p| p.0).min().unwrap();
        let lsb = |c: char| {
            let f = font().as_scaled(40.0);
            f.h_side_bearing(f.glyph_id(c))
        };
        assert!(lsb('.') > 3.0 && lsb('i') > 3.0);
        assert_eq!(first_ink("."), lsb('.').floor() as i32);
        assert_eq!(first_ink("i"), lsb('i').floor() as i32);
        // The second glyph of "0." starts one advance in, plus its own bearing.
        let f = font().as_scaled(40.0);
        let zero = f.h_advance(f.glyph_id('0'));
        let dot: Vec<i32> = glyph_pixels("0.", 40.0)
            .iter()
            .map(|p| p.0)
            .filter(|&x| x as f32 >= zero)
            .collect();
        assert_eq!(
            dot.iter().min().copied(),
            Some((zero + lsb('.')).floor() as i32)
        );
        assert_eq!(
            missing_glyphs("Ā ∝ tᵅ α n₀ μ₂ σxx − σyy ≥ ∞ λ τ γ sites²"),
            Vec::<char>::new()
        );
        assert_eq!(
            missing_glyphs("〈A〉"),
            ['〈', '〉'],
            "CJK brackets are not in the font"
        );
    }
}

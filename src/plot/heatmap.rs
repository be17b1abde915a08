//! Heat maps over two categorical axes (the regime map's T × λ), each cell coloured and
//! labelled with its value, with a colour bar; one or several panels per figure, SVG and PNG.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{write_svg_and_png, FAMILY};
use crate::error::Result;

/// How values map to colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// Viridis (perceptually uniform, colour-blind safe) from `lo` to `hi`, clipped.
    Sequential { lo: f64, hi: f64 },
    /// Blue – white – vermillion (Okabe–Ito ends), symmetric about `centre`, ±`half` clipped.
    Diverging { centre: f64, half: f64 },
}

/// One panel: `values[row][col]` (NaN = no data, drawn grey and blank).
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub columns: Vec<String>,
    /// Row labels, bottom row first.
    pub rows: Vec<String>,
    pub values: Vec<Vec<f64>>,
    /// Cells drawn with a heavy outline (the chosen point), as (row, col).
    pub marked: Vec<(usize, usize)>,
}

#[derive(Debug, Clone)]
pub struct HeatMap {
    pub panels: Vec<Panel>,
    pub scale: Scale,
    /// Caption of the colour bar.
    pub bar_label: String,
    /// Decimals in the cell labels.
    pub digits: usize,
    pub panel_size: (u32, u32),
}

const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 45, 123),
    (59, 82, 139),
    (44, 114, 142),
    (33, 145, 140),
    (40, 174, 128),
    (94, 201, 98),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of a cell without a value, and its key.
pub const NO_VALUE: RGBColor = RGBColor(225, 225, 225);
pub const NO_VALUE_LABEL: &str = "no value";

fn lerp(a: (u8, u8, u8), b: (u8, u8, u8), t: f64) -> RGBColor {
    let f = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
    RGBColor(f(a.0, b.0), f(a.1, b.1), f(a.2, b.2))
}

impl Scale {
    /// The colour of `v`, and whether text on it should be white.
    pub fn color(&self, v: f64) -> (RGBColor, bool) {
        if !v.is_finite() {
            return (NO_VALUE, false);
        }
        match *self {
            Scale::Sequential { lo, hi } => {
                let t = ((v - lo) / (hi - lo).max(1e-12)).clamp(0.0, 1.0);
                let x = t * (VIRIDIS.len() - 1) as f64;
                let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
                (lerp(VIRIDIS[i], VIRIDIS[i + 1], x - i as f64), t < 0.55)
            }
            Scale::Diverging { centre, half } => {
                let t = ((v - centre) / half.max(1e-12)).clamp(-1.0, 1.0);
                let white = (247, 247, 247);
                if t < 0.0 {
                    (lerp(white, (0, 114, 178), -t), t < -0.6)
                } else {
                    (lerp(white, (213, 94, 0), t), t > 0.6)
                }
            }
        }
    }

    fn range(&self) -> (f64, f64) {
        match *self {
            Scale::Sequential { lo, hi } => (lo, hi),
            Scale::Diverging { centre, half } => (centre - half, centre + half),
        }
    }
}

fn label(v: f64, digits: usize) -> String {
    if v.is_infinite() {
        if v > 0.0 { "∞" } else { "−∞" }.to_string()
    } else {
        format!("{v:.digits$}")
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    map: &HeatMap,
) -> std::result::Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("{e:?}");
    let (nc, nr) = (p.columns.len().max(1), p.rows.len().max(1));
    let (plot, bar) = area.split_horizontally(area.dim_in_pixel().0.saturating_sub(90));
    let mut ctx = ChartBuilder::on(&plot)
        .caption(&p.title, (FAMILY, 15))
        .margin(10)
        .x_label_area_size(46)
        .y_label_area_size(56)
        .build_cartesian_2d(0f64..nc as f64, 0f64..nr as f64)
        .map_err(|e| err(&e))?;
    ctx.configure_mesh()
        .disable_mesh()
        .x_labels(0)
        .y_labels(0)
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .axis_desc_style((FAMILY, 15))
        .draw()
        .map_err(|e| err(&e))?;
    let text = (FAMILY, 12).into_font();
    for (r, row) in p.values.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            let (fill, white) = map.scale.color(v);
            let (x, y) = (c as f64, r as f64);
            ctx.draw_series(std::iter::once(Rectangle::new(
                [(x, y), (x + 1.0, y + 1.0)],
                fill.filled(),
            )))
            .map_err(|e| err(&e))?;
            if v.is_finite() || v.is_infinite() {
                let color = if white { WHITE } else { BLACK };
                ctx.draw_series(std::iter::once(Text::new(
                    label(v, map.digits),
                    (x + 0.5, y + 0.5),
                    text.clone()
                        .color(&color)
                        .pos(plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        )),
                )))
                .map_err(|e| err(&e))?;
            }
        }
    }
    for &(r, c) in &p.marked {
        let (x, y) = (c as f64, r as f64);
        ctx.draw_series(std::iter::once(Rectangle::new(
            [(x + 0.04, y + 0.04), (x + 0.96, y + 0.96)],
            RGBColor(0, 0, 0).stroke_width(3),
        )))
        .map_err(|e| err(&e))?;
    }
    let centred = |h| {
        (FAMILY, 12)
            .into_font()
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(
                h,
                plotters::style::text_anchor::VPos::Center,
            ))
    };
    use plotters::style::text_anchor::HPos;
    // backend_coord is in the whole figure's pixels; `plot` draws in its own.
    let (bx, by) = plot.get_base_pixel();
    for (c, name) in p.columns.iter().enumerate() {
        let (px, py) = ctx.backend_coord(&(c as f64 + 0.5, 0.0));
        plot.draw(&Text::new(
            name.clone(),
            (px - bx, py - by + 12),
            centred(HPos::Center),
        ))
        .map_err(|e| err(&e))?;
    }
    for (r, name) in p.rows.iter().enumerate() {
        let (px, py) = ctx.backend_coord(&(0.0, r as f64 + 0.5));
        plot.draw(&Text::new(
            name.clone(),
            (px - bx - 6, py - by),
            centred(HPos::Right),
        ))
        .map_err(|e| err(&e))?;
    }
    // Colour bar: 40 steps from the bottom of the scale to the top.
    let (_, h) = bar.dim_in_pixel();
    let (top, bottom) = (40i32, h as i32 - 56);
    let (lo, hi) = map.scale.range();
    let steps = 40;
    for i in 0..steps {
        let t0 = f64::from(i) / f64::from(steps);
        let v = lo + (hi - lo) * (t0 + 0.5 / f64::from(steps));
        let y1 = bottom - ((bottom - top) as f64 * t0) as i32;
        let y0 = bottom - ((bottom - top) as f64 * (t0 + 1.0 / f64::from(steps))) as i32;
        bar.draw(&Rectangle::new(
            [(8, y0), (26, y1)],
            map.scale.color(v).0.filled(),
        ))
        .map_err(|e| err(&e))?;
    }
    for (t, v) in [(0.0, lo), (0.5, (lo + hi) / 2.0), (1.0, hi)] {
        let y = bottom - ((bottom - top) as f64 * t) as i32;
        bar.draw(&Text::new(
            label(v, map.digits.min(2)),
            (30, y),
            centred(HPos::Left),
        ))
        .map_err(|e| err(&e))?;
    }
    // Grey cells (no value there: no runs, or a quantity undefined at that point) get a key
    // under the bar.
    if p.values.iter().flatten().any(|v| v.is_nan()) {
        let y = bottom + 16;
        bar.draw(&Rectangle::new([(8, y), (26, y + 14)], NO_VALUE.filled()))
            .map_err(|e| err(&e))?;
        bar.draw(&Rectangle::new(
            [(8, y), (26, y + 14)],
            RGBColor(150, 150, 150).stroke_width(1),
        ))
        .map_err(|e| err(&e))?;
        bar.draw(&Text::new(NO_VALUE_LABEL, (30, y + 7), centred(HPos::Left)))
            .map_err(|e| err(&e))?;
    }
    bar.draw(&Text::new(
        map.bar_label.clone(),
        (4, top - 18),
        (FAMILY, 12).into_font().color(&BLACK),
    ))
    .map_err(|e| err(&e))?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    map: &HeatMap,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(|e| format!("{e:?}"))?;
    let areas = root.split_evenly((1, map.panels.len().max(1)));
    for (p, a) in map.panels.iter().zip(areas.iter()) {
        draw_panel(a, p, map)?;
    }
    root.present().map_err(|e| format!("{e:?}"))
}

impl HeatMap {
    /// Writes `<stem>.svg` and `<stem>.png`.
    pub fn write(&self, stem: &Path) -> Result<()> {
        let size = (
            self.panel_size.0 * self.panels.len().max(1) as u32,
            self.panel_size.1,
        );
        write_svg_and_png(stem, size, |a| draw(a, self), |a| draw(a, self))
    }
}

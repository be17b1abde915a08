//! Charts of (x, y ± error) series, one or several panels per figure, drawn to SVG and PNG.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{write_svg_and_png, FAMILY};
use crate::error::Result;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Points joined by a line, with error bars.
    LineMarkers,
    /// A line only (long time series).
    Line,
    /// Points with error bars, no line.
    Markers,
}

#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    /// (x, y, y standard error); a NaN or zero error draws no bar.
    pub points: Vec<(f64, f64, f64)>,
    pub style: Style,
    /// Index into the palette; series of one figure keep their colour across panels.
    pub color: usize,
    /// Filled (true) or open (false) markers.
    pub filled: bool,
}

#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Logarithmic axes (for values spanning decades); points ≤ 0 are left out of them.
    pub log_x: bool,
    pub log_y: bool,
}

/// A series of filled markers (or a line) in palette colour `color`.
pub fn series(label: &str, points: Vec<(f64, f64, f64)>, style: Style, color: usize) -> Series {
    Series {
        label: label.into(),
        points,
        style,
        color,
        filled: true,
    }
}

/// A panel on linear axes.
pub fn chart(title: &str, x: &str, y: &str, series: Vec<Series>) -> Chart {
    Chart {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_x: false,
        log_y: false,
    }
}

#[derive(Debug, Clone)]
pub struct Figure {
    pub panels: Vec<Chart>,
    pub columns: usize,
    pub panel_size: (u32, u32),
}

/// Paul Tol's "muted" scheme (distinct under the common colour-vision deficiencies) and a grey:
/// ten colours, so no figure needs to reuse one.
const PALETTE: [RGBColor; 10] = [
    RGBColor(51, 34, 136),
    RGBColor(204, 102, 119),
    RGBColor(17, 119, 51),
    RGBColor(136, 204, 238),
    RGBColor(153, 153, 51),
    RGBColor(136, 34, 85),
    RGBColor(68, 170, 153),
    RGBColor(221, 204, 119),
    RGBColor(170, 68, 153),
    RGBColor(119, 119, 119),
];

pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Axis numbers: integers when large, a few significant digits otherwise.
fn tick(v: &f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        "0".into()
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1e-3 {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// The label of the tick at log10 value `v`: the value 10^v, to two significant digits.
fn power_tick(v: f64) -> String {
    let x = 10f64.powf(v);
    if !(-3.0..=5.0).contains(&v.floor()) {
        // Far from 1, digits would run long: 1e-7, 3.2e-7.
        return if (v - v.round()).abs() < 1e-9 {
            format!("1e{}", v.round() as i64)
        } else {
            format!("{x:.1e}")
        };
    }
    let digits = (1 - x.log10().floor() as i64).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `chart` with its log axes' values replaced by their log10. An error bar y ± e on a log axis
/// is drawn symmetric about log10 y, as wide as [log10(y − e), log10(y + e)] (dropped where
/// y − e ≤ 0). Values ≤ 0 on a log axis become NaN and are not drawn.
fn in_drawing_space(chart: &Chart) -> Chart {
    let mut out = chart.clone();
    if !(chart.log_x || chart.log_y) {
        return out;
    }
    let log = |v: f64| if v > 0.0 { v.log10() } else { f64::NAN };
    for s in &mut out.series {
        for p in &mut s.points {
            if chart.log_x {
                p.0 = log(p.0);
            }
            if chart.log_y {
                let (lo, hi) = (log(p.1 - p.2), log(p.1 + p.2));
                if p.2.is_finite() && p.2 > 0.0 && lo.is_finite() {
                    *p = (p.0, log(p.1), (hi - lo) / 2.0);
                } else {
                    *p = (p.0, log(p.1), f64::NAN);
                }
            }
        }
    }
    out
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        let d = lo.abs().max(1.0) * 0.05;
        return (lo - d, hi + d);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// The corner whose quarter-box (45 % of the width, 45 % of the height) holds the fewest data
/// points, error-bar ends and points along the lines drawn between them, for the legend:
/// legends stay clear of the data.
fn legend_corner(chart: &Chart, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
    let (w, h) = ((x1 - x0).max(1e-300), (y1 - y0).max(1e-300));
    let mut counts = [0usize; 4]; // upper right, upper left, lower right, lower left
    for s in &chart.series {
        // A line crossing a corner between two far points keeps the legend away too.
        let along: Vec<(f64, f64, f64)> = match s.style {
            Style::Markers => Vec::new(),
            Style::Line | Style::LineMarkers => s
                .points
                .windows(2)
                .flat_map(|p| {
                    (1..8).map(move |k| {
                        let f = k as f64 / 8.0;
                        let mix = |a: f64, b: f64| a + f * (b - a);
                        (mix(p[0].0, p[1].0), mix(p[0].1, p[1].1), f64::NAN)
                    })
                })
                .collect(),
        };
        for p in s.points.iter().chain(&along) {
            let e = if p.2.is_finite() { p.2 } else { 0.0 };
            for y in [p.1 - e, p.1, p.1 + e] {
                if !(p.0.is_finite() && y.is_finite()) {
                    continue;
                }
                let (u, v) = ((p.0 - x0) / w, (y - y0) / h);
                let (right, left, up, down) = (u > 0.55, u < 0.45, v > 0.55, v < 0.45);
                counts[0] += usize::from(right && up);
                counts[1] += usize::from(left && up);
                counts[2] += usize::from(right && down);
                counts[3] += usize::from(left && down);
            }
        }
    }
    let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
    [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ][best]
        .clone()
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("{e:?}");
    // A log axis is drawn as a linear one over log10 of the values, its ticks labelled with
    // the values themselves.
    let chart = &in_drawing_space(chart);
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = chart.series.iter().flat_map(|s| {
        s.points.iter().flat_map(|p| {
            let e = if p.2.is_finite() { p.2 } else { 0.0 };
            [p.1 - e, p.1 + e]
        })
    });
    let (x0, x1) = range(xs);
    let (y0, y1) = range(ys);
    let x_tick = |v: &f64| if chart.log_x { power_tick(*v) } else { tick(v) };
    let y_tick = |v: &f64| if chart.log_y { power_tick(*v) } else { tick(v) };
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, (FAMILY, 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .draw()
        .map_err(|e| err(&e))?;
    let mut any_label = false;
    for s in &chart.series {
        let c = color(s.color);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .map(|p| (p.0, p.1))
            .collect();
        for p in &s.points {
            if s.style != Style::Line && p.2.is_finite() && p.2 > 0.0 && p.1.is_finite() {
                ctx.draw_series(std::iter::once(PathElement::new(
                    vec![(p.0, p.1 - p.2), (p.0, p.1 + p.2)],
                    c.stroke_width(1),
                )))
                .map_err(|e| err(&e))?;
            }
        }
        let marker_style = if s.filled {
            c.filled()
        } else {
            c.stroke_width(2)
        };
        if s.style != Style::Line {
            ctx.draw_series(pts.iter().map(|&p| Circle::new(p, 4, marker_style)))
                .map_err(|e| err(&e))?;
        }
        // The labelled series is the line (or, for markers only, an invisible line through
        // the same points), so the legend shows the series' colour.
        // Width 1: plotters' bitmap backend mis-draws thicker, nearly horizontal segments
        // (they run off to the chart's edge); the SVG would be fine either way.
        let line_style = if s.style == Style::Markers {
            c.mix(0.0).stroke_width(0)
        } else {
            c.stroke_width(1)
        };
        let anno = ctx
            .draw_series(LineSeries::new(pts.clone(), line_style))
            .map_err(|e| err(&e))?;
        if !s.label.is_empty() {
            any_label = true;
            anno.label(&s.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(3))
            });
        }
    }
    if any_label {
        ctx.configure_series_labels()
            .label_font((FAMILY, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .position(legend_corner(chart, (x0, x1), (y0, y1)))
            .draw()
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(|e| format!("{e:?}"))?;
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let areas = root.split_evenly((rows, cols));
    for (chart, area) in fig.panels.iter().zip(areas.iter()) {
        draw_chart(area, chart)?;
    }
    root.present().map_err(|e| format!("{e:?}"))
}

impl Figure {
    pub fn single(chart: Chart) -> Self {
        Self {
            panels: vec![chart],
            columns: 1,
            panel_size: (720, 480),
        }
    }

    /// Pixel size of the whole figure.
    pub fn size(&self) -> (u32, u32) {
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        (
            self.panel_size.0 * cols as u32,
            self.panel_size.1 * rows as u32,
        )
    }

    /// Writes `<stem>.svg` and `<stem>.png`.
    pub fn write(&self, stem: &Path) -> Result<()> {
        write_svg_and_png(
            stem,
            self.size(),
            |a| draw_figure(a, self),
            |a| draw_figure(a, self),
        )
    }
}

impl Figure {
    /// The plotted numbers as CSV rows `panel, series, x, y, y_se` (empty where missing).
    pub fn csv(&self) -> Result<Vec<u8>> {
        let header = ["panel", "series", "x", "y", "y_se"].map(String::from);
        let num = |v: f64| crate::io::csv_number(Some(v));
        let mut rows = Vec::new();
        for chart in &self.panels {
            for s in &chart.series {
                for &(x, y, e) in &s.points {
                    rows.push(vec![
                        chart.title.clone(),
                        s.label.clone(),
                        num(x),
                        num(y),
                        num(e),
                    ]);
                }
            }
        }
        crate::io::csv_records(&header, &rows)
    }
}

#[cfg(test)]
mod tests {
    use super::power_tick;

    #[test]
    fn log_ticks_read_as_values() {
        assert_eq!(power_tick(2.0), "100");
        assert_eq!(power_tick(0.0), "1");
        assert_eq!(power_tick(-1.0), "0.1");
        assert_eq!(power_tick(0.5), "3.2");
        assert_eq!(power_tick(2.5), "316");
        assert_eq!(power_tick(6.0), "1e6");
        assert_eq!(power_tick(-4.0), "1e-4");
    }
}

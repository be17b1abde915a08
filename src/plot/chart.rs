//! Charts of (x, y ± error) series (`catalogue::chart`, the data), one or several panels per
//! figure, drawn to SVG and PNG.

use std::path::Path;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{write_svg_and_png, FAMILY};
use crate::error::Result;

pub use crate::catalogue::chart::{chart, series, Chart, Figure, Series, Style};

/// Colour `i` of the one palette (`catalogue::chart::PALETTE`).
pub fn color(i: usize) -> RGBColor {
    let [r, g, b] = crate::catalogue::chart::rgb(i);
    RGBColor(r, g, b)
}

/// One tick of an axis: where it sits in drawing space (log10 of the value on a log axis) and
/// its label.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    pub at: f64,
    pub label: String,
}

/// At most about this many ticks on an axis.
const TICKS: f64 = 6.0;

/// The 1-2-5 step that puts at most about [`TICKS`] ticks across `span`.
fn nice_step(span: f64) -> f64 {
    let raw = span / TICKS;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * p)
}

/// Multiples of a 1-2-5 step within [lo, hi] (of 1 or more when `integers`).
fn linear_values(lo: f64, hi: f64, integers: bool) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let mut step = nice_step(hi - lo);
    if integers {
        step = step.max(1.0);
    }
    let (a, b) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (a..=b).map(|k| k as f64 * step).collect()
}

/// Values for the ticks of a log axis over [10^lo, 10^hi]: decades (every few when there are
/// many), else 1-2-5 steps, 1-2-3-5, 1 to 9 in every decade, whichever first gives three
/// ticks; an axis spanning less gets evenly spaced values as a linear one would.
fn log_values(lo: f64, hi: f64) -> (Vec<f64>, bool) {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return (Vec::new(), false);
    }
    let eps = 1e-9 * (hi - lo);
    let within = |v: f64| v.log10() >= lo - eps && v.log10() <= hi + eps;
    let decades: Vec<i32> = (lo.floor() as i32..=hi.ceil() as i32).collect();
    let all: [&[f64]; 4] = [
        &[1.0],
        &[1.0, 2.0, 5.0],
        &[1.0, 2.0, 3.0, 5.0],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ];
    for (i, mantissas) in all.iter().enumerate() {
        let mut v: Vec<f64> = decades
            .iter()
            .flat_map(|&k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|&v| within(v))
            .collect();
        if i == 0 && v.len() as f64 > TICKS + 1.0 {
            let every = (v.len() as f64 / TICKS).ceil() as i32;
            v.retain(|x| (x.log10().round() as i32).rem_euclid(every) == 0);
        }
        if v.len() >= 3 {
            return (v, true);
        }
    }
    (linear_values(10f64.powf(lo), 10f64.powf(hi), false), false)
}

/// Decimals enough to write every one of `values` to within a millionth of `unit`.
fn decimals(values: &[f64], unit: f64) -> usize {
    (0..=12)
        .find(|&d| {
            let f = 10f64.powi(d as i32);
            values
                .iter()
                .all(|v| ((v * f).round() / f - v).abs() <= 1e-6 * unit)
        })
        .unwrap_or(12)
}

/// The labels of an axis's tick `values`, all in one format: plain numbers, or scientific
/// notation (1.5e6) for the whole axis when its values reach 10⁵ or stay below 10⁻³. With
/// `common` (evenly spaced ticks) every label has the same number of decimals, enough to tell
/// the ticks apart; without (the powers of a log axis), each is written shortest. Zero is "0"
/// on a scientific axis.
pub fn format_ticks(values: &[f64], common: bool) -> Vec<String> {
    let nonzero: Vec<f64> = values
        .iter()
        .map(|v| v.abs())
        .filter(|&a| a > 0.0 && a.is_finite())
        .collect();
    let big = nonzero.iter().copied().fold(0.0, f64::max);
    let small = nonzero.iter().copied().fold(f64::INFINITY, f64::min);
    let scientific = big >= 1e5 || (big > 0.0 && if common { big } else { small } < 1e-3);
    let step = values
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|&d| d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let exponent = |v: f64| (v.abs().log10() + 1e-9).floor() as i32;
    let label = |v: f64| -> String {
        if v == 0.0 && scientific {
            return "0".into();
        }
        let v = if v == 0.0 { 0.0 } else { v };
        let (m, e, unit) = match (scientific, common) {
            (false, true) => (v, None, step),
            (false, false) => (v, None, v.abs()),
            (true, true) => {
                let e = exponent(big);
                let p = 10f64.powi(e);
                (v / p, Some(e), step / p)
            }
            (true, false) => {
                let e = exponent(v);
                (v / 10f64.powi(e), Some(e), 1.0)
            }
        };
        let unit = if unit.is_finite() { unit } else { m.abs() };
        let d = if common {
            let scaled: Vec<f64> = match e {
                Some(e) => values.iter().map(|x| x / 10f64.powi(e)).collect(),
                None => values.to_vec(),
            };
            decimals(&scaled, unit)
        } else {
            decimals(&[m], unit)
        };
        match e {
            Some(e) => format!("{m:.d$}e{e}"),
            None => format!("{m:.d$}"),
        }
    };
    values.iter().map(|&v| label(v)).collect()
}

/// The ticks of an axis drawn over [lo, hi] (drawing space: log10 of the values on a `log`
/// axis); `integers` when every value on it is an integer (no ticks between them). The one
/// place every chart's tick positions and labels come from.
pub fn axis_ticks(lo: f64, hi: f64, log: bool, integers: bool) -> Vec<Tick> {
    let (values, powers) = if log {
        log_values(lo, hi)
    } else {
        (linear_values(lo, hi, integers), false)
    };
    let labels = format_ticks(&values, !powers);
    values
        .iter()
        .zip(labels)
        .map(|(&v, label)| Tick {
            at: if log { v.log10() } else { v },
            label,
        })
        .collect()
}

/// The ticks of an axis showing `values` (in the values' own units, ≤ 0 left out of a log
/// axis), over the range a chart draws them on.
pub fn ticks_for(values: &[f64], log: bool) -> Vec<Tick> {
    let drawn: Vec<f64> = values
        .iter()
        .map(|&v| {
            if !log {
                v
            } else if v > 0.0 {
                v.log10()
            } else {
                f64::NAN
            }
        })
        .collect();
    let (lo, hi) = range(drawn.iter().copied());
    axis_ticks(lo, hi, log, !log && integers(&drawn))
}

/// Whether every finite one of `values` is an integer (and there is one).
fn integers(values: &[f64]) -> bool {
    let mut finite = values.iter().filter(|v| v.is_finite()).peekable();
    finite.peek().is_some() && finite.all(|v| v.fract() == 0.0)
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

/// The corner for the legend whose legend-sized box (`box_frac`: the legend's share of the plot's width and
/// height, a little more) holds the fewest data points, error-bar ends and points along the
/// lines drawn between them, and how many it holds: legends stay clear of the data.
fn legend_corner(
    chart: &Chart,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (fw, fh): (f64, f64),
) -> (SeriesLabelPosition, usize) {
    let (w, h) = ((x1 - x0).max(1e-300), (y1 - y0).max(1e-300));
    let (fw, fh) = ((fw + 0.04).clamp(0.2, 0.95), (fh + 0.04).clamp(0.2, 0.95));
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
                let (right, left, up, down) = (u > 1.0 - fw, u < fw, v > 1.0 - fh, v < fh);
                counts[0] += usize::from(right && up);
                counts[1] += usize::from(left && up);
                counts[2] += usize::from(right && down);
                counts[3] += usize::from(left && down);
            }
        }
    }
    let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
    let corner = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ][best]
        .clone();
    (corner, counts[best])
}

/// A linear axis whose grid lines and labels sit at given ticks (plotters' own f64 axis picks
/// its key points itself).
struct TickedAxis {
    inner: RangedCoordf64,
    at: Vec<f64>,
}

impl TickedAxis {
    fn new(range: std::ops::Range<f64>, ticks: &[Tick]) -> Self {
        Self {
            inner: range.into(),
            at: ticks.iter().map(|t| t.at).collect(),
        }
    }
}

impl Ranged for TickedAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    /// The ticks as the bold grid lines; no light lines between them.
    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.at.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// The share of a plot `(w, h)` pixels large that the legend of `chart` takes, from its
/// labels' lengths (13 px text, 20 px a row).
fn legend_share(chart: &Chart, (w, h): (u32, u32)) -> (f64, f64) {
    let labelled: Vec<&Series> = chart
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .collect();
    let chars = labelled
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let (lw, lh) = (
        40.0 + 7.0 * chars as f64,
        12.0 + 20.0 * labelled.len() as f64,
    );
    (lw / f64::from(w.max(1)), lh / f64::from(h.max(1)))
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("{e:?}");
    if let (false, Some(why)) = (chart.has_data(), &chart.empty) {
        // Said in the panel, where the data would be.
        let (w, h) = area.dim_in_pixel();
        area.draw(&Text::new(chart.title.as_str(), (12, 8), (FAMILY, 18)))
            .map_err(|e| err(&e))?;
        area.draw(&Text::new(
            why.as_str(),
            (24, (h / 2) as i32),
            (FAMILY, 14).into_font().color(&RGBColor(100, 100, 100)),
        ))
        .map_err(|e| err(&e))?;
        let _ = w;
        return Ok(());
    }
    // A log axis is drawn as a linear one over log10 of the values, its ticks labelled with
    // the values themselves.
    let chart = &in_drawing_space(chart);
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0));
    // A point that cannot be drawn (x ≤ 0 on a log axis) does not stretch the y axis.
    let ys = chart.series.iter().flat_map(|s| {
        s.points.iter().filter(|p| p.0.is_finite()).flat_map(|p| {
            let e = if p.2.is_finite() { p.2 } else { 0.0 };
            [p.1 - e, p.1 + e]
        })
    });
    let integer_x = !chart.log_x && integers(&xs.clone().collect::<Vec<_>>());
    let integer_y = !chart.log_y && integers(&ys.clone().collect::<Vec<_>>());
    let (x0, x1) = range(xs);
    let (y0, mut y1) = range(ys);
    // The legend goes in the corner with the least data; where every corner has some, the
    // y axis reaches higher, for the legend to sit above the data.
    let any_label = chart.series.iter().any(|s| !s.label.is_empty());
    let (w, h) = area.dim_in_pixel();
    let share = legend_share(chart, (w.saturating_sub(88), h.saturating_sub(100)));
    let (mut corner, crowded) = legend_corner(chart, (x0, x1), (y0, y1), share);
    if any_label && crowded > 0 {
        let f = (share.1 + 0.04).clamp(0.2, 0.6);
        y1 += (y1 - y0) * f / (1.0 - f);
        corner = legend_corner(chart, (x0, x1), (y0, y1), share).0;
    }
    let x_ticks = axis_ticks(x0, x1, chart.log_x, integer_x);
    let y_ticks = axis_ticks(y0, y1, chart.log_y, integer_y);
    // The mesh asks for the label of each key point; it is the tick's own.
    let label_of = |ticks: &[Tick], v: f64| {
        ticks
            .iter()
            .min_by(|a, b| (a.at - v).abs().total_cmp(&(b.at - v).abs()))
            .map_or(String::new(), |t| t.label.clone())
    };
    let x_tick = |v: &f64| label_of(&x_ticks, *v);
    let y_tick = |v: &f64| label_of(&y_ticks, *v);
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, (FAMILY, 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(
            TickedAxis::new(x0..x1, &x_ticks),
            TickedAxis::new(y0..y1, &y_ticks),
        )
        .map_err(|e| err(&e))?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .bold_line_style(RGBColor(225, 225, 225))
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .draw()
        .map_err(|e| err(&e))?;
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
            .position(corner)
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
    use super::*;

    fn labels(ticks: &[Tick]) -> Vec<&str> {
        ticks.iter().map(|t| t.label.as_str()).collect()
    }

    #[test]
    fn log_ticks_are_decades_or_steps_formatted_alike() {
        let l = |lo, hi| labels(&axis_ticks(lo, hi, true, false)).join(" ");
        assert_eq!(l(-1.2, 3.3), "0.1 1 10 100 1000");
        assert_eq!(l(1.0, 2.5), "10 20 50 100 200", "1.5 decades: 1-2-5");
        assert_eq!(
            l(-7.5, 5.5),
            "1e-6 1e-3 1e0 1e3",
            "every third of 13 decades"
        );
        assert_eq!(
            l(5.7, 6.5),
            "1e6 2e6 3e6",
            "6e5 to 3e6: 1-2-3-5, all scientific"
        );
        // Less than a factor 3 (the coarsening energy): evenly spaced values.
        assert_eq!(
            l(1.4e6f64.log10(), 3.5e6f64.log10()),
            "1.5e6 2.0e6 2.5e6 3.0e6 3.5e6"
        );
        let t = axis_ticks(0.0, 2.0, true, false);
        assert_eq!(t[1].at, 1.0, "placed at log10 of the value");
    }

    #[test]
    fn linear_ticks_share_their_decimals() {
        let l = |lo, hi, int| labels(&axis_ticks(lo, hi, false, int)).join(" ");
        assert_eq!(l(-0.93, -0.68, false), "-0.90 -0.85 -0.80 -0.75 -0.70");
        assert_eq!(l(62.05, 63.05, false), "62.2 62.4 62.6 62.8 63.0");
        assert_eq!(l(1.3e6, 3.6e6, false), "1.5e6 2.0e6 2.5e6 3.0e6 3.5e6");
        assert_eq!(
            l(-0.0012, 0.0013, false),
            "-0.0010 -0.0005 0.0000 0.0005 0.0010"
        );
        assert_eq!(l(1e-5, 3.3e-4, false), "1e-4 2e-4 3e-4");
        assert_eq!(l(4.9, 7.1, true), "5 6 7", "integer data: no ticks between");
        assert_eq!(l(0.0, 16000.0, false), "0 5000 10000 15000");
    }
}

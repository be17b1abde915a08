//! Charts as data: (x, y ± error) series in panels, panels in figures. `plot` draws them to
//! SVG and PNG, the viewer's page draws the same data (sent as JSON) on a canvas: titles,
//! labels, colours and axes are decided here once.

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

impl Style {
    /// The name the viewer's page knows the style by.
    pub fn name(self) -> &'static str {
        match self {
            Style::LineMarkers => "line_markers",
            Style::Line => "line",
            Style::Markers => "markers",
        }
    }
}

#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    /// (x, y, y standard error); a NaN or zero error draws no bar.
    pub points: Vec<(f64, f64, f64)>,
    pub style: Style,
    /// Index into [`PALETTE`]; series of one figure keep their colour across panels.
    pub color: usize,
    /// Filled (true) or open (false) markers.
    pub filled: bool,
}

#[derive(Debug, Clone, Default)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Logarithmic axes (for values spanning decades); points ≤ 0 are left out of them.
    pub log_x: bool,
    pub log_y: bool,
    /// The x axis is the run's time in MCS: the viewer puts its cursor (the snapshot shown)
    /// on it, and a click there seeks the player.
    pub x_is_mcs: bool,
    /// Why the panel has nothing to draw, said in it instead of an empty frame.
    pub empty: Option<String>,
    /// The axes are the figure's choice, not the data's (a distribution over n reads best on
    /// linear axes whatever its values).
    pub pinned_axes: bool,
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
        x_is_mcs: x == "MCS",
        ..Chart::default()
    }
}

#[derive(Debug, Clone)]
pub struct Figure {
    pub panels: Vec<Chart>,
    pub columns: usize,
    pub panel_size: (u32, u32),
}

/// Paul Tol's "muted" scheme (distinct under the common colour-vision deficiencies) and a grey:
/// ten colours, so no figure needs to reuse one. The one palette of every chart, drawn by
/// `plot` and by the viewer's page alike.
pub const PALETTE: [[u8; 3]; 10] = [
    [51, 34, 136],
    [204, 102, 119],
    [17, 119, 51],
    [136, 204, 238],
    [153, 153, 51],
    [136, 34, 85],
    [68, 170, 153],
    [221, 204, 119],
    [170, 68, 153],
    [119, 119, 119],
];

/// Colour `i` of [`PALETTE`] (wrapping).
pub fn rgb(i: usize) -> [u8; 3] {
    PALETTE[i % PALETTE.len()]
}

/// Colour `i` of [`PALETTE`] as `#rrggbb`.
pub fn hex(i: usize) -> String {
    let [r, g, b] = rgb(i);
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// Whether `values` read better on a log axis: they are positive (one non-positive value in
/// twenty at most, which a log axis leaves out), span a factor of 10 or more, and their median
/// sits nearer the middle of the axis on a log scale than on a linear one — values spaced
/// geometrically (a coarsening run's measurement times) or decaying as a power law, not a
/// time series sampled evenly, nor a quantity that merely varies.
pub fn wants_log(values: impl IntoIterator<Item = f64>) -> bool {
    let finite: Vec<f64> = values.into_iter().filter(|v| v.is_finite()).collect();
    let mut positive: Vec<f64> = finite.iter().copied().filter(|&v| v > 0.0).collect();
    let non_positive = finite.len() - positive.len();
    if positive.len() < 3 || non_positive > (finite.len() / 20).max(1) {
        return false;
    }
    positive.sort_by(f64::total_cmp);
    let (lo, hi) = (positive[0], positive[positive.len() - 1]);
    if hi < 10.0 * lo {
        return false;
    }
    let median = positive[positive.len() / 2];
    let linear = (median - lo) / (hi - lo);
    let log = (median / lo).ln() / (hi / lo).ln();
    (log - 0.5).abs() < (linear - 0.5).abs()
}

impl Chart {
    /// Sets both axes by [`wants_log`] of the values drawn on them (unless the axes are
    /// pinned); on a log x axis, y is logarithmic too once its values are positive and span a
    /// factor of 3 (a power law in time reads as a line).
    pub fn with_axes_from_data(mut self) -> Self {
        if self.pinned_axes {
            return self;
        }
        let points = || self.series.iter().flat_map(|s| s.points.iter());
        self.log_x = wants_log(points().map(|p| p.0));
        let ys: Vec<f64> = points().map(|p| p.1).filter(|v| v.is_finite()).collect();
        let power_law_span = ys.iter().all(|&v| v > 0.0)
            && ys.iter().copied().fold(0.0, f64::max)
                >= 3.0 * ys.iter().copied().fold(f64::INFINITY, f64::min);
        self.log_y =
            wants_log(ys.iter().copied()) || (self.log_x && ys.len() >= 3 && power_law_span);
        self
    }

    /// Whether any point of the chart can be drawn.
    pub fn has_data(&self) -> bool {
        self.series
            .iter()
            .flat_map(|s| &s.points)
            .any(|p| p.0.is_finite() && p.1.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axes_for_geometric_spacing_and_power_laws_only() {
        let even: Vec<f64> = (0..=720).map(|k| 50.0 * f64::from(k)).collect();
        assert!(!wants_log(even.iter().copied()), "the study's MCS: linear");
        let geometric: Vec<f64> = (0..40).map(|k| 10f64.powf(f64::from(k) / 8.0)).collect();
        assert!(
            wants_log(geometric.iter().copied()),
            "coarsening times: log"
        );
        let mut with_zero = vec![0.0];
        with_zero.extend(&geometric);
        assert!(wants_log(with_zero), "one MCS 0 among 41 is left out");
        let decay: Vec<f64> = geometric.iter().map(|t| 4096.0 * t.powf(-0.5)).collect();
        assert!(wants_log(decay), "N ∝ t^-1/2 at geometric times");
        assert!(!wants_log([62.0, 63.0, 61.5, 64.0]), "a factor under 10");
        let counts = [0.0, 3.0, 0.0, 0.0, 5.0, 40.0, 0.0, 2.0];
        assert!(!wants_log(counts), "many zeros: linear");
        assert!(!wants_log([-2.0, -1.0, -0.5]), "negative: linear");
        assert!(!wants_log([1.0, 100.0]), "too few values");
    }

    #[test]
    fn palette_hex_is_the_rgb() {
        assert_eq!(hex(0), "#332288");
        assert_eq!(hex(10), hex(0), "wraps");
        let distinct: std::collections::HashSet<_> = PALETTE.iter().collect();
        assert_eq!(distinct.len(), PALETTE.len());
    }
}

//! Which part of an eccentricity series a relaxation time is fitted on.
//!
//! The window opens after `skip` (the transient while the rasterised cavity and the bubble
//! areas settle) and closes at the first of three points:
//! - the noise floor: before the first point whose smoothed e is below `noise_floor` (a round
//!   cavity on a lattice with fluctuating walls never reads e = 0, so log(e) flattens there);
//! - saturation: at the first point whose smoothed log(e) is within `saturation_margin` of the
//!   smallest smoothed log(e) of the series (after it, e no longer decreases);
//! - the end of the series.
//!
//! "Smoothed" is a running median over `smooth` time units centred on the point, so single
//! noisy readings neither open nor close a window. When the smoothed ln e never falls by more
//! than twice `saturation_margin` below its first value (no clear decay: the rules would only
//! cut the noise), or the rules leave fewer than `min_points` points, the window is the whole
//! series after the transient (`EndRule::Full`).

use serde::{Deserialize, Serialize};

/// The rules, in the units of the time axis they are applied to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowRules {
    pub skip: f64,
    pub noise_floor: f64,
    pub saturation_margin: f64,
    pub smooth: f64,
    pub min_points: usize,
}

/// Why a window ends where it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndRule {
    End,
    NoiseFloor,
    Saturation,
    /// No clear decay, or the rules left too few points: the whole post-transient series.
    Full,
}

impl EndRule {
    /// What closed the window, in words (`froth fit`'s line).
    pub fn describe(self) -> &'static str {
        match self {
            EndRule::End => "closed by the end of the run",
            EndRule::NoiseFloor => "closed by the noise floor",
            EndRule::Saturation => "closed by saturation",
            EndRule::Full => "the whole series after the transient: no clear decay",
        }
    }
}

/// Indices `start..end` (end exclusive) into the series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    pub start: usize,
    pub end: usize,
    pub ended_by: EndRule,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Running median of `e` over points within `half` time units of each point.
fn smoothed(t: &[f64], e: &[f64], half: f64) -> Vec<f64> {
    (0..t.len())
        .map(|i| {
            median(
                (0..t.len())
                    .filter(|&j| (t[j] - t[i]).abs() <= half + 1e-9)
                    .map(|j| e[j])
                    .collect(),
            )
        })
        .collect()
}

/// Chooses the fit window of `e` (positive, finite values expected) sampled at sorted `t`;
/// `None` if fewer than `rules.min_points` points lie after the transient.
pub fn choose_window(t: &[f64], e: &[f64], rules: &WindowRules) -> Option<Window> {
    let n = t.len().min(e.len());
    let start = (0..n).find(|&i| t[i] >= t[0] + rules.skip)?;
    if n - start < rules.min_points.max(3) {
        return None;
    }
    let (t, e) = (&t[start..n], &e[start..n]);
    let s = smoothed(t, e, 0.5 * rules.smooth);
    let logs: Vec<f64> = s.iter().map(|v| v.max(1e-300).ln()).collect();
    let floor = s.iter().position(|&v| v < rules.noise_floor);
    let min_log = logs.iter().copied().fold(f64::INFINITY, f64::min);
    let saturation = logs
        .iter()
        .position(|&l| l <= min_log + rules.saturation_margin)
        .map(|i| i + 1);
    let mut end = t.len();
    let mut ended_by = EndRule::End;
    if let Some(f) = floor {
        if f < end {
            end = f;
            ended_by = EndRule::NoiseFloor;
        }
    }
    if let Some(sat) = saturation {
        if sat < end {
            end = sat;
            ended_by = EndRule::Saturation;
        }
    }
    let no_clear_decay = logs[0] - min_log < 2.0 * rules.saturation_margin;
    if end < rules.min_points.max(3) || (no_clear_decay && ended_by == EndRule::Saturation) {
        end = t.len();
        ended_by = EndRule::Full;
    }
    Some(Window {
        start,
        end: start + end,
        ended_by,
    })
}

//! Bubble diffusion from a run's tracks (`tracks.csv`): the mean squared non-affine
//! displacement of the bubbles against time (`msd.csv`) and a diffusion coefficient with its
//! standard error over bubbles (`summary.json`'s `bubble_diffusion`).
//!
//! The displacement of bubble i from the first chosen measurement is taken with the affine
//! part of the slides removed (`x − affine_x`), less the mean displacement of all the bubbles
//! counted (a drift of the whole foam is not diffusion). Counted are the bubbles present at
//! every chosen measurement and, unless asked otherwise, never touching a wall or the cavity.
//! D = slope / 4 of MSD against MCS (2-D); each bubble's own slope gives D_i, whose mean is D
//! (least squares is linear in the data) and whose spread gives the standard error
//! SE = sd(D_i) / √n. Neighbouring bubbles move together, so this SE is a lower bound; the
//! spread over seeds is the honest one (sweeps aggregate it).
//!
//! The file is read twice, one measurement at a time: memory grows with the bubbles, not the run.

use std::collections::HashMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::output::TRACKS;
use super::tracks::TrackPoint;
use super::Row;
use crate::config::{Config, MsdPoints, ProtocolKind};
use crate::error::{FrothError, Result};
use crate::io::{csv_bytes, write_atomic};

/// One row of `msd.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MsdPoint {
    pub mcs: u64,
    /// Mean of |d_i − d̄|² over the counted bubbles, sites².
    pub msd: f64,
    pub msd_x: f64,
    pub msd_y: f64,
    pub bubbles: usize,
}

/// The diffusion fit of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BubbleDiffusion {
    /// Bubbles counted (present at every chosen measurement, off walls and cavity if asked).
    pub bubbles: usize,
    /// Measurements used, the first at `from_mcs`.
    pub points: usize,
    pub from_mcs: u64,
    pub to_mcs: u64,
    /// "all" or "zero_strain": which measurements were used.
    pub measurements: MsdPoints,
    pub exclude_boundary: bool,
    /// D in sites² per MCS, and its standard error over bubbles.
    pub diffusion: Option<f64>,
    pub diffusion_stderr: Option<f64>,
    /// R² of the line through the MSD curve, and its intercept (sites²): MSD ≈ a + 4·D·t.
    pub r2: Option<f64>,
    pub intercept: Option<f64>,
    /// d ln MSD / d ln t over the later half of the measurements (1: diffusive; above 1 the
    /// bubbles are carried, not diffusing, and D is only an effective slope).
    pub exponent: Option<f64>,
    /// The MSD at the last measurement, sites².
    pub msd_final: f64,
}

/// The log–log slope of MSD against time since the first point, over the later half.
fn late_exponent(curve: &[MsdPoint]) -> Option<f64> {
    let t0 = curve.first()?.mcs;
    let pts: Vec<(f64, f64)> = curve
        .iter()
        .filter(|p| p.mcs > t0 && p.msd > 0.0)
        .map(|p| (((p.mcs - t0) as f64).ln(), p.msd.ln()))
        .collect();
    let late = &pts[pts.len() / 2..];
    let (x, y): (Vec<f64>, Vec<f64>) = late.iter().copied().unzip();
    crate::fit::linear_fit(&x, &y).map(|f| f.slope)
}

/// The track points of one measurement.
struct Record {
    mcs: u64,
    points: Vec<TrackPoint>,
}

/// Reads `tracks.csv` a measurement at a time (a measurement ends where the MCS changes or
/// the ids start again: several measurements may share an MCS).
fn for_each_record(root: &Path, mut f: impl FnMut(Record) -> Result<()>) -> Result<()> {
    let path = root.join(TRACKS);
    let bad = |message: String| FrothError::Input {
        path: path.clone(),
        message,
    };
    let file = std::fs::File::open(&path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let mut reader = csv::Reader::from_reader(std::io::BufReader::new(file));
    let mut current: Option<Record> = None;
    for p in reader.deserialize::<TrackPoint>() {
        let p = p.map_err(|e| bad(format!("unreadable track point: {e}")))?;
        let new = current
            .as_ref()
            .is_none_or(|r| r.mcs != p.mcs || r.points.last().is_some_and(|l| l.id >= p.id));
        if new {
            if let Some(r) = current.take() {
                f(r)?;
            }
            current = Some(Record {
                mcs: p.mcs,
                points: Vec::new(),
            });
        }
        if let Some(r) = current.as_mut() {
            r.points.push(p);
        }
    }
    if let Some(r) = current {
        f(r)?;
    }
    Ok(())
}

/// Which measurements the MSD uses, as a test of a measurement's MCS, and the rule's name.
fn chosen(config: &Config, rows: &[Row]) -> (impl Fn(u64) -> bool, MsdPoints) {
    let a = &config.analysis;
    let which = match a.msd_points {
        MsdPoints::Auto if config.protocol.kind == ProtocolKind::Cycles => MsdPoints::ZeroStrain,
        MsdPoints::Auto => MsdPoints::All,
        other => other,
    };
    // The strain of each measurement: the last row at its MCS.
    let strain: HashMap<u64, f64> = rows.iter().map(|r| (r.mcs, r.strain)).collect();
    let from = a.msd_from_mcs;
    let use_it = move |t: u64| {
        t >= from && (which == MsdPoints::All || strain.get(&t).is_some_and(|s| *s == 0.0))
    };
    (use_it, which)
}

/// Computes the MSD of the run in `root` (its rows `rows`), writes `msd.csv` and returns the
/// fit; `None` without tracks.
pub fn write(root: &Path, config: &Config, rows: &[Row]) -> Result<Option<BubbleDiffusion>> {
    if !root.join(TRACKS).exists() {
        return Ok(None);
    }
    // Pass 1: who is present at every measurement used and off the boundary.
    let (use_it, which) = chosen(config, rows);
    let exclude = config.analysis.msd_exclude_boundary;
    let mut seen: HashMap<u32, usize> = HashMap::new();
    let mut chosen_count = 0;
    for_each_record(root, |r| {
        if use_it(r.mcs) {
            chosen_count += 1;
            for p in &r.points {
                if !(exclude && p.boundary) {
                    *seen.entry(p.id).or_default() += 1;
                }
            }
        }
        Ok(())
    })?;
    let mut ids: Vec<u32> = seen
        .into_iter()
        .filter(|&(_, n)| n == chosen_count)
        .map(|(id, _)| id)
        .collect();
    ids.sort_unstable();
    let index: HashMap<u32, usize> = ids.iter().enumerate().map(|(i, &id)| (id, i)).collect();
    let n = ids.len();
    // Pass 2: displacements from the first chosen measurement, less the drift.
    let mut origin: Vec<(f64, f64)> = vec![(0.0, 0.0); n];
    // Per bubble: Σ t·s, Σ s with s its squared displacement, for the least-squares slope.
    let (mut sum_ts, mut sum_s) = (vec![0.0; n], vec![0.0; n]);
    let mut curve = Vec::new();
    let mut d = vec![(0.0, 0.0); n];
    let mut first = true;
    for_each_record(root, |r| {
        if !use_it(r.mcs) || n == 0 {
            return Ok(());
        }
        let mut mean = (0.0, 0.0);
        for p in &r.points {
            if let Some(&i) = index.get(&p.id) {
                let pos = (p.x - p.affine_x, p.y);
                if first {
                    origin[i] = pos;
                }
                d[i] = (pos.0 - origin[i].0, pos.1 - origin[i].1);
                mean.0 += d[i].0;
                mean.1 += d[i].1;
            }
        }
        first = false;
        mean = (mean.0 / n as f64, mean.1 / n as f64);
        let (mut sx, mut sy) = (0.0, 0.0);
        let t = r.mcs as f64;
        for i in 0..n {
            let (dx, dy) = (d[i].0 - mean.0, d[i].1 - mean.1);
            sx += dx * dx;
            sy += dy * dy;
            let s = dx * dx + dy * dy;
            sum_ts[i] += t * s;
            sum_s[i] += s;
        }
        curve.push(MsdPoint {
            mcs: r.mcs,
            msd: (sx + sy) / n as f64,
            msd_x: sx / n as f64,
            msd_y: sy / n as f64,
            bubbles: n,
        });
        Ok(())
    })?;
    write_atomic(&root.join("msd.csv"), &csv_bytes(&curve)?)?;
    let t: Vec<f64> = curve.iter().map(|p| p.mcs as f64).collect();
    let m = t.len() as f64;
    let mean_t = t.iter().sum::<f64>() / m.max(1.0);
    let stt: f64 = t.iter().map(|t| (t - mean_t).powi(2)).sum();
    // D_i = slope_i / 4, slope_i = (Σ t s − t̄ Σ s) / Σ (t − t̄)².
    let per_bubble: Vec<f64> = (0..n)
        .map(|i| (sum_ts[i] - mean_t * sum_s[i]) / stt / 4.0)
        .collect();
    let fit = crate::fit::linear_fit(&t, &curve.iter().map(|p| p.msd).collect::<Vec<_>>());
    let ok = n >= 2 && curve.len() >= 3 && stt > 0.0;
    let mean_d = per_bubble.iter().sum::<f64>() / n.max(1) as f64;
    let sd = (per_bubble.iter().map(|v| (v - mean_d).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64)
        .sqrt();
    Ok(Some(BubbleDiffusion {
        bubbles: n,
        points: curve.len(),
        from_mcs: curve.first().map_or(0, |p| p.mcs),
        to_mcs: curve.last().map_or(0, |p| p.mcs),
        measurements: which,
        exclude_boundary: exclude,
        diffusion: ok.then_some(mean_d),
        diffusion_stderr: ok.then(|| sd / (n as f64).sqrt()),
        r2: fit.filter(|_| ok).map(|f| f.r2),
        intercept: fit.filter(|_| ok).map(|f| f.intercept),
        exponent: late_exponent(&curve),
        msd_final: curve.last().map_or(0.0, |p| p.msd),
    }))
}

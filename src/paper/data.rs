//! The measured data of the paper's runs, grouped by grid point, and averages over replicates.

use std::path::Path;

use super::plan::Point;
use crate::config::Config;
use crate::error::Result;
use crate::experiment::output::{read_rows, read_summary};
use crate::experiment::Summary;
use crate::sweep::exec::run_dir;
use crate::sweep::{GroupStats, RunSpec};

/// One run: its summary and its half-cycle series (lattice at zero shear).
#[derive(Debug, Clone)]
pub struct RunData {
    pub summary: Summary,
    /// (MCS, e, cavity x, cavity y) every half cycle, from MCS 0.
    pub half: Vec<(f64, f64, f64, f64)>,
    /// (MCS, t1) after every sub-step.
    pub t1: Vec<(f64, f64)>,
    /// Seconds the run's dynamics took (`meta.json`), summed over its sessions.
    pub wall_seconds: f64,
}

/// The replicates of one grid point.
#[derive(Debug, Clone)]
pub struct Group {
    pub point: Point,
    /// The complete runs whose cavity survived: only these enter fits, means and figures.
    pub runs: Vec<RunData>,
    /// Complete runs whose cavity vanished (the bubbles absorbed it), counted apart.
    pub vanished: usize,
}

fn load_run(dir: &Path, config: &Config) -> Result<RunData> {
    let rows = read_rows(dir)?;
    let per = config.protocol.hot_mcs + config.protocol.cold_mcs;
    let ends: Vec<_> = rows.iter().filter(|r| r.mcs == r.substep * per).collect();
    let wall_seconds = std::fs::read(dir.join("meta.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .and_then(|v| v["wall_seconds"].as_f64())
        .unwrap_or(f64::NAN);
    Ok(RunData {
        wall_seconds,
        summary: read_summary(dir)?,
        half: ends
            .iter()
            .filter(|r| r.substep % 2 == 0)
            .map(|r| (r.mcs as f64, r.eccentricity, r.cavity_x, r.cavity_y))
            .collect(),
        t1: ends
            .iter()
            .filter(|r| r.substep > 0)
            .map(|r| (r.mcs as f64, r.t1 as f64))
            .collect(),
    })
}

/// Loads the complete runs of every point; a run whose cavity vanished is counted, not kept.
pub fn load(points: &[Point], runs: &[RunSpec], root: &Path) -> Result<Vec<Group>> {
    let mut groups = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let mut data = Vec::new();
        let mut vanished = 0;
        for r in runs.iter().filter(|r| r.point == i) {
            let dir = run_dir(root, r);
            if crate::experiment::output::is_complete(&dir) {
                let run = load_run(&dir, &r.config)?;
                if run.summary.cavity_area_initial > 0 && run.summary.cavity_area_final == 0 {
                    vanished += 1;
                } else {
                    data.push(run);
                }
            }
        }
        groups.push(Group {
            point: *p,
            runs: data,
            vanished,
        });
    }
    Ok(groups)
}

/// Mean ± standard error over runs of a per-run series sampled at the same times.
pub fn mean_series(
    runs: &[RunData],
    f: impl Fn(&RunData) -> Vec<(f64, f64)>,
) -> Vec<(f64, f64, f64)> {
    let series: Vec<Vec<(f64, f64)>> = runs.iter().map(f).collect();
    let n = series.iter().map(Vec::len).min().unwrap_or(0);
    (0..n)
        .filter_map(|i| {
            let g = GroupStats::of(series.iter().map(|s| s[i].1))?;
            Some((series[0][i].0, g.mean, if g.n > 1 { g.stderr } else { 0.0 }))
        })
        .collect()
}

/// ln e against MCS.
pub fn log_e(r: &RunData) -> Vec<(f64, f64)> {
    r.half
        .iter()
        .map(|&(t, e, _, _)| (t, if e > 0.0 { e.ln() } else { f64::NAN }))
        .collect()
}

/// (R_CM − R₀)² against MCS.
pub fn msd(r: &RunData) -> Vec<(f64, f64)> {
    let Some(&(_, _, x0, y0)) = r.half.first() else {
        return Vec::new();
    };
    r.half
        .iter()
        .map(|&(t, _, x, y)| (t, (x - x0).powi(2) + (y - y0).powi(2)))
        .collect()
}

/// T1 count per sub-step, summed over each cycle (4 sub-steps) to tame the noise.
pub fn t1_per_cycle(r: &RunData) -> Vec<(f64, f64)> {
    r.t1.chunks(4)
        .filter(|c| c.len() == 4)
        .map(|c| (c[3].0, c.iter().map(|p| p.1).sum()))
        .collect()
}

/// Mean ± SE over a group's runs of a summary quantity (runs without it left out).
pub fn stat(g: &Group, f: impl Fn(&Summary) -> Option<f64>) -> Option<GroupStats> {
    GroupStats::of(g.runs.iter().filter_map(|r| f(&r.summary)))
}

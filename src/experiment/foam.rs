//! `foam.csv`: the foam's statistics at every snapshot, from the snapshot lattices themselves
//! (so a resumed run writes the same file as one never stopped): bubble count, area moments,
//! the side distribution of the bulk bubbles, Aboav–Weaire, and von Neumann's law between each
//! snapshot and the one before.

use std::path::Path;

use serde::Serialize;

use crate::cells::{kind, Cells};
use crate::config::Config;
use crate::error::{FrothError, Result};
use crate::io::cell_types;
use crate::io::npy::{read_labels, Labels};
use crate::io::{csv_bytes, write_atomic};
use crate::lattice::Grid;
use crate::measure::topology::{
    aboav_weaire, late_growth, side_stats, topology, von_neumann_fit, von_neumann_points, Growth,
    Topology, VonNeumann,
};

/// Bubbles smaller than this (in sites) at either snapshot stay out of the von Neumann fit:
/// their rate is set by the lattice more than by their sides.
pub const VON_NEUMANN_MIN_AREA: f64 = 10.0;

/// Why the growth laws of a coarsening foam (von Neumann's dA/dt = k (n − n₀), and N, ⟨A⟩ ∝ tᵅ)
/// mean nothing for the run of `config`, if they don't: an area constraint (λ > 0) holds every
/// bubble at its target area, so areas change only by fluctuations about it and a fit measures
/// noise. `foam.csv` and the summary keep the numbers; figures draw no fit and say this instead.
pub fn no_growth_law(config: &Config) -> Option<String> {
    let lambda = config.model.lambda_bubble;
    (lambda > 0.0).then(|| format!("areas held by λ = {lambda}: no growth law"))
}

/// One row of `foam.csv`. Topological columns are over the bulk bubbles (not touching a wall
/// or the cavity/medium); empty where undefined.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FoamRow {
    pub mcs: u64,
    /// Live bubbles, and those in the bulk.
    pub bubbles: usize,
    pub bulk_bubbles: usize,
    /// ⟨A⟩ and ⟨A²⟩/⟨A⟩² over every live bubble.
    pub mean_area: Option<f64>,
    pub area_moment_ratio: Option<f64>,
    pub mean_sides: Option<f64>,
    pub mu2: Option<f64>,
    pub p3: f64,
    pub p4: f64,
    pub p5: f64,
    pub p6: f64,
    pub p7: f64,
    pub p8: f64,
    pub p9: f64,
    /// p(n) for n < 3 or n > 9.
    pub p_other: f64,
    /// n·m(n) = slope·n + intercept.
    pub aboav_slope: Option<f64>,
    pub aboav_intercept: Option<f64>,
    /// dA/dt = k (n − n₀) from the previous snapshot to this one.
    pub von_neumann_k: Option<f64>,
    pub von_neumann_k_stderr: Option<f64>,
    pub von_neumann_n0: Option<f64>,
    pub von_neumann_n0_stderr: Option<f64>,
    pub von_neumann_bubbles: usize,
}

/// The bulk bubbles of `t` as (id, area, sides): von Neumann's "before".
pub fn bulk_bubbles(t: &Topology) -> Vec<(u32, f64, u32)> {
    t.bulk()
        .iter()
        .map(|&i| (i, t.area[i as usize] as f64, t.sides(i)))
        .collect()
}

/// The area of cell `id` in `t` (0 when it has none).
pub fn area_of(t: &Topology, id: u32) -> f64 {
    t.area.get(id as usize).map_or(0.0, |&a| a as f64)
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The bubble topology of one snapshot. `cell_types` (a typed run's `cell_types.npy`, by id)
/// tells the cells of frozen types — obstacles — from bubbles: they are no bubbles, and a
/// bubble touching one is a boundary bubble, as one touching the medium is. Without it every
/// cell but the medium is a bubble.
pub fn topology_of(
    config: &Config,
    labels: &Labels,
    cell_types: Option<&[u8]>,
) -> Result<(Grid, Cells, Topology)> {
    let mut sim = crate::init::assemble(config, labels, None, 0)?;
    if let Some(types) = cell_types {
        let frozen = config.cell_types().frozen;
        for id in sim.cells.cell_ids().collect::<Vec<_>>() {
            let t = types.get(id as usize).copied().unwrap_or(0);
            if frozen & (1 << t) != 0 {
                sim.cells.set_kind(id, kind::MEDIUM);
            }
        }
    }
    let t = topology(&sim.grid, &sim.cells);
    Ok((sim.grid, sim.cells, t))
}

/// The rows for snapshots (MCS, lattice) in increasing MCS.
pub fn foam_rows(
    config: &Config,
    snapshots: &[(u64, Labels)],
    cell_types: Option<&[u8]>,
) -> Result<Vec<FoamRow>> {
    Ok(foam_analysis(config, snapshots, cell_types)?.0)
}

/// The foam's statistics over a whole run, for `summary.json`: first and last counts and
/// moments, the growth exponents of N and ⟨A⟩ over the late window, and von Neumann's law
/// fitted once to the (n, dA/dt) of every pair of consecutive snapshots together.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct FoamSummary {
    pub snapshots: usize,
    pub bubbles_initial: usize,
    pub bubbles_final: usize,
    pub mean_area_final: Option<f64>,
    pub area_moment_ratio_final: Option<f64>,
    pub mean_sides_final: Option<f64>,
    pub mu2_final: Option<f64>,
    /// N ∝ t^α and ⟨A⟩ ∝ t^α over t ≥ √(t₁·t_last) (MCS), with at least three snapshots there.
    pub growth_bubbles: Option<Growth>,
    pub growth_mean_area: Option<Growth>,
    pub von_neumann_k: Option<f64>,
    pub von_neumann_k_stderr: Option<f64>,
    pub von_neumann_n0: Option<f64>,
    pub von_neumann_n0_stderr: Option<f64>,
    /// Bubble-intervals fitted, and those left out (vanished, or under
    /// [`VON_NEUMANN_MIN_AREA`] sites at either end).
    pub von_neumann_points: usize,
    pub von_neumann_excluded: usize,
}

impl FoamSummary {
    /// The summary of `rows` (as [`foam_rows`] makes them) and the pooled von Neumann fit.
    fn of(rows: &[FoamRow], pooled: Option<VonNeumann>, excluded: usize) -> Option<Self> {
        let (first, last) = (rows.first()?, rows.last()?);
        let t = |r: &FoamRow| r.mcs as f64;
        let n: Vec<(f64, f64)> = rows.iter().map(|r| (t(r), r.bubbles as f64)).collect();
        let a: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| Some((t(r), r.mean_area?)))
            .collect();
        Some(Self {
            snapshots: rows.len(),
            bubbles_initial: first.bubbles,
            bubbles_final: last.bubbles,
            mean_area_final: last.mean_area,
            area_moment_ratio_final: last.area_moment_ratio,
            mean_sides_final: last.mean_sides,
            mu2_final: last.mu2,
            growth_bubbles: late_growth(&n),
            growth_mean_area: late_growth(&a),
            von_neumann_k: pooled.map(|v| v.k),
            von_neumann_k_stderr: pooled.and_then(|v| finite(v.k_stderr)),
            von_neumann_n0: pooled.and_then(|v| finite(v.n0)),
            von_neumann_n0_stderr: pooled.and_then(|v| finite(v.n0_stderr)),
            von_neumann_points: pooled.map_or(0, |v| v.bubbles),
            von_neumann_excluded: excluded,
        })
    }
}

/// [`foam_rows`] and the [`FoamSummary`] of the same snapshots.
pub fn foam_analysis(
    config: &Config,
    snapshots: &[(u64, Labels)],
    cell_types: Option<&[u8]>,
) -> Result<(Vec<FoamRow>, Option<FoamSummary>)> {
    analyse(
        config,
        snapshots.iter().map(|(mcs, l)| Ok((*mcs, l))),
        cell_types,
    )
}

/// [`foam_analysis`] over snapshots given one at a time in increasing MCS, so that only one
/// lattice (and the previous one's topology) is held: a 4096² run's snapshots are 64 MiB each.
fn analyse<L: std::borrow::Borrow<Labels>>(
    config: &Config,
    snapshots: impl Iterator<Item = Result<(u64, L)>>,
    cell_types: Option<&[u8]>,
) -> Result<(Vec<FoamRow>, Option<FoamSummary>)> {
    let mut rows = Vec::new();
    let mut previous: Option<(u64, Topology)> = None;
    let mut pooled = Vec::new();
    let mut excluded = 0;
    for snapshot in snapshots {
        let (mcs, labels) = snapshot?;
        let (_, cells, t) = topology_of(config, labels.borrow(), cell_types)?;
        let live: Vec<f64> = t
            .area
            .iter()
            .enumerate()
            .filter(|&(id, &a)| a > 0 && kind::is_cell(cells.kind(id as u32)))
            .map(|(_, &a)| a as f64)
            .collect();
        let bulk = t.bulk();
        let sides: Vec<u32> = bulk.iter().map(|&i| t.sides(i)).collect();
        let stats = side_stats(&sides);
        let p = |n: u32| {
            stats
                .as_ref()
                .and_then(|s| s.p.iter().find(|e| e.0 == n))
                .map_or(0.0, |e| e.1)
        };
        let (_, aw) = aboav_weaire(&t);
        let vn = previous.as_ref().and_then(|(m0, t0)| {
            let after = |id: u32| area_of(&t, id);
            let (points, left_out) = von_neumann_points(
                &bulk_bubbles(t0),
                &after,
                (mcs - *m0) as f64,
                VON_NEUMANN_MIN_AREA,
            );
            pooled.extend_from_slice(&points);
            excluded += left_out;
            von_neumann_fit(&points, left_out)
        });
        let n = live.len() as f64;
        let mean = live.iter().sum::<f64>() / n;
        let second = live.iter().map(|a| a * a).sum::<f64>() / n;
        rows.push(FoamRow {
            mcs,
            bubbles: live.len(),
            bulk_bubbles: bulk.len(),
            mean_area: finite(mean),
            area_moment_ratio: finite(second / (mean * mean)),
            mean_sides: stats.as_ref().map(|s| s.mean),
            mu2: stats.as_ref().map(|s| s.mu2),
            p3: p(3),
            p4: p(4),
            p5: p(5),
            p6: p(6),
            p7: p(7),
            p8: p(8),
            p9: p(9),
            p_other: stats.as_ref().map_or(0.0, |s| {
                s.p.iter()
                    .filter(|e| !(3..=9).contains(&e.0))
                    .map(|e| e.1)
                    .sum()
            }),
            aboav_slope: aw.map(|f| f.slope),
            aboav_intercept: aw.map(|f| f.intercept),
            von_neumann_k: vn.map(|v| v.k),
            von_neumann_k_stderr: vn.and_then(|v| finite(v.k_stderr)),
            von_neumann_n0: vn.and_then(|v| finite(v.n0)),
            von_neumann_n0_stderr: vn.and_then(|v| finite(v.n0_stderr)),
            von_neumann_bubbles: vn.map_or(0, |v| v.bubbles),
        });
        previous = Some((mcs, t));
    }
    let summary = FoamSummary::of(&rows, von_neumann_fit(&pooled, excluded), excluded);
    Ok((rows, summary))
}

/// The snapshot lattices of the run directory `root` (`snapshots/lattice_<mcs>.npy`), in
/// increasing MCS.
pub fn snapshot_lattices(root: &Path) -> Result<Vec<(u64, Labels)>> {
    snapshot_files(root)?
        .into_iter()
        .map(|(mcs, p)| Ok((mcs, read_labels(&p)?)))
        .collect()
}

/// The MCS of the snapshot lattices of `root`, in increasing order (the files not read).
pub fn snapshot_times(root: &Path) -> Result<Vec<u64>> {
    Ok(snapshot_files(root)?
        .into_iter()
        .map(|(mcs, _)| mcs)
        .collect())
}

/// The snapshot lattice files of `root`, as (MCS, path) in increasing MCS.
fn snapshot_files(root: &Path) -> Result<Vec<(u64, std::path::PathBuf)>> {
    let dir = root.join("snapshots");
    let entries = std::fs::read_dir(&dir)
        .map_err(|e| FrothError::io(format!("cannot list {}", dir.display()), e))?;
    let mut found: Vec<(u64, std::path::PathBuf)> = entries
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let mcs = name
                .strip_prefix("lattice_")?
                .strip_suffix(".npy")?
                .parse::<u64>()
                .ok()?;
            Some((mcs, e.path()))
        })
        .collect();
    found.sort();
    Ok(found)
}

/// Writes `foam.csv` in the run directory `root` from its `snapshots/lattice_<mcs>.npy`;
/// returns the run's [`FoamSummary`] (`None` without snapshots).
pub fn write(root: &Path, config: &Config) -> Result<Option<FoamSummary>> {
    let lattices = snapshot_files(root)?
        .into_iter()
        .map(|(mcs, p)| Ok((mcs, read_labels(&p)?)));
    let types_file = root.join(cell_types::FILE_NAME);
    let types = if config.types.cells.is_empty() || !types_file.is_file() {
        None
    } else {
        Some(cell_types::read_cell_types(
            &types_file,
            config.types.cells.len(),
        )?)
    };
    let (rows, summary) = analyse(config, lattices, types.as_deref())?;
    write_atomic(&root.join("foam.csv"), &csv_bytes(&rows)?)?;
    Ok(summary)
}

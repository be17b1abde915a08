//! `sweep.csv` (one row per complete run) and `groups.csv` (mean ± standard error over the
//! replicates of each grid point), from the run directories; and the merge of shards' output
//! directories into one.

use std::path::Path;

use super::exec::run_dir;
use super::RunSpec;
use crate::error::{FrothError, Result};
use crate::experiment::output::{is_complete, read_summary, read_summary_as};
use crate::experiment::solid::Summary3;
use crate::experiment::Summary;
use crate::io::{csv_number, csv_records, write_atomic};

/// A complete run's headline numbers.
#[derive(Debug, Clone)]
pub struct RunRecord {
    pub run: RunSpec,
    pub summary: RunSummary,
}

/// A run's `summary.json`: a 2D run's, or a 3D run's (`foam.depth > 0`).
#[derive(Debug, Clone)]
pub enum RunSummary {
    Plane(Box<Summary>),
    Solid(Box<Summary3>),
}

/// The per-run quantities of a sweep of 3D runs (their `summary.json` has no relaxation fit).
pub const SOLID_QUANTITIES: [&str; 9] = [
    "bubbles_final",
    "volume_mean_final",
    "faces_mean_final",
    "faces_m2_final",
    "energy_final",
    "strain_final",
    "volume_growth",
    "cavity_anisotropy_initial",
    "cavity_anisotropy_final",
];

/// The values of [`SOLID_QUANTITIES`] for one 3D run; `volume_growth` is ⟨V⟩ final / initial.
pub fn solid_quantities(s: &Summary3) -> [Option<f64>; 9] {
    let finite = |x: f64| x.is_finite().then_some(x);
    [
        Some(s.bubbles_final as f64),
        finite(s.volume_mean_final),
        finite(s.faces_mean_final),
        finite(s.faces_m2_final),
        finite(s.energy_final),
        finite(s.strain_final),
        finite(s.volume_mean_final / s.volume_mean_initial),
        s.cavity_anisotropy.map(|a| a[0]),
        s.cavity_anisotropy.map(|a| a[1]),
    ]
}

/// The per-run quantities that `sweep.csv` and `groups.csv` report, in column order.
pub const QUANTITIES: [&str; 24] = [
    "tau_mcs",
    "tau_stderr_mcs",
    "tau_cycles",
    "r2",
    "rate_half_per_mcs",
    "tau_half_mcs",
    "tau_integer_mcs",
    "tau_integer_stderr_mcs",
    "rate_integer_per_mcs",
    "r2_integer",
    "log_e_drop",
    "msd_slope",
    "msd_slope_stderr",
    "msd_max",
    "t1_per_substep",
    "eccentricity_initial",
    "eccentricity_final",
    "bubbles_fragmented_final",
    "mean_bubble_area_final",
    "bubble_d",
    "bubble_d_se",
    "bubble_msd_exponent",
    "yield_strain",
    "plateau_stress",
];

/// The values of [`QUANTITIES`] for one run.
pub fn quantities(s: &Summary) -> [Option<f64>; 24] {
    let a = &s.analysis;
    let i = &a.relaxation_integer_cycle;
    let h = &a.relaxation_half_cycle;
    let msd = a.msd.as_ref();
    [
        a.tau_mcs,
        a.tau_stderr_mcs,
        a.tau_cycles,
        a.r2,
        h.rate_per_mcs,
        h.tau_mcs,
        i.tau_mcs,
        i.tau_stderr_mcs,
        i.rate_per_mcs,
        i.r2,
        a.log_e_drop,
        msd.map(|m| m.slope),
        msd.map(|m| m.slope_stderr),
        msd.map(|m| m.max_squared_displacement),
        Some(a.t1_per_substep),
        Some(s.eccentricity_initial),
        Some(s.eccentricity_final),
        Some(s.bubbles_fragmented_final as f64),
        Some(a.mean_bubble_area_final),
        s.bubble_diffusion.as_ref().and_then(|d| d.diffusion),
        s.bubble_diffusion.as_ref().and_then(|d| d.diffusion_stderr),
        s.bubble_diffusion.as_ref().and_then(|d| d.exponent),
        s.rheology.as_ref().and_then(|r| r.yield_strain),
        s.rheology.as_ref().and_then(|r| r.plateau_stress),
    ]
}

/// The quantities added after [`QUANTITIES`] when the sweep's runs declare cell types
/// (`summary.json`'s `types`): the aggregate's relaxation fit and its final shape. A sweep
/// without types has none of these columns, and its tables are those of froth before them.
pub const TYPE_QUANTITIES: [&str; 5] = [
    "aggregate_tau_mcs",
    "aggregate_tau_stderr_mcs",
    "aggregate_r2",
    "aggregate_eccentricity_final",
    "aggregate_pieces_final",
];

/// The values of [`TYPE_QUANTITIES`] for one run (all `None` without types).
pub fn type_quantities(s: &Summary) -> [Option<f64>; 5] {
    let get = |name: &str| s.types.as_ref().and_then(|t| t.get(name));
    [
        get("aggregate_relaxation.tau_mcs"),
        get("aggregate_relaxation.tau_stderr_mcs"),
        get("aggregate_relaxation.r2"),
        get("aggregate.eccentricity"),
        get("aggregate.pieces"),
    ]
}

/// What kind of runs a sweep holds, which sets the quantities it reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SweepKind {
    Plane {
        typed: bool,
    },
    /// 3D runs (a grid that mixes 2D and 3D runs reports the 3D quantities, blank for 2D runs).
    Solid,
}

impl SweepKind {
    fn of(runs: &[RunSpec]) -> Self {
        if runs.iter().any(|r| r.config.is_3d()) {
            SweepKind::Solid
        } else {
            SweepKind::Plane {
                typed: runs.iter().any(|r| !r.config.types.cells.is_empty()),
            }
        }
    }
}

/// The names and values of the quantities a sweep reports: [`QUANTITIES`], then, in a typed
/// sweep, [`TYPE_QUANTITIES`]; [`SOLID_QUANTITIES`] for 3D runs.
fn reported(kind: SweepKind) -> Vec<&'static str> {
    match kind {
        SweepKind::Solid => SOLID_QUANTITIES.to_vec(),
        SweepKind::Plane { typed } => {
            let mut names = QUANTITIES.to_vec();
            if typed {
                names.extend(TYPE_QUANTITIES);
            }
            names
        }
    }
}

fn reported_values(s: &RunSummary, kind: SweepKind) -> Vec<Option<f64>> {
    match (s, kind) {
        (RunSummary::Solid(s), SweepKind::Solid) => solid_quantities(s).to_vec(),
        (RunSummary::Plane(s), SweepKind::Plane { typed }) => {
            let mut values = quantities(s).to_vec();
            if typed {
                values.extend(type_quantities(s));
            }
            values
        }
        (_, kind) => vec![None; reported(kind).len()],
    }
}

/// Mean and standard error of the mean of the finite values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupStats {
    pub n: usize,
    pub mean: f64,
    pub stderr: f64,
}

impl GroupStats {
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Self> {
        let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return None;
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let stderr = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64 / n as f64).sqrt()
        } else {
            f64::NAN
        };
        Some(Self { n, mean, stderr })
    }
}

/// Reads every complete run of `runs` under `out`; the others are left out.
pub fn collect(runs: &[RunSpec], out: &Path) -> Result<Vec<RunRecord>> {
    let mut records = Vec::new();
    for run in runs {
        let dir = run_dir(out, run);
        if is_complete(&dir) {
            let summary = if run.config.is_3d() {
                RunSummary::Solid(Box::new(read_summary_as(&dir)?))
            } else {
                RunSummary::Plane(Box::new(read_summary(&dir)?))
            };
            records.push(RunRecord {
                run: run.clone(),
                summary,
            });
        }
    }
    Ok(records)
}

/// `sweep.json`: how many runs the sweep has, how many are complete, which are missing.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Completeness {
    pub runs_total: usize,
    pub runs_complete: usize,
    /// Names of the runs not complete, in sweep order.
    pub runs_missing: Vec<String>,
}

impl Completeness {
    pub fn of(runs: &[RunSpec], records: &[RunRecord]) -> Self {
        let done: std::collections::HashSet<&str> =
            records.iter().map(|r| r.run.name.as_str()).collect();
        Self {
            runs_total: runs.len(),
            runs_complete: records.len(),
            runs_missing: runs
                .iter()
                .filter(|r| !done.contains(r.name.as_str()))
                .map(|r| r.name.clone())
                .collect(),
        }
    }
}

/// Name of the lock that makes each aggregation (read every run, write the tables) one step.
const AGGREGATE_LOCK: &str = ".aggregate.lock";

/// Writes `sweep.csv`, `groups.csv` and `sweep.json` into `out` from the complete runs there
/// (runs not complete yet are missing from the tables and named in `sweep.json`); returns
/// what `sweep.json` says. Processes aggregating the same directory at once (the shards of an array
/// job) take turns, reading the runs only once their turn has come: whichever writes last has
/// seen every run complete by then, so the last shard to finish leaves the complete tables.
pub fn aggregate(runs: &[RunSpec], keys: &[String], out: &Path) -> Result<Completeness> {
    let lock_path = out.join(AGGREGATE_LOCK);
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .and_then(|f| f.lock().map(|()| f))
        .map_err(|e| FrothError::io(format!("cannot lock {}", lock_path.display()), e))?;
    let records = collect(runs, out)?;
    let kind = SweepKind::of(runs);
    let names = reported(kind);
    let mut header: Vec<String> = ["run", "point", "replicate", "seed"]
        .map(String::from)
        .to_vec();
    header.extend(keys.iter().cloned());
    header.extend(names.iter().map(|s| s.to_string()));
    let mut rows = Vec::new();
    for r in &records {
        let mut row = vec![
            r.run.name.clone(),
            r.run.point.to_string(),
            r.run.replicate.to_string(),
            r.run.config.seed.to_string(),
        ];
        row.extend(param_values(&r.run, keys));
        row.extend(
            reported_values(&r.summary, kind)
                .into_iter()
                .map(csv_number),
        );
        rows.push(row);
    }
    write_atomic(&out.join("sweep.csv"), &csv_records(&header, &rows)?)?;

    let mut gheader: Vec<String> = vec!["point".into()];
    gheader.extend(keys.iter().cloned());
    gheader.push("runs_complete".into());
    for n in &names {
        gheader.push(format!("{n}_mean"));
        gheader.push(format!("{n}_se"));
    }
    let mut grows = Vec::new();
    let points = runs.iter().map(|r| r.point).max().map_or(0, |m| m + 1);
    for p in 0..points {
        let Some(first) = runs.iter().find(|r| r.point == p) else {
            continue;
        };
        let members: Vec<&RunRecord> = records.iter().filter(|r| r.run.point == p).collect();
        let mut row = vec![p.to_string()];
        row.extend(param_values(first, keys));
        row.push(members.len().to_string());
        for (k, _) in names.iter().enumerate() {
            let g = GroupStats::of(
                members
                    .iter()
                    .filter_map(|m| reported_values(&m.summary, kind)[k]),
            );
            row.push(csv_number(g.map(|g| g.mean)));
            row.push(csv_number(g.map(|g| g.stderr)));
        }
        grows.push(row);
    }
    write_atomic(&out.join("groups.csv"), &csv_records(&gheader, &grows)?)?;
    let completeness = Completeness::of(runs, &records);
    write_atomic(
        &out.join("sweep.json"),
        &crate::io::json_bytes(&completeness)?,
    )?;
    drop(lock);
    Ok(completeness)
}

fn param_values(run: &RunSpec, keys: &[String]) -> Vec<String> {
    keys.iter()
        .map(|k| {
            run.params
                .iter()
                .find(|(pk, _)| pk == k)
                .map_or_else(String::new, |(_, v)| v.clone())
        })
        .collect()
}

fn copy_dir(from: &Path, to: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), target)?;
        }
    }
    Ok(())
}

/// Copies the complete runs of each shard directory in `shards` that `out` lacks into `out`
/// (a run is copied under a temporary name, then renamed, so `out` never holds half of one).
/// Returns how many runs were copied.
pub fn merge_shards(runs: &[RunSpec], shards: &[&Path], out: &Path) -> Result<usize> {
    super::exec::create_sweep_dir(out)?;
    let mut copied = 0;
    for run in runs {
        let target = run_dir(out, run);
        if is_complete(&target) {
            continue;
        }
        for shard in shards {
            let source = run_dir(shard, run);
            if !is_complete(&source) {
                continue;
            }
            let tmp = out.join("runs").join(format!(".{}.merge", run.name));
            let io = |e| {
                FrothError::io(
                    format!("cannot copy {} into {}", source.display(), out.display()),
                    e,
                )
            };
            if tmp.exists() {
                std::fs::remove_dir_all(&tmp).map_err(io)?;
            }
            copy_dir(&source, &tmp).map_err(io)?;
            if target.exists() {
                std::fs::remove_dir_all(&target).map_err(io)?;
            }
            std::fs::rename(&tmp, &target).map_err(io)?;
            copied += 1;
            break;
        }
    }
    Ok(copied)
}

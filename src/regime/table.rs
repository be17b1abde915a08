//! The regime map's table: one cell per (start, λ, T, angle), its rounding and its bubble
//! health averaged over the seeds, and the CSV that holds it.

use std::path::Path;

use crate::config::{Arrangement, Config, InitSource};
use crate::error::{FrothError, Result};
use crate::experiment::Summary;
use crate::io::{csv_number, csv_records};
use crate::sweep::GroupStats;

/// One point of the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPoint {
    pub start: Arrangement,
    pub lambda: f64,
    pub temperature: f64,
    /// Maximal shear angle in degrees; 0 = no shear.
    pub angle: f64,
}

impl MapPoint {
    /// The point a run config sits at (`None` for a start the map does not know).
    pub fn of(config: &Config) -> Option<Self> {
        let start = match config.foam.init {
            InitSource::Generated(a) => a,
            _ => return None,
        };
        Some(Self {
            start,
            lambda: config.model.lambda_bubble,
            temperature: config.protocol.temperature,
            angle: config.protocol.max_angle_deg,
        })
    }

    /// The same foam and stiffness at another temperature and angle.
    pub fn with(self, temperature: f64, angle: f64) -> Self {
        Self {
            temperature,
            angle,
            ..self
        }
    }
}

/// The name of a start in tables and file names.
pub fn start_name(a: Arrangement) -> &'static str {
    match a {
        Arrangement::Hexagonal => "hexagonal",
        Arrangement::Voronoi => "voronoi",
    }
}

/// What one run contributes to its cell.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    pub log_e_drop: Option<f64>,
    pub r2: Option<f64>,
    pub t1_per_substep: f64,
    pub fragmented: usize,
    /// Mean over bubbles of area / target at the end.
    pub area_mean: f64,
    /// Standard deviation over bubbles of area / target at the end (NaN if unknown).
    pub area_spread: f64,
    pub cavity_vanished: bool,
    /// The run could not start: its initial foam failed the start-up checks (a bubble too far
    /// from its target after healing, at a soft λ).
    pub failed_start: bool,
}

impl RunOutcome {
    /// A run whose foam could not be built.
    pub fn failed_start() -> Self {
        Self {
            log_e_drop: None,
            r2: None,
            t1_per_substep: f64::NAN,
            fragmented: 0,
            area_mean: f64::NAN,
            area_spread: f64::NAN,
            cavity_vanished: false,
            failed_start: true,
        }
    }

    /// From a run's summary and, where known, the spread of its final bubble areas.
    pub fn new(s: &Summary, target: f64, area_spread: f64) -> Self {
        let vanished = s.cavity_area_initial > 0 && s.cavity_area_final == 0;
        Self {
            // A cavity that vanished has no eccentricity to fit: it enters no mean.
            log_e_drop: s.analysis.log_e_drop.filter(|_| !vanished),
            r2: s.analysis.r2.filter(|_| !vanished),
            t1_per_substep: s.analysis.t1_per_substep,
            fragmented: s.bubbles_fragmented_final,
            area_mean: s.analysis.mean_bubble_area_final / target,
            area_spread,
            cavity_vanished: vanished,
            failed_start: false,
        }
    }
}

/// A cell of the map: the replicates of one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub point: MapPoint,
    pub runs: usize,
    /// ln e drop after the transient, over the runs whose cavity survived.
    pub drop: Option<GroupStats>,
    pub r2: Option<GroupStats>,
    pub t1: Option<GroupStats>,
    /// Runs that ended with at least one fragmented bubble, and the most fragments in one.
    pub fragmented_runs: usize,
    pub fragmented_max: usize,
    /// Mean bubble area / target, over runs.
    pub area_mean: Option<GroupStats>,
    /// Spread (SD over bubbles) of area / target, averaged over runs.
    pub area_spread: Option<GroupStats>,
    pub vanished: usize,
    /// Runs that could not start.
    pub failed_runs: usize,
}

impl Cell {
    pub fn of(point: MapPoint, runs: &[RunOutcome]) -> Self {
        Self {
            point,
            runs: runs.len(),
            drop: GroupStats::of(runs.iter().filter_map(|r| r.log_e_drop)),
            r2: GroupStats::of(runs.iter().filter_map(|r| r.r2)),
            t1: GroupStats::of(runs.iter().map(|r| r.t1_per_substep)),
            fragmented_runs: runs.iter().filter(|r| r.fragmented > 0).count(),
            fragmented_max: runs.iter().map(|r| r.fragmented).max().unwrap_or(0),
            area_mean: GroupStats::of(runs.iter().map(|r| r.area_mean)),
            area_spread: GroupStats::of(runs.iter().map(|r| r.area_spread)),
            vanished: runs.iter().filter(|r| r.cavity_vanished).count(),
            failed_runs: runs.iter().filter(|r| r.failed_start).count(),
        }
    }
}

/// Groups run outcomes by point (in order of first appearance) into cells.
pub fn cells(outcomes: &[(MapPoint, RunOutcome)]) -> Vec<Cell> {
    let mut points: Vec<MapPoint> = Vec::new();
    for (p, _) in outcomes {
        if !points.contains(p) {
            points.push(*p);
        }
    }
    points
        .into_iter()
        .map(|p| {
            let runs: Vec<RunOutcome> = outcomes
                .iter()
                .filter(|(q, _)| *q == p)
                .map(|(_, r)| r.clone())
                .collect();
            Cell::of(p, &runs)
        })
        .collect()
}

/// The cell at `p`, if any run reached it.
pub fn find(cells: &[Cell], p: MapPoint) -> Option<&Cell> {
    cells.iter().find(|c| c.point == p)
}

/// Standard deviation over bubbles of area / target in a `cells_<mcs>.csv` (type 1 rows).
pub fn area_spread_of_cells_csv(path: &Path, target: f64) -> Result<f64> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| FrothError::Input {
        path: path.to_path_buf(),
        message: format!("cannot read: {e}"),
    })?;
    let headers = reader
        .headers()
        .map_err(|e| FrothError::Input {
            path: path.to_path_buf(),
            message: format!("cannot read the header: {e}"),
        })?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let (Some(kind), Some(area)) = (col("type"), col("area")) else {
        return Err(FrothError::Input {
            path: path.to_path_buf(),
            message: "no `type` and `area` columns".into(),
        });
    };
    let mut ratios = Vec::new();
    for rec in reader.records() {
        let rec = rec.map_err(|e| FrothError::Input {
            path: path.to_path_buf(),
            message: format!("bad row: {e}"),
        })?;
        if rec.get(kind) == Some("1") {
            let a: f64 = rec
                .get(area)
                .and_then(|s| s.parse().ok())
                .unwrap_or(f64::NAN);
            ratios.push(a / target);
        }
    }
    let n = ratios.len() as f64;
    if n < 2.0 {
        return Ok(f64::NAN);
    }
    let m = ratios.iter().sum::<f64>() / n;
    Ok((ratios.iter().map(|r| (r - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt())
}

/// `map.csv`: one row per cell.
pub fn csv(cells: &[Cell]) -> Result<Vec<u8>> {
    let header = [
        "start",
        "lambda",
        "temperature",
        "angle_deg",
        "runs",
        "runs_with_cavity",
        "log_e_drop_mean",
        "log_e_drop_se",
        "r2_mean",
        "t1_per_substep_mean",
        "fragmented_runs",
        "fragmented_max",
        "area_over_target_mean",
        "area_over_target_spread",
        "cavity_vanished",
        "failed_start",
    ];
    let num = csv_number;
    let rows: Vec<Vec<String>> = cells
        .iter()
        .map(|c| {
            let p = c.point;
            vec![
                start_name(p.start).to_string(),
                format!("{}", p.lambda),
                format!("{}", p.temperature),
                format!("{}", p.angle),
                c.runs.to_string(),
                c.drop.map_or(0, |g| g.n).to_string(),
                num(c.drop.map(|g| g.mean)),
                num(c.drop.map(|g| g.stderr)),
                num(c.r2.map(|g| g.mean)),
                num(c.t1.map(|g| g.mean)),
                c.fragmented_runs.to_string(),
                c.fragmented_max.to_string(),
                num(c.area_mean.map(|g| g.mean)),
                num(c.area_spread.map(|g| g.mean)),
                c.vanished.to_string(),
                c.failed_runs.to_string(),
            ]
        })
        .collect();
    csv_records(&header, &rows)
}

/// Reads back a `map.csv` written by [`csv`]: the cells with their means, standard errors and
/// counts (enough for the criterion; per-run values are not kept).
pub fn read_csv(bytes: &[u8], file: &str) -> Result<Vec<Cell>> {
    let bad = |m: String| FrothError::Input {
        path: file.into(),
        message: m,
    };
    let mut r = csv::Reader::from_reader(bytes);
    let headers = r
        .headers()
        .map_err(|e| bad(format!("cannot read the header: {e}")))?
        .clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| bad(format!("no `{name}` column")))
    };
    let names = [
        "start",
        "lambda",
        "temperature",
        "angle_deg",
        "runs",
        "runs_with_cavity",
        "log_e_drop_mean",
        "log_e_drop_se",
        "fragmented_runs",
        "fragmented_max",
        "area_over_target_mean",
        "area_over_target_spread",
        "cavity_vanished",
        "failed_start",
    ];
    let idx: Vec<usize> = names.iter().map(|n| col(n)).collect::<Result<_>>()?;
    let mut cells = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| bad(format!("row {}: {e}", line + 2)))?;
        let get = |k: usize| rec.get(idx[k]).unwrap_or("");
        let f = |k: usize| -> Result<Option<f64>> {
            let s = get(k);
            if s.is_empty() {
                return Ok(None);
            }
            s.parse::<f64>().map(Some).map_err(|_| {
                bad(format!(
                    "row {}: `{}` is not a number: {s}",
                    line + 2,
                    names[k]
                ))
            })
        };
        let u = |k: usize| -> Result<usize> {
            get(k)
                .parse::<usize>()
                .map_err(|_| bad(format!("row {}: `{}` is not a count", line + 2, names[k])))
        };
        let start = match get(0) {
            "hexagonal" => Arrangement::Hexagonal,
            "voronoi" => Arrangement::Voronoi,
            other => return Err(bad(format!("row {}: unknown start `{other}`", line + 2))),
        };
        let need = |v: Option<f64>, k: usize| {
            v.ok_or_else(|| bad(format!("row {}: `{}` is empty", line + 2, names[k])))
        };
        let point = MapPoint {
            start,
            lambda: need(f(1)?, 1)?,
            temperature: need(f(2)?, 2)?,
            angle: need(f(3)?, 3)?,
        };
        let with_cavity = u(5)?;
        let drop = f(6)?.map(|mean| GroupStats {
            n: with_cavity,
            mean,
            stderr: f(7).ok().flatten().unwrap_or(f64::NAN),
        });
        let runs = u(4)?;
        let stat = |v: Option<f64>| {
            v.map(|mean| GroupStats {
                n: runs,
                mean,
                stderr: f64::NAN,
            })
        };
        cells.push(Cell {
            point,
            runs,
            drop,
            r2: None,
            t1: None,
            fragmented_runs: u(8)?,
            fragmented_max: u(9)?,
            area_mean: stat(f(10)?),
            area_spread: stat(f(11)?),
            vanished: u(12)?,
            failed_runs: u(13)?,
        });
    }
    Ok(cells)
}

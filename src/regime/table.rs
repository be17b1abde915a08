//! The regime map's table: one cell per (start, λ, T, angle), its rounding and its bubble
//! health averaged over the seeds, and the CSV that holds it.

use std::path::Path;

use crate::config::{Arrangement, Config, InitSource};
use crate::error::{FrothError, Result};
use crate::experiment::Summary;
use serde::{Deserialize, Serialize};

use crate::io::{csv_bytes, csv_number};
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

/// The name of a start in tables and file names (its name in a config's `foam.init`).
pub fn start_name(a: Arrangement) -> &'static str {
    crate::io::names::variant_name(&a)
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

/// A row of `map.csv`, one per cell; its fields are the columns, written and read by name.
/// Numbers are written as `{}` writes them (a missing or non-finite mean: an empty field).
#[derive(Debug, Serialize, Deserialize)]
struct MapRow {
    start: Arrangement,
    #[serde(serialize_with = "plain")]
    lambda: f64,
    #[serde(serialize_with = "plain")]
    temperature: f64,
    #[serde(serialize_with = "plain")]
    angle_deg: f64,
    runs: usize,
    runs_with_cavity: usize,
    #[serde(serialize_with = "number")]
    log_e_drop_mean: Option<f64>,
    #[serde(serialize_with = "number")]
    log_e_drop_se: Option<f64>,
    #[serde(serialize_with = "number")]
    r2_mean: Option<f64>,
    #[serde(serialize_with = "number")]
    t1_per_substep_mean: Option<f64>,
    fragmented_runs: usize,
    fragmented_max: usize,
    #[serde(serialize_with = "number")]
    area_over_target_mean: Option<f64>,
    #[serde(serialize_with = "number")]
    area_over_target_spread: Option<f64>,
    cavity_vanished: usize,
    failed_start: usize,
}

fn plain<S: serde::Serializer>(v: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.collect_str(v)
}

fn number<S: serde::Serializer>(v: &Option<f64>, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str(&csv_number(*v))
}

impl MapRow {
    fn of(c: &Cell) -> Self {
        let mean = |g: Option<GroupStats>| g.map(|g| g.mean);
        Self {
            start: c.point.start,
            lambda: c.point.lambda,
            temperature: c.point.temperature,
            angle_deg: c.point.angle,
            runs: c.runs,
            runs_with_cavity: c.drop.map_or(0, |g| g.n),
            log_e_drop_mean: mean(c.drop),
            log_e_drop_se: c.drop.map(|g| g.stderr),
            r2_mean: mean(c.r2),
            t1_per_substep_mean: mean(c.t1),
            fragmented_runs: c.fragmented_runs,
            fragmented_max: c.fragmented_max,
            area_over_target_mean: mean(c.area_mean),
            area_over_target_spread: mean(c.area_spread),
            cavity_vanished: c.vanished,
            failed_start: c.failed_runs,
        }
    }

    /// The cell back, with its means, standard errors and counts (the per-run values, and so
    /// R² and T1s, are not kept).
    fn cell(self) -> Cell {
        let stat = |mean: Option<f64>| {
            mean.map(|mean| GroupStats {
                n: self.runs,
                mean,
                stderr: f64::NAN,
            })
        };
        Cell {
            point: MapPoint {
                start: self.start,
                lambda: self.lambda,
                temperature: self.temperature,
                angle: self.angle_deg,
            },
            runs: self.runs,
            drop: self.log_e_drop_mean.map(|mean| GroupStats {
                n: self.runs_with_cavity,
                mean,
                stderr: self.log_e_drop_se.unwrap_or(f64::NAN),
            }),
            r2: None,
            t1: None,
            fragmented_runs: self.fragmented_runs,
            fragmented_max: self.fragmented_max,
            area_mean: stat(self.area_over_target_mean),
            area_spread: stat(self.area_over_target_spread),
            vanished: self.cavity_vanished,
            failed_runs: self.failed_start,
        }
    }
}

/// `map.csv`: one row per cell.
pub fn csv(cells: &[Cell]) -> Result<Vec<u8>> {
    let rows: Vec<MapRow> = cells.iter().map(MapRow::of).collect();
    csv_bytes(&rows)
}

/// Reads back a `map.csv` written by [`csv`], by column name: the cells with their means,
/// standard errors and counts (enough for the criterion; per-run values are not kept).
pub fn read_csv(bytes: &[u8], file: &str) -> Result<Vec<Cell>> {
    csv::Reader::from_reader(bytes)
        .deserialize::<MapRow>()
        .map(|row| {
            row.map(MapRow::cell).map_err(|e| FrothError::Input {
                path: file.into(),
                message: e.to_string(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_csv_is_read_by_column_name() {
        let written = "start,lambda,temperature,angle_deg,runs,runs_with_cavity,log_e_drop_mean,log_e_drop_se,r2_mean,t1_per_substep_mean,fragmented_runs,fragmented_max,area_over_target_mean,area_over_target_spread,cavity_vanished,failed_start\n\
                       voronoi,1,0.5,9,3,2,0.25,0.01,,4.5,1,2,0.98,0.05,1,0\n";
        let cells = read_csv(written.as_bytes(), "map.csv").unwrap();
        assert_eq!(
            csv(&cells).unwrap(),
            written.replace(",4.5,", ",,").as_bytes()
        );
        // The same columns in another order are the same cells.
        let shuffled = "failed_start,cavity_vanished,area_over_target_spread,area_over_target_mean,fragmented_max,fragmented_runs,t1_per_substep_mean,r2_mean,log_e_drop_se,log_e_drop_mean,runs_with_cavity,runs,angle_deg,temperature,lambda,start\n\
                        0,1,0.05,0.98,2,1,4.5,,0.01,0.25,2,3,9,0.5,1,voronoi\n";
        let again = read_csv(shuffled.as_bytes(), "map.csv").unwrap();
        let (a, b) = (&cells[0], &again[0]);
        assert_eq!(a.point, b.point);
        assert_eq!(a.point.start, Arrangement::Voronoi);
        assert_eq!(
            (a.point.lambda, a.point.temperature, a.point.angle),
            (1.0, 0.5, 9.0)
        );
        let drop = b.drop.unwrap();
        assert_eq!((drop.n, drop.mean, drop.stderr), (2, 0.25, 0.01));
        assert_eq!(b.area_mean.unwrap().mean, 0.98);
        assert_eq!(b.area_spread.unwrap().n, 3);
        assert_eq!(
            (
                b.fragmented_runs,
                b.fragmented_max,
                b.vanished,
                b.failed_runs
            ),
            (1, 2, 1, 0)
        );
        // A missing column or an unknown start is refused, naming the file.
        let err = read_csv(b"start,lambda\nvoronoi,1\n", "bad.csv").unwrap_err();
        assert!(err.to_string().starts_with("bad.csv: "), "{err}");
        let square = shuffled.replace("voronoi", "square");
        assert!(read_csv(square.as_bytes(), "bad.csv").is_err());
    }
}

//! `froth calibrate`: the regime map of the study's experiment over (start, T, λ, angle), run
//! coarse to fine (in parallel, resumable like a sweep), the criterion that picks the default
//! (T, λ) from it, heat maps with their CSV, and `regime.md`.
//!
//! `plan` says which runs (stage 1 a sweep file, stage 2 the seeds the choice needs), `table`
//! turns run directories into map cells, `criterion` decides, `figures` and `report` show it;
//! `thresholds` holds the two numbers the criterion shares with `froth paper`'s report.

pub mod criterion;
pub mod figures;
pub mod plan;
pub mod report;
pub mod table;
pub mod thresholds;

use crate::stop::Stop;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::config::Arrangement;
use crate::error::{FrothError, Result};
use crate::experiment::output::{is_complete, read_summary};
use crate::io::write_atomic;
use crate::sweep::{self, exec::run_dir, RunSpec, Shard};

pub use criterion::{Criterion, Decision};
pub use plan::Scale;
pub use table::{Cell, MapPoint, RunOutcome};

/// What to run and where.
#[derive(Debug, Clone)]
pub struct CalibrateOptions {
    pub quick: bool,
    /// The report goes to `out/regime.md`, figures and `regime_map.csv` to `out/figures`.
    pub out: PathBuf,
    /// Run directories (default `out/runs`): `coarse/` for stage 1, `refine/` for stage 2.
    pub runs: Option<PathBuf>,
    pub jobs: usize,
    /// How the report names the command that made it.
    pub command: String,
}

/// What a call did.
#[derive(Debug, Clone)]
pub struct CalibrateOutcome {
    pub files: Vec<PathBuf>,
    pub coarse_runs: usize,
    pub refine_runs: usize,
    pub interrupted: usize,
    pub decision: Option<Decision>,
}

/// The outcome of every complete run of `runs` under `root`, and of the runs named in
/// `failed` (which could not start).
pub fn load(
    runs: &[RunSpec],
    root: &Path,
    failed: &[String],
) -> Result<Vec<(MapPoint, RunOutcome)>> {
    let mut out = Vec::new();
    for r in runs {
        if failed.contains(&r.name) {
            if let Some(p) = MapPoint::of(&r.config) {
                out.push((p, RunOutcome::failed_start()));
            }
            continue;
        }
        let dir = run_dir(root, r);
        if !is_complete(&dir) {
            continue;
        }
        let Some(p) = MapPoint::of(&r.config) else {
            continue;
        };
        let s = read_summary(&dir)?;
        let target = f64::from(r.config.foam.bubble_area);
        let cells_csv = dir.join("snapshots").join(format!("cells_{}.csv", s.mcs));
        let spread = if cells_csv.is_file() {
            table::area_spread_of_cells_csv(&cells_csv, target)?
        } else {
            f64::NAN
        };
        out.push((p, RunOutcome::new(&s, target, spread)));
    }
    Ok(out)
}

/// The cells of the temperatures halfway between map columns on each side of (start, t, λ) at
/// `angle`: shear + temperature, thermal only, and the shared shear-only control.
pub fn midpoints(
    scale: &Scale,
    start: Arrangement,
    t: f64,
    lambda: f64,
    angle: f64,
) -> Vec<MapPoint> {
    let step = scale
        .temperatures
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        / 2.0;
    let max_t = scale.temperatures.iter().copied().fold(0.0, f64::max);
    let mut v = Vec::new();
    for tm in [t - step, t + step] {
        if tm > 0.0 && tm <= max_t {
            let p = MapPoint {
                start,
                lambda,
                temperature: tm,
                angle,
            };
            v.extend([p, p.with(tm, 0.0), p.with(0.0, angle)]);
        }
    }
    v
}

/// The points stage 2 brings to the criterion's seed count, with the runs stage 1 gave each.
pub fn refine_points(scale: &Scale, coarse: &[Cell]) -> Vec<(MapPoint, usize)> {
    let crit = &scale.criterion;
    let mut points: Vec<MapPoint> = Vec::new();
    let mut add = |p: MapPoint| {
        if !points.contains(&p) {
            points.push(p);
        }
    };
    let sheared = scale.sheared_angles();
    for &angle in &sheared {
        for (start, t, lambda) in plan::refine_candidates(coarse, crit, angle, scale.refine_top) {
            let p = MapPoint {
                start,
                lambda,
                temperature: t,
                angle,
            };
            add(p);
            add(p.with(t, 0.0));
            add(p.with(0.0, angle));
        }
    }
    if scale.refine_midpoints {
        // Halfway temperatures on each side of the best candidate at the smallest angle.
        let angle = sheared[0];
        if let Some(&(start, t, lambda)) = plan::refine_candidates(coarse, crit, angle, 1).first() {
            for p in midpoints(scale, start, t, lambda, angle) {
                add(p);
            }
        }
    }
    let on_grid = |p: &MapPoint| {
        scale.starts.contains(&p.start)
            && scale.lambdas.contains(&p.lambda)
            && scale.temperatures.contains(&p.temperature)
            && scale.angles.contains(&p.angle)
    };
    points
        .into_iter()
        .map(|p| {
            let have = if on_grid(&p) { scale.coarse_seeds } else { 0 };
            (p, have)
        })
        .filter(|(_, have)| *have < crit.min_runs)
        .collect()
}

/// What one stage did: runs interrupted (then no outcomes), or the outcome of every run, those
/// that could not start (bad input: the foam the point asks for cannot be built) included, as
/// data.
struct Stage {
    interrupted: usize,
    outcomes: Vec<(MapPoint, RunOutcome)>,
}

fn run_stage(
    runs: &[RunSpec],
    root: &Path,
    jobs: usize,
    stop: &Stop,
    on_done: &(dyn Fn(&RunSpec, usize, usize, f64) + Sync),
) -> Result<Stage> {
    let mut report = sweep::exec::execute_all(runs, root, Shard::WHOLE, jobs, stop, on_done)?;
    let failed = report.take_bad_input_failures()?;
    let outcomes = if report.stopped() > 0 {
        Vec::new()
    } else {
        load(runs, root, &failed)?
    };
    Ok(Stage {
        interrupted: report.stopped(),
        outcomes,
    })
}

/// `regime_map.csv`, `regime_candidates.csv` and the heat maps into `fig_dir`; the files
/// written.
fn write_maps(
    fig_dir: &Path,
    cells: &[Cell],
    scale: &Scale,
    decision: &Decision,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(fig_dir)
        .map_err(|e| FrothError::io(format!("cannot create {}", fig_dir.display()), e))?;
    let map_csv = fig_dir.join("regime_map.csv");
    write_atomic(&map_csv, &table::csv(cells)?)?;
    let candidates_csv = fig_dir.join("regime_candidates.csv");
    write_atomic(&candidates_csv, &criterion::csv(decision)?)?;
    let mut files = vec![map_csv, candidates_csv];
    files.extend(figures::draw(cells, scale, decision, fig_dir)?);
    Ok(files)
}

/// Runs both stages, decides, draws and writes the report.
pub fn calibrate(
    opts: &CalibrateOptions,
    stop: &Stop,
    on_run: &(dyn Fn(&str, usize, usize, f64) + Sync),
) -> Result<CalibrateOutcome> {
    let scale = if opts.quick {
        Scale::quick()
    } else {
        Scale::full()
    };
    let root = opts.runs.clone().unwrap_or_else(|| opts.out.join("runs"));
    let coarse_root = root.join("coarse");
    let refine_root = root.join("refine");
    let started = Instant::now();
    let coarse = scale.coarse_runs()?;
    let tell = |stage: &'static str| {
        move |r: &RunSpec, k: usize, n: usize, secs: f64| {
            on_run(&format!("{stage} {}", r.name), k, n, secs)
        }
    };
    let stage = run_stage(&coarse, &coarse_root, opts.jobs, stop, &tell("map"))?;
    let mut outcome = CalibrateOutcome {
        files: Vec::new(),
        coarse_runs: coarse.len(),
        refine_runs: 0,
        interrupted: stage.interrupted,
        decision: None,
    };
    if stage.interrupted > 0 {
        return Ok(outcome);
    }
    let mut all = stage.outcomes;
    let refine_points = refine_points(&scale, &table::cells(&all));
    let refine = scale.refine_runs(&refine_points)?;
    outcome.refine_runs = refine.len();
    let stage = run_stage(&refine, &refine_root, opts.jobs, stop, &tell("refine"))?;
    if stage.interrupted > 0 {
        outcome.interrupted = stage.interrupted;
        return Ok(outcome);
    }
    all.extend(stage.outcomes);
    let mut refined = refine_points;
    let mut cells = table::cells(&all);
    let mut decision = criterion::decide(&cells, &scale.criterion, &scale.sheared_angles());
    // Stage 3: the halfway temperatures around the pick itself, at full seeds, decided again
    // until the pick's neighbourhood is resolved (at most three rounds).
    for _ in 0..3 {
        let Some(pick) = decision.pick().filter(|_| scale.refine_midpoints) else {
            break;
        };
        let extra: Vec<(MapPoint, usize)> = midpoints(
            &scale,
            pick.start,
            pick.temperature,
            pick.lambda,
            pick.angle,
        )
        .into_iter()
        .map(|p| (p, all.iter().filter(|(q, _)| *q == p).count()))
        .filter(|(_, have)| *have < scale.criterion.min_runs)
        .collect();
        if extra.is_empty() {
            break;
        }
        let runs = scale.refine_runs(&extra)?;
        let stage = run_stage(
            &runs,
            &refine_root,
            opts.jobs,
            stop,
            &tell("around the pick"),
        )?;
        if stage.interrupted > 0 {
            outcome.interrupted = stage.interrupted;
            return Ok(outcome);
        }
        all.extend(stage.outcomes);
        outcome.refine_runs += runs.len();
        refined.extend(extra);
        cells = table::cells(&all);
        decision = criterion::decide(&cells, &scale.criterion, &scale.sheared_angles());
    }
    let maps = write_maps(&opts.out.join("figures"), &cells, &scale, &decision)?;
    outcome.files.extend(maps);
    let wall: f64 = started.elapsed().as_secs_f64();
    let md = report::render(&report::Inputs {
        cells: &cells,
        scale: &scale,
        decision: &decision,
        refined: &refined,
        coarse_runs: coarse.len(),
        refine_runs: outcome.refine_runs,
        seconds: wall,
        command: &opts.command,
    });
    let path = opts.out.join("regime.md");
    write_atomic(&path, md.as_bytes())?;
    outcome.files.push(path);
    outcome.decision = Some(decision);
    Ok(outcome)
}

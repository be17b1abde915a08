//! `froth paper`: every run behind the study's figures (in parallel, resumable), the figures
//! as SVG + PNG with CSV data, and `reproduction.md` comparing each claim with the data.

mod claims;
pub mod cycle;
pub mod data;
pub mod figures;
pub mod open_question;
pub mod plan;
pub mod report;

use crate::stop::Stop;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::config::{CavityShape, Config};
use crate::error::{FrothError, Result};
use crate::io::write_atomic;
use crate::sweep::{self, Shard};

pub use plan::{Point, Scale};

/// What to make and where.
#[derive(Debug, Clone)]
pub struct PaperOptions {
    pub quick: bool,
    /// Only this figure (1–11); `None`: all of them and the report.
    pub figure: Option<u32>,
    /// Figures go to `out/figures`, the report to `out/reproduction.md`.
    pub out: PathBuf,
    /// Run directories (default `out/runs`).
    pub runs: Option<PathBuf>,
    pub jobs: usize,
    /// How the report names the command that made it.
    pub command: String,
}

/// Files written and how long the runs took.
#[derive(Debug, Clone)]
pub struct PaperOutcome {
    pub files: Vec<PathBuf>,
    pub run_seconds: f64,
    pub runs: usize,
    pub interrupted: usize,
}

/// Base seed of the paper's runs.
pub const SEED: u64 = 1;

/// The config of figure 1's cycle: rectangular cavity (as in the study's figure), largest angle.
fn cycle_config(scale: &Scale, base: &Config) -> Config {
    let p = Point {
        shape: CavityShape::Rectangle,
        ratio: scale.largest_ratio(),
        large_bubbles: false,
        angle: scale.largest_angle(),
        temperature: base.protocol.temperature,
        hold_cavity: false,
    };
    let mut c = p.config(scale, base);
    c.seed = SEED;
    c
}

/// Makes the figures (and, for all of them, the report).
pub fn paper(
    opts: &PaperOptions,
    stop: &Stop,
    on_run: &(dyn Fn(&str, usize, usize, f64) + Sync),
) -> Result<PaperOutcome> {
    check_figure(opts.figure)?;
    let scale = if opts.quick {
        Scale::quick()
    } else {
        Scale::full()
    };
    let base = Config::default();
    let t = base.protocol.temperature;
    let points = plan::points(&scale, t);
    let wanted: Vec<u32> = match opts.figure {
        Some(n) => vec![n],
        None => (1..=11).collect(),
    };
    let specs: Vec<(Vec<(String, String)>, Config)> = points
        .iter()
        .map(|p| {
            (
                vec![("point".to_string(), p.label())],
                p.config(&scale, &base),
            )
        })
        .collect();
    let all_runs = sweep::plan(specs, scale.replicates, SEED);
    let needed: Vec<sweep::RunSpec> = all_runs
        .iter()
        .filter(|r| {
            // The report needs every point; a single figure only its own.
            opts.figure.is_none()
                || wanted
                    .iter()
                    .any(|&n| figures::needs(n, &points[r.point], &scale, t))
        })
        .cloned()
        .collect();
    let runs_dir = opts.runs.clone().unwrap_or_else(|| opts.out.join("runs"));
    let fig_dir = opts.out.join("figures");
    std::fs::create_dir_all(&fig_dir)
        .map_err(|e| FrothError::io(format!("cannot create {}", fig_dir.display()), e))?;
    let started = Instant::now();
    let report = sweep::execute(
        &needed,
        &runs_dir,
        Shard::WHOLE,
        opts.jobs,
        stop,
        &|r, k, n, secs| on_run(&r.name, k, n, secs),
    )?;
    let run_seconds = started.elapsed().as_secs_f64();
    if report.stopped() > 0 {
        return Ok(PaperOutcome {
            files: Vec::new(),
            run_seconds,
            runs: needed.len(),
            interrupted: report.stopped(),
        });
    }
    let groups = data::load(&points, &all_runs, &runs_dir)?;
    let mut files = draw_figures(&wanted, &groups, &scale, &base, &fig_dir, opts.quick)?;
    if opts.figure.is_none() {
        let neighbours = neighbour_verdicts(&scale, &base, &runs_dir, opts, stop, on_run)?;
        let Some(neighbours) = neighbours else {
            return Ok(PaperOutcome {
                files,
                run_seconds,
                runs: needed.len(),
                interrupted: 1,
            });
        };
        let regime = regime_section(&fig_dir, opts.quick, &base)?;
        let md = report::render(
            &groups,
            &scale,
            &base,
            run_seconds,
            &opts.command,
            &neighbours,
            regime.as_deref(),
        );
        let path = opts.out.join("reproduction.md");
        write_atomic(&path, md.as_bytes())?;
        files.push(path);
        files.extend(sweep_tables(&all_runs, &runs_dir, &fig_dir)?);
    }
    Ok(PaperOutcome {
        files,
        run_seconds,
        runs: needed.len(),
        interrupted: 0,
    })
}

/// Refuses a figure number that does not exist.
fn check_figure(figure: Option<u32>) -> Result<()> {
    if let Some(n) = figure {
        if !(1..=11).contains(&n) {
            return Err(FrothError::Input {
                path: PathBuf::from("--figure"),
                message: format!("figure {n} does not exist; figures are 1 to 11 (1–8 the study's, 9 controls, 10 T1s, 11 calibration)"),
            });
        }
    }
    Ok(())
}

/// Draws the figures `wanted` into `fig_dir`; the files written.
fn draw_figures(
    wanted: &[u32],
    groups: &[data::Group],
    scale: &Scale,
    base: &Config,
    fig_dir: &Path,
    quick: bool,
) -> Result<Vec<PathBuf>> {
    let t = base.protocol.temperature;
    let mut files = Vec::new();
    let ext = ["svg", "png", "csv"];
    for &n in wanted {
        if n == 1 {
            cycle::draw(
                &cycle_config(scale, base),
                fig_dir,
                if quick { 3 } else { 2 },
            )?;
            files.push(fig_dir.join(format!("{}.gif", figures::stem(1))));
        } else {
            figures::draw(n, groups, scale, t, fig_dir)?;
        }
        files.extend(
            ext.iter()
                .map(|e| fig_dir.join(format!("{}.{e}", figures::stem(n)))),
        );
    }
    Ok(files)
}

/// Every run's and every point's numbers (the sweep tables of `runs_dir`) beside the
/// figures, for the record; the files written.
fn sweep_tables(
    all_runs: &[sweep::RunSpec],
    runs_dir: &Path,
    fig_dir: &Path,
) -> Result<Vec<PathBuf>> {
    let aggregate_keys = vec!["point".to_string()];
    sweep::aggregate(all_runs, &aggregate_keys, runs_dir)?;
    let mut files = Vec::new();
    for (from, to) in [
        ("sweep.csv", "all_runs.csv"),
        ("groups.csv", "all_points.csv"),
    ] {
        let bytes = std::fs::read(runs_dir.join(from)).map_err(|e| {
            FrothError::io(format!("cannot read {}", runs_dir.join(from).display()), e)
        })?;
        let path = fig_dir.join(to);
        write_atomic(&path, &bytes)?;
        files.push(path);
    }
    Ok(files)
}

/// The claims' verdicts at each neighbour of the defaults in the regime map (one step in T
/// and in λ each way), from `scale.neighbour_replicates` seeds per point run under
/// `runs_dir/neighbours`; `None` if interrupted.
fn neighbour_verdicts(
    scale: &Scale,
    base: &Config,
    runs_dir: &Path,
    opts: &PaperOptions,
    stop: &Stop,
    on_run: &(dyn Fn(&str, usize, usize, f64) + Sync),
) -> Result<Option<Vec<report::Neighbour>>> {
    let root = runs_dir.join("neighbours");
    let mut sets = Vec::new();
    let mut all = Vec::new();
    let list = plan::neighbours(scale, base.protocol.temperature, base.model.lambda_bubble);
    for (k, (label, t, lambda)) in list.into_iter().enumerate() {
        let mut nb = base.clone();
        nb.protocol.temperature = t;
        nb.model.lambda_bubble = lambda;
        let points = plan::claim_points(scale, t);
        let specs = points
            .iter()
            .map(|p| (vec![("point".to_string(), p.label())], p.config(scale, &nb)))
            .collect();
        let seed = crate::rng::derive_seed(SEED, 2_000 + k as u64);
        let tag = format!("T{t}-l{lambda}");
        let runs: Vec<sweep::RunSpec> = sweep::plan(specs, scale.neighbour_replicates, seed)
            .into_iter()
            .map(|mut r| {
                r.name = format!("{tag}-{}", r.name);
                r
            })
            .collect();
        all.extend(runs.iter().cloned());
        sets.push((label, nb, points, runs));
    }
    let mut report = sweep::exec::execute_all(
        &all,
        &root,
        Shard::WHOLE,
        opts.jobs,
        stop,
        &|r, k, n, secs| on_run(&format!("neighbour {}", r.name), k, n, secs),
    )?;
    if report.stopped() > 0 {
        return Ok(None);
    }
    // A run whose foam cannot be built at a neighbour (too soft a λ for the start-up checks) is
    // missing data there, not a failure of the report; anything else is.
    let failed = report.take_bad_input_failures()?;
    let mut out = Vec::new();
    for (label, nb, points, runs) in sets {
        let groups = data::load(&points, &runs, &root)?;
        let failed_starts = runs.iter().filter(|r| failed.contains(&r.name)).count();
        out.push(report::Neighbour {
            label,
            temperature: nb.protocol.temperature,
            lambda: nb.model.lambda_bubble,
            verdicts: report::verdicts(&groups, scale, &nb),
            runs: groups.iter().map(|g| g.runs.len() + g.vanished).sum(),
            failed_starts,
        });
    }
    Ok(Some(out))
}

/// Where the defaults come from, when `froth calibrate` wrote its map beside the figures: the
/// criterion's decision, recomputed from `regime_map.csv`, and the separation map.
fn regime_section(fig_dir: &Path, quick: bool, base: &Config) -> Result<Option<String>> {
    use crate::regime::{criterion, table, Scale as MapScale};
    let path = fig_dir.join("regime_map.csv");
    let Ok(bytes) = std::fs::read(&path) else {
        return Ok(None);
    };
    let cells = table::read_csv(&bytes, &path.display().to_string())?;
    let scale = if quick {
        MapScale::quick()
    } else {
        MapScale::full()
    };
    let angles = scale.sheared_angles();
    let d = criterion::decide(&cells, &scale.criterion, &angles);
    let mut o = String::from("## Where the defaults come from\n\n");
    match d.pick() {
        Some(c) => {
            let matches = base.protocol.temperature == c.temperature
                && base.model.lambda_bubble == c.lambda
                && base.foam.init == crate::config::InitSource::Generated(c.start);
            o.push_str(&format!(
                "`froth calibrate` mapped the rounding over start × T × λ × angle and its criterion picks {} (separation {:.1} SE over the larger control; thermal only {:.3}, shear only {:.3}, both {:.3}); the defaults of this report {}. The criterion, the maps and every candidate: [regime.md](regime.md).\n\n![separation at {}°](figures/regime_separation_{}deg.png)\n\n",
                c.label(),
                c.separation,
                c.thermal,
                c.shear,
                c.both,
                if matches { "are that choice" } else { "are **not** that choice" },
                angles[0],
                angles[0]
            ));
        }
        None => o.push_str("`froth calibrate`'s map has no point that meets its criterion at any angle; see [regime.md](regime.md).\n\n"),
    }
    Ok(Some(o))
}

/// Whether every file of `outcome` exists and is not empty.
pub fn all_written(outcome: &PaperOutcome) -> bool {
    outcome
        .files
        .iter()
        .all(|f| Path::new(f).metadata().is_ok_and(|m| m.len() > 0))
}

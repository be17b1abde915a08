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
    /// What became of the runs, set by set: the defaults' points, then (for the report) their
    /// neighbours in the regime map.
    pub sets: Vec<RunSet>,
}

/// What one set of `froth paper`'s runs came to.
#[derive(Debug, Clone, Default)]
pub struct RunSet {
    /// Where the set's runs sit in the regime map ("at the defaults", "at the neighbours").
    pub name: &'static str,
    pub runs: usize,
    /// Runs this call finished.
    pub finished: usize,
    /// Runs complete already, reused.
    pub reused: usize,
    /// Runs whose foam could not be built at their point: missing data there, as the report
    /// says, not a failure.
    pub not_started: Vec<NotStarted>,
    /// Wall time this call spent on the set's runs.
    pub seconds: f64,
}

/// A run that could not start.
#[derive(Debug, Clone)]
pub struct NotStarted {
    pub run: String,
    /// Its point in the regime map, e.g. `T = 0.5, λ = 0.5`.
    pub point: String,
    pub why: String,
}

impl RunSet {
    fn of(name: &'static str, runs: usize, report: &sweep::ExecReport, seconds: f64) -> Self {
        Self {
            name,
            runs,
            finished: report.finished,
            reused: report.skipped,
            not_started: Vec::new(),
            seconds,
        }
    }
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
    let mut sets = vec![RunSet::of(
        "at the defaults",
        needed.len(),
        &report,
        run_seconds,
    )];
    if report.stopped() > 0 {
        return Ok(PaperOutcome {
            files: Vec::new(),
            run_seconds,
            runs: needed.len(),
            interrupted: report.stopped(),
            sets,
        });
    }
    let groups = data::load(&points, &all_runs, &runs_dir)?;
    let mut files = draw_figures(&wanted, &groups, &scale, &base, &fig_dir, opts.quick)?;
    if opts.figure.is_none() {
        let neighbours = neighbour_verdicts(&scale, &base, &runs_dir, opts, stop, on_run)?;
        let Some((neighbours, set)) = neighbours else {
            return Ok(PaperOutcome {
                files,
                run_seconds,
                runs: needed.len(),
                interrupted: 1,
                sets,
            });
        };
        sets.push(set);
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
        // The report links regime.md beside it: `froth calibrate`'s, when it wrote one here
        // (docs/ has the committed map); otherwise a page with the committed criterion.
        let regime_page_path = opts.out.join("regime.md");
        if !regime_page_path.exists() {
            write_atomic(&regime_page_path, regime_page().as_bytes())?;
            files.push(regime_page_path);
        }
        files.extend(sweep_tables(&all_runs, &runs_dir, &fig_dir)?);
    }
    Ok(PaperOutcome {
        files,
        run_seconds,
        runs: needed.len(),
        interrupted: 0,
        sets,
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
/// `runs_dir/neighbours`, and what became of those runs; `None` if interrupted.
fn neighbour_verdicts(
    scale: &Scale,
    base: &Config,
    runs_dir: &Path,
    opts: &PaperOptions,
    stop: &Stop,
    on_run: &(dyn Fn(&str, usize, usize, f64) + Sync),
) -> Result<Option<(Vec<report::Neighbour>, RunSet)>> {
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
    let started = Instant::now();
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
    let mut set = RunSet::of(
        "at the neighbours",
        all.len(),
        &report,
        started.elapsed().as_secs_f64(),
    );
    set.not_started = report
        .failed
        .iter()
        .filter(|(_, e)| e.is_bad_input())
        .map(|(name, e)| NotStarted {
            run: name.clone(),
            point: sets
                .iter()
                .find(|(_, _, _, runs)| runs.iter().any(|r| &r.name == name))
                .map_or_else(String::new, |(_, nb, _, _)| {
                    format!(
                        "T = {}, λ = {}",
                        nb.protocol.temperature, nb.model.lambda_bubble
                    )
                }),
            why: e.to_string(),
        })
        .collect();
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
    Ok(Some((out, set)))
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

/// The committed regime map's report, as this froth was built with it.
const COMMITTED_REGIME_MD: &str = include_str!("../../docs/regime.md");

/// `regime.md` for an output directory that has no map of its own: where the defaults come
/// from, and the committed map's criterion and decision (docs/regime.md's sections).
pub fn regime_page() -> String {
    let text = COMMITTED_REGIME_MD;
    let sections = text.find("## The criterion").map(|start| {
        let end = text[start..]
            .find("\n### ")
            .or_else(|| text[start..].find("\n## The maps"))
            .map_or(text.len(), |e| start + e);
        text[start..end].trim_end()
    });
    format!(
        "# Where the defaults come from\n\n`froth paper` wrote this page beside reproduction.md because this directory holds no regime map of its own (`froth calibrate --out` this directory maps the regime here and replaces this page with its report and heat maps). The defaults of the report (start, T, λ; `froth config` prints them) were chosen by `froth calibrate` on its full map, committed with froth as docs/regime.md with its heat maps and every candidate; its criterion and decision as this froth ({}, git {}) was built with them:\n\n{}\n",
        env!("CARGO_PKG_VERSION"),
        crate::experiment::output::GIT_REVISION.unwrap_or("unknown"),
        sections.unwrap_or("(docs/regime.md of froth's repository)")
    )
}

/// Whether every file of `outcome` exists and is not empty.
pub fn all_written(outcome: &PaperOutcome) -> bool {
    outcome
        .files
        .iter()
        .all(|f| Path::new(f).metadata().is_ok_and(|m| m.len() > 0))
}

//! `froth sweep`, `froth paper` and `froth fit`.

use std::path::{Path, PathBuf};

use froth::experiment;
use froth::Result;

use super::console::{errln, outln};
use super::signals::{interrupted_code, STOP};

/// Exit code of `froth sweep --require-complete` when runs are missing.
pub const INCOMPLETE: i32 = 3;

/// `froth sweep`'s arguments.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Sweep file: `base`, `replicates`, `seed`, `[set]`, `[grid]` (see docs/sweeps.md).
    pub sweep: PathBuf,
    /// Output directory (default: sweeps/<sweep file stem>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Parallel runs (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Only the I-th of N round-robin slices of the runs (1-based); `auto` takes I and N
    /// from the Slurm array task (SLURM_ARRAY_TASK_ID, _MIN, _MAX, _COUNT, _STEP).
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<froth::sweep::ShardChoice>,
    /// Copy the complete runs of these shard output directories into --out, then aggregate.
    #[arg(long, value_name = "DIR")]
    pub merge: Vec<PathBuf>,
    /// Only write sweep.csv, groups.csv and sweep.json from the runs already complete.
    #[arg(long)]
    pub aggregate_only: bool,
    /// Exit with code 3 when, at the end, some runs of the sweep are not complete (any
    /// shard's; sweep.json names them).
    #[arg(long)]
    pub require_complete: bool,
    /// Set a config key for every run (repeatable), over the file's `[set]`, e.g.
    /// `--set protocol.cycles=40`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

pub(super) fn sweep_command(args: SweepArgs) -> Result<i32> {
    let SweepArgs {
        sweep: file,
        out,
        jobs,
        shard,
        merge,
        aggregate_only,
        require_complete,
        set,
    } = args;
    let sets = super::parse_sets(&set)?;
    use froth::sweep::exec::execute_all;
    use froth::sweep::{aggregate, merge_shards, Shard, SweepSpec};
    let mut spec = SweepSpec::from_file(&file)?;
    if !sets.is_empty() {
        spec.add_command_line_sets(&sets)?;
    }
    let runs = spec.runs()?;
    let out = out.unwrap_or_else(|| {
        let stem = file
            .file_stem()
            .map_or_else(|| "sweep".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("sweeps").join(stem)
    });
    let shard = match shard {
        Some(choice) => choice
            .resolve(|name| std::env::var(name).ok())
            .map_err(|message| froth::FrothError::config("command line", "--shard", message))?,
        None => Shard::WHOLE,
    };
    if aggregate_only && !out.join("runs").is_dir() {
        return Err(froth::FrothError::Input {
            path: out,
            message:
                "no sweep output here (no runs/ directory): run the sweep first, or check --out"
                    .into(),
        });
    }
    let mut code = 0;
    if !merge.is_empty() {
        let shards: Vec<&Path> = merge.iter().map(PathBuf::as_path).collect();
        let n = merge_shards(&runs, &shards, &out)?;
        errln!("merged {n} runs into {}", out.display());
    } else if !aggregate_only {
        if shard != Shard::WHOLE {
            errln!("shard {} of {}", shard.index, shard.count);
        }
        let jobs = super::jobs(jobs)?;
        let report = execute_all(&runs, &out, shard, jobs, &STOP, &|run, k, n, secs| {
            errln!("[{k}/{n}] {} done in {secs:.1} s", run.name);
        })?;
        // A run that fails stops no other and does not keep the others out of the tables.
        for (name, e) in &report.failed {
            errln!("error: run {name}: {e}");
        }
        for (name, holder) in &report.busy {
            errln!("note: run {name} skipped: another froth process works on it ({holder})");
        }
        errln!(
            "{} runs finished, {} already complete, {} interrupted, {} not started, {} failed, {} busy elsewhere",
            report.finished,
            report.skipped,
            report.interrupted,
            report.not_started,
            report.failed.len(),
            report.busy.len()
        );
        if report.stopped() > 0 {
            code = interrupted_code();
        } else if !report.failed.is_empty() {
            code = if report.failed.iter().all(|(_, e)| e.is_bad_input()) {
                2
            } else {
                1
            };
        }
    }
    let completeness = aggregate(&runs, &spec.keys(), &out)?;
    errln!(
        "{} of {} runs complete; wrote {}, {} and {}",
        completeness.runs_complete,
        completeness.runs_total,
        out.join("sweep.csv").display(),
        out.join("groups.csv").display(),
        out.join("sweep.json").display()
    );
    let missing = &completeness.runs_missing;
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().take(8).map(String::as_str).collect();
        let more = if missing.len() > shown.len() {
            format!(" and {} more", missing.len() - shown.len())
        } else {
            String::new()
        };
        errln!("missing: {}{more} (listed in sweep.json)", shown.join(", "));
        if require_complete && code == 0 {
            errln!(
                "error: --require-complete: {} of {} runs are not complete",
                missing.len(),
                completeness.runs_total
            );
            code = INCOMPLETE;
        }
    }
    Ok(code)
}

pub(super) fn paper(
    quick: bool,
    figure: Option<u32>,
    out: PathBuf,
    runs: Option<PathBuf>,
    jobs: Option<usize>,
) -> Result<i32> {
    let command = command_line("paper", quick, &out, runs.as_deref());
    let opts = froth::paper::PaperOptions {
        quick,
        figure,
        out,
        runs,
        jobs: super::jobs(jobs)?,
        command,
    };
    let started = std::time::Instant::now();
    let outcome = froth::paper::paper(&opts, &STOP, &|name, k, n, secs| {
        errln!("[{k}/{n}] {name} done in {secs:.1} s");
    })?;
    for set in &outcome.sets {
        errln!("{}", run_set_line(set));
        for line in not_started_lines(&set.not_started) {
            errln!("  {line}");
        }
    }
    if outcome.interrupted > 0 {
        errln!("interrupted; run the same command again to continue");
        return Ok(interrupted_code());
    }
    errln!(
        "{} files written in {:.0} s total under {}",
        outcome.files.len(),
        started.elapsed().as_secs_f64(),
        opts.out.display()
    );
    Ok(0)
}

/// `runs at the defaults: 50 (50 run now, 0 complete already) in 4 s`.
fn run_set_line(set: &froth::paper::RunSet) -> String {
    let mut line = format!(
        "runs {}: {} ({} run now, {} complete already",
        set.name, set.runs, set.finished, set.reused
    );
    if !set.not_started.is_empty() {
        line.push_str(&format!(
            ", {} could not start: missing data in the report",
            set.not_started.len()
        ));
    }
    let rest = set
        .runs
        .saturating_sub(set.finished + set.reused + set.not_started.len());
    if rest > 0 {
        line.push_str(&format!(", {rest} stopped or left for later"));
    }
    format!("{line}) in {:.0} s", set.seconds)
}

/// The runs that could not start, one line per kind of reason (its numbers aside): how many,
/// at which points, and the first one's reason.
fn not_started_lines(runs: &[froth::paper::NotStarted]) -> Vec<String> {
    // The reason without the prefix naming what failed, and its numbers as `#`.
    let kind = |why: &str| -> String {
        let why = why.split_once(": ").map_or(why, |(_, w)| w);
        why.chars()
            .map(|c| if c.is_ascii_digit() { '#' } else { c })
            .collect()
    };
    let mut kinds: Vec<(String, Vec<&froth::paper::NotStarted>)> = Vec::new();
    for r in runs {
        let k = kind(&r.why);
        match kinds.iter_mut().find(|(w, _)| *w == k) {
            Some((_, v)) => v.push(r),
            None => kinds.push((k, vec![r])),
        }
    }
    kinds
        .into_iter()
        .map(|(_, group)| {
            let mut points: Vec<(&str, usize)> = Vec::new();
            for r in &group {
                match points.iter_mut().find(|(p, _)| *p == r.point) {
                    Some((_, n)) => *n += 1,
                    None => points.push((&r.point, 1)),
                }
            }
            let points: Vec<String> = points.iter().map(|(p, n)| format!("{n} at {p}")).collect();
            let first = &group[0].why;
            let first = first.split_once(": ").map_or(first.as_str(), |(_, w)| w);
            let alike = group.iter().all(|r| r.why == group[0].why);
            format!(
                "could not start: {} ({}): {}{first}",
                points.join("; "),
                if group.len() == 1 {
                    group[0].run.clone()
                } else {
                    format!("{} runs", group.len())
                },
                if alike { "" } else { "e.g. " },
            )
        })
        .collect()
}

pub(super) fn calibrate(
    quick: bool,
    out: PathBuf,
    runs: Option<PathBuf>,
    jobs: Option<usize>,
) -> Result<i32> {
    let command = command_line("calibrate", quick, &out, runs.as_deref());
    let opts = froth::regime::CalibrateOptions {
        quick,
        out,
        runs,
        jobs: super::jobs(jobs)?,
        command,
    };
    let started = std::time::Instant::now();
    let outcome = froth::regime::calibrate(&opts, &STOP, &|name, k, n, secs| {
        errln!("[{k}/{n}] {name} done in {secs:.1} s");
    })?;
    if outcome.interrupted > 0 {
        errln!("interrupted; run the same command again to continue");
        return Ok(interrupted_code());
    }
    match outcome.decision.as_ref().and_then(|d| d.pick()) {
        Some(c) => errln!("choice: {}", c.label()),
        None => errln!("choice: no point of the map meets the criterion"),
    }
    errln!(
        "{} map runs, {} refining runs; {} files written in {:.0} s under {}",
        outcome.coarse_runs,
        outcome.refine_runs,
        outcome.files.len(),
        started.elapsed().as_secs_f64(),
        opts.out.display()
    );
    Ok(0)
}

/// How a report names the command that made it (the flags that decide its content).
fn command_line(name: &str, quick: bool, out: &Path, runs: Option<&Path>) -> String {
    let mut command = format!("froth {name}");
    if quick {
        command.push_str(" --quick");
    }
    command.push_str(&format!(" --out {}", out.display()));
    if let Some(r) = runs {
        command.push_str(&format!(" --runs {}", r.display()));
    }
    command
}

pub(super) fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "none".into(), |x| format!("{x:.4}"))
}

pub(super) fn fit(dirs: &[PathBuf]) -> Result<i32> {
    for dir in dirs {
        let s = experiment::output::refit(dir)?;
        let a = &s.analysis;
        let msd = a.msd.as_ref();
        let fit = &a.relaxation_half_cycle;
        let window = match (fit.window_start_mcs, fit.window_end_mcs, fit.ended_by) {
            (Some(start), Some(end), Some(rule)) => {
                format!("window {start}..{end} MCS, {}", rule.describe())
            }
            _ => {
                "no relaxation fit (too few half cycles, or not a run of shear cycles)".to_string()
            }
        };
        outln!(
            "{}: tau = {} ± {} MCS ({} cycles), R² = {}, {window}; MSD slope = {} ± {} sites²/MCS",
            dir.display(),
            fmt_opt(a.tau_mcs),
            fmt_opt(a.tau_stderr_mcs),
            fmt_opt(a.tau_cycles),
            fmt_opt(a.r2),
            fmt_opt(msd.map(|m| m.slope)),
            fmt_opt(msd.map(|m| m.slope_stderr)),
        );
    }
    Ok(0)
}

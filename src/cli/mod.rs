//! Command-line interface: raw arguments become validated settings here, then the library runs.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use froth::config::render_toml;
use froth::experiment::{self, Hooks, Outcome, Progress};
use froth::{Config, FrothError, Result};

/// Crate version and, when built from git, the revision.
const VERSION: &str = env!("FROTH_VERSION_STRING");

#[derive(Parser, Debug)]
#[command(name = "froth", version = VERSION, about = "2D liquid-foam simulator (extended large-Q Potts model)")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run the sheared-cavity experiment (the study's default without a config).
    Run {
        /// TOML config; `froth config` prints every key with its default.
        config: Option<PathBuf>,
        /// Run directory (default: runs/<UTC time>-seed<seed>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the config's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Continue the killed or interrupted run in DIR from its last checkpoint.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["config", "out", "seed"])]
        resume: Option<PathBuf>,
    },
    /// Print the full default config, commented.
    Config,
    /// Run a parameter sweep (grid × replicates) in parallel; resumable, shardable.
    Sweep {
        /// Sweep file: `base`, `replicates`, `seed`, `[set]`, `[grid]` (see docs/sweeps.md).
        sweep: PathBuf,
        /// Output directory (default: sweeps/<sweep file stem>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Parallel runs (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Only the I-th of N round-robin slices of the runs (1-based), e.g. for array jobs.
        #[arg(long, value_name = "I/N")]
        shard: Option<froth::sweep::Shard>,
        /// Copy the complete runs of these shard output directories into --out, then aggregate.
        #[arg(long, value_name = "DIR")]
        merge: Vec<PathBuf>,
        /// Only write sweep.csv and groups.csv from the runs already complete.
        #[arg(long)]
        aggregate_only: bool,
    },
    /// Regenerate the study's figures (SVG, PNG, CSV) and docs-ready reproduction.md.
    Paper {
        /// A reduced version of everything (small foam, few cycles and replicates): ~1 minute.
        #[arg(long)]
        quick: bool,
        /// Only figure N (1–8 the study's, 9 controls, 10 T1s, 11 calibration); no report.
        #[arg(long, value_name = "N")]
        figure: Option<u32>,
        /// Figures go to OUT/figures, the report to OUT/reproduction.md.
        #[arg(long, default_value = "paper")]
        out: PathBuf,
        /// Run directories (default: OUT/runs); complete runs there are reused.
        #[arg(long)]
        runs: Option<PathBuf>,
        /// Parallel runs (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Refit finished runs (relaxation time, diffusion slope) and rewrite their summary.json.
    Fit {
        /// Run directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
    /// Time the engine on fixed workloads (peer-foam, study-63, study-99, large).
    Bench {
        /// Run only these workloads (repeatable); default: all.
        #[arg(long = "workload", value_name = "NAME")]
        workloads: Vec<String>,
        /// Timed MCS per workload (default: 2000; `large` runs a tenth).
        #[arg(long, default_value_t = 2000)]
        mcs: u64,
        /// The peers' start state.
        #[arg(long, value_name = "NPY")]
        peer_labels: Option<PathBuf>,
        /// One JSON object per line instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// Runs the parsed command line; returns the process exit code.
pub fn execute(cli: Cli) -> Result<i32> {
    match cli.command {
        Command::Config => {
            print!("{}", render_toml(&Config::default()));
            Ok(0)
        }
        Command::Fit { dirs } => fit(&dirs),
        Command::Paper {
            quick,
            figure,
            out,
            runs,
            jobs,
        } => paper(quick, figure, out, runs, jobs),
        Command::Sweep {
            sweep,
            out,
            jobs,
            shard,
            merge,
            aggregate_only,
        } => sweep_command(&sweep, out, jobs, shard, &merge, aggregate_only),
        Command::Bench {
            workloads,
            mcs,
            peer_labels,
            json,
        } => bench(workloads, mcs, peer_labels, json),
        Command::Run {
            resume: Some(dir), ..
        } => run(None, &dir),
        Command::Run {
            config, out, seed, ..
        } => {
            let mut cfg = match &config {
                Some(path) => Config::from_file(path)?,
                None => Config::default(),
            };
            if let Some(s) = seed {
                cfg.seed = s;
            }
            let out = out.unwrap_or_else(|| default_run_dir(cfg.seed));
            run(Some(&cfg), &out)
        }
    }
}

fn default_run_dir(seed: u64) -> PathBuf {
    PathBuf::from("runs").join(format!("{}-seed{seed}", utc_stamp()))
}

/// `YYYYmmdd-HHMMSS` in UTC, from the system clock.
fn utc_stamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil-from-days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Set by Ctrl-C: the run finishes its sub-step, writes a checkpoint and stops.
static STOP: AtomicBool = AtomicBool::new(false);

/// Exit code of a run stopped by Ctrl-C (128 + SIGINT, as shells expect).
pub const INTERRUPTED: i32 = 130;

/// Starts `cfg` in `out`, or resumes the run in `out` when `cfg` is `None`.
fn run(cfg: Option<&Config>, out: &Path) -> Result<i32> {
    // A second handler cannot be installed in one process; the first stays valid.
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} cycle {msg} [{elapsed_precise}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut on_progress = |p: &Progress| {
        bar.set_length(p.cycles * 4);
        bar.set_position(p.substep);
        bar.set_message(format!(
            "{}/{}  e = {:.4}  {:.2e} attempts/s",
            p.cycle, p.cycles, p.eccentricity, p.attempts_per_second
        ));
    };
    let hooks = Hooks {
        on_progress: &mut on_progress,
        stop: &STOP,
    };
    let result = match cfg {
        Some(cfg) => experiment::run(cfg, out, hooks),
        None => experiment::resume(out, hooks),
    };
    bar.finish_and_clear();
    match result? {
        Outcome::Complete(summary) => {
            eprintln!(
                "done: {} cycles, e {:.4} → {:.4}; results in {}",
                summary.cycles,
                summary.eccentricity_initial,
                summary.eccentricity_final,
                out.display()
            );
            Ok(0)
        }
        Outcome::AlreadyComplete => {
            eprintln!("{} is already complete; nothing to do", out.display());
            Ok(0)
        }
        Outcome::Interrupted { substeps_done } => {
            eprintln!(
                "interrupted after {} of the run's sub-steps; checkpoint written. Continue with:\n  froth run --resume {}",
                substeps_done,
                out.display()
            );
            Ok(INTERRUPTED)
        }
    }
}

/// Threads to use when `--jobs` is not given: every core.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn sweep_command(
    file: &Path,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    shard: Option<froth::sweep::Shard>,
    merge: &[PathBuf],
    aggregate_only: bool,
) -> Result<i32> {
    use froth::sweep::{aggregate, execute, merge_shards, Shard, SweepSpec};
    let spec = SweepSpec::from_file(file)?;
    let runs = spec.runs()?;
    let out = out.unwrap_or_else(|| {
        let stem = file
            .file_stem()
            .map_or_else(|| "sweep".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("sweeps").join(stem)
    });
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
    let mut code = 0;
    if !merge.is_empty() {
        let shards: Vec<&Path> = merge.iter().map(PathBuf::as_path).collect();
        let n = merge_shards(&runs, &shards, &out)?;
        eprintln!("merged {n} runs into {}", out.display());
    } else if !aggregate_only {
        let shard = shard.unwrap_or(Shard::WHOLE);
        let jobs = jobs.unwrap_or_else(default_jobs);
        let report = execute(&runs, &out, shard, jobs, &STOP, &|run, k, n, secs| {
            eprintln!("[{k}/{n}] {} done in {secs:.1} s", run.name);
        })?;
        eprintln!(
            "{} runs finished, {} already complete, {} interrupted",
            report.finished, report.skipped, report.interrupted
        );
        if report.interrupted > 0 {
            code = INTERRUPTED;
        }
    }
    let records = aggregate(&runs, &spec.keys(), &out)?;
    eprintln!(
        "{} of {} runs complete; wrote {} and {}",
        records.len(),
        runs.len(),
        out.join("sweep.csv").display(),
        out.join("groups.csv").display()
    );
    Ok(code)
}

fn paper(
    quick: bool,
    figure: Option<u32>,
    out: PathBuf,
    runs: Option<PathBuf>,
    jobs: Option<usize>,
) -> Result<i32> {
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
    let mut command = String::from("froth paper");
    if quick {
        command.push_str(" --quick");
    }
    command.push_str(&format!(" --out {}", out.display()));
    if let Some(r) = &runs {
        command.push_str(&format!(" --runs {}", r.display()));
    }
    let opts = froth::paper::PaperOptions {
        quick,
        figure,
        out,
        runs,
        jobs: jobs.unwrap_or_else(default_jobs),
        command,
    };
    let started = std::time::Instant::now();
    let outcome = froth::paper::paper(&opts, &STOP, &|name, k, n, secs| {
        eprintln!("[{k}/{n}] {name} done in {secs:.1} s");
    })?;
    if outcome.interrupted > 0 {
        eprintln!("interrupted; run the same command again to continue");
        return Ok(INTERRUPTED);
    }
    eprintln!(
        "{} runs in {:.0} s; {} files written in {:.0} s total under {}",
        outcome.runs,
        outcome.run_seconds,
        outcome.files.len(),
        started.elapsed().as_secs_f64(),
        opts.out.display()
    );
    Ok(0)
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "none".into(), |x| format!("{x:.4}"))
}

fn fit(dirs: &[PathBuf]) -> Result<i32> {
    for dir in dirs {
        let s = experiment::output::refit(dir)?;
        let a = &s.analysis;
        let msd = a.msd.as_ref();
        println!(
            "{}: tau = {} ± {} MCS ({} cycles), R² = {}, window {}..{} MCS ({:?}); MSD slope = {} ± {} sites²/MCS",
            dir.display(),
            fmt_opt(a.tau_mcs),
            fmt_opt(a.tau_stderr_mcs),
            fmt_opt(a.tau_cycles),
            fmt_opt(a.r2),
            a.relaxation_half_cycle.window_start_mcs.unwrap_or(0),
            a.relaxation_half_cycle.window_end_mcs.unwrap_or(0),
            a.relaxation_half_cycle.ended_by,
            fmt_opt(msd.map(|m| m.slope)),
            fmt_opt(msd.map(|m| m.slope_stderr)),
        );
    }
    Ok(0)
}

fn bench(
    workloads: Vec<String>,
    mcs: u64,
    peer_labels: Option<PathBuf>,
    json: bool,
) -> Result<i32> {
    let names: Vec<String> = if workloads.is_empty() {
        froth::bench::WORKLOADS
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        workloads
    };
    let labels = peer_labels.unwrap_or_else(froth::bench::default_peer_labels);
    if !json {
        println!(
            "{:<10} {:>10} {:>7} {:>9} {:>10} {:>12} {:>10}",
            "workload", "sites", "threads", "MCS", "MCS/s", "attempts/s", "peak MiB"
        );
    }
    for name in names {
        let n = if name == "large" {
            (mcs / 10).max(1)
        } else {
            mcs
        };
        let r = froth::bench::run_workload(&name, n, &labels)?;
        if json {
            println!("{}", serde_json::to_string(&r).unwrap_or_default());
        } else {
            println!(
                "{:<10} {:>10} {:>7} {:>9} {:>10.1} {:>12.3e} {:>10.1}",
                r.workload,
                r.sites,
                r.threads,
                r.mcs,
                r.mcs_per_second,
                r.attempts_per_second,
                r.peak_rss_bytes as f64 / (1 << 20) as f64
            );
        }
    }
    Ok(0)
}

/// The exit code for an error: 2 for bad input, 1 for everything else.
pub fn exit_code(e: &FrothError) -> i32 {
    if e.is_bad_input() {
        2
    } else {
        1
    }
}

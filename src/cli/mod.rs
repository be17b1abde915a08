//! Command-line interface: raw arguments become validated settings here, then the library runs.
//! `run.rs` runs and resumes experiments, `study.rs` holds sweep, paper, calibrate and fit, `bench.rs`
//! the benchmarks.

mod bench;
pub(crate) mod console;
mod run;
mod signals;
mod study;
mod view;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use froth::config::render_toml;
use froth::config::EngineConfig;
use froth::{Config, FrothError, Result};

use console::errln;

/// Crate version and, when built from git, the revision.
const VERSION: &str = env!("FROTH_VERSION_STRING");

#[derive(Parser, Debug)]
#[command(name = "froth", version = VERSION, about = "2D liquid-foam simulator (extended large-Q Potts model)")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// After SIGINT, SIGTERM or SIGHUP, seconds a run may take to finish its sub-step before
    /// it stops at the end of its MCS instead; then it checkpoints and exits 128 + the signal.
    #[arg(long, global = true, value_name = "SECONDS", default_value_t = signals::DEFAULT_GRACE_SECONDS)]
    pub grace: f64,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run one experiment: the study's sheared cavity (the default without a config), a coarsening foam or a protocol written as stages (`protocol.kind`).
    Run {
        /// TOML config; `froth config` prints every key with its default.
        config: Option<PathBuf>,
        /// Run directory (default: a new runs/<UTC time to the millisecond>-seed<seed>, e.g.
        /// runs/20261218-135713.482-seed1; never one that exists).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the config's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Set a config key (repeatable; dotted as in `froth config`), e.g.
        /// `--set protocol.temperature=1.5`; recorded in the run's config.toml.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Continue the killed or interrupted run in DIR from its last checkpoint.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["config", "out", "seed", "set"])]
        resume: Option<PathBuf>,
    },
    /// Print the full default config, commented.
    Config {
        /// The defaults of another protocol kind (stages: with an example protocol).
        #[arg(long, value_parser = ["cycles", "coarsening", "stages"])]
        kind: Option<String>,
    },
    /// Run a parameter sweep (grid × replicates) in parallel; resumable, shardable.
    Sweep(study::SweepArgs),
    /// Regenerate the study's figures (SVG, PNG, CSV) and docs-ready reproduction.md.
    Paper {
        /// A reduced version of everything (small foam, few cycles and replicates): ~15 s on 2 cores.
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
    /// Map the study's regime over (start, T, λ, angle), pick the default T and λ by the stated
    /// criterion, draw the heat maps and write regime.md (resumable; coarse, then refined).
    Calibrate {
        /// A reduced map (small foam, few points and cycles): ~5 s on 2 cores.
        #[arg(long)]
        quick: bool,
        /// Figures go to OUT/figures, the report to OUT/regime.md.
        #[arg(long, default_value = "regime")]
        out: PathBuf,
        /// Run directories (default: OUT/runs); complete runs there are reused.
        #[arg(long)]
        runs: Option<PathBuf>,
        /// Parallel runs (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Only print stage 1 (the map) as a sweep file for `froth sweep`, and exit.
        #[arg(long)]
        print_sweep: bool,
    },
    /// Draw a run directory's figures (SVG, PNG, CSV): its timeseries, its snapshots coloured
    /// by number of sides (and a GIF), and with two snapshots or more the foam's statistics.
    Plot {
        /// The run directory (finished or not).
        dir: PathBuf,
        /// Where the figures go (default: DIR/plots).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Refit finished runs (relaxation time, diffusion slope) and rewrite their summary.json.
    Fit {
        /// Run directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
    /// The study's open question: bubble diffusion under shear against the thermal control at
    /// several temperatures (a sweep like examples/open_question.toml), as a report section.
    EffectiveTemperature {
        /// A sweep's output directory, or a directory of run directories.
        dir: PathBuf,
        /// The markdown section to write (its figure goes to figures/ beside it).
        #[arg(long, default_value = "open_question.md")]
        out: PathBuf,
    },
    /// Time the engine on fixed workloads (peer-foam, cell-sorting, study-63, study-99, large, dry, wet,
    /// coarsening, foam-3d).
    Bench {
        /// Run only these workloads (repeatable); default: all.
        #[arg(long = "workload", value_name = "NAME")]
        workloads: Vec<String>,
        /// Timed MCS per workload (default: 2000; `large` and `coarsening` run a tenth, `foam-3d` a
        /// twentieth).
        #[arg(long, default_value_t = 2000)]
        mcs: u64,
        /// The peer-foam and cell-sorting workloads' start state (default: the one built into
        /// froth, assets/peers/init_labels.npy).
        #[arg(long, value_name = "NPY")]
        peer_labels: Option<PathBuf>,
        /// One JSON object per line instead of a table.
        #[arg(long)]
        json: bool,
        /// Sampler: auto, naive, skip or stripes.
        #[arg(long, default_value = "auto")]
        sampler: String,
        /// Threads of the stripes sampler (0 = every core).
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Runs per workload: the median run is reported, with the best (for noisy machines).
        #[arg(long, default_value_t = 1)]
        repeat: usize,
    },
    /// Watch runs in the browser: a local web server with a foam player, the timeseries, the
    /// config and summary; with --live, a simulation run in the server and steered from the page.
    View(view::ViewArgs),
}

/// Runs the parsed command line; returns the process exit code.
pub fn execute(cli: Cli) -> Result<i32> {
    froth::bounds::SECONDS
        .check(cli.grace)
        .map_err(|e| e.at_key("command line", "--grace"))?;
    if matches!(
        cli.command,
        Command::Run { .. }
            | Command::Sweep { .. }
            | Command::Paper { .. }
            | Command::Calibrate { .. }
    ) {
        signals::install(std::time::Duration::from_secs_f64(cli.grace));
    }
    match cli.command {
        Command::Config { kind } => {
            let kind = froth::config::ProtocolKind::ALL
                .into_iter()
                .find(|k| Some(k.name()) == kind.as_deref())
                .unwrap_or_default();
            // The defaults, then `[types]` (which they do not hold) as a commented example.
            console::text(&format!(
                "{}{}",
                render_toml(&Config::for_kind(kind)),
                froth::config::types_reference()
            ));
            Ok(0)
        }
        Command::Calibrate {
            quick,
            print_sweep: true,
            ..
        } => {
            let scale = if quick {
                froth::regime::Scale::quick()
            } else {
                froth::regime::Scale::full()
            };
            console::text(&scale.coarse_sweep_toml());
            Ok(0)
        }
        Command::Calibrate {
            quick,
            out,
            runs,
            jobs,
            ..
        } => study::calibrate(quick, out, runs, jobs),
        Command::Fit { dirs } => study::fit(&dirs),
        Command::EffectiveTemperature { dir, out } => {
            let command = format!(
                "froth effective-temperature {} --out {}",
                dir.display(),
                out.display()
            );
            let files = froth::paper::open_question::write_report(&dir, &out, &command)?;
            for f in files {
                errln!("wrote {}", f.display());
            }
            Ok(0)
        }
        Command::Plot { dir, out } => {
            let out = out.unwrap_or_else(|| dir.join("plots"));
            let files = froth::plot::run::plot_run(&dir, &out)?;
            errln!("{} files written under {}", files.len(), out.display());
            Ok(0)
        }
        Command::Paper {
            quick,
            figure,
            out,
            runs,
            jobs,
        } => study::paper(quick, figure, out, runs, jobs),
        Command::Sweep(args) => study::sweep_command(args),
        Command::View(args) => view::view(args),
        Command::Bench {
            workloads,
            mcs,
            peer_labels,
            json,
            sampler,
            threads,
            repeat,
        } => {
            let sampler = bench::parse_sampler(&sampler)?;
            bench::bench(
                workloads,
                mcs,
                repeat,
                peer_labels,
                json,
                &EngineConfig { sampler, threads },
            )
        }
        Command::Run {
            resume: Some(dir), ..
        } => run::run(None, &dir),
        Command::Run {
            config,
            out,
            seed,
            set,
            ..
        } => {
            let cfg = run_config(config.as_deref(), seed, &set)?;
            match out {
                Some(out) => run::run(Some(&cfg), &out),
                None => run::run_in_default_dir(&cfg),
            }
        }
    }
}

/// The config of one run from the command line: the file (or the default), then `--set`,
/// then `--seed`, validated; `froth run` and `froth view --live` build it so.
pub(super) fn run_config(
    path: Option<&std::path::Path>,
    seed: Option<u64>,
    set: &[String],
) -> Result<Config> {
    let mut cfg = match path {
        Some(p) => Config::from_file(p)?,
        None => Config::default(),
    };
    let sets = parse_sets(set)?;
    if sets.iter().any(|(k, _)| k == "seed") {
        return Err(FrothError::config(
            "--set",
            "seed",
            "the seed has its own flag: --seed N",
        ));
    }
    if !sets.is_empty() {
        let dir = path.and_then(froth::config::containing_dir);
        cfg = froth::sweep::apply_overrides(&cfg, &sets, "--set", "", "", dir.as_deref())?;
    }
    if let Some(s) = seed {
        cfg.seed = s;
    }
    Ok(cfg)
}

/// The `--set KEY=VALUE` arguments, parsed.
fn parse_sets(args: &[String]) -> Result<Vec<(String, toml::Value)>> {
    args.iter()
        .map(|a| froth::sweep::parse_assignment(a))
        .collect()
}

/// Parallel runs: `--jobs` checked against [`bounds::JOBS`](froth::bounds::JOBS), every core
/// when it is not given.
pub fn jobs(given: Option<usize>) -> Result<usize> {
    match given {
        Some(n) => Ok(command_line_int(n as u64, "--jobs", froth::bounds::JOBS)? as usize),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// `value` of flag `flag` if `bound` allows it, else the one-line refusal (exit code 2).
pub fn command_line_int(value: u64, flag: &str, bound: froth::bounds::Int) -> Result<u64> {
    bound
        .check(value)
        .map_err(|e| e.at_key("command line", flag))
}

/// Exit code when another process holds the run's lock (sysexits' EX_TEMPFAIL: try later).
pub const BUSY: i32 = 75;

/// The exit code for an error: 2 for bad input, 75 for a run another process holds, 1 for
/// everything else.
pub fn exit_code(e: &FrothError) -> i32 {
    if matches!(e, FrothError::Busy { .. }) {
        BUSY
    } else if e.is_bad_input() {
        2
    } else {
        1
    }
}

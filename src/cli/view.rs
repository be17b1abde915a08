//! `froth view`: serve run directories (or a live simulation) to a browser.

use std::net::IpAddr;
use std::path::PathBuf;

use froth::view::{self, App, Live, LiveOptions};
use froth::{FrothError, Result};

use super::console::{self, errln};

#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// Run directories, or directories holding them up to three levels down (a sweep's
    /// output); with --live, the config to run (default: the built-in one).
    pub paths: Vec<PathBuf>,
    /// Run a simulation in the server and watch and steer it from the page.
    #[arg(long)]
    pub live: bool,
    /// Port to listen on (0 picks a free one).
    #[arg(long, default_value_t = 8765)]
    pub port: u16,
    /// Address to listen on; anything but a loopback address lets other machines in.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    /// Live: override the config's seed.
    #[arg(long, requires = "live")]
    pub seed: Option<u64>,
    /// Live: set a config key (repeatable), as `froth run --set`.
    #[arg(long = "set", value_name = "KEY=VALUE", requires = "live")]
    pub set: Vec<String>,
    /// Live: a frame every this many MCS (and after every slide).
    #[arg(long, default_value_t = 10, value_name = "MCS")]
    pub every: u64,
    /// Live, once steered by hand: a timeseries row every this many MCS (and a step's length).
    #[arg(long, default_value_t = 100, value_name = "MCS")]
    pub measure_every: u64,
    /// Live: run at most this many MCS per second, to watch a fast foam (0: as fast as it goes).
    #[arg(long, default_value_t = 0.0, value_name = "RATE")]
    pub max_mcs_per_second: f64,
    /// Live: where "save" writes run directories (live-<time>-seed<seed>-mcs<mcs>).
    #[arg(long, default_value = "runs", value_name = "DIR")]
    pub save_dir: PathBuf,
}

pub(super) fn view(args: ViewArgs) -> Result<i32> {
    let usage = |key: &str, message: &str| FrothError::config("command line", key, message);
    if args.every == 0 {
        return Err(usage("--every", "a frame every 0 MCS: give 1 or more"));
    }
    if args.measure_every == 0 {
        return Err(usage(
            "--measure-every",
            "a row every 0 MCS: give 1 or more",
        ));
    }
    froth::bounds::MCS_PER_SECOND
        .check(args.max_mcs_per_second)
        .map_err(|e| e.at_key("command line", "--max-mcs-per-second"))?;
    let app = if args.live {
        if args.paths.len() > 1 {
            return Err(usage(
                "--live",
                "takes one config at most (run directories are viewed without --live)",
            ));
        }
        let config = super::run_config(
            args.paths.first().map(PathBuf::as_path),
            args.seed,
            &args.set,
        )?;
        let options = LiveOptions {
            every: args.every,
            measure_every: args.measure_every,
            max_mcs_per_second: args.max_mcs_per_second,
            save_root: args.save_dir.clone(),
        };
        App::Live(Live::start(&config, options)?)
    } else {
        if args.paths.is_empty() {
            return Err(usage(
                "RUN_DIR",
                "give a run directory (or a sweep's), or --live [CONFIG]",
            ));
        }
        App::Runs(view::runs::discover(&args.paths)?)
    };
    let server = view::bind(args.host, args.port)?;
    if !args.host.is_loopback() {
        errln!(
            "warning: listening on {}, not a loopback address: anyone who can reach this machine can view{}",
            args.host,
            if args.live { " and steer the simulation (and save into --save-dir)" } else { " these runs" }
        );
    }
    match &app {
        App::Runs(runs) => console::notice(format_args!(
            "froth view: serving {} run{} at {}",
            runs.len(),
            if runs.len() == 1 { "" } else { "s" },
            server.url()
        )),
        App::Live(live) => {
            let s = live.status();
            console::notice(format_args!(
                "froth view: live simulation ({}×{} sites) at {}",
                s.width,
                s.height,
                server.url()
            ));
        }
    }
    // The address is what a caller (a script, a test) waits for: `notice` flushes it.
    server.serve(app);
    Ok(0)
}

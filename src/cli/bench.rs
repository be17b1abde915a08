//! `froth bench`.

use std::path::PathBuf;

use froth::config::{EngineConfig, Sampler};
use froth::{bounds, FrothError, Result};

use super::console::outln;

pub(super) fn bench(
    workloads: Vec<String>,
    mcs: u64,
    repeat: usize,
    peer_labels: Option<PathBuf>,
    json: bool,
    engine: &EngineConfig,
) -> Result<i32> {
    let names: Vec<String> = if workloads.is_empty() {
        froth::bench::WORKLOADS
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        workloads
    };
    for name in &names {
        froth::bench::check_workload(name)?;
    }
    super::command_line_int(mcs, "--mcs", bounds::BENCH_MCS)?;
    super::command_line_int(repeat as u64, "--repeat", bounds::BENCH_REPEAT)?;
    super::command_line_int(engine.threads as u64, "--threads", bounds::THREADS)?;
    // Read before anything is timed: a bad --peer-labels file is one line at once.
    let labels = froth::bench::peer_labels(peer_labels.as_deref())?;
    if !json {
        outln!(
            "# inner loops: {} (every level gives the same trajectory)",
            froth::engine::cpu::level().name()
        );
        outln!(
            "{:<10} {:>8} {:>10} {:>7} {:>9} {:>10} {:>12} {:>10} {:>10} {:>5} {:>12} {:>9} {:>9}",
            "workload",
            "sampler",
            "sites",
            "threads",
            "MCS",
            "MCS/s",
            "attempts/s",
            "peak MiB",
            "B/site now",
            "runs",
            "best",
            "evaluated",
            "accepted"
        );
    }
    for name in names {
        let n = if name == "large" || name == "coarsening" {
            (mcs / 10).max(1)
        } else if name == "foam-3d" {
            (mcs / 20).max(1)
        } else {
            mcs
        };
        let runs = (0..repeat)
            .map(|_| froth::bench::run_workload(&name, n, &labels, engine))
            .collect::<Result<Vec<_>>>()?;
        let r = froth::bench::summarise(runs);
        if json {
            outln!("{}", serde_json::to_string(&r).unwrap_or_default());
        } else {
            outln!(
                "{:<10} {:>8} {:>10} {:>7} {:>9} {:>10.1} {:>12.3e} {:>10.1} {:>10.1} {:>5} {:>12.3e} {:>9.4} {:>9.5}",
                r.workload,
                format!("{:?}", r.sampler).to_lowercase(),
                r.sites,
                r.threads,
                r.mcs,
                r.mcs_per_second,
                r.attempts_per_second,
                r.peak_rss_bytes as f64 / (1 << 20) as f64,
                r.rss_bytes as f64 / r.sites as f64,
                r.runs,
                r.best_attempts_per_second,
                r.evaluated_fraction,
                r.acceptance
            );
        }
    }
    Ok(0)
}

/// The `--sampler` argument.
pub(super) fn parse_sampler(name: &str) -> Result<Sampler> {
    match name {
        "auto" => Ok(Sampler::Auto),
        "naive" => Ok(Sampler::Naive),
        "skip" => Ok(Sampler::Skip),
        "stripes" => Ok(Sampler::Stripes),
        other => Err(FrothError::config(
            "command line",
            "--sampler",
            format!("unknown sampler `{other}`; allowed: auto, naive, skip, stripes"),
        )),
    }
}

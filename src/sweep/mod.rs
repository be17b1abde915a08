//! Parameter sweeps: a grid over config keys times replicate seeds, run in parallel, one run
//! directory each, resumable, shardable over the machines of a cluster, and aggregated into
//! `sweep.csv` (one row per run) and `groups.csv` (mean ± standard error per grid point).

pub mod aggregate;
pub mod exec;
pub mod grid;
pub mod shard;
pub mod spec;

use crate::config::Config;

pub use aggregate::{
    aggregate, merge_shards, quantities, Completeness, GroupStats, RunRecord, QUANTITIES,
};
pub use exec::{execute, ExecReport};
pub use grid::{apply_overrides, expand_grid, parse_assignment};
pub use shard::{Shard, ShardChoice};
pub use spec::SweepSpec;

/// One run of a sweep: where it lives, which grid point and replicate it is, and its config
/// (seed included).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Directory name under `runs/`.
    pub name: String,
    /// Index of the run in the whole sweep (points × replicates, replicates innermost).
    pub index: usize,
    pub point: usize,
    pub replicate: usize,
    /// The grid values of this point, as `key = value` text pairs.
    pub params: Vec<(String, String)>,
    pub config: Config,
}

/// Seed of run `index` of a sweep with base seed `base`.
pub fn run_seed(base: u64, index: usize) -> u64 {
    crate::rng::derive_seed(base, 1_000 + index as u64)
}

/// Runs for `points` (each its grid values and config) × `replicates`, replicates innermost,
/// seeded from `base_seed` and the run's index.
pub fn plan(
    points: Vec<(Vec<(String, String)>, Config)>,
    replicates: usize,
    base_seed: u64,
) -> Vec<RunSpec> {
    let mut runs = Vec::with_capacity(points.len() * replicates);
    for (p, (params, config)) in points.into_iter().enumerate() {
        for r in 0..replicates {
            let index = p * replicates + r;
            let mut config = config.clone();
            config.seed = run_seed(base_seed, index);
            runs.push(RunSpec {
                name: format!("p{p:03}-r{r:02}"),
                index,
                point: p,
                replicate: r,
                params: params.clone(),
                config,
            });
        }
    }
    runs
}

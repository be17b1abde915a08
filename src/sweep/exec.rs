//! Running a sweep's runs in parallel, each in its own directory; complete runs are skipped and
//! unfinished ones resumed, so an interrupted sweep continues where it stopped.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use super::{RunSpec, Shard};
use crate::error::{FrothError, Result};
use crate::experiment::lock::{self, RunLock};
use crate::experiment::{self, output::is_complete, Hooks, Outcome, RunDir};
use crate::stop::Stop;

/// What a call of [`execute`] did.
#[derive(Debug, Default)]
pub struct ExecReport {
    /// Runs of the shard that were already complete.
    pub skipped: usize,
    /// Runs finished by this call (fresh or resumed).
    pub finished: usize,
    /// Runs stopped by the stop flag (checkpointed; run again to continue).
    pub interrupted: usize,
    /// Runs not begun because the stop flag was already set.
    pub not_started: usize,
    /// Runs another process was working on (name, its lock's note): left alone.
    pub busy: Vec<(String, String)>,
    /// Names of the runs done, in sweep order.
    pub done: Vec<String>,
    /// Runs that failed (name, error), in sweep order; only [`execute_all`] returns them.
    pub failed: Vec<(String, FrothError)>,
}

/// Directory of a run inside a sweep's output directory.
pub fn run_dir(out: &Path, run: &RunSpec) -> PathBuf {
    out.join("runs").join(&run.name)
}

/// A run directory must hold the run's own config (the same values), or the sweep file changed
/// under it.
fn check_same_config(dir: &Path, run: &RunSpec) -> Result<()> {
    let path = dir.join("config.toml");
    let text = std::fs::read_to_string(&path).map_err(|e| FrothError::Input {
        path: path.clone(),
        message: format!("cannot read: {e}"),
    })?;
    if !run
        .config
        .same_values_as(&text, &path.display().to_string())
    {
        return Err(FrothError::Input {
            path,
            message: "this run's config differs from what the sweep now asks for (the sweep file changed?); use another --out or remove the run directory".into(),
        });
    }
    Ok(())
}

impl ExecReport {
    /// Runs a stop request kept from finishing: interrupted, or not begun.
    pub fn stopped(&self) -> usize {
        self.interrupted + self.not_started
    }

    /// Takes the failed runs out of the report: the names of those that failed on bad input
    /// (a foam that cannot be built at its point, say), which a caller may count as data; any
    /// other failure (I/O) is returned as the error.
    pub fn take_bad_input_failures(&mut self) -> Result<Vec<String>> {
        let mut names = Vec::new();
        for (name, e) in std::mem::take(&mut self.failed) {
            if !e.is_bad_input() {
                return Err(e);
            }
            names.push(name);
        }
        Ok(names)
    }
}

enum Done {
    Skipped,
    Finished,
    Interrupted,
    NotStarted,
    /// Another process holds the run's lock (its note).
    Busy(String),
}

fn one(out: &Path, run: &RunSpec, stop: &Stop) -> Result<Done> {
    let dir = run_dir(out, run);
    std::fs::create_dir_all(&dir)
        .map_err(|e| FrothError::io(format!("cannot create {}", dir.display()), e))?;
    // Nothing in the directory is looked at, let alone changed, before its lock is ours.
    let lock = match RunLock::try_acquire(&dir)? {
        Ok(lock) => lock,
        Err(holder) => return Ok(Done::Busy(holder.0)),
    };
    let mut quiet = |_: &experiment::Progress| {};
    let hooks = Hooks {
        on_progress: &mut quiet,
        stop,
    };
    let outcome = if dir.join("config.toml").is_file() {
        check_same_config(&dir, run)?;
        if is_complete(&dir) {
            return Ok(Done::Skipped);
        }
        experiment::resume_dir(RunDir::open_locked(&dir, lock)?, hooks)?
    } else {
        // Killed before its config was written: nothing in it is worth keeping.
        clear_except_lock(&dir)?;
        // A foam that cannot start leaves no directory behind, as `froth run` does.
        let refused = |lock: RunLock, e| {
            drop(lock);
            let _ = std::fs::remove_dir(&dir);
            Err(e)
        };
        if run.config.is_3d() {
            let exp = match experiment::solid::Experiment3::new(&run.config) {
                Ok(exp) => exp,
                Err(e) => return refused(lock, e),
            };
            experiment::solid::start(RunDir::create_locked(&dir, lock)?, exp, hooks)?
        } else {
            let exp = match experiment::Experiment::new(&run.config) {
                Ok(exp) => exp,
                Err(e) => return refused(lock, e),
            };
            experiment::start(RunDir::create_locked(&dir, lock)?, exp, hooks)?
        }
    };
    Ok(match outcome {
        Outcome::Complete(_) | Outcome::Complete3(_) | Outcome::AlreadyComplete => Done::Finished,
        Outcome::Interrupted { .. } => Done::Interrupted,
    })
}

fn clear_except_lock(dir: &Path) -> Result<()> {
    let io = |e| FrothError::io(format!("cannot clear {}", dir.display()), e);
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let entry = entry.map_err(io)?;
        if entry.file_name() == lock::FILE_NAME {
            continue;
        }
        let path = entry.path();
        if entry.file_type().map_err(io)?.is_dir() {
            std::fs::remove_dir_all(&path).map_err(io)?;
        } else {
            std::fs::remove_file(&path).map_err(io)?;
        }
    }
    Ok(())
}

/// Runs the runs of `shard` on `jobs` threads into `out/runs/<name>`. `on_done` is told each
/// finished run's name, its rank, the shard's run count and its seconds. A failing run stops
/// no other; one error is returned as is, several together, one line each.
pub fn execute(
    runs: &[RunSpec],
    out: &Path,
    shard: Shard,
    jobs: usize,
    stop: &Stop,
    on_done: &(dyn Fn(&RunSpec, usize, usize, f64) + Sync),
) -> Result<ExecReport> {
    let mut report = execute_all(runs, out, shard, jobs, stop, on_done)?;
    let mut errors = std::mem::take(&mut report.failed);
    if errors.len() > 1 {
        let lines: Vec<String> = errors
            .iter()
            .map(|(n, e)| format!("run {n}: {e}"))
            .collect();
        return Err(FrothError::Input {
            path: out.to_path_buf(),
            message: format!("{} runs failed:\n{}", errors.len(), lines.join("\n")),
        });
    }
    match errors.pop() {
        Some((_, e)) => Err(e),
        None => Ok(report),
    }
}

/// As [`execute`], but failed runs are returned in the report (`failed`) instead of as an
/// error: for callers to whom a run that cannot start is a result (a foam too soft to hold
/// its bubbles together, say). Only the output directory being unusable is an error.
pub fn execute_all(
    runs: &[RunSpec],
    out: &Path,
    shard: Shard,
    jobs: usize,
    stop: &Stop,
    on_done: &(dyn Fn(&RunSpec, usize, usize, f64) + Sync),
) -> Result<ExecReport> {
    create_sweep_dir(out)?;
    let mine: Vec<&RunSpec> = runs.iter().filter(|r| shard.contains(r.index)).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| FrothError::io("cannot start worker threads", std::io::Error::other(e)))?;
    let counter = AtomicUsize::new(0);
    let total = mine.len();
    let results: Vec<(String, Result<Done>)> = pool.install(|| {
        mine.par_iter()
            .with_max_len(1)
            .map(|run| {
                if stop.requested() {
                    return (run.name.clone(), Ok(Done::NotStarted));
                }
                let started = Instant::now();
                let r = one(out, run, stop);
                if matches!(r, Ok(Done::Finished)) {
                    let k = counter.fetch_add(1, Ordering::SeqCst) + 1;
                    on_done(run, k, total, started.elapsed().as_secs_f64());
                }
                (run.name.clone(), r)
            })
            .collect()
    });
    let mut report = ExecReport::default();
    for (name, r) in results {
        match r {
            Ok(Done::Skipped) => {
                report.skipped += 1;
                report.done.push(name);
            }
            Ok(Done::Finished) => {
                report.finished += 1;
                report.done.push(name);
            }
            Ok(Done::Interrupted) => report.interrupted += 1,
            Ok(Done::NotStarted) => report.not_started += 1,
            Ok(Done::Busy(holder)) => report.busy.push((name, holder)),
            Err(e) => report.failed.push((name, e)),
        }
    }
    Ok(report)
}

/// Makes `out` a sweep's directory (with its `runs/`), refusing a run's own directory: its
/// `config.toml` would sit beside the sweep's tables and runs, and froth would take the
/// directory for one run.
pub fn create_sweep_dir(out: &Path) -> Result<()> {
    if out.join("config.toml").is_file() {
        return Err(FrothError::Input {
            path: out.to_path_buf(),
            message:
                "is a run directory (it holds config.toml); give the sweep a directory of its own"
                    .into(),
        });
    }
    std::fs::create_dir_all(out.join("runs"))
        .map_err(|e| FrothError::io(format!("cannot create {}", out.display()), e))
}

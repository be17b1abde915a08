//! `froth.run`, `froth.resume` and `froth.sweep`: what `froth run` and `froth sweep` do, into
//! run directories. The work runs on its own thread; this thread waits without the GIL,
//! answering Ctrl-C by stopping the work at its next MCS and checkpointing it, so the run or
//! sweep continues where it stopped when called again.

use std::path::PathBuf;
use std::sync::mpsc::{channel, RecvTimeoutError, Sender};
use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use froth::catalogue::types::CellTypeKey;
use froth::experiment::{self, Hooks, Outcome};
use froth::sweep::{aggregate, execute, Shard, SweepSpec};
use froth::{FrothError, Stop};

use crate::config::{config_from, dict_pairs};
use crate::interrupt::{Bar, SLICE};
use crate::py_err;

enum Message<T> {
    /// Done and total, for the progress bar.
    Progress(u64, u64),
    Done(froth::Result<T>),
}

/// Runs `job` on its own thread and waits for it without the GIL; Ctrl-C asks it to stop
/// (it checkpoints) and raises KeyboardInterrupt naming `out`, once it has.
fn in_background<T: Send + 'static>(
    py: Python<'_>,
    progress: bool,
    unit: &str,
    out: &std::path::Path,
    job: impl FnOnce(&Stop, &Sender<Message<T>>) -> froth::Result<T> + Send + 'static,
) -> PyResult<T> {
    let stop = Arc::new(Stop::new());
    let (tx, rx) = channel();
    // Waited on without the GIL, from a closure that must be Send.
    let rx = std::sync::Mutex::new(rx);
    let recv = |timeout: Option<std::time::Duration>| {
        let rx = rx.lock().unwrap_or_else(|p| p.into_inner());
        match timeout {
            Some(t) => rx.recv_timeout(t),
            None => rx.recv().map_err(|_| RecvTimeoutError::Disconnected),
        }
    };
    let worker = {
        let stop = Arc::clone(&stop);
        std::thread::spawn(move || {
            let result = job(&stop, &tx);
            let _ = tx.send(Message::Done(result));
        })
    };
    let mut bar: Option<Bar<'_>> = None;
    let finish = |bar: &Option<Bar<'_>>| bar.as_ref().map_or(Ok(()), Bar::close);
    loop {
        // Signals are checked after every message too: progress can come faster than SLICE.
        // The bar is Python code, where a pending Ctrl-C is raised (or any error of its own):
        // either stops the run as a signal would, never leaving it running unwatched.
        let mut raised = None;
        match py.detach(|| recv(Some(SLICE))) {
            Ok(Message::Progress(done, total)) => {
                if bar.is_none() {
                    match Bar::new(py, progress, total, unit) {
                        Ok(b) => bar = Some(b),
                        Err(e) => raised = Some(e),
                    }
                }
                if let (Some(b), None) = (&bar, &raised) {
                    raised = b.update(done).err();
                }
            }
            Ok(Message::Done(result)) => {
                let _ = worker.join();
                finish(&bar)?;
                return result.map_err(py_err);
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                let _ = worker.join();
                return Err(PyRuntimeError::new_err(
                    "the run's thread ended without a result",
                ));
            }
        }
        if let Some(interrupt) = raised.or_else(|| py.check_signals().err()) {
            stop.request_now();
            let stopped = py.detach(|| loop {
                match recv(None) {
                    Ok(Message::Done(r)) => break r.map(|_| ()),
                    Ok(Message::Progress(..)) => continue,
                    Err(_) => break Ok(()),
                }
            });
            let _ = worker.join();
            // A bar that failed once may fail again: the run's own outcome comes first.
            let _ = finish(&bar);
            stopped.map_err(py_err)?;
            if interrupt.is_instance_of::<PyKeyboardInterrupt>(py) {
                return Err(PyKeyboardInterrupt::new_err(format!(
                    "stopped at a checkpoint in {}; froth.resume (or `froth run --resume`) continues it",
                    out.display()
                )));
            }
            return Err(interrupt);
        }
    }
}

/// Runs `start` with hooks that send its progress to `tx` and stop on `stop`; a stopped run
/// has checkpointed, and the caller raises the interrupt.
fn with_hooks<T>(
    stop: &Stop,
    tx: &Sender<Message<T>>,
    start: impl FnOnce(Hooks) -> froth::Result<Outcome>,
) -> froth::Result<()> {
    let mut on_progress = |p: &experiment::Progress| {
        let _ = tx.send(Message::Progress(p.substep, p.substeps_total));
    };
    let hooks = Hooks {
        on_progress: &mut on_progress,
        stop,
    };
    start(hooks).map(|_| ())
}

/// Runs `config` into the run directory `out` exactly as `froth run` does (default
/// `runs/<UTC time to the millisecond>-seed<seed>`, claimed at once); returns the directory.
#[pyfunction]
#[pyo3(signature = (config = None, out = None, seed = None, progress = false))]
pub fn run_to_dir(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
    out: Option<PathBuf>,
    seed: Option<&Bound<'_, PyAny>>,
    progress: bool,
) -> PyResult<PathBuf> {
    let mut cfg = config_from(config)?.inner;
    if let Some(s) = seed.filter(|s| !s.is_none()) {
        cfg.seed = crate::unsigned(s, "seed", froth::bounds::SEED)?;
    }
    // As `froth run`: a default directory is claimed at once, so two runs never share one.
    let out = match out {
        Some(out) => out,
        None => froth::experiment::output::claim_run_dir(std::path::Path::new("runs"), cfg.seed)
            .map_err(crate::py_err)?,
    };
    let dir = out.clone();
    let unit = unit_of(&cfg);
    in_background(py, progress, unit, &out, move |stop, tx| {
        with_hooks(stop, tx, |hooks| experiment::run(&cfg, &dir, hooks))?;
        Ok(dir)
    })
}

fn unit_of(cfg: &froth::Config) -> &'static str {
    if cfg.protocol.kind == froth::config::ProtocolKind::Cycles {
        "sub-steps"
    } else {
        "measurements"
    }
}

/// Continues the stopped run in `dir` from its checkpoint, as `froth run --resume DIR` does
/// (a complete run is left as it is); returns the directory.
#[pyfunction]
#[pyo3(signature = (dir, progress = false))]
pub fn resume_dir(py: Python<'_>, dir: PathBuf, progress: bool) -> PyResult<PathBuf> {
    let out = dir.clone();
    in_background(py, progress, "measurements", &dir, move |stop, tx| {
        with_hooks(stop, tx, |hooks| experiment::resume(&out, hooks))?;
        Ok(out)
    })
}

/// Runs the sweep file `spec` into `out` (default `sweeps/<file stem>`) on `jobs` threads
/// (default: every core), as `froth sweep` does: complete runs are kept, stopped ones
/// continued, and `sweep.csv` / `groups.csv` written. `set` overrides keys of every run.
#[pyfunction]
#[pyo3(signature = (spec, out = None, jobs = None, set = None, progress = false))]
pub fn sweep_to_dir(
    py: Python<'_>,
    spec: PathBuf,
    out: Option<PathBuf>,
    jobs: Option<&Bound<'_, PyAny>>,
    set: Option<&Bound<'_, PyDict>>,
    progress: bool,
) -> PyResult<PathBuf> {
    let jobs = match jobs.filter(|j| !j.is_none()) {
        Some(j) => Some(crate::unsigned(j, "jobs", froth::bounds::JOBS)? as usize),
        None => None,
    };
    let mut sweep = SweepSpec::from_file(&spec).map_err(py_err)?;
    if let Some(set) = set {
        sweep
            .add_command_line_sets(&dict_pairs(set)?)
            .map_err(py_err)?;
    }
    let runs = sweep.runs().map_err(py_err)?;
    let out = out.unwrap_or_else(|| {
        let stem = spec
            .file_stem()
            .map_or_else(|| "sweep".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("sweeps").join(stem)
    });
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let keys = sweep.keys();
    let dir = out.clone();
    in_background(py, progress, "runs", &out, move |stop, tx| {
        let tx = std::sync::Mutex::new(tx.clone());
        let report = execute(&runs, &dir, Shard::WHOLE, jobs, stop, &|_, k, n, _| {
            if let Ok(tx) = tx.lock() {
                let _ = tx.send(Message::Progress(k as u64, n as u64));
            }
        })?;
        aggregate(&runs, &keys, &dir)?;
        if !report.busy.is_empty() {
            let names: Vec<&str> = report.busy.iter().map(|(n, _)| n.as_str()).collect();
            return Err(FrothError::Input {
                path: dir.clone(),
                message: format!(
                    "runs {} are worked on by another froth process; left untouched",
                    names.join(", ")
                ),
            });
        }
        Ok(dir)
    })
}

/// The type of every cell of the run in `dir`, by id, from its `cell_types.npy` (checked as
/// `froth plot` and `froth view` check it: 1-D uint8, entry 0 the medium, no type the run does
/// not declare); None for a run without cell types, or one whose file is not written yet.
#[pyfunction]
pub fn cell_types_of(py: Python<'_>, dir: PathBuf) -> PyResult<Option<Bound<'_, PyArray1<u8>>>> {
    let config = froth::Config::from_file(&dir.join("config.toml")).map_err(py_err)?;
    let key = CellTypeKey::read(&dir, &config).map_err(py_err)?;
    Ok(key.map(|k| PyArray1::from_vec(py, k.cells)))
}

/// The catalogue of the run or sweep directory `dir` (`froth::catalogue`), as the JSON text
/// `froth view` sends: its figures with their data, colourings and notes.
#[pyfunction]
pub fn catalogue_json(dir: PathBuf) -> PyResult<String> {
    let catalogue = froth::catalogue::of_dir(&dir).map_err(py_err)?;
    Ok(catalogue.to_json().to_string())
}

/// Draws the figures of the run or sweep directory `dir` into `out` (default `dir/plots`), as
/// `froth plot` does; returns the files written.
#[pyfunction]
#[pyo3(signature = (dir, out = None))]
pub fn plot_dir(py: Python<'_>, dir: PathBuf, out: Option<PathBuf>) -> PyResult<Vec<PathBuf>> {
    let out = out.unwrap_or_else(|| dir.join("plots"));
    py.detach(|| froth::plot::run::plot_run(&dir, &out))
        .map_err(py_err)
}

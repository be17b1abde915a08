//! The runs `froth view` serves: found on disk once at start, then read afresh on every
//! request (a run still going gains rows and snapshots). Only the fixed file names of a run
//! directory and the snapshot files its listing holds are ever opened.

use std::path::{Path, PathBuf};

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use serde_json::{json, Value};

use crate::catalogue::columns::{columns, Brief};
use crate::catalogue::sweep::{is_sweep, of_sweep, Groups};
use crate::catalogue::RunKind;
use crate::error::{FrothError, Result};
use crate::experiment::output::TIMESERIES;

/// One run directory.
#[derive(Debug, Clone)]
pub struct Run {
    pub root: PathBuf,
    /// The path as the user would write it (the argument, joined with what was found in it).
    pub name: String,
    /// The sweep directory holding it, an index into [`Listing::sweeps`].
    pub sweep: Option<usize>,
}

/// A sweep's output directory among the runs served (it holds `groups.csv`).
#[derive(Debug, Clone)]
pub struct SweepDir {
    pub root: PathBuf,
    pub name: String,
    /// Its grid keys, read once at start (the run list's first columns for its runs).
    pub keys: Vec<String>,
}

/// Everything `froth view` serves in runs mode, with the figures it has drawn, kept while the
/// files they came from stay the same.
#[derive(Debug, Default)]
pub struct Listing {
    pub runs: Vec<Run>,
    pub sweeps: Vec<SweepDir>,
    figures: Mutex<HashMap<usize, (FilesSeen, Arc<Value>)>>,
}

/// What a run's figures were drawn from: the sizes of the files they read.
type FilesSeen = Vec<Option<u64>>;

fn files_seen(run: &Run) -> FilesSeen {
    let size = |name: &str| std::fs::metadata(run.root.join(name)).ok().map(|m| m.len());
    let mut seen: FilesSeen = [
        "config.toml",
        TIMESERIES,
        "summary.json",
        "msd.csv",
        "meta.json",
        crate::io::cell_types::FILE_NAME,
    ]
    .iter()
    .map(|n| size(n))
    .collect();
    seen.push(Some(snapshots(run).len() as u64));
    seen
}

impl Listing {
    pub fn len(&self) -> usize {
        self.runs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }

    /// The catalogue of run `index` as the page reads it, drawn again only when its files
    /// changed.
    pub fn figures(&self, index: usize) -> Result<Arc<Value>> {
        let run = &self.runs[index];
        let seen = files_seen(run);
        if let Some((s, v)) = self.lock().get(&index) {
            if *s == seen {
                return Ok(v.clone());
            }
        }
        let value = Arc::new(crate::catalogue::of_dir(&run.root)?.to_json());
        self.lock().insert(index, (seen, value.clone()));
        Ok(value)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<usize, (FilesSeen, Arc<Value>)>> {
        self.figures.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The sweeps, each with its `groups.csv` read now, its figures and its runs.
    pub fn sweeps_json(&self) -> Value {
        Value::Array(
            self.sweeps
                .iter()
                .enumerate()
                .map(|(i, sweep)| {
                    let runs: Vec<usize> = self
                        .runs
                        .iter()
                        .enumerate()
                        .filter(|(_, r)| r.sweep == Some(i))
                        .map(|(k, _)| k)
                        .collect();
                    match Groups::read(&sweep.root) {
                        Ok(g) => json!({
                            "index": i,
                            "name": sweep.name,
                            "keys": g.keys,
                            "quantities": g.quantities,
                            "rows": g.rows.iter().map(|row| {
                                g.header.iter().zip(row).map(|(h, v)| {
                                    let value = if v.is_empty() { Value::Null } else { v.parse::<f64>().map_or(json!(v), |x| json!(x)) };
                                    (h.clone(), value)
                                }).collect::<serde_json::Map<_, _>>()
                            }).collect::<Vec<_>>(),
                            "runs": runs,
                            "figures": of_sweep(&g).to_json(),
                        }),
                        Err(e) => json!({
                            "index": i, "name": sweep.name, "keys": sweep.keys, "quantities": [],
                            "rows": [], "runs": runs, "error": e.to_string(),
                            "figures": crate::catalogue::Catalogue::default().to_json(),
                        }),
                    }
                })
                .collect(),
        )
    }
}

/// The files of a run that may be served, by route name.
pub const FILES: [(&str, &str, &str); 5] = [
    ("config", "config.toml", "text/plain; charset=utf-8"),
    ("summary", "summary.json", "application/json"),
    ("meta", "meta.json", "application/json"),
    ("timeseries", TIMESERIES, "text/csv; charset=utf-8"),
    // A flow run's fields on their boxes (the player draws them over the foam).
    ("flow", "flow.csv", "text/csv; charset=utf-8"),
];

fn is_run(dir: &Path) -> bool {
    dir.join("config.toml").is_file()
}

/// Subdirectories of `dir`, sorted by name (unreadable ones left out).
fn subdirs(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|it| {
            it.flatten()
                .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
                .map(|e| e.path())
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

/// The run directories at `dir` or up to `depth` levels under it, by name (a run's own
/// subdirectories are not looked into).
fn find_runs(dir: &Path, depth: usize, runs: &mut Vec<PathBuf>) {
    if is_run(dir) {
        runs.push(dir.to_path_buf());
    } else if depth > 0 {
        for child in subdirs(dir) {
            find_runs(&child, depth - 1, runs);
        }
    }
}

/// The sweep directory holding the run in `root`: `<sweep>/runs/<run>`.
fn sweep_of(root: &Path) -> Option<&Path> {
    root.parent().and_then(Path::parent).filter(|p| is_sweep(p))
}

/// The runs of `paths`: each a run directory (it holds `config.toml`), or a directory holding
/// runs up to three levels down (a sweep's output, `<sweep>/runs/<run>`, a folder of
/// sweeps).
pub fn discover(paths: &[PathBuf]) -> Result<Listing> {
    let mut runs = Vec::new();
    for path in paths {
        let bad = |message: &str| FrothError::Input {
            path: path.clone(),
            message: message.into(),
        };
        if !path.exists() {
            return Err(bad("does not exist"));
        }
        if !path.is_dir() {
            return Err(bad(
                "is not a directory (give a run directory or a sweep's)",
            ));
        }
        let before = runs.len();
        find_runs(path, 3, &mut runs);
        if runs.len() == before {
            return Err(bad(
                "not a froth run directory (no config.toml), nor a directory holding any up to three levels down",
            ));
        }
    }
    // The same run given twice (or inside a sweep given too) is listed once.
    let mut seen = std::collections::HashSet::new();
    let mut sweeps: Vec<SweepDir> = Vec::new();
    let runs =
        runs.into_iter()
            .filter(|r| seen.insert(r.canonicalize().unwrap_or_else(|_| r.clone())))
            .map(|root| {
                let sweep = sweep_of(&root).map(|parent| {
                    match sweeps.iter().position(|s| s.root == parent) {
                        Some(i) => i,
                        None => {
                            sweeps.push(SweepDir {
                                root: parent.to_path_buf(),
                                name: parent.display().to_string(),
                                keys: Groups::read(parent).map(|g| g.keys).unwrap_or_default(),
                            });
                            sweeps.len() - 1
                        }
                    }
                });
                Run {
                    name: root.display().to_string(),
                    root,
                    sweep,
                }
            })
            .collect();
    Ok(Listing {
        runs,
        sweeps,
        figures: Mutex::default(),
    })
}

/// A snapshot lattice of a run: `snapshots/lattice_<mcs>.npy`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Snapshot {
    pub name: String,
    pub mcs: u64,
    pub path: PathBuf,
}

/// The run's snapshot lattices, by MCS: regular files only (no links), named as froth names
/// them.
pub fn snapshots(run: &Run) -> Vec<Snapshot> {
    let dir = run.root.join("snapshots");
    let mut out: Vec<Snapshot> = std::fs::read_dir(&dir)
        .map(|it| {
            it.flatten()
                .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
                .filter_map(|e| {
                    let name = e.file_name().into_string().ok()?;
                    let mcs = name
                        .strip_prefix("lattice_")?
                        .strip_suffix(".npy")
                        .and_then(super::target::digits)?;
                    Some(Snapshot {
                        name,
                        mcs,
                        path: e.path(),
                    })
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort_by_key(|s| s.mcs);
    out
}

/// The snapshot of `run` whose file is called `name`, if its listing holds one.
pub fn snapshot_named(run: &Run, name: &str) -> Option<Snapshot> {
    snapshots(run).into_iter().find(|s| s.name == name)
}

/// The run's line in the list: its kind and the catalogue's columns for it (a sweep's grid
/// keys first), its seed, how far it got and its snapshots.
pub fn info(index: usize, run: &Run, listing: &Listing) -> Value {
    let brief = Brief::read(&run.root);
    let keys = run
        .sweep
        .map_or(&[][..], |i| listing.sweeps[i].keys.as_slice());
    let kind = brief.config.as_ref().map(RunKind::of);
    let complete = brief.complete;
    let snapshots = snapshots(run);
    let last_mcs = brief
        .rows
        .as_ref()
        .and_then(|(_, last)| last.get("mcs").copied().flatten());
    let c = brief.config.as_ref();
    json!({
        "index": index,
        "name": run.name,
        "complete": complete,
        "kind": kind.map(RunKind::key),
        "kind_label": kind.map_or("not readable by this froth", RunKind::label),
        "group": run.sweep.map(|i| listing.sweeps[i].name.clone()),
        "seed": brief.seed,
        "protocol": c.map(|c| crate::io::names::variant_name(&c.protocol.kind)),
        "mcs": if complete { brief.summary.as_ref().map(|s| s.mcs) } else { last_mcs.map(|m| m as u64) },
        "snapshots": snapshots.len(),
        "last_snapshot_mcs": snapshots.last().map(|s| s.mcs),
        "boundary_y": c.map(|c| crate::io::names::variant_name(&c.model.boundary_y)),
        "targets": c.map(|c| crate::io::names::variant_name(&c.foam.targets)),
        "bubble_area": c.map(|c| c.foam.bubble_area),
        "columns": kind.map_or_else(Vec::new, |k| columns(k, &brief, keys).iter().map(|c| c.to_json()).collect()),
    })
}

//! The runs `froth view` serves: found on disk once at start, then read afresh on every
//! request (a run still going gains rows and snapshots). Only the fixed file names of a run
//! directory and the snapshot files its listing holds are ever opened.

use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::error::{FrothError, Result};
use crate::experiment::output::{is_complete, TIMESERIES};

/// One run directory.
#[derive(Debug, Clone)]
pub struct Run {
    pub root: PathBuf,
    /// The path as the user would write it (the argument, joined with what was found in it).
    pub name: String,
}

/// The files of a run that may be served, by route name.
pub const FILES: [(&str, &str, &str); 4] = [
    ("config", "config.toml", "text/plain; charset=utf-8"),
    ("summary", "summary.json", "application/json"),
    ("meta", "meta.json", "application/json"),
    ("timeseries", TIMESERIES, "text/csv; charset=utf-8"),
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

/// The runs of `paths`: each a run directory (it holds `config.toml`), or a directory holding
/// runs one or two levels down (a sweep's output, a folder of sweeps).
pub fn discover(paths: &[PathBuf]) -> Result<Vec<Run>> {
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
        if is_run(path) {
            runs.push(path.clone());
        } else {
            for child in subdirs(path) {
                if is_run(&child) {
                    runs.push(child);
                } else {
                    runs.extend(subdirs(&child).into_iter().filter(|g| is_run(g)));
                }
            }
        }
        if runs.len() == before {
            return Err(bad(
                "not a froth run directory (no config.toml), nor a directory holding any one or two levels down",
            ));
        }
    }
    // The same run given twice (or inside a sweep given too) is listed once.
    let mut seen = std::collections::HashSet::new();
    Ok(runs
        .into_iter()
        .filter(|r| seen.insert(r.canonicalize().unwrap_or_else(|_| r.clone())))
        .map(|root| Run {
            name: root.display().to_string(),
            root,
        })
        .collect())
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

/// The value of `[section] key` in a TOML table.
fn toml_at<'a>(t: &'a toml::Table, section: &str, key: &str) -> Option<&'a toml::Value> {
    t.get(section)?.as_table()?.get(key)
}

fn toml_json(v: Option<&toml::Value>) -> Value {
    match v {
        Some(toml::Value::Integer(i)) => json!(i),
        Some(toml::Value::Float(f)) => json!(f),
        Some(toml::Value::String(s)) => json!(s),
        Some(toml::Value::Boolean(b)) => json!(b),
        Some(other) => json!(other.to_string()),
        None => Value::Null,
    }
}

/// The fields of the last whole row of a CSV file that may still be growing, by header name:
/// read from its first line and its last 64 KiB, however long it is.
fn last_row(path: &Path) -> Option<serde_json::Map<String, Value>> {
    let mut file = std::fs::File::open(path).ok()?;
    let mut head = vec![0u8; 4096];
    let n = file.read(&mut head).ok()?;
    head.truncate(n);
    let header = std::str::from_utf8(&head[..head.iter().position(|&b| b == b'\n')?]).ok()?;
    let len = file.metadata().ok()?.len();
    file.seek(SeekFrom::Start(len.saturating_sub(65536))).ok()?;
    let mut tail = Vec::new();
    file.read_to_end(&mut tail).ok()?;
    let tail = std::str::from_utf8(&tail).ok()?;
    // Only whole lines: the last may still be being written.
    let whole = &tail[..tail.rfind('\n')?];
    let line = whole.rsplit('\n').next()?;
    if line == header {
        return None;
    }
    let fields: Vec<&str> = line.split(',').collect();
    let names: Vec<&str> = header.split(',').collect();
    if fields.len() != names.len() {
        return None;
    }
    Some(
        names
            .into_iter()
            .zip(fields)
            .map(|(k, v)| {
                let value = v.parse::<f64>().ok().map_or(json!(v), |x| json!(x));
                (k.to_string(), value)
            })
            .collect(),
    )
}

/// The run's line in the list: key parameters from `config.toml`, results from
/// `summary.json` (a finished run) or the last row of `timeseries.csv` (one still going).
pub fn info(index: usize, run: &Run) -> Value {
    let text = std::fs::read_to_string(run.root.join("config.toml")).unwrap_or_default();
    let (seed, rest) = crate::config::split_seed(&text);
    let config: toml::Table = rest.parse().unwrap_or_default();
    let c = |section: &str, key: &str| toml_json(toml_at(&config, section, key));
    let summary: Value = std::fs::read(run.root.join("summary.json"))
        .ok()
        .and_then(|b| serde_json::from_slice(&b).ok())
        .unwrap_or(Value::Null);
    let last = last_row(&run.root.join(TIMESERIES)).unwrap_or_default();
    let from_last = |k: &str| last.get(k).cloned().unwrap_or(Value::Null);
    let complete = is_complete(&run.root);
    let snapshots = snapshots(run);
    json!({
        "index": index,
        "name": run.name,
        "complete": complete,
        "seed": seed,
        "protocol": c("protocol", "kind"),
        "temperature": c("protocol", "temperature"),
        "max_angle_deg": c("protocol", "max_angle_deg"),
        "cycles": c("protocol", "cycles"),
        "hot_mcs": c("protocol", "hot_mcs"),
        "cold_mcs": c("protocol", "cold_mcs"),
        "bubbles_x": c("foam", "bubbles_x"),
        "bubbles_y": c("foam", "bubbles_y"),
        "bubble_area": c("foam", "bubble_area"),
        "targets": c("foam", "targets"),
        "area_ratio": c("cavity", "area_ratio"),
        "lambda_bubble": c("model", "lambda_bubble"),
        "boundary_y": c("model", "boundary_y"),
        "mcs": if complete { summary["mcs"].clone() } else { from_last("mcs") },
        "tau_mcs": summary["tau_mcs"],
        "tau_cycles": summary["tau_cycles"],
        "r2": summary["r2"],
        "eccentricity_initial": summary["eccentricity_initial"],
        "eccentricity_final": if complete { summary["eccentricity_final"].clone() } else { from_last("eccentricity") },
        "snapshots": snapshots.len(),
        "last_snapshot_mcs": snapshots.last().map(|s| s.mcs),
    })
}

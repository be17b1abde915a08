//! The run directory and what is written into it. Every file is written atomically; `meta.json`
//! is written last and marks the run complete.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::analysis::{analyse, Analysis};
use super::lock::{self, RunLock};
use super::tracks::TrackPoint;
use super::types::{is_type_column, timeseries_csv, TypeColumns, TypesSummary};
use super::{Experiment, Row};
use crate::config::{render_toml, Config};
use crate::error::{FrothError, Result};
use crate::io::atomic::remove_temporaries;
use crate::io::cell_types;
use crate::io::{csv_bytes, image::foam_png, json_bytes, npy::encode_labels, write_atomic};
use crate::measure::cell_stats;

/// The git revision the binary was built from, if known.
pub const GIT_REVISION: Option<&str> = option_env!("FROTH_GIT_REVISION");

pub struct RunDir {
    root: PathBuf,
    /// Held for as long as this process works on the run (released when dropped).
    _lock: RunLock,
}

impl RunDir {
    /// Creates the directory (and `snapshots/`) and locks it; refuses one that holds files
    /// already, or that another process has locked.
    pub fn create(root: &Path) -> Result<Self> {
        if root.exists() {
            check_empty(root, false)?;
        }
        std::fs::create_dir_all(root)
            .map_err(|e| FrothError::io(format!("cannot create {}", root.display()), e))?;
        let lock = RunLock::acquire(root)?;
        Self::create_locked(root, lock)
    }

    /// [`create`](Self::create) in the existing directory `root`, whose lock the caller holds.
    pub fn create_locked(root: &Path, lock: RunLock) -> Result<Self> {
        check_empty(root, true)?;
        let snapshots = root.join("snapshots");
        std::fs::create_dir_all(&snapshots)
            .map_err(|e| FrothError::io(format!("cannot create {}", snapshots.display()), e))?;
        Ok(Self {
            root: root.to_path_buf(),
            _lock: lock,
        })
    }

    /// An existing run directory, for `--resume`, locked; temporaries of a killed writer are
    /// removed.
    pub fn open(root: &Path) -> Result<Self> {
        if !root.join("config.toml").is_file() {
            return Err(not_a_run(root));
        }
        let lock = RunLock::acquire(root)?;
        Self::open_locked(root, lock)
    }

    /// [`open`](Self::open) with the lock already held by the caller.
    pub fn open_locked(root: &Path, lock: RunLock) -> Result<Self> {
        if !root.join("config.toml").is_file() {
            return Err(not_a_run(root));
        }
        remove_temporaries(root);
        remove_temporaries(&root.join("snapshots"));
        Ok(Self {
            root: root.to_path_buf(),
            _lock: lock,
        })
    }

    /// True once `meta.json` says the run finished.
    pub fn is_complete(&self) -> bool {
        is_complete(&self.root)
    }

    /// The checkpoint is only needed while a run is unfinished.
    pub fn remove_checkpoint(&self) {
        let _ = std::fs::remove_file(self.root.join(super::checkpoint::FILE_NAME));
    }

    pub fn path(&self) -> &Path {
        &self.root
    }

    pub fn write_config(&self, config: &Config) -> Result<()> {
        write_atomic(
            &self.root.join("config.toml"),
            render_toml(config).as_bytes(),
        )
    }

    /// `cell_types.npy`, the type of every cell by id, when the run declares cell types (the
    /// study's bubbles and cavity have none: their runs write exactly the files they did).
    /// Cells never change type, so it is written once, at the start.
    pub fn write_cell_types(&self, exp: &Experiment) -> Result<()> {
        if exp.config.types.cells.is_empty() {
            return Ok(());
        }
        write_atomic(
            &self.root.join(cell_types::FILE_NAME),
            &cell_types::encode_cell_types(exp.sim.cells.kinds())?,
        )
    }

    pub fn write_summary(&self, summary: &Summary) -> Result<()> {
        write_atomic(&self.root.join("summary.json"), &json_bytes(summary)?)
    }

    pub fn write_meta(&self, meta: &Meta) -> Result<()> {
        write_atomic(&self.root.join("meta.json"), &json_bytes(meta)?)
    }

    /// Lattice `.npy`, cell table `.csv` and foam `.png` at the current MCS.
    pub fn write_snapshot(&self, exp: &Experiment) -> Result<()> {
        self.write_snapshot_files(&snapshot_files(exp)?)
    }

    /// Writes snapshot files made earlier by [`snapshot_files`] into `snapshots/`.
    pub fn write_snapshot_files(&self, files: &[(String, Vec<u8>)]) -> Result<()> {
        let dir = self.root.join("snapshots");
        for (name, bytes) in files {
            write_atomic(&dir.join(name), bytes)?;
        }
        Ok(())
    }
}

/// A snapshot's files at the current MCS, named as in `snapshots/`: the lattice `.npy`, the
/// cell table `.csv` and the foam `.png` (kept in memory by a simulation without a run
/// directory, written when it is saved).
pub fn snapshot_files(exp: &Experiment) -> Result<Vec<(String, Vec<u8>)>> {
    let sim = &exp.sim;
    let mcs = sim.mcs;
    let (w, h) = (sim.grid.width(), sim.grid.height());
    let scale = exp.config.output.png_scale as usize;
    Ok(vec![
        (
            format!("lattice_{mcs}.npy"),
            encode_labels(&sim.grid.interior(), w, h)?,
        ),
        (
            format!("cells_{mcs}.csv"),
            csv_bytes(&cell_stats(&sim.grid, &sim.cells))?,
        ),
        (
            format!("foam_{mcs}.png"),
            foam_png(&sim.grid, &sim.cells, scale)?,
        ),
    ])
}

/// A CSV file of a running experiment, appended as rows are made so that checkpoints cost the
/// same however long the run is: each row is written as it is made (a reader sees it at once),
/// the file is synced at checkpoints, and a checkpoint records the file's length then. A
/// resume cuts the file back to that length: rows written after the checkpoint are made
/// again, byte for byte.
pub struct CsvLog {
    path: PathBuf,
    file: File,
    /// Bytes in the file, all of them whole rows.
    len: u64,
}

impl CsvLog {
    /// A new file at `path` holding `bytes`; any old one is replaced.
    pub fn create(path: PathBuf, bytes: &[u8]) -> Result<Self> {
        write_atomic(&path, bytes)?;
        let file = OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| FrothError::io(format!("cannot open {}", path.display()), e))?;
        Ok(Self {
            path,
            file,
            len: bytes.len() as u64,
        })
    }

    /// Reopens the file at `path` at a checkpoint that recorded `len` bytes: it is cut back
    /// to them.
    pub fn reopen(path: PathBuf, len: u64) -> Result<Self> {
        let bad = |message: String| FrothError::Input {
            path: path.clone(),
            message,
        };
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .open(&path)
            .map_err(|e| bad(format!("cannot open the run's file: {e}")))?;
        let actual = file
            .metadata()
            .map_err(|e| FrothError::io(format!("cannot read {}", path.display()), e))?
            .len();
        if actual < len {
            return Err(bad(format!(
                "holds {actual} bytes, but the checkpoint was taken at {len}: the file was cut short after the checkpoint, so the run cannot continue"
            )));
        }
        let io = |e| {
            FrothError::io(
                format!("cannot cut {} back to its checkpoint", path.display()),
                e,
            )
        };
        file.set_len(len).map_err(io)?;
        file.sync_all().map_err(io)?;
        let file = OpenOptions::new().append(true).open(&path).map_err(io)?;
        Ok(Self { path, file, len })
    }

    pub fn append(&mut self, bytes: &[u8]) -> Result<()> {
        self.file
            .write_all(bytes)
            .map_err(|e| FrothError::io(format!("cannot write {}", self.path.display()), e))?;
        self.len += bytes.len() as u64;
        Ok(())
    }

    /// Makes every row written so far durable (before a checkpoint claims them).
    pub fn sync(&mut self) -> Result<()> {
        self.file
            .sync_data()
            .map_err(|e| FrothError::io(format!("cannot sync {}", self.path.display()), e))
    }

    /// Bytes in the file.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the file is empty (a log starts with its header, so never).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// `timeseries.csv` of a running experiment (a [`CsvLog`] of its rows).
pub struct Timeseries {
    log: CsvLog,
    /// Rows of the experiment already in the file.
    rows: usize,
    /// The type columns after the rows' own, in a run that declares cell types.
    types: Option<TypeColumns>,
}

impl Timeseries {
    /// A new `timeseries.csv` in `root` holding the header and `rows` (with the type columns
    /// `types` of a typed run); any old one is replaced.
    pub fn create(root: &Path, rows: &[Row], types: Option<TypeColumns>) -> Result<Self> {
        let bytes = timeseries_csv(rows, types.as_ref(), true)?;
        let log = CsvLog::create(root.join(TIMESERIES), &bytes)?;
        Ok(Self {
            log,
            rows: rows.len(),
            types,
        })
    }

    /// Reopens the `timeseries.csv` of `root` at a checkpoint that recorded `len` bytes: the
    /// file is cut back to them, and its rows are returned.
    pub fn reopen(root: &Path, len: u64, types: Option<TypeColumns>) -> Result<(Self, Vec<Row>)> {
        let path = root.join(TIMESERIES);
        let log = CsvLog::reopen(path.clone(), len)?;
        let rows = read_rows(root)?;
        // A run begun by an older froth has fewer columns: it goes on with today's, the rows
        // so far rewritten with them (the new columns at their defaults).
        let header = |bytes: &[u8]| bytes.split(|&b| b == b'\n').next().map(<[u8]>::to_vec);
        let mut first = Vec::new();
        let file = File::open(&path)
            .map_err(|e| FrothError::io(format!("cannot read {}", path.display()), e))?;
        std::io::BufRead::read_until(&mut std::io::BufReader::new(file), b'\n', &mut first)
            .map_err(|e| FrothError::io(format!("cannot read {}", path.display()), e))?;
        if !rows.is_empty()
            && header(&first) != header(&timeseries_csv(&rows[..1], types.as_ref(), true)?)
        {
            return Ok((Self::create(root, &rows, types)?, rows));
        }
        let series = Self {
            log,
            rows: rows.len(),
            types,
        };
        Ok((series, rows))
    }

    /// Writes the rows of `rows` not yet in the file (those past the last call's).
    pub fn append(&mut self, rows: &[Row]) -> Result<()> {
        if rows.len() <= self.rows {
            return Ok(());
        }
        let bytes = timeseries_csv(&rows[self.rows..], self.types.as_ref(), false)?;
        self.log.append(&bytes)?;
        self.rows = rows.len();
        Ok(())
    }
}

/// A log's `sync`, `len` and `is_empty` are the file's.
impl std::ops::Deref for Timeseries {
    type Target = CsvLog;
    fn deref(&self) -> &CsvLog {
        &self.log
    }
}

impl std::ops::DerefMut for Timeseries {
    fn deref_mut(&mut self) -> &mut CsvLog {
        &mut self.log
    }
}

/// Name of the bubble tracks file inside a run directory.
pub const TRACKS: &str = "tracks.csv";

/// `tracks.csv` of a running experiment: a [`CsvLog`] of [`TrackPoint`]s.
pub struct Tracks {
    log: CsvLog,
}

impl Tracks {
    /// A new `tracks.csv` in `root` holding its header and `points`.
    pub fn create(root: &Path, points: &[TrackPoint]) -> Result<Self> {
        let mut bytes = TRACKS_HEADER.as_bytes().to_vec();
        bytes.extend(crate::io::csv_bytes_without_header(points)?);
        Ok(Self {
            log: CsvLog::create(root.join(TRACKS), &bytes)?,
        })
    }

    /// Reopens the `tracks.csv` of `root` cut back to `len` bytes.
    pub fn reopen(root: &Path, len: u64) -> Result<Self> {
        Ok(Self {
            log: CsvLog::reopen(root.join(TRACKS), len)?,
        })
    }

    pub fn append(&mut self, points: &[TrackPoint]) -> Result<()> {
        if points.is_empty() {
            return Ok(());
        }
        self.log
            .append(&crate::io::csv_bytes_without_header(points)?)
    }
}

impl std::ops::Deref for Tracks {
    type Target = CsvLog;
    fn deref(&self) -> &CsvLog {
        &self.log
    }
}

impl std::ops::DerefMut for Tracks {
    fn deref_mut(&mut self) -> &mut CsvLog {
        &mut self.log
    }
}

/// The header line of `tracks.csv` (a run with no bubble still has it).
const TRACKS_HEADER: &str = "mcs,id,x,y,affine_x,area,sides,boundary\n";

/// The track points of the run in `root`.
pub fn read_tracks(root: &Path) -> Result<Vec<TrackPoint>> {
    let path = root.join(TRACKS);
    let bad = |message: String| FrothError::Input {
        path: path.clone(),
        message,
    };
    let file = File::open(&path).map_err(|e| bad(format!("cannot read: {e}")))?;
    csv::Reader::from_reader(std::io::BufReader::new(file))
        .deserialize()
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| bad(format!("unreadable track point: {e}")))
}

/// Name of the timeseries file inside a run directory.
pub const TIMESERIES: &str = "timeseries.csv";

fn not_a_run(root: &Path) -> FrothError {
    FrothError::Input {
        path: root.to_path_buf(),
        message: "not a froth run directory (no config.toml)".into(),
    }
}

/// A new run needs an empty directory (but for its lock, when `locked`).
fn check_empty(root: &Path, locked: bool) -> Result<()> {
    let occupied = std::fs::read_dir(root)
        .map_err(|e| FrothError::io(format!("cannot read {}", root.display()), e))?
        .flatten()
        .any(|e| !(locked && e.file_name() == lock::FILE_NAME));
    if occupied {
        let message = if is_complete(root) {
            "output directory holds a complete run already (its meta.json says so); choose another --out, or remove it to run it again".to_string()
        } else if root.join("config.toml").is_file() {
            format!(
                "output directory holds an unfinished run; continue it with `froth run --resume {}`, or choose another --out",
                root.display()
            )
        } else {
            "output directory exists and is not empty; choose another --out or remove it".into()
        };
        return Err(FrothError::Input {
            path: root.to_path_buf(),
            message,
        });
    }
    Ok(())
}

/// A new run directory `parent/<UTC time to the millisecond>-seed<seed>` (e.g.
/// `runs/20261218-135713.482-seed1`), created here so that no other run takes it, another
/// process started in the same millisecond included: a name already taken gets `-2`, `-3`, …
pub fn claim_run_dir(parent: &Path, seed: u64) -> Result<PathBuf> {
    std::fs::create_dir_all(parent)
        .map_err(|e| FrothError::io(format!("cannot create {}", parent.display()), e))?;
    let base = format!("{}-seed{seed}", crate::io::clock::utc_stamp_millis());
    let mut n = 1;
    loop {
        let dir = if n == 1 {
            parent.join(&base)
        } else {
            parent.join(format!("{base}-{n}"))
        };
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => n += 1,
            Err(e) => {
                return Err(FrothError::io(
                    format!("cannot create {}", dir.display()),
                    e,
                ))
            }
        }
    }
}

/// Whether the run directory `root` holds a finished run (its `meta.json` says complete).
pub fn is_complete(root: &Path) -> bool {
    std::fs::read(root.join("meta.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .is_some_and(|v| v["complete"] == serde_json::Value::Bool(true))
}

/// Whether `root` holds a complete run of exactly `config` (running it again would give the
/// same bytes); a complete run of another config is an error naming the first key where they
/// differ.
pub fn holds_complete_run(root: &Path, config: &Config) -> Result<bool> {
    if !is_complete(root) {
        return Ok(false);
    }
    match config_difference(root, config) {
        None => Ok(true),
        Some(key) => Err(FrothError::Input {
            path: root.to_path_buf(),
            message: format!(
                "output directory holds a complete run of another config (they differ at `{key}`); choose another --out, or remove it to run it again"
            ),
        }),
    }
}

/// For a complete run in `root`: `None` when its `config.toml` holds exactly the values of
/// `config` (the same run, seed included: it would come out bit for bit the same; comments
/// play no part), else the first key (`section.key`, in the TOML's key order) whose value
/// differs or stands in one only; a `config.toml` that does not parse differs as a whole.
pub fn config_difference(root: &Path, config: &Config) -> Option<String> {
    let held = std::fs::read_to_string(root.join("config.toml")).unwrap_or_default();
    let wanted = render_toml(config);
    if held == wanted {
        return None;
    }
    match (held.parse::<toml::Table>(), wanted.parse::<toml::Table>()) {
        (Ok(h), Ok(w)) => first_difference(&h, &w, ""),
        _ => Some("config.toml".into()),
    }
}

/// The first key path where the tables `a` and `b` differ, nested tables walked into.
fn first_difference(a: &toml::Table, b: &toml::Table, prefix: &str) -> Option<String> {
    let keys = a.keys().chain(b.keys().filter(|k| !a.contains_key(*k)));
    for key in keys {
        let path = format!("{prefix}{key}");
        match (a.get(key), b.get(key)) {
            (Some(toml::Value::Table(x)), Some(toml::Value::Table(y))) => {
                if let Some(inner) = first_difference(x, y, &format!("{path}.")) {
                    return Some(inner);
                }
            }
            (x, y) if x != y => return Some(path),
            _ => {}
        }
    }
    None
}

/// `summary.json`: the run's headline numbers and its fits.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct Summary {
    pub seed: u64,
    /// The protocol's kind ("cycles" in runs older than the field).
    #[serde(default)]
    pub protocol: crate::config::ProtocolKind,
    /// Shear cycles run (0 in a coarsening run).
    pub cycles: u64,
    pub mcs: u64,
    /// NaN (JSON null) when the cavity has no site.
    #[serde(deserialize_with = "nan_if_null")]
    pub eccentricity_initial: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub eccentricity_final: f64,
    pub cavity_area_initial: u64,
    pub cavity_area_final: u64,
    pub bubbles_alive_final: usize,
    pub bubbles_fragmented_final: usize,
    pub energy_final: f64,
    /// The shear strain γ at the end (0 in runs older than the field).
    #[serde(default)]
    pub strain_final: f64,
    #[serde(flatten)]
    pub analysis: Analysis,
    /// The foam's statistics over the snapshots (as in `foam.csv`); absent in older runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foam: Option<super::foam::FoamSummary>,
    /// The stress–strain curve of steady shear (`experiment::rheology`); absent without.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rheology: Option<super::rheology::Rheology>,
    /// Bubble diffusion from the tracks (as in `msd.csv`); absent without tracks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bubble_diffusion: Option<super::diffusion::BubbleDiffusion>,
    /// The type columns of the last row, by group and key (`experiment::types`); absent
    /// without declared cell types.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub types: Option<TypesSummary>,
    /// A wet foam's last row and start liquid fraction (`experiment::wet`); absent in a run
    /// without liquid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wet: Option<super::wet::WetSummary>,
    /// A flow run's mean velocity, T1 rate and drag over the steady state
    /// (`experiment::flow`); absent without `[flow]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow: Option<serde_json::Value>,
}

impl Summary {
    /// The summary of a run's rows; `None` for no rows.
    pub fn from_rows(config: &Config, rows: &[Row]) -> Option<Self> {
        let first = rows.first()?;
        let last = rows.last()?;
        Some(Self {
            seed: config.seed,
            protocol: config.protocol.kind,
            cycles: match config.protocol.kind {
                crate::config::ProtocolKind::Cycles => config.protocol.cycles,
                crate::config::ProtocolKind::Coarsening | crate::config::ProtocolKind::Stages => 0,
            },
            mcs: last.mcs,
            eccentricity_initial: first.eccentricity,
            eccentricity_final: last.eccentricity,
            cavity_area_initial: first.cavity_area,
            cavity_area_final: last.cavity_area,
            bubbles_alive_final: last.bubbles_alive,
            bubbles_fragmented_final: last.bubbles_fragmented,
            energy_final: last.energy,
            strain_final: last.strain,
            analysis: analyse(config, rows),
            foam: None,
            rheology: super::rheology::rheology(rows),
            bubble_diffusion: None,
            types: TypeColumns::of(config).and_then(|t| t.run_summary(rows)),
            wet: super::wet::wet_summary(config, rows),
            flow: None,
        })
    }
}

/// JSON has no NaN: serde_json writes it as null, and this reads null back as NaN.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(<Option<f64> as serde::Deserialize>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Reads a run directory's `timeseries.csv`.
pub fn read_rows(root: &Path) -> Result<Vec<Row>> {
    read_rows_from(root, false)
}

/// [`read_rows`] of a run that may still be going: a last row still being written (no line
/// end yet) is left out.
pub fn read_whole_rows(root: &Path) -> Result<Vec<Row>> {
    read_rows_from(root, true)
}

fn read_rows_from(root: &Path, whole_lines_only: bool) -> Result<Vec<Row>> {
    let path = root.join(TIMESERIES);
    let bad = |message: String| FrothError::Input {
        path: path.clone(),
        message,
    };
    let mut bytes = std::fs::read(&path).map_err(|e| bad(format!("cannot read: {e}")))?;
    if whole_lines_only {
        let end = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        bytes.truncate(end);
    }
    let mut reader = csv::Reader::from_reader(bytes.as_slice());
    let headers = reader
        .headers()
        .map_err(|e| bad(format!("unreadable header: {e}")))?
        .clone();
    let typed: Vec<usize> = (0..headers.len())
        .filter(|&j| is_type_column(&headers[j]))
        .collect();
    if typed.is_empty() {
        return reader
            .deserialize()
            .enumerate()
            .map(|(i, r)| r.map_err(|e| bad(format!("row {}: {e}", i + 1))))
            .collect();
    }
    // A typed run: the rows' own columns by name, the type columns in their order.
    reader
        .records()
        .enumerate()
        .map(|(i, record)| {
            let at = |e: csv::Error| bad(format!("row {}: {e}", i + 1));
            let record = record.map_err(at)?;
            let mut row: Row = record.deserialize(Some(&headers)).map_err(at)?;
            row.types = typed
                .iter()
                .map(|&j| record[j].parse().unwrap_or(f64::NAN))
                .collect();
            Ok(row)
        })
        .collect()
}

/// Recomputes the fits of the finished run in `root` from its `config.toml` and
/// `timeseries.csv` and rewrites its `summary.json` (`froth fit`); `foam.csv` too, from the
/// snapshots (older runs gain it).
pub fn refit(root: &Path) -> Result<Summary> {
    let dir = RunDir::open(root)?;
    let config = Config::from_file(&root.join("config.toml"))?;
    let rows = read_rows(root)?;
    let mut summary = Summary::from_rows(&config, &rows).ok_or_else(|| FrothError::Input {
        path: root.join("timeseries.csv"),
        message: "no rows".into(),
    })?;
    if root.join("snapshots").is_dir() {
        summary.foam = super::foam::write(root, &config)?;
    }
    summary.bubble_diffusion = super::diffusion::write(root, &config, &rows)?;
    dir.write_summary(&summary)?;
    Ok(summary)
}

/// Reads a run directory's `summary.json`.
pub fn read_summary(root: &Path) -> Result<Summary> {
    read_summary_as(root)
}

/// Reads a run directory's `summary.json` as `T` (a 2D [`Summary`] or a 3D run's).
pub fn read_summary_as<T: serde::de::DeserializeOwned>(root: &Path) -> Result<T> {
    let path = root.join("summary.json");
    let bytes = std::fs::read(&path).map_err(|e| FrothError::Input {
        path: path.clone(),
        message: format!("cannot read: {e}"),
    })?;
    serde_json::from_slice(&bytes).map_err(|e| FrothError::Input {
        path,
        message: format!("not a summary: {e}"),
    })
}

/// `meta.json`: provenance and speed. The only file with wall-clock values.
#[derive(Debug, Clone, Serialize)]
pub struct Meta {
    pub froth_version: &'static str,
    pub git_revision: Option<&'static str>,
    pub seed: u64,
    pub width: usize,
    pub height: usize,
    pub sites: usize,
    pub cells: usize,
    pub neighbor_order: usize,
    pub threads: usize,
    /// Instruction-set level of the inner loops that ran (the trajectory is the same on all).
    pub cpu_level: &'static str,
    pub mcs: u64,
    /// Wall-clock seconds of the protocol loop, summed over every session of a resumed run.
    pub wall_seconds: f64,
    pub attempts: u64,
    pub attempts_per_second: f64,
    pub mcs_per_second: f64,
    pub complete: bool,
}

impl Meta {
    /// `wall_seconds` over all sessions of the run; `attempts` likewise.
    pub fn new(config: &Config, exp: &Experiment, wall_seconds: f64, attempts: u64) -> Self {
        let g = &exp.sim.grid;
        let secs = wall_seconds.max(1e-9);
        Self {
            froth_version: env!("CARGO_PKG_VERSION"),
            git_revision: GIT_REVISION,
            seed: config.seed,
            width: g.width(),
            height: g.height(),
            sites: g.sites(),
            cells: exp.sim.cells.len(),
            neighbor_order: config.model.neighbor_order,
            threads: 1,
            cpu_level: crate::engine::cpu::level().name(),
            mcs: exp.sim.mcs,
            wall_seconds,
            attempts,
            attempts_per_second: attempts as f64 / secs,
            mcs_per_second: attempts as f64 / g.sites() as f64 / secs,
            complete: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::first_difference;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn the_first_difference_is_named_by_its_key_path() {
        let base = "seed = 1\n[protocol]\nkind = \"stages\"\nstages = [\n  { kind = \"hold\", mcs = 100 },\n]\n[model]\nlambda_bubble = 1.0\n";
        let same = table(base);
        assert_eq!(first_difference(&same, &table(base), ""), None);
        let stage = base.replace("mcs = 100", "mcs = 200");
        assert_eq!(
            first_difference(&same, &table(&stage), "").as_deref(),
            Some("protocol.stages")
        );
        let seed = base.replace("seed = 1", "seed = 2");
        assert_eq!(
            first_difference(&same, &table(&seed), "").as_deref(),
            Some("seed")
        );
        let extra = format!("{base}j_wall = 2.0\n");
        assert_eq!(
            first_difference(&same, &table(&extra), "").as_deref(),
            Some("model.j_wall")
        );
    }
}

//! Checkpoints: everything needed to continue an experiment exactly where it stopped.
//!
//! Layout: the magic `FROTHCK3`, a little-endian u64 length and a JSON header (protocol
//! position, RNG state, counters, the length `timeseries.csv` had, the cells' targets and,
//! with declared cell types, their types), a u64 site count and the
//! interior ids as little-endian u32, the skip sampler's candidate order as u64s (as many as
//! the header says; see [`SamplerMemory`]), then an FNV-1a 64 checksum of all preceding bytes. Its
//! size does not grow with the run: the rows stay in `timeseries.csv`, which a resume cuts back
//! to the recorded length. Checkpoints of older froth still resume: `FROTHCK2` (no types: every
//! cell has the start's one type, all such a run could have) and `FROTHCK1` (rows inside).

use std::path::Path;

use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use super::{
    Experiment, Logs, Recorder, Row, StagePosition, Timeseries, Tracker, Tracks, TypeColumns,
};
use crate::config::{render_toml, Config};
use crate::engine::{MoveStats, SamplerMemory};
use crate::error::{FrothError, Result};
use crate::init;
use crate::io::npy::Labels;
use crate::io::write_atomic;
use crate::shear::ShearState;

const MAGIC: &[u8; 8] = b"FROTHCK3";
/// Checkpoints written before the cells' types were kept (runs of one start type).
const MAGIC_V2: &[u8; 8] = b"FROTHCK2";
/// Checkpoints written before the timeseries was appended: they carry the rows themselves.
const MAGIC_V1: &[u8; 8] = b"FROTHCK1";

/// Name of the checkpoint file inside a run directory.
pub const FILE_NAME: &str = "checkpoint.bin";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Header {
    froth_version: String,
    /// The resolved config the run was started with; a resume must use the same.
    config_toml: String,
    width: usize,
    height: usize,
    n_cells: usize,
    targets: Vec<f64>,
    /// Every cell's type (`cells::kind`), when the run declares cell types: a start typed by
    /// fractions or an array, and obstacles, are not what the config alone rebuilds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    kinds: Option<Vec<u8>>,
    /// Measurements made (before stages: sub-steps done).
    substeps_done: u64,
    /// Where the run stands in its program.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    stage: Option<StagePosition>,
    /// Checkpoints of froth before stages: the position inside the next sub-step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    position: Option<OldPosition>,
    mcs: u64,
    rng: Xoshiro256PlusPlus,
    stats: MoveStats,
    /// The skip sampler's capacity and the length of its candidate list (stored after the
    /// lattice), when it had one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sampler: Option<SamplerHeader>,
    shear: ShearState,
    recorder: Recorder,
    /// Bytes of `timeseries.csv` (header and every row so far) when the checkpoint was taken.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    timeseries_bytes: Option<u64>,
    /// The bubble tracks' state and the bytes of `tracks.csv` (absent: tracks off, or a
    /// checkpoint older than tracks).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tracker: Option<Tracker>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tracks_bytes: Option<u64>,
    /// Older checkpoints: the rows so far as CSV.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rows_csv: Option<String>,
    /// Seconds of dynamics in earlier sessions, for the speed figures of `meta.json`.
    dynamics_seconds: f64,
}

/// How far a sub-step had got, as froth before stages recorded it: slide pieces applied and
/// MCS run since the sub-step began.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
struct OldPosition {
    pieces_slid: u64,
    mcs_done: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
struct SamplerHeader {
    capacity: u64,
    pairs: u64,
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Encodes the experiment's state, with `timeseries_bytes` and `tracks_bytes` the lengths of
/// its (synced) `timeseries.csv` and `tracks.csv` (`None`: no tracks written).
pub fn encode(
    exp: &Experiment,
    timeseries_bytes: u64,
    tracks_bytes: Option<u64>,
    dynamics_seconds: f64,
) -> Result<Vec<u8>> {
    let sim = &exp.sim;
    let memory = sim.sampler_memory();
    let header = Header {
        froth_version: env!("CARGO_PKG_VERSION").to_string(),
        config_toml: render_toml(&exp.config),
        width: sim.grid.width(),
        height: sim.grid.height(),
        n_cells: sim.cells.len(),
        targets: sim.cells.targets().to_vec(),
        kinds: (!exp.config.types.cells.is_empty()).then(|| sim.cells.kinds().to_vec()),
        substeps_done: exp.walk.substeps_done(),
        stage: Some(exp.walk.position()),
        position: None,
        mcs: sim.mcs,
        rng: sim.rng.clone(),
        stats: sim.stats,
        sampler: memory.as_ref().map(|m| SamplerHeader {
            capacity: m.capacity,
            pairs: m.order.len() as u64,
        }),
        shear: exp.shear.clone(),
        recorder: exp.recorder.clone(),
        timeseries_bytes: Some(timeseries_bytes),
        tracker: tracks_bytes.map(|_| exp.tracker.clone()),
        tracks_bytes,
        rows_csv: None,
        dynamics_seconds,
    };
    let json = serde_json::to_vec(&header)
        .map_err(|e| FrothError::io("cannot encode checkpoint", std::io::Error::other(e)))?;
    let ids = sim.grid.interior();
    let mut out = Vec::with_capacity(32 + json.len() + 4 * ids.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    out.extend_from_slice(&(ids.len() as u64).to_le_bytes());
    for id in ids {
        out.extend_from_slice(&id.to_le_bytes());
    }
    for e in memory.iter().flat_map(|m| &m.order) {
        out.extend_from_slice(&e.to_le_bytes());
    }
    let sum = fnv1a(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    Ok(out)
}

/// Writes the checkpoint of `exp` into `dir` atomically; its `logs` must already be synced.
pub fn save(dir: &Path, exp: &Experiment, logs: &Logs, dynamics_seconds: f64) -> Result<()> {
    let bytes = encode(
        exp,
        logs.timeseries.len(),
        logs.tracks.as_ref().map(|t| t.len()),
        dynamics_seconds,
    )?;
    write_atomic(&dir.join(FILE_NAME), &bytes)
}

fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> std::result::Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!("truncated checkpoint: {what} is cut short"));
    }
    let (head, rest) = bytes.split_at(n);
    *bytes = rest;
    Ok(head)
}

fn take_u64(bytes: &mut &[u8], what: &str) -> std::result::Result<u64, String> {
    let b = take(bytes, 8, what)?;
    Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
}

/// A decoded checkpoint, not yet joined to a config.
#[derive(Debug, Clone)]
pub struct Decoded {
    header: Header,
    ids: Vec<u32>,
    memory: Option<SamplerMemory>,
}

/// Decodes checkpoint bytes; every inconsistency is an error message, never a panic.
pub fn decode(bytes: &[u8]) -> std::result::Result<Decoded, String> {
    if bytes.len() < 8 + 8 + 8 + 8
        || ![MAGIC, MAGIC_V2, MAGIC_V1]
            .iter()
            .any(|m| &bytes[..8] == *m)
    {
        return Err("not a froth checkpoint (bad magic or too short)".into());
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
        return Err("checksum mismatch: the checkpoint is corrupt or truncated".into());
    }
    let mut rest = &body[8..];
    let json_len = take_u64(&mut rest, "header length")?;
    let json = take(
        &mut rest,
        usize::try_from(json_len).map_err(|_| "header too long")?,
        "header",
    )?;
    let header: Header =
        serde_json::from_slice(json).map_err(|e| format!("unreadable checkpoint header: {e}"))?;
    let n = take_u64(&mut rest, "site count")? as usize;
    if Some(n) != header.width.checked_mul(header.height) {
        return Err(format!(
            "site count {n} does not match the {}×{} lattice",
            header.width, header.height
        ));
    }
    let raw = take(
        &mut rest,
        n.checked_mul(4).ok_or("site count too large")?,
        "lattice",
    )?;
    let memory = match header.sampler {
        None => None,
        Some(SamplerHeader { capacity, pairs }) => {
            let n = usize::try_from(pairs).map_err(|_| "sampler too large")?;
            let raw = take(
                &mut rest,
                n.checked_mul(8).ok_or("sampler too large")?,
                "sampler",
            )?;
            let order = raw
                .chunks_exact(8)
                .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect();
            Some(SamplerMemory { capacity, order })
        }
    };
    if !rest.is_empty() {
        return Err("trailing bytes after the lattice".into());
    }
    let ids: Vec<u32> = raw
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")))
        .collect();
    if let Some(bad) = ids.iter().find(|&&id| id as usize >= header.n_cells) {
        return Err(format!(
            "lattice holds id {bad}, but the run has {} cells",
            header.n_cells
        ));
    }
    if header.timeseries_bytes.is_none() && header.rows_csv.is_none() {
        return Err("the checkpoint records neither the timeseries length nor its rows".into());
    }
    if header.targets.len() != header.n_cells || header.shear.shifts().len() != header.height {
        return Err("cell table or shear state does not match the lattice".into());
    }
    if let Some(kinds) = &header.kinds {
        if kinds.len() != header.n_cells
            || kinds
                .iter()
                .any(|&k| k as usize >= crate::cells::kind::COUNT - 1)
        {
            return Err("the cells' types do not match the cell table".into());
        }
    }
    Ok(Decoded {
        header,
        ids,
        memory,
    })
}

/// What a checkpoint gives back: the experiment, its reopened timeseries and tracks, and the
/// seconds of dynamics in earlier sessions.
pub struct Resumed {
    pub experiment: Experiment,
    pub logs: Logs,
    pub dynamics_seconds: f64,
}

/// Rebuilds the experiment of `config` from the checkpoint file at `path`, in the run directory
/// that holds it; its `timeseries.csv` is cut back to the checkpoint's length.
pub fn load(path: &Path, config: &Config) -> Result<Resumed> {
    let bad = |message: String| FrothError::Input {
        path: path.to_path_buf(),
        message,
    };
    let root = path.parent().unwrap_or(Path::new("."));
    let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read checkpoint: {e}")))?;
    let Decoded {
        header: h,
        ids,
        memory,
    } = decode(&bytes).map_err(bad)?;
    if !config.same_values_as(&h.config_toml, "checkpoint") {
        return Err(bad(
            "the run's config.toml was changed after the run started; resume needs the original"
                .into(),
        ));
    }
    let labels = Labels {
        width: h.width,
        height: h.height,
        ids,
    };
    let mut sim = init::assemble(config, &labels, Some(h.n_cells), 0)?;
    for (id, &t) in h.targets.iter().enumerate() {
        sim.cells.set_target(id as u32, t);
    }
    let names = config.cell_types().names.len();
    for (id, &k) in h.kinds.iter().flatten().enumerate() {
        if k as usize >= names {
            return Err(bad(format!(
                "cell {id} has type {k}, but the run declares types 0..{}",
                names - 1
            )));
        }
        sim.cells.set_kind(id as u32, k);
    }
    sim.rng = h.rng;
    sim.stats = h.stats;
    sim.mcs = h.mcs;
    sim.resync_energy();
    if let Some(memory) = &memory {
        sim.restore_sampler_memory(memory).map_err(bad)?;
    }
    let (timeseries, rows) = match h.timeseries_bytes {
        Some(len) => Timeseries::reopen(root, len, TypeColumns::of(config))?,
        None => {
            let csv = h.rows_csv.unwrap_or_default();
            let rows: Vec<Row> = csv::Reader::from_reader(csv.as_bytes())
                .deserialize()
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| bad(format!("unreadable rows in checkpoint: {e}")))?;
            (
                Timeseries::create(root, &rows, TypeColumns::of(config))?,
                rows,
            )
        }
    };
    let position = match h.stage {
        Some(p) => p,
        None => {
            let old = h.position.unwrap_or_default();
            let (step, mcs) = crate::protocol::presets::position_of_old_checkpoint(
                &crate::protocol::program(&config.protocol),
                config.protocol.kind,
                h.substeps_done,
                old.pieces_slid,
                old.mcs_done,
            );
            StagePosition {
                step,
                mcs,
                ..StagePosition::default()
            }
        }
    };
    // Tracks go on from the checkpoint's; a checkpoint from before tracks starts them anew.
    let (tracks, tracker) = match (config.output.tracks, h.tracks_bytes, h.tracker) {
        (false, _, _) => (None, Tracker::default()),
        (true, Some(len), Some(tracker)) => (Some(Tracks::reopen(root, len)?), tracker),
        (true, _, _) => (Some(Tracks::create(root, &[])?), Tracker::default()),
    };
    let experiment = Experiment::resumed(
        config,
        sim,
        h.shear,
        h.recorder,
        tracker,
        rows,
        h.substeps_done,
        position,
    );
    Ok(Resumed {
        experiment,
        logs: Logs { timeseries, tracks },
        dynamics_seconds: h.dynamics_seconds,
    })
}

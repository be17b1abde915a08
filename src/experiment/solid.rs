//! A 3D run (`foam.depth > 0`, docs/3d.md): the 2D driver's program of steps (the study's
//! shear cycles, coarsening, stages) over a [`Simulation3`], measured with `measure::solid`
//! into a run directory laid out as a 2D one: `config.toml`, `timeseries.csv` (the 3D
//! columns), `snapshots/lattice_{mcs}.npy` (uint32, shape (D, H, W)) and
//! `snapshots/cells_{mcs}.csv` (`id,type,volume,surface,faces,x,y,z`), `summary.json`
//! (`"dimensions": 3`), `meta.json`, and `checkpoint.bin` while it runs, so a killed run
//! resumes byte for byte.

use std::path::Path;

use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use super::drive::Persisted;
use super::output::{CsvLog, RunDir};
use super::walk::{self, Driver, Walk};
use super::{Advance, Hooks, Outcome, StagePosition};
use crate::config::{render_toml, Config, ProtocolKind};
use crate::engine::{Boundary3Memory, MoveStats, Simulation3};
use crate::error::{FrothError, Result};
use crate::init::solid::prepare3;
use crate::io::npy::encode_labels3;
use crate::io::{csv_bytes, json_bytes, write_atomic};
use crate::lattice::Labels3;
use crate::measure::solid::{bubble_mask, cavity_shape, solid_cells, solid_row, SolidCell};
use crate::protocol::{Label, Phase, Program};
use crate::shear::ShearState;

/// One row of a 3D run's `timeseries.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row3 {
    pub mcs: u64,
    /// Cycles elapsed, in quarters (shear cycles); a stage protocol's passes; 0 coarsening.
    pub cycle: f64,
    /// Measurements of the protocol made so far.
    pub substep: u64,
    pub phase: Phase,
    pub temperature: f64,
    /// Shear strain γ of the planes' slide, cumulative.
    pub strain: f64,
    /// H recomputed from the lattice.
    pub energy: f64,
    /// Accepted / attempted copies since the previous row.
    pub acceptance: f64,
    pub bubbles: usize,
    pub volume_mean: f64,
    pub faces_mean: f64,
    /// ⟨F²⟩ − ⟨F⟩².
    pub faces_m2: f64,
    pub surface_mean: f64,
    /// The cavity's volume, l1 ≥ l2 ≥ l3 and anisotropy 1 − l3/l1, in a run with a cavity.
    pub cavity: Option<[f64; 5]>,
}

const BASE_COLUMNS: &str = "mcs,cycle,substep,phase,temperature,strain,energy,acceptance,bubbles,volume_mean,faces_mean,faces_m2,surface_mean";
const CAVITY_COLUMNS: &str = ",cavity.volume,cavity.l1,cavity.l2,cavity.l3,cavity.anisotropy";

impl Row3 {
    fn header(cavity: bool) -> String {
        format!(
            "{BASE_COLUMNS}{}\n",
            if cavity { CAVITY_COLUMNS } else { "" }
        )
    }

    /// The row as a CSV line (floats in Rust's shortest round-trip form).
    fn line(&self) -> String {
        let mut s = format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.mcs,
            self.cycle,
            self.substep,
            crate::io::names::variant_name(&self.phase),
            self.temperature,
            self.strain,
            self.energy,
            self.acceptance,
            self.bubbles,
            self.volume_mean,
            self.faces_mean,
            self.faces_m2,
            self.surface_mean
        );
        if let Some(c) = self.cavity {
            for v in c {
                s.push_str(&format!(",{v}"));
            }
        }
        s.push('\n');
        s
    }
}

/// Whether a run's id 0 is a cavity measured as one (not an aggregate's medium).
fn has_cavity(config: &Config) -> bool {
    config.aggregate.is_none() && config.cavity.area_ratio > 0.0
}

/// A running 3D experiment. A clone goes on exactly as the original would.
#[derive(Clone)]
pub struct Experiment3 {
    pub config: Config,
    pub sim: Simulation3,
    pub shear: ShearState,
    walk: Walk,
    /// Counters at the previous row (for its acceptance).
    last_stats: MoveStats,
    /// The MCS 0 row and the latest (the summary's), kept across resumes.
    pub first: Row3,
    pub last: Row3,
    /// Rows measured and not yet written.
    pending: Vec<Row3>,
}

impl Experiment3 {
    /// Builds the initial foam and takes the MCS 0 measurement.
    pub fn new(config: &Config) -> Result<Self> {
        let sim = prepare3(config)?;
        let shear = ShearState::new(sim.grid.height());
        let mut exp = Self {
            config: config.clone(),
            sim,
            shear,
            walk: Walk::at(config, 0, StagePosition::default()),
            last_stats: MoveStats::default(),
            first: empty_row(),
            last: empty_row(),
            pending: Vec::new(),
        };
        let label = Label {
            phase: Phase::Start,
            temperature: config.protocol.temperature,
        };
        let row = exp.row(label);
        exp.first = row.clone();
        exp.last = row.clone();
        exp.pending.push(row);
        Ok(exp)
    }

    pub fn substeps_done(&self) -> u64 {
        self.walk.substeps_done()
    }

    pub fn position(&self) -> StagePosition {
        self.walk.position()
    }

    pub fn program(&self) -> &Program {
        self.walk.program()
    }

    /// Done: every step run, or a measurement down to `stop_bubbles` bubbles.
    pub fn finished(&self) -> bool {
        self.walk.finished()
    }

    /// Runs the program on to the next measurement or snapshot step, the end, or a pause
    /// ([`walk::advance`]).
    pub fn advance(&mut self, pause: &dyn Fn() -> bool) -> Advance {
        walk::advance(self, 0, &mut |_| {}, pause)
    }

    /// The foam's cells as `cells_{mcs}.csv` has them.
    pub fn solid_cells(&self) -> Vec<SolidCell> {
        let ids = self.sim.grid.interior();
        let labels = Labels3::new(self.sim.shape(), &ids).expect("one id per site");
        let bubbles = bubble_mask(&self.sim.cells, self.sim.frozen_kinds);
        solid_cells(labels, self.sim.cells.kinds(), &bubbles)
    }

    /// A row measured now (it changes nothing but the acceptance's reference).
    fn row(&mut self, label: Label) -> Row3 {
        let ids = self.sim.grid.interior();
        let labels = Labels3::new(self.sim.shape(), &ids).expect("one id per site");
        let bubbles = bubble_mask(&self.sim.cells, self.sim.frozen_kinds);
        let cells = solid_cells(labels, self.sim.cells.kinds(), &bubbles);
        let cavity = has_cavity(&self.config).then_some(0u32);
        let r = solid_row(labels, &cells, &bubbles, cavity);
        let cavity = cavity.map(|id| {
            cavity_shape(labels, id).map_or([0.0, f64::NAN, f64::NAN, f64::NAN, f64::NAN], |c| {
                [c.volume as f64, c.l[0], c.l[1], c.l[2], c.anisotropy]
            })
        });
        let s = self.sim.stats;
        let attempts = s.attempts - self.last_stats.attempts;
        let accepted = s.accepted - self.last_stats.accepted;
        self.last_stats = s;
        Row3 {
            mcs: self.sim.mcs,
            cycle: self.walk.cycle(),
            substep: self.walk.substeps_done(),
            phase: label.phase,
            temperature: label.temperature,
            strain: self.shear.gamma(),
            energy: self.sim.correct_energy(),
            acceptance: if attempts > 0 {
                accepted as f64 / attempts as f64
            } else {
                0.0
            },
            bubbles: r.bubbles,
            volume_mean: r.volume_mean,
            faces_mean: r.faces_mean,
            faces_m2: r.faces_m2,
            surface_mean: r.surface_mean,
            cavity,
        }
    }
}

impl Driver for Experiment3 {
    fn config(&self) -> &Config {
        &self.config
    }

    fn walk(&self) -> &Walk {
        &self.walk
    }

    fn walk_mut(&mut self) -> &mut Walk {
        &mut self.walk
    }

    fn strain(&self) -> f64 {
        self.shear.gamma()
    }

    fn mcs(&self) -> u64 {
        self.sim.mcs
    }

    fn last_row_at(&self) -> Option<(u64, f64)> {
        Some((self.last.mcs, self.last.strain))
    }

    /// Slides the planes to strain `gamma`, a step's or a driven one alike; the energy,
    /// volumes and sampler follow.
    fn slide(&mut self, gamma: f64, _step: bool) {
        let shifts = self.shear.slide_to3(&mut self.sim.grid, gamma);
        if shifts.iter().any(|&d| d != 0) {
            self.sim.resync_energy();
        }
    }

    fn run_mcs(&mut self, temperature: f64, _driven: bool) {
        self.sim.run_mcs(1, temperature);
    }

    fn measure_row(&mut self, label: Label, _counted: bool) -> usize {
        let row = self.row(label);
        self.last = row.clone();
        let bubbles = row.bubbles;
        self.pending.push(row);
        bubbles
    }
}

fn empty_row() -> Row3 {
    Row3 {
        mcs: 0,
        cycle: 0.0,
        substep: 0,
        phase: Phase::Start,
        temperature: 0.0,
        strain: 0.0,
        energy: 0.0,
        acceptance: 0.0,
        bubbles: 0,
        volume_mean: f64::NAN,
        faces_mean: f64::NAN,
        faces_m2: f64::NAN,
        surface_mean: f64::NAN,
        cavity: None,
    }
}

/// `summary.json` of a 3D run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary3 {
    pub dimensions: u32,
    pub seed: u64,
    pub width: usize,
    pub height: usize,
    pub depth: usize,
    pub protocol: ProtocolKind,
    pub mcs: u64,
    pub strain_final: f64,
    pub energy_final: f64,
    pub bubbles_initial: usize,
    pub bubbles_final: usize,
    pub volume_mean_initial: f64,
    pub volume_mean_final: f64,
    pub faces_mean_initial: f64,
    pub faces_mean_final: f64,
    pub faces_m2_final: f64,
    /// The cavity's volume and anisotropy 1 − l3/l1 at MCS 0 and at the end (with a cavity).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cavity_volume: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cavity_anisotropy: Option<[f64; 2]>,
}

impl Summary3 {
    fn of(exp: &Experiment3) -> Self {
        let (a, b) = (&exp.first, &exp.last);
        let f = &exp.config.foam;
        Self {
            dimensions: 3,
            seed: exp.config.seed,
            width: f.width,
            height: f.height,
            depth: f.depth,
            protocol: exp.config.protocol.kind,
            mcs: exp.sim.mcs,
            strain_final: exp.shear.gamma(),
            energy_final: b.energy,
            bubbles_initial: a.bubbles,
            bubbles_final: b.bubbles,
            volume_mean_initial: a.volume_mean,
            volume_mean_final: b.volume_mean,
            faces_mean_initial: a.faces_mean,
            faces_mean_final: b.faces_mean,
            faces_m2_final: b.faces_m2,
            cavity_volume: a.cavity.zip(b.cavity).map(|(a, b)| [a[0], b[0]]),
            cavity_anisotropy: a.cavity.zip(b.cavity).map(|(a, b)| [a[4], b[4]]),
        }
    }
}

/// `meta.json` of a 3D run: provenance and speed (the only file with wall-clock values).
#[derive(Debug, Clone, Serialize)]
pub struct Meta3 {
    pub froth_version: &'static str,
    pub git_revision: Option<&'static str>,
    pub seed: u64,
    pub dimensions: u32,
    pub width: usize,
    pub height: usize,
    pub depth: usize,
    pub sites: usize,
    pub cells: usize,
    pub neighbor_order: usize,
    pub copy_order: usize,
    pub sampler: crate::engine::Sampler,
    pub threads: usize,
    pub mcs: u64,
    pub wall_seconds: f64,
    pub attempts: u64,
    pub attempts_per_second: f64,
    pub mcs_per_second: f64,
    pub complete: bool,
}

impl Meta3 {
    fn new(exp: &Experiment3, wall_seconds: f64) -> Self {
        let g = &exp.sim.grid;
        let secs = wall_seconds.max(1e-9);
        let attempts = exp.sim.stats.attempts;
        Self {
            froth_version: env!("CARGO_PKG_VERSION"),
            git_revision: super::output::GIT_REVISION,
            seed: exp.config.seed,
            dimensions: 3,
            width: g.width(),
            height: g.height(),
            depth: g.depth(),
            sites: g.sites(),
            cells: exp.sim.cells.len(),
            neighbor_order: exp.config.model.neighbor_order,
            copy_order: exp.config.model.copy_order,
            sampler: exp.config.engine.sampler,
            threads: 1,
            mcs: exp.sim.mcs,
            wall_seconds,
            attempts,
            attempts_per_second: attempts as f64 / secs,
            mcs_per_second: attempts as f64 / g.sites() as f64 / secs,
            complete: true,
        }
    }
}

/// The snapshot files at the current MCS: the lattice (D, H, W) and the cells table.
pub fn snapshot_files3(exp: &Experiment3) -> Result<Vec<(String, Vec<u8>)>> {
    let sim = &exp.sim;
    let mcs = sim.mcs;
    let s = sim.shape();
    Ok(vec![
        (
            format!("lattice_{mcs}.npy"),
            encode_labels3(&sim.grid.interior(), s.width, s.height, s.depth)?,
        ),
        (format!("cells_{mcs}.csv"), csv_bytes(&exp.solid_cells())?),
    ])
}

fn write_snapshot(dir: &RunDir, exp: &Experiment3) -> Result<()> {
    dir.write_snapshot_files(&snapshot_files3(exp)?)
}

/// The timeseries log of a 3D run.
pub struct Log3 {
    log: CsvLog,
}

impl Log3 {
    fn create(root: &Path, exp: &mut Experiment3) -> Result<Self> {
        let mut bytes = Row3::header(has_cavity(&exp.config)).into_bytes();
        for r in exp.pending.drain(..) {
            bytes.extend(r.line().into_bytes());
        }
        Ok(Self {
            log: CsvLog::create(root.join("timeseries.csv"), &bytes)?,
        })
    }

    fn append(&mut self, exp: &mut Experiment3) -> Result<()> {
        let mut bytes = Vec::new();
        for r in exp.pending.drain(..) {
            bytes.extend(r.line().into_bytes());
        }
        if !bytes.is_empty() {
            self.log.append(&bytes)?;
        }
        Ok(())
    }
}

/// Starts the 3D experiment of `config` in `out`, which holds no complete run (the foam is
/// built before the directory is made, so a config that cannot run leaves nothing behind).
pub fn run(config: &Config, out: &Path, hooks: Hooks) -> Result<Outcome> {
    let exp = Experiment3::new(config)?;
    start(RunDir::create(out)?, exp, hooks)
}

/// Starts the 3D experiment `exp` in the fresh (locked, empty) run directory `dir`.
pub fn start(dir: RunDir, mut exp: Experiment3, hooks: Hooks) -> Result<Outcome> {
    dir.write_config(&exp.config)?;
    write_snapshot(&dir, &exp)?;
    let mut log = Log3::create(dir.path(), &mut exp)?;
    save(dir.path(), &exp, &mut log, 0.0)?;
    drive(&dir, exp, &mut log, 0.0, hooks)
}

/// Continues the 3D run in the opened (locked) `dir` from its checkpoint.
pub fn resume_dir(dir: RunDir, config: &Config, hooks: Hooks) -> Result<Outcome> {
    let out = dir.path().to_path_buf();
    let ck = out.join(super::checkpoint::FILE_NAME);
    let (exp, mut log, seconds) = if ck.exists() {
        load(&ck, config)?
    } else {
        let mut exp = Experiment3::new(config)?;
        write_snapshot(&dir, &exp)?;
        let log = Log3::create(&out, &mut exp)?;
        (exp, log, 0.0)
    };
    drive(&dir, exp, &mut log, seconds, hooks)
}

impl Persisted for Experiment3 {
    type Logs = Log3;
    type Summary = Summary3;

    fn append(&mut self, log: &mut Log3) -> Result<()> {
        log.append(self)
    }

    fn write_snapshot(&self, dir: &RunDir) -> Result<()> {
        write_snapshot(dir, self)
    }

    fn save(&self, dir: &RunDir, log: &mut Log3, seconds: f64) -> Result<()> {
        save(dir.path(), self, log, seconds)
    }

    fn latest(&self) -> (usize, f64) {
        (self.last.bubbles, f64::NAN)
    }

    fn attempts(&self) -> u64 {
        self.sim.stats.attempts
    }

    fn sites(&self) -> usize {
        self.sim.grid.sites()
    }

    /// The last snapshot, `summary.json` and `meta.json`; the checkpoint removed.
    fn finish(&self, dir: &RunDir, log: &mut Log3, seconds: f64) -> Result<Summary3> {
        write_snapshot(dir, self)?;
        log.log.sync()?;
        let summary = Summary3::of(self);
        write_atomic(&dir.path().join("summary.json"), &json_bytes(&summary)?)?;
        let meta = Meta3::new(self, seconds);
        write_atomic(&dir.path().join("meta.json"), &json_bytes(&meta)?)?;
        dir.remove_checkpoint();
        Ok(summary)
    }
}

fn drive(
    dir: &RunDir,
    exp: Experiment3,
    log: &mut Log3,
    earlier_seconds: f64,
    hooks: Hooks,
) -> Result<Outcome> {
    let ended = super::drive::drive(dir, exp, log, earlier_seconds, hooks)?;
    Ok(super::outcome(ended, Outcome::Complete3))
}

const MAGIC: &[u8; 8] = b"FROTH3D1";

/// A 3D checkpoint's header (JSON): the protocol position, RNG, counters, the cells' types
/// and targets, the rows the summary needs and the timeseries' length.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Header3 {
    froth_version: String,
    config_toml: String,
    width: usize,
    height: usize,
    depth: usize,
    n_cells: usize,
    kinds: Vec<u8>,
    targets: Vec<f64>,
    substeps_done: u64,
    stage: StagePosition,
    mcs: u64,
    rng: Xoshiro256PlusPlus,
    stats: MoveStats,
    last_stats: MoveStats,
    shear: ShearState,
    first: Row3,
    last: Row3,
    timeseries_bytes: u64,
    /// Boundary sites of the skip sampler, in draw order, stored after the lattice.
    boundary: Option<u64>,
    dynamics_seconds: f64,
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Syncs the log and writes `checkpoint.bin`: magic, u64 header length, JSON header, the
/// interior ids as little-endian u32, the skip sampler's boundary sites as u32, and an
/// FNV-1a 64 checksum of everything before it; written atomically.
fn save(root: &Path, exp: &Experiment3, log: &mut Log3, dynamics_seconds: f64) -> Result<()> {
    log.log.sync()?;
    let sim = &exp.sim;
    let memory = sim.sampler_memory();
    let s = sim.shape();
    let header = Header3 {
        froth_version: env!("CARGO_PKG_VERSION").to_string(),
        config_toml: render_toml(&exp.config),
        width: s.width,
        height: s.height,
        depth: s.depth,
        n_cells: sim.cells.len(),
        kinds: sim.cells.kinds().to_vec(),
        targets: sim.cells.targets().to_vec(),
        substeps_done: exp.walk.substeps_done(),
        stage: exp.walk.position(),
        mcs: sim.mcs,
        rng: sim.rng.clone(),
        stats: sim.stats,
        last_stats: exp.last_stats,
        shear: exp.shear.clone(),
        first: exp.first.clone(),
        last: exp.last.clone(),
        timeseries_bytes: log.log.len(),
        boundary: memory.as_ref().map(|m| m.members.len() as u64),
        dynamics_seconds,
    };
    let json = serde_json::to_vec(&header)
        .map_err(|e| FrothError::io("cannot encode checkpoint", std::io::Error::other(e)))?;
    let mut out = Vec::with_capacity(16 + json.len() + 4 * s.sites());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    for id in sim.grid.interior_iter() {
        out.extend_from_slice(&id.to_le_bytes());
    }
    if let Some(m) = &memory {
        for &i in &m.members {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    let sum = fnv1a(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    write_atomic(&root.join(super::checkpoint::FILE_NAME), &out)
}

/// Reads a 3D checkpoint back into the running experiment and its reopened log.
fn load(path: &Path, config: &Config) -> Result<(Experiment3, Log3, f64)> {
    let bad = |m: &str| FrothError::Input {
        path: path.to_path_buf(),
        message: m.to_string(),
    };
    let bytes = std::fs::read(path).map_err(|e| bad(&format!("cannot read checkpoint: {e}")))?;
    if bytes.len() < 24 || &bytes[..8] != MAGIC {
        return Err(bad("not a 3D froth checkpoint"));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
        return Err(bad("checkpoint checksum mismatch (the file is damaged)"));
    }
    let len = u64::from_le_bytes(body[8..16].try_into().expect("8 bytes")) as usize;
    let json = body
        .get(16..16 + len)
        .ok_or_else(|| bad("checkpoint truncated"))?;
    let h: Header3 =
        serde_json::from_slice(json).map_err(|e| bad(&format!("bad checkpoint header: {e}")))?;
    if h.config_toml != render_toml(config) {
        return Err(bad("the checkpoint was written for another config.toml"));
    }
    let sites = h.width * h.height * h.depth;
    let mut words = body[16 + len..]
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")));
    let ids: Vec<u32> = words.by_ref().take(sites).collect();
    let members: Vec<u32> = words.collect();
    if ids.len() != sites || members.len() as u64 != h.boundary.unwrap_or(0) {
        return Err(bad("checkpoint truncated"));
    }
    let shape = crate::lattice::Box3 {
        width: h.width,
        height: h.height,
        depth: h.depth,
        ..config.box3()
    };
    if h.kinds.len() != h.n_cells || h.targets.len() != h.n_cells {
        return Err(bad("checkpoint's cell table is inconsistent"));
    }
    let cells = crate::cells::Cells::new(h.kinds.clone(), h.targets.clone());
    let mut sim = rebuild_with_cells(config, shape, &ids, cells)?;
    sim.resync_energy();
    if h.boundary.is_some() {
        sim.restore_sampler_memory(&Boundary3Memory { members })
            .map_err(|m| bad(&m))?;
    }
    sim.rng = h.rng;
    sim.mcs = h.mcs;
    sim.stats = h.stats;
    let exp = Experiment3 {
        config: config.clone(),
        sim,
        shear: h.shear,
        walk: Walk::at(config, h.substeps_done, h.stage),
        last_stats: h.last_stats,
        first: h.first,
        last: h.last,
        pending: Vec::new(),
    };
    let root = path.parent().unwrap_or(Path::new("."));
    let log = Log3 {
        log: CsvLog::reopen(root.join("timeseries.csv"), h.timeseries_bytes)?,
    };
    Ok((exp, log, h.dynamics_seconds))
}

/// A simulation over `ids` with the cell table `cells` (more cells than the lattice shows).
fn rebuild_with_cells(
    config: &Config,
    shape: crate::lattice::Box3,
    ids: &[u32],
    cells: crate::cells::Cells,
) -> Result<Simulation3> {
    let grid = crate::lattice::Grid3::from_ids(shape, config.pad_3d(), cells.wall_id(), ids);
    let ham = crate::init::solid::hamiltonian3(config, &grid);
    let copy = crate::lattice::Neighborhood3::new(config.model.copy_order).expect("validated");
    let types = config.cell_types();
    let mut sim = Simulation3::new(grid, cells, ham, copy, 0);
    sim.sampler = config.engine.sampler;
    sim.connectivity = types.connectivity;
    sim.connected_kinds = types.connected;
    sim.frozen_kinds = types.frozen;
    Ok(sim)
}

//! A run's experiment — the driver over its protocol's program of steps (the study's shear
//! cycles, coarsening, or stages as written; `crate::protocol`) — measured into a run
//! directory (`config.toml`, `meta.json`, `timeseries.csv`, `summary.json`, `foam.csv`,
//! `snapshots/`).

pub mod aggregate_relaxation;
pub mod analysis;
pub mod checkpoint;
pub mod diffusion;
pub mod drive;
pub mod flow;
pub mod foam;
pub mod lock;
pub mod output;
pub mod record;
pub mod rheology;
pub mod solid;
pub mod tracks;
pub mod types;
pub mod walk;
pub mod wet;

use std::path::Path;

use crate::config::Config;
use crate::engine::Simulation;
use crate::error::{FrothError, Result};
use crate::init;
use crate::protocol::{Label, Phase, Program};
use crate::shear::ShearState;

pub use output::{Meta, RunDir, Summary, Timeseries, Tracks};
pub use record::{Census, Recorder, Row};
pub use tracks::{TrackPoint, Tracker};
pub use types::TypeColumns;
pub use walk::{Advance, StagePosition};

use drive::{Ended, Persisted};
pub use drive::{Hooks, Progress};
use walk::{Driver, Walk};

/// A running experiment: the simulation, the shear position and the measurements so far. A
/// clone goes on exactly as the original would (the random stream is cloned with it).
#[derive(Clone)]
pub struct Experiment {
    pub config: Config,
    pub sim: Simulation,
    pub shear: ShearState,
    pub recorder: Recorder,
    pub rows: Vec<Row>,
    walk: Walk,
    pub tracker: Tracker,
    /// Track points measured and not yet written.
    tracks: Vec<TrackPoint>,
    /// The type columns of a run that declares cell types.
    types: Option<TypeColumns>,
}

impl Experiment {
    /// Builds the initial foam and takes the MCS 0 measurement.
    pub fn new(config: &Config) -> Result<Self> {
        let mut sim = init::prepare(config)?;
        // The config checks the pictures of generated lattices; a lattice read from a file is
        // checked here, before any run directory exists.
        let (w, h) = (sim.grid.width(), sim.grid.height());
        let scale = config.output.png_scale as usize;
        if let Some(m) = crate::bounds::picture_too_large(w, h, scale) {
            return Err(FrothError::config("config", "output.png_scale", m));
        }
        let shear = ShearState::new(sim.grid.height());
        let mut recorder = Recorder::default();
        let (mut row, census) = recorder.measure(
            &mut sim,
            0,
            Phase::Start,
            shear.gamma(),
            config.protocol.temperature,
            cavity_weight(config),
        );
        let types = TypeColumns::of(config);
        if let Some(t) = &types {
            row.types = recorder.measure_types(&sim, t);
        }
        if wet::has_wet_columns(config) {
            wet::measure_wet(&mut row, &sim);
        }
        if config.flow.is_some() {
            let acc = flow::FlowAccumulator::start(config, &sim.grid, &sim.cells, &census.stats);
            recorder.flow = Some(acc);
        }
        let mut exp = Self {
            config: config.clone(),
            sim,
            shear,
            recorder,
            rows: vec![row],
            walk: Walk::at(config, 0, StagePosition::default()),
            tracker: Tracker::default(),
            tracks: Vec::new(),
            types,
        };
        exp.record_tracks(&census);
        Ok(exp)
    }

    /// Rebuilds a running experiment from a checkpoint's parts.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn resumed(
        config: &Config,
        sim: Simulation,
        shear: ShearState,
        recorder: Recorder,
        tracker: Tracker,
        rows: Vec<Row>,
        substeps_done: u64,
        position: StagePosition,
    ) -> Self {
        Self {
            config: config.clone(),
            sim,
            shear,
            recorder,
            rows,
            walk: Walk::at(config, substeps_done, position),
            tracker,
            tracks: Vec::new(),
            types: TypeColumns::of(config),
        }
    }

    /// The type columns of its rows, when the run declares cell types.
    pub fn type_columns(&self) -> Option<&TypeColumns> {
        self.types.as_ref()
    }

    /// Track points measured since the last call (for `tracks.csv`).
    pub fn take_tracks(&mut self) -> Vec<TrackPoint> {
        std::mem::take(&mut self.tracks)
    }

    /// The bubbles' track points now, from the cell statistics the row just measured.
    fn record_tracks(&mut self, census: &Census) {
        if self.config.output.tracks {
            let (grid, cells) = (&self.sim.grid, &self.sim.cells);
            let (stats, topology) = (&census.stats, &census.topology);
            let points = self
                .tracker
                .record_from(grid, cells, stats, topology, self.sim.mcs);
            self.tracks.extend(points);
        }
    }

    pub fn substeps_done(&self) -> u64 {
        self.walk.substeps_done()
    }

    /// Measurements of the whole protocol (shear cycles: 4 a cycle).
    pub fn total_substeps(&self) -> u64 {
        self.walk.program().measurements()
    }

    pub fn program(&self) -> &Program {
        self.walk.program()
    }

    /// Done: every step run, or a measurement down to `stop_bubbles` bubbles.
    pub fn finished(&self) -> bool {
        self.walk.finished()
    }

    /// Whether the run keeps a snapshot where [`advance`](Self::advance) just stopped
    /// ([`walk::snapshot_after`]).
    pub fn snapshot_after(&self, advance: Advance) -> bool {
        walk::snapshot_after(self, advance)
    }

    /// Slides the rows to strain `gamma` by hand, outside the protocol (the Python API): the
    /// energy, the sampler, the tracks and the texture's reference follow, as after a slide step.
    pub fn slide_to_strain(&mut self, gamma: f64) {
        self.slide(gamma, true);
    }

    /// Measures a row now, outside the protocol, labelled [`Phase::Manual`] at `temperature`;
    /// the protocol's own measurements and its stop rule are unaffected.
    pub fn measure_now(&mut self, temperature: f64) -> &Row {
        let label = Label {
            phase: Phase::Manual,
            temperature,
        };
        walk::measure(self, label, false);
        self.rows.last().expect("a row was just pushed")
    }

    /// Where the run stands in its program.
    pub fn position(&self) -> StagePosition {
        self.walk.position()
    }

    /// Runs on to the next measurement (or the end), snapshot steps passed over.
    pub fn step(&mut self) {
        self.step_observed(0, &mut |_, _| {});
    }

    /// [`step`](Self::step), showing the simulation and the shear angle to `observer` after
    /// each slide and every `every` MCS (for animations; measurements are unchanged).
    pub fn step_observed(&mut self, every: u64, observer: &mut dyn FnMut(&Simulation, f64)) {
        while let Advance::Snapshot = self.advance(every, observer, &|| false) {}
    }

    /// Runs the program on from where it stands ([`walk::advance`]), showing the simulation
    /// and the shear angle to `observer` after each slide and every `every` MCS.
    pub fn advance(
        &mut self,
        every: u64,
        observer: &mut dyn FnMut(&Simulation, f64),
        pause: &dyn Fn() -> bool,
    ) -> Advance {
        let observe = &mut |e: &Self| observer(&e.sim, e.shear.angle_deg());
        walk::advance(self, every, observe, pause)
    }
}

impl Driver for Experiment {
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
        self.rows.last().map(|r| (r.mcs, r.strain))
    }

    /// A slide step always brings the energy and the sampler up to date (as froth always
    /// did); a strain driven every MCS only drops what moved, and only when some row did.
    fn slide(&mut self, gamma: f64, step: bool) {
        let shifts = self.shear.slide_to(&mut self.sim.grid, gamma);
        if self.config.output.tracks {
            self.tracker
                .follow_slide(&self.sim.grid, &self.sim.cells, &shifts);
        }
        if step {
            self.recorder.follow_slide(&shifts);
            self.sim.resync_energy();
        } else if shifts.iter().any(|&d| d != 0) {
            self.recorder.follow_slide(&shifts);
            self.sim.rows_slid();
        }
    }

    fn run_mcs(&mut self, temperature: f64, driven: bool) {
        if driven {
            self.sim.run_mcs_driven(1, temperature);
        } else {
            self.sim.run_mcs(1, temperature);
        }
    }

    fn measure_row(&mut self, label: Label, counted: bool) -> usize {
        let walk = &self.walk;
        let (mut row, census) = self.recorder.measure(
            &mut self.sim,
            walk.substeps_done(),
            label.phase,
            self.shear.gamma(),
            label.temperature,
            cavity_weight(&self.config),
        );
        if let Some(t) = &self.types {
            row.types = self.recorder.measure_types(&self.sim, t);
        }
        if wet::has_wet_columns(&self.config) {
            wet::measure_wet(&mut row, &self.sim);
        }
        if let Some(acc) = self.recorder.flow.as_mut() {
            let end = walk.program().mcs();
            let (grid, cells) = (&self.sim.grid, &self.sim.cells);
            acc.record(&self.config, end, grid, cells, &census.stats, self.sim.mcs);
        }
        let cycle = walk.cycle();
        let bubbles = row.bubbles_alive;
        self.rows.push(Row { cycle, ..row });
        if counted {
            self.record_tracks(&census);
        }
        bubbles
    }
}

/// The weight of a bubble–cavity wall in the wall stress: its line tension relative to a
/// bubble–bubble wall's.
fn cavity_weight(config: &Config) -> f64 {
    let m = &config.model;
    if m.j_bubble_bubble > 0.0 {
        m.j_bubble_cavity / m.j_bubble_bubble
    } else {
        1.0
    }
}

/// How a run ended.
#[derive(Debug, Clone)]
pub enum Outcome {
    Complete(Box<Summary>),
    /// A 3D run completed (`experiment::solid`).
    Complete3(Box<solid::Summary3>),
    /// Stopped on request after this many measurements (and `mcs_into_substep` MCS into the
    /// step then running); a checkpoint was written.
    Interrupted {
        substeps_done: u64,
        mcs_into_substep: u64,
    },
    /// `--resume` found the run already complete.
    AlreadyComplete,
}

/// Starts the experiment of `config` in the run directory `out`. The foam is built before the
/// directory is created, so a config that cannot be run leaves nothing behind.
///
/// A complete run of exactly this config already in `out` is left as it is
/// ([`Outcome::AlreadyComplete`]: running it again would give the same bytes); a complete run
/// of another config is refused, naming the first key where they differ.
pub fn run(config: &Config, out: &Path, hooks: Hooks) -> Result<Outcome> {
    if output::holds_complete_run(out, config)? {
        return Ok(Outcome::AlreadyComplete);
    }
    if config.is_3d() {
        return solid::run(config, out, hooks);
    }
    let exp = Experiment::new(config)?;
    start(RunDir::create(out)?, exp, hooks)
}

/// Starts `exp` in the fresh (locked, empty) run directory `dir`.
pub fn start(dir: RunDir, mut exp: Experiment, hooks: Hooks) -> Result<Outcome> {
    dir.write_config(&exp.config)?;
    dir.write_cell_types(&exp)?;
    dir.write_snapshot(&exp)?;
    let mut logs = Logs::create(dir.path(), &mut exp)?;
    checkpoint::save(dir.path(), &exp, &logs, 0.0)?;
    drive(&dir, exp, &mut logs, 0.0, hooks)
}

/// Continues the run in `out` from its checkpoint (or from the start if it was killed before
/// the first one); the finished run is identical to one never interrupted.
pub fn resume(out: &Path, hooks: Hooks) -> Result<Outcome> {
    resume_dir(RunDir::open(out)?, hooks)
}

/// [`resume`] in an opened (locked) run directory.
pub fn resume_dir(dir: RunDir, hooks: Hooks) -> Result<Outcome> {
    if dir.is_complete() {
        return Ok(Outcome::AlreadyComplete);
    }
    let out = dir.path();
    let config = Config::from_file(&out.join("config.toml"))?;
    if config.is_3d() {
        return solid::resume_dir(dir, &config, hooks);
    }
    let ck = out.join(checkpoint::FILE_NAME);
    let (exp, mut logs, seconds) = if ck.exists() {
        let resumed = checkpoint::load(&ck, &config)?;
        (resumed.experiment, resumed.logs, resumed.dynamics_seconds)
    } else {
        // Killed before its first checkpoint: started again, its files written again.
        let mut exp = Experiment::new(&config)?;
        dir.write_cell_types(&exp)?;
        dir.write_snapshot(&exp)?;
        let logs = Logs::create(out, &mut exp)?;
        (exp, logs, 0.0)
    };
    drive(&dir, exp, &mut logs, seconds, hooks)
}

/// The files a running experiment appends to: its timeseries and (unless turned off) its
/// bubble tracks.
pub struct Logs {
    pub timeseries: Timeseries,
    pub tracks: Option<Tracks>,
}

impl Logs {
    /// New files in `root` holding what `exp` has measured so far.
    pub fn create(root: &Path, exp: &mut Experiment) -> Result<Self> {
        let points = exp.take_tracks();
        Self::write(root, &exp.config, &exp.rows, &points)
    }

    /// New files in `root` holding `rows` and, when `config` keeps tracks, the track points
    /// `points` (a simulation that kept its own, or none).
    pub fn write(
        root: &Path,
        config: &Config,
        rows: &[Row],
        points: &[TrackPoint],
    ) -> Result<Self> {
        let timeseries = Timeseries::create(root, rows, TypeColumns::of(config))?;
        let tracks = if config.output.tracks {
            Some(Tracks::create(root, points)?)
        } else {
            None
        };
        Ok(Self { timeseries, tracks })
    }

    /// Writes what `exp` measured since the last call.
    pub fn append(&mut self, exp: &mut Experiment) -> Result<()> {
        self.timeseries.append(&exp.rows)?;
        let points = exp.take_tracks();
        if let Some(t) = self.tracks.as_mut() {
            t.append(&points)?;
        }
        Ok(())
    }

    pub fn sync(&mut self) -> Result<()> {
        self.timeseries.sync()?;
        if let Some(t) = self.tracks.as_mut() {
            t.sync()?;
        }
        Ok(())
    }
}

impl Persisted for Experiment {
    type Logs = Logs;
    type Summary = Summary;

    fn append(&mut self, logs: &mut Logs) -> Result<()> {
        logs.append(self)
    }

    fn write_snapshot(&self, dir: &RunDir) -> Result<()> {
        dir.write_snapshot(self)
    }

    fn save(&self, dir: &RunDir, logs: &mut Logs, seconds: f64) -> Result<()> {
        logs.sync()?;
        checkpoint::save(dir.path(), self, logs, seconds)
    }

    fn latest(&self) -> (usize, f64) {
        let last = self.rows.last();
        (
            last.map_or(0, |r| r.bubbles_alive),
            last.map_or(f64::NAN, |r| r.eccentricity),
        )
    }

    fn attempts(&self) -> u64 {
        self.sim.stats.attempts
    }

    fn sites(&self) -> usize {
        self.sim.grid.sites()
    }

    fn finish(&self, dir: &RunDir, logs: &mut Logs, seconds: f64) -> Result<Summary> {
        finish(dir, self, logs, seconds)
    }
}

fn drive(
    dir: &RunDir,
    exp: Experiment,
    logs: &mut Logs,
    earlier_seconds: f64,
    hooks: Hooks,
) -> Result<Outcome> {
    let ended = drive::drive(dir, exp, logs, earlier_seconds, hooks)?;
    Ok(outcome(ended, Outcome::Complete))
}

/// How a run loop ended, as the run's outcome (2D or 3D: `complete` boxes its summary).
fn outcome<S>(ended: Ended<S>, complete: fn(Box<S>) -> Outcome) -> Outcome {
    match ended {
        Ended::Complete(summary) => complete(Box::new(summary)),
        Ended::Interrupted {
            substeps_done,
            mcs_into_substep,
        } => Outcome::Interrupted {
            substeps_done,
            mcs_into_substep,
        },
    }
}

/// Writes a finished experiment's last snapshot, foam table, summary and meta into its run
/// directory (whose logs hold every row) and removes the checkpoint: the run is complete.
pub fn finish(dir: &RunDir, exp: &Experiment, logs: &mut Logs, seconds: f64) -> Result<Summary> {
    let config = &exp.config;
    dir.write_snapshot(exp)?;
    logs.sync()?;
    let foam = foam::write(dir.path(), config)?;
    let mut summary = Summary::from_rows(config, &exp.rows).expect("a run has an MCS 0 row");
    summary.foam = foam;
    summary.bubble_diffusion = diffusion::write(dir.path(), config, &exp.rows)?;
    summary.flow = flow::write(dir.path(), config, exp.recorder.flow.as_ref(), &exp.rows)?;
    dir.write_summary(&summary)?;
    let meta = Meta::new(config, exp, seconds, exp.sim.stats.attempts);
    dir.write_meta(&meta)?;
    dir.remove_checkpoint();
    Ok(summary)
}

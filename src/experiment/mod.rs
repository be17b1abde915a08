//! A run's experiment — the driver over its protocol's program of steps (the study's shear
//! cycles, coarsening, or stages as written; `crate::protocol`) — measured into a run
//! directory (`config.toml`, `meta.json`, `timeseries.csv`, `summary.json`, `foam.csv`,
//! `snapshots/`).

pub mod aggregate_relaxation;
pub mod analysis;
pub mod checkpoint;
pub mod diffusion;
pub mod flow;
pub mod foam;
pub mod lock;
pub mod output;
pub mod record;
pub mod rheology;
pub mod solid;
pub mod tracks;
pub mod types;
pub mod wet;

use std::path::Path;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::config::{Config, ProtocolKind};
use crate::engine::Simulation;
use crate::error::Result;
use crate::init;
use crate::protocol::{increment, Label, Phase, Program, Step};
use crate::shear::ShearState;
use crate::stop::Stop;

pub use output::{Meta, RunDir, Summary, Timeseries, Tracks};
pub use record::{Census, Recorder, Row};
pub use tracks::{TrackPoint, Tracker};
pub use types::TypeColumns;

/// What a progress display is told after every sub-step.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    pub cycle: u64,
    pub cycles: u64,
    /// Measurements made (shear cycles: sub-steps, four a cycle).
    pub substep: u64,
    /// Measurements of the whole protocol.
    pub substeps_total: u64,
    /// Bubbles alive at the last measurement.
    pub bubbles: usize,
    pub mcs: u64,
    /// MCS of the whole protocol.
    pub mcs_total: u64,
    pub eccentricity: f64,
    pub attempts_per_second: f64,
    pub mcs_per_second: f64,
}

/// What [`Experiment::advance`] stopped at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Advance {
    /// A measurement was made (a measure step, or a stage's `measure_every`).
    Measured,
    /// A snapshot step was reached: the caller writes the snapshot.
    Snapshot,
    /// `pause` asked to stop; the run continues from here exactly.
    Paused,
    /// The protocol is done.
    Finished,
}

/// A running experiment: the simulation, the shear position and the measurements so far. A
/// clone goes on exactly as the original would (the random stream is cloned with it).
#[derive(Clone)]
pub struct Experiment {
    pub config: Config,
    pub sim: Simulation,
    pub shear: ShearState,
    pub recorder: Recorder,
    pub rows: Vec<Row>,
    substeps_done: u64,
    /// The row just measured is one a stage's `snapshot_every` keeps a snapshot of (set by
    /// the measurement, read before the next advance: never stored in a checkpoint).
    snapshot_now: bool,
    position: StagePosition,
    program: Program,
    /// A measurement found at most `protocol.stop_bubbles` bubbles.
    stopped: bool,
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
            substeps_done: 0,
            snapshot_now: false,
            position: StagePosition::default(),
            program: crate::protocol::program(&config.protocol),
            stopped: false,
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
            substeps_done,
            snapshot_now: false,
            position,
            program: crate::protocol::program(&config.protocol),
            stopped: false,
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
        self.substeps_done
    }

    /// Measurements of the whole protocol (shear cycles: 4 a cycle).
    pub fn total_substeps(&self) -> u64 {
        self.program.measurements()
    }

    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Done: every step run, or a measurement down to `stop_bubbles` bubbles.
    pub fn finished(&self) -> bool {
        self.stopped || self.position.step >= self.end()
    }

    /// The position past the last step. A stage protocol has one more, its closing row: the
    /// run's end is measured even when its stages do not end with a measurement.
    fn end(&self) -> u64 {
        self.program.len() + u64::from(self.config.protocol.kind == ProtocolKind::Stages)
    }

    /// Whether the run keeps a snapshot where [`advance`](Self::advance) just stopped: at a
    /// snapshot step, or after a measurement [`snapshot_due`](Self::snapshot_due); never at the
    /// end, whose snapshot the finished run writes.
    pub fn snapshot_after(&self, advance: Advance) -> bool {
        let due = match advance {
            Advance::Snapshot => true,
            Advance::Measured => self.snapshot_due(),
            Advance::Paused | Advance::Finished => false,
        };
        due && !self.finished()
    }

    /// Whether the measurement just made is one to keep a snapshot of: every `snapshot_every`
    /// cycles, or coarsening measurements (a stage protocol has snapshot steps instead).
    fn snapshot_due(&self) -> bool {
        let every = self.config.output.snapshot_every;
        let done = self.substeps_done;
        every > 0
            && match self.config.protocol.kind {
                ProtocolKind::Cycles => done.is_multiple_of(4) && (done / 4).is_multiple_of(every),
                ProtocolKind::Coarsening => done.is_multiple_of(every),
                ProtocolKind::Stages => false,
            }
            // A stage's `snapshot_every` counts its own rows, whatever `snapshot_every` says.
            || self.snapshot_now
    }

    /// Slides the rows to strain `gamma`. A slide step always brings the energy and the
    /// sampler up to date (as froth always did); a strain driven every MCS only drops what
    /// moved, and only when some row did.
    fn slide(&mut self, gamma: f64, always: bool) {
        let shifts = self.shear.slide_to(&mut self.sim.grid, gamma);
        if self.config.output.tracks {
            self.tracker
                .follow_slide(&self.sim.grid, &self.sim.cells, &shifts);
        }
        if always {
            self.recorder.follow_slide(&shifts);
            self.sim.resync_energy();
        } else if shifts.iter().any(|&d| d != 0) {
            self.recorder.follow_slide(&shifts);
            self.sim.rows_slid();
        }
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
        self.measure(label, false);
        self.rows.last().expect("a row was just pushed")
    }

    /// Where the run stands in its program.
    pub fn position(&self) -> StagePosition {
        self.position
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

    /// Runs the program on from where it stands, checking `pause` after every MCS, up to the
    /// next measurement or snapshot step, the end, or a pause. A paused run continues exactly
    /// where it left off — from this state or from its checkpoint — so pausing never changes
    /// the trajectory.
    pub fn advance(
        &mut self,
        every: u64,
        observer: &mut dyn FnMut(&Simulation, f64),
        pause: &dyn Fn() -> bool,
    ) -> Advance {
        self.snapshot_now = false;
        loop {
            if self.finished() {
                return Advance::Finished;
            }
            let index = self.position.step;
            let Some(step) = self.program.at(index).cloned() else {
                // The closing row of a stage protocol, unless its last step just measured.
                self.next_step();
                let last = self.rows.last();
                if last.is_some_and(|r| r.mcs == self.sim.mcs && r.strain == self.shear.gamma()) {
                    continue;
                }
                let label = self
                    .program
                    .label_before(index)
                    .unwrap_or(self.start_label());
                self.substeps_done += 1;
                self.measure(label, true);
                return Advance::Measured;
            };
            let done = match step {
                Step::Measure { label } => {
                    let label = label
                        .or_else(|| self.program.label_before(index))
                        .unwrap_or(self.start_label());
                    self.substeps_done += 1;
                    self.measure(label, true);
                    self.next_step();
                    return Advance::Measured;
                }
                Step::Snapshot => {
                    self.next_step();
                    return Advance::Snapshot;
                }
                Step::Slide {
                    target,
                    steps,
                    mcs,
                    temperature,
                    measure_every,
                    snapshot_every,
                    label,
                } => {
                    let from = *self.position.from_strain.get_or_insert(self.shear.gamma());
                    let to = target.strain_from(from);
                    let total = steps * mcs;
                    loop {
                        // Increments owed before the next MCS (all of them when none follow).
                        let due = self
                            .position
                            .mcs
                            .checked_div(mcs)
                            .map_or(steps, |done| (done + 1).min(steps));
                        while self.position.pieces < due {
                            let k = self.position.pieces + 1;
                            self.slide(increment(from, to, k, steps), true);
                            self.position.pieces = k;
                            if every > 0 {
                                observer(&self.sim, self.shear.angle_deg());
                            }
                        }
                        if self.position.mcs >= total {
                            break None;
                        }
                        let tick = Tick {
                            temperature,
                            label,
                            measure_every,
                            snapshot_every,
                            total,
                            driven: false,
                        };
                        if let Some(stop) = self.tick(tick, every, observer, pause) {
                            break Some(stop);
                        }
                    }
                }
                Step::Run {
                    mcs,
                    temperature,
                    drive,
                    measure_every,
                    snapshot_every,
                    label,
                } => {
                    let from = *self.position.from_strain.get_or_insert(self.shear.gamma());
                    loop {
                        if self.position.mcs >= mcs {
                            break None;
                        }
                        if drive != crate::protocol::Drive::Still {
                            self.slide(drive.strain(from, self.position.mcs + 1), false);
                        }
                        let tick = Tick {
                            temperature,
                            label,
                            measure_every,
                            snapshot_every,
                            total: mcs,
                            driven: drive != crate::protocol::Drive::Still,
                        };
                        if let Some(stop) = self.tick(tick, every, observer, pause) {
                            break Some(stop);
                        }
                    }
                }
            };
            match done {
                None => self.next_step(),
                Some(stop) => return stop,
            }
        }
    }

    /// One MCS of the current step, its rows, and a pause check; `Some` to return that.
    fn tick(
        &mut self,
        tick: Tick,
        every: u64,
        observer: &mut dyn FnMut(&Simulation, f64),
        pause: &dyn Fn() -> bool,
    ) -> Option<Advance> {
        if tick.driven {
            self.sim.run_mcs_driven(1, tick.temperature);
        } else {
            self.sim.run_mcs(1, tick.temperature);
        }
        self.position.mcs += 1;
        let t = self.position.mcs;
        if every > 0 && self.sim.mcs.is_multiple_of(every) {
            observer(&self.sim, self.shear.angle_deg());
        }
        let end = t == tick.total;
        if tick.measure_every > 0 && t.is_multiple_of(tick.measure_every) {
            self.substeps_done += 1;
            self.measure(tick.label, true);
            self.snapshot_now = tick.snapshot_every > 0
                && (t / tick.measure_every).is_multiple_of(tick.snapshot_every);
            if end {
                self.next_step();
            }
            return Some(Advance::Measured);
        }
        // A step's last MCS before a measure step is measured by that step, as its own row.
        let measured_next = end
            && matches!(
                self.program.at(self.position.step + 1),
                Some(Step::Measure { .. })
            );
        let every_row = self.config.output.measure_every;
        if every_row > 0 && self.sim.mcs.is_multiple_of(every_row) && !measured_next {
            self.measure(tick.label, false);
        }
        (!measured_next && pause()).then_some(Advance::Paused)
    }

    fn next_step(&mut self) {
        self.position = StagePosition {
            step: self.position.step + 1,
            ..StagePosition::default()
        };
    }

    fn start_label(&self) -> Label {
        Label {
            phase: Phase::Hold,
            temperature: self.config.protocol.temperature,
        }
    }

    /// Adds a row measured now; a protocol's own measurement (`counted`) may end the run at
    /// `stop_bubbles`.
    fn measure(&mut self, label: Label, counted: bool) {
        let (mut row, census) = self.recorder.measure(
            &mut self.sim,
            self.substeps_done,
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
            let end = self.program.mcs();
            let (grid, cells) = (&self.sim.grid, &self.sim.cells);
            acc.record(&self.config, end, grid, cells, &census.stats, self.sim.mcs);
        }
        let cycle = match self.config.protocol.kind {
            ProtocolKind::Cycles => row.cycle,
            ProtocolKind::Coarsening => 0.0,
            ProtocolKind::Stages => self.program.passes_after(self.position.step) as f64,
        };
        let stop = self.config.protocol.stop_bubbles;
        if counted && self.config.protocol.kind != ProtocolKind::Cycles && stop > 0 {
            self.stopped |= row.bubbles_alive <= stop;
        }
        self.rows.push(Row { cycle, ..row });
        if counted {
            self.record_tracks(&census);
        }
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

/// How the MCS of a step are run and measured.
#[derive(Debug, Clone, Copy)]
struct Tick {
    temperature: f64,
    label: Label,
    measure_every: u64,
    snapshot_every: u64,
    /// MCS of the whole step.
    total: u64,
    /// The strain moves before every MCS.
    driven: bool,
}

/// Where a run stands in its program: the step (its index in the program read out in full)
/// and how far that step has got. Checkpoints record it, so a run stopped inside a long step
/// continues from that MCS.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StagePosition {
    pub step: u64,
    /// Increments a slide step has made.
    pub pieces: u64,
    /// MCS the step has run.
    pub mcs: u64,
    /// The strain the step started at (slides and driven strains are reckoned from it).
    pub from_strain: Option<f64>,
}

/// What a run is told from outside while it goes: where to report progress, when to stop.
pub struct Hooks<'a> {
    pub on_progress: &'a mut dyn FnMut(&Progress),
    /// Set (e.g. by a signal) to checkpoint and return: at the end of the sub-step, or of the
    /// MCS when urgent.
    pub stop: &'a Stop,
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
    if config.is_3d() {
        return solid::run(config, out, hooks);
    }
    if output::is_complete(out) {
        return match output::config_difference(out, config) {
            None => Ok(Outcome::AlreadyComplete),
            Some(key) => Err(crate::FrothError::Input {
                path: out.to_path_buf(),
                message: format!(
                    "output directory holds a complete run of another config (they differ at `{key}`); choose another --out, or remove it to run it again"
                ),
            }),
        };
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

fn drive(
    dir: &RunDir,
    mut exp: Experiment,
    logs: &mut Logs,
    earlier_seconds: f64,
    hooks: Hooks,
) -> Result<Outcome> {
    let config = exp.config.clone();
    let started = Instant::now();
    let checkpoint_every = config.output.checkpoint_every;
    let attempts_at_start = exp.sim.stats.attempts;
    let seconds = |started: &Instant| earlier_seconds + started.elapsed().as_secs_f64();
    let stop = hooks.stop;
    let (budget, pause) = (
        config.output.checkpoint_budget,
        config.output.checkpoint_seconds,
    );
    // Seconds this session spent writing checkpoints, and when it last wrote one: a due one
    // waits while the budget is spent or the pause since the last has not passed. (A
    // checkpoint's fsyncs put the process to sleep; woken, it runs slower for a while, so
    // checkpoints of every few milliseconds cost far more than their own time.)
    let mut spent = 0.0;
    let last = std::cell::Cell::new(Instant::now());
    // A long step is checkpointed inside too (a late coarsening interval can run for hours);
    // where checkpoints fall plays no part in the trajectory.
    let inside = config.output.checkpoint_inside_seconds;
    let inside_due =
        || checkpoint_every > 0 && inside > 0.0 && last.get().elapsed().as_secs_f64() >= inside;
    while !exp.finished() {
        let advance = exp.advance(0, &mut |_, _| {}, &|| stop.urgent() || inside_due());
        logs.append(&mut exp)?;
        let done = exp.substeps_done();
        let cycle = done / 4;
        let measured = advance == Advance::Measured;
        if exp.snapshot_after(advance) {
            dir.write_snapshot(&exp)?;
        }
        let stopping = stop.requested() && !exp.finished();
        let due = measured
            && checkpoint_every > 0
            && done.is_multiple_of(checkpoint_every)
            && !exp.finished()
            && spent <= budget * started.elapsed().as_secs_f64()
            && last.get().elapsed().as_secs_f64() >= pause;
        if stopping || due || advance == Advance::Paused {
            let writing = Instant::now();
            logs.sync()?;
            checkpoint::save(dir.path(), &exp, logs, seconds(&started))?;
            spent += writing.elapsed().as_secs_f64();
            last.set(Instant::now());
        }
        let elapsed = started.elapsed().as_secs_f64().max(1e-9);
        (hooks.on_progress)(&Progress {
            cycle,
            cycles: config.protocol.cycles,
            substep: done,
            substeps_total: exp.total_substeps(),
            bubbles: exp.rows.last().map_or(0, |r| r.bubbles_alive),
            mcs: exp.sim.mcs,
            mcs_total: exp.program().mcs(),
            eccentricity: exp.rows.last().map_or(f64::NAN, |r| r.eccentricity),
            attempts_per_second: (exp.sim.stats.attempts - attempts_at_start) as f64 / elapsed,
            mcs_per_second: (exp.sim.stats.attempts - attempts_at_start) as f64
                / exp.sim.grid.sites() as f64
                / elapsed,
        });
        if stopping {
            return Ok(Outcome::Interrupted {
                substeps_done: done,
                mcs_into_substep: exp.position().mcs,
            });
        }
    }
    let summary = finish(dir, &exp, logs, seconds(&started))?;
    Ok(Outcome::Complete(Box::new(summary)))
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

//! Walking a protocol's program of steps (`crate::protocol::Program`): the one interpreter of
//! slides, runs, measure steps and snapshot steps that the 2D and the 3D experiment share. An
//! experiment says how it slides, runs an MCS and measures a row ([`Driver`]); where the walk
//! stands ([`Walk`]) is what its checkpoint records of the protocol.

use serde::{Deserialize, Serialize};

use crate::config::{Config, ProtocolKind};
use crate::protocol::{increment, Drive, Label, Phase, Program, Step};

/// What [`advance`] stopped at.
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

/// A run's program, where the run stands in it, and what its measurements decided.
#[derive(Debug, Clone)]
pub struct Walk {
    program: Program,
    kind: ProtocolKind,
    /// The protocol's measurements made so far.
    substeps_done: u64,
    position: StagePosition,
    /// The row just measured is one a stage's `snapshot_every` keeps a snapshot of (set by
    /// the measurement, read before the next advance: never stored in a checkpoint).
    snapshot_now: bool,
    /// A measurement found at most `protocol.stop_bubbles` bubbles.
    stopped: bool,
}

impl Walk {
    /// The walk of `config`'s protocol, `substeps_done` measurements made and at `position`
    /// (a fresh run: 0 and the default position).
    pub fn at(config: &Config, substeps_done: u64, position: StagePosition) -> Self {
        Self {
            program: crate::protocol::program(&config.protocol),
            kind: config.protocol.kind,
            substeps_done,
            position,
            snapshot_now: false,
            stopped: false,
        }
    }

    pub fn program(&self) -> &Program {
        &self.program
    }

    pub fn position(&self) -> StagePosition {
        self.position
    }

    pub fn substeps_done(&self) -> u64 {
        self.substeps_done
    }

    /// The cycle column of a row measured now: quarters of shear cycles, a stage protocol's
    /// passes, 0 while coarsening.
    pub fn cycle(&self) -> f64 {
        match self.kind {
            ProtocolKind::Cycles => self.substeps_done as f64 / 4.0,
            ProtocolKind::Coarsening => 0.0,
            ProtocolKind::Stages => self.program.passes_after(self.position.step) as f64,
        }
    }

    /// Done: every step run, or a measurement down to `stop_bubbles` bubbles.
    pub fn finished(&self) -> bool {
        self.stopped || self.position.step >= self.end()
    }

    /// The position past the last step. A stage protocol has one more, its closing row: the
    /// run's end is measured even when its stages do not end with a measurement.
    fn end(&self) -> u64 {
        self.program.len() + u64::from(self.kind == ProtocolKind::Stages)
    }

    fn next_step(&mut self) {
        self.position = StagePosition {
            step: self.position.step + 1,
            ..StagePosition::default()
        };
    }
}

/// What an experiment does at the walk's bidding.
pub trait Driver {
    fn config(&self) -> &Config;
    fn walk(&self) -> &Walk;
    fn walk_mut(&mut self) -> &mut Walk;
    /// The shear strain γ now.
    fn strain(&self) -> f64;
    /// MCS run so far.
    fn mcs(&self) -> u64;
    /// The MCS and strain of the latest row, if any.
    fn last_row_at(&self) -> Option<(u64, f64)>;
    /// Slides to strain `gamma`: a slide step's increment (`step`), or a strain driven every
    /// MCS.
    fn slide(&mut self, gamma: f64, step: bool);
    /// One MCS at `temperature`; `driven` when the strain moves before every MCS.
    fn run_mcs(&mut self, temperature: f64, driven: bool);
    /// Measures a row now and returns the bubbles it counted; `counted` for the protocol's
    /// own measurements (not the extra rows of `output.measure_every`).
    fn measure_row(&mut self, label: Label, counted: bool) -> usize;
}

/// Whether the run keeps a snapshot where [`advance`] just stopped: at a snapshot step, or
/// after a measurement that is one to keep (every `snapshot_every` cycles, or coarsening
/// measurements; a stage's own `snapshot_every`); never at the end, whose snapshot the
/// finished run writes.
pub fn snapshot_after<D: Driver>(d: &D, advance: Advance) -> bool {
    let walk = d.walk();
    let due = match advance {
        Advance::Snapshot => true,
        Advance::Measured => {
            let every = d.config().output.snapshot_every;
            let done = walk.substeps_done;
            every > 0
                && match walk.kind {
                    ProtocolKind::Cycles => {
                        done.is_multiple_of(4) && (done / 4).is_multiple_of(every)
                    }
                    ProtocolKind::Coarsening => done.is_multiple_of(every),
                    ProtocolKind::Stages => false,
                }
                // A stage's `snapshot_every` counts its own rows, whatever `snapshot_every` says.
                || walk.snapshot_now
        }
        Advance::Paused | Advance::Finished => false,
    };
    due && !walk.finished()
}

/// Adds a row measured now; a protocol's own measurement (`counted`) may end the run at
/// `stop_bubbles`.
pub fn measure<D: Driver>(d: &mut D, label: Label, counted: bool) {
    let bubbles = d.measure_row(label, counted);
    let stop = d.config().protocol.stop_bubbles;
    let walk = d.walk_mut();
    if counted && walk.kind != ProtocolKind::Cycles && stop > 0 {
        walk.stopped |= bubbles <= stop;
    }
}

/// The label of rows before any step has labelled them.
fn start_label(config: &Config) -> Label {
    Label {
        phase: Phase::Hold,
        temperature: config.protocol.temperature,
    }
}

/// A protocol measurement counted as one of its sub-steps.
fn measure_substep<D: Driver>(d: &mut D, label: Label) {
    d.walk_mut().substeps_done += 1;
    measure(d, label, true);
}

/// Runs the program on from where it stands, checking `pause` after every MCS, up to the
/// next measurement or snapshot step, the end, or a pause; `observe` sees the experiment
/// after each slide and every `every` MCS (0: never). A paused run continues exactly where
/// it left off — from this state or from its checkpoint — so pausing never changes the
/// trajectory.
pub fn advance<D: Driver>(
    d: &mut D,
    every: u64,
    observe: &mut dyn FnMut(&D),
    pause: &dyn Fn() -> bool,
) -> Advance {
    d.walk_mut().snapshot_now = false;
    loop {
        if d.walk().finished() {
            return Advance::Finished;
        }
        let index = d.walk().position.step;
        let Some(step) = d.walk().program.at(index).cloned() else {
            // The closing row of a stage protocol, unless its last step just measured.
            d.walk_mut().next_step();
            let now = (d.mcs(), d.strain());
            if d.last_row_at() == Some(now) {
                continue;
            }
            let label = d
                .walk()
                .program
                .label_before(index)
                .unwrap_or(start_label(d.config()));
            measure_substep(d, label);
            return Advance::Measured;
        };
        let done = match step {
            Step::Measure { label } => {
                let label = label
                    .or_else(|| d.walk().program.label_before(index))
                    .unwrap_or(start_label(d.config()));
                measure_substep(d, label);
                d.walk_mut().next_step();
                return Advance::Measured;
            }
            Step::Snapshot => {
                d.walk_mut().next_step();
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
                let strain = d.strain();
                let from = *d.walk_mut().position.from_strain.get_or_insert(strain);
                let to = target.strain_from(from);
                let total = steps * mcs;
                loop {
                    // Increments owed before the next MCS (all of them when none follow).
                    let position = d.walk().position;
                    let due = position
                        .mcs
                        .checked_div(mcs)
                        .map_or(steps, |done| (done + 1).min(steps));
                    let mut pieces = position.pieces;
                    while pieces < due {
                        pieces += 1;
                        d.slide(increment(from, to, pieces, steps), true);
                        d.walk_mut().position.pieces = pieces;
                        if every > 0 {
                            observe(d);
                        }
                    }
                    if d.walk().position.mcs >= total {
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
                    if let Some(stop) = run_tick(d, tick, every, observe, pause) {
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
                let strain = d.strain();
                let from = *d.walk_mut().position.from_strain.get_or_insert(strain);
                let driven = drive != Drive::Still;
                loop {
                    let done = d.walk().position.mcs;
                    if done >= mcs {
                        break None;
                    }
                    if driven {
                        d.slide(drive.strain(from, done + 1), false);
                    }
                    let tick = Tick {
                        temperature,
                        label,
                        measure_every,
                        snapshot_every,
                        total: mcs,
                        driven,
                    };
                    if let Some(stop) = run_tick(d, tick, every, observe, pause) {
                        break Some(stop);
                    }
                }
            }
        };
        match done {
            None => d.walk_mut().next_step(),
            Some(stop) => return stop,
        }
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

/// One MCS of the current step, its rows, and a pause check; `Some` to return that.
fn run_tick<D: Driver>(
    d: &mut D,
    tick: Tick,
    every: u64,
    observe: &mut dyn FnMut(&D),
    pause: &dyn Fn() -> bool,
) -> Option<Advance> {
    d.run_mcs(tick.temperature, tick.driven);
    d.walk_mut().position.mcs += 1;
    let t = d.walk().position.mcs;
    if every > 0 && d.mcs().is_multiple_of(every) {
        observe(d);
    }
    let end = t == tick.total;
    if tick.measure_every > 0 && t.is_multiple_of(tick.measure_every) {
        measure_substep(d, tick.label);
        let walk = d.walk_mut();
        walk.snapshot_now =
            tick.snapshot_every > 0 && (t / tick.measure_every).is_multiple_of(tick.snapshot_every);
        if end {
            walk.next_step();
        }
        return Some(Advance::Measured);
    }
    // A step's last MCS before a measure step is measured by that step, as its own row.
    let walk = d.walk();
    let measured_next = end
        && matches!(
            walk.program.at(walk.position.step + 1),
            Some(Step::Measure { .. })
        );
    let every_row = d.config().output.measure_every;
    if every_row > 0 && d.mcs().is_multiple_of(every_row) && !measured_next {
        measure(d, tick.label, false);
    }
    (!measured_next && pause()).then_some(Advance::Paused)
}

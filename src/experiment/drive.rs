//! Running an experiment in its run directory, the same for 2D and 3D: the walk advanced to
//! each measurement, its rows appended, snapshots and checkpoints written by the output
//! settings' policy, progress reported, and a stop request honoured with a checkpoint.

use std::time::Instant;

use super::output::RunDir;
use super::walk::{self, Advance, Driver};
use crate::error::Result;
use crate::stop::Stop;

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

/// What a run is told from outside while it goes: where to report progress, when to stop.
pub struct Hooks<'a> {
    pub on_progress: &'a mut dyn FnMut(&Progress),
    /// Set (e.g. by a signal) to checkpoint and return: at the end of the sub-step, or of the
    /// MCS when urgent.
    pub stop: &'a Stop,
}

/// How [`drive`] ended.
pub enum Ended<S> {
    Complete(S),
    /// Stopped on request after this many measurements, `mcs_into_substep` MCS into the step
    /// then running; a checkpoint was written.
    Interrupted {
        substeps_done: u64,
        mcs_into_substep: u64,
    },
}

/// What an experiment keeps in its run directory.
pub trait Persisted: Driver {
    /// The files it appends its rows to.
    type Logs;
    /// What its finished run sums up.
    type Summary;
    /// Writes what was measured since the last call.
    fn append(&mut self, logs: &mut Self::Logs) -> Result<()>;
    fn write_snapshot(&self, dir: &RunDir) -> Result<()>;
    /// Writes the checkpoint (the logs synced first), `seconds` of dynamics run in all.
    fn save(&self, dir: &RunDir, logs: &mut Self::Logs, seconds: f64) -> Result<()>;
    /// Bubbles and cavity eccentricity at the latest row (NaN where not measured).
    fn latest(&self) -> (usize, f64);
    /// Copy attempts so far, and the lattice's sites.
    fn attempts(&self) -> u64;
    fn sites(&self) -> usize;
    /// Writes a finished run's closing files and removes its checkpoint.
    fn finish(&self, dir: &RunDir, logs: &mut Self::Logs, seconds: f64) -> Result<Self::Summary>;
}

/// Runs `exp` on to its end in `dir`, after `earlier_seconds` of dynamics in earlier sessions.
pub fn drive<E: Persisted>(
    dir: &RunDir,
    mut exp: E,
    logs: &mut E::Logs,
    earlier_seconds: f64,
    hooks: Hooks,
) -> Result<Ended<E::Summary>> {
    let output = exp.config().output.clone();
    let cycles = exp.config().protocol.cycles;
    let started = Instant::now();
    let checkpoint_every = output.checkpoint_every;
    let attempts_at_start = exp.attempts();
    let seconds = |started: &Instant| earlier_seconds + started.elapsed().as_secs_f64();
    let stop = hooks.stop;
    // Seconds this session spent writing checkpoints, and when it last wrote one: a due one
    // waits while the budget is spent or the pause since the last has not passed. (A
    // checkpoint's fsyncs put the process to sleep; woken, it runs slower for a while, so
    // checkpoints of every few milliseconds cost far more than their own time.)
    let mut spent = 0.0;
    let last = std::cell::Cell::new(Instant::now());
    // A long step is checkpointed inside too (a late coarsening interval can run for hours);
    // where checkpoints fall plays no part in the trajectory.
    let inside = output.checkpoint_inside_seconds;
    let inside_due =
        || checkpoint_every > 0 && inside > 0.0 && last.get().elapsed().as_secs_f64() >= inside;
    while !exp.walk().finished() {
        let advance = walk::advance(&mut exp, 0, &mut |_| {}, &|| stop.urgent() || inside_due());
        exp.append(logs)?;
        let done = exp.walk().substeps_done();
        let measured = advance == Advance::Measured;
        if walk::snapshot_after(&exp, advance) {
            exp.write_snapshot(dir)?;
        }
        let finished = exp.walk().finished();
        let stopping = stop.requested() && !finished;
        let due = measured
            && checkpoint_every > 0
            && done.is_multiple_of(checkpoint_every)
            && !finished
            && spent <= output.checkpoint_budget * started.elapsed().as_secs_f64()
            && last.get().elapsed().as_secs_f64() >= output.checkpoint_seconds;
        if stopping || due || advance == Advance::Paused {
            let writing = Instant::now();
            exp.save(dir, logs, seconds(&started))?;
            spent += writing.elapsed().as_secs_f64();
            last.set(Instant::now());
        }
        let elapsed = started.elapsed().as_secs_f64().max(1e-9);
        let attempts = (exp.attempts() - attempts_at_start) as f64;
        let (bubbles, eccentricity) = exp.latest();
        (hooks.on_progress)(&Progress {
            cycle: done / 4,
            cycles,
            substep: done,
            substeps_total: exp.walk().program().measurements(),
            bubbles,
            mcs: exp.mcs(),
            mcs_total: exp.walk().program().mcs(),
            eccentricity,
            attempts_per_second: attempts / elapsed,
            mcs_per_second: attempts / exp.sites() as f64 / elapsed,
        });
        if stopping {
            return Ok(Ended::Interrupted {
                substeps_done: done,
                mcs_into_substep: exp.walk().position().mcs,
            });
        }
    }
    let summary = exp.finish(dir, logs, seconds(&started))?;
    Ok(Ended::Complete(summary))
}

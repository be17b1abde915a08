//! The study's experiment: shear cycles with hot and cold relaxation, measured into a run
//! directory (`config.toml`, `meta.json`, `timeseries.csv`, `summary.json`, `snapshots/`).

pub mod analysis;
pub mod checkpoint;
pub mod foam;
pub mod output;
pub mod record;

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::config::Config;
use crate::engine::Simulation;
use crate::error::Result;
use crate::init;
use crate::shear::{cycle_legs, increment_strain, ShearState};

pub use output::{Meta, RunDir, Summary};
pub use record::{Phase, Recorder, Row};

/// What a progress display is told after every sub-step.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    pub cycle: u64,
    pub cycles: u64,
    pub substep: u64,
    pub mcs: u64,
    pub eccentricity: f64,
    pub attempts_per_second: f64,
    pub mcs_per_second: f64,
}

/// A running experiment: the simulation, the shear position and the measurements so far.
pub struct Experiment {
    pub config: Config,
    pub sim: Simulation,
    pub shear: ShearState,
    pub recorder: Recorder,
    pub rows: Vec<Row>,
    substeps_done: u64,
}

impl Experiment {
    /// Builds the initial foam and takes the MCS 0 measurement.
    pub fn new(config: &Config) -> Result<Self> {
        let mut sim = init::prepare(config)?;
        let shear = ShearState::new(sim.grid.height());
        let mut recorder = Recorder::default();
        let row = recorder.measure(&mut sim, 0, Phase::Start, 0.0, config.protocol.temperature);
        Ok(Self {
            config: config.clone(),
            sim,
            shear,
            recorder,
            rows: vec![row],
            substeps_done: 0,
        })
    }

    pub fn substeps_done(&self) -> u64 {
        self.substeps_done
    }

    pub fn total_substeps(&self) -> u64 {
        4 * self.config.protocol.cycles
    }

    pub fn finished(&self) -> bool {
        self.substeps_done >= self.total_substeps()
    }

    /// Runs `n` MCS at `temperature`, adding `measure_every` rows inside the sub-step and
    /// showing the simulation to `observer` every `observe_every` MCS (0: never).
    fn relax_phase(
        &mut self,
        n: u64,
        temperature: f64,
        phase: Phase,
        ends_substep: bool,
        observe_every: u64,
        observer: &mut dyn FnMut(&Simulation, f64),
    ) {
        let every = self.config.output.measure_every;
        for i in 0..n {
            self.sim.run_mcs(1, temperature);
            if observe_every > 0 && self.sim.mcs.is_multiple_of(observe_every) {
                observer(&self.sim, self.shear.angle_deg());
            }
            let last = ends_substep && i + 1 == n;
            if every > 0 && self.sim.mcs.is_multiple_of(every) && !last {
                let row = self.recorder.measure(
                    &mut self.sim,
                    self.substeps_done,
                    phase,
                    self.shear.angle_deg(),
                    self.config.protocol.temperature,
                );
                self.rows.push(row);
            }
        }
    }

    fn slide(&mut self, gamma: f64) {
        let shifts = self.shear.slide_to(&mut self.sim.grid, gamma);
        self.recorder.follow_slide(&shifts);
        self.sim.resync_energy();
    }

    /// One sub-step: the slide (in `incremental` pieces), each piece followed by its share of
    /// hot and cold MCS; ends with a measurement.
    pub fn step(&mut self) {
        self.step_observed(0, &mut |_, _| {});
    }

    /// [`step`](Self::step), showing the simulation and the shear angle to `observer` after
    /// each slide and every `every` MCS (for animations; measurements are unchanged).
    pub fn step_observed(&mut self, every: u64, observer: &mut dyn FnMut(&Simulation, f64)) {
        let p = self.config.protocol.clone();
        let (from, to) = cycle_legs(p.max_angle_deg)[(self.substeps_done % 4) as usize];
        let n = p.incremental;
        for k in 1..=n {
            self.slide(increment_strain(from, to, k, n));
            if every > 0 {
                observer(&self.sim, self.shear.angle_deg());
            }
            let hot = p.hot_mcs * k / n - p.hot_mcs * (k - 1) / n;
            let cold = p.cold_mcs * k / n - p.cold_mcs * (k - 1) / n;
            let last = k == n;
            self.relax_phase(
                hot,
                p.temperature,
                Phase::Hot,
                last && cold == 0,
                every,
                observer,
            );
            self.relax_phase(cold, 0.0, Phase::Cold, last, every, observer);
        }
        self.substeps_done += 1;
        let phase = if p.cold_mcs > 0 {
            Phase::Cold
        } else {
            Phase::Hot
        };
        let row = self.recorder.measure(
            &mut self.sim,
            self.substeps_done,
            phase,
            self.shear.angle_deg(),
            p.temperature,
        );
        self.rows.push(row);
    }
}

/// What a run is told from outside while it goes: where to report progress, when to stop.
pub struct Hooks<'a> {
    pub on_progress: &'a mut dyn FnMut(&Progress),
    /// Set (e.g. by Ctrl-C) to finish the current sub-step, checkpoint and return.
    pub stop: &'a AtomicBool,
}

/// How a run ended.
#[derive(Debug, Clone)]
pub enum Outcome {
    Complete(Box<Summary>),
    /// Stopped on request after this many sub-steps; a checkpoint was written.
    Interrupted {
        substeps_done: u64,
    },
    /// `--resume` found the run already complete.
    AlreadyComplete,
}

/// Starts the experiment of `config` in the run directory `out`. The foam is built before the
/// directory is created, so a config that cannot be run leaves nothing behind.
pub fn run(config: &Config, out: &Path, hooks: Hooks) -> Result<Outcome> {
    let exp = Experiment::new(config)?;
    let dir = RunDir::create(out)?;
    dir.write_config(config)?;
    dir.write_snapshot(&exp)?;
    checkpoint::save(dir.path(), &exp, 0.0)?;
    drive(&dir, exp, 0.0, hooks)
}

/// Continues the run in `out` from its checkpoint (or from the start if it was killed before
/// the first one); the finished run is identical to one never interrupted.
pub fn resume(out: &Path, hooks: Hooks) -> Result<Outcome> {
    let dir = RunDir::open(out)?;
    if dir.is_complete() {
        return Ok(Outcome::AlreadyComplete);
    }
    let config = Config::from_file(&out.join("config.toml"))?;
    let ck = out.join(checkpoint::FILE_NAME);
    let (exp, seconds) = if ck.exists() {
        checkpoint::load(&ck, &config)?
    } else {
        let exp = Experiment::new(&config)?;
        dir.write_snapshot(&exp)?;
        (exp, 0.0)
    };
    drive(&dir, exp, seconds, hooks)
}

fn drive(dir: &RunDir, mut exp: Experiment, earlier_seconds: f64, hooks: Hooks) -> Result<Outcome> {
    let config = exp.config.clone();
    let started = Instant::now();
    let snapshot_every = config.output.snapshot_every;
    let checkpoint_every = config.output.checkpoint_every;
    let attempts_at_start = exp.sim.stats.attempts;
    let seconds = |started: &Instant| earlier_seconds + started.elapsed().as_secs_f64();
    while !exp.finished() {
        exp.step();
        let done = exp.substeps_done();
        let cycle = done / 4;
        if done.is_multiple_of(4)
            && snapshot_every > 0
            && cycle.is_multiple_of(snapshot_every)
            && !exp.finished()
        {
            dir.write_snapshot(&exp)?;
        }
        let stop = hooks.stop.load(Ordering::SeqCst);
        if (checkpoint_every > 0 && done.is_multiple_of(checkpoint_every) && !exp.finished())
            || stop
        {
            dir.write_timeseries(&exp.rows)?;
            checkpoint::save(dir.path(), &exp, seconds(&started))?;
        }
        let elapsed = started.elapsed().as_secs_f64().max(1e-9);
        (hooks.on_progress)(&Progress {
            cycle,
            cycles: config.protocol.cycles,
            substep: done,
            mcs: exp.sim.mcs,
            eccentricity: exp.rows.last().map_or(f64::NAN, |r| r.eccentricity),
            attempts_per_second: (exp.sim.stats.attempts - attempts_at_start) as f64 / elapsed,
            mcs_per_second: (exp.sim.stats.attempts - attempts_at_start) as f64
                / exp.sim.grid.sites() as f64
                / elapsed,
        });
        if stop && !exp.finished() {
            return Ok(Outcome::Interrupted {
                substeps_done: done,
            });
        }
    }
    dir.write_snapshot(&exp)?;
    dir.write_timeseries(&exp.rows)?;
    foam::write(dir.path(), &config)?;
    let summary = Summary::from_rows(&config, &exp.rows).expect("a run has an MCS 0 row");
    dir.write_summary(&summary)?;
    let meta = Meta::new(&config, &exp, seconds(&started), exp.sim.stats.attempts);
    dir.write_meta(&meta)?;
    dir.remove_checkpoint();
    Ok(Outcome::Complete(Box::new(summary)))
}

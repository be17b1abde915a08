//! The study's experiment: shear cycles with hot and cold relaxation, measured into a run
//! directory (`config.toml`, `meta.json`, `timeseries.csv`, `summary.json`, `snapshots/`).

pub mod output;
pub mod record;

use std::path::Path;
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

    /// Runs `n` MCS at `temperature`, adding `measure_every` rows inside the sub-step.
    fn relax_phase(&mut self, n: u64, temperature: f64, phase: Phase, ends_substep: bool) {
        let every = self.config.output.measure_every;
        for i in 0..n {
            self.sim.run_mcs(1, temperature);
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
        let p = self.config.protocol.clone();
        let (from, to) = cycle_legs(p.max_angle_deg)[(self.substeps_done % 4) as usize];
        let n = p.incremental;
        for k in 1..=n {
            self.slide(increment_strain(from, to, k, n));
            let hot = p.hot_mcs * k / n - p.hot_mcs * (k - 1) / n;
            let cold = p.cold_mcs * k / n - p.cold_mcs * (k - 1) / n;
            let last = k == n;
            self.relax_phase(hot, p.temperature, Phase::Hot, last && cold == 0);
            self.relax_phase(cold, 0.0, Phase::Cold, last);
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

/// Runs the whole experiment of `config` into the run directory `out`.
pub fn run(config: &Config, out: &Path, on_progress: &mut dyn FnMut(&Progress)) -> Result<Summary> {
    let dir = RunDir::create(out)?;
    dir.write_config(config)?;
    let started = Instant::now();
    let mut exp = Experiment::new(config)?;
    let snapshot_every = config.output.snapshot_every;
    dir.write_snapshot(&exp)?;
    let attempts_at_start = exp.sim.stats.attempts;
    let dynamics_started = Instant::now();
    while !exp.finished() {
        exp.step();
        let cycle_done = exp.substeps_done().is_multiple_of(4);
        let cycle = exp.substeps_done() / 4;
        if cycle_done
            && snapshot_every > 0
            && cycle.is_multiple_of(snapshot_every)
            && !exp.finished()
        {
            dir.write_snapshot(&exp)?;
            dir.write_timeseries(&exp.rows)?;
        }
        let elapsed = dynamics_started.elapsed().as_secs_f64().max(1e-9);
        on_progress(&Progress {
            cycle,
            cycles: config.protocol.cycles,
            substep: exp.substeps_done(),
            mcs: exp.sim.mcs,
            eccentricity: exp.rows.last().map_or(f64::NAN, |r| r.eccentricity),
            attempts_per_second: (exp.sim.stats.attempts - attempts_at_start) as f64 / elapsed,
        });
    }
    dir.write_snapshot(&exp)?;
    dir.write_timeseries(&exp.rows)?;
    let dynamics_seconds = dynamics_started.elapsed().as_secs_f64();
    let summary = Summary::from_rows(config, &exp);
    dir.write_summary(&summary)?;
    let meta = Meta::new(
        config,
        &exp,
        started.elapsed().as_secs_f64(),
        dynamics_seconds,
        exp.sim.stats.attempts - attempts_at_start,
    );
    dir.write_meta(&meta)?;
    Ok(summary)
}

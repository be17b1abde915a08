//! Healing a seeded foam before MCS 0, the same in 2D and 3D: rounds of `foam.relax_mcs` MCS
//! at `foam.relax_temperature` then as many at T = 0, stray fragments merged after each,
//! until every cell is whole and near its target size — or an error saying which key to
//! change.

use crate::cells::Cells;
use crate::config::{Config, TargetRule, Targets};
use crate::error::{FrothError, Result};

/// Rounds of relaxation tried before a foam that stays out of tolerance is an error.
const ROUNDS: usize = 8;

/// Runs the rounds: `run(sim, mcs, temperature)` runs and merges fragments, `check` judges
/// the foam after each round (see [`verdict`]).
pub fn rounds<S>(
    sim: &mut S,
    config: &Config,
    mut run: impl FnMut(&mut S, u64, f64),
    check: impl Fn(&S) -> Result<()>,
) -> Result<()> {
    let f = &config.foam;
    let mut outcome = Ok(());
    for _ in 0..ROUNDS {
        run(sim, f.relax_mcs, f.relax_temperature);
        run(sim, f.relax_mcs, 0.0);
        outcome = check(sim);
        if outcome.is_ok() || f.relax_mcs == 0 {
            break;
        }
    }
    outcome
}

/// How a check names what it judges: cells and their size in 2D or 3D.
pub struct Words {
    /// "bubbles", "cells".
    pub cells: &'static str,
    /// "a bubble's area", "a cell's volume".
    pub size: &'static str,
}

/// Every cell whole (`pieces(id)` connected pieces) and, where an area or volume constraint
/// holds (its type's λ > 0), within `foam.relax_area_tolerance` of its own target. Without one
/// (λ = 0, a coarsening foam) sizes are free; "as seeded" targets are the healed sizes
/// themselves, so not checked; frozen cells (obstacles) are as they were placed.
pub fn verdict(
    cells: &Cells,
    frozen_kinds: u16,
    config: &Config,
    pieces: impl Fn(u32) -> usize,
    words: Words,
) -> Result<()> {
    let lambda = config.cell_types().lambda_area;
    let as_seeded = config.foam.targets == Targets::Rule(TargetRule::AsSeeded);
    let (mut fragmented, mut deviation) = (0usize, 0.0f64);
    for id in cells.cell_ids() {
        let (k, a) = (cells.kind(id), cells.area(id));
        if a == 0 || (frozen_kinds >> k) & 1 == 1 {
            continue;
        }
        if pieces(id) > 1 {
            fragmented += 1;
        }
        let t = cells.target(id);
        if !as_seeded && lambda[k as usize] > 0.0 && t > 0.0 {
            deviation = deviation.max((a as f64 - t).abs() / t);
        }
    }
    if fragmented > 0 {
        return Err(FrothError::Init(format!(
            "{fragmented} {} are still fragmented after relaxation; raise foam.relax_mcs or lower foam.relax_temperature",
            words.cells
        )));
    }
    let tolerance = config.foam.relax_area_tolerance;
    if deviation > tolerance {
        let lambda_key = if config.types.cells.is_empty() {
            "model.lambda_bubble"
        } else {
            "the type's lambda_area"
        };
        return Err(FrothError::Init(format!(
            "{} deviates {:.1} % from its target after relaxation (allowed {} %, foam.relax_area_tolerance); raise foam.relax_mcs or {lambda_key}, or foam.relax_area_tolerance where contact energies compress cells at equilibrium",
            words.size,
            100.0 * deviation,
            100.0 * tolerance
        )));
    }
    Ok(())
}

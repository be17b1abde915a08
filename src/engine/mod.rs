//! Metropolis dynamics of the Cellular Potts Model (the reference, site-by-site sampler).

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::cells::{kind, Cells};
use crate::hamiltonian::Hamiltonian;
use crate::lattice::{Grid, Neighborhood};

/// Counters of the dynamics since the simulation was built.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct MoveStats {
    /// Copy attempts made (one MCS = one attempt per lattice site).
    pub attempts: u64,
    /// Attempts whose source and target ids differed (a ΔH was evaluated).
    pub evaluated: u64,
    /// Accepted copies.
    pub accepted: u64,
}

/// A lattice, its cells, its energy and the random stream that drives it.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub grid: Grid,
    pub cells: Cells,
    pub hamiltonian: Hamiltonian,
    copy_neighborhood: Neighborhood,
    copy_offsets: Vec<isize>,
    pub rng: Xoshiro256PlusPlus,
    /// H tracked incrementally by summing accepted ΔH.
    energy: f64,
    /// Monte Carlo steps completed.
    pub mcs: u64,
    pub stats: MoveStats,
    /// While true, no copy may change a cavity site or grow the cavity (used while the initial
    /// foam relaxes around a cavity of prescribed shape).
    pub freeze_cavity: bool,
}

impl Simulation {
    pub fn new(
        grid: Grid,
        mut cells: Cells,
        hamiltonian: Hamiltonian,
        copy_neighborhood: Neighborhood,
        seed: u64,
    ) -> Self {
        cells.recount(grid.interior().iter());
        let copy_offsets = copy_neighborhood
            .offsets()
            .iter()
            .map(|&(dx, dy)| grid.offset(dx, dy))
            .collect();
        let energy = hamiltonian.total(&grid, &cells);
        Self {
            grid,
            cells,
            hamiltonian,
            copy_neighborhood,
            copy_offsets,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            energy,
            mcs: 0,
            stats: MoveStats::default(),
            freeze_cavity: false,
        }
    }

    pub fn copy_neighborhood(&self) -> &Neighborhood {
        &self.copy_neighborhood
    }

    /// The incrementally tracked energy.
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// H recomputed from the lattice.
    pub fn recompute_energy(&self) -> f64 {
        self.hamiltonian.total(&self.grid, &self.cells)
    }

    /// Replaces the tracked energy by a full recomputation (after the lattice was edited
    /// outside the dynamics, e.g. by a shear slide) and returns it.
    pub fn resync_energy(&mut self) -> f64 {
        self.cells.recount(self.grid.interior().iter());
        self.energy = self.recompute_energy();
        self.energy
    }

    /// Runs `n` Monte Carlo steps at temperature `temperature` (0 accepts exactly ΔH ≤ 0).
    pub fn run_mcs(&mut self, n: u64, temperature: f64) {
        let attempts = n * self.grid.sites() as u64;
        for _ in 0..attempts {
            self.attempt(temperature);
        }
        self.mcs += n;
    }

    /// One copy attempt: a random site takes the id of a random copy neighbour with the
    /// Metropolis probability.
    #[inline(always)]
    pub fn attempt(&mut self, temperature: f64) {
        let (w, h) = (self.grid.width(), self.grid.height());
        self.stats.attempts += 1;
        let site = self.rng.random_range(0..(w * h) as u32) as usize;
        let (x, y) = (site % w, site / w);
        let k = self.rng.random_range(0..self.copy_offsets.len() as u32) as usize;
        let idx = self.grid.index(x, y);
        let old = self.grid.at(idx);
        let new = self.grid.at((idx as isize + self.copy_offsets[k]) as usize);
        if new == old || new == self.cells.wall_id() {
            return;
        }
        if self.freeze_cavity
            && (self.cells.kind(old) == kind::CAVITY || self.cells.kind(new) == kind::CAVITY)
        {
            return;
        }
        self.stats.evaluated += 1;
        let dh = self
            .hamiltonian
            .delta_h(&self.grid, &self.cells, idx, old, new);
        let accept = if dh <= 0.0 {
            true
        } else if temperature > 0.0 {
            self.rng.random::<f64>() < (-dh / temperature).exp()
        } else {
            false
        };
        if accept {
            self.grid.set(x, y, new);
            self.cells.transfer(old, new);
            self.energy += dh;
            self.stats.accepted += 1;
        }
    }

    /// Sets one site outside the dynamics, keeping areas and the tracked energy exact.
    pub fn force_set(&mut self, x: usize, y: usize, new: u32) {
        let idx = self.grid.index(x, y);
        let old = self.grid.at(idx);
        if old == new {
            return;
        }
        let dh = self
            .hamiltonian
            .delta_h(&self.grid, &self.cells, idx, old, new);
        self.grid.set(x, y, new);
        self.cells.transfer(old, new);
        self.energy += dh;
    }
}

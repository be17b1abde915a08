//! Metropolis dynamics of the Cellular Potts Model.
//!
//! Two samplers drive the same Markov chain. `Naive` is the reference: every attempt draws a
//! site and a copy neighbour. `Skip` draws only among the unlike pairs ([`PairSet`], kept
//! exact) and advances the attempt clock by the geometric number of no-op attempts the naive
//! sampler would have made in between, so the MCS clock keeps its meaning. `Auto` picks one of
//! the two per call; `Stripes` updates stripes in parallel (the same equilibrium, another
//! update order).

mod boltzmann;
pub mod cpu;
mod dynamics;
mod geometric;
mod masks;
mod pairs;
mod skip;
mod solid;
mod stripes;

pub use boltzmann::Acceptor;
pub use dynamics::{RING, RING_KEEPS_WHOLE};
pub use geometric::Geometric;
pub use pairs::PairSet;
pub use skip::SamplerMemory;
pub use solid::{cube_keeps_whole, Boundary3Memory, Simulation3};
pub use stripes::{stripe_count, MIN_STRIPE_ROWS};

use skip::SkipState;

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::cells::Cells;
use crate::hamiltonian::{Hamiltonian, IntegerEnergy};
use crate::lattice::{FastDiv, Grid, Neighborhood};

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

impl MoveStats {
    /// The counts made since `earlier` (counters of the same simulation, read before).
    pub fn since(&self, earlier: MoveStats) -> MoveStats {
        MoveStats {
            attempts: self.attempts - earlier.attempts,
            evaluated: self.evaluated - earlier.evaluated,
            accepted: self.accepted - earlier.accepted,
        }
    }
}

/// `auto` keeps the skip sampler at T > 0 up to this fraction of unlike copy pairs: measured
/// on this project's machine, skip and naive cost the same near 0.2 (peer foam at T ≈ 3, the
/// study's foam at T ≈ 12), and skip is 1.3–1.8× faster at the benchmarks' 0.14–0.17.
pub const AUTO_SKIP_MAX_UNLIKE: f64 = 0.19;

/// How copy attempts are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sampler {
    /// `skip` at T = 0, and at T > 0 while at most [`AUTO_SKIP_MAX_UNLIKE`] of the copy
    /// pairs are unlike (checked as each call starts); `naive` otherwise, where skipping saves
    /// too few attempts to pay for the candidate set. Both are the same chain, so mixing them
    /// is too. (Up to this version `auto` also kept to lattices of at most 2²⁰ sites; on huge
    /// pages and with the lattice rows prefetched, skip wins on large lattices too.)
    #[default]
    Auto,
    /// Every attempt draws a uniform site and copy neighbour (the reference).
    Naive,
    /// Draws only unlike pairs and skips the no-op attempts in between, exactly.
    Skip,
    /// Updates alternate horizontal stripes in parallel (the same equilibrium, a different
    /// update order; identical results for any thread count).
    Stripes,
}

/// A lattice, its cells, its energy and the random stream that drives it.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub grid: Grid,
    pub cells: Cells,
    pub hamiltonian: Hamiltonian,
    copy_neighborhood: Neighborhood,
    copy_offsets: Vec<isize>,
    /// Reach of the copy stencil: sites this close to an edge have ghost neighbours.
    copy_reach: usize,
    /// log2 of the copy stencil size rounded up to a power of two: one draw below
    /// `sites << copy_shift` picks a site and a neighbour together.
    copy_shift: u32,
    width_div: FastDiv,
    stride_div: FastDiv,
    pub rng: Xoshiro256PlusPlus,
    /// H tracked incrementally by summing accepted ΔH.
    energy: f64,
    /// `energy` missed a slide of the rows (see [`Simulation::rows_slid`]) and is off by its
    /// change until the next [`Simulation::correct_energy`].
    energy_stale: bool,
    /// Monte Carlo steps completed.
    pub mcs: u64,
    pub stats: MoveStats,
    /// While true, no copy may change a cavity site or grow the cavity (used while the initial
    /// foam relaxes around a cavity of prescribed shape).
    pub freeze_cavity: bool,
    pub sampler: Sampler,
    acceptor: Acceptor,
    /// The skip sampler's candidates and wait law; `None` until needed or after the grid was
    /// edited.
    skip_state: Option<SkipState>,
    /// Threads of the stripe sampler (0 = all cores).
    pub threads: usize,
    pool: Option<std::sync::Arc<rayon::ThreadPool>>,
    /// Refuse copies that would break a bubble in two (see [`dynamics`]'s `keeps_connected`);
    /// the sequential samplers honour it.
    pub connectivity: bool,
    /// Bit k: while `connectivity` is on, cells of type k are kept in one piece (the bubbles
    /// by default).
    pub connected_kinds: u16,
    /// Bit k: sites of type k never change and cells of type k never copy (obstacles); the
    /// sequential samplers honour it.
    pub frozen_kinds: u16,
    /// Storage offsets of the eight sites around a site, in ring order N, NE, E, SE, S, SW,
    /// W, NW.
    ring: [isize; 8],
}

impl Simulation {
    pub fn new(
        grid: Grid,
        mut cells: Cells,
        hamiltonian: Hamiltonian,
        copy_neighborhood: Neighborhood,
        seed: u64,
    ) -> Self {
        cells.recount(grid.interior_iter());
        hamiltonian.recount(&grid, &mut cells);
        let copy_offsets = grid.storage_offsets(&copy_neighborhood);
        let copy_reach = copy_neighborhood.reach();
        let copy_shift = copy_neighborhood.len().next_power_of_two().trailing_zeros();
        let width_div = FastDiv::new(grid.width());
        let stride_div = FastDiv::new(grid.stride());
        let energy = hamiltonian.total(&grid, &cells);
        let ring = RING.map(|(dx, dy)| grid.offset(dx, dy));
        Self {
            grid,
            cells,
            hamiltonian,
            copy_neighborhood,
            copy_offsets,
            copy_reach,
            copy_shift,
            width_div,
            stride_div,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            energy,
            energy_stale: false,
            mcs: 0,
            stats: MoveStats::default(),
            freeze_cavity: false,
            sampler: Sampler::default(),
            acceptor: Acceptor::default(),
            skip_state: None,
            threads: 1,
            pool: None,
            connectivity: false,
            connected_kinds: 1 << crate::cells::kind::BUBBLE,
            frozen_kinds: 0,
            ring,
        }
    }

    pub fn copy_neighborhood(&self) -> &Neighborhood {
        &self.copy_neighborhood
    }

    /// The incrementally tracked energy (off by the change of slides made since the last
    /// [`correct_energy`](Self::correct_energy) while [`energy_is_stale`](Self::energy_is_stale)).
    pub fn energy(&self) -> f64 {
        self.energy
    }

    pub fn energy_is_stale(&self) -> bool {
        self.energy_stale
    }

    /// H recomputed from the lattice.
    pub fn recompute_energy(&self) -> f64 {
        self.hamiltonian.total(&self.grid, &self.cells)
    }

    /// Replaces the tracked energy by a full recomputation, which it returns, where the
    /// lattice was changed only by the dynamics (sums of ΔH may round; nothing else to redo).
    pub fn correct_energy(&mut self) -> f64 {
        self.energy = self.recompute_energy();
        self.energy_stale = false;
        self.energy
    }

    /// Replaces the tracked energy by a full recomputation (after the lattice was edited
    /// outside the dynamics, e.g. by a shear slide) and returns it.
    /// Call this after any edit of `grid` outside the dynamics: it also drops the sampler's
    /// candidate pairs, which are rebuilt on the next MCS.
    pub fn resync_energy(&mut self) -> f64 {
        self.skip_state = None;
        self.cells.recount(self.grid.interior_iter());
        self.hamiltonian.recount(&self.grid, &mut self.cells);
        self.correct_energy()
    }

    /// After the rows of `grid` were slid (each row rotated, as `ShearState::slide_to` does),
    /// lighter than [`resync_energy`](Self::resync_energy) for slides every MCS: a rotation
    /// keeps every area, so nothing is recounted, and no copy's ΔH depends on the total, so
    /// the energy is left to be recomputed at the next measurement; the sampler's candidate
    /// pairs moved with the rows and are dropped.
    /// A perimeter term's perimeters do change with a slide: they are recounted.
    pub fn rows_slid(&mut self) {
        self.skip_state = None;
        self.energy_stale = true;
        self.hamiltonian.recount(&self.grid, &mut self.cells);
    }

    /// Whether some copies are forbidden by a frozen type or the held cavity.
    pub fn any_frozen(&self) -> bool {
        self.freeze_cavity || self.frozen_kinds != 0
    }

    /// The frozen types, the cavity's included while it is held.
    pub(crate) fn frozen_kinds_now(&self) -> u16 {
        self.frozen_kinds | (u16::from(self.freeze_cavity) << crate::cells::kind::CAVITY)
    }

    /// [`run_mcs`](Self::run_mcs) in a strain driven every MCS: `auto` runs naive while the
    /// rows have just slid, since skip would rebuild its candidate pairs for every MCS (a
    /// 25 200-site foam sheared for 3000 MCS, one slide each: skip 3.7–4.0 s, naive 2.2–2.3 s,
    /// at T = 0 and at T = 0.5).
    pub fn run_mcs_driven(&mut self, n: u64, temperature: f64) {
        let keep = self.sampler;
        if keep == Sampler::Auto && self.skip_state.is_none() {
            self.sampler = Sampler::Naive;
        }
        self.run_mcs(n, temperature);
        self.sampler = keep;
    }

    /// Runs `n` Monte Carlo steps at temperature `temperature` (0 accepts exactly ΔH ≤ 0).
    pub fn run_mcs(&mut self, n: u64, temperature: f64) {
        self.acceptor.set_temperature(temperature);
        let attempts = n * self.grid.sites() as u64;
        match self.sampler {
            Sampler::Naive => self.run_naive(attempts),
            Sampler::Skip => self.run_skipping(attempts),
            Sampler::Auto => {
                if temperature == 0.0 || self.unlike_fraction() <= AUTO_SKIP_MAX_UNLIKE {
                    self.run_skipping(attempts)
                } else {
                    self.skip_state = None;
                    self.run_naive(attempts)
                }
            }
            Sampler::Stripes => {
                let pool = self.thread_pool();
                for _ in 0..n {
                    self.stripe_mcs(&pool);
                }
            }
        }
        self.mcs += n;
    }

    /// The stripe sampler's worker threads, built on first use.
    fn thread_pool(&mut self) -> std::sync::Arc<rayon::ThreadPool> {
        let threads = self.threads;
        self.pool
            .get_or_insert_with(|| {
                std::sync::Arc::new(
                    rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .expect("a thread pool"),
                )
            })
            .clone()
    }

    cpu::by_cpu_level! {
        /// `attempts` naive attempts (see `naive_loop`), compiled for the processor's level
        /// and the energy's form.
        fn run_naive => naive_loop
    }

    /// `attempts` naive attempts, drawn in blocks: a block's (site, neighbour) choices are drawn
    /// first, then tried in order. The choices do not depend on the state, so this is the same
    /// chain; having the block's addresses ahead lets the memory loads overlap.
    #[inline(always)]
    fn naive_loop<const F: u8>(&mut self, attempts: u64, integer: Option<IntegerEnergy>) {
        const BLOCK: usize = 64;
        let (width_div, shift) = (self.width_div, self.copy_shift);
        // One uniform draw over (site, padded neighbour slot); slots past the stencil are
        // drawn again, so (site, k) is uniform over sites × stencil.
        let draws = (self.grid.sites() as u64) << shift;
        let mask = (1u64 << shift) - 1;
        let mut d = self.dynamics(integer);
        let stencil = d.copy_offsets.len();
        let mut block = [(0usize, 0usize); BLOCK];
        let mut left = attempts;
        while left > 0 {
            let n = (left as usize).min(BLOCK);
            for slot in &mut block[..n] {
                let pair = loop {
                    let r = d.rng.random_range(0..draws);
                    if ((r & mask) as usize) < stencil {
                        break r;
                    }
                };
                let (y, x) = width_div.div_rem((pair >> shift) as usize);
                *slot = (d.geometry.index(x, y), (pair & mask) as usize);
            }
            for &(idx, k) in &block[..n] {
                d.try_copy::<F>(idx, k, None);
            }
            left -= n as u64;
        }
        d.stats.attempts += attempts;
        let outcome = d.finish();
        self.settle(outcome);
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
        if let Some(p) = &self.hamiltonian.perimeter {
            let (d_old, d_new) = p.changes(self.grid.raw(), idx, old, new);
            let perimeters = self.cells.perimeters_mut();
            perimeters[old as usize] += d_old;
            perimeters[new as usize] += d_new;
        }
        self.grid.set(x, y, new);
        self.cells.transfer(old, new);
        self.energy += dh;
        self.skip_state = None;
    }
}

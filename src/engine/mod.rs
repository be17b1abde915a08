//! Metropolis dynamics of the Cellular Potts Model.
//!
//! Two samplers drive the same Markov chain. `Naive` is the reference: every attempt draws a
//! site and a copy neighbour. `Skip` draws only among candidate unlike pairs ([`PairSet`]) and
//! advances the attempt clock by the geometric number of no-op attempts the naive sampler
//! would have made in between, so the MCS clock keeps its meaning.

mod boltzmann;
mod geometric;
mod pairs;
mod stripes;

pub use boltzmann::Acceptor;
pub use geometric::Geometric;
pub use pairs::PairSet;
pub use stripes::{stripe_count, MIN_STRIPE_ROWS};

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::cells::{kind, Cells};
use crate::hamiltonian::Hamiltonian;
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

/// `auto` keeps the skip sampler at T > 0 up to this fraction of unlike copy pairs: measured
/// on this project's machine, skip and naive cost the same near 0.2 (peer foam at T ≈ 3, the
/// study's foam at T ≈ 12), and skip is 1.3–1.8× faster at the benchmarks' 0.14–0.17.
pub const AUTO_SKIP_MAX_UNLIKE: f64 = 0.19;

/// How copy attempts are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sampler {
    /// `skip` at T = 0, and at T > 0 while at most [`AUTO_SKIP_MAX_UNLIKE`] of the copy pairs
    /// are unlike (checked as each call starts); `naive` otherwise, where skipping saves too
    /// few attempts to pay for the candidate set. Both are the same chain, so mixing them is
    /// too.
    #[default]
    Auto,
    /// Every attempt draws a uniform site and copy neighbour (the reference).
    Naive,
    /// Draws only candidate unlike pairs and skips the no-op attempts in between, exactly.
    Skip,
    /// Updates alternate horizontal stripes in parallel (the same equilibrium, a different
    /// update order; identical results for any thread count).
    Stripes,
}

/// What the skip sampler keeps between calls: its candidates, the capacity C ≥ |pairs| it
/// draws over and the law of the waits for that capacity.
#[derive(Debug, Clone)]
struct SkipState {
    pairs: PairSet,
    capacity: u64,
    waits: Geometric,
}

/// A lattice, its cells, its energy and the random stream that drives it.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub grid: Grid,
    pub cells: Cells,
    pub hamiltonian: Hamiltonian,
    copy_neighborhood: Neighborhood,
    copy_offsets: Vec<isize>,
    /// `copy_opposite[k]` is the index of the offset −offset(k).
    copy_opposite: Vec<usize>,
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
        let copy_offsets = copy_neighborhood
            .offsets()
            .iter()
            .map(|&(dx, dy)| grid.offset(dx, dy))
            .collect();
        let copy_opposite = copy_neighborhood
            .offsets()
            .iter()
            .map(|&(dx, dy)| {
                copy_neighborhood
                    .offsets()
                    .iter()
                    .position(|&o| o == (-dx, -dy))
                    .expect("stencils are symmetric")
            })
            .collect();
        let copy_reach = copy_neighborhood.reach();
        let copy_shift = copy_neighborhood.len().next_power_of_two().trailing_zeros();
        let width_div = FastDiv::new(grid.width());
        let stride_div = FastDiv::new(grid.stride());
        let energy = hamiltonian.total(&grid, &cells);
        Self {
            grid,
            cells,
            hamiltonian,
            copy_neighborhood,
            copy_offsets,
            copy_opposite,
            copy_reach,
            copy_shift,
            width_div,
            stride_div,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            energy,
            mcs: 0,
            stats: MoveStats::default(),
            freeze_cavity: false,
            sampler: Sampler::default(),
            acceptor: Acceptor::default(),
            skip_state: None,
            threads: 1,
            pool: None,
        }
    }

    /// Checks the skip sampler's invariant: its candidates are exactly the unlike, non-wall
    /// copy pairs, each once. For tests; builds the set if it does not exist.
    pub fn candidate_pairs_are_exact(&mut self) -> bool {
        let wall = self.cells.wall_id();
        self.skip_state_or_build();
        let pairs = &self.skip_state.as_ref().expect("built above").pairs;
        let mut listed: Vec<(usize, usize)> = (0..pairs.len()).map(|i| pairs.get(i)).collect();
        let n = listed.len();
        listed.sort_unstable();
        listed.dedup();
        if listed.len() != n {
            return false;
        }
        let mut unlike = 0;
        for y in 0..self.grid.height() {
            for x in 0..self.grid.width() {
                let idx = self.grid.index(x, y);
                for (k, &off) in self.copy_offsets.iter().enumerate() {
                    let nb = self.grid.at((idx as isize + off) as usize);
                    let is_unlike = nb != self.grid.at(idx) && nb != wall;
                    if is_unlike != pairs.contains(idx, k) {
                        return false;
                    }
                    unlike += is_unlike as usize;
                }
            }
        }
        unlike == n
    }

    /// Fraction of the copy pairs (site, neighbour k) that are unlike and not from the wall:
    /// the fraction of naive attempts that evaluate a move. Builds the skip sampler's set.
    pub fn unlike_fraction(&mut self) -> f64 {
        let total = (self.grid.sites() * self.copy_offsets.len()) as f64;
        self.skip_state_or_build().pairs.len() as f64 / total
    }

    fn skip_state_or_build(&mut self) -> &mut SkipState {
        let wall = self.cells.wall_id();
        self.skip_state.get_or_insert_with(|| SkipState {
            pairs: PairSet::build(&self.grid, &self.copy_offsets, wall),
            capacity: 0,
            waits: Geometric::default(),
        })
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
    /// Call this after any edit of `grid` outside the dynamics: it also drops the sampler's
    /// candidate pairs, which are rebuilt on the next MCS.
    pub fn resync_energy(&mut self) -> f64 {
        self.skip_state = None;
        self.cells.recount(self.grid.interior_iter());
        self.energy = self.recompute_energy();
        self.energy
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

    /// `attempts` naive attempts, drawn in blocks: a block's (site, neighbour) choices are drawn
    /// first, then tried in order. The choices do not depend on the state, so this is the same
    /// chain; having the block's addresses ahead lets the memory loads overlap.
    fn run_naive(&mut self, attempts: u64) {
        const BLOCK: usize = 64;
        let mut block = [(0usize, 0usize); BLOCK];
        let mut left = attempts;
        while left > 0 {
            let n = (left as usize).min(BLOCK);
            for slot in &mut block[..n] {
                *slot = self.draw_pair();
            }
            for &(idx, k) in &block[..n] {
                self.try_copy(idx, k, None);
            }
            left -= n as u64;
        }
        self.stats.attempts += attempts;
    }

    /// A uniform (site, copy neighbour) pair: storage index and neighbour slot.
    #[inline(always)]
    fn draw_pair(&mut self) -> (usize, usize) {
        // One uniform draw over (site, padded neighbour slot); slots past the stencil are
        // drawn again, so (site, k) is uniform over sites × stencil.
        let draws = (self.grid.sites() as u64) << self.copy_shift;
        let mask = (1u64 << self.copy_shift) - 1;
        let pair = loop {
            let r = self.rng.random_range(0..draws);
            if ((r & mask) as usize) < self.copy_offsets.len() {
                break r;
            }
        };
        let (y, x) = self.width_div.div_rem((pair >> self.copy_shift) as usize);
        (self.grid.index(x, y), (pair & mask) as usize)
    }

    /// Interior (x, y) of a storage index.
    #[inline(always)]
    fn coordinates(&self, idx: usize) -> (usize, usize) {
        let pad = self.grid.pad();
        let (row, col) = self.stride_div.div_rem(idx);
        (col - pad, row - pad)
    }

    /// The Metropolis step on pair (site at storage index `idx`, copy neighbour `k`) at the
    /// acceptor's temperature. Returns the site's former id if it changed. The uphill decision
    /// uses `accept_word` when one was drawn ahead, else a uniform drawn only when needed.
    #[inline(always)]
    fn try_copy(&mut self, idx: usize, k: usize, accept_word: Option<u64>) -> Option<u32> {
        let old = self.grid.at(idx);
        let new = self.grid.at((idx as isize + self.copy_offsets[k]) as usize);
        if new == old || new == self.cells.wall_id() {
            return None;
        }
        if self.freeze_cavity
            && (self.cells.kind(old) == kind::CAVITY || self.cells.kind(new) == kind::CAVITY)
        {
            return None;
        }
        self.stats.evaluated += 1;
        let dh = self
            .hamiltonian
            .delta_h(&self.grid, &self.cells, idx, old, new);
        let accepted = match accept_word {
            Some(word) => self.acceptor.accepts_word(dh, word),
            None => self.acceptor.accepts(dh, &mut self.rng),
        };
        if !accepted {
            return None;
        }
        let (x, y) = self.coordinates(idx);
        self.grid.set(x, y, new);
        self.cells.transfer(old, new);
        self.energy += dh;
        self.stats.accepted += 1;
        Some(old)
    }

    /// `attempts` naive-equivalent attempts with the skip sampler.
    ///
    /// Candidates are drawn from a capacity `C ≥ |pairs|`: an index past the end is a
    /// phantom pair, a no-op. With C fixed between resizes, the number of skipped attempts per
    /// draw is geometric with the constant p = C / (sites · K), sampled from a precomputed
    /// table; C follows the set size with a little slack either way (and is kept between
    /// calls), so that rebuilding the table is rare and phantom draws few.
    ///
    /// The three uniform words of each draw (wait, index, acceptance) are drawn `AHEAD` draws
    /// early: they
    /// do not depend on the state, so this is the same chain, and knowing the coming indices
    /// lets their candidate and lattice lines be prefetched while the current draw is decided.
    fn run_skipping(&mut self, attempts: u64) {
        const AHEAD: usize = 8;
        self.skip_state_or_build();
        let SkipState {
            mut pairs,
            mut capacity,
            mut waits,
        } = self.skip_state.take().expect("built above");
        let total_pairs = (self.grid.sites() * self.copy_offsets.len()) as u64;
        let mut remaining = attempts;
        let mut ahead = [[0u64; 3]; AHEAD];
        for slot in &mut ahead {
            *slot = self.rng.random();
        }
        let mut head = 0;
        loop {
            let len = pairs.len() as u64;
            if len == 0 {
                break;
            }
            if len > capacity || len + len / 16 < capacity {
                capacity = (len + len / 32 + 16).min(total_pairs);
                waits = Geometric::new(capacity as f64 / total_pairs as f64);
            }
            let [wait_word, index_word, accept_word] = ahead[head];
            ahead[head] = self.rng.random();
            self.prefetch_draw(&pairs, ahead[head][1], capacity, false);
            let half = ahead[(head + AHEAD / 2) % AHEAD][1];
            self.prefetch_draw(&pairs, half, capacity, true);
            head = (head + 1) % AHEAD;
            // Memoryless, so cutting the wait at the end of the budget is exact.
            let skipped = waits.sample_from(wait_word, &mut self.rng);
            if skipped >= remaining {
                break;
            }
            remaining -= skipped + 1;
            let i = crate::rng::below_from(index_word, capacity, &mut self.rng);
            if i < len {
                let (idx, k) = pairs.get(i as usize);
                if let Some(old) = self.try_copy(idx, k, Some(accept_word)) {
                    self.update_pairs_after_copy(&mut pairs, idx, old);
                }
            }
        }
        self.stats.attempts += attempts;
        self.skip_state = Some(SkipState {
            pairs,
            capacity,
            waits,
        });
    }

    /// Prefetch hints for a coming draw with index word `word`: its candidate's slot in the
    /// list, or (`lattice`, a later stage, when that slot is likely in cache) the lattice rows
    /// around its site.
    #[inline(always)]
    fn prefetch_draw(&self, pairs: &PairSet, word: u64, capacity: u64, lattice: bool) {
        let i = crate::rng::below_hint(word, capacity) as usize;
        if i >= pairs.len() {
            return;
        }
        if !lattice {
            prefetch(pairs.slot_ptr(i));
            return;
        }
        let (idx, _) = pairs.get(i);
        let ids = self.grid.raw().as_ptr();
        let stride = self.grid.stride();
        for row in [idx.wrapping_sub(stride), idx, idx + stride] {
            prefetch(ids.wrapping_add(row.wrapping_sub(1)));
        }
    }

    /// After site `idx` went from `old` to its new id, a pair between it and copy neighbour k,
    /// in either direction, was unlike exactly when the neighbour's id differed from `old` and
    /// is now exactly when it differs from the new id: only neighbours holding one of the two
    /// ids change membership (neither is the wall's).
    #[inline(always)]
    fn update_pairs_after_copy(&self, pairs: &mut PairSet, idx: usize, old: u32) {
        let new = self.grid.at(idx);
        let (mut joins, mut leaves) = (0u64, 0u64);
        for (k, &off) in self.copy_offsets.iter().enumerate() {
            let nb = self.grid.at((idx as isize + off) as usize);
            joins |= ((nb == old) as u64) << k;
            leaves |= ((nb == new) as u64) << k;
        }
        let (x, y) = self.coordinates(idx);
        let r = self.copy_reach;
        let (w, h) = (self.grid.width(), self.grid.height());
        let inner = x >= r && x + r < w && y >= r && y + r < h;
        let canonical = |k: usize| {
            if inner {
                (idx as isize + self.copy_offsets[k]) as usize
            } else {
                // A ghost neighbour: key the pair by the interior site it mirrors.
                let (dx, dy) = self.copy_neighborhood.offsets()[k];
                let nx = (x as isize + dx as isize).rem_euclid(w as isize) as usize;
                let ny = (y as isize + dy as isize).rem_euclid(h as isize) as usize;
                self.grid.index(nx, ny)
            }
        };
        while joins != 0 {
            let k = joins.trailing_zeros() as usize;
            joins &= joins - 1;
            pairs.insert_absent(idx, k);
            pairs.insert_absent(canonical(k), self.copy_opposite[k]);
        }
        while leaves != 0 {
            let k = leaves.trailing_zeros() as usize;
            leaves &= leaves - 1;
            pairs.remove_present(idx, k);
            pairs.remove_present(canonical(k), self.copy_opposite[k]);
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
        self.skip_state = None;
    }
}

/// A hint to bring the cache line holding `p` closer; any address will do.
#[inline(always)]
fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch is only a hint: it never faults and changes no state, whatever the
    // address (the pointer is never dereferenced).
    unsafe {
        std::arch::x86_64::_mm_prefetch(p as *const i8, std::arch::x86_64::_MM_HINT_T0);
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

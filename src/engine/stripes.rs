//! The stripe sampler: one MCS updates the lattice in horizontal stripes, the even stripes
//! together then the odd ones, each stripe making as many attempts as it has sites, with
//! sites and copy neighbours drawn uniformly inside it. Stripes active together are separated
//! by a whole inactive stripe, thicker than any stencil reaches, so no thread reads a site
//! another writes; the stripe boundaries move by a random offset every MCS. Every stripe draws
//! from its own stream, derived from the run's stream and the stripe's index, so the result is
//! the same for any number of threads.
//!
//! Cell areas are shared counters (relaxed atomics): a bubble is almost never in two active
//! stripes at once (stripes are at least 32 rows), and if it is, its count stays exact and
//! only the two area ΔH read a value one move old.

use std::sync::atomic::{AtomicI64, Ordering};

use rand::{Rng, RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

use super::Simulation;
use crate::lattice::{FastDiv, SiteRead};
use crate::rng::derive_seed;

/// The thinnest stripe: thicker than any stencil and than a typical bubble.
pub const MIN_STRIPE_ROWS: usize = 32;

/// The lattice storage shared by the stripe workers.
#[derive(Clone, Copy)]
struct SharedIds {
    ptr: *mut u32,
    len: usize,
}

// SAFETY: workers write only the storage of sites in their own stripe (and those sites' ghost
// copies, which no other active stripe reads: see the module docs), and read only within
// `pad` rows of their stripe, which no other active stripe writes.
unsafe impl Send for SharedIds {}
unsafe impl Sync for SharedIds {}

impl SiteRead for SharedIds {
    #[inline(always)]
    fn base_ptr(&self) -> *const u32 {
        self.ptr
    }

    #[inline(always)]
    fn read(&self, i: usize) -> u32 {
        debug_assert!(i < self.len);
        // SAFETY: in bounds as for slices (stencils no deeper than the padding); no other
        // thread writes this index during the phase (module docs).
        unsafe { self.ptr.add(i).read() }
    }
}

/// Number of stripes of a lattice `height` rows high: even, each at least `MIN_STRIPE_ROWS`
/// rows; 1 when the lattice is too low for two.
pub fn stripe_count(height: usize, reach: usize) -> usize {
    let min_rows = MIN_STRIPE_ROWS.max(2 * reach + 1);
    let s = height / min_rows;
    if s < 2 {
        1
    } else {
        s - s % 2
    }
}

#[derive(Default)]
struct StripeTally {
    adhesion_dh: f64,
    evaluated: u64,
    accepted: u64,
}

impl Simulation {
    /// One MCS of the stripe sampler on the threads of `pool`.
    pub(super) fn stripe_mcs(&mut self, pool: &rayon::ThreadPool) {
        let (w, h) = (self.grid.width(), self.grid.height());
        let reach = self
            .hamiltonian
            .adhesion
            .neighborhood()
            .reach()
            .max(self.copy_reach);
        let stripes = stripe_count(h, reach);
        let y0 = self.rng.random_range(0..h);
        let base = self.rng.next_u64();
        let area_before = self.hamiltonian.area.total(&self.cells);
        let mut tally = StripeTally::default();
        for phase in 0..stripes.min(2) {
            let active: Vec<usize> = (phase..stripes).step_by(2).collect();
            let ids = SharedIds {
                ptr: self.grid.raw_mut().as_mut_ptr(),
                len: self.grid.raw().len(),
            };
            let areas_ptr = self.cells.areas_mut();
            // SAFETY: AtomicI64 has the size and alignment of i64 (checked below), and during
            // the phase every access to the counters goes through these atomics.
            const _: () = assert!(
                std::mem::align_of::<AtomicI64>() == std::mem::align_of::<i64>()
                    && std::mem::size_of::<AtomicI64>() == std::mem::size_of::<i64>()
            );
            let areas: &[AtomicI64] = unsafe { &*(areas_ptr as *mut [i64] as *const [AtomicI64]) };
            let this = &*self;
            let tallies: Vec<StripeTally> = pool.install(|| {
                active
                    .par_iter()
                    .map(|&i| {
                        let first = (y0 + i * h / stripes) % h;
                        let rows = (i + 1) * h / stripes - i * h / stripes;
                        let mut rng =
                            Xoshiro256PlusPlus::seed_from_u64(derive_seed(base, i as u64));
                        this.stripe_sweep(ids, areas, first, rows, w * rows, &mut rng)
                    })
                    .collect()
            });
            for t in tallies {
                tally.adhesion_dh += t.adhesion_dh;
                tally.evaluated += t.evaluated;
                tally.accepted += t.accepted;
            }
        }
        let area_after = self.hamiltonian.area.total(&self.cells);
        self.energy += tally.adhesion_dh + area_after - area_before;
        self.stats.attempts += (w * h) as u64;
        self.stats.evaluated += tally.evaluated;
        self.stats.accepted += tally.accepted;
    }

    /// `attempts` attempts on the stripe of `rows` rows starting at row `first` (mod height).
    fn stripe_sweep(
        &self,
        ids: SharedIds,
        areas: &[AtomicI64],
        first: usize,
        rows: usize,
        attempts: usize,
        rng: &mut Xoshiro256PlusPlus,
    ) -> StripeTally {
        let (w, h) = (self.grid.width(), self.grid.height());
        let wall = self.cells.wall_id();
        let shift = self.copy_shift;
        let mask = (1u64 << shift) - 1;
        let draws = ((w * rows) as u64) << shift;
        let width_div = FastDiv::new(w);
        let mut tally = StripeTally::default();
        for _ in 0..attempts {
            let pair = loop {
                let r = rng.random_range(0..draws);
                if ((r & mask) as usize) < self.copy_offsets.len() {
                    break r;
                }
            };
            let k = (pair & mask) as usize;
            let (row, x) = width_div.div_rem((pair >> shift) as usize);
            // `first < 2h`: one conditional subtraction instead of a division.
            let y = first + row;
            let y = if y >= h { y - h } else { y };
            let idx = self.grid.index(x, y);
            let old = ids.read(idx);
            let new = ids.read((idx as isize + self.copy_offsets[k]) as usize);
            if new == old || new == wall {
                continue;
            }
            tally.evaluated += 1;
            let adhesion = self
                .hamiltonian
                .adhesion
                .delta_h_in(&ids, &self.cells, idx, old, new);
            let a_old = areas[old as usize].load(Ordering::Relaxed);
            let a_new = areas[new as usize].load(Ordering::Relaxed);
            let dh = adhesion
                + self
                    .hamiltonian
                    .area
                    .delta_h_with_areas(&self.cells, old, a_old, new, a_new);
            if self.acceptor.accepts(dh, rng) {
                let (copies, n) = self.grid.copies(x, y);
                for &c in &copies[..n] {
                    // SAFETY: `c` is a copy of a site of this stripe (module docs).
                    unsafe { ids.ptr.add(c).write(new) };
                }
                areas[old as usize].fetch_sub(1, Ordering::Relaxed);
                areas[new as usize].fetch_add(1, Ordering::Relaxed);
                tally.adhesion_dh += adhesion;
                tally.accepted += 1;
            }
        }
        tally
    }
}

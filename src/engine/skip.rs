//! The no-op-skipping sampler: draws only unlike copy pairs and advances the attempt clock by
//! the geometric number of no-op attempts the naive sampler would have made in between, so
//! the Markov chain and the MCS clock are the naive sampler's.

use rand::RngExt;

use super::dynamics::{Copied, Dynamics};
use super::masks::NeighbourMasks;
use super::{Geometric, PairSet, Simulation};
use crate::hamiltonian::IntegerEnergy;
use crate::lattice::Geometry;

/// What the skip sampler keeps between calls: its candidates, the capacity C ≥ |pairs| it
/// draws over and the law of the waits for that capacity.
#[derive(Debug, Clone)]
pub(super) struct SkipState {
    pairs: PairSet,
    capacity: u64,
    waits: Geometric,
    laws: WaitLaws,
}

/// Draws whose random words are drawn ahead (see `skip_loop`).
const AHEAD: usize = 8;
/// On lattices of more than `FAR_SITES` sites (their ids outgrow the L2 cache), the rows
/// around the site of the draw `SITE_AHEAD` on are prefetched too, its list slot having been
/// prefetched `AHEAD - SITE_AHEAD` draws before. Measured on 2048² at ⟨A⟩ ≈ 1000 (huge
/// pages): +10–35 %; on the 168² peer foam the extra loads cost ~15 %, hence the threshold.
const SITE_AHEAD: usize = 4;
const FAR_SITES: usize = 1 << 19;

/// The part of the skip sampler's state that the lattice does not determine: the order of
/// its candidate list and its capacity. Both steer the draws, so a checkpoint taken between
/// two MCS of a run (not just after a slide, which resets the sampler) must keep them for the
/// resumed run to be the same chain.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SamplerMemory {
    pub capacity: u64,
    pub order: Vec<u64>,
}

impl Simulation {
    /// The skip sampler's memory, when it has one (it is rebuilt from the lattice otherwise).
    pub fn sampler_memory(&self) -> Option<SamplerMemory> {
        self.skip_state.as_ref().map(|s| SamplerMemory {
            capacity: s.capacity,
            order: s.pairs.order().to_vec(),
        })
    }

    /// Restores what [`sampler_memory`](Self::sampler_memory) returned, on the same lattice.
    pub fn restore_sampler_memory(&mut self, memory: &SamplerMemory) -> Result<(), String> {
        let wall = self.cells.wall_id();
        let mut pairs = PairSet::build(&self.grid, &self.copy_neighborhood, wall);
        pairs.reorder(&memory.order)?;
        let total_pairs = (self.grid.sites() * self.copy_offsets.len()) as u64;
        if memory.capacity > total_pairs / 2 {
            return Err(format!(
                "the saved sampler's capacity {} does not fit the lattice",
                memory.capacity
            ));
        }
        let waits = if memory.capacity > 0 {
            wait_law(memory.capacity, total_pairs)
        } else {
            Geometric::default()
        };
        self.skip_state = Some(SkipState {
            pairs,
            capacity: memory.capacity,
            waits,
            laws: WaitLaws::default(),
        });
        Ok(())
    }

    /// Checks the skip sampler's invariant: its edges are exactly the unlike copy pairs between
    /// interior sites, each unordered pair once. For tests; builds the set if it does not
    /// exist.
    pub fn candidate_pairs_are_exact(&mut self) -> bool {
        let wall = self.cells.wall_id();
        let geometry = self.grid.geometry();
        self.skip_state_or_build();
        let pairs = &self.skip_state.as_ref().expect("built above").pairs;
        let mut unlike = 0;
        for y in 0..self.grid.height() {
            for x in 0..self.grid.width() {
                let idx = self.grid.index(x, y);
                for (k, &(dx, dy)) in self.copy_neighborhood.offsets().iter().enumerate() {
                    let nb = self.grid.at((idx as isize + self.copy_offsets[k]) as usize);
                    if nb == wall {
                        continue;
                    }
                    let is_unlike = nb != self.grid.at(idx);
                    let other = geometry.wrapped_index(x, y, dx, dy);
                    if is_unlike != pairs.contains(idx, k, other) {
                        return false;
                    }
                    unlike += is_unlike as usize;
                }
            }
        }
        unlike == 2 * pairs.len()
    }

    /// Fraction of the copy pairs (site, neighbour k) that are unlike and not from the wall:
    /// the fraction of naive attempts that evaluate a move. Read off the skip sampler's set if
    /// it exists, else counted without building it.
    pub fn unlike_fraction(&self) -> f64 {
        let edges = match &self.skip_state {
            Some(state) => state.pairs.len(),
            None => PairSet::count(&self.grid, &self.copy_neighborhood, self.cells.wall_id()),
        };
        let total = (self.grid.sites() * self.copy_offsets.len()) as f64;
        2.0 * edges as f64 / total
    }

    fn skip_state_or_build(&mut self) -> &mut SkipState {
        let wall = self.cells.wall_id();
        self.skip_state.get_or_insert_with(|| SkipState {
            pairs: PairSet::build(&self.grid, &self.copy_neighborhood, wall),
            capacity: 0,
            waits: Geometric::default(),
            laws: WaitLaws::default(),
        })
    }

    super::cpu::by_cpu_level! {
        /// `attempts` naive-equivalent attempts with the skip sampler (see `skip_loop`),
        /// compiled for the processor's level and the energy's form.
        pub(super) fn run_skipping => skip_loop
    }

    /// `attempts` naive-equivalent attempts with the skip sampler.
    ///
    /// An edge and a direction are drawn from a capacity of `C ≥ |edges|` edges: an index past
    /// the end is a phantom pair, a no-op. With C fixed between resizes, the number of skipped
    /// attempts per draw is geometric with the constant p = 2C / (sites · K), sampled from a
    /// precomputed table; C follows the set size with a little slack either way (and is kept
    /// between calls), so that rebuilding the table is rare and phantom draws few.
    ///
    /// The two uniform words of each draw (the wait, whose unused low bits serve the acceptance
    /// test, and the index) are drawn `AHEAD` draws early: they do not depend on the state, so
    /// this is the same chain, and knowing the coming indices lets their list slots be
    /// prefetched while the current draw is decided.
    #[inline(always)]
    fn skip_loop<const F: u8>(&mut self, attempts: u64, integer: Option<IntegerEnergy>) {
        self.skip_state_or_build();
        let state = self.skip_state.take().expect("built above");
        let total_pairs = (self.grid.sites() * self.copy_offsets.len()) as u64;
        let mut d = self.dynamics(integer);
        let state = skip_draws::<F>(&mut d, state, total_pairs, attempts);
        d.stats.attempts += attempts;
        let outcome = d.finish();
        self.settle(outcome);
        self.skip_state = Some(state);
    }
}

/// The draws of [`Simulation::run_skipping`] for ΔH form `F` (`d.form`), over `total_pairs`
/// copy pairs (like or unlike: sites × stencil).
#[inline(always)]
fn skip_draws<const F: u8>(
    d: &mut Dynamics,
    state: SkipState,
    total_pairs: u64,
    attempts: u64,
) -> SkipState {
    let SkipState {
        mut pairs,
        mut capacity,
        mut waits,
        mut laws,
    } = state;
    let masks = NeighbourMasks::new(d.copy_offsets);
    let far = d.geometry.width * d.geometry.height > FAR_SITES;
    let mut remaining = attempts;
    let mut ahead = [[0u64; 2]; AHEAD];
    for slot in &mut ahead {
        *slot = d.rng.random();
    }
    let mut head = 0;
    // The set and so C change only when a copy is accepted: checked then.
    if !pairs.is_empty() {
        fit_capacity(
            pairs.len() as u64,
            &mut capacity,
            &mut waits,
            &mut laws,
            total_pairs,
        );
        loop {
            let [wait_word, index_word] = ahead[head];
            ahead[head] = d.rng.random();
            prefetch_candidate(&pairs, ahead[head][1], capacity);
            head = (head + 1) % AHEAD;
            if far {
                // The draw SITE_AHEAD on: its list slot should have arrived; bring its rows.
                prefetch_site(
                    &pairs,
                    ahead[(head + SITE_AHEAD - 1) % AHEAD][1],
                    capacity,
                    d.ids,
                    d.geometry,
                );
            }
            // Memoryless, so cutting the wait at the end of the budget is exact.
            let (skipped, accept_word) = waits.sample_with_spare(wait_word, &mut d.rng);
            if skipped >= remaining {
                break;
            }
            remaining -= skipped + 1;
            // An edge and a direction: together uniform over 2C directed pairs.
            let i = crate::rng::below_from(index_word, 2 * capacity, &mut d.rng);
            if i / 2 < pairs.len() as u64 {
                // SAFETY: just tested, i / 2 < len.
                let (a, b) = unsafe { pairs.get_unchecked((i / 2) as usize) };
                let (idx, from) = if i % 2 == 0 { (a, b) } else { (b, a) };
                let new = d.ids[from];
                if let Some(copied) = d.try_copy_unlike::<F>(idx, new, accept_word) {
                    update_pairs_after_copy(d, &masks, &mut pairs, idx, copied);
                    if pairs.is_empty() {
                        break;
                    }
                    fit_capacity(
                        pairs.len() as u64,
                        &mut capacity,
                        &mut waits,
                        &mut laws,
                        total_pairs,
                    );
                }
            }
        }
    }
    SkipState {
        pairs,
        capacity,
        waits,
        laws,
    }
}

/// Keeps C within a little slack of the set size `len`, changing the wait law when it moves.
#[inline(always)]
fn fit_capacity(
    len: u64,
    capacity: &mut u64,
    waits: &mut Geometric,
    laws: &mut WaitLaws,
    total_pairs: u64,
) {
    if len > *capacity || len + len / 32 < *capacity {
        let fitted = (len + len / 64 + 16).min(total_pairs / 2);
        if fitted != *capacity {
            laws.switch(capacity, fitted, waits, total_pairs);
        }
    }
}

/// The law of the no-op attempts skipped per draw over a capacity of `capacity` edges: each
/// attempt hits one of its 2C directed pairs with p = 2C / (sites · K).
fn wait_law(capacity: u64, total_pairs: u64) -> Geometric {
    Geometric::new(2.0 * capacity as f64 / total_pairs as f64)
}

/// Wait laws of recently used capacities, one slot per capacity modulo `WaitLaws::SLOTS`.
/// Below about a thousand candidates the capacity moves with almost every accepted copy,
/// back and forth over a few values, and building a law (two sweeps of its 4096-entry table)
/// each time took most of a run on a small foam. A law depends only on the capacity (the
/// lattice fixed), so taking a kept one is exact: the chain is the same.
#[derive(Debug, Clone, Default)]
pub(super) struct WaitLaws {
    slots: Vec<Option<(u64, Geometric)>>,
}

impl WaitLaws {
    const SLOTS: usize = 64;

    /// Makes `waits` the law of capacity `to` (kept or built), keeping the one of `capacity`.
    #[cold]
    fn switch(&mut self, capacity: &mut u64, to: u64, waits: &mut Geometric, total_pairs: u64) {
        if self.slots.is_empty() {
            self.slots.resize_with(Self::SLOTS, || None);
        }
        let slot = |c: u64| (c % Self::SLOTS as u64) as usize;
        let law = match self.slots[slot(to)].take() {
            Some((c, law)) if c == to => law,
            other => {
                self.slots[slot(to)] = other;
                wait_law(to, total_pairs)
            }
        };
        let old = std::mem::replace(waits, law);
        // Capacity 0 is the unsized start, whose law (p = 1) is no capacity's.
        if *capacity > 0 {
            self.slots[slot(*capacity)] = Some((*capacity, old));
        }
        *capacity = to;
    }
}

/// After site `idx` went from `old` to its new id, a pair between it and copy neighbour k, in
/// either direction, was unlike exactly when the neighbour's id differed from `old` and is now
/// exactly when it differs from the new id: only neighbours holding one of the two ids change
/// membership (neither is the wall's), and the set knows which way.
#[inline(always)]
fn update_pairs_after_copy(
    d: &Dynamics,
    masks: &NeighbourMasks,
    pairs: &mut PairSet,
    idx: usize,
    copied: Copied,
) {
    let Copied { old, x, y } = copied;
    let new = d.ids[idx];
    let (joins, leaves) = masks.masks(d.ids, idx, old, new);
    // SAFETY (both calls): `idx` is interior (the sampler draws only candidates, and those
    // join interior sites), and by the set's exactness the pairs along `joins` were like
    // before the copy (not members) and those along `leaves` unlike (members).
    if d.geometry.is_inner(x, y, d.copy_reach) {
        // No ghost neighbour: the keys follow from `idx` and k alone.
        unsafe { change_edges(pairs, joins, leaves, |pairs, k| pairs.entry_inner(idx, k)) };
    } else {
        // A ghost neighbour: key the pair by the interior site it mirrors.
        unsafe {
            change_edges(pairs, joins, leaves, |pairs, k| {
                let (dx, dy) = d.copy_vectors[k];
                pairs.entry(idx, k, d.geometry.wrapped_index(x, y, dx, dy))
            })
        };
    }
}

/// Inserts the edges along the offsets set in `joins` and removes those set in `leaves`, in
/// that order, `entry` giving an offset's key and list entry.
///
/// # Safety
/// `entry` must give the keys of an interior site's edges, `joins` the offsets whose edges
/// are not members and `leaves` offsets whose edges are (as after an accepted copy).
#[inline(always)]
unsafe fn change_edges(
    pairs: &mut PairSet,
    mut joins: u64,
    mut leaves: u64,
    entry: impl Fn(&PairSet, usize) -> (usize, u64),
) {
    while joins != 0 {
        let k = joins.trailing_zeros() as usize;
        joins &= joins - 1;
        let (key, e) = entry(pairs, k);
        // SAFETY: `change_edges`'s contract.
        unsafe { pairs.insert_entry(key, e) };
    }
    while leaves != 0 {
        let k = leaves.trailing_zeros() as usize;
        leaves &= leaves - 1;
        // SAFETY: as above.
        unsafe { pairs.remove_key(entry(pairs, k).0) };
    }
}

/// Prefetch hint for the list slot a coming draw with index word `word` will read.
#[inline(always)]
fn prefetch_candidate(pairs: &PairSet, word: u64, capacity: u64) {
    let i = crate::rng::below_hint(word, 2 * capacity) as usize / 2;
    if i < pairs.len() {
        prefetch(pairs.slot_ptr(i));
    }
}

/// Prefetch hints for the lattice rows around the site of a coming draw with index word
/// `word`: its list slot is read now (a plain load of a slot prefetched earlier); the list may
/// change before that draw, which only makes the hint wrong.
#[inline(always)]
fn prefetch_site(pairs: &PairSet, word: u64, capacity: u64, ids: &[u32], g: Geometry) {
    let i = crate::rng::below_hint(word, 2 * capacity) as usize / 2;
    if i < pairs.len() {
        let site = ids.as_ptr().wrapping_add(pairs.get(i).0);
        let reach = g.pad as isize;
        for dy in -reach..=reach {
            prefetch(site.wrapping_offset(dy * g.stride as isize));
        }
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

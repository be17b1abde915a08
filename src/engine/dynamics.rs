//! One Metropolis copy attempt over the simulation's parts, borrowed apart for the samplers'
//! inner loops. With the lattice storage, the areas, the random stream and the counters held
//! as locals, a store into the lattice cannot oblige the loop to reload lengths and pointers
//! through the simulation, and the random state stays in registers.

use rand_xoshiro::Xoshiro256PlusPlus;

use super::{Acceptor, MoveStats, Simulation};
use crate::cells::CellView;
use crate::hamiltonian::{Hamiltonian, IntegerEnergy};
use crate::lattice::{FastDiv, Geometry};

pub(super) struct Dynamics<'a> {
    pub ids: &'a mut [u32],
    pub geometry: Geometry,
    stride_div: FastDiv,
    kinds: &'a [u8],
    areas: &'a mut [i64],
    targets: &'a [f64],
    /// Perimeters, kept only while the Hamiltonian has a perimeter term.
    perimeters: &'a mut [i64],
    hamiltonian: &'a Hamiltonian,
    /// How ΔH is computed, one of [`form`]'s constants (the loops are compiled for one).
    form: u8,
    /// The energy in integers, kept in step with the areas, when `form` is an integer one
    /// (empty otherwise).
    integer: IntegerEnergy,
    acceptor: &'a Acceptor,
    /// Storage offsets of the copy stencil, its (dx, dy) vectors and its reach.
    pub copy_offsets: &'a [isize],
    pub copy_vectors: &'a [(i32, i32)],
    pub copy_reach: usize,
    wall: u32,
    /// Bit k: no copy may change a site of type k or copy a cell of type k (frozen types,
    /// and the cavity while it is held, see [`Simulation::freeze_cavity`]).
    frozen_kinds: u16,
    connectivity: bool,
    /// Bit k: cells of type k are kept in one piece (while `connectivity` is on).
    connected_kinds: u16,
    ring: [isize; 8],
    pub rng: Xoshiro256PlusPlus,
    pub stats: MoveStats,
    energy: f64,
}

/// The forms of ΔH a sampler's loop is compiled for. A loop is monomorphised on one (a const
/// parameter), chosen once per call, so that its moves test nothing about the energy.
pub(super) mod form {
    /// Floating point: any J, λ and targets.
    pub const REAL: u8 = 0;
    /// Integer ([`IntegerEnergy`](crate::hamiltonian::IntegerEnergy)) over any stencil (a
    /// form of its own for the 5×5 square measured 6 % more instructions on `study-63`).
    pub const INTEGER: u8 = 1;
    /// Integer over the 3×3 square (order 2).
    pub const SQUARE3: u8 = 2;
    /// Integer over any stencil with J of its own for the medium's pairs (one cell type beside
    /// the medium: a wet foam, an aggregate): both neighbour counts, not their difference.
    pub const BY_MEDIUM: u8 = 3;
    /// Integer over any stencil with an integer contact matrix of several cell types (cell
    /// sorting): each neighbour's type looked up.
    pub const BY_TYPE: u8 = 4;
    /// Added to the form of a loop compiled for a level with AVX2 (x86-64-v3, v4): its 5×5
    /// counts take 8 ids per compare. A bit of the form, not a run-time flag, so that the
    /// baseline loops hold no trace of the AVX2 path (as a flag it cost them 6 % more
    /// instructions).
    pub const WIDE: u8 = 0x80;

    /// The form without [`WIDE`].
    pub const fn base(f: u8) -> u8 {
        f & !WIDE
    }

    use crate::hamiltonian::{Hamiltonian, IntegerEnergy};

    /// The form of `hamiltonian`, `integer` being its integer form if it has one. While the
    /// cavity or any type is frozen (the cavity: a few MCS as the foam is prepared) the real
    /// form runs: the others do not test for it.
    pub fn of(integer: &Option<IntegerEnergy>, hamiltonian: &Hamiltonian, frozen: bool) -> u8 {
        match (integer, hamiltonian.adhesion.square()) {
            _ if frozen => REAL,
            (None, _) => REAL,
            (Some(i), _) if i.by_medium() => BY_MEDIUM,
            (Some(i), _) if i.by_type() => BY_TYPE,
            (Some(_), Some(3)) => SQUARE3,
            (Some(_), _) => INTEGER,
        }
    }
}

/// Calls `$body::<F>($args)` with the const `F` equal to the run-time form `$form` (plus
/// [`form::WIDE`] after `wide`).
macro_rules! by_form {
    (wide $form:expr, $body:ident($($arg:expr),* $(,)?)) => {
        $crate::engine::dynamics::by_form!(@ $crate::engine::dynamics::form::WIDE, $form, $body($($arg),*))
    };
    ($form:expr, $body:ident($($arg:expr),* $(,)?)) => {
        $crate::engine::dynamics::by_form!(@ 0, $form, $body($($arg),*))
    };
    (@ $wide:expr, $form:expr, $body:ident($($arg:expr),*)) => {
        match $form {
            $crate::engine::dynamics::form::SQUARE3 => {
                $body::<{ $crate::engine::dynamics::form::SQUARE3 | $wide }>($($arg),*)
            }
            $crate::engine::dynamics::form::INTEGER => {
                $body::<{ $crate::engine::dynamics::form::INTEGER | $wide }>($($arg),*)
            }
            $crate::engine::dynamics::form::BY_MEDIUM => {
                $body::<{ $crate::engine::dynamics::form::BY_MEDIUM | $wide }>($($arg),*)
            }
            $crate::engine::dynamics::form::BY_TYPE => {
                $body::<{ $crate::engine::dynamics::form::BY_TYPE | $wide }>($($arg),*)
            }
            _ => $body::<{ $crate::engine::dynamics::form::REAL | $wide }>($($arg),*),
        }
    };
}
pub(super) use by_form;

/// ΔH of a move: an exact integer when the energy has the integer form.
#[derive(Debug, Clone, Copy)]
pub(super) enum Delta {
    Integer(i64),
    Real(f64),
}

impl Delta {
    #[inline(always)]
    pub fn value(self) -> f64 {
        match self {
            Delta::Integer(dh) => dh as f64,
            Delta::Real(dh) => dh,
        }
    }
}

/// An accepted copy: the site's former id and its interior coordinates.
#[derive(Debug, Clone, Copy)]
pub(super) struct Copied {
    pub old: u32,
    pub x: usize,
    pub y: usize,
}

impl Simulation {
    /// The parts the samplers' loops work on, with the energy's integer form if it has one
    /// (`IntegerEnergy::new` of the current cells); hand them back with
    /// [`Simulation::settle`].
    pub(super) fn dynamics(&mut self, integer: Option<IntegerEnergy>) -> Dynamics<'_> {
        let geometry = self.grid.geometry();
        let wall = self.cells.wall_id();
        let form = form::of(&integer, &self.hamiltonian, self.any_frozen());
        let frozen_kinds = self.frozen_kinds_now();
        let (kinds, areas, targets, perimeters) = self.cells.parts_mut();
        Dynamics {
            ids: self.grid.raw_mut(),
            geometry,
            stride_div: self.stride_div,
            kinds,
            areas,
            targets,
            perimeters,
            hamiltonian: &self.hamiltonian,
            form,
            integer: integer.unwrap_or_default(),
            acceptor: &self.acceptor,
            copy_offsets: &self.copy_offsets,
            copy_vectors: self.copy_neighborhood.offsets(),
            copy_reach: self.copy_reach,
            wall,
            frozen_kinds,
            connectivity: self.connectivity,
            connected_kinds: self.connected_kinds,
            ring: self.ring,
            rng: self.rng.clone(),
            stats: self.stats,
            energy: self.energy,
        }
    }

    /// Takes back the random stream and counters a loop advanced.
    pub(super) fn settle(&mut self, outcome: (Xoshiro256PlusPlus, MoveStats, f64)) {
        (self.rng, self.stats, self.energy) = outcome;
    }
}

impl Dynamics<'_> {
    /// The random stream and counters, for [`Simulation::settle`].
    pub fn finish(self) -> (Xoshiro256PlusPlus, MoveStats, f64) {
        (self.rng, self.stats, self.energy)
    }

    /// The Metropolis step on pair (site at storage index `idx`, copy neighbour `k`) at the
    /// acceptor's temperature; see [`Dynamics::try_copy_id`].
    #[inline(always)]
    pub fn try_copy<const F: u8>(
        &mut self,
        idx: usize,
        k: usize,
        accept_word: Option<u64>,
    ) -> Option<Copied> {
        let new = self.ids[(idx as isize + self.copy_offsets[k]) as usize];
        self.try_copy_id::<F>(idx, new, accept_word)
    }

    /// The Metropolis step copying id `new` into the site at storage index `idx`. Returns the
    /// site's former id and coordinates if it changed. The uphill decision uses `accept_word`
    /// when one was drawn ahead, else a uniform drawn only when needed. `F` must be
    /// `self.form`.
    #[inline(always)]
    pub fn try_copy_id<const F: u8>(
        &mut self,
        idx: usize,
        new: u32,
        accept_word: Option<u64>,
    ) -> Option<Copied> {
        let old = self.mover::<F>(idx, new)?;
        self.evaluate::<F>(idx, old, new, accept_word)
    }

    /// [`Dynamics::try_copy_id`] for a copy known to be between unlike ids and not from the
    /// wall (the skip sampler's candidates), with the pre-drawn uniform word.
    #[inline(always)]
    pub fn try_copy_unlike<const F: u8>(
        &mut self,
        idx: usize,
        new: u32,
        accept_word: u64,
    ) -> Option<Copied> {
        let old = self.ids[idx];
        debug_assert!(old != new && new != self.wall);
        if self.frozen::<F>(old, new) {
            return None;
        }
        self.evaluate::<F>(idx, old, new, Some(accept_word))
    }

    /// The Metropolis step proper, for a move `mover` admitted.
    #[inline(always)]
    fn evaluate<const F: u8>(
        &mut self,
        idx: usize,
        old: u32,
        new: u32,
        accept_word: Option<u64>,
    ) -> Option<Copied> {
        self.stats.evaluated += 1;
        let delta = self.delta_h::<F>(idx, old, new);
        let accepted = match accept_word {
            Some(word) => self.accepts_word(delta, word),
            None => self.acceptor.accepts(delta.value(), &mut self.rng),
        };
        // Tested after the Metropolis decision, so the random stream is the same with the
        // constraint as without it until a copy is refused.
        let allowed = !self.connectivity || self.keeps_connected(idx, old, new);
        (accepted && allowed).then(|| self.apply::<F>(idx, old, new, delta))
    }

    /// Whether copying `new` into the site at `idx` (now `old`) keeps both bubbles in one
    /// piece, judged on the eight sites around it (edge-sharing connectivity, as the foam's
    /// health and topology count it): `new` stays whole when one of the site's edge
    /// neighbours is in it; `old` as [`RING_KEEPS_WHOLE`] says of the ring sites it holds. The
    /// cavity and the medium may split and join freely. Branch-free up to the table lookup:
    /// at T = 0 on a dry foam most draws along the walls come here.
    #[inline(always)]
    fn keeps_connected(&self, idx: usize, old: u32, new: u32) -> bool {
        let mut old_ring = 0usize;
        let mut new_at_edge = false;
        for (k, &offset) in self.ring.iter().enumerate() {
            let id = self.ids[(idx as isize + offset) as usize];
            old_ring |= usize::from(id == old) << k;
            new_at_edge |= k % 2 == 0 && id == new;
        }
        let connected = |id: u32| (self.connected_kinds >> self.kinds[id as usize]) & 1 != 0;
        (new_at_edge || !connected(new)) && (!connected(old) || RING_KEEPS_WHOLE[old_ring])
    }

    /// The current id of the site at storage index `idx`, if copying `new` into it is a move
    /// to evaluate: not a copy of its own id, not from the wall, not into or out of a frozen
    /// cavity.
    #[inline(always)]
    pub fn mover<const F: u8>(&self, idx: usize, new: u32) -> Option<u32> {
        let old = self.ids[idx];
        if new == old || new == self.wall || self.frozen::<F>(old, new) {
            return None;
        }
        Some(old)
    }

    /// Whether a frozen cavity or type forbids copying `new` over `old` (only the real form
    /// runs with one, see [`form::of`]).
    #[inline(always)]
    fn frozen<const F: u8>(&self, old: u32, new: u32) -> bool {
        form::base(F) == form::REAL
            && self.frozen_kinds != 0
            && ((self.frozen_kinds >> self.kinds[old as usize])
                | (self.frozen_kinds >> self.kinds[new as usize]))
                & 1
                != 0
    }

    /// ΔH of copying `new` into the site at `idx`, currently `old`, in form `F` (which must
    /// be `self.form`); changes nothing.
    #[inline(always)]
    pub fn delta_h<const F: u8>(&self, idx: usize, old: u32, new: u32) -> Delta {
        debug_assert_eq!(form::base(F), self.form);
        let adhesion = &self.hamiltonian.adhesion;
        let ids = &*self.ids;
        // The 5×5 square by AVX2: only loops compiled for a level that has it carry WIDE.
        let square5_avx2 = F & form::WIDE != 0 && adhesion.square() == Some(5);
        let count = match form::base(F) {
            form::REAL => {
                let cells = CellView {
                    kinds: self.kinds,
                    areas: self.areas,
                    targets: self.targets,
                    perimeters: self.perimeters,
                };
                return Delta::Real(self.hamiltonian.delta_h_in(ids, &cells, idx, old, new));
            }
            form::BY_MEDIUM => {
                let (n_old, n_new) = match square5_avx2 {
                    // SAFETY: the stencil is the 5×5 square, and only the loops compiled
                    // for (and run on) a level with AVX2 have WIDE in their form.
                    #[cfg(target_arch = "x86_64")]
                    true => unsafe { adhesion.count_each_square5_avx2(ids, idx, old, new) },
                    _ => adhesion.count_each(ids, idx, old, new),
                };
                // The wall sites in reach depend on the row, looked up only for the medium's
                // copies on a walled lattice.
                let walls = match (old == 0 || new == 0) && adhesion.walled() {
                    true => adhesion.walls_on_row(self.stride_div.div_rem(idx).0),
                    false => 0,
                };
                return Delta::Integer(
                    self.integer
                        .delta_from_counts(n_old, n_new, walls, old, new),
                );
            }
            form::BY_TYPE => {
                let contact = adhesion.contact_delta(ids, self.kinds, idx, old, new);
                return Delta::Integer(self.integer.delta_from_contact(contact, old, new));
            }
            // SAFETY: this form is chosen only for the 3×3 stencil.
            form::SQUARE3 => unsafe {
                adhesion.count_difference_square::<3, _>(ids, idx, old, new)
            },
            // SAFETY: the stencil is the 5×5 square, and only the loops compiled for (and run
            // on) a level with AVX2 have WIDE in their form.
            #[cfg(target_arch = "x86_64")]
            _ if square5_avx2 => unsafe {
                adhesion.count_difference_square5_avx2(ids, idx, old, new)
            },
            _ => adhesion.count_difference(ids, idx, old, new),
        };
        Delta::Integer(self.integer.delta_from_count(count, old, new))
    }

    /// The Metropolis decision from a uniform word drawn ahead.
    #[inline(always)]
    pub fn accepts_word(&self, delta: Delta, word: u64) -> bool {
        match delta {
            Delta::Integer(dh) => self.acceptor.accepts_word_integer(dh, word),
            Delta::Real(dh) => self.acceptor.accepts_word(dh, word),
        }
    }

    /// Copies `new` into the site at `idx` (formerly `old`), keeping ghosts, areas, energy and
    /// counters in step.
    #[inline(always)]
    pub fn apply<const F: u8>(&mut self, idx: usize, old: u32, new: u32, delta: Delta) -> Copied {
        if form::base(F) != form::REAL {
            self.integer.transfer(old, new);
        } else if let Some(p) = &self.hamiltonian.perimeter {
            let (d_old, d_new) = p.changes(&*self.ids, idx, old, new);
            self.perimeters[old as usize] += d_old;
            self.perimeters[new as usize] += d_new;
        }
        let (x, y) = self.coordinates(idx);
        if self.geometry.has_ghost_copies(x, y) {
            let (copies, n) = self.geometry.copies(x, y);
            for &c in &copies[..n] {
                self.ids[c] = new;
            }
        } else {
            self.ids[idx] = new;
        }
        self.areas[old as usize] -= 1;
        self.areas[new as usize] += 1;
        self.energy += delta.value();
        self.stats.accepted += 1;
        Copied { old, x, y }
    }

    /// Interior (x, y) of a storage index.
    #[inline(always)]
    pub fn coordinates(&self, idx: usize) -> (usize, usize) {
        let pad = self.geometry.pad;
        let (row, col) = self.stride_div.div_rem(idx);
        (col - pad, row - pad)
    }
}

/// The ring of eight sites around a site as (dx, dy), in the order N, NE, E, SE, S, SW, W, NW:
/// consecutive positions share an edge. [`RING_KEEPS_WHOLE`] is indexed by it.
pub const RING: [(i32, i32); 8] = [
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];

/// For each set of ring sites (bit k: ring position k, in order N, NE, E, SE, S, SW, W, NW,
/// so that consecutive positions share an edge) held by the id a site loses: whether the rest
/// of that id stays in one piece without the site. It does when the held ring sites that
/// touch the site by an edge (even positions) all lie in one run of consecutive held
/// positions, or when there are none (the site was all of it), or the ring is all held.
pub const RING_KEEPS_WHOLE: [bool; 256] = {
    let mut table = [false; 256];
    let mut m = 0;
    while m < 256 {
        table[m] = ring_keeps_whole(m as u8);
        m += 1;
    }
    table
};

const fn ring_keeps_whole(member: u8) -> bool {
    if member == 0xff {
        return true;
    }
    const fn held(member: u8, k: usize) -> bool {
        member >> (k % 8) & 1 == 1
    }
    let mut gap = 0;
    while held(member, gap) {
        gap += 1;
    }
    let (mut runs_with_edge, mut in_run, mut run_has_edge) = (0, false, false);
    let mut step = 1;
    while step <= 8 {
        let k = (gap + step) % 8;
        if held(member, k) {
            run_has_edge = (in_run && run_has_edge) || k % 2 == 0;
            in_run = true;
        } else if in_run {
            runs_with_edge += run_has_edge as u32;
            in_run = false;
        }
        step += 1;
    }
    runs_with_edge <= 1
}

//! The candidate set of the no-op-skipping sampler: exactly the unlike copy pairs between
//! interior sites, stored once per unordered pair (an edge).
//!
//! Both directions of an edge are unlike together, and neither copies from the wall (wall
//! sites are never interior), so a uniform edge and a uniform direction give a uniform unlike
//! copy pair (site, neighbour k). A list with a position index gives O(1) insertion, removal
//! and uniform draws; the set is kept exact after every accepted copy (only edges touching the
//! copied site change), so no draw is wasted on a pair that became like, and an accepted copy
//! touches each changed edge once rather than once per direction.

use crate::lattice::{Grid, Neighborhood};

/// Marks an edge key that is not in the list.
const ABSENT: u32 = u32::MAX;

#[derive(Debug, Clone)]
pub struct PairSet {
    /// Edges as `key << 32 | to`: `key = from << shift | slot` names the edge by the endpoint
    /// `from` whence it points along the forward half of the stencil (dy > 0, or dy = 0 and
    /// dx > 0), `slot` being that forward offset's rank; `to` is the storage index of the
    /// interior site at the other end. Only `list[..len]` is the set; the slice has room for
    /// every possible edge (its untouched pages cost no memory), so adding never reallocates.
    list: Box<[u64]>,
    len: usize,
    /// Position in `list` of each key, `ABSENT` when the edge is not a member.
    position: Vec<u32>,
    shift: u32,
    /// Bit k set when stencil offset k is in the forward half.
    forward: u64,
    /// Per stencil offset: the rank among the forward offsets of it or of its opposite.
    /// These per-offset tables have a slot for each of the 64 offsets a `u64` mask can name
    /// (unused ones 0), so that an offset taken from a mask's `trailing_zeros` indexes them
    /// with no bounds check.
    slot: [u32; MAX_OFFSETS],
    /// Per stencil offset k, for a site `s` whose stencil needs no wrapping: the edge's key is
    /// `(s << shift) + key_step[k]` and its other end `s + to_step[k]` (storage offsets).
    key_step: [isize; MAX_OFFSETS],
    to_step: [isize; MAX_OFFSETS],
}

/// The most copy offsets a stencil may have: offsets are bits of a `u64` mask.
const MAX_OFFSETS: usize = 64;

/// `values` in a table of `MAX_OFFSETS` slots, the rest 0.
fn per_offset<T: Copy + Default>(values: impl Iterator<Item = T>) -> [T; MAX_OFFSETS] {
    let mut table = [T::default(); MAX_OFFSETS];
    for (slot, v) in table.iter_mut().zip(values) {
        *slot = v;
    }
    table
}

/// Whether stencil offset (dx, dy) is in the forward half, whence edges are keyed.
fn is_forward(&(dx, dy): &(i32, i32)) -> bool {
    dy > 0 || (dy == 0 && dx > 0)
}

/// Calls `f(site, k, other)` for every unlike edge between interior sites, once each: from
/// storage index `site` along forward stencil offset k to the interior site `other`.
fn for_each_unlike_edge(
    grid: &Grid,
    stencil: &Neighborhood,
    wall: u32,
    mut f: impl FnMut(usize, usize, usize),
) {
    let geometry = grid.geometry();
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let site = grid.index(x, y);
            let own = grid.at(site);
            for (k, v) in stencil.offsets().iter().enumerate() {
                let nb = grid.at((site as isize + grid.offset(v.0, v.1)) as usize);
                if is_forward(v) && nb != own && nb != wall {
                    f(site, k, geometry.wrapped_index(x, y, v.0, v.1));
                }
            }
        }
    }
}

impl PairSet {
    /// All unlike edges between interior sites of `grid` under the copy stencil.
    pub fn build(grid: &Grid, stencil: &Neighborhood, wall: u32) -> Self {
        let vectors = stencil.offsets();
        assert!(
            vectors.len() <= MAX_OFFSETS,
            "copy stencils have at most 64 offsets"
        );
        let halves: Vec<(i32, i32)> = vectors.iter().copied().filter(is_forward).collect();
        let slot: Vec<u32> = vectors
            .iter()
            .map(|v| {
                let f = if is_forward(v) { *v } else { (-v.0, -v.1) };
                halves
                    .iter()
                    .position(|&h| h == f)
                    .expect("stencils are symmetric") as u32
            })
            .collect();
        let forward = vectors
            .iter()
            .enumerate()
            .filter(|(_, v)| is_forward(v))
            .fold(0u64, |m, (k, _)| m | 1 << k);
        let shift = halves.len().next_power_of_two().trailing_zeros();
        assert!(
            (grid.raw().len() as u64) << shift <= u32::MAX as u64,
            "lattice too large for the skip sampler's 32-bit edge keys"
        );
        let storage = |&(dx, dy): &(i32, i32)| grid.offset(dx, dy);
        let key_step = per_offset(vectors.iter().zip(&slot).map(|(v, &r)| {
            let from = if is_forward(v) { 0 } else { storage(v) };
            (from << shift) + r as isize
        }));
        let to_step = per_offset(
            vectors
                .iter()
                .map(|v| if is_forward(v) { storage(v) } else { 0 }),
        );
        // Zeroed pages are mapped lazily: advised now, the list's pages come huge as it grows.
        let list = vec![0; grid.raw().len() << shift].into_boxed_slice();
        crate::lattice::huge::advise(list.as_ptr(), list.len());
        let mut set = Self {
            list,
            len: 0,
            position: crate::lattice::huge::filled(grid.raw().len() << shift, ABSENT),
            shift,
            forward,
            slot: per_offset(slot.into_iter()),
            key_step,
            to_step,
        };
        for_each_unlike_edge(grid, stencil, wall, |site, k, other| {
            set.insert_absent(site, k, other)
        });
        set
    }

    /// The number of edges [`PairSet::build`] would hold, without building the set.
    pub fn count(grid: &Grid, stencil: &Neighborhood, wall: u32) -> usize {
        let mut n = 0;
        for_each_unlike_edge(grid, stencil, wall, |_, _, _| n += 1);
        n
    }

    /// Number of edges; the unlike copy pairs are twice as many.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The edge at position `i` of the list, as the storage indices of its two sites.
    #[inline(always)]
    pub fn get(&self, i: usize) -> (usize, usize) {
        self.sites_of(self.list[i])
    }

    /// [`PairSet::get`] with no bounds check, for the sampler's draws.
    ///
    /// # Safety
    /// `i` must be below [`PairSet::len`].
    #[inline(always)]
    pub unsafe fn get_unchecked(&self, i: usize) -> (usize, usize) {
        debug_assert!(i < self.len);
        // SAFETY: i < len (the caller's promise) ≤ list.len(): see `insert_entry`.
        self.sites_of(unsafe { *self.list.get_unchecked(i) })
    }

    /// The storage indices of the two sites of list entry `e`.
    #[inline(always)]
    fn sites_of(&self, e: u64) -> (usize, usize) {
        (((e >> 32) >> self.shift) as usize, e as u32 as usize)
    }

    /// Address of list slot `i`, for prefetch hints.
    #[inline(always)]
    pub fn slot_ptr(&self, i: usize) -> *const u64 {
        self.list.as_ptr().wrapping_add(i)
    }

    /// Key and list entry of the edge from interior site `site` along stencil offset k to the
    /// interior site `other`.
    #[inline(always)]
    pub fn entry(&self, site: usize, k: usize, other: usize) -> (usize, u64) {
        let (from, to) = if self.forward & 1 << k != 0 {
            (site, other)
        } else {
            (other, site)
        };
        let key = (from << self.shift) | self.slot[k] as usize;
        (key, (key as u64) << 32 | to as u64)
    }

    /// Whether the edge from `site` along offset k to `other` is a member.
    pub fn contains(&self, site: usize, k: usize, other: usize) -> bool {
        let (key, e) = self.entry(site, k, other);
        let at = self.position[key];
        at != ABSENT && self.list[at as usize] == e
    }

    /// Key and list entry of the edge from site `site` along stencil offset k, when the
    /// stencil around `site` needs no wrapping (its other end is then `site`'s neighbour in
    /// storage).
    #[inline(always)]
    pub fn entry_inner(&self, site: usize, k: usize) -> (usize, u64) {
        let key = ((site << self.shift) as isize + self.key_step[k]) as usize;
        let to = (site as isize + self.to_step[k]) as usize;
        (key, (key as u64) << 32 | to as u64)
    }

    /// The members in list order: the order the skip sampler draws from, which depends on the
    /// history of insertions and removals (a checkpoint keeps it).
    pub fn order(&self) -> &[u64] {
        &self.list[..self.len]
    }

    /// Puts the members into the list order `order`, which must hold exactly the members.
    pub fn reorder(&mut self, order: &[u64]) -> Result<(), String> {
        if order.len() != self.len {
            return Err(format!(
                "the saved sampler holds {} unlike pairs, the lattice {}",
                order.len(),
                self.len
            ));
        }
        let mut seen = vec![false; self.position.len()];
        for &e in order {
            let key = (e >> 32) as usize;
            let member = self
                .position
                .get(key)
                .is_some_and(|&at| at != ABSENT && self.list[at as usize] == e);
            if !member || std::mem::replace(&mut seen[key], true) {
                return Err("the saved sampler's pairs are not the lattice's unlike pairs".into());
            }
        }
        for (i, &e) in order.iter().enumerate() {
            self.list[i] = e;
            self.position[(e >> 32) as usize] = i as u32;
        }
        Ok(())
    }

    /// Adds an edge known not to be a member (as the set is built).
    #[inline(always)]
    pub fn insert_absent(&mut self, site: usize, k: usize, other: usize) {
        let (key, e) = self.entry(site, k, other);
        assert!(key < self.position.len() && self.position[key] == ABSENT);
        // SAFETY: just checked.
        unsafe { self.insert_entry(key, e) };
    }

    /// Adds the edge with key `key` and list entry `e`, known not to be a member. No bounds
    /// checks: an accepted copy makes some seven of these changes (removals included), and
    /// their checks were a fifth of the set's upkeep.
    ///
    /// # Safety
    /// `key` must be the key of an edge between interior sites ([`PairSet::entry`] or
    /// [`PairSet::entry_inner`] of an interior site: below `position.len()`), not a member.
    #[inline(always)]
    pub unsafe fn insert_entry(&mut self, key: usize, e: u64) {
        debug_assert!(key < self.position.len());
        debug_assert_eq!(self.position[key], ABSENT);
        // SAFETY: `key < position.len()` as promised; `len < list.len()`, the two lengths
        // being equal (one slot per possible key) and `key` not among the `len` members.
        unsafe {
            *self.position.get_unchecked_mut(key) = self.len as u32;
            *self.list.get_unchecked_mut(self.len) = e;
        }
        self.len += 1;
    }

    /// Removes the edge with key `key`, known to be a member; the last edge of the list takes
    /// its place. No branch: when the edge is the last one, it is first moved onto itself. No
    /// bounds checks (see `insert_entry`).
    ///
    /// # Safety
    /// `key` must be the key of a member (as for `insert_entry`, below `position.len()`).
    #[inline(always)]
    pub unsafe fn remove_key(&mut self, key: usize) {
        debug_assert!(key < self.position.len());
        debug_assert_ne!(self.position[key], ABSENT);
        // SAFETY: `key < position.len()` as promised; a member's position is below `len`,
        // and `len − 1` too, both below `list.len()`; every list entry holds the key it was
        // inserted with, below `position.len()`.
        unsafe {
            let at = *self.position.get_unchecked(key);
            self.len -= 1;
            let last = *self.list.get_unchecked(self.len);
            // Harmless when `at` is the last slot: it is moved onto itself.
            *self.list.get_unchecked_mut(at as usize) = last;
            *self.position.get_unchecked_mut((last >> 32) as usize) = at;
            *self.position.get_unchecked_mut(key) = ABSENT;
        }
    }
}

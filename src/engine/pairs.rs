//! The candidate set of the no-op-skipping sampler: exactly the unlike, non-wall copy pairs
//! (site, neighbour k).
//!
//! A list with a position index gives O(1) insertion, removal and uniform draws. The set is
//! kept exact after every accepted copy (only pairs touching the copied site change), so no
//! draw is wasted on a pair that became like.

use crate::lattice::Grid;

/// Marks a pair id that is not in the list.
const ABSENT: u32 = u32::MAX;

#[derive(Debug, Clone)]
pub struct PairSet {
    /// Pair ids `storage_index << shift | k`, in no particular order.
    list: Vec<u32>,
    /// Position in `list` of each pair id, `ABSENT` when it is not a member.
    position: Vec<u32>,
    shift: u32,
}

impl PairSet {
    /// All unlike, non-wall copy pairs of `grid`.
    pub fn build(grid: &Grid, copy_offsets: &[isize], wall: u32) -> Self {
        let shift = copy_offsets.len().next_power_of_two().trailing_zeros();
        let ids = grid.raw();
        let mut set = Self {
            list: Vec::new(),
            position: vec![ABSENT; ids.len() << shift],
            shift,
        };
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let site = grid.index(x, y);
                let own = grid.at(site);
                for (k, &off) in copy_offsets.iter().enumerate() {
                    let nb = grid.at((site as isize + off) as usize);
                    if nb != own && nb != wall {
                        set.insert_absent(site, k);
                    }
                }
            }
        }
        set
    }

    #[inline(always)]
    pub fn len(&self) -> usize {
        self.list.len()
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The pair at position `i` of the list, as (storage index, k).
    #[inline(always)]
    pub fn get(&self, i: usize) -> (usize, usize) {
        let q = self.list[i];
        (
            (q >> self.shift) as usize,
            (q & ((1 << self.shift) - 1)) as usize,
        )
    }

    /// Address of list slot `i`, for prefetch hints.
    #[inline(always)]
    pub fn slot_ptr(&self, i: usize) -> *const u32 {
        self.list.as_ptr().wrapping_add(i)
    }

    /// Whether pair (storage index `site`, neighbour `k`) is a member.
    pub fn contains(&self, site: usize, k: usize) -> bool {
        self.position[self.id(site, k)] != ABSENT
    }

    #[inline(always)]
    fn id(&self, site: usize, k: usize) -> usize {
        (site << self.shift) | k
    }

    /// Adds a pair known not to be a member (after a copy, from the ids that changed).
    #[inline(always)]
    pub fn insert_absent(&mut self, site: usize, k: usize) {
        let q = self.id(site, k);
        debug_assert_eq!(self.position[q], ABSENT);
        self.position[q] = self.list.len() as u32;
        self.list.push(q as u32);
    }

    /// Removes a pair known to be a member; the last pair of the list takes its place. No
    /// branch: when the pair is the last one, it is first moved onto itself.
    #[inline(always)]
    pub fn remove_present(&mut self, site: usize, k: usize) {
        let q = self.id(site, k);
        let at = self.position[q];
        debug_assert_ne!(at, ABSENT);
        let last = self.list.pop().expect("a member implies a non-empty list");
        // Harmless when `at` is the popped slot: it is past the end, within capacity.
        if let Some(slot) = self.list.get_mut(at as usize) {
            *slot = last;
        }
        self.position[last as usize] = at;
        self.position[q] = ABSENT;
    }

    /// Heap bytes held.
    pub fn bytes(&self) -> usize {
        self.list.capacity() * 4 + self.position.capacity() * 4
    }
}

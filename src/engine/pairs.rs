//! The candidate set of the no-op-skipping sampler: copy pairs (site, neighbour k) that may
//! have unlike ids.
//!
//! It always contains every unlike pair (and never a duplicate); it may also hold pairs that
//! became like since they were added (removal is lazy). Drawing uniformly from any such
//! superset and treating a like pair as a no-op is exactly the naive sampler restricted to it,
//! so the Markov chain is unchanged. The set is compacted when stale pairs pile up.

use crate::lattice::Grid;

#[derive(Debug, Clone)]
pub struct PairSet {
    /// Pair ids `storage_index << shift | k`.
    list: Vec<u32>,
    /// Membership bit per pair id.
    member: Vec<u64>,
    shift: u32,
    /// Draws that found a like pair since the last compaction.
    stale_draws: u64,
}

impl PairSet {
    /// All unlike, non-wall copy pairs of `grid`.
    pub fn build(grid: &Grid, copy_offsets: &[isize], wall: u32) -> Self {
        let shift = copy_offsets.len().next_power_of_two().trailing_zeros();
        let ids = grid.raw();
        let words = (ids.len() << shift).div_ceil(64);
        let mut set = Self {
            list: Vec::new(),
            member: vec![0; words],
            shift,
            stale_draws: 0,
        };
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                set.add_site(grid, grid.index(x, y), copy_offsets, wall);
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

    #[inline(always)]
    pub fn shift(&self) -> u32 {
        self.shift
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

    /// Adds every unlike pair of the site at storage index `site` that is not yet a member.
    pub fn add_site(&mut self, grid: &Grid, site: usize, copy_offsets: &[isize], wall: u32) {
        let own = grid.at(site);
        for (k, &off) in copy_offsets.iter().enumerate() {
            let nb = grid.at((site as isize + off) as usize);
            if nb != own && nb != wall {
                self.insert(site, k);
            }
        }
    }

    /// Adds pair (interior site at storage index `site`, neighbour `k`) unless it is a member.
    #[inline(always)]
    pub fn insert(&mut self, site: usize, k: usize) {
        let q = ((site as u32) << self.shift) | k as u32;
        let (w, b) = ((q >> 6) as usize, q & 63);
        if self.member[w] & (1 << b) == 0 {
            self.member[w] |= 1 << b;
            self.list.push(q);
        }
    }

    /// Records the outcome of a draw; true when a compaction is due: when the draws wasted on
    /// stale pairs since the last one have cost about what a compaction (one pass over the
    /// list) costs.
    #[inline(always)]
    pub fn note_draw(&mut self, stale: bool) -> bool {
        self.stale_draws += stale as u64;
        self.stale_draws * 3 > self.list.len() as u64
    }

    /// Drops the pairs that are now like.
    pub fn compact(&mut self, grid: &Grid, copy_offsets: &[isize]) {
        let (shift, member) = (self.shift, &mut self.member);
        let mask = (1u32 << shift) - 1;
        self.list.retain(|&q| {
            let site = (q >> shift) as usize;
            let k = (q & mask) as usize;
            let keep = grid.at(site) != grid.at((site as isize + copy_offsets[k]) as usize);
            if !keep {
                member[(q >> 6) as usize] &= !(1 << (q & 63));
            }
            keep
        });
        self.stale_draws = 0;
    }

    /// Heap bytes held.
    pub fn bytes(&self) -> usize {
        self.list.capacity() * 4 + self.member.capacity() * 8
    }
}

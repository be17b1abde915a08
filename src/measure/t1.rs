//! Rearrangements: which bubble pairs touch, and how many pairs changed between two moments.
//!
//! Two bubbles touch when at least one pair of first-neighbour sites (sharing an edge) holds
//! one site of each: they share a wall. The cavity and the walls are left out, so a bubble
//! leaving or joining the cavity's rim is not counted; only bubble–bubble contacts are. An
//! ideal T1 (four bubbles, one contact lost, one gained) changes two pairs.

use super::topology::topology;
use crate::cells::Cells;
use crate::lattice::Grid;

/// Every unordered pair `(a, b)`, `a < b`, of bubbles sharing a wall; sorted, unique (see
/// [`Topology::contact_pairs`](super::topology::Topology::contact_pairs)).
pub fn contact_pairs(grid: &Grid, cells: &Cells) -> Vec<(u32, u32)> {
    topology(grid, cells).contact_pairs()
}

/// Calls `f(pair, lost)` for each pair in exactly one of two sorted, unique lists, in sorted
/// order: `lost` when it is in `before` only, else it was gained in `after`.
pub fn each_changed_pair(
    before: &[(u32, u32)],
    after: &[(u32, u32)],
    mut f: impl FnMut((u32, u32), bool),
) {
    let (mut i, mut j) = (0, 0);
    while i < before.len() && j < after.len() {
        match before[i].cmp(&after[j]) {
            std::cmp::Ordering::Less => {
                f(before[i], true);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                f(after[j], false);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                i += 1;
                j += 1;
            }
        }
    }
    before[i..].iter().for_each(|&p| f(p, true));
    after[j..].iter().for_each(|&p| f(p, false));
}

/// Pairs in exactly one of two sorted, unique lists: (lost, gained) going from `before` to
/// `after`.
pub fn changed_pairs(before: &[(u32, u32)], after: &[(u32, u32)]) -> (usize, usize) {
    let (mut lost, mut gained) = (0, 0);
    each_changed_pair(before, after, |_, was_lost| {
        if was_lost {
            lost += 1
        } else {
            gained += 1
        }
    });
    (lost, gained)
}

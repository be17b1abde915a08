//! Perimeter constraint: Σ over cells of λ_P(τ)·(P − P_target(τ))², with P a cell's perimeter
//! counted on the boundary energy's stencil: the number of (site of the cell, stencil
//! neighbour not of the cell) pairs, site–wall pairs included (CompuCell3D's surface, unscaled).

use crate::cells::{kind, CellRead, Cells};
use crate::lattice::{Grid, Neighborhood, SiteRead};

#[derive(Debug, Clone)]
pub struct Perimeter {
    lambda: [f64; kind::COUNT],
    target: [f64; kind::COUNT],
    /// Storage offsets of the stencil, for the grid this term was built for.
    offsets: Vec<isize>,
    neighborhood: Neighborhood,
}

impl Perimeter {
    /// The term with λ_P and P_target by type over `neighborhood` (the boundary energy's).
    pub fn new(
        lambda: [f64; kind::COUNT],
        target: [f64; kind::COUNT],
        neighborhood: Neighborhood,
        grid: &Grid,
    ) -> Self {
        assert!(
            grid.pad() >= neighborhood.reach(),
            "grid padding shallower than the stencil"
        );
        let offsets = grid.storage_offsets(&neighborhood);
        Self {
            lambda,
            target,
            offsets,
            neighborhood,
        }
    }

    #[inline(always)]
    pub fn lambda(&self, k: u8) -> f64 {
        self.lambda[k as usize]
    }

    #[inline(always)]
    pub fn target(&self, k: u8) -> f64 {
        self.target[k as usize]
    }

    /// The changes of the perimeters of `old` and `new` when the site at storage index `site`
    /// (now `old`) becomes `new`: the site's unlike pairs move from `old` to `new`, and its
    /// stencil neighbours in `old` (in `new`) gain (lose) one unlike pair each. No other
    /// cell's perimeter changes.
    #[inline(always)]
    pub fn changes<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> (i64, i64) {
        let (mut n_old, mut n_new) = (0i64, 0i64);
        for &off in &self.offsets {
            let n = ids.read((site as isize + off) as usize);
            n_old += (n == old) as i64;
            n_new += (n == new) as i64;
        }
        let len = self.offsets.len() as i64;
        (2 * n_old - len, len - 2 * n_new)
    }

    /// Change of the constraint energy when the site at `site` goes from `old` to `new`.
    #[inline(always)]
    pub fn delta_h<R: SiteRead + ?Sized, C: CellRead>(
        &self,
        ids: &R,
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        let (d_old, d_new) = self.changes(ids, site, old, new);
        let (k_old, k_new) = (cells.kind(old), cells.kind(new));
        let e_old = cells.perimeter(old) as f64 - self.target(k_old);
        let e_new = cells.perimeter(new) as f64 - self.target(k_new);
        let (d_old, d_new) = (d_old as f64, d_new as f64);
        // (e + d)² − e² = d·(2e + d)
        self.lambda(k_old) * d_old * (2.0 * e_old + d_old)
            + self.lambda(k_new) * d_new * (2.0 * e_new + d_new)
    }

    /// Every cell's perimeter counted from the lattice (the wall's left 0).
    pub fn count(neighborhood: &Neighborhood, grid: &Grid, n_ids: usize) -> Vec<i64> {
        let offsets = grid.storage_offsets(neighborhood);
        let raw = grid.raw();
        let mut perimeters = vec![0i64; n_ids];
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let i = grid.index(x, y);
                let a = raw[i];
                let unlike = offsets
                    .iter()
                    .filter(|&&off| raw[(i as isize + off) as usize] != a)
                    .count();
                perimeters[a as usize] += unlike as i64;
            }
        }
        perimeters
    }

    /// Recounts the perimeters kept in `cells` from the lattice.
    pub fn recount(&self, grid: &Grid, cells: &mut Cells) {
        let counted = Self::count(&self.neighborhood, grid, cells.len() + 1);
        cells.perimeters_mut().copy_from_slice(&counted);
    }

    /// The whole constraint energy from the perimeters kept in `cells`.
    pub fn total(&self, cells: &Cells) -> f64 {
        (0..cells.len() as u32)
            .map(|id| {
                let k = cells.kind(id);
                let e = cells.perimeter(id) as f64 - self.target(k);
                self.lambda(k) * e * e
            })
            .sum()
    }
}

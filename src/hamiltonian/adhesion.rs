//! Boundary energy: Σ over unordered neighbour pairs of J(τᵢ, τⱼ)·(1 − δ(σᵢ, σⱼ)).

use crate::cells::{kind, Cells};
use crate::lattice::{Grid, Neighborhood};

#[derive(Debug, Clone)]
pub struct Adhesion {
    /// J indexed by `[type][type]`, symmetric.
    j: [[f64; kind::COUNT]; kind::COUNT],
    neighborhood: Neighborhood,
    /// Storage offsets of the full stencil, for the grid this term was built for.
    offsets: Vec<isize>,
}

impl Adhesion {
    pub fn new(
        j: [[f64; kind::COUNT]; kind::COUNT],
        neighborhood: Neighborhood,
        grid: &Grid,
    ) -> Self {
        let offsets = neighborhood
            .offsets()
            .iter()
            .map(|&(dx, dy)| grid.offset(dx, dy))
            .collect();
        Self {
            j,
            neighborhood,
            offsets,
        }
    }

    pub fn neighborhood(&self) -> &Neighborhood {
        &self.neighborhood
    }

    #[inline(always)]
    pub fn j(&self, a: u8, b: u8) -> f64 {
        self.j[a as usize][b as usize]
    }

    /// Change of boundary energy when the site at storage index `site` goes from `old` to `new`.
    #[inline(always)]
    pub fn delta_h(&self, grid: &Grid, cells: &Cells, site: usize, old: u32, new: u32) -> f64 {
        let (k_old, k_new) = (cells.kind(old) as usize, cells.kind(new) as usize);
        let (j_old, j_new) = (&self.j[k_old], &self.j[k_new]);
        let mut dh = 0.0;
        for &off in &self.offsets {
            let n = grid.at((site as isize + off) as usize);
            let kn = cells.kind(n) as usize;
            if n != new {
                dh += j_new[kn];
            }
            if n != old {
                dh -= j_old[kn];
            }
        }
        dh
    }

    /// The whole boundary energy, each pair counted once; site–wall pairs included.
    pub fn total(&self, grid: &Grid, cells: &Cells) -> f64 {
        let half: Vec<(i32, i32)> = self.neighborhood.half_offsets().collect();
        let mut h = 0.0;
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let a = grid.get(x, y);
                for &(dx, dy) in &half {
                    let b = grid.neighbor(x, y, dx, dy);
                    if a != b {
                        h += self.j(cells.kind(a), cells.kind(b));
                    }
                }
                // Pairs reaching down into the bottom wall are not in any interior site's
                // upper half stencil: count them from the interior side.
                if grid.boundary_y() == crate::lattice::BoundaryY::Walls {
                    for &(dx, dy) in &half {
                        if (y as i32) - dy < 0 {
                            let b = grid.neighbor(x, y, -dx, -dy);
                            h += self.j(cells.kind(a), cells.kind(b));
                        }
                    }
                }
            }
        }
        h
    }
}

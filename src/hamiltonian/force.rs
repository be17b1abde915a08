//! External force on a cell type, CompuCell3D's ExternalPotential in its default
//! (pixel-based) form, with F = −λ (CompuCell3D's λ pushes a cell against itself): for the
//! copy of cell `new` into a site t now of cell `old`,
//! ΔH = −Σ_{n ∉ new} F(τ_new)·(n − t) + Σ_{n ∉ old} F(τ_old)·(n − t),
//! the sums over t's four edge neighbours n, site–wall pairs left out (CompuCell3D skips
//! neighbours outside the lattice). A copy that extends a cell along F lowers H. It is a work
//! term, not the difference of any energy of the state (a constant force on a periodic
//! lattice has no potential), so it has no total.

use crate::cells::{kind, CellRead};
use crate::lattice::{Grid, SiteRead};

/// The four edge neighbours, (dx, dy).
const EDGES: [(i32, i32); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];

#[derive(Debug, Clone)]
pub struct ExternalForce {
    /// (Fx, Fy) by type.
    force: [[f64; 2]; kind::COUNT],
    /// Storage offsets of the four edge neighbours.
    offsets: [isize; 4],
}

impl ExternalForce {
    pub fn new(force: [[f64; 2]; kind::COUNT], grid: &Grid) -> Self {
        assert!(
            grid.pad() >= 1,
            "grid padding shallower than the edge stencil"
        );
        Self {
            force,
            offsets: EDGES.map(|(dx, dy)| grid.offset(dx, dy)),
        }
    }

    #[inline(always)]
    pub fn force(&self, k: u8) -> [f64; 2] {
        self.force[k as usize]
    }

    /// ΔH of copying `new` into the site at storage index `site`, currently `old`.
    #[inline(always)]
    pub fn delta_h<R: SiteRead + ?Sized, C: CellRead>(
        &self,
        ids: &R,
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        let (f_old, f_new) = (self.force(cells.kind(old)), self.force(cells.kind(new)));
        let mut dh = 0.0;
        for (&off, &(dx, dy)) in self.offsets.iter().zip(&EDGES) {
            let n = ids.read((site as isize + off) as usize);
            if cells.kind(n) == kind::WALL {
                continue;
            }
            let (dx, dy) = (dx as f64, dy as f64);
            if n != new {
                dh -= f_new[0] * dx + f_new[1] * dy;
            }
            if n != old {
                dh += f_old[0] * dx + f_old[1] * dy;
            }
        }
        dh
    }
}

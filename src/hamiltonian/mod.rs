//! The extended large-Q Potts Hamiltonian, one term per file.

mod adhesion;
mod area;
mod integer;

pub use adhesion::Adhesion;
pub use area::AreaConstraint;
pub use integer::IntegerEnergy;

use crate::cells::{CellRead, Cells};
use crate::lattice::{Grid, SiteRead};

#[derive(Debug, Clone)]
pub struct Hamiltonian {
    pub adhesion: Adhesion,
    pub area: AreaConstraint,
}

impl Hamiltonian {
    /// ΔH of copying `new` into the site at storage index `site`, currently `old`.
    #[inline(always)]
    pub fn delta_h(&self, grid: &Grid, cells: &Cells, site: usize, old: u32, new: u32) -> f64 {
        self.delta_h_in(grid.raw(), cells, site, old, new)
    }

    /// The same over any lattice storage and cell table laid out as this Hamiltonian's grid.
    #[inline(always)]
    pub fn delta_h_in<R: SiteRead + ?Sized, C: CellRead>(
        &self,
        ids: &R,
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        self.adhesion.delta_h_in(ids, cells, site, old, new) + self.area.delta_h(cells, old, new)
    }

    /// H recomputed from scratch.
    pub fn total(&self, grid: &Grid, cells: &Cells) -> f64 {
        self.adhesion.total(grid, cells) + self.area.total(cells)
    }
}

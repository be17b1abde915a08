//! The extended large-Q Potts Hamiltonian, one term per file.

mod adhesion;
mod area;
mod force;
mod integer;
mod perimeter;
mod solid;

pub use adhesion::Adhesion;
pub use area::AreaConstraint;
pub use force::ExternalForce;
pub use integer::IntegerEnergy;
pub use perimeter::Perimeter;
pub use solid::{Hamiltonian3, Surface3};

use crate::cells::{CellRead, Cells};
use crate::lattice::{Grid, SiteRead};

#[derive(Debug, Clone)]
pub struct Hamiltonian {
    pub adhesion: Adhesion,
    pub area: AreaConstraint,
    /// λ_P (P − P_target)² by type, when some type has one (never in the study's preset).
    pub perimeter: Option<Perimeter>,
    /// A constant force by type, when some type has one (never in the study's preset).
    pub force: Option<ExternalForce>,
}

impl Hamiltonian {
    /// The boundary energy and the area constraint alone (the study's model).
    pub fn new(adhesion: Adhesion, area: AreaConstraint) -> Self {
        Self {
            adhesion,
            area,
            perimeter: None,
            force: None,
        }
    }

    /// Whether a term beyond boundary and area energy is present (the integer form and the
    /// stripe sampler then do not apply).
    #[inline(always)]
    pub fn has_extra_terms(&self) -> bool {
        self.perimeter.is_some() || self.force.is_some()
    }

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
        let dh = self.adhesion.delta_h_in(ids, cells, site, old, new)
            + self.area.delta_h(cells, old, new);
        if self.has_extra_terms() {
            dh + self.extra_delta_h(ids, cells, site, old, new)
        } else {
            dh
        }
    }

    /// ΔH of the perimeter and force terms.
    #[inline(never)]
    fn extra_delta_h<R: SiteRead + ?Sized, C: CellRead>(
        &self,
        ids: &R,
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        let mut dh = 0.0;
        if let Some(p) = &self.perimeter {
            dh += p.delta_h(ids, cells, site, old, new);
        }
        if let Some(f) = &self.force {
            dh += f.delta_h(ids, cells, site, old, new);
        }
        dh
    }

    /// Recounts what the terms keep in `cells` beyond the areas (the perimeters), after the
    /// lattice was edited outside the dynamics.
    pub fn recount(&self, grid: &Grid, cells: &mut Cells) {
        if let Some(p) = &self.perimeter {
            p.recount(grid, cells);
        }
    }

    /// H recomputed from scratch (the perimeter term from the perimeters kept in `cells`;
    /// the force term, a work with no energy, left out).
    pub fn total(&self, grid: &Grid, cells: &Cells) -> f64 {
        let h = self.adhesion.total(grid, cells) + self.area.total(cells);
        match &self.perimeter {
            Some(p) => h + p.total(cells),
            None => h,
        }
    }
}

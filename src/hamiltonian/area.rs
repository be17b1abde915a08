//! Area constraint: Σ over cells of λ(τ)·(A − A_target)².

use crate::cells::{kind, CellRead, Cells};

#[derive(Debug, Clone)]
pub struct AreaConstraint {
    lambda: [f64; kind::COUNT],
}

impl AreaConstraint {
    pub fn new(lambda: [f64; kind::COUNT]) -> Self {
        Self { lambda }
    }

    #[inline(always)]
    pub fn lambda(&self, k: u8) -> f64 {
        self.lambda[k as usize]
    }

    /// Change of the constraint energy when one site passes from cell `old` to cell `new`.
    #[inline(always)]
    pub fn delta_h<C: CellRead>(&self, cells: &C, old: u32, new: u32) -> f64 {
        self.delta_h_with_areas(cells, old, cells.area(old), new, cells.area(new))
    }

    /// The same, with the two cells' current areas given (the parallel sampler reads them from
    /// shared counters).
    #[inline(always)]
    pub fn delta_h_with_areas<C: CellRead>(
        &self,
        cells: &C,
        old: u32,
        a_old: i64,
        new: u32,
        a_new: i64,
    ) -> f64 {
        let lo = self.lambda(cells.kind(old));
        let ln = self.lambda(cells.kind(new));
        let d_old = a_old as f64 - cells.target(old);
        let d_new = a_new as f64 - cells.target(new);
        // (d−1)² − d² = 1 − 2d ; (d+1)² − d² = 1 + 2d
        lo * (1.0 - 2.0 * d_old) + ln * (1.0 + 2.0 * d_new)
    }

    pub fn total(&self, cells: &Cells) -> f64 {
        (0..cells.len() as u32)
            .map(|id| {
                let d = cells.area(id) as f64 - cells.target(id);
                self.lambda(cells.kind(id)) * d * d
            })
            .sum()
    }
}

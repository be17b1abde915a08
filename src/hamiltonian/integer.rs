//! The Hamiltonian in integer arithmetic, for the common case where J is the same for every
//! pair, every J, λ and target area is an integer and there is no perimeter or force term: ΔH is then an exact integer, computed
//! from one neighbour count and one packed (λ, A − A_target) record per cell, with no type
//! lookups and no floating point. It equals the floating-point ΔH exactly (every term is an
//! integer far below 2⁵³), so the dynamics are the same bit for bit.

use super::Hamiltonian;
use crate::cells::{kind, Cells};
use crate::lattice::SiteRead;

#[derive(Debug, Clone, Default)]
pub struct IntegerEnergy {
    j: i64,
    /// Per cell id (the wall included), with e = A − A_target and λ its type's: the area
    /// energy change of losing a site, λ((e−1)² − e²) = λ(1 − 2e), of gaining one,
    /// λ(1 + 2e), and 2λ, by which both move when e does.
    cells: Vec<[i64; 3]>,
}

impl IntegerEnergy {
    /// The integer form of `hamiltonian` for the current `cells`, if it has one.
    pub fn new(hamiltonian: &Hamiltonian, cells: &Cells) -> Option<Self> {
        let j = as_int(hamiltonian.adhesion.uniform_j()?)?;
        if hamiltonian.has_extra_terms() {
            return None;
        }
        // Built before every sampler call (once per MCS in the experiment): λ by type first,
        // then one pass over the cells.
        let lambdas: [Option<i32>; kind::COUNT] =
            std::array::from_fn(|k| as_int(hamiltonian.area.lambda(k as u8)));
        let mut records = Vec::with_capacity(cells.len() + 1);
        for id in 0..=cells.len() as u32 {
            let lambda = lambdas[cells.kind(id) as usize]?;
            let target = as_int(cells.target(id))?;
            let area = i32::try_from(cells.area(id)).ok()?;
            let (lambda, e) = (lambda as i64, area as i64 - target as i64);
            records.push([lambda * (1 - 2 * e), lambda * (1 + 2 * e), 2 * lambda]);
        }
        Some(Self {
            j: j as i64,
            cells: records,
        })
    }

    /// ΔH of copying `new` into the site at storage index `site`, currently `old`.
    #[inline(always)]
    pub fn delta_h<R: SiteRead + ?Sized>(
        &self,
        hamiltonian: &Hamiltonian,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> i64 {
        let d = hamiltonian.adhesion.count_difference(ids, site, old, new);
        self.delta_from_count(d, old, new)
    }

    /// ΔH of copying `new` into a site now `old`, whose stencil holds `d` more sites of `old`
    /// (itself excluded) than of `new`.
    #[inline(always)]
    pub fn delta_from_count(&self, d: i32, old: u32, new: u32) -> i64 {
        self.j * d as i64 + self.cells[old as usize][0] + self.cells[new as usize][1]
    }

    /// Records that one site passed from cell `old` to cell `new`.
    #[inline(always)]
    pub fn transfer(&mut self, old: u32, new: u32) {
        let [loss, gain, step] = &mut self.cells[old as usize];
        *loss += *step;
        *gain -= *step;
        let [loss, gain, step] = &mut self.cells[new as usize];
        *loss -= *step;
        *gain += *step;
    }
}

/// `v` as an `i32` when it is an integer of moderate size (ΔH then stays exact in `i64` and
/// in `f64`).
fn as_int(v: f64) -> Option<i32> {
    let i = v as i32;
    (i as f64 == v && v.abs() < 1e6).then_some(i)
}

//! The Hamiltonian on the cubic lattice: the 2D terms with area → volume and perimeter →
//! surface (docs/3d.md):
//!
//! H = Σ_{pairs in the energy stencil} J(τᵢ, τⱼ)(1 − δ(σᵢ, σⱼ)) + Σ_cells λ_V (V − V_t)²
//! plus Σ_cells λ_S (S − S_t)²,
//!
//! with S a cell's surface counted on the energy stencil as the 2D perimeter is (site–wall
//! pairs included: CompuCell3D's surface, unscaled), plus the per-type force term (a work, no
//! total). A site–wall pair costs J(τ, wall) and is counted once. The cell table's "area" is
//! the volume (one table: a cell's site count).

use crate::cells::{kind, CellRead, Cells};
use crate::hamiltonian::AreaConstraint;
use crate::lattice::{Grid3, Neighborhood3, FACE_OFFSETS};

/// λ_S (S − S_target)² by type.
#[derive(Debug, Clone)]
pub struct Surface3 {
    pub lambda: [f64; kind::COUNT],
    pub target: [f64; kind::COUNT],
}

#[derive(Debug, Clone)]
pub struct Hamiltonian3 {
    /// J indexed by `[type][type]`, symmetric.
    j: [[f64; kind::COUNT]; kind::COUNT],
    neighborhood: Neighborhood3,
    /// Storage offsets of the energy stencil, for the grid this was built for.
    offsets: Vec<isize>,
    /// Storage offsets of the six face neighbours (the force term's).
    faces: [isize; 6],
    pub volume: AreaConstraint,
    pub surface: Option<Surface3>,
    /// (Fx, Fy, Fz) by type, CompuCell3D's pixel-based external potential with F = −λ, over
    /// the six face neighbours (see `hamiltonian::force` for the 2D form).
    pub force: Option<[[f64; 3]; kind::COUNT]>,
}

impl Hamiltonian3 {
    pub fn new(
        j: [[f64; kind::COUNT]; kind::COUNT],
        neighborhood: Neighborhood3,
        volume: AreaConstraint,
        grid: &Grid3,
    ) -> Self {
        // Loads of the stencil around any interior site stay inside the storage.
        assert!(
            grid.pad() >= neighborhood.reach(),
            "grid padding shallower than the stencil"
        );
        let offsets = grid.storage_offsets(neighborhood.offsets());
        let g = grid.geometry();
        Self {
            j,
            neighborhood,
            offsets,
            faces: FACE_OFFSETS.map(|d| g.offset(d)),
            volume,
            surface: None,
            force: None,
        }
    }

    pub fn neighborhood(&self) -> &Neighborhood3 {
        &self.neighborhood
    }

    #[inline(always)]
    pub fn j(&self, a: u8, b: u8) -> f64 {
        self.j[a as usize][b as usize]
    }

    /// ΔH of copying `new` into the site at storage index `site`, currently `old`, over the
    /// storage `ids` of the grid this was built for.
    #[inline(always)]
    pub fn delta_h<C: CellRead>(
        &self,
        ids: &[u32],
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        let (k_old, k_new) = (cells.kind(old) as usize, cells.kind(new) as usize);
        let (j_old, j_new) = (&self.j[k_old], &self.j[k_new]);
        let mut dh = 0.0;
        let (mut n_old, mut n_new) = (0i64, 0i64);
        for &off in &self.offsets {
            let n = ids[(site as isize + off) as usize];
            let kn = cells.kind(n) as usize;
            if n != new {
                dh += j_new[kn];
            } else {
                n_new += 1;
            }
            if n != old {
                dh -= j_old[kn];
            } else {
                n_old += 1;
            }
        }
        dh += self.volume.delta_h(cells, old, new);
        if let Some(s) = &self.surface {
            let len = self.offsets.len() as i64;
            let (d_old, d_new) = (2 * n_old - len, len - 2 * n_new);
            dh += surface_change(s, cells, old, d_old) + surface_change(s, cells, new, d_new);
        }
        if let Some(f) = &self.force {
            dh += self.force_delta(f, ids, cells, site, old, new);
        }
        dh
    }

    /// The changes of the surfaces of `old` and `new` when the site at `site` (now `old`)
    /// becomes `new` (the 2D perimeter's rule on the 3D stencil).
    #[inline(always)]
    pub fn surface_changes(&self, ids: &[u32], site: usize, old: u32, new: u32) -> (i64, i64) {
        let (mut n_old, mut n_new) = (0i64, 0i64);
        for &off in &self.offsets {
            let n = ids[(site as isize + off) as usize];
            n_old += (n == old) as i64;
            n_new += (n == new) as i64;
        }
        let len = self.offsets.len() as i64;
        (2 * n_old - len, len - 2 * n_new)
    }

    #[inline(never)]
    fn force_delta<C: CellRead>(
        &self,
        f: &[[f64; 3]; kind::COUNT],
        ids: &[u32],
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        let (f_old, f_new) = (f[cells.kind(old) as usize], f[cells.kind(new) as usize]);
        let mut dh = 0.0;
        for (&off, &(dx, dy, dz)) in self.faces.iter().zip(&FACE_OFFSETS) {
            let n = ids[(site as isize + off) as usize];
            if cells.kind(n) == kind::WALL {
                continue;
            }
            let d = [dx as f64, dy as f64, dz as f64];
            let dot = |v: [f64; 3]| v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
            if n != new {
                dh -= dot(f_new);
            }
            if n != old {
                dh += dot(f_old);
            }
        }
        dh
    }

    /// The surface of every cell (the wall's entry included) counted on the energy stencil.
    pub fn count_surfaces(&self, grid: &Grid3, cells: usize) -> Vec<i64> {
        let mut s = vec![0i64; cells + 1];
        let raw = grid.raw();
        for z in 0..grid.depth() {
            for y in 0..grid.height() {
                for x in 0..grid.width() {
                    let i = grid.index(x, y, z);
                    let a = raw[i];
                    for &off in &self.offsets {
                        if raw[(i as isize + off) as usize] != a {
                            s[a as usize] += 1;
                        }
                    }
                }
            }
        }
        s
    }

    /// Recounts what the terms keep in `cells` beyond the volumes (the surfaces).
    pub fn recount(&self, grid: &Grid3, cells: &mut Cells) {
        if self.surface.is_some() {
            let counted = self.count_surfaces(grid, cells.len());
            cells.perimeters_mut().copy_from_slice(&counted);
        }
    }

    /// H recomputed from the lattice (the surface term from the surfaces kept in `cells`; the
    /// force term, a work with no energy, left out).
    pub fn total(&self, grid: &Grid3, cells: &Cells) -> f64 {
        let raw = grid.raw();
        let half: Vec<isize> =
            grid.storage_offsets(&self.neighborhood.half_offsets().collect::<Vec<_>>());
        let wall = grid.wall_id();
        let mut h = 0.0;
        for z in 0..grid.depth() {
            for y in 0..grid.height() {
                for x in 0..grid.width() {
                    let i = grid.index(x, y, z);
                    let a = raw[i];
                    let ka = cells.kind(a);
                    for &off in &half {
                        let b = raw[(i as isize + off) as usize];
                        if b != a {
                            h += self.j(ka, cells.kind(b));
                        }
                    }
                    // Site–wall pairs in the other half of the stencil: no wall site counts
                    // its own.
                    for &off in &self.offsets {
                        if raw[(i as isize + off) as usize] == wall && !half.contains(&off) {
                            h += self.j(ka, kind::WALL);
                        }
                    }
                }
            }
        }
        h += self.volume.total(cells);
        if let Some(s) = &self.surface {
            h += (0..cells.len() as u32)
                .map(|id| {
                    let k = cells.kind(id) as usize;
                    let e = cells.perimeter(id) as f64 - s.target[k];
                    s.lambda[k] * e * e
                })
                .sum::<f64>();
        }
        h
    }
}

/// λ_S((S + d − S_t)² − (S − S_t)²) of cell `id` whose surface changes by `d`.
#[inline(always)]
fn surface_change<C: CellRead>(s: &Surface3, cells: &C, id: u32, d: i64) -> f64 {
    let k = cells.kind(id) as usize;
    let e = cells.perimeter(id) as f64 - s.target[k];
    let d = d as f64;
    s.lambda[k] * (d * (2.0 * e + d))
}

//! The 3D id lattice, stored as the 2D one is: with `pad` ghost layers on every face, so a
//! stencil lookup is one indexed load. On a periodic axis the layers hold copies of the
//! opposite faces; on a walled axis they hold the wall id. Writes go through [`Grid3::set`],
//! which keeps the copies in step.

use super::Box3;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Grid3 {
    shape: Box3,
    pad: usize,
    /// Storage distance between neighbours along y and along z.
    stride_y: usize,
    stride_z: usize,
    wall_id: u32,
    ids: Vec<u32>,
}

/// Where the interior sites and their ghost copies lie in a [`Grid3`]'s storage, apart from
/// the ids (for loops that borrow the ids mutably).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Geometry3 {
    pub shape: Box3,
    pub pad: usize,
    pub stride_y: usize,
    pub stride_z: usize,
}

impl Geometry3 {
    /// Storage index of interior site `(x, y, z)`.
    #[inline(always)]
    pub fn index(&self, x: usize, y: usize, z: usize) -> usize {
        let p = self.pad;
        (z + p) * self.stride_z + (y + p) * self.stride_y + x + p
    }

    /// Storage offset of the vector `(dx, dy, dz)`.
    #[inline(always)]
    pub fn offset(&self, d: (i32, i32, i32)) -> isize {
        d.2 as isize * self.stride_z as isize + d.1 as isize * self.stride_y as isize + d.0 as isize
    }

    /// Storage indices of interior site `(x, y, z)` and of its ghost copies (at most 8).
    #[inline(always)]
    pub fn copies(&self, x: usize, y: usize, z: usize) -> ([usize; 8], usize) {
        let p = self.pad;
        let s = self.shape;
        let axis = |c: usize, n: usize, periodic: bool| -> ([usize; 2], usize) {
            if periodic && c < p {
                ([c + p, c + p + n], 2)
            } else if periodic && c + p >= n {
                ([c + p, c + p - n], 2)
            } else {
                ([c + p, 0], 1)
            }
        };
        let (xs, nx) = axis(x, s.width, s.periodic[0]);
        let (ys, ny) = axis(y, s.height, s.periodic[1]);
        let (zs, nz) = axis(z, s.depth, s.periodic[2]);
        let mut out = [0usize; 8];
        let mut n = 0;
        for &zz in &zs[..nz] {
            for &yy in &ys[..ny] {
                for &xx in &xs[..nx] {
                    out[n] = zz * self.stride_z + yy * self.stride_y + xx;
                    n += 1;
                }
            }
        }
        (out, n)
    }

    /// Interior `(x, y, z)` of a storage index of an interior site.
    #[inline(always)]
    pub fn coords(&self, idx: usize) -> (usize, usize, usize) {
        let p = self.pad;
        let z = idx / self.stride_z;
        let r = idx - z * self.stride_z;
        let y = r / self.stride_y;
        let x = r - y * self.stride_y;
        (x - p, y - p, z - p)
    }
}

impl Grid3 {
    /// A grid of `shape` filled with `fill`; `pad` is the deepest stencil reach it must serve.
    /// Each side must exceed `2·pad` (so a site has at most one ghost copy per axis).
    pub fn new(shape: Box3, pad: usize, wall_id: u32, fill: u32) -> Self {
        assert!(
            shape.width > 2 * pad && shape.height > 2 * pad && shape.depth > 2 * pad,
            "lattice too small for its stencil"
        );
        let stride_y = shape.width + 2 * pad;
        let stride_z = stride_y * (shape.height + 2 * pad);
        let len = stride_z * (shape.depth + 2 * pad);
        let mut grid = Self {
            shape,
            pad,
            stride_y,
            stride_z,
            wall_id,
            ids: super::huge::filled(len, fill),
        };
        grid.refresh_ghosts();
        grid
    }

    /// A grid holding `ids` (one per site, in [`Box3::index`] order).
    pub fn from_ids(shape: Box3, pad: usize, wall_id: u32, ids: &[u32]) -> Self {
        let mut grid = Self::new(shape, pad, wall_id, 0);
        grid.load(ids);
        grid
    }

    pub fn shape(&self) -> Box3 {
        self.shape
    }
    pub fn width(&self) -> usize {
        self.shape.width
    }
    pub fn height(&self) -> usize {
        self.shape.height
    }
    pub fn depth(&self) -> usize {
        self.shape.depth
    }
    pub fn sites(&self) -> usize {
        self.shape.sites()
    }
    pub fn pad(&self) -> usize {
        self.pad
    }
    pub fn wall_id(&self) -> u32 {
        self.wall_id
    }

    #[inline(always)]
    pub fn geometry(&self) -> Geometry3 {
        Geometry3 {
            shape: self.shape,
            pad: self.pad,
            stride_y: self.stride_y,
            stride_z: self.stride_z,
        }
    }

    #[inline(always)]
    pub fn index(&self, x: usize, y: usize, z: usize) -> usize {
        self.geometry().index(x, y, z)
    }

    /// Storage offsets of `vectors`, in their order.
    pub fn storage_offsets(&self, vectors: &[(i32, i32, i32)]) -> Vec<isize> {
        let g = self.geometry();
        vectors.iter().map(|&d| g.offset(d)).collect()
    }

    #[inline(always)]
    pub fn get(&self, x: usize, y: usize, z: usize) -> u32 {
        self.ids[self.index(x, y, z)]
    }

    /// The id at a storage index (interior, ghost or wall).
    #[inline(always)]
    pub fn at(&self, idx: usize) -> u32 {
        self.ids[idx]
    }

    /// Raw storage, ghosts and walls included.
    pub fn raw(&self) -> &[u32] {
        &self.ids
    }

    /// Raw storage for the samplers' loops, which keep ghosts in step themselves.
    pub fn raw_mut(&mut self) -> &mut [u32] {
        &mut self.ids
    }

    /// Sets interior site `(x, y, z)` and every ghost copy of it.
    #[inline]
    pub fn set(&mut self, x: usize, y: usize, z: usize, id: u32) {
        let (copies, n) = self.geometry().copies(x, y, z);
        for &c in &copies[..n] {
            self.ids[c] = id;
        }
    }

    /// Replaces the interior by `ids` ([`Box3::index`] order) and refreshes the ghosts.
    pub fn load(&mut self, ids: &[u32]) {
        assert_eq!(ids.len(), self.sites());
        let w = self.shape.width;
        for z in 0..self.shape.depth {
            for y in 0..self.shape.height {
                let start = self.index(0, y, z);
                let from = self.shape.index(0, y, z);
                self.ids[start..start + w].copy_from_slice(&ids[from..from + w]);
            }
        }
        self.refresh_ghosts();
    }

    /// Mutable access to one interior x-row; call [`Grid3::refresh_ghosts`] afterwards.
    pub fn row_mut(&mut self, y: usize, z: usize) -> &mut [u32] {
        let start = self.index(0, y, z);
        let w = self.shape.width;
        &mut self.ids[start..start + w]
    }

    /// Recomputes every ghost and wall site from the interior.
    pub fn refresh_ghosts(&mut self) {
        let (p, s) = (self.pad as i64, self.shape);
        let source = |c: i64, n: usize, periodic: bool| -> Option<usize> {
            let v = c - p;
            if (0..n as i64).contains(&v) {
                Some(v as usize)
            } else if periodic {
                Some(v.rem_euclid(n as i64) as usize)
            } else {
                None
            }
        };
        let (ex, ey, ez) = (
            s.width + 2 * self.pad,
            s.height + 2 * self.pad,
            s.depth + 2 * self.pad,
        );
        for zs in 0..ez {
            let z = source(zs as i64, s.depth, s.periodic[2]);
            for ys in 0..ey {
                let y = source(ys as i64, s.height, s.periodic[1]);
                let interior_row = z.is_some_and(|_| y.is_some()) && {
                    let (zi, yi) = (zs as i64 - p, ys as i64 - p);
                    (0..s.depth as i64).contains(&zi) && (0..s.height as i64).contains(&yi)
                };
                let row = zs * self.stride_z + ys * self.stride_y;
                for xs in 0..ex {
                    let xi = xs as i64 - p;
                    if interior_row && (0..s.width as i64).contains(&xi) {
                        continue;
                    }
                    let x = source(xs as i64, s.width, s.periodic[0]);
                    self.ids[row + xs] = match (x, y, z) {
                        (Some(x), Some(y), Some(z)) => self.ids[self.index(x, y, z)],
                        _ => self.wall_id,
                    };
                }
            }
        }
    }

    /// The interior in [`Box3::index`] order (x fastest), the layout of a (D, H, W) array.
    pub fn interior(&self) -> Vec<u32> {
        let mut out = Vec::with_capacity(self.sites());
        let w = self.shape.width;
        for z in 0..self.shape.depth {
            for y in 0..self.shape.height {
                let start = self.index(0, y, z);
                out.extend_from_slice(&self.ids[start..start + w]);
            }
        }
        out
    }

    /// The interior ids in [`Box3::index`] order, without copying.
    pub fn interior_iter(&self) -> impl Iterator<Item = &u32> + '_ {
        let (h, d, w) = (self.shape.height, self.shape.depth, self.shape.width);
        (0..d).flat_map(move |z| {
            (0..h).flat_map(move |y| {
                let start = self.index(0, y, z);
                self.ids[start..start + w].iter()
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids_for(shape: Box3) -> Vec<u32> {
        (0..shape.sites() as u32).map(|i| i + 1).collect()
    }

    #[test]
    fn every_stencil_lookup_reads_the_boundary_rule() {
        for periodic in [
            [true, true, true],
            [true, false, true],
            [false, true, false],
        ] {
            let shape = Box3 {
                width: 5,
                height: 6,
                depth: 7,
                periodic,
            };
            let wall = 1000;
            let ids = ids_for(shape);
            let mut grid = Grid3::from_ids(shape, 2, wall, &ids);
            let g = grid.geometry();
            let check = |grid: &Grid3, ids: &[u32]| {
                for i in 0..shape.sites() {
                    let (x, y, z) = shape.coords(i);
                    for dz in -2..=2 {
                        for dy in -2..=2 {
                            for dx in -2..=2 {
                                let got = grid
                                    .at((g.index(x, y, z) as isize + g.offset((dx, dy, dz)))
                                        as usize);
                                let want =
                                    shape.offset(x, y, z, (dx, dy, dz)).map_or(wall, |j| ids[j]);
                                assert_eq!(
                                    got, want,
                                    "{periodic:?} at {x},{y},{z} + {dx},{dy},{dz}"
                                );
                            }
                        }
                    }
                }
            };
            check(&grid, &ids);
            // `set` keeps the copies in step as `refresh_ghosts` would.
            let mut ids = ids;
            for (i, &(x, y, z)) in [(0, 0, 0), (4, 5, 6), (1, 4, 0), (2, 2, 2)]
                .iter()
                .enumerate()
            {
                grid.set(x, y, z, 2000 + i as u32);
                ids[shape.index(x, y, z)] = 2000 + i as u32;
            }
            check(&grid, &ids);
            assert_eq!(grid.interior(), ids);
            assert_eq!(grid.interior_iter().copied().collect::<Vec<_>>(), ids);
            for i in 0..shape.sites() {
                let (x, y, z) = shape.coords(i);
                assert_eq!(g.coords(g.index(x, y, z)), (x, y, z));
            }
        }
    }
}

//! The id lattice, stored with ghost layers so that every stencil lookup is one indexed load.
//!
//! Interior sites are `(x, y)` with `0 ≤ x < width`, `0 ≤ y < height`, y = 0 the bottom row.
//! Around them lie `pad` layers: in x always periodic ghost copies; in y either frozen wall
//! sites or periodic ghost copies. Writes go through [`Grid::set`], which keeps ghosts in step.

use serde::{Deserialize, Serialize};

/// What lies beyond the bottom and top rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BoundaryY {
    /// Frozen wall sites, never copied from or into.
    Walls,
    /// The top row neighbours the bottom row.
    Periodic,
}

/// Spare ids at the end of the storage (see `Grid::new`).
pub const STORAGE_SLACK: usize = 4;

/// Read access to lattice storage by index: a slice, or the parallel sampler's shared view.
pub trait SiteRead {
    /// The id at storage index `i`; callers guarantee `i` lies inside the storage.
    fn read(&self, i: usize) -> u32;
    /// Start of the storage, for vector loads of whole stencil rows.
    fn base_ptr(&self) -> *const u32;
}

impl SiteRead for [u32] {
    #[inline(always)]
    fn base_ptr(&self) -> *const u32 {
        self.as_ptr()
    }

    #[inline(always)]
    fn read(&self, i: usize) -> u32 {
        debug_assert!(i < self.len());
        // SAFETY: callers pass interior storage indices plus stencil offsets no deeper than the
        // padding (asserted where the stencils are built), so `i` is in bounds. Skipping the
        // check measured ~9 % on the study workload.
        unsafe { *self.get_unchecked(i) }
    }
}

/// Where the interior sites and their ghost copies lie in the storage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Geometry {
    pub width: usize,
    pub height: usize,
    pub pad: usize,
    pub stride: usize,
    pub periodic_y: bool,
}

impl Geometry {
    /// Storage index of interior site `(x, y)`.
    #[inline(always)]
    pub fn index(&self, x: usize, y: usize) -> usize {
        (y + self.pad) * self.stride + x + self.pad
    }

    /// Whether interior site `(x, y)` lies at least `reach` sites from every edge: its stencil
    /// then holds no ghost and it has no ghost copy when `reach ≥ pad`.
    #[inline(always)]
    pub fn is_inner(&self, x: usize, y: usize, reach: usize) -> bool {
        x >= reach && x + reach < self.width && y >= reach && y + reach < self.height
    }

    /// Whether interior site `(x, y)` is mirrored by ghost sites (it lies within `pad` of an
    /// edge that has ghosts).
    #[inline(always)]
    pub fn has_ghost_copies(&self, x: usize, y: usize) -> bool {
        let p = self.pad;
        x < p || x + p >= self.width || (self.periodic_y && (y < p || y + p >= self.height))
    }

    /// Storage indices of interior site `(x, y)` and of its ghost copies (at most 4).
    #[inline(always)]
    pub fn copies(&self, x: usize, y: usize) -> ([usize; 4], usize) {
        let (w, h, p) = (self.width, self.height, self.pad);
        let mut cols = [x + p; 2];
        let mut ncols = 1;
        if x < p {
            cols[1] = x + p + w;
            ncols = 2;
        } else if x >= w - p {
            cols[1] = x + p - w;
            ncols = 2;
        }
        let mut rows = [y + p; 2];
        let mut nrows = 1;
        if self.periodic_y {
            if y < p {
                rows[1] = y + p + h;
                nrows = 2;
            } else if y >= h - p {
                rows[1] = y + p - h;
                nrows = 2;
            }
        }
        let mut out = [0usize; 4];
        let mut n = 0;
        for &r in &rows[..nrows] {
            for &c in &cols[..ncols] {
                out[n] = r * self.stride + c;
                n += 1;
            }
        }
        (out, n)
    }

    /// Storage index of the interior site at `(x + dx, y + dy)` taken periodically (for
    /// neighbours that are ghosts; not for walls).
    #[inline(always)]
    pub fn wrapped_index(&self, x: usize, y: usize, dx: i32, dy: i32) -> usize {
        let nx = (x as isize + dx as isize).rem_euclid(self.width as isize) as usize;
        let ny = (y as isize + dy as isize).rem_euclid(self.height as isize) as usize;
        self.index(nx, ny)
    }
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Grid {
    width: usize,
    height: usize,
    pad: usize,
    stride: usize,
    boundary_y: BoundaryY,
    wall_id: u32,
    ids: Vec<u32>,
}

impl Grid {
    /// A grid filled with `fill`; `pad` is the deepest stencil reach it must serve (at least 1).
    pub fn new(
        width: usize,
        height: usize,
        pad: usize,
        boundary_y: BoundaryY,
        wall_id: u32,
        fill: u32,
    ) -> Self {
        // At least one ghost layer: the wall measurements read a corner's four sites from the
        // storage, across the edges too.
        let pad = pad.max(1);
        assert!(
            width > 2 * pad && height > 2 * pad,
            "lattice too small for its stencil"
        );
        let stride = width + 2 * pad;
        let mut grid = Self {
            width,
            height,
            pad,
            stride,
            boundary_y,
            wall_id,
            // A few spare ids after the last row let stencil kernels load 4 ids at a time at
            // the last site without leaving the allocation.
            ids: super::huge::filled(stride * (height + 2 * pad) + STORAGE_SLACK, fill),
        };
        grid.refresh_ghosts();
        grid
    }

    pub fn width(&self) -> usize {
        self.width
    }
    pub fn height(&self) -> usize {
        self.height
    }
    pub fn sites(&self) -> usize {
        self.width * self.height
    }
    pub fn pad(&self) -> usize {
        self.pad
    }
    /// Distance in the storage between vertically adjacent sites.
    pub fn stride(&self) -> usize {
        self.stride
    }
    pub fn boundary_y(&self) -> BoundaryY {
        self.boundary_y
    }
    pub fn wall_id(&self) -> u32 {
        self.wall_id
    }

    /// Storage index of interior site `(x, y)`.
    #[inline(always)]
    pub fn index(&self, x: usize, y: usize) -> usize {
        self.geometry().index(x, y)
    }

    /// Storage offset of the stencil vector `(dx, dy)`.
    pub fn offset(&self, dx: i32, dy: i32) -> isize {
        dy as isize * self.stride as isize + dx as isize
    }

    /// The storage offsets of every vector of `stencil`, in its order.
    pub fn storage_offsets(&self, stencil: &super::Neighborhood) -> Vec<isize> {
        stencil
            .offsets()
            .iter()
            .map(|&(dx, dy)| self.offset(dx, dy))
            .collect()
    }

    #[inline(always)]
    pub fn get(&self, x: usize, y: usize) -> u32 {
        self.ids[self.index(x, y)]
    }

    /// The id at a storage index (interior, ghost or wall).
    #[inline(always)]
    pub fn at(&self, index: usize) -> u32 {
        // SAFETY-free fast path is left to the optimiser; indices come from `index` + stencil
        // offsets bounded by `pad`.
        self.ids[index]
    }

    /// Raw storage, ghosts included.
    pub fn raw(&self) -> &[u32] {
        &self.ids
    }

    /// Sets interior site `(x, y)` and every ghost copy of it.
    #[inline]
    pub fn set(&mut self, x: usize, y: usize, id: u32) {
        let (copies, n) = self.copies(x, y);
        for &c in &copies[..n] {
            self.ids[c] = id;
        }
    }

    /// Storage indices of interior site `(x, y)` and of its ghost copies (at most 4).
    #[inline(always)]
    pub fn copies(&self, x: usize, y: usize) -> ([usize; 4], usize) {
        self.geometry().copies(x, y)
    }

    /// The shape of the storage, apart from the ids (for loops that borrow the ids mutably).
    #[inline(always)]
    pub fn geometry(&self) -> Geometry {
        Geometry {
            width: self.width,
            height: self.height,
            pad: self.pad,
            stride: self.stride,
            periodic_y: self.boundary_y == BoundaryY::Periodic,
        }
    }

    /// Raw storage for the parallel sampler, which writes disjoint stripes from several threads.
    pub fn raw_mut(&mut self) -> &mut [u32] {
        &mut self.ids
    }

    /// Recomputes every ghost and wall site from the interior.
    pub fn refresh_ghosts(&mut self) {
        let (w, h, p, s) = (self.width, self.height, self.pad, self.stride);
        for y in 0..h {
            let row = (y + p) * s;
            for k in 0..p {
                self.ids[row + k] = self.ids[row + w + k];
                self.ids[row + p + w + k] = self.ids[row + p + k];
            }
        }
        for k in 0..p {
            let (below, above) = (k, p + h + k);
            match self.boundary_y {
                BoundaryY::Walls => {
                    self.ids[below * s..(below + 1) * s].fill(self.wall_id);
                    self.ids[above * s..(above + 1) * s].fill(self.wall_id);
                }
                BoundaryY::Periodic => {
                    self.ids
                        .copy_within((h + k) * s..(h + k + 1) * s, below * s);
                    self.ids
                        .copy_within((p + k) * s..(p + k + 1) * s, above * s);
                }
            }
        }
    }

    /// The interior as a row-major `[y][x]` vector, y = 0 first.
    pub fn interior(&self) -> Vec<u32> {
        let mut out = Vec::with_capacity(self.sites());
        for y in 0..self.height {
            let start = self.index(0, y);
            out.extend_from_slice(&self.ids[start..start + self.width]);
        }
        out
    }

    /// The interior ids row by row, y = 0 first, without copying.
    pub fn interior_iter(&self) -> impl Iterator<Item = &u32> + '_ {
        (0..self.height).flat_map(move |y| {
            let start = self.index(0, y);
            self.ids[start..start + self.width].iter()
        })
    }

    /// Mutable access to one interior row; call [`Grid::refresh_ghosts`] afterwards.
    pub fn row_mut(&mut self, y: usize) -> &mut [u32] {
        let start = self.index(0, y);
        let w = self.width;
        &mut self.ids[start..start + w]
    }

    /// The id at `(x + dx, y + dy)` following the boundary rules (walls give `wall_id`).
    pub fn neighbor(&self, x: usize, y: usize, dx: i32, dy: i32) -> u32 {
        let idx = self.index(x, y) as isize + self.offset(dx, dy);
        self.ids[idx as usize]
    }
}

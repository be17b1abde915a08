//! Boundary energy: Σ over unordered neighbour pairs of J(τᵢ, τⱼ)·(1 − δ(σᵢ, σⱼ)).

use crate::cells::{kind, CellRead, Cells};
use crate::lattice::{BoundaryY, Grid, Neighborhood, SiteRead};

#[derive(Debug, Clone)]
pub struct Adhesion {
    /// J indexed by `[type][type]`, symmetric.
    j: [[f64; kind::COUNT]; kind::COUNT],
    neighborhood: Neighborhood,
    /// Storage offsets of the full stencil, for the grid this term was built for.
    offsets: Vec<isize>,
    /// Side of the full square (less its centre) the stencil is, if it is one (orders 2
    /// and 5): these take a vector path.
    square: Option<usize>,
    stride: usize,
    /// The one J of every pair that can occur (bubble–bubble, bubble–cavity, site–wall), when
    /// they are all equal: ΔH then only counts neighbours, with no type lookups.
    uniform: Option<f64>,
    /// J as integers, `[type · COUNT + type]`, each 0 where J is not one: the integer form's
    /// table for a contact matrix (which checks the pairs it needs are integers).
    integer_j: Box<[i32; kind::COUNT * kind::COUNT]>,
    /// Per storage row, how many of a site's stencil sites lie in the walls (empty when the
    /// lattice is periodic): with one cell type and the medium, ΔH of a copy into or out of
    /// the medium needs them, and they depend on the row alone.
    wall_rows: Vec<i32>,
}

impl Adhesion {
    /// The term for the study's two types, the cavity and the bubbles (and the wall).
    pub fn new(
        j: [[f64; kind::COUNT]; kind::COUNT],
        neighborhood: Neighborhood,
        grid: &Grid,
    ) -> Self {
        Self::with_types(j, &[kind::CAVITY, kind::BUBBLE], neighborhood, grid)
    }

    /// The term for a lattice whose cells are of the types `used` (the wall's is added):
    /// the `uniform` fast path applies when J is the same for every pair of them that can
    /// be unlike (all but medium–medium and wall–wall, each one cell).
    pub fn with_types(
        j: [[f64; kind::COUNT]; kind::COUNT],
        used: &[u8],
        neighborhood: Neighborhood,
        grid: &Grid,
    ) -> Self {
        // The unchecked loads of `delta_h_uniform` rely on this: the ghost/wall layers are at
        // least as deep as the stencil reaches.
        assert!(
            grid.pad() >= neighborhood.reach(),
            "grid padding shallower than the stencil"
        );
        let offsets = grid.storage_offsets(&neighborhood);
        let mut types: Vec<u8> = used.iter().copied().filter(|&k| k != kind::WALL).collect();
        types.push(kind::WALL);
        let mut pairs = types
            .iter()
            .flat_map(|&a| types.iter().map(move |&b| (a, b)));
        let can_be_unlike =
            |&(a, b): &(u8, u8)| !(a == b && (a == kind::MEDIUM || a == kind::WALL));
        let first = pairs
            .clone()
            .find(can_be_unlike)
            .map(|(a, b)| j[a as usize][b as usize]);
        let uniform = first
            .filter(|&j0| pairs.all(|p| !can_be_unlike(&p) || j[p.0 as usize][p.1 as usize] == j0));
        let square = match (neighborhood.len(), neighborhood.reach()) {
            (8, 1) => Some(3),
            (24, 2) => Some(5),
            _ => None,
        };
        let wall_rows = match grid.boundary_y() {
            BoundaryY::Periodic => Vec::new(),
            BoundaryY::Walls => {
                let (pad, height) = (grid.pad() as i64, grid.height() as i64);
                (0..height + 2 * pad)
                    .map(|row| {
                        let outside = |&&(_, dy): &&(i32, i32)| {
                            let r = row + dy as i64;
                            r < pad || r >= pad + height
                        };
                        neighborhood.offsets().iter().filter(outside).count() as i32
                    })
                    .collect()
            }
        };
        let mut integer_j = Box::new([0i32; kind::COUNT * kind::COUNT]);
        for (a, row) in j.iter().enumerate() {
            for (b, &v) in row.iter().enumerate() {
                integer_j[a * kind::COUNT + b] = super::integer::as_int(v).unwrap_or(0);
            }
        }
        Self {
            j,
            neighborhood,
            offsets,
            square,
            stride: grid.stride(),
            uniform,
            integer_j,
            wall_rows,
        }
    }

    /// How many sites of the stencil around a site on storage row `row` are wall.
    #[inline(always)]
    pub fn walls_on_row(&self, row: usize) -> i32 {
        match self.wall_rows.is_empty() {
            true => 0,
            false => self.wall_rows[row],
        }
    }

    /// [`Adhesion::walls_on_row`] of the site at storage index `site`.
    pub fn walls_near(&self, site: usize) -> i32 {
        self.walls_on_row(site / self.stride)
    }

    /// Whether any site's stencil can reach a wall.
    #[inline(always)]
    pub fn walled(&self) -> bool {
        !self.wall_rows.is_empty()
    }

    /// J(a, b) as an integer, if it is one.
    pub fn integer_j(&self, a: u8, b: u8) -> Option<i32> {
        super::integer::as_int(self.j(a, b))
    }

    /// The common J when all pair energies are equal.
    pub fn uniform_j(&self) -> Option<f64> {
        self.uniform
    }

    pub fn neighborhood(&self) -> &Neighborhood {
        &self.neighborhood
    }

    #[inline(always)]
    pub fn j(&self, a: u8, b: u8) -> f64 {
        self.j[a as usize][b as usize]
    }

    /// Change of boundary energy when the site at storage index `site` goes from `old` to
    /// `new`, over any storage view laid out like the grid this term was built for.
    #[inline(always)]
    pub fn delta_h_in<R: SiteRead + ?Sized, C: CellRead>(
        &self,
        ids: &R,
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        match self.uniform {
            Some(j) => self.delta_h_uniform(ids, site, old, new, j),
            None => self.delta_h_general(ids, cells, site, old, new),
        }
    }

    /// ΔH = J·(#neighbours of id `old` − #neighbours of id `new`) when every J is the same.
    #[inline(always)]
    fn delta_h_uniform<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
        j: f64,
    ) -> f64 {
        j * self.count_difference(ids, site, old, new) as f64
    }

    /// #neighbours of id `old` − #neighbours of id `new` over the stencil around the site at
    /// storage index `site` (which holds `old`).
    #[inline(always)]
    pub fn count_difference<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> i32 {
        match self.square {
            // SAFETY: `square` is the stencil's side.
            Some(5) => return unsafe { self.count_difference_square::<5, R>(ids, site, old, new) },
            Some(3) => return unsafe { self.count_difference_square::<3, R>(ids, site, old, new) },
            _ => {}
        }
        self.count_difference_stencil(ids, site, old, new)
    }

    /// (#neighbours of id `old`, #neighbours of id `new`) over the stencil around the site at
    /// storage index `site` (which holds `old` and is not counted): both counts, for ΔH when J
    /// depends on whether a side is the medium.
    #[inline(always)]
    pub fn count_each<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> (i32, i32) {
        #[cfg(target_arch = "x86_64")]
        match self.square {
            // SAFETY: `square` is the stencil's side (as in `count_difference`).
            Some(5) => {
                return unsafe {
                    unpack(tally_square5_sse2::<PACKED>(
                        ids.base_ptr(),
                        site,
                        self.stride,
                        old,
                        new,
                    ))
                }
            }
            Some(3) => {
                return unsafe {
                    unpack(tally_square3_sse2::<PACKED>(
                        ids.base_ptr(),
                        site,
                        self.stride,
                        old,
                        new,
                    ))
                }
            }
            _ => {}
        }
        let (mut n_old, mut n_new) = (0i32, 0i32);
        for &off in &self.offsets {
            let n = ids.read((site as isize + off) as usize);
            n_old += (n == old) as i32;
            n_new += (n == new) as i32;
        }
        (n_old, n_new)
    }

    /// Σ over the stencil around the site at storage index `site` (now `old`) of J(new, n)·[n ≠
    /// new] − J(old, n)·[n ≠ old], with `kinds` every id's type: the boundary ΔH of an integer
    /// contact matrix, exact when every J between the types present is an integer (the caller
    /// checks: [`Adhesion::integer_j`]). Summed as Σ (J(new, n) − J(old, n)) over every
    /// neighbour, less the neighbours of the same id.
    #[inline(always)]
    pub fn contact_delta<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        kinds: &[u8],
        site: usize,
        old: u32,
        new: u32,
    ) -> i64 {
        const MASK: usize = kind::COUNT - 1;
        let table = &*self.integer_j;
        let (k_old, k_new) = (
            kinds[old as usize] as usize & MASK,
            kinds[new as usize] as usize & MASK,
        );
        let row = |k: usize| -> &[i32; kind::COUNT] {
            table[k * kind::COUNT..][..kind::COUNT]
                .try_into()
                .expect("a row of the table")
        };
        let (j_old, j_new) = (row(k_old), row(k_new));
        let (mut sum, mut n_old, mut n_new) = (0i32, 0i32, 0i32);
        for &off in &self.offsets {
            let n = ids.read((site as isize + off) as usize);
            // The masks keep the index in the row (COUNT is a power of two), so no check.
            let k = kinds[n as usize] as usize & MASK;
            sum += j_new[k] - j_old[k];
            n_old += (n == old) as i32;
            n_new += (n == new) as i32;
        }
        (sum - n_new * j_new[k_new] + n_old * j_old[k_old]) as i64
    }

    /// The same by one load per stencil offset, for any stencil.
    #[inline(always)]
    fn count_difference_stencil<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> i32 {
        let (mut n_old, mut n_new) = (0i32, 0i32);
        for &off in &self.offsets {
            let n = ids.read((site as isize + off) as usize);
            n_old += (n == old) as i32;
            n_new += (n == new) as i32;
        }
        n_old - n_new
    }

    /// Side of the full square (less its centre) the stencil is, if it is one (3 or 5).
    pub fn square(&self) -> Option<usize> {
        self.square
    }

    /// [`Adhesion::count_difference`] for the square stencil of side `SIDE` (3 or 5) with no
    /// test of which stencil this is, for loops that chose their form once.
    ///
    /// # Safety
    /// [`Adhesion::square`] must be `Some(SIDE)`: the loads reach as far as the square does.
    #[inline(always)]
    pub unsafe fn count_difference_square<const SIDE: usize, R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> i32 {
        debug_assert_eq!(self.square, Some(SIDE));
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: orders 2 and 5 are the 3×3 and 5×5 squares less the centre, the padding
            // is at least as deep (asserted in `new`), and the storage has spare ids after its
            // last row for the fourth lane of the 3-wide rows, so every load is inside it.
            if SIDE == 5 {
                tally_square5_sse2::<DIFFERENCE>(ids.base_ptr(), site, self.stride, old, new) - 1
            } else {
                tally_square3_sse2::<DIFFERENCE>(ids.base_ptr(), site, self.stride, old, new) - 1
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        self.count_difference_stencil(ids, site, old, new)
    }

    /// [`Adhesion::count_difference`] for the 5×5 square by AVX2, for loops compiled for a
    /// level that has it: the same count.
    ///
    /// # Safety
    /// [`Adhesion::square`] must be `Some(5)` and the processor must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub unsafe fn count_difference_square5_avx2<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> i32 {
        debug_assert_eq!(self.square, Some(5));
        // SAFETY: the 5×5 square lies inside the padding (asserted in `new`); the three ids
        // read past a row's fifth are the next ids of the storage, and past the last row its
        // spare ids (STORAGE_SLACK ≥ 3, asserted below).
        tally_square5_avx2::<DIFFERENCE>(ids.base_ptr(), site, self.stride, old, new) - 1
    }

    /// [`Adhesion::count_each`] for the 5×5 square by AVX2: the same counts.
    ///
    /// # Safety
    /// As [`Adhesion::count_difference_square5_avx2`].
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub unsafe fn count_each_square5_avx2<R: SiteRead + ?Sized>(
        &self,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> (i32, i32) {
        debug_assert_eq!(self.square, Some(5));
        // SAFETY: as in `count_difference_square5_avx2`.
        unpack(tally_square5_avx2::<PACKED>(
            ids.base_ptr(),
            site,
            self.stride,
            old,
            new,
        ))
    }

    #[inline(always)]
    fn delta_h_general<R: SiteRead + ?Sized, C: CellRead>(
        &self,
        ids: &R,
        cells: &C,
        site: usize,
        old: u32,
        new: u32,
    ) -> f64 {
        let (k_old, k_new) = (cells.kind(old) as usize, cells.kind(new) as usize);
        let (j_old, j_new) = (&self.j[k_old], &self.j[k_new]);
        let mut dh = 0.0;
        for &off in &self.offsets {
            let n = ids.read((site as isize + off) as usize);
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
        match self.uniform {
            Some(j) => j * self.unlike_pairs(grid) as f64,
            None => self.total_by_types(grid, cells),
        }
    }

    /// The number of unlike neighbour pairs, site–wall pairs included: whole rows at a time
    /// (the measurements recompute H after every shear step, so this is not rare).
    fn unlike_pairs(&self, grid: &Grid) -> u64 {
        let raw = grid.raw();
        let width = grid.width();
        let mut unlike = 0u64;
        let half: Vec<(i32, i32)> = self.neighborhood.half_offsets().collect();
        for y in 0..grid.height() {
            let row = grid.index(0, y);
            let sites = &raw[row..row + width];
            for &(dx, dy) in &half {
                // The padding holds ghosts and wall layers at least as deep as the stencil.
                let start = (row as isize + grid.offset(dx, dy)) as usize;
                let across = &raw[start..start + width];
                unlike += sites.iter().zip(across).filter(|(a, b)| a != b).count() as u64;
            }
        }
        // Pairs reaching down into the bottom wall are not in any interior site's upper half
        // stencil: each of the `dy` lowest rows has `width` of them per offset.
        if grid.boundary_y() == crate::lattice::BoundaryY::Walls {
            for &(_, dy) in &half {
                unlike += (dy.max(0) as usize).min(grid.height()) as u64 * width as u64;
            }
        }
        unlike
    }

    /// The same with J by cell types, site by site.
    fn total_by_types(&self, grid: &Grid, cells: &Cells) -> f64 {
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

/// How a square kernel weighs a match of `new`: −1 (the tally is #`old` − #`new`) or 2¹⁶ (the
/// two counts packed in one sum, each below 2¹⁶: [`unpack`]).
const DIFFERENCE: bool = false;
const PACKED: bool = true;

/// (#`old` − 1, #`new`) from a [`PACKED`] tally (the centre, which holds `old`, taken off).
#[inline(always)]
fn unpack(tally: i32) -> (i32, i32) {
    ((tally & 0xffff) - 1, tally >> 16)
}

/// Matches of `old` plus the weighted matches of `new` (see [`PACKED`]) over the 5×5 square
/// centred on storage index `site`: each row in two overlapping 4-wide SSE2 compares (columns
/// 0–3 and 1–4). The centre counts as a match of `old`.
///
/// # Safety
/// All 25 sites must lie inside the storage starting at `base`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn tally_square5_sse2<const PACK: bool>(
    base: *const u32,
    site: usize,
    stride: usize,
    old: u32,
    new: u32,
) -> i32 {
    use std::arch::x86_64::*;
    let vo = _mm_set1_epi32(old as i32);
    let vn = _mm_set1_epi32(new as i32);
    // cmpeq gives −1 per match: a tally gains one per `old` and loses one per `new`, or
    // gains 2¹⁶ (the match shifted left by 16, subtracted).
    let add_new = |acc: __m128i, v: __m128i| match PACK {
        PACKED => _mm_sub_epi32(acc, _mm_slli_epi32::<16>(_mm_cmpeq_epi32(v, vn))),
        DIFFERENCE => _mm_add_epi32(acc, _mm_cmpeq_epi32(v, vn)),
    };
    // Columns 0..3 of each row in `acc`; columns 1..4 in `right`, of which only lane 3
    // (column 4) is kept: a second vector compare per row costs fewer instructions than the
    // scalar fifth site did, and frees the general registers the loop around it needs.
    let mut acc = _mm_setzero_si128();
    let mut right = _mm_setzero_si128();
    let first = base.add(site - 2 * stride - 2);
    for r in 0..5 {
        let row = first.add(r * stride);
        let v = _mm_loadu_si128(row as *const __m128i);
        acc = add_new(_mm_sub_epi32(acc, _mm_cmpeq_epi32(v, vo)), v);
        let w = _mm_loadu_si128(row.add(1) as *const __m128i);
        right = add_new(_mm_sub_epi32(right, _mm_cmpeq_epi32(w, vo)), w);
    }
    let tail = _mm_cvtsi128_si32(_mm_srli_si128::<12>(right));
    horizontal_sum(acc) + tail
}

const _: () = assert!(crate::lattice::STORAGE_SLACK >= 3);

/// [`tally_square5_sse2`] by one 8-wide AVX2 compare per row (columns 0–7, the last three
/// masked off at the end): half the loads and compares of the two 4-wide ones. Not marked
/// `#[target_feature]` (that would forbid `inline(always)`, and a call here costs more than
/// the kernel): its intrinsics inline into the loops compiled for x86-64-v3 and v4, the only
/// ones that reach it.
///
/// # Safety
/// The processor must have AVX2, and the 25 sites plus the three ids after each row's fifth
/// must lie inside the storage starting at `base`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn tally_square5_avx2<const PACK: bool>(
    base: *const u32,
    site: usize,
    stride: usize,
    old: u32,
    new: u32,
) -> i32 {
    use std::arch::x86_64::*;
    let vo = _mm256_set1_epi32(old as i32);
    let vn = _mm256_set1_epi32(new as i32);
    let mut acc = _mm256_setzero_si256();
    let first = base.add(site - 2 * stride - 2);
    for r in 0..5 {
        let v = _mm256_loadu_si256(first.add(r * stride) as *const __m256i);
        acc = _mm256_sub_epi32(acc, _mm256_cmpeq_epi32(v, vo));
        acc = match PACK {
            PACKED => _mm256_sub_epi32(acc, _mm256_slli_epi32::<16>(_mm256_cmpeq_epi32(v, vn))),
            DIFFERENCE => _mm256_add_epi32(acc, _mm256_cmpeq_epi32(v, vn)),
        };
    }
    let acc = _mm256_and_si256(acc, _mm256_setr_epi32(-1, -1, -1, -1, -1, 0, 0, 0));
    let half = _mm_add_epi32(
        _mm256_castsi256_si128(acc),
        _mm256_extracti128_si256::<1>(acc),
    );
    horizontal_sum(half)
}

/// The same over the 3×3 square: one 4-wide compare per row, the fourth lane masked off.
///
/// # Safety
/// The 3×3 square must lie inside the storage at `base`, with one more id readable after it.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn tally_square3_sse2<const PACK: bool>(
    base: *const u32,
    site: usize,
    stride: usize,
    old: u32,
    new: u32,
) -> i32 {
    use std::arch::x86_64::*;
    let vo = _mm_set1_epi32(old as i32);
    let vn = _mm_set1_epi32(new as i32);
    let keep = _mm_set_epi32(0, -1, -1, -1);
    let mut acc = _mm_setzero_si128();
    let first = base.add(site - stride - 1);
    for r in 0..3 {
        let v = _mm_loadu_si128(first.add(r * stride) as *const __m128i);
        let d = match PACK {
            PACKED => _mm_sub_epi32(
                _mm_setzero_si128(),
                _mm_add_epi32(
                    _mm_cmpeq_epi32(v, vo),
                    _mm_slli_epi32::<16>(_mm_cmpeq_epi32(v, vn)),
                ),
            ),
            DIFFERENCE => _mm_sub_epi32(_mm_cmpeq_epi32(v, vn), _mm_cmpeq_epi32(v, vo)),
        };
        acc = _mm_add_epi32(acc, _mm_and_si128(d, keep));
    }
    horizontal_sum(acc)
}

/// Sum of the four 32-bit lanes.
///
/// # Safety
/// Needs SSE2, which every x86_64 processor has.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn horizontal_sum(acc: std::arch::x86_64::__m128i) -> i32 {
    use std::arch::x86_64::*;
    let s2 = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, 0b01_00_11_10));
    let s1 = _mm_add_epi32(s2, _mm_shuffle_epi32(s2, 0b10_11_00_01));
    _mm_cvtsi128_si32(s1)
}

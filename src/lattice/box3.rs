//! The 3D lattice's shape: W × H × D sites, each axis periodic or walled, and a read-only view
//! of a 3D id field that measurements, pictures and outputs take.
//!
//! Site `(x, y, z)` has flat index `(z·H + y)·W + x`: x runs fastest, so a `[z, y, x]` numpy
//! array of shape (D, H, W) holds the same order (see `io::npy`).

/// The extent of a 3D lattice and what lies beyond each face pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Box3 {
    pub width: usize,
    pub height: usize,
    pub depth: usize,
    /// Whether x, y and z wrap round (else sites beyond the edge are walls: no neighbour).
    pub periodic: [bool; 3],
}

impl Box3 {
    /// Number of sites.
    pub fn sites(&self) -> usize {
        self.width * self.height * self.depth
    }

    /// Flat index of site `(x, y, z)`; callers pass coordinates inside the box.
    #[inline(always)]
    pub fn index(&self, x: usize, y: usize, z: usize) -> usize {
        debug_assert!(x < self.width && y < self.height && z < self.depth);
        (z * self.height + y) * self.width + x
    }

    /// Coordinates `(x, y, z)` of flat index `i`.
    #[inline(always)]
    pub fn coords(&self, i: usize) -> (usize, usize, usize) {
        let x = i % self.width;
        let yz = i / self.width;
        (x, yz % self.height, yz / self.height)
    }

    /// The site at offset `(dx, dy, dz)` from `(x, y, z)`, wrapped on periodic axes; `None`
    /// where the offset crosses a walled face. Offsets are at most one box length.
    #[inline(always)]
    pub fn offset(&self, x: usize, y: usize, z: usize, d: (i32, i32, i32)) -> Option<usize> {
        let x = wrap(x, d.0, self.width, self.periodic[0])?;
        let y = wrap(y, d.1, self.height, self.periodic[1])?;
        let z = wrap(z, d.2, self.depth, self.periodic[2])?;
        Some(self.index(x, y, z))
    }
}

#[inline(always)]
fn wrap(c: usize, d: i32, n: usize, periodic: bool) -> Option<usize> {
    let v = c as i64 + d as i64;
    let n = n as i64;
    if (0..n).contains(&v) {
        Some(v as usize)
    } else if periodic {
        Some(v.rem_euclid(n) as usize)
    } else {
        None
    }
}

/// A 3D id field borrowed with its box: what measurements of a 3D foam read.
#[derive(Debug, Clone, Copy)]
pub struct Labels3<'a> {
    pub shape: Box3,
    /// `shape.sites()` ids in [`Box3::index`] order.
    pub ids: &'a [u32],
}

impl<'a> Labels3<'a> {
    /// `None` when `ids` does not hold exactly one id per site.
    pub fn new(shape: Box3, ids: &'a [u32]) -> Option<Self> {
        (ids.len() == shape.sites()).then_some(Self { shape, ids })
    }

    #[inline(always)]
    pub fn at(&self, x: usize, y: usize, z: usize) -> u32 {
        self.ids[self.shape.index(x, y, z)]
    }
}

/// The six first-neighbour offsets (faces of a site's cube).
pub const FACE_OFFSETS: [(i32, i32, i32); 6] = [
    (1, 0, 0),
    (-1, 0, 0),
    (0, 1, 0),
    (0, -1, 0),
    (0, 0, 1),
    (0, 0, -1),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_coords_are_inverse() {
        let b = Box3 {
            width: 5,
            height: 3,
            depth: 4,
            periodic: [true, false, true],
        };
        for i in 0..b.sites() {
            let (x, y, z) = b.coords(i);
            assert_eq!(b.index(x, y, z), i);
        }
        assert_eq!(b.index(1, 2, 3), (3 * 3 + 2) * 5 + 1);
    }

    #[test]
    fn offsets_wrap_only_on_periodic_axes() {
        let b = Box3 {
            width: 5,
            height: 3,
            depth: 4,
            periodic: [true, false, true],
        };
        assert_eq!(b.offset(4, 0, 0, (1, 0, 0)), Some(b.index(0, 0, 0)));
        assert_eq!(b.offset(0, 0, 0, (0, -1, 0)), None);
        assert_eq!(b.offset(0, 2, 3, (0, 0, 1)), Some(b.index(0, 2, 0)));
        assert_eq!(b.offset(0, 0, 0, (-1, 1, -1)), Some(b.index(4, 1, 3)));
    }
}

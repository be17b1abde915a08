//! Neighbour stencils of the cubic lattice, grouped in shells of equal distance: order n is
//! every offset within the n-th distinct distance (6, 18, 26, 32, 56, … neighbours).

/// Largest 3D neighbour order supported (shells with dx²+dy²+dz² up to 9).
pub const MAX_ORDER_3D: usize = 7;

/// The offsets of the first `order` distance shells around a 3D site.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Neighborhood3 {
    order: usize,
    offsets: Vec<(i32, i32, i32)>,
    shell_sizes: Vec<usize>,
}

impl Neighborhood3 {
    /// Builds the stencil of the given order; `None` outside `1..=MAX_ORDER_3D`.
    pub fn new(order: usize) -> Option<Self> {
        if order == 0 || order > MAX_ORDER_3D {
            return None;
        }
        let r = 3i32;
        let cube = || {
            (-r..=r).flat_map(move |dz| {
                (-r..=r).flat_map(move |dy| (-r..=r).map(move |dx| (dx, dy, dz)))
            })
        };
        let d2 = |(dx, dy, dz): (i32, i32, i32)| dx * dx + dy * dy + dz * dz;
        let mut radii: Vec<i32> = cube().map(d2).filter(|&d| d > 0).collect();
        radii.sort_unstable();
        radii.dedup();
        radii.truncate(order);
        let mut offsets = Vec::new();
        let mut shell_sizes = Vec::new();
        for &r2 in &radii {
            let shell: Vec<_> = cube().filter(|&o| d2(o) == r2).collect();
            shell_sizes.push(shell.len());
            offsets.extend(shell);
        }
        Some(Self {
            order,
            offsets,
            shell_sizes,
        })
    }

    pub fn order(&self) -> usize {
        self.order
    }

    /// All offsets `(dx, dy, dz)`, innermost shell first.
    pub fn offsets(&self) -> &[(i32, i32, i32)] {
        &self.offsets
    }

    /// Number of sites in each shell, innermost first.
    pub fn shell_sizes(&self) -> &[usize] {
        &self.shell_sizes
    }

    pub fn len(&self) -> usize {
        self.offsets.len()
    }

    pub fn is_empty(&self) -> bool {
        self.offsets.is_empty()
    }

    /// Largest |dx|, |dy| or |dz| in the stencil.
    pub fn reach(&self) -> usize {
        self.offsets
            .iter()
            .map(|&(x, y, z)| x.unsigned_abs().max(y.unsigned_abs()).max(z.unsigned_abs()) as usize)
            .max()
            .unwrap_or(0)
    }

    /// One offset of each unordered pair `{o, -o}`, to count each neighbour pair once.
    pub fn half_offsets(&self) -> impl Iterator<Item = (i32, i32, i32)> + '_ {
        self.offsets
            .iter()
            .copied()
            .filter(|&(x, y, z)| z > 0 || (z == 0 && (y > 0 || (y == 0 && x > 0))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shells_have_the_cubic_lattice_counts() {
        // d² = 1, 2, 3, 4, 5, 6, 8: 6, 12, 8, 6, 24, 24, 12 sites (d² = 7 is no sum of 3 squares).
        let cumulative = [6, 18, 26, 32, 56, 80, 92];
        for (order, &n) in cumulative.iter().enumerate() {
            let s = Neighborhood3::new(order + 1).unwrap();
            assert_eq!(s.len(), n, "order {}", order + 1);
            assert_eq!(s.half_offsets().count() * 2, n);
            for &(x, y, z) in s.offsets() {
                assert!(s.offsets().contains(&(-x, -y, -z)), "stencil is symmetric");
                // The cube's 48 symmetries map the stencil onto itself: test axis swaps.
                assert!(s.offsets().contains(&(y, z, x)));
                assert!(s.offsets().contains(&(y, x, z)));
            }
        }
        assert!(Neighborhood3::new(0).is_none());
        assert!(Neighborhood3::new(MAX_ORDER_3D + 1).is_none());
        assert_eq!(Neighborhood3::new(5).unwrap().reach(), 2);
    }
}

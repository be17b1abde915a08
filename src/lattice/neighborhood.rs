//! Neighbour stencils of the square lattice, grouped in shells of equal distance.

/// Largest neighbour order supported (shells with dx²+dy² up to 17).
pub const MAX_ORDER: usize = 10;

/// The offsets of the first `order` distance shells around a site.
///
/// Order 1 is the 4 first neighbours, order 2 adds the 4 diagonals (Moore), order 5 reaches
/// dx²+dy² ≤ 8 (24 neighbours), the study's choice.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Neighborhood {
    order: usize,
    offsets: Vec<(i32, i32)>,
    shell_sizes: Vec<usize>,
}

impl Neighborhood {
    /// Builds the stencil of the given order; `None` outside `1..=MAX_ORDER`.
    pub fn new(order: usize) -> Option<Self> {
        if order == 0 || order > MAX_ORDER {
            return None;
        }
        let r = 5i32;
        let mut radii: Vec<i32> = Vec::new();
        for dy in -r..=r {
            for dx in -r..=r {
                let d2 = dx * dx + dy * dy;
                if d2 > 0 && !radii.contains(&d2) {
                    radii.push(d2);
                }
            }
        }
        radii.sort_unstable();
        radii.truncate(order);
        let mut offsets = Vec::new();
        let mut shell_sizes = Vec::new();
        for &d2 in &radii {
            let mut shell: Vec<(i32, i32)> = Vec::new();
            for dy in -r..=r {
                for dx in -r..=r {
                    if dx * dx + dy * dy == d2 {
                        shell.push((dx, dy));
                    }
                }
            }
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

    /// All offsets `(dx, dy)`, innermost shell first.
    pub fn offsets(&self) -> &[(i32, i32)] {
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

    /// Largest |dx| or |dy| in the stencil: how deep ghost and wall layers must be.
    pub fn reach(&self) -> usize {
        self.offsets
            .iter()
            .map(|&(dx, dy)| dx.unsigned_abs().max(dy.unsigned_abs()) as usize)
            .max()
            .unwrap_or(0)
    }

    /// One offset of each unordered pair `{o, -o}`: the half stencil used to count each
    /// neighbour pair once.
    pub fn half_offsets(&self) -> impl Iterator<Item = (i32, i32)> + '_ {
        self.offsets
            .iter()
            .copied()
            .filter(|&(dx, dy)| dy > 0 || (dy == 0 && dx > 0))
    }
}

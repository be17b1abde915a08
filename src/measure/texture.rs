//! The foam's texture and statistical elastic strain (Aubouy, Jiang, Glazier & Graner,
//! Granular Matter 5, 67, 2003): M = ⟨ℓ ⊗ ℓ⟩ over the links ℓ joining the centres of
//! neighbouring bubbles, and U = ½ (ln M − ln M₀) against a reference texture M₀ (the foam at
//! rest). Links are taken once per neighbouring pair, across periodic edges by the shortest
//! image; bubbles touching the cavity/medium are linked like any other, the cavity itself not.

use super::cells::{cell_stats, CellStats};
use super::topology::{topology, Topology};
use crate::cells::{kind, Cells};
use crate::lattice::{BoundaryY, Grid};

/// A symmetric 2 × 2 tensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sym2 {
    pub xx: f64,
    pub xy: f64,
    pub yy: f64,
}

impl Sym2 {
    pub const ZERO: Sym2 = Sym2 {
        xx: 0.0,
        xy: 0.0,
        yy: 0.0,
    };

    pub fn outer(v: (f64, f64)) -> Self {
        Self {
            xx: v.0 * v.0,
            xy: v.0 * v.1,
            yy: v.1 * v.1,
        }
    }

    pub fn trace(&self) -> f64 {
        self.xx + self.yy
    }

    pub fn scale(&self, s: f64) -> Self {
        Self {
            xx: self.xx * s,
            xy: self.xy * s,
            yy: self.yy * s,
        }
    }

    pub fn add(&self, o: &Self) -> Self {
        Self {
            xx: self.xx + o.xx,
            xy: self.xy + o.xy,
            yy: self.yy + o.yy,
        }
    }

    pub fn sub(&self, o: &Self) -> Self {
        self.add(&o.scale(-1.0))
    }

    /// Eigenvalues (larger first) and the angle of the first eigenvector from +x, radians.
    pub fn eigen(&self) -> (f64, f64, f64) {
        let mean = 0.5 * (self.xx + self.yy);
        let half = 0.5 * (self.xx - self.yy);
        let r = half.hypot(self.xy);
        (mean + r, mean - r, 0.5 * self.xy.atan2(half))
    }

    /// The matrix logarithm (of a positive definite tensor; `None` otherwise).
    pub fn ln(&self) -> Option<Self> {
        let (a, b, angle) = self.eigen();
        if b.is_nan() || b <= 0.0 {
            return None;
        }
        let (la, lb) = (a.ln(), b.ln());
        let (c, s) = (angle.cos(), angle.sin());
        Some(Self {
            xx: la * c * c + lb * s * s,
            xy: (la - lb) * c * s,
            yy: la * s * s + lb * c * c,
        })
    }

    /// (λ₁ − λ₂) / (λ₁ + λ₂): 0 for a tensor ∝ identity.
    pub fn anisotropy(&self) -> f64 {
        let (a, b, _) = self.eigen();
        (a - b) / (a + b)
    }
}

/// The texture of a lattice: M and the number of links it averages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Texture {
    pub m: Sym2,
    pub links: usize,
}

/// M = ⟨ℓ ⊗ ℓ⟩ over the links between neighbouring bubbles' centres (sites²); `None` without
/// a link.
pub fn texture(grid: &Grid, cells: &Cells) -> Option<Texture> {
    texture_of(
        grid,
        cells,
        &cell_stats(grid, cells),
        &topology(grid, cells),
    )
}

/// [`texture`] from the lattice's cell statistics and topology, already at hand.
pub fn texture_of(
    grid: &Grid,
    cells: &Cells,
    stats: &[CellStats],
    t: &Topology,
) -> Option<Texture> {
    let mut centre = vec![None; cells.len()];
    for s in stats {
        centre[s.id as usize] = Some((s.x, s.y));
    }
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let periodic_y = grid.boundary_y() == BoundaryY::Periodic;
    let shortest = |d: f64, l: f64| d - l * (d / l).round();
    let mut sum = Sym2::ZERO;
    let mut links = 0;
    for (a, nbs) in t.neighbours.iter().enumerate() {
        let Some(ca) = centre[a] else { continue };
        for &b in nbs.iter().filter(|&&b| b as usize > a) {
            if !kind::is_cell(cells.kind(b)) {
                continue;
            }
            let Some(cb) = centre[b as usize] else {
                continue;
            };
            let dx = shortest(cb.0 - ca.0, w);
            let dy = if periodic_y {
                shortest(cb.1 - ca.1, h)
            } else {
                cb.1 - ca.1
            };
            sum = sum.add(&Sym2::outer((dx, dy)));
            links += 1;
        }
    }
    (links > 0).then(|| Texture {
        m: sum.scale(1.0 / links as f64),
        links,
    })
}

/// The statistical elastic strain U = ½ (ln M − ln M₀); `None` unless both are positive
/// definite.
pub fn elastic_strain(m: &Sym2, m0: &Sym2) -> Option<Sym2> {
    Some(m.ln()?.sub(&m0.ln()?).scale(0.5))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_logarithm_inverts_the_exponential_of_a_symmetric_tensor() {
        // exp of diag(1, -0.5) rotated by 30°, built from its eigen decomposition.
        let (a, b, angle) = (1.0f64, -0.5f64, 30f64.to_radians());
        let (c, s) = (angle.cos(), angle.sin());
        let m = Sym2 {
            xx: a.exp() * c * c + b.exp() * s * s,
            xy: (a.exp() - b.exp()) * c * s,
            yy: a.exp() * s * s + b.exp() * c * c,
        };
        let l = m.ln().unwrap();
        assert!((l.xx - (a * c * c + b * s * s)).abs() < 1e-12);
        assert!((l.xy - (a - b) * c * s).abs() < 1e-12);
        assert!((l.yy - (a * s * s + b * c * c)).abs() < 1e-12);
        assert!(
            Sym2 {
                xx: 1.0,
                xy: 2.0,
                yy: 1.0
            }
            .ln()
            .is_none(),
            "not positive definite"
        );
    }
}

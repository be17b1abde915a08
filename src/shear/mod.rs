//! The shear protocol: rows slide horizontally, displacement interpolated linearly from the
//! bottom row (moving, full displacement height·tanθ) to the top row (fixed). Integer row
//! shifts are tracked exactly, so returning to an angle restores the lattice exactly.

use crate::lattice::{Grid, Grid3};

/// Integer shift of every row for shear strain `gamma` = tanθ.
pub fn row_shifts(height: usize, gamma: f64) -> Vec<i64> {
    let full = height as f64 * gamma;
    (0..height)
        .map(|y| {
            let frac = if height > 1 {
                (height - 1 - y) as f64 / (height - 1) as f64
            } else {
                1.0
            };
            (full * frac).round() as i64
        })
        .collect()
}

/// Current shear position of a lattice.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShearState {
    gamma: f64,
    shifts: Vec<i64>,
}

impl ShearState {
    pub fn new(height: usize) -> Self {
        Self {
            gamma: 0.0,
            shifts: vec![0; height],
        }
    }

    /// Shear strain tanθ of the current position.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    pub fn angle_deg(&self) -> f64 {
        self.gamma.atan().to_degrees()
    }

    pub fn shifts(&self) -> &[i64] {
        &self.shifts
    }

    /// Slides the rows of `grid` to shear strain `gamma`; returns the shift applied to each row.
    pub fn slide_to(&mut self, grid: &mut Grid, gamma: f64) -> Vec<i64> {
        let target = row_shifts(grid.height(), gamma);
        let w = grid.width() as i64;
        let mut applied = Vec::with_capacity(target.len());
        for (y, (&t, cur)) in target.iter().zip(self.shifts.iter_mut()).enumerate() {
            let d = t - *cur;
            if d != 0 {
                grid.row_mut(y).rotate_right(d.rem_euclid(w) as usize);
            }
            *cur = t;
            applied.push(d);
        }
        grid.refresh_ghosts();
        self.gamma = gamma;
        applied
    }
}

impl ShearState {
    /// The same on a 3D lattice: every xz plane at height y slides along x by row y's
    /// shift (each of its x rows rotated alike), so the planes z = const all shear as the 2D
    /// lattice does. Returns the shift applied to each height.
    pub fn slide_to3(&mut self, grid: &mut Grid3, gamma: f64) -> Vec<i64> {
        let target = row_shifts(grid.height(), gamma);
        let w = grid.width() as i64;
        let mut applied = Vec::with_capacity(target.len());
        for (y, (&t, cur)) in target.iter().zip(self.shifts.iter_mut()).enumerate() {
            let d = t - *cur;
            if d != 0 {
                for z in 0..grid.depth() {
                    grid.row_mut(y, z).rotate_right(d.rem_euclid(w) as usize);
                }
            }
            *cur = t;
            applied.push(d);
        }
        grid.refresh_ghosts();
        self.gamma = gamma;
        applied
    }
}

/// Start and end strain of the four sub-steps of a cycle: 0 → +θ → 0 → −θ → 0.
pub fn cycle_legs(max_angle_deg: f64) -> [(f64, f64); 4] {
    let g = max_angle_deg.to_radians().tan();
    [(0.0, g), (g, 0.0), (0.0, -g), (-g, 0.0)]
}

/// Strain after increment `k` of `n` along a leg from `a` to `b` (exactly `b` at `k = n`).
pub fn increment_strain(a: f64, b: f64, k: u64, n: u64) -> f64 {
    if k >= n {
        b
    } else {
        a + (b - a) * k as f64 / n as f64
    }
}

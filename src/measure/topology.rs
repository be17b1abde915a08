//! Foam topology and the classic statistics of 2D foams, as pure functions: who neighbours whom,
//! the side distribution (p(n), ⟨n⟩, μ₂), Lewis's law, the Aboav–Weaire law, von Neumann's law
//! from two measurements, and power-law growth exponents.
//!
//! Two bubbles are neighbours when some pair of first-neighbour (edge-sharing) sites holds one
//! site of each, across periodic edges too. A bubble touching a wall or the cavity/medium is on
//! the boundary: its side count is not a bubble's in the bulk, so the statistics leave it out.

use crate::cells::{kind, Cells};
use crate::fit::{linear_fit, LinearFit};
use crate::lattice::Grid;

/// Every bubble's neighbouring bubbles and whether it touches a wall or the cavity/medium.
#[derive(Debug, Clone, PartialEq)]
pub struct Topology {
    /// By cell id: the ids of the neighbouring bubbles, sorted (empty for non-bubbles).
    pub neighbours: Vec<Vec<u32>>,
    /// By cell id: touches a wall or a non-bubble cell.
    pub boundary: Vec<bool>,
    /// By cell id: the area in sites.
    pub area: Vec<u64>,
}

impl Topology {
    /// Every unordered pair `(a, b)`, `a < b`, of bubbles sharing a wall (first neighbours),
    /// sorted and unique: the neighbour lists read as pairs (they are sorted, and symmetric).
    pub fn contact_pairs(&self) -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        for (a, neighbours) in self.neighbours.iter().enumerate() {
            let a = a as u32;
            pairs.extend(neighbours.iter().filter(|&&b| b > a).map(|&b| (a, b)));
        }
        pairs
    }

    /// Ids of live bubbles away from walls and cavity: those the statistics use.
    pub fn bulk(&self) -> Vec<u32> {
        (0..self.neighbours.len())
            .filter(|&i| self.area[i] > 0 && !self.boundary[i] && !self.neighbours[i].is_empty())
            .map(|i| i as u32)
            .collect()
    }

    /// The number of sides (neighbouring bubbles) of `id`.
    pub fn sides(&self, id: u32) -> u32 {
        self.neighbours[id as usize].len() as u32
    }
}

/// The topology of the lattice.
pub fn topology(grid: &Grid, cells: &Cells) -> Topology {
    let n = cells.len();
    let wall = cells.wall_id();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut boundary = vec![false; n];
    let mut area = vec![0u64; n];
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let id = grid.get(x, y);
            if id == wall {
                continue;
            }
            area[id as usize] += 1;
            if !kind::is_cell(cells.kind(id)) {
                continue;
            }
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let nb = grid.neighbor(x, y, dx, dy);
                if nb == id {
                    continue;
                }
                if nb == wall || !kind::is_cell(cells.kind(nb)) {
                    boundary[id as usize] = true;
                } else if neighbours[id as usize].last() != Some(&nb) {
                    // Sites along a wall meet the same neighbour in a row: the repeat is
                    // dropped here rather than sorted away.
                    neighbours[id as usize].push(nb);
                }
            }
        }
    }
    for v in &mut neighbours {
        v.sort_unstable();
        v.dedup();
    }
    Topology {
        neighbours,
        boundary,
        area,
    }
}

/// The side distribution of a set of bubbles.
#[derive(Debug, Clone, PartialEq)]
pub struct SideStats {
    pub bubbles: usize,
    /// ⟨n⟩.
    pub mean: f64,
    /// μ₂ = ⟨(n − ⟨n⟩)²⟩.
    pub mu2: f64,
    /// (n, p(n)) for every n present, increasing.
    pub p: Vec<(u32, f64)>,
}

/// ⟨n⟩, μ₂ and p(n) of the side counts `sides`; `None` for none.
pub fn side_stats(sides: &[u32]) -> Option<SideStats> {
    if sides.is_empty() {
        return None;
    }
    let n = sides.len() as f64;
    let mean = sides.iter().map(|&s| f64::from(s)).sum::<f64>() / n;
    let mu2 = sides
        .iter()
        .map(|&s| (f64::from(s) - mean).powi(2))
        .sum::<f64>()
        / n;
    let mut p: Vec<(u32, f64)> = Vec::new();
    let mut sorted = sides.to_vec();
    sorted.sort_unstable();
    for s in sorted {
        match p.last_mut() {
            Some((k, c)) if *k == s => *c += 1.0,
            _ => p.push((s, 1.0)),
        }
    }
    for e in &mut p {
        e.1 /= n;
    }
    Some(SideStats {
        bubbles: sides.len(),
        mean,
        mu2,
        p,
    })
}

/// Lewis's law: for every n, (n, ⟨A⟩ₙ / ⟨A⟩, bubbles with n sides), over pairs (area, sides).
pub fn lewis(bubbles: &[(f64, u32)]) -> Vec<(u32, f64, usize)> {
    if bubbles.is_empty() {
        return Vec::new();
    }
    let mean = bubbles.iter().map(|b| b.0).sum::<f64>() / bubbles.len() as f64;
    let mut ns: Vec<u32> = bubbles.iter().map(|b| b.1).collect();
    ns.sort_unstable();
    ns.dedup();
    ns.into_iter()
        .map(|n| {
            let of: Vec<f64> = bubbles.iter().filter(|b| b.1 == n).map(|b| b.0).collect();
            let a = of.iter().sum::<f64>() / of.len() as f64;
            (n, a / mean, of.len())
        })
        .collect()
}

/// The Aboav–Weaire law over the bulk bubbles: (n, n·m(n), bubbles) with m(n) the mean side
/// count of the neighbours of n-sided bubbles (all their neighbours), and the line
/// n·m(n) = slope·n + intercept fitted over the n present (Aboav–Weaire: slope 6 − a,
/// intercept 6a + μ₂). The fit is `None` with fewer than three distinct n.
pub fn aboav_weaire(t: &Topology) -> (Vec<(u32, f64, usize)>, Option<LinearFit>) {
    let bulk = t.bulk();
    let mut ns: Vec<u32> = bulk.iter().map(|&i| t.sides(i)).collect();
    ns.sort_unstable();
    ns.dedup();
    let points: Vec<(u32, f64, usize)> = ns
        .into_iter()
        .map(|n| {
            let of: Vec<u32> = bulk.iter().copied().filter(|&i| t.sides(i) == n).collect();
            let m = of
                .iter()
                .map(|&i| {
                    let nb = &t.neighbours[i as usize];
                    nb.iter().map(|&j| f64::from(t.sides(j))).sum::<f64>() / nb.len() as f64
                })
                .sum::<f64>()
                / of.len() as f64;
            (n, f64::from(n) * m, of.len())
        })
        .collect();
    let x: Vec<f64> = points.iter().map(|p| f64::from(p.0)).collect();
    let y: Vec<f64> = points.iter().map(|p| p.1).collect();
    (points, linear_fit(&x, &y))
}

/// von Neumann's law, dA/dt = k (n − n₀), fitted by least squares over bubbles followed from
/// one measurement to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VonNeumann {
    pub k: f64,
    pub k_stderr: f64,
    pub n0: f64,
    /// From the fit's covariance (delta method).
    pub n0_stderr: f64,
    /// Bubbles used.
    pub bubbles: usize,
    /// Bubbles left out: vanished before the second measurement, or smaller than `min_area`.
    pub excluded: usize,
}

/// The points (n, dA/dt) of von Neumann's law from `before` (id, area, sides, in the bulk) and
/// the areas `after` (by id; 0 = vanished) a time `dt` later, and how many bubbles were left
/// out: those that vanish, or whose area is below `min_area` at either time (their rate is
/// set by the lattice, not by their sides).
pub fn von_neumann_points(
    before: &[(u32, f64, u32)],
    after: &dyn Fn(u32) -> f64,
    dt: f64,
    min_area: f64,
) -> (Vec<(f64, f64)>, usize) {
    let mut points = Vec::new();
    let mut excluded = 0;
    for &(id, a0, n) in before {
        let a1 = after(id);
        if a1 <= 0.0 || a0 < min_area || a1 < min_area {
            excluded += 1;
            continue;
        }
        points.push((f64::from(n), (a1 - a0) / dt));
    }
    (points, excluded)
}

/// Fits dA/dt = k (n − n₀) to `points` (n, dA/dt); `excluded` is carried into the result.
/// `None` without two distinct side counts among three points.
pub fn von_neumann_fit(points: &[(f64, f64)], excluded: usize) -> Option<VonNeumann> {
    let (x, y): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
    let f = linear_fit(&x, &y)?;
    if f.slope == 0.0 {
        return None;
    }
    // n₀ = −b/k; var from var(k), var(b) and cov(k, b) = −x̄·var(k).
    let (k, b) = (f.slope, f.intercept);
    let mx = x.iter().sum::<f64>() / x.len() as f64;
    let (vk, vb) = (f.slope_stderr.powi(2), f.intercept_stderr.powi(2));
    let cov = -mx * vk;
    let (dk, db) = (b / (k * k), -1.0 / k);
    let var = dk * dk * vk + db * db * vb + 2.0 * dk * db * cov;
    Some(VonNeumann {
        k,
        k_stderr: f.slope_stderr,
        n0: -b / k,
        n0_stderr: var.max(0.0).sqrt(),
        bubbles: x.len(),
        excluded,
    })
}

/// Von Neumann's law between two measurements: [`von_neumann_points`] then
/// [`von_neumann_fit`].
pub fn von_neumann(
    before: &[(u32, f64, u32)],
    after: &dyn Fn(u32) -> f64,
    dt: f64,
    min_area: f64,
) -> Option<VonNeumann> {
    let (points, excluded) = von_neumann_points(before, after, dt, min_area);
    von_neumann_fit(&points, excluded)
}

/// The exponent α of y ∝ t^α with its standard error, fitted as a line in log–log over the
/// points with t > 0 and y > 0.
pub fn power_law(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let (x, y): (Vec<f64>, Vec<f64>) = points
        .iter()
        .filter(|p| p.0 > 0.0 && p.1 > 0.0)
        .map(|p| (p.0.ln(), p.1.ln()))
        .unzip();
    linear_fit(&x, &y).map(|f| (f.slope, f.slope_stderr))
}

/// A growth law y = c·t^α fitted over the late window.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Growth {
    pub alpha: f64,
    pub alpha_stderr: f64,
    pub prefactor: f64,
    /// The window: t from the geometric middle of the positive times to the last.
    pub from: f64,
    pub to: f64,
}

/// The power law of (t, y) over its late window (t ≥ √(t_first·t_last) over the points with
/// t, y > 0); `None` with fewer than three points there.
pub fn late_growth(points: &[(f64, f64)]) -> Option<Growth> {
    let positive: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0 > 0.0 && p.1 > 0.0)
        .collect();
    let (first, last) = (positive.first()?.0, positive.last()?.0);
    let from = (first * last).sqrt();
    let late: Vec<(f64, f64)> = positive.into_iter().filter(|p| p.0 >= from).collect();
    if late.len() < 3 {
        return None;
    }
    let (alpha, alpha_stderr) = power_law(&late)?;
    let (x, y): (Vec<f64>, Vec<f64>) = late.iter().map(|p| (p.0.ln(), p.1.ln())).unzip();
    let fit = linear_fit(&x, &y)?;
    Some(Growth {
        alpha,
        alpha_stderr,
        prefactor: fit.intercept.exp(),
        from: late[0].0,
        to: late[late.len() - 1].0,
    })
}

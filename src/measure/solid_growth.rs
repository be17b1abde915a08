//! The growth law of a 3D foam (docs/3d.md, "The growth law"): each bubble's rate of change
//! between two snapshots against its faces F (Glazier 1993: dV^{2/3}/dt = k·(F − F₀)) and
//! against its mean width and triple-line length (MacPherson & Srolovitz 2007, below), the
//! growth exponent of ⟨V⟩, and the two lattice estimates that form needs.
//!
//! MacPherson & Srolovitz write dV/dt = −2πMγ·(L − 𝓜/6), 𝓜 the total length of the bubble's
//! triple lines. With L the usual mean width (a ball's diameter 2R, b below) and the walls
//! meeting at 120° on the triple lines, Steiner's formula gives the faces' integrated mean
//! curvature ∫H dA = 2π·b − 𝓜·π/6, hence dV/dt = −Mγ∫(κ₁+κ₂) dA = −4πMγ·(b − 𝓜/12): their L
//! is 2b (their form with v = Mγ(κ₁+κ₂)). The check: a Kelvin cell with flat faces (edge a:
//! b = 3a, 𝓜 = 36a) neither grows nor shrinks. Here the fit is on b − 𝓜/12.
//!
//! - **mean width L**: the cell's caliper width averaged over [`DIRECTIONS`] directions spread
//!   evenly over the sphere (a Fibonacci lattice); the width along u is the extent of the
//!   union of the cell's unit cubes, max u·r − min u·r + |u_x| + |u_y| + |u_z| over its sites
//!   (nearest images of its first site, as [`super::solid`] has them). For a convex body that is
//!   its mean width; a k³ cube gives 3k/2 to the quadrature's error (under 0.2 %), a ball 2R.
//! - **triple lines 𝓜**: the edges of the lattice's unit cubes around which the four sites
//!   belong to three or more distinct cells, counted for each of those cells, divided by 3/2:
//!   a straight line of direction u crosses |u_x| + |u_y| + |u_z| lattice edges per unit
//!   length, 3/2 on average over directions, so the division is right for lines of random
//!   direction (and 3/2 too long for lines along an axis). Edges against a wall are not
//!   counted.

use super::solid::SolidCell;
use crate::fit::{linear_fit, LinearFit};
use crate::lattice::Labels3;

/// Directions the mean width averages over.
pub const DIRECTIONS: usize = 256;

/// One bubble's change between two snapshots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BubbleRate {
    pub id: u32,
    /// At the first snapshot.
    pub faces: u32,
    pub volume: f64,
    /// (V₂^{2/3} − V₁^{2/3}) / Δt.
    pub rate: f64,
    /// (V₂ − V₁) / Δt.
    pub dvdt: f64,
}

/// The rates of every bubble alive in both snapshots (`before`, `after`: rows of the cells
/// tables, `dt` the time between them, in MCS). A bubble that vanishes by the second snapshot
/// is left out: its rate is not a rate over Δt.
pub fn growth_rates(
    before: &[SolidCell],
    after: &[SolidCell],
    is_bubble: &[bool],
    dt: f64,
) -> Vec<BubbleRate> {
    let bubble = |id: u32| is_bubble.get(id as usize).copied().unwrap_or(false);
    let mut later: Vec<Option<u64>> = Vec::new();
    for c in after {
        if later.len() <= c.id as usize {
            later.resize(c.id as usize + 1, None);
        }
        later[c.id as usize] = Some(c.volume);
    }
    before
        .iter()
        .filter(|c| bubble(c.id) && c.volume > 0)
        .filter_map(|c| {
            let v2 = later.get(c.id as usize).copied().flatten()? as f64;
            if v2 <= 0.0 {
                return None;
            }
            let v1 = c.volume as f64;
            Some(BubbleRate {
                id: c.id,
                faces: c.faces,
                volume: v1,
                rate: (v2.powf(2.0 / 3.0) - v1.powf(2.0 / 3.0)) / dt,
                dvdt: (v2 - v1) / dt,
            })
        })
        .collect()
}

/// Glazier's law fitted: dV^{2/3}/dt = k·(F − F₀), a least-squares line in F.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GlazierFit {
    pub k: f64,
    pub k_stderr: f64,
    /// The faces of a bubble that neither grows nor shrinks: −intercept / k.
    pub f0: f64,
    /// From the line's covariance (the delta method).
    pub f0_stderr: f64,
    pub n: usize,
    pub r2: f64,
}

/// The line through the rates against F; `None` with fewer than 3 bubbles, one F only or
/// k = 0.
pub fn glazier_fit(rates: &[BubbleRate]) -> Option<GlazierFit> {
    let f: Vec<f64> = rates.iter().map(|r| r.faces as f64).collect();
    let y: Vec<f64> = rates.iter().map(|r| r.rate).collect();
    let line = linear_fit(&f, &y)?;
    if line.slope == 0.0 {
        return None;
    }
    let mean_f = f.iter().sum::<f64>() / f.len() as f64;
    let f0 = -line.intercept / line.slope;
    Some(GlazierFit {
        k: line.slope,
        k_stderr: line.slope_stderr,
        f0,
        f0_stderr: crossing_stderr(&line, mean_f),
        n: line.n,
        r2: line.r2,
    })
}

/// The standard error of x₀ = −a/b for a line a + b·x fitted to points of mean x `mean_x`:
/// var(x₀) = (var a + 2x₀ cov(a, b) + x₀² var b) / b², cov(a, b) = −mean_x·var b.
fn crossing_stderr(line: &LinearFit, mean_x: f64) -> f64 {
    let x0 = -line.intercept / line.slope;
    let var_b = line.slope_stderr.powi(2);
    let var_a = line.intercept_stderr.powi(2);
    let cov = -mean_x * var_b;
    ((var_a + 2.0 * x0 * cov + x0 * x0 * var_b).max(0.0)).sqrt() / line.slope.abs()
}

/// The mean rate of the bubbles with each F: `(F, mean, standard error, bubbles)`, F ascending,
/// for F with at least one bubble (the SE NaN with one).
pub fn rate_by_faces(rates: &[BubbleRate]) -> Vec<(u32, f64, f64, usize)> {
    let max = rates.iter().map(|r| r.faces).max().unwrap_or(0) as usize;
    let mut by: Vec<Vec<f64>> = vec![Vec::new(); max + 1];
    for r in rates {
        by[r.faces as usize].push(r.rate);
    }
    by.iter()
        .enumerate()
        .filter(|(_, v)| !v.is_empty())
        .map(|(f, v)| {
            let n = v.len() as f64;
            let m = v.iter().sum::<f64>() / n;
            let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
            (f as u32, m, (var / n).sqrt(), v.len())
        })
        .collect()
}

/// Each cell's lattice mean width and triple-line length (module doc), by id (0 for an id
/// with no site).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CellGeometry {
    pub mean_width: f64,
    pub triple_lines: f64,
}

/// Unit vectors of a Fibonacci lattice on the sphere.
fn directions() -> Vec<[f64; 3]> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..DIRECTIONS)
        .map(|i| {
            let z = 1.0 - (2.0 * i as f64 + 1.0) / DIRECTIONS as f64;
            let r = (1.0 - z * z).sqrt();
            let t = golden * i as f64;
            [r * t.cos(), r * t.sin(), z]
        })
        .collect()
}

/// The mean width and triple-line length of every cell of `labels`.
pub fn cell_geometry(labels: Labels3) -> Vec<CellGeometry> {
    let b = labels.shape;
    let n = labels.ids.iter().max().map_or(0, |&m| m as usize + 1);
    let dirs = directions();
    let l = [b.width as i64, b.height as i64, b.depth as i64];
    let mut reference: Vec<Option<[i64; 3]>> = vec![None; n];
    // Per cell and direction: (min, max) of u·r.
    let mut extent = vec![(f64::INFINITY, f64::NEG_INFINITY); n * DIRECTIONS];
    let mut lines = vec![0u64; n];
    let image = |c: i64, r: i64, l: i64, periodic: bool| {
        let d = c - r;
        if !periodic {
            return d;
        }
        let m = d.rem_euclid(l);
        if 2 * m >= l {
            m - l
        } else {
            m
        }
    };
    for (i, &id) in labels.ids.iter().enumerate() {
        let (x, y, z) = b.coords(i);
        let c = id as usize;
        let p = [x as i64, y as i64, z as i64];
        // Only sites on the cell's boundary can set its extent.
        let inner = crate::lattice::FACE_OFFSETS
            .iter()
            .all(|&d| b.offset(x, y, z, d).is_some_and(|j| labels.ids[j] == id));
        let r = *reference[c].get_or_insert(p);
        if !inner {
            let d = [0, 1, 2].map(|a| image(p[a], r[a], l[a], b.periodic[a]) as f64);
            for (k, u) in dirs.iter().enumerate() {
                let s = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
                let e = &mut extent[c * DIRECTIONS + k];
                e.0 = e.0.min(s);
                e.1 = e.1.max(s);
            }
        }
        // The three cube edges through the corner (x+½, y+½, z+½), one along each axis: the
        // four sites round the edge along x are (x, y, z), (x, y+1, z), (x, y, z+1),
        // (x, y+1, z+1).
        for axis in 0..3 {
            let (u, v) = match axis {
                0 => ((0, 1, 0), (0, 0, 1)),
                1 => ((1, 0, 0), (0, 0, 1)),
                _ => ((1, 0, 0), (0, 1, 0)),
            };
            let uv = (u.0 + v.0, u.1 + v.1, u.2 + v.2);
            let (Some(a), Some(bb), Some(cc)) = (
                b.offset(x, y, z, u),
                b.offset(x, y, z, v),
                b.offset(x, y, z, uv),
            ) else {
                continue;
            };
            let mut four = [id, labels.ids[a], labels.ids[bb], labels.ids[cc]];
            four.sort_unstable();
            let distinct = 1 + four.windows(2).filter(|w| w[0] != w[1]).count();
            if distinct >= 3 {
                for (k, &o) in four.iter().enumerate() {
                    if k == 0 || four[k - 1] != o {
                        lines[o as usize] += 1;
                    }
                }
            }
        }
    }
    let cube: Vec<f64> = dirs
        .iter()
        .map(|u| u[0].abs() + u[1].abs() + u[2].abs())
        .collect();
    (0..n)
        .map(|c| {
            if reference[c].is_none() {
                return CellGeometry::default();
            }
            let w: f64 = (0..DIRECTIONS)
                .map(|k| {
                    let e = extent[c * DIRECTIONS + k];
                    e.1 - e.0 + cube[k]
                })
                .sum::<f64>()
                / DIRECTIONS as f64;
            CellGeometry {
                mean_width: w,
                triple_lines: lines[c] as f64 / 1.5,
            }
        })
        .collect()
}

/// MacPherson–Srolovitz fitted: dV/dt = a + slope·(b − 𝓜/12), b the mean width; the law has
/// a = 0 and slope = −4πMγ < 0.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MacPhersonSrolovitzFit {
    pub slope: f64,
    pub slope_stderr: f64,
    pub intercept: f64,
    pub intercept_stderr: f64,
    pub n: usize,
    pub r2: f64,
}

/// The line through dV/dt against b − 𝓜/12 (`geometry` by id, at the first snapshot).
pub fn macpherson_srolovitz_fit(
    rates: &[BubbleRate],
    geometry: &[CellGeometry],
) -> Option<MacPhersonSrolovitzFit> {
    let (x, y): (Vec<f64>, Vec<f64>) = rates
        .iter()
        .filter_map(|r| {
            let g = geometry.get(r.id as usize)?;
            Some((g.mean_width - g.triple_lines / 12.0, r.dvdt))
        })
        .unzip();
    let line = linear_fit(&x, &y)?;
    Some(MacPhersonSrolovitzFit {
        slope: line.slope,
        slope_stderr: line.slope_stderr,
        intercept: line.intercept,
        intercept_stderr: line.intercept_stderr,
        n: line.n,
        r2: line.r2,
    })
}

/// The growth exponent α of ⟨V⟩ ∝ t^α: a line in log ⟨V⟩ against log t over the points with
/// t > 0 and ⟨V⟩ > 0 (the slope is α, with its SE). Scale-invariant coarsening in 3D has
/// ⟨R⟩ ∝ t^{1/2}, so α = 3/2.
pub fn growth_exponent(t: &[f64], mean_volume: &[f64]) -> Option<LinearFit> {
    let (x, y): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(mean_volume)
        .filter(|(t, v)| **t > 0.0 && **v > 0.0 && t.is_finite() && v.is_finite())
        .map(|(t, v)| (t.ln(), v.ln()))
        .unzip();
    linear_fit(&x, &y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Box3;

    fn cell(id: u32, volume: u64, faces: u32) -> SolidCell {
        SolidCell {
            id,
            kind: 1,
            volume,
            surface: 0,
            faces,
            x: 0.0,
            y: 0.0,
            z: 0.0,
        }
    }

    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn rates_pair_bubbles_by_id_and_skip_the_vanished_and_the_medium() {
        let before = [
            cell(0, 500, 3),
            cell(1, 64, 10),
            cell(2, 27, 8),
            cell(3, 8, 4),
        ];
        let after = [cell(0, 500, 3), cell(1, 125, 12), cell(2, 8, 6)];
        let r = growth_rates(&before, &after, &[false, true, true, true], 10.0);
        assert_eq!(r.len(), 2);
        assert_eq!((r[0].id, r[0].faces), (1, 10));
        assert!((r[0].rate - (25.0 - 16.0) / 10.0).abs() < 1e-12);
        assert!((r[1].rate - (4.0 - 9.0) / 10.0).abs() < 1e-12);
        assert_eq!(r[1].dvdt, -1.9);
    }

    #[test]
    fn glazier_fit_recovers_k_and_f0() {
        // Exact: rate = 0.8·(F − 13.5).
        let exact: Vec<BubbleRate> = (5..25)
            .map(|f| BubbleRate {
                id: f,
                faces: f,
                volume: 100.0,
                rate: 0.8 * (f as f64 - 13.5),
                dvdt: 0.0,
            })
            .collect();
        let g = glazier_fit(&exact).unwrap();
        assert!((g.k - 0.8).abs() < 1e-12 && (g.f0 - 13.5).abs() < 1e-10);
        // Noisy, 400 trials of 200 bubbles: F₀'s and k's errors within 2 SE about 95 % of
        // the time (a binomial SE of 1.1 %, so 90–99 % allowed).
        let mut st = 11u64;
        let (mut within_k, mut within_f0) = (0, 0);
        for _ in 0..400 {
            let rates: Vec<BubbleRate> = (0..200)
                .map(|i| {
                    let f = 6 + (lcg(&mut st) * 16.0) as u32;
                    // Gaussian by Box–Muller, σ = 3.
                    let (u1, u2) = (lcg(&mut st).max(1e-300), lcg(&mut st));
                    let noise = 3.0 * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                    BubbleRate {
                        id: i,
                        faces: f,
                        volume: 100.0,
                        rate: 0.8 * (f as f64 - 13.5) + noise,
                        dvdt: 0.0,
                    }
                })
                .collect();
            let g = glazier_fit(&rates).unwrap();
            within_k += ((g.k - 0.8).abs() < 2.0 * g.k_stderr) as usize;
            within_f0 += ((g.f0 - 13.5).abs() < 2.0 * g.f0_stderr) as usize;
        }
        assert!((360..=396).contains(&within_k), "{within_k}");
        assert!((360..=396).contains(&within_f0), "{within_f0}");
    }

    #[test]
    fn rate_by_faces_averages_each_f() {
        let r = |faces, rate| BubbleRate {
            id: 0,
            faces,
            volume: 1.0,
            rate,
            dvdt: 0.0,
        };
        let rows = rate_by_faces(&[r(10, 1.0), r(10, 3.0), r(12, 5.0)]);
        assert_eq!(rows.len(), 2);
        assert_eq!((rows[0].0, rows[0].1, rows[0].3), (10, 2.0, 2));
        assert!((rows[0].2 - 1.0).abs() < 1e-12);
        assert_eq!((rows[1].0, rows[1].1, rows[1].3), (12, 5.0, 1));
    }

    #[test]
    fn the_growth_exponent_of_a_power_law() {
        let t: Vec<f64> = (1..50).map(|i| 100.0 * i as f64).collect();
        let v: Vec<f64> = t.iter().map(|t| 3.0 * t.powf(1.5)).collect();
        let fit = growth_exponent(&t, &v).unwrap();
        assert!((fit.slope - 1.5).abs() < 1e-12 && fit.slope_stderr < 1e-10);
        assert!((fit.intercept - 3f64.ln()).abs() < 1e-10);
    }

    #[test]
    fn a_cubes_mean_width_is_three_halves_its_side_and_a_balls_its_diameter() {
        let shape = Box3 {
            width: 30,
            height: 30,
            depth: 30,
            periodic: [true; 3],
        };
        let mut ids = vec![0u32; shape.sites()];
        // A 6³ cube across the periodic corner, and a ball of radius 7 about (18.5, 18.5, 18.5).
        for (i, id) in ids.iter_mut().enumerate() {
            let (x, y, z) = shape.coords(i);
            if [x, y, z].iter().all(|&c| !(3..27).contains(&c)) {
                *id = 1;
            }
            let d2: f64 = [x, y, z].iter().map(|&c| (c as f64 - 18.5).powi(2)).sum();
            if d2 <= 49.0 {
                *id = 2;
            }
        }
        let g = cell_geometry(Labels3::new(shape, &ids).unwrap());
        assert!((g[1].mean_width / 9.0 - 1.0).abs() < 0.002, "{:?}", g[1]);
        // The union of the ball's unit cubes reaches about half a cube-width past radius 7.
        assert!(
            (g[2].mean_width / (14.0 + 1.5) - 1.0).abs() < 0.03,
            "{:?}",
            g[2]
        );
        // The cube meets only the medium: no triple line.
        assert_eq!(g[1].triple_lines, 0.0);
    }

    #[test]
    fn triple_lines_of_a_simple_cubic_packing_are_its_cubes_edges() {
        // 3³ cubes of side 4, periodic: every cube edge is a line where four cells meet, 12
        // edges of 4 unit lengths each per cell, 48 lattice edges, 32 after the 3/2.
        let shape = Box3 {
            width: 12,
            height: 12,
            depth: 12,
            periodic: [true; 3],
        };
        let ids: Vec<u32> = (0..shape.sites())
            .map(|i| {
                let (x, y, z) = shape.coords(i);
                (((z / 4) * 3 + y / 4) * 3 + x / 4) as u32
            })
            .collect();
        let g = cell_geometry(Labels3::new(shape, &ids).unwrap());
        for c in &g {
            assert_eq!(c.triple_lines, 48.0 / 1.5);
            assert!((c.mean_width / 6.0 - 1.0).abs() < 0.002, "{c:?}");
        }
    }

    #[test]
    fn the_macpherson_srolovitz_fit_is_a_line_in_b_minus_m_over_12() {
        let geometry: Vec<CellGeometry> = (0..30)
            .map(|i| CellGeometry {
                mean_width: 10.0 + i as f64 * 0.3,
                triple_lines: 50.0 + (i % 7) as f64 * 4.0,
            })
            .collect();
        let rates: Vec<BubbleRate> = (0..30)
            .map(|i| {
                let g = geometry[i];
                BubbleRate {
                    id: i as u32,
                    faces: 10,
                    volume: 100.0,
                    rate: 0.0,
                    dvdt: -2.0 * (g.mean_width - g.triple_lines / 12.0),
                }
            })
            .collect();
        let fit = macpherson_srolovitz_fit(&rates, &geometry).unwrap();
        assert!((fit.slope + 2.0).abs() < 1e-10 && fit.intercept.abs() < 1e-9);
    }
}

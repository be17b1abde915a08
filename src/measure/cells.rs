//! Per-cell statistics at a snapshot, and the foam's health.

use super::connectivity::pieces;
use super::shape::MomentAccumulator;
use crate::cells::Cells;
use crate::lattice::{BoundaryY, Grid};

/// One row of `cells_<mcs>.csv`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CellStats {
    pub id: u32,
    #[serde(rename = "type")]
    pub kind: u8,
    pub area: u64,
    /// Unlike first-neighbour pairs with a site of this cell, inside the lattice.
    pub perimeter: u64,
    /// Distinct cells among the first neighbours of this cell's sites, walls not counted.
    pub sides: u32,
    pub x: f64,
    pub y: f64,
}

/// The periodic image of a whole-site offset `d` (|d| < `l`) nearest to 0: in [−l/2, l/2),
/// what d − l·⌊d/l + ½⌋ gives (exactly, as |d| < l keeps d/l at least 1/(2l) from ±½).
fn wrap(d: i64, l: i64) -> i64 {
    if 2 * d >= l {
        d - l
    } else if 2 * d < -l {
        d + l
    } else {
        d
    }
}

/// Statistics of every cell that has at least one site, by id.
pub fn cell_stats(grid: &Grid, cells: &Cells) -> Vec<CellStats> {
    let (w, h) = (grid.width(), grid.height());
    let n = cells.len();
    let wall = cells.wall_id();
    let periodic_y = grid.boundary_y() == BoundaryY::Periodic;
    let mut acc = vec![MomentAccumulator::default(); n];
    let mut reference: Vec<Option<(i64, i64)>> = vec![None; n];
    let mut perimeter = vec![0u64; n];
    let mut contacts: Vec<Vec<u32>> = vec![Vec::new(); n];
    for y in 0..h {
        for x in 0..w {
            let id = grid.get(x, y);
            let c = id as usize;
            let (xi, yi) = (x as i64, y as i64);
            let r = *reference[c].get_or_insert((xi, yi));
            let dy = if periodic_y {
                wrap(yi - r.1, h as i64)
            } else {
                yi - r.1
            };
            acc[c].add(wrap(xi - r.0, w as i64) as f64, dy as f64);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let nb = grid.neighbor(x, y, dx, dy);
                if nb != id && nb != wall {
                    perimeter[c] += 1;
                    // A repeat of the last contact is dropped now rather than sorted away.
                    if contacts[c].last() != Some(&nb) {
                        contacts[c].push(nb);
                    }
                }
            }
        }
    }
    let mut out = Vec::new();
    for c in 0..n {
        let Some(shape) = acc[c].shape() else {
            continue;
        };
        let r = reference[c].map_or((0.0, 0.0), |(x, y)| (x as f64, y as f64));
        contacts[c].sort_unstable();
        contacts[c].dedup();
        let sx = (shape.x + r.0).rem_euclid(w as f64);
        let sy = if periodic_y {
            (shape.y + r.1).rem_euclid(h as f64)
        } else {
            shape.y + r.1
        };
        out.push(CellStats {
            id: c as u32,
            kind: cells.kind(c as u32),
            area: shape.area,
            perimeter: perimeter[c],
            sides: contacts[c].len() as u32,
            x: sx,
            y: sy,
        });
    }
    out
}

/// Counts that say whether the foam is still a foam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoamHealth {
    pub bubbles_alive: usize,
    /// Bubbles made of more than one first-neighbour-connected piece.
    pub bubbles_fragmented: usize,
    pub mean_bubble_area: f64,
    /// Largest |A − A_target| / A_target over live bubbles.
    pub max_area_deviation: f64,
}

/// The health of the bubbles: every cell but those of the types in `frozen_kinds` (bit k: type
/// k), obstacles, which are no bubbles.
pub fn foam_health(grid: &Grid, cells: &Cells, frozen_kinds: u16) -> FoamHealth {
    let parts = pieces(grid, cells.len());
    let mut alive = 0;
    let mut fragmented = 0;
    let mut total = 0i64;
    let mut max_dev: f64 = 0.0;
    for id in cells.cell_ids() {
        let a = cells.area(id);
        if a == 0 || (frozen_kinds >> cells.kind(id)) & 1 == 1 {
            continue;
        }
        alive += 1;
        total += a;
        if parts[id as usize].len() > 1 {
            fragmented += 1;
        }
        let t = cells.target(id);
        if t > 0.0 {
            max_dev = max_dev.max((a as f64 - t).abs() / t);
        }
    }
    FoamHealth {
        bubbles_alive: alive,
        bubbles_fragmented: fragmented,
        mean_bubble_area: if alive > 0 {
            total as f64 / alive as f64
        } else {
            0.0
        },
        max_area_deviation: max_dev,
    }
}

//! Bubble tracks: every bubble's centre, unwrapped across the periodic edges and carried
//! through the slides of the rows, at every measurement (`tracks.csv`).
//!
//! A centre measured on the lattice lies in [0, width) (and [0, height) when y is periodic);
//! the track's position is the periodic image of it nearest to where the bubble was, so a
//! bubble that drifts across an edge keeps a continuous track as long as it moves less than
//! half the lattice between measurements. Slides move bubbles by up to the whole lattice
//! width at once, so they are followed exactly instead: each slide adds to a bubble's
//! position (and to its `affine_x`) the mean over its sites of its rows' integer shifts —
//! exactly how far the slide moved its centre. `x − affine_x` is the bubble's non-affine
//! position: a pure slide leaves it unchanged to rounding.

use serde::{Deserialize, Serialize};

use crate::cells::{kind, Cells};
use crate::lattice::{BoundaryY, Grid};
use crate::measure::topology::{topology, Topology};
use crate::measure::{cell_stats, CellStats};

/// One row of `tracks.csv`: a bubble at a measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackPoint {
    pub mcs: u64,
    pub id: u32,
    /// The centre, unwrapped (sites).
    pub x: f64,
    pub y: f64,
    /// How far along x the slides of the rows have carried the bubble since it was first
    /// seen: `x − affine_x` is its non-affine position.
    pub affine_x: f64,
    pub area: u64,
    /// Neighbouring bubbles.
    pub sides: u32,
    /// Touches a wall or the cavity/medium.
    pub boundary: bool,
}

/// Where each bubble was last seen, unwrapped, and its affine displacement so far.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Tracker {
    /// By cell id: the last unwrapped centre (None: not seen yet).
    position: Vec<Option<(f64, f64)>>,
    affine_x: Vec<f64>,
}

impl Tracker {
    /// Moves every bubble with a slide of the rows, `shifts[y]` sites along x on row `y`:
    /// by the mean shift over its sites.
    pub fn follow_slide(&mut self, grid: &Grid, cells: &Cells, shifts: &[i64]) {
        if shifts.iter().all(|&d| d == 0) {
            return;
        }
        let mut sum = vec![0i64; cells.len()];
        let wall = cells.wall_id();
        for (y, &d) in shifts.iter().enumerate() {
            if d == 0 {
                continue;
            }
            for x in 0..grid.width() {
                let id = grid.get(x, y);
                if id != wall {
                    sum[id as usize] += d;
                }
            }
        }
        self.grow(cells.len());
        for (id, s) in sum.into_iter().enumerate() {
            let area = cells.area(id as u32);
            if s == 0 || area <= 0 {
                continue;
            }
            let shift = s as f64 / area as f64;
            self.affine_x[id] += shift;
            if let Some(p) = self.position[id].as_mut() {
                p.0 += shift;
            }
        }
    }

    fn grow(&mut self, n: usize) {
        if self.position.len() < n {
            self.position.resize(n, None);
            self.affine_x.resize(n, 0.0);
        }
    }

    /// Every live bubble's track point now, the tracks moved on to it.
    pub fn record(&mut self, grid: &Grid, cells: &Cells, mcs: u64) -> Vec<TrackPoint> {
        let stats = cell_stats(grid, cells);
        self.record_from(grid, cells, &stats, &topology(grid, cells), mcs)
    }

    /// [`record`](Self::record) from the lattice's cell statistics and topology, already at
    /// hand.
    pub fn record_from(
        &mut self,
        grid: &Grid,
        cells: &Cells,
        stats: &[CellStats],
        topo: &Topology,
        mcs: u64,
    ) -> Vec<TrackPoint> {
        self.grow(cells.len());
        let (w, h) = (grid.width() as f64, grid.height() as f64);
        let periodic_y = grid.boundary_y() == BoundaryY::Periodic;
        let nearest = |c: f64, near: f64, l: f64| c + l * ((near - c) / l).round();
        stats
            .iter()
            .filter(|s| kind::is_cell(s.kind))
            .map(|s| {
                let i = s.id as usize;
                let (x, y) = match self.position[i] {
                    Some((px, py)) => (
                        nearest(s.x, px, w),
                        if periodic_y { nearest(s.y, py, h) } else { s.y },
                    ),
                    None => (s.x, s.y),
                };
                self.position[i] = Some((x, y));
                TrackPoint {
                    mcs,
                    id: s.id,
                    x,
                    y,
                    affine_x: self.affine_x[i],
                    area: s.area,
                    sides: topo.sides(s.id),
                    boundary: topo.boundary[i],
                }
            })
            .collect()
    }
}

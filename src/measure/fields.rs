//! Fields of a flowing foam on a fixed grid of square boxes (docs/obstacle_flow.md, "Fields"),
//! as Dollet & Graner (J. Fluid Mech. 585, 181, 2007) average them: the velocity from bubble
//! displacements between two measurements, the texture M = ⟨ℓ ⊗ ℓ⟩ of the links between
//! neighbouring bubbles and its elastic strain U = ½ (ln M − ln M₀), and the density of T1s.
//! Pure functions of centres, pairs and sums; `experiment::flow` gathers them from a run.
//!
//! Every sample sits at one point and goes to the box holding it: a displacement at the
//! midpoint of the bubble's two positions, a link at the midpoint of its two centres, a changed
//! contact at the midpoint of its two bubbles (half a T1: an ideal T1 loses one contact and
//! gains one, both pairs' midpoints at the centre of its four bubbles). Positions are wrapped
//! into the lattice along x (periodic) and along y when y is periodic; displacements and links
//! are the shortest periodic images.

use serde::{Deserialize, Serialize};

use super::texture::{elastic_strain, Sym2};
pub use crate::fit::{mean_se, MeanSe};

/// A grid of `nx × ny` square boxes of `size` sites over a `width × height` lattice (the last
/// column and row of boxes cut short where the lattice is not a multiple of `size`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boxes {
    pub size: usize,
    pub nx: usize,
    pub ny: usize,
    pub width: f64,
    pub height: f64,
    pub periodic_y: bool,
}

impl Boxes {
    pub fn new(width: usize, height: usize, size: usize, periodic_y: bool) -> Self {
        Self {
            size,
            nx: width.div_ceil(size),
            ny: height.div_ceil(size),
            width: width as f64,
            height: height as f64,
            periodic_y,
        }
    }

    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The box of point (x, y), row-major from the lower left; `None` beyond the walls.
    pub fn of(&self, x: f64, y: f64) -> Option<usize> {
        let x = x.rem_euclid(self.width);
        let y = if self.periodic_y {
            y.rem_euclid(self.height)
        } else if (0.0..self.height).contains(&y) {
            y
        } else {
            return None;
        };
        let s = self.size as f64;
        let (i, j) = (
            ((x / s) as usize).min(self.nx - 1),
            ((y / s) as usize).min(self.ny - 1),
        );
        Some(j * self.nx + i)
    }

    /// The centre of box `k` (of its full square; the cut boxes' too).
    pub fn centre(&self, k: usize) -> (f64, f64) {
        let s = self.size as f64;
        (
            ((k % self.nx) as f64 + 0.5) * s,
            ((k / self.nx) as f64 + 0.5) * s,
        )
    }

    /// The shortest image of a difference along x, and along y when periodic.
    pub fn shortest(&self, dx: f64, dy: f64) -> (f64, f64) {
        let near = |d: f64, l: f64| d - l * (d / l).round();
        let dy = if self.periodic_y {
            near(dy, self.height)
        } else {
            dy
        };
        (near(dx, self.width), dy)
    }
}

/// A bubble's centre at a measurement (sites).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Centre {
    pub id: u32,
    pub x: f64,
    pub y: f64,
}

/// What one box has summed in one block of time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BoxSums {
    /// Displacement samples and the sums of their velocities (sites / MCS).
    pub moves: f64,
    pub vx: f64,
    pub vy: f64,
    /// Link samples and the sums of ℓ ⊗ ℓ (sites²).
    pub links: f64,
    pub mxx: f64,
    pub mxy: f64,
    pub myy: f64,
    /// T1s (half a T1 per changed contact).
    pub t1: f64,
}

/// One block of time: its MCS and every box's sums.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Block {
    /// MCS of the intervals whose displacements and T1s the block holds.
    pub mcs: f64,
    /// Measurements whose links it holds.
    pub rows: u64,
    pub boxes: Vec<BoxSums>,
}

/// Adds the velocities of the bubbles found in both `before` and `after` (each sorted by id),
/// `dt` MCS apart: the displacement's shortest image over `dt`, at its midpoint.
pub fn add_velocities(
    sums: &mut [BoxSums],
    boxes: &Boxes,
    before: &[Centre],
    after: &[Centre],
    dt: f64,
) {
    if dt <= 0.0 {
        return;
    }
    let mut i = 0;
    for a in after {
        while i < before.len() && before[i].id < a.id {
            i += 1;
        }
        let Some(b) = before.get(i).filter(|b| b.id == a.id) else {
            continue;
        };
        let (dx, dy) = boxes.shortest(a.x - b.x, a.y - b.y);
        if let Some(k) = boxes.of(b.x + dx / 2.0, b.y + dy / 2.0) {
            let s = &mut sums[k];
            s.moves += 1.0;
            s.vx += dx / dt;
            s.vy += dy / dt;
        }
    }
}

/// The centres of `pairs` (ids into `centre`, by id; `None` for an id without one), each pair's
/// link ℓ from the first to the second (shortest image) and its midpoint.
fn pair_links<'a>(
    boxes: &'a Boxes,
    centre: &'a [Option<(f64, f64)>],
    pairs: &'a [(u32, u32)],
) -> impl Iterator<Item = ((f64, f64), (f64, f64))> + 'a {
    pairs.iter().filter_map(move |&(a, b)| {
        let ca = (*centre.get(a as usize)?)?;
        let cb = (*centre.get(b as usize)?)?;
        let (lx, ly) = boxes.shortest(cb.0 - ca.0, cb.1 - ca.1);
        Some(((ca.0 + lx / 2.0, ca.1 + ly / 2.0), (lx, ly)))
    })
}

/// Adds the links between the neighbouring bubbles `pairs`, centres by id in `centre`.
pub fn add_links(
    sums: &mut [BoxSums],
    boxes: &Boxes,
    centre: &[Option<(f64, f64)>],
    pairs: &[(u32, u32)],
) {
    for ((mx, my), (lx, ly)) in pair_links(boxes, centre, pairs) {
        if let Some(k) = boxes.of(mx, my) {
            let s = &mut sums[k];
            s.links += 1.0;
            s.mxx += lx * lx;
            s.mxy += lx * ly;
            s.myy += ly * ly;
        }
    }
}

/// Adds half a T1 at the midpoint of each contact in `changed` (pairs lost or gained between
/// two measurements), centres by id in `centre` (the later measurement's; a pair with a bubble
/// gone is left out).
pub fn add_t1s(
    sums: &mut [BoxSums],
    boxes: &Boxes,
    centre: &[Option<(f64, f64)>],
    changed: &[(u32, u32)],
) {
    for ((mx, my), _) in pair_links(boxes, centre, changed) {
        if let Some(k) = boxes.of(mx, my) {
            sums[k].t1 += 0.5;
        }
    }
}

/// Pairs in exactly one of two sorted, unique lists, sorted.
pub fn symmetric_difference(before: &[(u32, u32)], after: &[(u32, u32)]) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    super::t1::each_changed_pair(before, after, |p, _| out.push(p));
    out
}

/// One box's fields, each the mean over the blocks that have a sample there, with its SE.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxField {
    pub x: f64,
    pub y: f64,
    pub vx: MeanSe,
    pub vy: MeanSe,
    pub uxx: MeanSe,
    pub uxy: MeanSe,
    pub uyy: MeanSe,
    /// T1s per box per MCS.
    pub t1_rate: MeanSe,
    /// Samples over every block.
    pub moves: f64,
    pub links: f64,
}

/// Every box's fields over `blocks`: in each block a box's velocity is the mean of its
/// samples, its texture M the mean of its links' ℓ ⊗ ℓ and its strain U = ½ (ln M − ln M₀)
/// (`m0` the reference), its T1 rate its T1s over the block's MCS; the field is the mean of
/// the blocks' values, its SE their SD / √n (a block without a sample in the box, or whose M
/// is not positive definite, is left out of that quantity's mean).
pub fn block_fields(boxes: &Boxes, blocks: &[Block], m0: &Sym2) -> Vec<BoxField> {
    (0..boxes.len())
        .map(|k| {
            let (mut vx, mut vy, mut uxx, mut uxy, mut uyy, mut t1) =
                (vec![], vec![], vec![], vec![], vec![], vec![]);
            let (mut moves, mut links) = (0.0, 0.0);
            for b in blocks {
                let Some(s) = b.boxes.get(k) else { continue };
                moves += s.moves;
                links += s.links;
                if s.moves > 0.0 {
                    vx.push(s.vx / s.moves);
                    vy.push(s.vy / s.moves);
                }
                if s.links > 0.0 {
                    let m = Sym2 {
                        xx: s.mxx / s.links,
                        xy: s.mxy / s.links,
                        yy: s.myy / s.links,
                    };
                    if let Some(u) = elastic_strain(&m, m0) {
                        uxx.push(u.xx);
                        uxy.push(u.xy);
                        uyy.push(u.yy);
                    }
                }
                if b.mcs > 0.0 {
                    t1.push(s.t1 / b.mcs);
                }
            }
            let (x, y) = boxes.centre(k);
            BoxField {
                x,
                y,
                vx: mean_se(&vx),
                vy: mean_se(&vy),
                uxx: mean_se(&uxx),
                uxy: mean_se(&uxy),
                uyy: mean_se(&uyy),
                t1_rate: mean_se(&t1),
                moves,
                links,
            }
        })
        .collect()
}

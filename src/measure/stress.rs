//! The foam's stress estimated from its bubble walls (Batchelor, J. Fluid Mech. 41, 545, 1970;
//! Kraynik, Annu. Rev. Fluid Mech. 20, 325, 1988): σ = (1/A) Σ_walls w · ℓ ⊗ ℓ / |ℓ|, with ℓ
//! the chord between the two vertices that end a wall, A the lattice's area (width × height
//! sites) and w the wall's tension relative to a bubble–bubble wall's (1 between bubbles,
//! `j_bubble_cavity / j_bubble_bubble` between a bubble and the cavity/medium). σ is the films'
//! part of the stress, in units of the bubble–bubble line tension per lattice spacing; the gas
//! pressure adds an isotropic −p·I not estimated here, so only σ's deviatoric part (σxy,
//! σxx − σyy) is the foam's shear stress. Walls against the frozen y walls are not counted.
//!
//! Walls are found exactly on the dual lattice: the boundary between two cells is a set of
//! dual edges joining lattice corners (the points shared by 2 × 2 sites). At a corner the walls
//! of a pair of cells (a, b) pass through (two of the four dual edges separate a from b) or
//! end (one does): a wall ends where three or four cells meet, so its vertices need no
//! clustering. Each wall is walked along its dual edges from one end to the other, which gives
//! its chord unwrapped across periodic edges, and tells apart two walls between the same two
//! bubbles. A corner where a and b alternate (a b / b a) is crossed as if the smaller id held
//! the corner. A wall without an end that winds round the periodic lattice (a straight stripe)
//! counts with its period as chord; one that closes on itself without winding (a bubble
//! inside another) has no chord and is skipped. A wall between bubbles that meets a frozen y
//! wall ends on it. Vertices lie on corners, half a site off the site centres of
//! [`super::cells`]; chords are differences, so the offset drops out.
//!
//! A vertex is placed to within half a site. Under a pure slide of rows this is seen: a
//! vertex between two rows where one is a single bubble's (a T-shaped lattice junction) moves
//! with the other row, not halfway, so σxy falls short of the affine prediction by an amount
//! that shrinks with the bubbles' size (some 10 % at 80 sites a bubble, 4 % at 200).

use super::texture::Sym2;
use crate::cells::{kind, Cells};
use crate::lattice::{BoundaryY, Grid};

/// The wall-network stress of a lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallStress {
    /// σ = (1/A) Σ w · ℓ ⊗ ℓ / |ℓ| (line tension per lattice spacing).
    pub sigma: Sym2,
    /// Walls whose chord entered σ.
    pub walls: usize,
    /// Walls left out: closed on themselves without winding, so without a chord (or, on an
    /// inconsistent lattice, not followed to their end).
    pub skipped: usize,
}

/// Every wall's chord (dx, dy, w) in sites, walls between bubbles (w = 1) or between a bubble
/// and the cavity/medium (w = `cavity_weight` = j_bubble_cavity / j_bubble_bubble); walls
/// against the frozen y walls and between two non-bubble cells are not walls here.
pub fn wall_chords(grid: &Grid, cells: &Cells, cavity_weight: f64) -> Vec<(f64, f64, f64)> {
    chords(grid, cells, cavity_weight).0
}

/// σ = (1/A) Σ w · ℓ ⊗ ℓ / |ℓ| over the walls' chords, `cavity_weight` = j_bubble_cavity /
/// j_bubble_bubble; ZERO without a wall.
pub fn wall_stress(grid: &Grid, cells: &Cells, cavity_weight: f64) -> WallStress {
    let (chords, skipped) = chords(grid, cells, cavity_weight);
    let area = grid.sites() as f64;
    WallStress {
        sigma: chord_stress(&chords, area),
        walls: chords.len(),
        skipped,
    }
}

/// (1/`area`) Σ w · ℓ ⊗ ℓ / |ℓ| over chords (dx, dy, w); zero-length chords add nothing.
pub fn chord_stress(chords: &[(f64, f64, f64)], area: f64) -> Sym2 {
    let mut sum = Sym2::ZERO;
    for &(dx, dy, w) in chords {
        let len = dx.hypot(dy);
        if len > 0.0 {
            sum = sum.add(&Sym2::outer((dx, dy)).scale(w / len));
        }
    }
    if area > 0.0 {
        sum.scale(1.0 / area)
    } else {
        Sym2::ZERO
    }
}

/// Directions of the dual edges at a corner, in cyclic order: edge `d` separates the corner's
/// sites `d` and `d + 1` (mod 4), listed counter-clockwise from the lower left.
const S: usize = 0;
const E: usize = 1;
const N: usize = 2;
const W: usize = 3;

/// The corners of a lattice: corner (cx, r) is the point shared by the sites (cx, cy),
/// (cx + 1, cy), (cx + 1, cy + 1), (cx, cy + 1) (x periodic), cy = r − 1 with walls (the rows
/// below and above the interior are the wall) and cy = r with periodic y.
struct Corners<'a> {
    grid: &'a Grid,
    cells: &'a Cells,
    wall: u32,
    width: usize,
    rows: usize,
    periodic_y: bool,
}

/// How a walk along a wall ended.
enum Walk {
    /// At the wall's other end, this far from where it set out.
    Ended(i64, i64),
    /// Back where it set out, round a closed wall that winds this far.
    Closed(i64, i64),
}

impl Corners<'_> {
    /// The ids of the four sites round corner (cx, r), counter-clockwise from the lower left:
    /// the sites (cx, cy), (cx + 1, cy), (cx + 1, cy + 1), (cx, cy + 1), read from the storage,
    /// where column `width` is the ghost of column 0, and the rows below and above the
    /// interior are the wall (walled) or the ghosts of the top and bottom rows (periodic).
    fn around(&self, cx: usize, r: usize) -> [u32; 4] {
        debug_assert!(
            cx < self.width && r < self.rows,
            "callers pass wrapped corners"
        );
        // The storage's ghost columns, and its ghost or wall rows, already hold what lies
        // across each edge, so the four sites are four loads. Walled, corner row r lies
        // between site rows r − 1 and r: one storage row lower.
        let (pad, stride, s) = (self.grid.pad(), self.grid.stride(), self.grid.raw());
        let i = (r + pad - usize::from(!self.periodic_y)) * stride + cx + pad;
        [s[i], s[i + 1], s[i + stride + 1], s[i + stride]]
    }

    /// Whether the cells on either side of a dual edge make a wall that counts: two different
    /// cells, neither the frozen wall, at least one a bubble.
    fn counts(&self, a: u32, b: u32) -> bool {
        a != b
            && a != self.wall
            && b != self.wall
            && (kind::is_cell(self.cells.kind(a)) || kind::is_cell(self.cells.kind(b)))
    }

    /// The index of dual edge `d` of corner (cx, r), the same from both its corners.
    fn edge(&self, cx: usize, r: usize, d: usize) -> usize {
        let (w, rows) = (self.width, self.rows);
        match d {
            E => 2 * (r * w + cx),
            N => 2 * (r * w + cx) + 1,
            W => 2 * (r * w + self.west(cx)),
            _ => 2 * ((if r == 0 { rows - 1 } else { r - 1 }) * w + cx) + 1,
        }
    }

    /// The corner across dual edge `d` of corner (cx, r); `None` off the lattice's corner rows.
    fn step(&self, cx: usize, r: usize, d: usize) -> Option<(usize, usize)> {
        let rows = self.rows;
        match d {
            E => Some((self.east(cx), r)),
            W => Some((self.west(cx), r)),
            N if r + 1 < rows => Some((cx, r + 1)),
            N if self.periodic_y => Some((cx, 0)),
            S if r > 0 => Some((cx, r - 1)),
            S if self.periodic_y => Some((cx, rows - 1)),
            _ => None,
        }
    }

    /// The column east of `cx`, x periodic (a compare, not a division: this walk is the
    /// measurement's costliest pass).
    fn east(&self, cx: usize) -> usize {
        if cx + 1 == self.width {
            0
        } else {
            cx + 1
        }
    }

    /// The column west of `cx`, x periodic.
    fn west(&self, cx: usize) -> usize {
        if cx == 0 {
            self.width - 1
        } else {
            cx - 1
        }
    }

    /// Total dual edges, a bound on any walk.
    fn edges(&self) -> usize {
        2 * self.width * self.rows
    }
}

/// The unordered pair of cells across dual edge `d` of a corner with sites `ids`.
fn pair(ids: &[u32; 4], d: usize) -> (u32, u32) {
    let (a, b) = (ids[d], ids[(d + 1) % 4]);
    (a.min(b), a.max(b))
}

/// Where the wall that reaches a corner through its edge `d` leaves it: `None` where it ends
/// (no other edge separates the same two cells). Where the two cells alternate round the corner,
/// the sites of the larger id are cut off, so the smaller id holds the corner.
fn onward(ids: &[u32; 4], d: usize) -> Option<usize> {
    let p = pair(ids, d);
    let mut other = None;
    let mut n = 0;
    for e in (0..4).filter(|&e| e != d && pair(ids, e) == p) {
        other = Some(e);
        n += 1;
    }
    match n {
        0 => None,
        1 => other,
        // a b / b a: every edge separates the pair.
        _ if ids[1] > ids[0] => Some(d ^ 1),
        _ => Some(3 - d),
    }
}

/// Follows the wall that leaves corner (cx, r) through edge `d`, marking the edges it crosses;
/// `None` should it leave the lattice or not come back (neither happens on a consistent
/// lattice; the bound keeps a corrupt one from looping).
fn walk(c: &Corners<'_>, start: (usize, usize), d0: usize, visited: &mut [u64]) -> Option<Walk> {
    let (mut cx, mut r) = start;
    let mut d = d0;
    let (mut dx, mut dy) = (0i64, 0i64);
    for _ in 0..=c.edges() {
        let e = c.edge(cx, r, d);
        visited[e / 64] |= 1 << (e % 64);
        (cx, r) = c.step(cx, r, d)?;
        match d {
            E => dx += 1,
            W => dx -= 1,
            N => dy += 1,
            _ => dy -= 1,
        }
        let ids = c.around(cx, r);
        match onward(&ids, (d + 2) % 4) {
            None => return Some(Walk::Ended(dx, dy)),
            Some(next) if (cx, r) == start && next == d0 => return Some(Walk::Closed(dx, dy)),
            Some(next) => d = next,
        }
    }
    None
}

/// Every counted wall's chord (dx, dy, w) and how many walls were skipped.
fn chords(grid: &Grid, cells: &Cells, cavity_weight: f64) -> (Vec<(f64, f64, f64)>, usize) {
    let weight = |a: u32, b: u32| {
        if kind::is_cell(cells.kind(a)) && kind::is_cell(cells.kind(b)) {
            1.0
        } else {
            cavity_weight
        }
    };
    let mut out = Vec::new();
    let skipped = each_wall(grid, cells, |w| {
        out.push((
            w.chord.0 as f64,
            w.chord.1 as f64,
            weight(w.cells.0, w.cells.1),
        ))
    });
    (out, skipped)
}

/// A wall with a chord as the walker found it: the two cells it separates (smaller id first),
/// its chord (sites, unwrapped) and, for a wall with ends, the ids of the four sites round each
/// end (counter-clockwise from the lower left; the y wall's id beyond the interior rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FoundWall {
    pub cells: (u32, u32),
    pub chord: (i64, i64),
    /// `None` for a closed wall that winds round the lattice (no ends).
    pub ends: Option<([u32; 4], [u32; 4])>,
}

/// Every counted wall (two different cells, neither the y wall, at least one a cell type; see
/// the module's notes), each passed to `f` once; returns how many were skipped (closed without
/// winding, or not followed to their end). The walls' order is the walk's, from the bottom
/// corner row up.
pub fn each_wall(grid: &Grid, cells: &Cells, mut f: impl FnMut(FoundWall)) -> usize {
    let periodic_y = grid.boundary_y() == BoundaryY::Periodic;
    let c = Corners {
        grid,
        cells,
        wall: cells.wall_id(),
        width: grid.width(),
        rows: grid.height() + usize::from(!periodic_y),
        periodic_y,
    };
    let mut skipped = 0;
    if grid.width() == 0 || grid.height() == 0 {
        return skipped;
    }
    let mut visited = vec![0u64; c.edges().div_ceil(64)];
    let is_visited = |v: &[u64], e: usize| v[e / 64] & (1 << (e % 64)) != 0;
    // Open walls, walked from the first end met.
    for r in 0..c.rows {
        for cx in 0..c.width {
            let ids = c.around(cx, r);
            // A wall ends only where three or four cells meet.
            if ids[0] == ids[2] || ids[1] == ids[3] {
                continue;
            }
            for d in 0..4 {
                let (a, b) = pair(&ids, d);
                if !c.counts(a, b)
                    || onward(&ids, d).is_some()
                    || is_visited(&visited, c.edge(cx, r, d))
                {
                    continue;
                }
                match walk(&c, (cx, r), d, &mut visited) {
                    Some(Walk::Ended(dx, dy)) => {
                        let ex = (cx as i64 + dx).rem_euclid(c.width as i64) as usize;
                        let er = (r as i64 + dy).rem_euclid(c.rows as i64) as usize;
                        f(FoundWall {
                            cells: (a, b),
                            chord: (dx, dy),
                            ends: Some((ids, c.around(ex, er))),
                        })
                    }
                    _ => skipped += 1,
                }
            }
        }
    }
    // Closed walls: what is left unvisited.
    for r in 0..c.rows {
        for cx in 0..c.width {
            let ids = c.around(cx, r);
            for d in [E, N] {
                let (a, b) = pair(&ids, d);
                if !c.counts(a, b) || is_visited(&visited, c.edge(cx, r, d)) {
                    continue;
                }
                match walk(&c, (cx, r), d, &mut visited) {
                    Some(Walk::Closed(dx, dy)) if (dx, dy) != (0, 0) => f(FoundWall {
                        cells: (a, b),
                        chord: (dx, dy),
                        ends: None,
                    }),
                    _ => skipped += 1,
                }
            }
        }
    }
    skipped
}

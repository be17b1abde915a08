//! Measurements of a 3D foam (docs/3d.md, "Measurements"): per-cell volume, surface, faces and
//! centre of mass; the second-moment tensor of one cell and its eigenvalues; the foam's row of
//! `timeseries.csv`.
//!
//! All adjacencies are between face neighbours (the six sites sharing a face of a site's cube,
//! [`FACE_OFFSETS`]) whatever the energy's stencil, so surfaces are in lattice units of area.
//! A walled face has no site beyond it: the wall is outside the labels.
//!
//! - **volume**: the cell's sites.
//! - **surface**: the ordered pairs (s, n) with s a site of the cell and n a face neighbour of s
//!   in another cell, plus the faces of the cell's sites on a wall (a k³ cube: 6k²).
//! - **faces F**: the distinct *bubbles* other than the cell itself sharing at least one
//!   face-adjacent site pair with it; the medium or cavity, frozen cells and walls are not
//!   faces (which ids are bubbles the caller says, [`bubble_mask`]).
//! - **centre**: the mean of the sites' coordinates, each taken as its nearest periodic image
//!   of the cell's first site (in index order) along periodic axes, then wrapped into the box:
//!   the 2D centres' rule (`measure::cells`), right for cells under half the box in extent.
//! - **second moments** (of one cell, the cavity): M_ab = ⟨(r_a − c_a)(r_b − c_b)⟩ over the
//!   cell's sites, each at its image nearest the cell's circular mean ([`cell_moments`], so a
//!   cavity wider than half the box is whole); its eigenvalues l1 ≥ l2 ≥ l3 (a box of a × b × c sites: (a² − 1)/12, …).

use crate::cells::{kind, Cells};
use crate::lattice::{Labels3, FACE_OFFSETS};

/// One row of a 3D run's `cells_<mcs>.csv`: `id,type,volume,surface,faces,x,y,z`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolidCell {
    pub id: u32,
    #[serde(rename = "type")]
    pub kind: u8,
    pub volume: u64,
    pub surface: u64,
    pub faces: u32,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// Which ids are bubbles: of a cell type (neither the medium nor the wall) that is not frozen
/// (`frozen`: bit k set for a frozen type k), as the 2D wet measurements tell them.
pub fn bubble_mask(cells: &Cells, frozen: u16) -> Vec<bool> {
    (0..cells.len() as u32)
        .map(|id| {
            let k = cells.kind(id);
            kind::is_cell(k) && (frozen >> k) & 1 == 0
        })
        .collect()
}

/// Exact integer sums of one cell's sites, relative to its first site.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    reference: Option<[i64; 3]>,
    n: i64,
    s1: [i64; 3],
    /// xx, yy, zz, xy, xz, yz.
    s2: [i64; 6],
}

impl Sums {
    fn add(&mut self, d: [i64; 3]) {
        self.n += 1;
        for (s, v) in self.s1.iter_mut().zip(d) {
            *s += v;
        }
        self.s2[0] += d[0] * d[0];
        self.s2[1] += d[1] * d[1];
        self.s2[2] += d[2] * d[2];
        self.s2[3] += d[0] * d[1];
        self.s2[4] += d[0] * d[2];
        self.s2[5] += d[1] * d[2];
    }
}

/// A cell's moments: its volume, its centre (wrapped into the box on periodic axes) and its
/// second-moment tensor about the centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments3 {
    pub volume: u64,
    pub centre: [f64; 3],
    pub tensor: [[f64; 3]; 3],
}

impl Moments3 {
    /// The tensor's eigenvalues, descending.
    pub fn eigenvalues(&self) -> [f64; 3] {
        symmetric_eigenvalues(self.tensor)
    }
}

/// The nearest image of `c − r` on a periodic axis of length `l` (in [−l/2, l/2)).
fn image(c: i64, r: i64, l: i64, periodic: bool) -> i64 {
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
}

fn accumulate(labels: Labels3, sums: &mut [Sums], i: usize, id: usize) {
    let b = labels.shape;
    let (x, y, z) = b.coords(i);
    let c = [x as i64, y as i64, z as i64];
    let acc = &mut sums[id];
    let r = *acc.reference.get_or_insert(c);
    let l = [b.width as i64, b.height as i64, b.depth as i64];
    let d = [0, 1, 2].map(|a| image(c[a], r[a], l[a], b.periodic[a]));
    acc.add(d);
}

fn moments_of(labels: Labels3, s: &Sums) -> Option<Moments3> {
    let r = s.reference?;
    let b = labels.shape;
    let l = [b.width as f64, b.height as f64, b.depth as f64];
    let n = s.n as f64;
    let m = s.s1.map(|v| v as f64 / n);
    let centre = [0, 1, 2].map(|a| {
        let c = r[a] as f64 + m[a];
        if b.periodic[a] {
            c.rem_euclid(l[a])
        } else {
            c
        }
    });
    let c = |k: usize, a: usize, bb: usize| s.s2[k] as f64 / n - m[a] * m[bb];
    let (xx, yy, zz) = (c(0, 0, 0), c(1, 1, 1), c(2, 2, 2));
    let (xy, xz, yz) = (c(3, 0, 1), c(4, 0, 2), c(5, 1, 2));
    Some(Moments3 {
        volume: s.n as u64,
        centre,
        tensor: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
    })
}

/// The moments of cell `id`; `None` if it has no site. Unlike the per-cell table's rule (images
/// of the first site), each site is taken at its image nearest to the site closest to the
/// cell's circular mean along each periodic axis (the 2D cavity's rule, `measure::cavity`), so
/// a cavity wider than half the box is measured whole.
pub fn cell_moments(labels: Labels3, id: u32) -> Option<Moments3> {
    let b = labels.shape;
    let l = [b.width, b.height, b.depth];
    let (mut sin, mut cos) = ([0.0f64; 3], [0.0f64; 3]);
    let mut any = false;
    for (i, &v) in labels.ids.iter().enumerate() {
        if v == id {
            any = true;
            let (x, y, z) = b.coords(i);
            for (a, c) in [x, y, z].into_iter().enumerate() {
                let t = c as f64 / l[a] as f64 * std::f64::consts::TAU;
                sin[a] += t.sin();
                cos[a] += t.cos();
            }
        }
    }
    if !any {
        return None;
    }
    let reference = [0, 1, 2].map(|a| {
        if b.periodic[a] {
            let m = sin[a].atan2(cos[a]) / std::f64::consts::TAU * l[a] as f64;
            (m.round() as i64).rem_euclid(l[a] as i64)
        } else {
            0
        }
    });
    let mut sums = [Sums {
        reference: Some(reference),
        ..Sums::default()
    }];
    for (i, &v) in labels.ids.iter().enumerate() {
        if v == id {
            accumulate(labels, &mut sums, i, 0);
        }
    }
    moments_of(labels, &sums[0])
}

/// Eigenvalues of a symmetric 3×3 matrix, descending, by cyclic Jacobi rotations (exact to
/// rounding; the matrix is small enough that a closed form's loss of precision near repeated
/// roots is not worth having).
pub fn symmetric_eigenvalues(m: [[f64; 3]; 3]) -> [f64; 3] {
    let mut a = m;
    for _ in 0..64 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2) + off;
        if off <= 1e-30 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // The rotation in the (p, q) plane that zeroes a[p][q].
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            let mut r = a;
            for k in 0..3 {
                r[k][p] = c * a[k][p] - s * a[k][q];
                r[k][q] = s * a[k][p] + c * a[k][q];
            }
            let mut out = r;
            for k in 0..3 {
                out[p][k] = c * r[p][k] - s * r[q][k];
                out[q][k] = s * r[p][k] + c * r[q][k];
            }
            out[p][q] = 0.0;
            out[q][p] = 0.0;
            a = out;
        }
    }
    let mut e = [a[0][0], a[1][1], a[2][2]];
    e.sort_by(|x, y| y.total_cmp(x));
    e
}

/// Statistics of every cell with at least one site, by id. `kinds[id]` is each id's type and
/// `is_bubble[id]` whether it counts as a face of its neighbours (ids past either slice: type
/// 0, not a bubble).
pub fn solid_cells(labels: Labels3, kinds: &[u8], is_bubble: &[bool]) -> Vec<SolidCell> {
    let n = labels.ids.iter().max().map_or(0, |&m| m as usize + 1);
    let mut sums = vec![Sums::default(); n];
    let mut surface = vec![0u64; n];
    // Unordered pairs of different ids in face contact, each once per site pair.
    let mut pairs: Vec<u64> = Vec::new();
    let b = labels.shape;
    for (i, &id) in labels.ids.iter().enumerate() {
        let c = id as usize;
        accumulate(labels, &mut sums, i, c);
        let (x, y, z) = b.coords(i);
        for (k, &d) in FACE_OFFSETS.iter().enumerate() {
            match b.offset(x, y, z, d) {
                None => surface[c] += 1,
                Some(j) => {
                    let other = labels.ids[j];
                    if other != id {
                        surface[c] += 1;
                        // The positive offsets (even k) see each site pair once.
                        if k % 2 == 0 {
                            let (lo, hi) = (id.min(other) as u64, id.max(other) as u64);
                            pairs.push(lo << 32 | hi);
                        }
                    }
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    let bubble = |id: usize| is_bubble.get(id).copied().unwrap_or(false);
    let mut faces = vec![0u32; n];
    for p in pairs {
        let (lo, hi) = ((p >> 32) as usize, (p & 0xffff_ffff) as usize);
        if bubble(hi) {
            faces[lo] += 1;
        }
        if bubble(lo) {
            faces[hi] += 1;
        }
    }
    (0..n)
        .filter_map(|c| {
            let m = moments_of(labels, &sums[c])?;
            Some(SolidCell {
                id: c as u32,
                kind: kinds.get(c).copied().unwrap_or(0),
                volume: m.volume,
                surface: surface[c],
                faces: faces[c],
                x: m.centre[0],
                y: m.centre[1],
                z: m.centre[2],
            })
        })
        .collect()
}

/// The cavity's shape in 3D: its volume and second-moment eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CavityShape3 {
    pub volume: u64,
    /// Eigenvalues of the second-moment tensor, l1 ≥ l2 ≥ l3.
    pub l: [f64; 3],
    /// 1 − l3/l1: 0 for a ball (and a cube), towards 1 for a sheet or a rod.
    pub anisotropy: f64,
}

/// The 3D columns of one `timeseries.csv` row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolidRow {
    /// Bubbles with at least one site.
    pub bubbles: usize,
    /// Their mean volume, faces, ⟨F²⟩ − ⟨F⟩² and mean surface (NaN without a bubble).
    pub volume_mean: f64,
    pub faces_mean: f64,
    pub faces_m2: f64,
    pub surface_mean: f64,
    /// The cavity's shape, when a cavity id is given and it has sites.
    pub cavity: Option<CavityShape3>,
}

/// The row of a 3D foam given its cells ([`solid_cells`]), which ids are bubbles, and the
/// cavity's id if the run has one.
pub fn solid_row(
    labels: Labels3,
    cells: &[SolidCell],
    is_bubble: &[bool],
    cavity: Option<u32>,
) -> SolidRow {
    let bubbles: Vec<&SolidCell> = cells
        .iter()
        .filter(|c| is_bubble.get(c.id as usize).copied().unwrap_or(false))
        .collect();
    let n = bubbles.len() as f64;
    let mean = |f: &dyn Fn(&SolidCell) -> f64| {
        if bubbles.is_empty() {
            f64::NAN
        } else {
            bubbles.iter().map(|c| f(c)).sum::<f64>() / n
        }
    };
    let faces_mean = mean(&|c| c.faces as f64);
    let faces_m2 = mean(&|c| (c.faces as f64 - faces_mean).powi(2));
    SolidRow {
        bubbles: bubbles.len(),
        volume_mean: mean(&|c| c.volume as f64),
        faces_mean,
        faces_m2,
        surface_mean: mean(&|c| c.surface as f64),
        cavity: cavity.and_then(|id| cavity_shape(labels, id)),
    }
}

/// The shape of cell `id` as the cavity's columns have it; `None` if it has no site.
pub fn cavity_shape(labels: Labels3, id: u32) -> Option<CavityShape3> {
    let m = cell_moments(labels, id)?;
    let l = m.eigenvalues();
    Some(CavityShape3 {
        volume: m.volume,
        l,
        anisotropy: if l[0] > 0.0 { 1.0 - l[2] / l[0] } else { 0.0 },
    })
}

/// p(F): the fraction of bubbles with F faces, for F = 0..=max F (empty without a bubble).
pub fn face_distribution(cells: &[SolidCell], is_bubble: &[bool]) -> Vec<f64> {
    let faces: Vec<u32> = cells
        .iter()
        .filter(|c| is_bubble.get(c.id as usize).copied().unwrap_or(false))
        .map(|c| c.faces)
        .collect();
    let Some(&max) = faces.iter().max() else {
        return Vec::new();
    };
    let mut p = vec![0.0; max as usize + 1];
    for &f in &faces {
        p[f as usize] += 1.0 / faces.len() as f64;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Box3;

    fn boxed(w: usize, h: usize, d: usize, periodic: [bool; 3]) -> Box3 {
        Box3 {
            width: w,
            height: h,
            depth: d,
            periodic,
        }
    }

    /// Id 1 on the sites of `[x0, x0+a) × [y0, y0+b) × [z0, z0+c)` (wrapped), 0 elsewhere.
    fn block(shape: Box3, at: [usize; 3], size: [usize; 3]) -> Vec<u32> {
        let mut ids = vec![0u32; shape.sites()];
        for k in 0..size[2] {
            for j in 0..size[1] {
                for i in 0..size[0] {
                    let x = (at[0] + i) % shape.width;
                    let y = (at[1] + j) % shape.height;
                    let z = (at[2] + k) % shape.depth;
                    ids[shape.index(x, y, z)] = 1;
                }
            }
        }
        ids
    }

    #[test]
    fn a_cube_has_volume_k3_and_surface_6k2_even_across_periodic_faces() {
        for k in [1usize, 2, 5] {
            for at in [[3, 4, 2], [10, 9, 8]] {
                let shape = boxed(12, 11, 10, [true; 3]);
                let ids = block(shape, at, [k, k, k]);
                let labels = Labels3::new(shape, &ids).unwrap();
                let cells = solid_cells(labels, &[0, 1], &[false, true]);
                let cube = cells.iter().find(|c| c.id == 1).unwrap();
                assert_eq!(cube.volume, (k * k * k) as u64);
                assert_eq!(cube.surface, (6 * k * k) as u64);
                // The medium's surface is the same interface seen from outside.
                assert_eq!(cells[0].surface, (6 * k * k) as u64);
                assert_eq!(cube.faces, 0, "the medium is not a face");
                // The centre: the cube's middle, wrapped into the box.
                let mid =
                    |a: usize, l: usize| (a as f64 + (k as f64 - 1.0) / 2.0).rem_euclid(l as f64);
                assert_eq!(
                    [cube.x, cube.y, cube.z],
                    [mid(at[0], 12), mid(at[1], 11), mid(at[2], 10)]
                );
            }
        }
    }

    #[test]
    fn a_walled_face_counts_in_the_surface() {
        // A 2×3×4 block in the corner of a box walled on every axis: its three faces on the
        // walls (3·4 + 2·4 + 2·3 = 26 sites' faces) count, as do the three inner ones (26).
        let shape = boxed(6, 6, 6, [false; 3]);
        let ids = block(shape, [0, 0, 0], [2, 3, 4]);
        let labels = Labels3::new(shape, &ids).unwrap();
        let cells = solid_cells(labels, &[0, 1], &[false, true]);
        assert_eq!(cells[1].surface, 2 * (2 * 3 + 2 * 4 + 3 * 4));
        // The medium: its 26 sites' faces on the block plus the walls' 6·36 − 26.
        assert_eq!(cells[0].surface, 26 + (6 * 36 - 26));
    }

    #[test]
    fn a_box_has_the_exact_lattice_second_moments() {
        let (a, b, c) = (7usize, 4usize, 3usize);
        // Across the periodic edges of x and z, whole on the walled y.
        let shape = boxed(16, 9, 8, [true, false, true]);
        let ids = block(shape, [13, 2, 6], [a, b, c]);
        let labels = Labels3::new(shape, &ids).unwrap();
        let m = cell_moments(labels, 1).unwrap();
        let v = |n: usize| (n * n - 1) as f64 / 12.0;
        let l = m.eigenvalues();
        for (got, want) in l.iter().zip([v(a), v(b), v(c)]) {
            assert!((got - want).abs() < 1e-12, "{l:?}");
        }
        assert!(m.tensor[0][1].abs() < 1e-12 && m.tensor[0][2].abs() < 1e-12);
        assert_eq!(m.volume, (a * b * c) as u64);
        assert!((m.centre[0] - (13.0 + 3.0) % 16.0).abs() < 1e-12);
        assert!((m.centre[1] - 3.5).abs() < 1e-12);
    }

    #[test]
    fn a_tilted_tensor_keeps_its_eigenvalues() {
        // R·diag(5, 2, 1)·Rᵀ for a rotation by 0.3 about z then 0.7 about x.
        let d = [5.0, 2.0, 1.0];
        let (c1, s1) = (0.3f64.cos(), 0.3f64.sin());
        let (c2, s2) = (0.7f64.cos(), 0.7f64.sin());
        let rz = [[c1, -s1, 0.0], [s1, c1, 0.0], [0.0, 0.0, 1.0]];
        let rx = [[1.0, 0.0, 0.0], [0.0, c2, -s2], [0.0, s2, c2]];
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = (0..3).map(|k| rx[i][k] * rz[k][j]).sum();
            }
        }
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum();
            }
        }
        let e = symmetric_eigenvalues(m);
        for (g, w) in e.iter().zip(d) {
            assert!((g - w).abs() < 1e-12, "{e:?}");
        }
        // A repeated root.
        let e = symmetric_eigenvalues([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 3.0]]);
        assert_eq!(e.map(|v| (v * 1e12).round() / 1e12), [3.0, 3.0, 1.0]);
    }

    #[test]
    fn a_ball_is_nearly_isotropic_and_a_rod_is_not() {
        // Its diameter, 25 sites, is over half the box's 40.
        let shape = boxed(40, 40, 40, [true; 3]);
        let mut ids = vec![0u32; shape.sites()];
        let r = 12.0f64;
        for (i, id) in ids.iter_mut().enumerate() {
            let (x, y, z) = shape.coords(i);
            let d2 = [x, y, z]
                .iter()
                .map(|&c| (c as f64 - 19.5).powi(2))
                .sum::<f64>();
            if d2 <= r * r {
                *id = 1;
            }
        }
        let labels = Labels3::new(shape, &ids).unwrap();
        let s = cavity_shape(labels, 1).unwrap();
        assert!(s.anisotropy < 0.01, "{s:?}");
        // A continuous ball's second moment is r²/5.
        assert!((s.l[0] / (r * r / 5.0) - 1.0).abs() < 0.03, "{s:?}");
        let rod = block(shape, [0, 0, 0], [20, 3, 3]);
        let s = cavity_shape(Labels3::new(shape, &rod).unwrap(), 1).unwrap();
        assert!((s.anisotropy - (1.0 - (8.0 / 12.0) / (399.0 / 12.0))).abs() < 1e-12);
    }

    #[test]
    fn the_row_averages_the_bubbles_only() {
        // Two 2×2×2 bubbles side by side in a walled 6×2×2 box, the medium in the rest.
        let shape = boxed(6, 2, 2, [false; 3]);
        let mut ids = vec![0u32; shape.sites()];
        for (i, id) in ids.iter_mut().enumerate() {
            let (x, _, _) = shape.coords(i);
            *id = match x {
                0 | 1 => 1,
                2 | 3 => 2,
                _ => 0,
            };
        }
        let labels = Labels3::new(shape, &ids).unwrap();
        let is_bubble = [false, true, true];
        let cells = solid_cells(labels, &[0, 1, 1], &is_bubble);
        // The medium touches bubble 2 only; walls are not faces.
        assert_eq!(cells.iter().map(|c| c.faces).collect::<Vec<_>>(), [1, 1, 1]);
        let row = solid_row(labels, &cells, &is_bubble, Some(0));
        assert_eq!(row.bubbles, 2);
        assert_eq!(row.volume_mean, 8.0);
        assert_eq!(row.faces_mean, 1.0);
        assert_eq!(row.faces_m2, 0.0);
        assert_eq!(row.surface_mean, 24.0);
        let cav = row.cavity.unwrap();
        assert_eq!(cav.volume, 8);
        assert_eq!(face_distribution(&cells, &is_bubble), [0.0, 1.0]);
    }
}

//! The 3D measurements on hand-built packings (`geometry::voronoi3`): faces F of every cell of
//! a periodic Kelvin (BCC-Voronoi) packing and of a simple cubic one, across periodic faces and
//! against walls, and the volumes and surfaces those packings must have.

use froth::geometry::{bcc_seeds, cubic_seeds, voronoi_labels};
use froth::lattice::{Box3, Labels3};
use froth::measure::solid::{solid_cells, solid_row, SolidCell};

fn cells_of(shape: Box3, ids: &[u32], n: usize) -> Vec<SolidCell> {
    let labels = Labels3::new(shape, ids).unwrap();
    let kinds = vec![1u8; n + 1];
    let mut is_bubble = vec![true; n + 1];
    is_bubble[0] = false;
    let cells = solid_cells(labels, &kinds, &is_bubble);
    assert_eq!(cells.len(), n, "every seed owns sites, id 0 none");
    cells
}

#[test]
fn every_cell_of_a_periodic_kelvin_packing_has_14_faces() {
    // Three and four conventional cubes per axis (fewer would make a cell its own neighbour's
    // neighbour twice over through the periodic faces), cubes of side 8 and 12.
    for (n, s) in [(3usize, 8usize), (4, 8), (3, 12)] {
        let shape = Box3 {
            width: n * s,
            height: n * s,
            depth: n * s,
            periodic: [true; 3],
        };
        let seeds = bcc_seeds(shape, [n; 3]);
        let ids = voronoi_labels(shape, &seeds);
        let cells = cells_of(shape, &ids, seeds.len());
        for c in &cells {
            assert_eq!(c.faces, 14, "n = {n}, s = {s}: cell {c:?}");
            // Two cells per cube, each s³/2 sites: no site is equidistant from two seeds.
            assert_eq!(c.volume, (s * s * s / 2) as u64, "cell {c:?}");
        }
        let labels = Labels3::new(shape, &ids).unwrap();
        let mut is_bubble = vec![true; seeds.len() + 1];
        is_bubble[0] = false;
        let row = solid_row(labels, &cells, &is_bubble, None);
        assert_eq!((row.faces_mean, row.faces_m2), (14.0, 0.0));
        assert_eq!(row.bubbles, seeds.len());
    }
}

#[test]
fn every_cell_of_a_periodic_simple_cubic_packing_has_6_faces() {
    let shape = Box3 {
        width: 30,
        height: 24,
        depth: 18,
        periodic: [true; 3],
    };
    let seeds = cubic_seeds(shape, [5, 4, 3]);
    let ids = voronoi_labels(shape, &seeds);
    for c in cells_of(shape, &ids, seeds.len()) {
        assert_eq!(c.faces, 6, "{c:?}");
        assert_eq!(c.volume, 216);
        assert_eq!(c.surface, 6 * 36);
    }
}

#[test]
fn a_walled_axis_takes_a_face_from_the_cells_against_it() {
    // 3 × 3 × 3 boxes of 4³, periodic in x and z, walled in y: the cells of the bottom and top
    // layers have 5 faces, the middle layer 6; the wall adds to the surface, not to F.
    let shape = Box3 {
        width: 12,
        height: 12,
        depth: 12,
        periodic: [true, false, true],
    };
    let seeds = cubic_seeds(shape, [3, 3, 3]);
    let ids = voronoi_labels(shape, &seeds);
    for c in cells_of(shape, &ids, seeds.len()) {
        let layer = ((c.id - 1) / 3) % 3;
        assert_eq!(c.faces, if layer == 1 { 6 } else { 5 }, "{c:?}");
        assert_eq!(c.surface, 96);
    }
    // Walled on every axis: a corner cell has 3 faces, the centre one 6.
    let shape = Box3 {
        periodic: [false; 3],
        ..shape
    };
    let ids = voronoi_labels(shape, &seeds);
    let cells = cells_of(shape, &ids, seeds.len());
    let faces: Vec<u32> = cells.iter().map(|c| c.faces).collect();
    assert_eq!(faces[0], 3);
    assert_eq!(faces[13], 6);
    assert_eq!(
        faces.iter().sum::<u32>(),
        2 * 3 * (2 * 3 * 3),
        "twice the 54 inner faces"
    );
}

#[test]
fn the_medium_and_frozen_cells_are_not_faces() {
    // A periodic Kelvin packing with every fourth cell frozen and cell 1 the medium: each
    // cell's F drops by its frozen or medium neighbours, counted from the labels directly.
    let shape = Box3 {
        width: 24,
        height: 24,
        depth: 24,
        periodic: [true; 3],
    };
    let seeds = bcc_seeds(shape, [3; 3]);
    let ids: Vec<u32> = voronoi_labels(shape, &seeds)
        .iter()
        .map(|&v| v - 1)
        .collect();
    let n = seeds.len();
    let kinds: Vec<u8> = (0..n)
        .map(|id| {
            if id == 0 {
                0
            } else if id % 4 == 0 {
                2
            } else {
                1
            }
        })
        .collect();
    let is_bubble: Vec<bool> = kinds.iter().map(|&k| k == 1).collect();
    let labels = Labels3::new(shape, &ids).unwrap();
    let cells = solid_cells(labels, &kinds, &is_bubble);
    let all_bubbles = solid_cells(labels, &kinds, &vec![true; n]);
    let mut neighbours = vec![std::collections::BTreeSet::new(); n];
    for i in 0..shape.sites() {
        let (x, y, z) = shape.coords(i);
        for d in froth::lattice::FACE_OFFSETS {
            let j = shape.offset(x, y, z, d).unwrap();
            if ids[j] != ids[i] {
                neighbours[ids[i] as usize].insert(ids[j]);
            }
        }
    }
    for (c, all) in cells.iter().zip(&all_bubbles) {
        assert_eq!(all.faces, 14);
        let bubbles = neighbours[c.id as usize]
            .iter()
            .filter(|&&o| is_bubble[o as usize])
            .count();
        assert_eq!(c.faces as usize, bubbles);
        assert!(
            c.faces < 14
                || neighbours[c.id as usize]
                    .iter()
                    .all(|&o| is_bubble[o as usize])
        );
    }
}

#[test]
fn kelvin_cells_mean_width_and_triple_lines_are_near_the_polyhedrons() {
    // The truncated octahedron of a BCC cube of side s has edge a = s·√2/4, mean width 3a and
    // 36 edges (𝓜 = 36a); flat-faced, it neither grows nor shrinks: b − 𝓜/12 = 0.
    for s in [8usize, 12, 16] {
        let shape = Box3 {
            width: 3 * s,
            height: 3 * s,
            depth: 3 * s,
            periodic: [true; 3],
        };
        let ids = voronoi_labels(shape, &bcc_seeds(shape, [3; 3]));
        let g = froth::measure::solid_growth::cell_geometry(Labels3::new(shape, &ids).unwrap());
        let a = s as f64 * 2f64.sqrt() / 4.0;
        let (b, m) = (g[1].mean_width, g[1].triple_lines);
        eprintln!(
            "s = {s}: b = {b:.3} (3a = {:.3}), M = {m:.3} (36a = {:.3}), b − M/12 = {:.3}",
            3.0 * a,
            36.0 * a,
            b - m / 12.0
        );
        // The union of the sites' unit cubes is a little wider than the polyhedron (5 % at
        // s = 8, 2.5 % at 16).
        assert!(
            b > 3.0 * a && b < 3.0 * a * 1.06,
            "b = {b}, 3a = {}",
            3.0 * a
        );
        // The edges run along ⟨110⟩: √2 lattice edges per unit length, counted against the
        // isotropic 3/2, so 𝓜 comes out √2/1.5 = 0.943 of 36a.
        assert!(
            (m / (36.0 * a * 2f64.sqrt() / 1.5) - 1.0).abs() < 0.01,
            "M = {m}"
        );
        // So b − 𝓜/12 is not 0 but b's excess plus 𝓜's deficit over 12: 0.42 + 0.49 = 0.91
        // sites at s = 8 (10 % of b), 1.39 at 16 (8 %), growing with the cell like 𝓜's
        // deficit: the lattice zero of the MacPherson–Srolovitz line lies there.
        let expected = (b - 3.0 * a) + 36.0 * a * (1.0 - 2f64.sqrt() / 1.5) / 12.0;
        assert!(
            (b - m / 12.0 - expected).abs() < 0.05,
            "{} vs {expected}",
            b - m / 12.0
        );
        for c in &g[1..] {
            assert!(
                (c.mean_width - b).abs() < 1e-9 && c.triple_lines == m,
                "every cell alike"
            );
        }
    }
}

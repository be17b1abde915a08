//! Starts with cell types (docs/cell_types.md, "Starts"): fractions give exactly the rounded
//! counts, seeded; a types array lands on the right cells; an aggregate is an ellipse of cells
//! in the medium with the requested count and aspect; obstacles are exactly their shapes and
//! never move; a resumed typed run is the uninterrupted one; every bad start exits 2.

mod common;

use std::collections::BTreeSet;
use std::path::Path;

use froth::cells::kind;
use froth::config::Arrangement;
use froth::init::starts::largest_remainder_counts;
use froth::Config;

const CONTACT: &str = "contact = [[0.0, 4.0, 4.0, 4.0, 4.0], [4.0, 1.0, 3.0, 2.0, 4.0], [4.0, 3.0, 2.0, 2.0, 4.0], [4.0, 2.0, 2.0, 2.0, 4.0], [4.0, 4.0, 4.0, 4.0, 0.0]]";

/// Three cell types A, B, C and a frozen `rock`, on the foam `foam` (a `[foam]` table's keys
/// and anything after).
fn typed(foam: &str, types: &str, rest: &str) -> Config {
    let text = format!(
        "seed = 3\n[foam]\n{foam}\n[protocol]\ncycles = 1\nhot_mcs = 10\ncold_mcs = 10\n\
         [types]\n{types}\n{CONTACT}\n\
         [[types.cells]]\nname = \"A\"\n[[types.cells]]\nname = \"B\"\n[[types.cells]]\nname = \"C\"\n\
         [[types.cells]]\nname = \"rock\"\nfrozen = true\n{rest}"
    );
    Config::from_toml_str(&text, "test.toml", None).unwrap_or_else(|e| panic!("{e}"))
}

const HEX_99: &str =
    "init = \"hexagonal\"\nbubbles_x = 9\nbubbles_y = 11\nbubble_area = 40\n[cavity]\narea_ratio = 0.0";

fn kinds(cfg: &Config) -> Vec<u8> {
    froth::init::prepare(cfg).unwrap().cells.kinds().to_vec()
}

#[test]
fn largest_remainder_rounding_is_exact_in_total() {
    // 99 cells by 0.2, 0.3, 0.5: 19.8, 29.7, 49.5 → floors 19, 29, 49; the two units left go
    // to the largest remainders, .8 and .7.
    assert_eq!(largest_remainder_counts(&[0.2, 0.3, 0.5], 99), [20, 30, 49]);
    // Equal remainders: the earlier type first.
    assert_eq!(largest_remainder_counts(&[0.5, 0.5], 7), [4, 3]);
    assert_eq!(
        largest_remainder_counts(&[1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 10),
        [4, 3, 3]
    );
    assert_eq!(largest_remainder_counts(&[0.0, 1.0, 0.0], 5), [0, 5, 0]);
    for n in 0..200 {
        let c = largest_remainder_counts(&[0.13, 0.29, 0.58], n);
        assert_eq!(c.iter().sum::<usize>(), n);
        for (k, f) in [0.13, 0.29, 0.58].iter().enumerate() {
            assert!((c[k] as f64 - f * n as f64).abs() < 1.0, "n = {n}: {c:?}");
        }
    }
}

#[test]
fn fractions_give_the_rounded_counts_seeded_on_their_own_stream() {
    let shares = "fractions = { A = 0.2, B = 0.3, C = 0.5 }";
    let cfg = typed(HEX_99, shares, "");
    let by_seed = |seed: u64| {
        let mut c = cfg.clone();
        c.seed = seed;
        kinds(&c)
    };
    let one = by_seed(3);
    assert_eq!(one.len(), 100, "the medium and 99 cells");
    assert_eq!(one[0], kind::MEDIUM);
    let count = |ks: &[u8], k: u8| ks[1..].iter().filter(|&&x| x == k).count();
    assert_eq!(
        [
            count(&one, 1),
            count(&one, 2),
            count(&one, 3),
            count(&one, 4)
        ],
        [20, 30, 49, 0]
    );
    assert_eq!(by_seed(3), one, "the same seed, the same assignment");
    let other = by_seed(4);
    assert_eq!([count(&other, 1), count(&other, 2)], [20, 30]);
    let differ = one.iter().zip(&other).filter(|(a, b)| a != b).count();
    assert!(
        differ > 20,
        "another seed, another assignment: {differ} cells differ"
    );
    // The shuffle draws from a stream of its own: with types that differ in nothing, the foam
    // heals exactly as with every cell of one type.
    let alike = |types: &str| {
        let text = format!(
            "seed = 3\n[foam]\n{HEX_99}\n[types]\n{types}\ncontact = [[0.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]]\n\
             [[types.cells]]\nname = \"A\"\n[[types.cells]]\nname = \"B\"\n"
        );
        let c = Config::from_toml_str(&text, "t.toml", None).unwrap();
        let sim = froth::init::prepare(&c).unwrap();
        (sim.grid.interior(), sim.cells.kinds().to_vec())
    };
    let (shuffled, kinds_shuffled) = alike("fractions = { A = 0.5, B = 0.5 }");
    let (plain, kinds_plain) = alike("start = \"A\"");
    assert_eq!(shuffled, plain);
    assert!(kinds_plain[1..].iter().all(|&k| k == 1));
    assert_eq!(kinds_shuffled[1..].iter().filter(|&&k| k == 1).count(), 50);
}

/// Which cells are of type A, over many seeds: each cell is A in a share f of the seeds
/// (binomial, within 4 SE for each of the 99 cells: a chance below 1 % that one falls out).
#[test]
fn the_shuffle_gives_every_cell_the_same_chance() {
    let cfg = typed(HEX_99, "fractions = { A = 0.3, B = 0.7 }", "");
    let seeds = 200u64;
    let mut a = [0u32; 100];
    let (w, h) = cfg.foam.lattice_size();
    let labels = froth::init::seeded_labels(&cfg, Arrangement::Hexagonal).unwrap();
    for seed in 0..seeds {
        let mut c = cfg.clone();
        c.seed = seed;
        // The assignment alone: the seeded foam typed, without its healing.
        let mut sim = froth::init::assemble(&c, &labels, None, 0).unwrap();
        froth::init::starts::type_cells(&mut sim, &c, &Default::default(), true).unwrap();
        for id in 1..100u32 {
            a[id as usize] += u32::from(sim.cells.kind(id) == 1);
        }
    }
    assert_eq!((w, h), (labels.width, labels.height));
    let n = seeds as f64;
    // 30 of the 99 cells are A in every seed (0.3·99 = 29.7 → 30).
    let p = 30.0 / 99.0;
    let se = (p * (1.0 - p) / n).sqrt();
    for (id, &k) in a.iter().enumerate().skip(1) {
        let share = f64::from(k) / n;
        assert!(
            (share - p).abs() < 4.0 * se,
            "cell {id}: A in {share} of the seeds, expected {p} ± {se}"
        );
    }
    assert_eq!(a.iter().sum::<u32>(), 30 * seeds as u32);
}

/// The same foam read from a numpy array and from a picture gets the same types by fractions
/// (the shuffle deals to the ids, which both readers number alike), and the obstacle's cell.
#[test]
fn fractions_type_a_files_foam_from_npy_and_from_png_alike() {
    let labels = froth::io::npy::read_labels(Path::new(&data("labels_12x10.npy"))).unwrap();
    let (w, h) = (labels.width, labels.height);
    let mut px = Vec::with_capacity(w * h * 3);
    for row in (0..h).rev() {
        for x in 0..w {
            let id = labels.ids[row * w + x];
            px.extend_from_slice(&[(id * 50) as u8, 30, 200 - (id * 20) as u8]);
        }
    }
    let tmp = tempfile::tempdir().unwrap();
    let png = tmp.path().join("foam.png");
    std::fs::write(&png, froth::io::image::encode_png(w, h, &px).unwrap()).unwrap();
    let shares = "fractions = { A = 0.5, C = 0.5 }";
    let rest =
        "[[obstacles]]\ntype = \"rock\"\nshape = \"disc\"\ncenter = [9.0, 7.0]\nradius = 1.0\n";
    let from_npy = format!(
        "init = {{ from_npy = \"{}\" }}\nbubble_area = 25",
        data("labels_12x10.npy")
    );
    let from_png = format!(
        "init = {{ from_png = \"{}\", cavity_rgb = [0, 30, 200] }}\nbubble_area = 25",
        png.display()
    );
    let a = froth::init::prepare(&typed(&from_npy, shares, rest)).unwrap();
    let b = froth::init::prepare(&typed(&from_png, shares, rest)).unwrap();
    assert_eq!(a.grid.interior(), b.grid.interior());
    assert_eq!(a.cells.kinds(), b.cells.kinds());
    let k = a.cells.kinds();
    assert_eq!(k.len(), 6, "the medium, four cells, the disc");
    assert_eq!(k[5], 4);
    assert_eq!(k[1..5].iter().filter(|&&t| t == 1).count(), 2);
    assert_eq!(k[1..5].iter().filter(|&&t| t == 3).count(), 2);
    // The disc of radius 1 at (9, 7): the four sites around its centre.
    assert_eq!(sites_of(&a.grid, 5), disc(9.0, 7.0, 1.0, w, h));
    assert_eq!(sites_of(&a.grid, 5).len(), 4);
}

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/starts")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn a_types_array_types_a_files_foam_cell_by_cell() {
    let cfg = Config::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/configs/good/cell_types_from_npy.toml"),
    )
    .unwrap();
    let sim = froth::init::prepare(&cfg).unwrap();
    // labels_12x10.npy: the medium in columns 0–1, cells 1–4 the quadrants of the rest;
    // types_12x10.npy gives them A, B, B, A; the two obstacles are cells 5 and 6 (rock, 3).
    assert_eq!(sim.cells.kinds(), [0, 1, 2, 2, 1, 3, 3]);
    let sites = |id: u32| -> BTreeSet<(usize, usize)> {
        (0..10)
            .flat_map(|y| (0..12).map(move |x| (x, y)))
            .filter(|&(x, y)| sim.grid.get(x, y) == id)
            .collect()
    };
    // mask_12x10.npy: x = 8..9, y = 2..4; the 2×2 rectangle centred at (4, 8): x = 3..4, y = 7..8.
    let mask: BTreeSet<_> = (2..5).flat_map(|y| (8..10).map(move |x| (x, y))).collect();
    let rectangle: BTreeSet<_> = (7..9).flat_map(|y| (3..5).map(move |x| (x, y))).collect();
    assert_eq!(sites(5), mask);
    assert_eq!(sites(6), rectangle);
    // Each obstacle's target is its own area (a frozen cell's area term is 0); the others
    // keep foam.bubble_area.
    assert_eq!(sim.cells.targets()[5..], [6.0, 4.0]);
    assert_eq!(sim.cells.areas(), [20, 25, 19, 21, 25, 6, 4]);
}

#[test]
fn a_types_array_types_a_seeded_foam_by_the_majority_of_each_cells_sites() {
    let cfg = typed(HEX_99, "", "");
    let (w, h) = cfg.foam.lattice_size();
    // Type 1 left of x = 20, 2 right of it, 3 above y = 30, 0 in one corner (no vote).
    let type_at = |x: usize, y: usize| -> u8 {
        if x < 6 && y < 6 {
            0
        } else if y >= 30 {
            3
        } else if x < 20 {
            1
        } else {
            2
        }
    };
    let array: Vec<u32> = (0..w * h)
        .map(|i| u32::from(type_at(i % w, i / w)))
        .collect();
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("types.npy");
    std::fs::write(&path, froth::io::npy::encode_labels(&array, w, h).unwrap()).unwrap();
    let mut with = cfg.clone();
    with.types.from_npy = Some(path.clone());
    with.validate("test").unwrap();
    let got = kinds(&with);
    let seeded = froth::init::seeded_labels(&cfg, Arrangement::Hexagonal).unwrap();
    let mut votes = vec![[0usize; 5]; got.len()];
    for (i, &id) in seeded.ids.iter().enumerate() {
        votes[id as usize][type_at(i % w, i / w) as usize] += 1;
    }
    let mut mixed = 0;
    for id in 1..got.len() {
        let v = &votes[id];
        let most = (1..5).map(|k| v[k]).max().unwrap();
        let expected = (1..5).find(|&k| v[k] == most).unwrap() as u8;
        assert_eq!(got[id], expected, "cell {id}: votes {v:?}");
        mixed += usize::from((1..5).filter(|&k| v[k] > 0).count() > 1);
    }
    assert!(mixed > 10, "{mixed} cells straddle a boundary of the array");
    // A seeded cell wholly of type 0 is refused, naming it.
    let zeros = vec![0u32; w * h];
    std::fs::write(&path, froth::io::npy::encode_labels(&zeros, w, h).unwrap()).unwrap();
    let err = froth::init::prepare(&with).err().unwrap().to_string();
    assert!(
        err.contains("types.from_npy: every one of cell 1's"),
        "{err}"
    );
}

/// The union of the cells (every site but the medium's): its site count, the eigenvalues of
/// its second moments and the angle of the major axis from +x, degrees.
fn union_shape(grid: &froth::lattice::Grid, skip: &[u32]) -> (usize, f64, f64, f64) {
    let mut pts = Vec::new();
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let id = grid.get(x, y);
            if id != 0 && !skip.contains(&id) {
                pts.push((x as f64 + 0.5, y as f64 + 0.5));
            }
        }
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for &(x, y) in &pts {
        sxx += (x - mx).powi(2) / n;
        syy += (y - my).powi(2) / n;
        sxy += (x - mx) * (y - my) / n;
    }
    let mid = (sxx + syy) / 2.0;
    let root = (((sxx - syy) / 2.0).powi(2) + sxy * sxy).sqrt();
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    (pts.len(), mid + root, mid - root, angle.to_degrees())
}

#[test]
fn an_aggregate_is_an_ellipse_of_the_requested_cells_in_the_medium() {
    for (arrangement, cells, aspect, angle) in [
        ("hexagonal", 40, 1.0, 0.0),
        ("hexagonal", 36, 2.0, 30.0),
        ("voronoi", 40, 2.0, 0.0),
        ("voronoi", 30, 1.5, -60.0),
    ] {
        for seed in [1u64, 2] {
            let text = format!(
                "seed = {seed}\n[foam]\ninit = \"{arrangement}\"\nbubbles_x = 12\nbubbles_y = 12\nbubble_area = 40\n\
                 [cavity]\narea_ratio = 0.0\n[aggregate]\ncells = {cells}\naspect = {aspect}\nangle_deg = {angle}\n"
            );
            let cfg = Config::from_toml_str(&text, "t.toml", None).unwrap();
            let what =
                format!("{arrangement} {cells} cells, aspect {aspect}, {angle}°, seed {seed}");
            let sim = froth::init::prepare(&cfg).unwrap();
            let (w, h) = (sim.grid.width(), sim.grid.height());
            let alive: Vec<u32> = sim
                .cells
                .cell_ids()
                .filter(|&id| sim.cells.area(id) > 0)
                .collect();
            assert_eq!(alive.len(), cells, "{what}: the cells");
            assert_eq!(
                sim.cells.len(),
                cells + 1,
                "{what}: the medium and the cells"
            );
            // Every cell inside the ellipse (semi-axes from its area, cells × 40 sites,
            // centred in the lattice), within 1.5 sites of its outline.
            let area = cells as f64 * 40.0;
            let a = (area * aspect / std::f64::consts::PI).sqrt();
            let b = a / aspect;
            let (s, c) = f64::to_radians(angle).sin_cos();
            let (cx, cy) = (w as f64 / 2.0, h as f64 / 2.0);
            for y in 0..h {
                for x in 0..w {
                    if sim.grid.get(x, y) == 0 {
                        continue;
                    }
                    let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                    let (u, v) = (dx * c + dy * s, -dx * s + dy * c);
                    let inside = (u / (a + 1.5)).powi(2) + (v / (b + 1.5)).powi(2) <= 1.0;
                    assert!(inside, "{what}: site ({x}, {y}) outside the ellipse");
                }
            }
            let (sites, l1, l2, major) = union_shape(&sim.grid, &[]);
            assert!(
                (sites as f64 - area).abs() <= 0.02 * area,
                "{what}: {sites} sites, the ellipse {area}"
            );
            // A uniform ellipse's second moments are a²/4 and b²/4: the aspect is √(l1/l2).
            let measured = (l1 / l2).sqrt();
            assert!(
                (measured - aspect).abs() <= 0.03 * aspect,
                "{what}: measured aspect {measured}"
            );
            if aspect > 1.0 {
                let off = (major - angle + 90.0).rem_euclid(180.0) - 90.0;
                assert!(off.abs() < 2.0, "{what}: major axis at {major}°");
            }
            // Healed: every cell whole and within 5 % of its target.
            let health = froth::measure::foam_health(&sim.grid, &sim.cells, sim.frozen_kinds);
            assert_eq!(health.bubbles_fragmented, 0, "{what}");
            assert!(health.max_area_deviation <= 0.05, "{what}: {health:?}");
        }
    }
}

/// The sites whose centre lies within `r` of `(cx, cy)`.
fn disc(cx: f64, cy: f64, r: f64, w: usize, h: usize) -> BTreeSet<(usize, usize)> {
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| (x as f64 + 0.5 - cx).powi(2) + (y as f64 + 0.5 - cy).powi(2) <= r * r)
        .collect()
}

fn sites_of(grid: &froth::lattice::Grid, id: u32) -> BTreeSet<(usize, usize)> {
    (0..grid.height())
        .flat_map(|y| (0..grid.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| grid.get(x, y) == id)
        .collect()
}

#[test]
fn obstacles_are_exactly_their_shapes_and_never_move_in_a_hot_run() {
    use froth::engine::Sampler;
    // A foam around a cavity; a disc across bubbles and the cavity's edge, a rectangle
    // elsewhere.
    let foam = "init = \"voronoi\"\nbubbles_x = 12\nbubbles_y = 12\nbubble_area = 40\n[cavity]\narea_ratio = 6.0";
    let rest = "[[obstacles]]\ntype = \"rock\"\nshape = \"disc\"\ncenter = [31.3, 22.8]\nradius = 6.5\n\
                [[obstacles]]\ntype = \"rock\"\nshape = \"rectangle\"\ncenter = [12.0, 41.5]\nsize = [7, 4]\n";
    let cfg = typed(foam, "start = \"A\"", rest);
    let seeded = froth::init::seeded_labels(&cfg, Arrangement::Voronoi).unwrap();
    let n_seeded = *seeded.ids.iter().max().unwrap() as usize;
    for sampler in [Sampler::Naive, Sampler::Skip, Sampler::Auto] {
        let mut sim = froth::init::prepare(&cfg).unwrap();
        let (w, h) = (sim.grid.width(), sim.grid.height());
        let n = sim.cells.len() as u32;
        let (d, r) = (n - 2, n - 1);
        assert_eq!(sim.cells.kind(d), 4);
        assert_eq!(sim.cells.kind(r), 4);
        let expected_disc = disc(31.3, 22.8, 6.5, w, h);
        assert_eq!(sites_of(&sim.grid, d), expected_disc, "the rasterised disc");
        // A 7×4 rectangle centred at (12, 41.5): centres in [8.5, 15.5) × [39.5, 43.5).
        let expected_rect: BTreeSet<_> = (39..43)
            .flat_map(|y| (8..15).map(move |x| (x, y)))
            .collect();
        assert_eq!(expected_rect.len(), 28, "w·h sites");
        assert_eq!(sites_of(&sim.grid, r), expected_rect);
        // The foam made room: round(taken / bubble_area) fewer bubbles than seeded, ids
        // 1..n − 2 each with sites, whole and near its target after the healing.
        let taken = seeded
            .ids
            .iter()
            .enumerate()
            .filter(|&(i, &id)| {
                id != 0
                    && (expected_disc.contains(&(i % w, i / w))
                        || expected_rect.contains(&(i % w, i / w)))
            })
            .count();
        let dropped = (taken as f64 / 40.0).round() as usize;
        assert_eq!(d as usize - 1, n_seeded - dropped, "{taken} sites taken");
        assert!((1..d).all(|id| sim.cells.area(id) > 0));
        let parts = froth::measure::connectivity::pieces(&sim.grid, sim.cells.len());
        for id in 1..d {
            assert_eq!(parts[id as usize].len(), 1, "cell {id} whole");
            let dev = (sim.cells.area(id) as f64 - 40.0).abs() / 40.0;
            assert!(dev <= 0.05, "cell {id}: area {}", sim.cells.area(id));
        }
        sim.sampler = sampler;
        let before = sim.grid.interior();
        let accepted = sim.stats.accepted;
        sim.run_mcs(1000, 4.0);
        assert_eq!(sites_of(&sim.grid, d), expected_disc, "{sampler:?}");
        assert_eq!(sites_of(&sim.grid, r), expected_rect, "{sampler:?}");
        assert_eq!(sim.cells.area(d) as usize, expected_disc.len());
        let moved = before
            .iter()
            .zip(sim.grid.interior())
            .filter(|(a, b)| **a != *b)
            .count();
        assert!(
            moved > 1000 && sim.stats.accepted > accepted,
            "{sampler:?}: {moved} sites changed"
        );
        let tracked = sim.energy();
        let recomputed = sim.correct_energy();
        assert!((tracked - recomputed).abs() < 1e-6 * recomputed.abs().max(1.0));
    }
}

#[test]
fn a_files_foam_keeps_its_ids_and_a_cell_an_obstacle_covers_stays_with_no_site() {
    // The rectangle covers cell 1 (x = 2..6, y = 0..4) whole: cell 1 is left with area 0,
    // the others keep their ids, the obstacle is cell 5; the engine runs on, the tracked
    // energy equal to the recomputed one, cell 1 never regaining a site.
    let foam = format!(
        "init = {{ from_npy = \"{}\" }}\nbubble_area = 25",
        data("labels_12x10.npy")
    );
    let rest = "[[obstacles]]\ntype = \"rock\"\nshape = \"rectangle\"\ncenter = [4.5, 2.5]\nsize = [5, 5]\n";
    let cfg = typed(&foam, "", rest);
    let mut sim = froth::init::prepare(&cfg).unwrap();
    assert_eq!(sim.cells.areas(), [20, 0, 25, 25, 25, 25]);
    assert_eq!(sim.cells.kinds(), [0, 1, 1, 1, 1, 4]);
    sim.run_mcs(300, 2.0);
    assert_eq!(sim.cells.area(1), 0);
    assert_eq!(sim.cells.area(5), 25);
    let tracked = sim.energy();
    assert!((tracked - sim.correct_energy()).abs() < 1e-6);
}

#[test]
fn a_resumed_run_with_fractions_and_obstacles_is_the_uninterrupted_one() {
    let foam = "init = \"voronoi\"\nbubbles_x = 8\nbubbles_y = 8\nbubble_area = 30\n[cavity]\narea_ratio = 0.0";
    let rest = "[[obstacles]]\ntype = \"rock\"\nshape = \"disc\"\nradius = 4.0\n";
    let mut cfg = typed(foam, "fractions = { A = 0.4, B = 0.35, C = 0.25 }", rest);
    // Stiff enough for 30-site cells of three contact energies to heal within 5 % of 30.
    for t in &mut cfg.types.cells[..3] {
        t.lambda_area = 4.0;
    }
    cfg.protocol.hot_mcs = 6;
    cfg.protocol.cold_mcs = 4;
    cfg.validate("test").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let (sessions, _) = common::run_whole_and_stopped_after_every_mcs(&cfg, tmp.path());
    assert!(sessions > 30, "{sessions} sessions");
    let (whole, split) = (tmp.path().join("whole"), tmp.path().join("split"));
    for file in [
        "timeseries.csv",
        "summary.json",
        "snapshots/lattice_40.npy",
        "snapshots/cells_40.csv",
    ] {
        let a = std::fs::read(whole.join(file)).unwrap();
        let b = std::fs::read(split.join(file)).unwrap();
        assert!(a == b, "{file} differs");
    }
    // The types are in the cells table: three types and the rock, as the start gave them
    // (no medium: it has no site without a cavity).
    let cells = std::fs::read_to_string(whole.join("snapshots/cells_40.csv")).unwrap();
    let types: BTreeSet<&str> = cells
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(1))
        .collect();
    assert_eq!(types, ["1", "2", "3", "4"].into_iter().collect());
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// A checkpoint of the format before types (`FROTHCK2`, no `kinds`) of a run of one start
/// type resumes to the same run: every cell has the start's type, as it had.
#[test]
fn a_checkpoint_from_before_types_still_resumes() {
    let foam = "init = \"hexagonal\"\nbubbles_x = 8\nbubbles_y = 8\nbubble_area = 30\n[cavity]\narea_ratio = 3.0";
    let mut cfg = typed(foam, "start = \"B\"", "");
    cfg.protocol.cycles = 2;
    cfg.output.checkpoint_every = 1;
    cfg.output.checkpoint_seconds = 0.0;
    let tmp = tempfile::tempdir().unwrap();
    common::run_quietly(&cfg, &tmp.path().join("whole"), &froth::Stop::new());
    let split = tmp.path().join("split");
    let stop = froth::Stop::new();
    stop.request();
    let outcome = common::run_quietly(&cfg, &split, &stop);
    assert!(
        matches!(outcome, froth::experiment::Outcome::Interrupted { .. }),
        "{outcome:?}"
    );
    // Rewrite the checkpoint as froth before types wrote it.
    let path = split.join("checkpoint.bin");
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"FROTHCK3");
    let len = u64::from_le_bytes(bytes[8..16].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&bytes[16..16 + len]).unwrap();
    let kinds = header.as_object_mut().unwrap().remove("kinds").unwrap();
    assert!(kinds.as_array().unwrap()[1..].iter().all(|k| k == 2));
    let json = serde_json::to_vec(&header).unwrap();
    let mut old = b"FROTHCK2".to_vec();
    old.extend_from_slice(&(json.len() as u64).to_le_bytes());
    old.extend_from_slice(&json);
    old.extend_from_slice(&bytes[16 + len..bytes.len() - 8]);
    let sum = fnv1a(&old);
    old.extend_from_slice(&sum.to_le_bytes());
    std::fs::write(&path, old).unwrap();
    let outcome = common::resume_quietly(&split, &froth::Stop::new());
    assert!(
        matches!(outcome, froth::experiment::Outcome::Complete(_)),
        "{outcome:?}"
    );
    for file in ["timeseries.csv", "summary.json"] {
        let a = std::fs::read(tmp.path().join("whole").join(file)).unwrap();
        let b = std::fs::read(split.join(file)).unwrap();
        assert!(a == b, "{file} differs");
    }
}

#[test]
fn good_starts_run_and_bad_ones_exit_2_writing_nothing() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/configs");
    let tmp = tempfile::tempdir().unwrap();
    for good in ["cell_type_starts.toml", "cell_types_from_npy.toml"] {
        let out = tmp.path().join(good);
        let o = common::process::froth()
            .arg("run")
            .arg(root.join("good").join(good))
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{good}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let written = std::fs::read_to_string(out.join("config.toml")).unwrap();
        let again = Config::from_toml_str(&written, "config.toml", None).unwrap();
        assert_eq!(
            again,
            Config::from_file(&root.join("good").join(good)).unwrap()
        );
    }
    let mut checked = 0;
    for bad in std::fs::read_dir(root.join("bad")).unwrap() {
        let path = bad.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if !name.starts_with("starts_") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = text
            .lines()
            .next()
            .unwrap()
            .strip_prefix("# error: ")
            .unwrap();
        let err = common::process::assert_run_refused(&path, &tmp.path().join(&name));
        assert!(
            err.contains(expected),
            "{name}: expected `{expected}`, got `{err}`"
        );
        checked += 1;
    }
    assert!(checked >= 20, "{checked} bad starts");
}

/// The study's default run is byte-identical to main's binary before starts existed
/// (`/tmp/froth-main`; run with `--ignored` where it is).
#[test]
#[ignore]
fn the_default_run_is_byte_identical_to_mains_binary() {
    let main = Path::new("/tmp/froth-main");
    assert!(main.exists(), "needs main's binary at /tmp/froth-main");
    let tmp = tempfile::tempdir().unwrap();
    for (bin, out) in [
        (main.to_path_buf(), "main"),
        (Path::new(env!("CARGO_BIN_EXE_froth")).to_path_buf(), "this"),
    ] {
        let o = std::process::Command::new(bin)
            .args(["run", "--set", "protocol.cycles=2", "--out"])
            .arg(tmp.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    common::process::assert_same_run(&tmp.path().join("main"), &tmp.path().join("this"));
}

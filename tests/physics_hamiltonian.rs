//! ΔH of every copy equals H(after) − H(before), for random lattices, energies and orders.

mod common;

use common::{cells, grid_from, hamiltonian};
use froth::cells::kind;
use froth::cells::Cells;
use froth::hamiltonian::IntegerEnergy;
use froth::lattice::{BoundaryY, Grid};
use proptest::prelude::*;

fn boundary() -> impl Strategy<Value = BoundaryY> {
    prop_oneof![Just(BoundaryY::Walls), Just(BoundaryY::Periodic)]
}

/// A random lattice's description: neighbour order, boundary, `w`×`h` sites of `n` cells,
/// labels drawn from `seed_labels`.
#[derive(Debug, Clone)]
struct LatticeCase {
    order: usize,
    by: BoundaryY,
    size: (usize, usize, usize),
    seed_labels: Vec<u32>,
}

/// Lattices of 9–13 sites a side, every order and boundary, `min_cells` to 6 cells.
fn lattice_case(min_cells: usize) -> impl Strategy<Value = LatticeCase> {
    (
        1usize..=froth::lattice::MAX_ORDER,
        boundary(),
        (9usize..14, 9usize..14, min_cells..7),
        proptest::collection::vec(0u32..1000, 13 * 13),
    )
        .prop_map(|(order, by, size, seed_labels)| LatticeCase {
            order,
            by,
            size,
            seed_labels,
        })
}

/// The lattice of `case`, padded for its order, and its cell table (targets `target`) with
/// the areas counted.
fn random_lattice(case: &LatticeCase, target: f64) -> (Grid, Cells) {
    let LatticeCase {
        order,
        by,
        size: (w, h, n),
        ref seed_labels,
    } = *case;
    let labels: Vec<u32> = (0..w * h)
        .map(|i| seed_labels[i % seed_labels.len()] % n as u32)
        .collect();
    let pad = froth::lattice::Neighborhood::new(order).unwrap().reach();
    let mut c = cells(n, target);
    let grid = grid_from(&labels, w, h, pad, by, c.wall_id());
    c.recount(grid.interior().iter());
    (grid, c)
}

/// A move drawn as (site, new id) placed on the lattice: (x, y, storage index, old id, new id).
fn decode_move(
    grid: &Grid,
    n: usize,
    (site, new): (usize, u32),
) -> (usize, usize, usize, u32, u32) {
    let (w, h) = (grid.width(), grid.height());
    let site = site % (w * h);
    let (x, y) = (site % w, site / w);
    let idx = grid.index(x, y);
    (x, y, idx, grid.at(idx), new % n as u32)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn delta_h_equals_full_recomputation(
        case in lattice_case(2),
        j in proptest::collection::vec(0.0f64..5.0, 4),
        lambda in proptest::collection::vec(0.0f64..3.0, 2),
        target in 1.0f64..40.0,
        moves in proptest::collection::vec((0usize..169, 0u32..1000), 1..20),
        uniform in proptest::bool::ANY,
    ) {
        let (order, by, (_, _, n)) = (case.order, case.by, case.size);
        let (mut grid, mut c) = random_lattice(&case, target);
        let (cv, bb, wl) = (kind::CAVITY as usize, kind::BUBBLE as usize, kind::WALL as usize);
        // Half the cases have one J for every pair: the counting (and vector) kernels.
        let j: Vec<f64> = if uniform { vec![j[0]; 4] } else { j };
        let mut jm = [[0.0; kind::COUNT]; kind::COUNT];
        jm[bb][bb] = j[0];
        jm[cv][bb] = j[1]; jm[bb][cv] = j[1];
        jm[cv][wl] = j[2]; jm[wl][cv] = j[2];
        jm[bb][wl] = j[3]; jm[wl][bb] = j[3];
        let ham = hamiltonian(order, jm, lambdas(lambda[0], lambda[1]), &grid);
        for m in moves {
            let (x, y, idx, old, new) = decode_move(&grid, n, m);
            let before = ham.total(&grid, &c);
            let dh = ham.delta_h(&grid, &c, idx, old, new);
            if old != new {
                grid.set(x, y, new);
                c.transfer(old, new);
            }
            let after = ham.total(&grid, &c);
            prop_assert_eq!(ham.adhesion.uniform_j().is_some(), uniform || (j[0] == j[1] && j[1] == j[2] && j[2] == j[3]));
            prop_assert!((after - before - if old == new { 0.0 } else { dh }).abs() < 1e-9 * (1.0 + before.abs()),
                "order {order} {by:?}: ΔH {dh} vs H after−before {}", after - before);
        }
    }

    /// With one integer J and integer λ and targets, the integer form gives the same ΔH as the
    /// floating-point Hamiltonian, move after move; with a fractional parameter it declines.
    #[test]
    fn integer_delta_h_equals_the_floating_point_one(
        case in lattice_case(2),
        j in 0i32..5,
        lambda in proptest::collection::vec(0i32..4, 2),
        target in 1i32..40,
        moves in proptest::collection::vec((0usize..169, 0u32..1000), 1..20),
        fractional in 0usize..4,
    ) {
        let (order, n) = (case.order, case.size.2);
        let (mut grid, mut c) = random_lattice(&case, target as f64);
        let mut jm = [[j as f64; kind::COUNT]; kind::COUNT];
        let mut lam = lambdas(lambda[0] as f64, lambda[1] as f64);
        match fractional {
            1 => jm = [[j as f64 + 0.5; kind::COUNT]; kind::COUNT],
            2 => lam[1] += 0.25,
            3 => c.set_target(1, target as f64 + 0.5),
            _ => {}
        }
        let ham = hamiltonian(order, jm, lam, &grid);
        let integer = IntegerEnergy::new(&ham, &c);
        prop_assert_eq!(integer.is_some(), fractional == 0);
        let Some(mut integer) = integer else { return Ok(()) };
        for m in moves {
            let (x, y, idx, old, new) = decode_move(&grid, n, m);
            if old == new {
                continue;
            }
            let dh = ham.delta_h(&grid, &c, idx, old, new);
            prop_assert_eq!(integer.delta_h(&ham, &c, grid.raw(), idx, old, new) as f64, dh);
            grid.set(x, y, new);
            c.transfer(old, new);
            integer.transfer(old, new);
        }
    }

    /// With integer J that differ for the medium's pairs (id 0, the cavity's type: a wet
    /// foam's liquid) and the wall's, integer λ and targets, the integer form counts both ids'
    /// neighbours and the walls in reach, and gives the floating-point ΔH move after move, on
    /// walled and periodic lattices of every order; with the medium's id turned into a
    /// bubble it still agrees. With two cell types (a contact matrix) it looks up each
    /// neighbour's type and agrees too; with a fractional J among them it declines.
    #[test]
    fn integer_delta_h_by_medium_or_type_equals_the_floating_point_one(
        case in lattice_case(2),
        j in proptest::collection::vec(0i32..6, 4),
        lambda in proptest::collection::vec(0i32..4, 2),
        target in 1i32..40,
        moves in proptest::collection::vec((0usize..169, 0u32..1000), 1..30),
        variant in 0usize..5,
        j_other in proptest::collection::vec(0i32..20, 3),
    ) {
        let (order, n) = (case.order, case.size.2);
        let (mut grid, mut c) = random_lattice(&case, target as f64);
        let (cv, bb, wl) = (kind::CAVITY as usize, kind::BUBBLE as usize, kind::WALL as usize);
        let mut jm = [[0.0; kind::COUNT]; kind::COUNT];
        // Never uniform: J(bubble, bubble) differs from J(bubble, medium).
        jm[bb][bb] = j[0] as f64;
        jm[cv][bb] = (j[0] + 1 + j[1]) as f64; jm[bb][cv] = jm[cv][bb];
        jm[cv][wl] = j[2] as f64; jm[wl][cv] = j[2] as f64;
        jm[bb][wl] = j[3] as f64; jm[wl][bb] = j[3] as f64;
        // A second cell type (2) for cell 2, with J of its own against every type.
        let two_types = variant >= 2 && n > 2;
        if two_types {
            c.set_kind(2, 2);
            let fractional = if variant == 4 { 0.5 } else { 0.0 };
            for (other, &jo) in [cv, bb, wl].iter().zip(&j_other) {
                jm[2][*other] = jo as f64 + fractional;
                jm[*other][2] = jm[2][*other];
            }
            jm[2][2] = (j_other[0] + j_other[1]) as f64;
        }
        if variant == 1 {
            c.set_kind(0, kind::BUBBLE);
        }
        let mut lam = lambdas(lambda[0] as f64, lambda[1] as f64);
        lam[2] = lambda[1] as f64 + 1.0;
        let ham = hamiltonian(order, jm, lam, &grid);
        prop_assert!(ham.adhesion.uniform_j().is_none());
        let integer = IntegerEnergy::new(&ham, &c);
        prop_assert_eq!(integer.is_some(), !(two_types && variant == 4));
        let Some(mut integer) = integer else { return Ok(()) };
        prop_assert_eq!((integer.by_medium(), integer.by_type()), (!two_types, two_types));
        for m in moves {
            let (x, y, idx, old, new) = decode_move(&grid, n, m);
            if old == new {
                continue;
            }
            let dh = ham.delta_h(&grid, &c, idx, old, new);
            prop_assert_eq!(integer.delta_h(&ham, &c, grid.raw(), idx, old, new) as f64, dh,
                "order {} {:?}: copy {} → {} at ({}, {})", order, case.by, old, new, x, y);
            grid.set(x, y, new);
            c.transfer(old, new);
            integer.transfer(old, new);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// With one J for every pair, the boundary energy is J × the unlike pairs: counted here
    /// from every site over its whole stencil, where a pair of two sites is seen twice and a
    /// site–wall pair once.
    #[test]
    fn uniform_boundary_energy_counts_every_unlike_pair_once(
        case in lattice_case(1),
        j in 0.25f64..4.0,
    ) {
        let (order, by, (w, h, _)) = (case.order, case.by, case.size);
        let (grid, c) = random_lattice(&case, 10.0);
        let ham = hamiltonian(order, [[j; kind::COUNT]; kind::COUNT], [0.0; kind::COUNT], &grid);
        prop_assert!(ham.adhesion.uniform_j().is_some());
        let stencil = froth::lattice::Neighborhood::new(order).unwrap();
        let (mut seen, mut walls) = (0u64, 0u64);
        for y in 0..h {
            for x in 0..w {
                for &(dx, dy) in stencil.offsets() {
                    let nb = grid.neighbor(x, y, dx, dy);
                    seen += u64::from(nb != grid.get(x, y));
                    walls += u64::from(nb == c.wall_id());
                }
            }
        }
        let expected = j * ((seen + walls) / 2) as f64;
        let total = ham.adhesion.total(&grid, &c);
        prop_assert!((total - expected).abs() <= 1e-12 * expected.max(1.0),
            "order {order} {by:?}: total {total}, pairs counted {expected}");
    }
}

#[test]
fn straight_interface_energy_is_counted_exactly() {
    // Two halves of a 10×10 periodic lattice: two straight vertical interfaces of length 10.
    // With order 5, each unit length of a vertical interface crosses Σ|dx| over the half
    // stencil's offsets with dx > 0 … counted directly: 15 unlike pairs per unit length.
    let (w, h) = (10, 10);
    let labels: Vec<u32> = (0..w * h).map(|i| u32::from(i % w >= 5)).collect();
    let c = {
        let mut c = cells(2, 50.0);
        c.set_kind(0, kind::BUBBLE);
        c
    };
    let grid = grid_from(&labels, w, h, 2, BoundaryY::Periodic, c.wall_id());
    let mut jm = [[0.0; kind::COUNT]; kind::COUNT];
    jm[1][1] = 1.0;
    let ham = hamiltonian(5, jm, [0.0; kind::COUNT], &grid);
    assert_eq!(ham.adhesion.total(&grid, &c), 2.0 * 10.0 * 15.0);
}

#[test]
fn wall_pairs_cost_j_wall_on_both_edges() {
    // A single cell filling a 9×9 walled lattice: only site–wall pairs cost anything.
    // Per unit of wall length, order 5 has 15 pairs crossing a horizontal line; two walls.
    let (w, h) = (9, 9);
    let c = cells(1, 81.0);
    let grid = grid_from(&vec![0; w * h], w, h, 2, BoundaryY::Walls, c.wall_id());
    let mut jm = [[0.0; kind::COUNT]; kind::COUNT];
    let wall = kind::WALL as usize;
    jm[0][wall] = 2.5;
    jm[wall][0] = 2.5;
    let ham = hamiltonian(5, jm, [0.0; kind::COUNT], &grid);
    assert_eq!(ham.adhesion.total(&grid, &c), 2.5 * 2.0 * 9.0 * 15.0);
}

/// λ by type: the cavity's and the bubbles', 0 for every other type.
fn lambdas(cavity: f64, bubble: f64) -> [f64; kind::COUNT] {
    let mut l = [0.0; kind::COUNT];
    l[kind::CAVITY as usize] = cavity;
    l[kind::BUBBLE as usize] = bubble;
    l
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    /// The AVX2 counts of the 5×5 square (the x86-64-v3 and v4 loops' kernel for order 5)
    /// equal the neighbours counted one by one, at every interior site (the last row's and
    /// column's included: their loads reach furthest into the padding and the spare ids) and
    /// for every other id, walled and periodic. Skipped on a processor without AVX2.
    #[test]
    fn avx2_square5_counts_equal_the_neighbours_counted_one_by_one(
        case in lattice_case(2),
        width in 9usize..14,
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if !std::arch::is_x86_feature_detected!("avx2") {
                return Ok(());
            }
            let case = LatticeCase { order: 5, size: (width, case.size.1, case.size.2), ..case };
            let n = case.size.2;
            let (grid, _) = random_lattice(&case, 10.0);
            let mut jm = [[1.0; kind::COUNT]; kind::COUNT];
            jm[kind::CAVITY as usize][kind::BUBBLE as usize] = 2.0;
            jm[kind::BUBBLE as usize][kind::CAVITY as usize] = 2.0;
            let ham = hamiltonian(5, jm, lambdas(1.0, 1.0), &grid);
            let adhesion = &ham.adhesion;
            prop_assert_eq!(adhesion.square(), Some(5));
            let stride = grid.stride() as isize;
            for y in 0..grid.height() {
                for x in 0..grid.width() {
                    let idx = grid.index(x, y);
                    let old = grid.at(idx);
                    // A copy needs a new id: the kernels' callers never pass old == new.
                    for new in (0..n as u32).filter(|&new| new != old) {
                        let (mut n_old, mut n_new) = (0, 0);
                        for dy in -2isize..=2 {
                            for dx in -2isize..=2 {
                                if (dx, dy) == (0, 0) {
                                    continue;
                                }
                                let id = grid.at((idx as isize + dy * stride + dx) as usize);
                                n_old += (id == old) as i32;
                                n_new += (id == new) as i32;
                            }
                        }
                        // SAFETY: the stencil is the 5×5 square and the processor has AVX2.
                        let (each, difference) = unsafe {
                            (
                                adhesion.count_each_square5_avx2(grid.raw(), idx, old, new),
                                adhesion.count_difference_square5_avx2(grid.raw(), idx, old, new),
                            )
                        };
                        prop_assert_eq!(each, (n_old, n_new), "({}, {}) {:?}", x, y, case.by);
                        prop_assert_eq!(difference, n_old - n_new);
                    }
                }
            }
        }
    }
}

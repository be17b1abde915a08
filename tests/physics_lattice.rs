//! Neighbour stencils and the ghost-layer lattice.

mod common;

use froth::lattice::{BoundaryY, Grid, Neighborhood, MAX_ORDER};

#[test]
fn shell_sizes_match_the_square_lattice() {
    let n = Neighborhood::new(MAX_ORDER).unwrap();
    // d² = 1, 2, 4, 5, 8, 9, 10, 13, 16, 17
    assert_eq!(n.shell_sizes(), &[4, 4, 4, 8, 4, 4, 8, 8, 4, 8]);
    let cumulative: Vec<usize> = (1..=6)
        .map(|o| Neighborhood::new(o).unwrap().len())
        .collect();
    assert_eq!(cumulative, vec![4, 8, 12, 20, 24, 28]);
}

#[test]
fn order_five_is_everything_within_distance_sqrt8() {
    let n = Neighborhood::new(5).unwrap();
    let mut expected = Vec::new();
    for dy in -3i32..=3 {
        for dx in -3i32..=3 {
            let d2 = dx * dx + dy * dy;
            if d2 > 0 && d2 <= 8 {
                expected.push((dx, dy));
            }
        }
    }
    let mut got = n.offsets().to_vec();
    got.sort();
    expected.sort();
    assert_eq!(got, expected);
    assert_eq!(n.reach(), 2);
    assert_eq!(n.half_offsets().count(), 12);
}

#[test]
fn orders_outside_the_supported_range_are_refused() {
    assert!(Neighborhood::new(0).is_none());
    assert!(Neighborhood::new(MAX_ORDER + 1).is_none());
}

#[test]
fn ghosts_follow_every_write_periodic_and_walls() {
    for by in [BoundaryY::Periodic, BoundaryY::Walls] {
        let (w, h, pad) = (9, 7, 3);
        let mut g = Grid::new(w, h, pad, by, 999, 0);
        let mut k = 1;
        for y in 0..h {
            for x in 0..w {
                g.set(x, y, k);
                k += 1;
            }
        }
        for y in 0..h {
            for x in 0..w {
                for dy in -(pad as i32)..=pad as i32 {
                    for dx in -(pad as i32)..=pad as i32 {
                        let nx = (x as i32 + dx).rem_euclid(w as i32) as usize;
                        let ny = y as i32 + dy;
                        let expected = match by {
                            BoundaryY::Periodic => g.get(nx, ny.rem_euclid(h as i32) as usize),
                            BoundaryY::Walls if ny < 0 || ny >= h as i32 => 999,
                            BoundaryY::Walls => g.get(nx, ny as usize),
                        };
                        assert_eq!(
                            g.neighbor(x, y, dx, dy),
                            expected,
                            "{by:?} ({x},{y})+({dx},{dy})"
                        );
                    }
                }
            }
        }
        let mut refreshed = g.clone();
        refreshed.refresh_ghosts();
        assert_eq!(
            refreshed, g,
            "incremental ghost updates equal a full refresh"
        );
    }
}

proptest::proptest! {
    #[test]
    fn fast_division_is_exact(n in 0usize..(1 << 32), d in 1usize..(1 << 32)) {
        let f = froth::lattice::FastDiv::new(d);
        proptest::prop_assert_eq!(f.div_rem(n), (n / d, n % d));
    }
}

#[test]
fn fast_division_is_exact_at_the_edges() {
    for d in [1usize, 2, 3, 7, 171, 175, 4100, (1 << 32) - 1] {
        let f = froth::lattice::FastDiv::new(d);
        // The documented domain is n < 2^32 (d + 1 leaves it for the largest divisor).
        let edges = [0usize, 1, d - 1, d, d + 1, (1 << 32) - 1, (1 << 32) - 2];
        for n in edges.into_iter().filter(|&n| n < 1 << 32) {
            assert_eq!(f.div_rem(n), (n / d, n % d), "{n} / {d}");
        }
    }
}

#[test]
fn ghost_copies_exist_exactly_where_the_geometry_says() {
    for by in [BoundaryY::Walls, BoundaryY::Periodic] {
        for pad in 1..=3 {
            let grid = Grid::new(11, 9, pad, by, 99, 0);
            let geometry = grid.geometry();
            for y in 0..9 {
                for x in 0..11 {
                    let (copies, n) = geometry.copies(x, y);
                    assert_eq!(copies[0], geometry.index(x, y));
                    assert_eq!(geometry.index(x, y), grid.index(x, y));
                    assert_eq!(
                        geometry.has_ghost_copies(x, y),
                        n > 1,
                        "{by:?} pad {pad} at ({x}, {y})"
                    );
                }
            }
        }
    }
}

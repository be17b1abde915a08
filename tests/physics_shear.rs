//! The shear map conserves areas, and a full cycle is the identity.

mod common;

use common::{grid_from, small_config};
use froth::init;
use froth::lattice::BoundaryY;
use froth::shear::{cycle_legs, increment_strain, row_shifts, ShearState};

#[test]
fn row_shifts_interpolate_from_moving_bottom_to_fixed_top() {
    let h = 100;
    let g = 18f64.to_radians().tan();
    let s = row_shifts(h, g);
    assert_eq!(
        s[0],
        (h as f64 * g).round() as i64,
        "bottom row moves by H·tanθ"
    );
    assert_eq!(s[h - 1], 0, "top row is fixed");
    assert!(s.windows(2).all(|p| p[0] >= p[1]), "monotone");
    let neg = row_shifts(h, -g);
    assert!(
        s.iter().zip(&neg).all(|(a, b)| *a == -*b),
        "±θ are mirror images"
    );
}

#[test]
fn every_sub_step_conserves_areas_and_a_cycle_is_the_identity() {
    for incremental in [1, 3, 7] {
        for angle in [9.0, 27.0, 44.0] {
            let sim = init::prepare(&small_config()).unwrap();
            let mut grid = sim.grid.clone();
            let start = grid.interior();
            let count = |ids: &[u32]| {
                let mut c = vec![0usize; sim.cells.len()];
                ids.iter().for_each(|&i| c[i as usize] += 1);
                c
            };
            let areas = count(&start);
            let mut state = ShearState::new(grid.height());
            for (a, b) in cycle_legs(angle) {
                for k in 1..=incremental {
                    state.slide_to(&mut grid, increment_strain(a, b, k, incremental));
                    assert_eq!(
                        count(&grid.interior()),
                        areas,
                        "areas conserved at {angle}°"
                    );
                }
            }
            assert_eq!(
                grid.interior(),
                start,
                "cycle at {angle}° in {incremental} steps"
            );
            assert!(state.shifts().iter().all(|&s| s == 0));
        }
    }
}

#[test]
fn a_slide_moves_rows_with_periodic_wrap_and_refreshes_ghosts() {
    let (w, h) = (10, 6);
    let labels: Vec<u32> = (0..w * h).map(|i| (i % w) as u32).collect();
    let mut grid = grid_from(&labels, w, h, 2, BoundaryY::Walls, 99);
    let mut state = ShearState::new(h);
    let g = 0.5; // bottom row moves by 3 sites
    state.slide_to(&mut grid, g);
    let shifts = row_shifts(h, g);
    for (y, &shift) in shifts.iter().enumerate() {
        for x in 0..w {
            let expected = (x as i64 - shift).rem_euclid(w as i64) as u32;
            assert_eq!(grid.get(x, y), expected);
            assert_eq!(grid.neighbor(x, y, -1, 0), grid.get((x + w - 1) % w, y));
        }
    }
}

//! Rearrangement counting: bubble contacts on hand-made lattices, and T1s in real runs.

mod common;

use common::{cells, grid_from, small_config};
use froth::experiment::Experiment;
use froth::lattice::BoundaryY;
use froth::measure::{changed_pairs, contact_pairs};

/// Four bubbles meeting at a vertex (ids 1–4), with a cavity column (id 0) on the right.
fn quadrants(swap: bool) -> Vec<u32> {
    let (w, h) = (9, 8);
    let mut l = vec![0u32; w * h];
    for y in 0..h {
        for x in 0..8 {
            let right = x >= 4;
            let top = y >= 4;
            l[y * w + x] = match (right, top) {
                (false, false) => 1,
                (true, false) => 2,
                (false, true) => 3,
                (true, true) => 4,
            };
        }
    }
    if swap {
        // Bubble 2 pushes a column up between 3 and 4: 3–4 lose their wall, 2–3 gain one.
        for y in 4..8 {
            l[y * w + 4] = 2;
        }
    }
    l
}

#[test]
fn contacts_are_first_neighbour_bubble_pairs_without_the_cavity() {
    let g = grid_from(&quadrants(false), 9, 8, 2, BoundaryY::Walls, 5);
    let c = cells(5, 16.0);
    // The cavity column at x = 8 keeps the periodic seam from joining 2 to 1 and 4 to 3 a
    // second time; diagonal 1–4 and 2–3 only meet at a corner, which is no shared wall.
    assert_eq!(contact_pairs(&g, &c), vec![(1, 2), (1, 3), (2, 4), (3, 4)]);
}

#[test]
fn a_neighbour_swap_loses_and_gains_pairs() {
    let c = cells(5, 16.0);
    let before = contact_pairs(
        &grid_from(&quadrants(false), 9, 8, 2, BoundaryY::Walls, 5),
        &c,
    );
    let after = contact_pairs(
        &grid_from(&quadrants(true), 9, 8, 2, BoundaryY::Walls, 5),
        &c,
    );
    assert_eq!(after, vec![(1, 2), (1, 3), (2, 3), (2, 4)]);
    assert_eq!(changed_pairs(&before, &after), (1, 1));
    assert_eq!(changed_pairs(&after, &after), (0, 0));
    assert_eq!(changed_pairs(&[], &after), (0, 4));
}

/// Sum of the t1 column over a run of `config`.
fn t1_sum(config: &froth::Config) -> u64 {
    let mut exp = Experiment::new(config).unwrap();
    while !exp.finished() {
        exp.step();
    }
    assert_eq!(exp.rows[0].t1, 0, "nothing has changed at MCS 0");
    exp.rows.iter().map(|r| r.t1).sum()
}

#[test]
fn shear_with_fluctuations_rearranges_more_than_a_frozen_foam() {
    // Over 3 seeds: the frozen foam (θ = 0, T = 0) keeps its contacts after settling, the
    // sheared, hot one keeps changing them.
    for seed in 1..=3 {
        let mut frozen = small_config();
        frozen.seed = seed;
        frozen.protocol.max_angle_deg = 0.0;
        frozen.protocol.temperature = 0.0;
        let mut driven = frozen.clone();
        driven.protocol.max_angle_deg = 27.0;
        driven.protocol.temperature = 2.0;
        let (f, d) = (t1_sum(&frozen), t1_sum(&driven));
        assert!(d > 3 * f.max(1), "seed {seed}: frozen {f}, driven {d}");
    }
}

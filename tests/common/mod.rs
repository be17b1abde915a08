//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod process;

use froth::cells::{kind, Cells};
use froth::hamiltonian::{Adhesion, AreaConstraint, Hamiltonian};
use froth::lattice::{BoundaryY, Grid, Neighborhood};
use froth::Config;

/// The mean of `v` and its standard error (sample standard deviation / √n).
pub fn mean_se(v: &[f64]) -> (f64, f64) {
    let m = froth::fit::mean_se(v);
    (m.mean, m.se)
}

/// A small but complete config: a 6×6 foam of 40-site bubbles with a 3-bubble cavity.
pub fn small_config() -> Config {
    let mut c = Config::default();
    c.foam.bubbles_x = 8;
    c.foam.bubbles_y = 8;
    c.foam.bubble_area = 40;
    c.cavity.area_ratio = 4.0;
    c.protocol.cycles = 2;
    c.protocol.hot_mcs = 20;
    c.protocol.cold_mcs = 20;
    c
}

/// A grid from row-major labels with the given stencil reach.
pub fn grid_from(labels: &[u32], w: usize, h: usize, pad: usize, by: BoundaryY, wall: u32) -> Grid {
    let mut g = Grid::new(w, h, pad, by, wall, 0);
    for y in 0..h {
        g.row_mut(y).copy_from_slice(&labels[y * w..(y + 1) * w]);
    }
    g.refresh_ghosts();
    g
}

/// A Hamiltonian with J and λ given per type pair (cavity 0, bubble 1, wall `kind::WALL`).
pub fn hamiltonian(
    order: usize,
    j: [[f64; kind::COUNT]; kind::COUNT],
    lambda: [f64; kind::COUNT],
    grid: &Grid,
) -> Hamiltonian {
    Hamiltonian::new(
        Adhesion::new(j, Neighborhood::new(order).unwrap(), grid),
        AreaConstraint::new(lambda),
    )
}

/// Cells table for ids `0..n`: id 0 the cavity, the rest bubbles, all with the given target.
pub fn cells(n: usize, target: f64) -> Cells {
    let mut kinds = vec![kind::BUBBLE; n];
    kinds[0] = kind::CAVITY;
    Cells::new(kinds, vec![target; n])
}

/// Runs `cfg` into `dir` with no progress display, stopping when `stop` says so.
pub fn run_quietly(
    cfg: &Config,
    dir: &std::path::Path,
    stop: &froth::Stop,
) -> froth::experiment::Outcome {
    let mut quiet = |_: &froth::experiment::Progress| {};
    let hooks = froth::experiment::Hooks {
        on_progress: &mut quiet,
        stop,
    };
    froth::experiment::run(cfg, dir, hooks).unwrap()
}

/// Resumes the run in `dir` with no progress display, stopping when `stop` says so.
pub fn resume_quietly(dir: &std::path::Path, stop: &froth::Stop) -> froth::experiment::Outcome {
    let mut quiet = |_: &froth::experiment::Progress| {};
    let hooks = froth::experiment::Hooks {
        on_progress: &mut quiet,
        stop,
    };
    froth::experiment::resume(dir, hooks).unwrap()
}

/// Runs `cfg` whole into `dir/whole`, and into `dir/split` stopped after every MCS (an
/// urgent stop) and resumed from its checkpoint each time until complete. Returns the split
/// run's sessions and how many of its stops fell inside a sub-step.
pub fn run_whole_and_stopped_after_every_mcs(
    cfg: &Config,
    dir: &std::path::Path,
) -> (usize, usize) {
    use froth::experiment::Outcome;
    run_quietly(cfg, &dir.join("whole"), &froth::Stop::new());
    let now = froth::Stop::new();
    now.request_now();
    let split = dir.join("split");
    let mut outcome = run_quietly(cfg, &split, &now);
    let (mut sessions, mut inside) = (1, 0);
    while let Outcome::Interrupted {
        mcs_into_substep, ..
    } = outcome
    {
        inside += usize::from(mcs_into_substep > 0);
        outcome = resume_quietly(&split, &now);
        sessions += 1;
    }
    assert!(matches!(outcome, Outcome::Complete(_)), "{outcome:?}");
    (sessions, inside)
}

/// The cell table of `kinds` (entry 0 the medium), targets unused.
pub fn table(kinds: Vec<u8>) -> Cells {
    let n = kinds.len();
    Cells::new(kinds, vec![0.0; n])
}

/// A grid of row-major `labels` with first-neighbour reach and `cells`' wall id.
pub fn grid(labels: &[u32], w: usize, h: usize, by: BoundaryY, cells: &Cells) -> Grid {
    grid_from(labels, w, h, 1, by, cells.wall_id())
}

/// Row-major labels of a w × h lattice from a function of the site.
pub fn labels(w: usize, h: usize, f: impl Fn(usize, usize) -> u32) -> Vec<u32> {
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| f(x, y))
        .collect()
}

//! The force of the foam on an obstacle (`froth::measure::obstacle_force`,
//! docs/obstacle_flow.md "The force on the obstacle"): the pressure part on hand-built lattices
//! with exact answers (a disc in one pressure: zero; a pressure jump across it: the rows times
//! the jump), the network part of one film ending on the obstacle (its line tension along it),
//! and in a channel of Potts foam: at rest the drag averages to zero within 3 SE over seeds, and
//! pushed along +x its x part is positive on every seed.

mod common;

use common::{grid_from, labels, mean_se};
use froth::cells::{kind, Cells};
use froth::experiment::{Experiment, TypeColumns};
use froth::geometry::ObstacleOutline;
use froth::lattice::{BoundaryY, Neighborhood};
use froth::measure::obstacle_force::{obstacle_force, pressure_force, tension_per_j, ForceLaw};
use froth::Config;

const BUBBLE: u8 = 1;
const ROCK: u8 = 2;

/// A disc of radius 6.5 centred at (16, 12) in a 32 × 24 lattice with walls, as the config's
/// obstacles rasterise it.
fn disc() -> (Vec<(i64, i64)>, usize, usize) {
    let outline = ObstacleOutline::Disc {
        cx: 16.0,
        cy: 12.0,
        r: 6.5,
    };
    (outline.sites_within(0, 31, 0, 23), 32, 24)
}

#[test]
fn a_disc_in_one_pressure_feels_no_force_and_a_jump_pushes_it_by_rows_times_the_jump() {
    let (sites, w, h) = disc();
    let inside = |x: usize, y: usize| sites.contains(&(x as i64, y as i64));
    // Cell 1 left of x = 16, cell 3 right of it, the disc cell 2.
    let ids = labels(w, h, |x, y| {
        if inside(x, y) {
            2
        } else if x < 16 {
            1
        } else {
            3
        }
    });
    let cells = Cells::new(vec![kind::MEDIUM, BUBBLE, ROCK, BUBBLE], vec![0.0; 4]);
    let g = grid_from(&ids, w, h, 1, BoundaryY::Walls, cells.wall_id());
    let frozen = |id: u32| id == 2;
    let uniform = pressure_force(&g, &cells, frozen, |_| 3.7);
    assert!(
        uniform.0.abs() < 1e-12 && uniform.1.abs() < 1e-12,
        "one pressure all round: every edge cancels, got {uniform:?}"
    );
    let (p1, p3) = (2.0, 0.5);
    let jump = pressure_force(&g, &cells, frozen, |id| if id == 1 { p1 } else { p3 });
    let mut rows: Vec<i64> = sites.iter().map(|s| s.1).collect();
    rows.sort_unstable();
    rows.dedup();
    assert_eq!(rows.len(), 12, "the disc spans rows 6..=17");
    assert_eq!(
        jump.0,
        rows.len() as f64 * (p1 - p3),
        "each row: p1 on its left face, p3 on its right"
    );
    assert_eq!(
        jump.1, 0.0,
        "each column's lower and upper faces share a pressure"
    );
}

#[test]
fn a_pressure_from_the_area_constraint_pushes_a_compressed_side_harder() {
    // The same lattice through ForceLaw: cell 1 below its target (p = 2λ(A_t − A) > 0),
    // cell 3 at it (p = 0): the force is the rows times cell 1's pressure, along +x.
    let (sites, w, h) = disc();
    let inside = |x: usize, y: usize| sites.contains(&(x as i64, y as i64));
    let ids = labels(w, h, |x, y| match (inside(x, y), x < 16) {
        (true, _) => 2,
        (false, true) => 1,
        (false, false) => 3,
    });
    let mut cells = Cells::new(vec![kind::MEDIUM, BUBBLE, ROCK, BUBBLE], vec![0.0; 4]);
    let g = grid_from(&ids, w, h, 1, BoundaryY::Walls, cells.wall_id());
    cells.recount(g.interior_iter());
    let (a1, a3) = (cells.area(1) as f64, cells.area(3) as f64);
    cells.set_target(1, a1 + 5.0);
    cells.set_target(3, a3);
    cells.set_target(2, cells.area(2) as f64);
    let mut law = ForceLaw {
        lambda_area: [0.0; kind::COUNT],
        j: [[0.0; kind::COUNT]; kind::COUNT],
        frozen: 1 << ROCK,
        tension_per_j: 1.0,
    };
    law.lambda_area[BUBBLE as usize] = 0.5;
    let f = obstacle_force(&g, &cells, &law);
    // p1 = 2 · 0.5 · 5 = 5 on the 12 rows' left faces; J = 0 so no network part.
    assert_eq!(f.pressure.0, 12.0 * 5.0);
    assert!(f.pressure.1.abs() < 1e-12);
    assert_eq!(f.network, (0.0, 0.0));
}

#[test]
fn a_film_ending_on_the_obstacle_pulls_it_along_the_film_with_its_line_tension() {
    // Walls at top and bottom; the obstacle a block on the bottom wall (x 6..14, y 0..4); cell 1
    // fills x < 10 around it, cell 3 x ≥ 10: one vertical film from the block's top to the top
    // wall. It pulls the block up with γ = J(1, 3) · 4/π (4 neighbours).
    let (w, h) = (20, 12);
    let ids = labels(w, h, |x, y| match (x, y) {
        (6..=13, 0..=3) => 2,
        (0..=9, _) => 1,
        _ => 3,
    });
    let cells = Cells::new(vec![kind::MEDIUM, BUBBLE, ROCK, 3], vec![0.0; 4]);
    let g = grid_from(&ids, w, h, 1, BoundaryY::Walls, cells.wall_id());
    let c = tension_per_j(Neighborhood::new(1).unwrap().offsets());
    assert!((c - 4.0 / std::f64::consts::PI).abs() < 1e-15);
    let mut law = ForceLaw {
        lambda_area: [0.0; kind::COUNT],
        j: [[0.0; kind::COUNT]; kind::COUNT],
        frozen: 1 << ROCK,
        tension_per_j: c,
    };
    law.j[1][3] = 2.5;
    law.j[3][1] = 2.5;
    law.j[1][ROCK as usize] = 7.0;
    law.j[ROCK as usize][1] = 7.0;
    let f = obstacle_force(&g, &cells, &law);
    assert!(
        f.network.0.abs() < 1e-12,
        "a vertical film: {:?}",
        f.network
    );
    assert!(
        (f.network.1 - 2.5 * c).abs() < 1e-12,
        "pulled up by γ = {}: {:?}",
        2.5 * c,
        f.network
    );
    // The obstacle's own contacts (J = 7) are not films: with J(1, 3) = 0 nothing pulls.
    law.j[1][3] = 0.0;
    law.j[3][1] = 0.0;
    assert_eq!(obstacle_force(&g, &cells, &law).network, (0.0, 0.0));
}

/// A channel of 96 × 48 sites, bubbles of 40 sites, a disc of radius 8 in its middle, each
/// bubble pushed by `force` along x, at T = 0.5 on 8 neighbours.
fn channel(seed: u64, force: f64) -> Config {
    let text = format!(
        r#"
seed = {seed}
[model]
neighbor_order = 2
[foam]
init = "voronoi"
width = 96
height = 48
bubbles = 115
bubble_area = 40
[cavity]
area_ratio = 0.0
[protocol]
kind = "coarsening"
temperature = 0.5
mcs = 1500
measurements = 30
spacing = "even"
[output]
snapshot_every = 0
tracks = false
[types]
contact = [[0.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 0.0]]
[[types.cells]]
name = "bubble"
target_area = 40.0
force = [{force}, 0.0]
[[types.cells]]
name = "obstacle"
frozen = true
[[obstacles]]
type = "obstacle"
shape = "disc"
radius = 8.0
"#
    );
    Config::from_toml_str(&text, "channel.toml", None).expect("the channel's config")
}

/// The mean of `obstacle.fx` over the rows after the first 300 MCS of a run of `config`.
fn mean_drag(config: &Config) -> f64 {
    let mut exp = Experiment::new(config).expect("the channel's foam");
    while !exp.finished() {
        exp.step();
    }
    let t = TypeColumns::of(config).expect("a typed run");
    let v: Vec<f64> = exp
        .rows
        .iter()
        .filter(|r| r.mcs >= 300)
        .map(|r| t.value(r, "obstacle.fx"))
        .collect();
    assert!(v.iter().all(|x| x.is_finite()), "every row has the force");
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn at_rest_the_drag_averages_to_zero_and_pushed_along_x_it_points_along_x() {
    let seeds = 1..=5;
    let rest: Vec<f64> = seeds.clone().map(|s| mean_drag(&channel(s, 0.0))).collect();
    let pushed: Vec<f64> = seeds.map(|s| mean_drag(&channel(s, 0.5))).collect();
    let (m0, se0) = mean_se(&rest);
    let (m1, se1) = mean_se(&pushed);
    eprintln!("at rest: {rest:?}, mean {m0:.2} ± {se0:.2}");
    eprintln!("pushed: {pushed:?}, mean {m1:.2} ± {se1:.2}");
    assert!(
        m0.abs() < 3.0 * se0,
        "at rest: {m0} ± {se0} is not zero within 3 SE"
    );
    assert!(
        pushed.iter().all(|&f| f > 0.0),
        "pushed along +x: {pushed:?}"
    );
    assert!(m1 > 3.0 * se1, "pushed: {m1} ± {se1}");
    assert!(m1 > m0 + 3.0 * (se0 * se0 + se1 * se1).sqrt());
}

#[test]
fn set_and_sweeps_address_an_obstacle_by_its_index() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_froth");
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/obstacle_flow.toml");
    let out = tmp.path().join("r12");
    let o = std::process::Command::new(bin)
        .args(["run", example, "--set", "obstacles[0].radius=12.0"])
        .args([
            "--set",
            "protocol.mcs=100",
            "--set",
            "protocol.measurements=2",
        ])
        .args(["--set", "flow.from_mcs=50", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written = Config::from_file(&out.join("config.toml")).unwrap();
    assert_eq!(written.obstacles[0].radius, Some(12.0));
    let o = std::process::Command::new(bin)
        .args(["run", example, "--set", "obstacles[1].radius=12.0", "--out"])
        .arg(tmp.path().join("bad"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("`obstacles` has 1 entries: no entry 1"),
        "{err}"
    );
    assert!(!tmp.path().join("bad").exists(), "nothing written");
}

#[test]
fn the_foam_statistics_of_a_channel_leave_the_obstacle_out() {
    // The obstacle is one frozen cell of 201 sites among 40-site bubbles: counted as a bubble
    // it would add one to N, lift ⟨A⟩ and the area moment ratio, and give its neighbours a
    // bubble neighbour with some 20 sides.
    let config = channel(1, 0.0);
    let exp = Experiment::new(&config).expect("the channel's foam");
    let (w, h) = (exp.sim.grid.width(), exp.sim.grid.height());
    let lattice = froth::io::npy::Labels {
        width: w,
        height: h,
        ids: labels(w, h, |x, y| exp.sim.grid.get(x, y)),
    };
    let kinds = exp.sim.cells.kinds();
    let obstacle_type = kinds.iter().copied().max().unwrap_or(0);
    let bubbles: Vec<f64> = (1..kinds.len())
        .filter(|&id| kinds[id] == 1 && exp.sim.cells.area(id as u32) > 0)
        .map(|id| exp.sim.cells.area(id as u32) as f64)
        .collect();
    assert!(
        kinds.iter().any(|&k| k == obstacle_type && k != 1),
        "the start holds the obstacle"
    );
    let rows =
        froth::experiment::foam::foam_rows(&config, &[(0, lattice.clone())], Some(kinds)).unwrap();
    assert_eq!(rows[0].bubbles, bubbles.len(), "N counts the bubbles only");
    let health = froth::measure::foam_health(&exp.sim.grid, &exp.sim.cells, exp.sim.frozen_kinds);
    assert_eq!(
        health.bubbles_alive,
        bubbles.len(),
        "so does the timeseries"
    );
    let mean = bubbles.iter().sum::<f64>() / bubbles.len() as f64;
    assert!((rows[0].mean_area.unwrap() - mean).abs() < 1e-9);
    // Without the types every non-medium cell is a bubble: the obstacle comes back.
    let untyped = froth::experiment::foam::foam_rows(&config, &[(0, lattice)], None).unwrap();
    assert_eq!(untyped[0].bubbles, bubbles.len() + 1);
    // The obstacle's neighbours touch a non-bubble: they leave the bulk.
    assert!(rows[0].bulk_bubbles < untyped[0].bulk_bubbles);
}

//! The wet start (`foam.liquid_fraction`, `froth::init::wet`, docs/wet_foams.md): the liquid
//! count is exactly round(φ × free sites) on several sizes and every start kind (hexagonal,
//! Voronoi, polydisperse, a label field as from_npy gives it, and beside a frozen obstacle),
//! every bubble stays whole and keeps its share; at small φ the liquid sits at the vertices;
//! the start is a pure function of the seed; and the liquid's area is held through a long hot
//! run within the rule derived in the docs.

use froth::cells::kind;
use froth::config::{Arrangement, InitSource, TargetRule, Targets};
use froth::init::{prepare, prepare_labels};
use froth::io::npy::Labels;
use froth::measure::connectivity::pieces;
use froth::measure::wet::liquid_fraction;
use froth::{Config, Simulation};

/// A wet preset foam of `nx` × `ny` bubbles of `area` sites, no cavity.
fn wet(nx: usize, ny: usize, area: u32, init: Arrangement, phi: f64) -> Config {
    let mut c = Config::default();
    c.foam.bubbles_x = nx;
    c.foam.bubbles_y = ny;
    c.foam.bubble_area = area;
    c.foam.init = InitSource::Generated(init);
    c.foam.liquid_fraction = phi;
    c.cavity.area_ratio = 0.0;
    c.validate("test").unwrap();
    c
}

/// Interior sites not of a frozen type.
fn free_sites(sim: &Simulation) -> usize {
    sim.grid
        .interior_iter()
        .filter(|&&id| (sim.frozen_kinds >> sim.cells.kind(id)) & 1 == 0)
        .count()
}

/// The liquid count is round(φ × free) exactly, every bubble that had sites is one piece.
fn check_start(sim: &Simulation, phi: f64, what: &str) {
    let free = free_sites(sim);
    let want = (phi * free as f64).round() as i64;
    assert_eq!(sim.cells.area(0), want, "{what}: liquid sites");
    let measured = liquid_fraction(&sim.grid, &sim.cells, sim.frozen_kinds);
    assert!(
        (measured - phi).abs() <= 0.5 / free as f64 + 1e-12,
        "{what}: φ {measured} for {phi}"
    );
    assert_eq!(
        sim.cells.target(0),
        want as f64,
        "{what}: the liquid's target"
    );
    let parts = pieces(&sim.grid, sim.cells.len());
    for id in sim.cells.cell_ids() {
        if sim.cells.area(id) > 0 && kind::is_cell(sim.cells.kind(id)) {
            assert_eq!(parts[id as usize].len(), 1, "{what}: bubble {id} in pieces");
        }
    }
}

#[test]
fn the_start_holds_exactly_the_requested_liquid_on_every_size_and_kind() {
    for (nx, ny, area) in [(6, 6, 40), (10, 8, 63), (16, 12, 30)] {
        for init in [Arrangement::Hexagonal, Arrangement::Voronoi] {
            for phi in [0.02, 0.1, 0.2] {
                let c = wet(nx, ny, area, init, phi);
                let sim = prepare(&c).unwrap();
                check_start(&sim, phi, &format!("{nx}×{ny}×{area} {init:?} φ {phi}"));
                // No bubble is lost to the liquid.
                let alive = sim.cells.cell_ids().filter(|&id| sim.cells.area(id) > 0);
                assert_eq!(alive.count(), nx * ny, "{nx}×{ny} {init:?} φ {phi}");
            }
        }
    }
}

#[test]
fn a_polydisperse_start_keeps_its_sizes_in_proportion() {
    let mut c = wet(12, 12, 50, Arrangement::Voronoi, 0.15);
    c.foam.dispersity = 0.4;
    c.foam.targets = Targets::Rule(TargetRule::AsSeeded);
    let sim = prepare(&c).unwrap();
    check_start(&sim, 0.15, "polydisperse");
    // "as_seeded": the targets are the wetted areas at MCS 0.
    for id in sim.cells.cell_ids().filter(|&id| sim.cells.area(id) > 0) {
        assert_eq!(sim.cells.target(id), sim.cells.area(id) as f64);
    }
    // The same foam dry: each bubble kept about 1 − φ of its dry area (the healing after the
    // liquid is placed moves a few sites).
    let mut dry = c.clone();
    dry.foam.liquid_fraction = 0.0;
    let d = prepare(&dry).unwrap();
    let (mut wet_sum, mut dry_sum) = (0.0, 0.0);
    for id in sim.cells.cell_ids().filter(|&id| d.cells.area(id) > 0) {
        wet_sum += sim.cells.area(id) as f64;
        dry_sum += d.cells.area(id) as f64;
        let ratio = sim.cells.area(id) as f64 / d.cells.area(id) as f64;
        assert!((ratio - 0.85).abs() < 0.15, "bubble {id}: kept {ratio:.2}");
    }
    assert!((wet_sum / dry_sum - 0.85).abs() < 0.002);
}

#[test]
fn uniform_targets_are_the_wetted_bubble_area() {
    let c = wet(10, 8, 63, Arrangement::Voronoi, 0.1);
    let sim = prepare(&c).unwrap();
    // round(63 × 0.9) = 57: an integer, so the preset's integer fast path still runs.
    for id in sim.cells.cell_ids() {
        assert_eq!(sim.cells.target(id), 57.0);
    }
}

#[test]
fn a_label_field_is_wetted_as_it_is_read() {
    // A foam from a file is not healed: the wetted field is the start.
    let dry = prepare(&wet(8, 8, 40, Arrangement::Voronoi, 0.0)).unwrap();
    let labels = Labels {
        width: dry.grid.width(),
        height: dry.grid.height(),
        ids: dry.grid.interior(),
    };
    for phi in [0.05, 0.25] {
        let c = wet(8, 8, 40, Arrangement::Voronoi, phi);
        let sim = prepare_labels(&c, &labels).unwrap();
        check_start(&sim, phi, &format!("from labels φ {phi}"));
        // Only bubble sites became liquid.
        let ids = sim.grid.interior();
        let changed = ids.iter().zip(&labels.ids).filter(|(a, b)| a != b).count();
        assert_eq!(changed as i64, sim.cells.area(0));
        assert!(ids.iter().zip(&labels.ids).all(|(&a, &b)| a == b || a == 0));
    }
}

#[test]
fn beside_a_frozen_obstacle_the_free_sites_exclude_it() {
    let text = r#"
[model]
boundary_y = "walls"
[foam]
init = "hexagonal"
bubbles_x = 12
bubbles_y = 8
bubble_area = 40
liquid_fraction = 0.12
[cavity]
area_ratio = 0.0
[types]
contact = [[0.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 0.0]]
start = "bubble"
[types.medium]
name = "liquid"
lambda_area = 1.0
[[types.cells]]
name = "bubble"
[[types.cells]]
name = "obstacle"
frozen = true
[[obstacles]]
type = "obstacle"
shape = "disc"
radius = 6.0
"#;
    let c = Config::from_toml_str(text, "test", None).unwrap();
    let sim = prepare(&c).unwrap();
    assert_ne!(sim.frozen_kinds, 0);
    assert!(free_sites(&sim) < sim.grid.sites());
    check_start(&sim, 0.12, "with an obstacle");
}

/// The cells around each liquid piece (pieces joined by edges): how many distinct ids (the
/// wall one) its sites' eight neighbours hold.
fn border_neighbours(sim: &Simulation) -> Vec<usize> {
    let (w, h) = (sim.grid.width(), sim.grid.height());
    let ids = sim.grid.interior();
    let mut label = vec![usize::MAX; w * h];
    let mut out = Vec::new();
    for s in 0..w * h {
        if ids[s] != 0 || label[s] != usize::MAX {
            continue;
        }
        let mut stack = vec![s];
        label[s] = out.len();
        let mut around = Vec::new();
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            for (dx, dy) in [
                (1i64, 0i64),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let nx = (x as i64 + dx).rem_euclid(w as i64) as usize;
                let ny = y as i64 + dy;
                if ny < 0 || ny >= h as i64 {
                    around.push(u32::MAX);
                    continue;
                }
                let j = ny as usize * w + nx;
                if ids[j] == 0 {
                    if dx * dy == 0 && label[j] == usize::MAX {
                        label[j] = out.len();
                        stack.push(j);
                    }
                } else {
                    around.push(ids[j]);
                }
            }
        }
        around.sort_unstable();
        around.dedup();
        out.push(around.len());
    }
    out
}

/// The share of sites with three or more ids (the wall one) among themselves and their eight
/// neighbours.
fn vertex_share(sim: &Simulation) -> f64 {
    let (w, h) = (sim.grid.width() as i64, sim.grid.height() as i64);
    let ids = sim.grid.interior();
    let mut at = 0;
    for y in 0..h {
        for x in 0..w {
            let mut seen = Vec::new();
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let ny = y + dy;
                    seen.push(if ny < 0 || ny >= h {
                        u32::MAX
                    } else {
                        ids[(ny * w + (x + dx).rem_euclid(w)) as usize]
                    });
                }
            }
            seen.sort_unstable();
            seen.dedup();
            at += usize::from(seen.len() >= 3);
        }
    }
    at as f64 / (w * h) as f64
}

#[test]
fn at_small_liquid_fraction_the_liquid_sits_at_the_vertices() {
    // φ = 0.03 on bubbles of 63 sites: about one site per vertex. A piece of liquid at a
    // vertex has three bubbles (or two and the wall) among its sites' eight neighbours; one
    // inside a film would have two.
    for init in [Arrangement::Hexagonal, Arrangement::Voronoi] {
        let sim = prepare(&wet(12, 12, 63, init, 0.03)).unwrap();
        let around = border_neighbours(&sim);
        let at_vertices = around.iter().filter(|&&n| n >= 3).count() as f64 / around.len() as f64;
        // Liquid strewn at random would be at a vertex as often as a site of the dry foam is
        // (a site with three cells among its eight neighbours).
        let dry = prepare(&wet(12, 12, 63, init, 0.0)).unwrap();
        let chance = vertex_share(&dry);
        // Healing after the liquid is placed moves a few films off their vertex: most stay.
        assert!(
            at_vertices >= 0.75 && at_vertices >= 3.0 * chance,
            "{init:?}: {at_vertices:.2} of the borders at vertices, {chance:.2} by chance"
        );
        // And there are about as many borders as vertices (2 per bubble in a 2D foam).
        let n = around.len() as f64;
        assert!(n > 1.0 * 144.0 && n <= 2.2 * 144.0, "{init:?}: {n} borders");
    }
}

#[test]
fn the_start_is_a_pure_function_of_the_seed() {
    let c = wet(8, 8, 40, Arrangement::Voronoi, 0.1);
    let a = prepare(&c).unwrap().grid.interior();
    assert_eq!(a, prepare(&c).unwrap().grid.interior());
    let mut other = c.clone();
    other.seed = 2;
    assert_ne!(a, prepare(&other).unwrap().grid.interior());
}

/// The liquid's area A_L − A_start every `every` MCS of `mcs` at temperature `t`, after a
/// burn-in of `burn` MCS.
fn liquid_track(c: &Config, t: f64, burn: u64, mcs: u64, every: u64) -> (f64, Vec<f64>) {
    let mut sim = prepare(c).unwrap();
    let a0 = sim.cells.target(0);
    sim.run_mcs(burn, t);
    let mut out = Vec::new();
    for _ in 0..mcs / every {
        sim.run_mcs(every, t);
        out.push(sim.cells.area(0) as f64 - a0);
    }
    (a0, out)
}

/// The rule (docs/wet_foams.md, "How the liquid is held"): the area energy of the liquid,
/// λ_L·x², x = A_L − A_start, with the N bubbles' λ_b·Σx_i² and Σx_i = −x (the lattice is
/// full), is (λ_L + λ_b/N)·x² at its minimum over the bubbles, so at temperature T
/// equipartition gives x a standard deviation σ = sqrt(T / (2(λ_L + λ_b/N))). Over 5000 MCS at
/// T = 2 on 4 seeds and two λ_L: the SD of x over rows is σ within −20 %/+25 % (its standard
/// error over ~200 correlated rows is a few per cent), no row is further than 6σ from the
/// mean, and the mean stays within 2σ of the start (it sits a fraction of a site high: the
/// borders' line tension, the bubbles' Laplace pressure, pushes liquid out).
#[test]
fn the_liquid_is_held_through_a_long_hot_run() {
    let t = 2.0;
    for lambda_l in [1.0, 4.0] {
        for seed in 1..=4 {
            let mut c = wet(8, 8, 40, Arrangement::Hexagonal, 0.1);
            c.model.lambda_cavity = lambda_l;
            c.seed = seed;
            let (_, xs) = liquid_track(&c, t, 500, 5000, 25);
            let n = xs.len() as f64;
            let mean = xs.iter().sum::<f64>() / n;
            let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let sigma = (t / (2.0 * (lambda_l + c.model.lambda_bubble / 64.0))).sqrt();
            let at =
                format!("λ_L {lambda_l} seed {seed}: mean {mean:.2}, SD {sd:.2}, σ {sigma:.2}");
            assert!(sd > 0.8 * sigma && sd < 1.25 * sigma, "{at}");
            assert!(mean.abs() < 2.0 * sigma, "{at}");
            assert!(xs.iter().all(|x| (x - mean).abs() <= 6.0 * sigma), "{at}");
        }
    }
}

#[test]
fn a_typed_liquid_is_held_by_its_own_constraint() {
    // The typed form: the medium's lambda_area holds it, its target the start's area.
    let text = r#"
[model]
boundary_y = "periodic"
[foam]
init = "hexagonal"
bubbles_x = 8
bubbles_y = 8
bubble_area = 40
liquid_fraction = 0.1
[cavity]
area_ratio = 0.0
[types]
contact = [[0.0, 1.0], [1.0, 1.0]]
[types.medium]
name = "liquid"
lambda_area = 2.0
[[types.cells]]
name = "bubble"
"#;
    let c = Config::from_toml_str(text, "test", None).unwrap();
    let (a0, xs) = liquid_track(&c, 2.0, 500, 3000, 25);
    let sites = prepare(&c).unwrap().grid.sites() as f64;
    assert_eq!(a0, (0.1 * sites).round());
    let sigma = (2.0f64 / (2.0 * (2.0 + 1.0 / 64.0))).sqrt();
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(
        sd > 0.8 * sigma && sd < 1.25 * sigma,
        "SD {sd:.2}, σ {sigma:.2}"
    );
    assert!(mean.abs() < 2.0 * sigma, "mean {mean:.2}");
}

#[test]
fn a_wet_runs_timeseries_draws_the_liquid_not_a_cavity() {
    // examples/wet_foam.toml cut to one cycle: the catalogue's timeseries shows the liquid
    // fraction, the borders and Z against MCS, each with a point per row, and no cavity panel.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/wet_foam.toml");
    let mut config = Config::from_file(std::path::Path::new(path)).unwrap();
    config.protocol.cycles = 1;
    let mut exp = froth::experiment::Experiment::new(&config).unwrap();
    while !exp.finished() {
        exp.step();
    }
    let c = froth::catalogue::run::of_rows(&config, &exp.rows, None);
    let timeseries = c.figures.iter().find(|e| e.name == "timeseries").unwrap();
    let froth::catalogue::Content::Chart(figure) = &timeseries.content else {
        panic!("the timeseries is a chart");
    };
    let titles: Vec<&str> = figure.panels.iter().map(|p| p.title.as_str()).collect();
    for wanted in ["Liquid fraction", "Plateau borders", "Coordination number"] {
        let panel = figure.panels.iter().find(|p| p.title == wanted);
        let points = panel.map_or(0, |p| p.series[0].points.len());
        assert_eq!(points, exp.rows.len(), "{wanted} in {titles:?}");
    }
    assert!(
        !titles.iter().any(|t| t.starts_with("Cavity")),
        "{titles:?}"
    );
    assert!(c.notes.iter().any(|n| n.contains("wet foam's liquid")));
    let phi = &figure.panels[0].series[0].points;
    assert!(phi.iter().all(|p| (p.1 - 0.1).abs() < 0.002), "{phi:?}");
}

/// A wet foam whose energies are integers runs the integer form that counts the medium's
/// neighbours apart (`form::BY_MEDIUM`); the same model at half the scale (J, λ and T halved:
/// halves are exact in binary, so every ΔH / T is the same number) has fractional J and runs
/// the floating-point form. Both give the same lattice, site for site, with every sampler, on
/// walled and periodic lattices, and the tracked energy stays the recomputed one.
#[test]
fn the_integer_wet_foam_follows_the_floating_point_chain_exactly() {
    use froth::config::Sampler;
    use froth::lattice::BoundaryY;
    for (boundary, sampler) in [
        (BoundaryY::Walls, Sampler::Naive),
        (BoundaryY::Walls, Sampler::Skip),
        (BoundaryY::Periodic, Sampler::Skip),
        (BoundaryY::Periodic, Sampler::Auto),
    ] {
        let sim_at = |scale: f64| {
            let mut c = wet(8, 8, 40, Arrangement::Hexagonal, 0.1);
            c.seed = 11;
            c.model.boundary_y = boundary;
            c.model.j_bubble_bubble = 3.0 * scale;
            c.model.j_bubble_cavity = 2.0 * scale;
            c.model.lambda_bubble = 2.0 * scale;
            c.model.lambda_cavity = 1.0 * scale;
            c.model.j_wall = 3.0 * scale;
            c.foam.relax_temperature *= scale;
            c.engine.sampler = sampler;
            c.validate("test").unwrap();
            let mut sim = prepare(&c).unwrap();
            for t in [3.0, 0.0, 1.0] {
                sim.run_mcs(30, t * scale);
            }
            sim
        };
        let (integer, real) = (sim_at(1.0), sim_at(0.5));
        let what = format!("{boundary:?}, {sampler:?}");
        let form = |s: &Simulation| {
            froth::hamiltonian::IntegerEnergy::new(&s.hamiltonian, &s.cells).map(|i| i.by_medium())
        };
        assert_eq!(
            (form(&integer), form(&real)),
            (Some(true), None),
            "{what}: the forms run"
        );
        assert!(
            integer.stats.accepted > 1000,
            "{what}: too few copies to compare"
        );
        let (a, b) = (integer.grid.interior(), real.grid.interior());
        let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
        assert_eq!(differ, 0, "{what}: {differ} of {} sites differ", a.len());
        assert_eq!(integer.stats.accepted, real.stats.accepted, "{what}");
        let full = integer.recompute_energy();
        assert_eq!(
            integer.energy(),
            full,
            "{what}: tracked vs recomputed energy"
        );
        assert_eq!(
            2.0 * real.recompute_energy(),
            full,
            "{what}: the half-scale energy"
        );
    }
}

//! The initial foam: seeded bubbles (hexagonal or disordered Voronoi) around a centred cavity
//! of prescribed shape, healed by a short relaxation; or a user's labelled lattice.

pub mod heal;
pub mod seeds;
pub mod solid;
pub mod starts;
pub mod wet;

use crate::cells::{kind, Cells};
use crate::config::{Arrangement, Config, InitSource, TargetRule, Targets};
use crate::engine::Simulation;
use crate::error::{FrothError, Result};
use crate::geometry::{rasterise, stencil_pad, CavityOutline};
use crate::hamiltonian::{Adhesion, AreaConstraint, ExternalForce, Hamiltonian, Perimeter};
use crate::io::npy::{read_labels, read_values, Labels};
use crate::io::png_labels::read_png_labels;
use crate::lattice::{BoundaryY, Grid, Neighborhood};
use crate::measure::connectivity::{component_labels, pieces};
use crate::rng::{derive_seed, stream, stream_rng};

/// Largest relative deviation of a bubble's area from its target accepted after relaxation,
/// unless `foam.relax_area_tolerance` says otherwise.
pub const AREA_TOLERANCE: f64 = crate::bounds::DEFAULT_RELAX_AREA_TOLERANCE;

/// The energy model of a config, for a given grid: its cell types' (the study's preset:
/// bubbles and the cavity, from `[model]`).
pub fn hamiltonian(config: &Config, grid: &Grid) -> Hamiltonian {
    let types = config.cell_types();
    let neighborhood =
        Neighborhood::new(config.model.neighbor_order).expect("validated neighbor_order");
    let perimeter = types.has_perimeter().then(|| {
        Perimeter::new(
            types.lambda_perimeter,
            types.target_perimeter,
            neighborhood.clone(),
            grid,
        )
    });
    let force = types
        .has_force()
        .then(|| ExternalForce::new(types.force, grid));
    let mut h = Hamiltonian::new(
        Adhesion::with_types(types.j, &types.used(), neighborhood, grid),
        AreaConstraint::new(types.lambda_area),
    );
    h.perimeter = perimeter;
    h.force = force;
    h
}

/// A simulation over `labels` (ids `0..n`; id 0 the cavity/medium, the others bubbles).
/// `n` is one more than the largest label unless `n_cells` says more.
pub fn assemble(
    config: &Config,
    labels: &Labels,
    n_cells: Option<usize>,
    seed: u64,
) -> Result<Simulation> {
    let pad = stencil_pad(config.model.neighbor_order, config.model.copy_order);
    if labels.width <= 2 * pad || labels.height <= 2 * pad {
        return Err(FrothError::Init(format!(
            "a {}×{} lattice is too small for neighbour order {} / copy order {}: each side must exceed {}",
            labels.width,
            labels.height,
            config.model.neighbor_order,
            config.model.copy_order,
            2 * pad
        )));
    }
    let n = (labels.ids.iter().copied().max().unwrap_or(0) as usize + 1).max(n_cells.unwrap_or(0));
    let types = config.cell_types();
    let mut kinds = vec![types.start; n];
    kinds[0] = kind::CAVITY;
    let target = types.target_area[types.start as usize].unwrap_or(config.foam.bubble_area as f64);
    let mut targets = vec![target; n];
    targets[0] = labels.ids.iter().filter(|&&id| id == 0).count() as f64;
    let cells = Cells::new(kinds, targets);
    let mut grid = Grid::new(
        labels.width,
        labels.height,
        pad,
        config.model.boundary_y,
        cells.wall_id(),
        0,
    );
    for y in 0..labels.height {
        grid.row_mut(y)
            .copy_from_slice(&labels.ids[y * labels.width..(y + 1) * labels.width]);
    }
    grid.refresh_ghosts();
    let ham = hamiltonian(config, &grid);
    let copy = Neighborhood::new(config.model.copy_order).expect("validated copy_order");
    let mut sim = Simulation::new(grid, cells, ham, copy, seed);
    sim.sampler = config.engine.sampler;
    sim.threads = config.engine.threads;
    sim.connectivity = types.connectivity;
    sim.connected_kinds = types.connected;
    sim.frozen_kinds = types.frozen;
    Ok(sim)
}

/// The seeded label field of a generated foam, before relaxation.
pub fn seeded_labels(config: &Config, arrangement: Arrangement) -> Result<Labels> {
    let f = &config.foam;
    let area = f.bubble_area as f64;
    let (w, h) = f.lattice_size();
    let periodic_y = config.model.boundary_y == BoundaryY::Periodic;
    let cav = &config.cavity;
    if let Some(aggregate) = &config.aggregate {
        return aggregate_labels(config, aggregate, arrangement);
    }
    let outline = CavityOutline::new(
        cav.shape,
        cav.area_ratio * area,
        cav.aspect,
        cav.angle_deg,
        w,
        h,
    );
    let mask = if cav.area_ratio > 0.0 {
        let (hx, hy) = outline.half_extents();
        if 2.0 * hx > w as f64 - 4.0 || 2.0 * hy > h as f64 - 4.0 {
            return Err(FrothError::Init(format!(
                "the cavity ({} × {:.1} sites, extent {:.1} × {:.1}) does not fit the {w}×{h} lattice of {}×{} bubbles; lower cavity.area_ratio or cavity.aspect, or add bubbles",
                cav.area_ratio, area, 2.0 * hx, 2.0 * hy, f.bubbles_x, f.bubbles_y
            )));
        }
        rasterise(&outline, w, h)
    } else {
        vec![false; w * h]
    };
    let cavity_sites = mask.iter().filter(|&&m| m).count();
    let total = f.seed_count();
    // The cavity takes the place of the bubbles nearest its centre; without one every seed
    // stays (the rounded lattice then shares its few spare or missing sites among all).
    let n_bubbles = if cavity_sites == 0 {
        total
    } else {
        (((w * h - cavity_sites) as f64 / area).round() as usize).min(total)
    };
    if n_bubbles == 0 {
        return Err(FrothError::Init("no room is left for bubbles".into()));
    }
    let (all, weights) = arrangement_seeds(config, arrangement);
    // The cavity replaces the bubbles nearest its centre (a stable sort: ties keep seed order).
    let mut order: Vec<usize> = (0..all.len()).collect();
    order.sort_by(|&p, &q| {
        outline
            .radius(all[q].0, all[q].1)
            .total_cmp(&outline.radius(all[p].0, all[p].1))
    });
    order.truncate(n_bubbles);
    Ok(labels_of_seeds(
        &all,
        weights.as_deref(),
        &order,
        w,
        h,
        periodic_y,
        &mask,
    ))
}

/// The seeds of the foam's arrangement over its whole lattice, with their power-diagram
/// weights when the sizes are spread.
fn arrangement_seeds(
    config: &Config,
    arrangement: Arrangement,
) -> (Vec<(f64, f64)>, Option<Vec<f64>>) {
    let f = &config.foam;
    let (w, h) = f.lattice_size();
    let periodic_y = config.model.boundary_y == BoundaryY::Periodic;
    let total = f.seed_count();
    let mut weights = None;
    let all = match arrangement {
        Arrangement::Hexagonal => seeds::hexagonal_seeds(f.bubbles_x, f.bubbles_y, w, h),
        Arrangement::Bcc | Arrangement::Cubic => {
            unreachable!("a 3D packing in a 2D start (refused by the config check)")
        }
        Arrangement::Voronoi => {
            let mut rng = stream_rng(config.seed, stream::INIT);
            let all = seeds::voronoi_seeds(total, w, h, periodic_y, &mut rng);
            // A polydisperse start: power-diagram weights from log-normal sizes, drawn after
            // the seeds (a monodisperse start draws nothing more, so it is unchanged).
            if f.dispersity > 0.0 {
                weights = Some(seeds::lognormal_weights(
                    all.len(),
                    w * h,
                    f.dispersity,
                    &mut rng,
                ));
            }
            all
        }
    };
    (all, weights)
}

/// The label field of the seeds `all[order]` (their weights alongside), the sites of `mask`
/// the medium (id 0), the cells numbered in scan order.
fn labels_of_seeds(
    all: &[(f64, f64)],
    weights: Option<&[f64]>,
    order: &[usize],
    w: usize,
    h: usize,
    periodic_y: bool,
    mask: &[bool],
) -> Labels {
    let kept: Vec<(f64, f64)> = order.iter().map(|&i| all[i]).collect();
    let kept_weights: Option<Vec<f64>> = weights.map(|wt| order.iter().map(|&i| wt[i]).collect());
    let mut ids =
        seeds::nearest_seed_labels(&kept, kept_weights.as_deref(), w, h, periodic_y, mask, 0, 1);
    renumber_in_scan_order(&mut ids);
    Labels {
        width: w,
        height: h,
        ids,
    }
}

/// An aggregate's label field: the `cells` seeds of the foam's arrangement nearest the
/// centre of its ellipse (the cavity's outline, `cells × bubble_area` sites), each taking the
/// sites of the ellipse nearest it; every site outside is the medium.
fn aggregate_labels(
    config: &Config,
    aggregate: &crate::config::AggregateConfig,
    arrangement: Arrangement,
) -> Result<Labels> {
    let f = &config.foam;
    let (w, h) = f.lattice_size();
    let periodic_y = config.model.boundary_y == BoundaryY::Periodic;
    let outline = aggregate.outline(f.bubble_area, w, h);
    let (hx, hy) = outline.half_extents();
    if 2.0 * hx > w as f64 - 4.0 || 2.0 * hy > h as f64 - 4.0 {
        return Err(FrothError::Init(format!(
            "the aggregate ({} cells, extent {:.1} × {:.1}) does not fit the {w}×{h} lattice; lower aggregate.cells or aggregate.aspect, or enlarge the foam",
            aggregate.cells, 2.0 * hx, 2.0 * hy
        )));
    }
    let medium: Vec<bool> = rasterise(&outline, w, h)
        .iter()
        .map(|&inside| !inside)
        .collect();
    let (all, weights) = arrangement_seeds(config, arrangement);
    if aggregate.cells > all.len() {
        return Err(FrothError::Init(format!(
            "the aggregate's {} cells are more than the arrangement's {} seeds",
            aggregate.cells,
            all.len()
        )));
    }
    // The seeds nearest the ellipse's centre in its own metric (a stable sort: ties keep
    // seed order).
    let mut order: Vec<usize> = (0..all.len()).collect();
    order.sort_by(|&p, &q| {
        outline
            .radius(all[p].0, all[p].1)
            .total_cmp(&outline.radius(all[q].0, all[q].1))
    });
    order.truncate(aggregate.cells);
    Ok(labels_of_seeds(
        &all,
        weights.as_deref(),
        &order,
        w,
        h,
        periodic_y,
        &medium,
    ))
}

/// Renumbers bubbles 1, 2, … in order of first appearance from the bottom row up, so that
/// neighbouring bubbles have nearby ids and the cell table is read with good locality.
fn renumber_in_scan_order(ids: &mut [u32]) {
    let n = ids.iter().copied().max().unwrap_or(0) as usize + 1;
    let mut map = vec![u32::MAX; n];
    map[0] = 0;
    let mut next = 1;
    for id in ids.iter_mut() {
        let m = &mut map[*id as usize];
        if *m == u32::MAX {
            *m = next;
            next += 1;
        }
        *id = *m;
    }
}

/// Reassigns every piece of a bubble but its largest to the neighbouring bubble it touches
/// most, until each bubble is one piece. Returns the number of sites moved.
fn merge_fragments(sim: &mut Simulation) -> usize {
    let (w, h) = (sim.grid.width(), sim.grid.height());
    let mut moved = 0;
    for _pass in 0..20 {
        let comps = component_labels(&sim.grid);
        let mut size = vec![0usize; comps.count];
        for &c in &comps.labels {
            size[c as usize] += 1;
        }
        let mut largest: Vec<Option<u32>> = vec![None; sim.cells.len()];
        for &c in &comps.labels {
            let id = comps.component_ids[c as usize] as usize;
            let better = match largest[id] {
                None => true,
                Some(l) => size[c as usize] > size[l as usize],
            };
            if better {
                largest[id] = Some(c);
            }
        }
        let mut changed = 0;
        // Frozen cells (obstacles) keep every site, and take none.
        let frozen = sim.frozen_kinds;
        let movable = |k: u8| kind::is_cell(k) && (frozen >> k) & 1 == 0;
        for i in 0..w * h {
            let id = comps.component_ids[comps.labels[i] as usize];
            if !movable(sim.cells.kind(id)) || largest[id as usize] == Some(comps.labels[i]) {
                continue;
            }
            let (x, y) = (i % w, i / w);
            let mut best: Option<u32> = None;
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let nb = sim.grid.neighbor(x, y, dx, dy);
                if nb != id && nb != sim.cells.wall_id() && movable(sim.cells.kind(nb)) {
                    best = Some(nb);
                    break;
                }
            }
            if let Some(nb) = best {
                sim.force_set(x, y, nb);
                changed += 1;
            }
        }
        moved += changed;
        if changed == 0 {
            break;
        }
    }
    moved
}

/// Builds the initial foam of a config, relaxed and checked, ready for MCS 0.
pub fn prepare(config: &Config) -> Result<Simulation> {
    refuse_3d(config)?;
    let sim = match &config.foam.init {
        InitSource::FromNpy { from_npy } => return prepare_labels(config, &read_labels(from_npy)?),
        InitSource::FromPng {
            from_png,
            cavity_rgb,
        } => {
            return prepare_labels(config, &read_png_labels(from_png, *cavity_rgb)?);
        }
        InitSource::Generated(arrangement) => {
            let seeded = seeded_labels(config, *arrangement)?;
            let (labels, obstacles) = starts::place_obstacles(config, &seeded, true)?;
            let mut sim = assemble(
                config,
                &labels,
                None,
                derive_seed(config.seed, stream::RELAX),
            )?;
            // Types and targets before healing: each bubble heals towards its own.
            starts::type_cells(&mut sim, config, &obstacles, true)?;
            apply_targets(&mut sim, config)?;
            relax(&mut sim, config)?;
            if config.foam.liquid_fraction > 0.0 {
                // A wet foam: the healed dry foam's bubbles give their sites to the liquid,
                // each down to its wetted target, keeping whole (`init::wet`); checked as
                // healed. Healing a seeded foam with the liquid already in place (held fixed
                // with the cavity's cell) would leave the bubbles the liquid cuts off far
                // from their targets, and healing again after it moves them off.
                wet::wet_start(&mut sim, config)?;
                check_relaxed(&sim, config)?;
            }
            if config.foam.targets == Targets::Rule(TargetRule::AsSeeded) {
                // "As seeded" is each bubble's area at MCS 0, once healed.
                apply_targets(&mut sim, config)?;
            }
            sim.rng = stream_rng(config.seed, stream::DYNAMICS);
            sim.mcs = 0;
            sim.stats = Default::default();
            sim
        }
    };
    Ok(settled(sim))
}

/// Builds the foam of a config from a label field already in memory, as `prepare` does for
/// `foam.init = { from_npy = … }` (which `foam.init` the config names plays no part).
pub fn prepare_labels(config: &Config, labels: &Labels) -> Result<Simulation> {
    refuse_3d(config)?;
    let dynamics_seed = derive_seed(config.seed, stream::DYNAMICS);
    let (labels, obstacles) = starts::place_obstacles(config, labels, false)?;
    let mut sim = assemble(config, &labels, None, dynamics_seed)?;
    starts::type_cells(&mut sim, config, &obstacles, false)?;
    wet::wet_start(&mut sim, config)?;
    apply_targets(&mut sim, config)?;
    Ok(settled(sim))
}

/// A 3D config builds a 3D foam (`solid::prepare3`), never a 2D one of its width and height.
fn refuse_3d(config: &Config) -> Result<()> {
    if config.is_3d() {
        return Err(FrothError::Init(format!(
            "foam.depth = {} makes a 3D run: it is run by `froth run` (experiment::solid, init::solid::prepare3), not as a 2D simulation",
            config.foam.depth
        )));
    }
    Ok(())
}

/// The cavity's target is its area at MCS 0; the energy is summed afresh.
fn settled(mut sim: Simulation) -> Simulation {
    let cavity_area = sim.cells.area(0) as f64;
    sim.cells.set_target(0, cavity_area);
    sim.resync_energy();
    sim
}

/// Sets every bubble's target area by `foam.targets` (uniform ones are already set).
fn apply_targets(sim: &mut Simulation, config: &Config) -> Result<()> {
    if set_targets(&mut sim.cells, sim.frozen_kinds, config)? {
        sim.resync_energy();
    }
    Ok(())
}

/// Sets the target area (volume, in 3D) of every cell of `cells` by `foam.targets`, cells of
/// the `frozen_kinds` left as they are; false when the targets are uniform (already set), so
/// nothing changed. The 2D and the 3D starts both call it.
pub(crate) fn set_targets(cells: &mut Cells, frozen_kinds: u16, config: &Config) -> Result<bool> {
    let bubbles: Vec<u32> = cells.cell_ids().collect();
    match &config.foam.targets {
        Targets::Rule(TargetRule::Uniform) => return Ok(false),
        Targets::Rule(TargetRule::AsSeeded) => {
            for id in bubbles {
                let a = cells.area(id);
                if a > 0 {
                    cells.set_target(id, a as f64);
                }
            }
        }
        Targets::FromNpy { from_npy } => {
            let values = read_values(from_npy)?;
            let bad = |m: String| FrothError::Input {
                path: from_npy.clone(),
                message: m,
            };
            if values.len() != cells.len() {
                return Err(bad(format!(
                    "holds {} targets, the lattice has {} cells (ids 0..{}; entry id is the target of bubble id, entry 0, the cavity/medium, is not used)",
                    values.len(),
                    cells.len(),
                    cells.len() - 1
                )));
            }
            for id in bubbles {
                if (frozen_kinds >> cells.kind(id)) & 1 == 1 {
                    // A frozen cell never changes: its target plays no part.
                    continue;
                }
                let t = values[id as usize];
                if !(t.is_finite() && t > 0.0) {
                    return Err(bad(format!(
                        "entry {id} (bubble {id}) is {t}; every bubble's target must be a finite number > 0"
                    )));
                }
                cells.set_target(id, t);
            }
        }
    }
    Ok(true)
}

/// Heals a seeded foam with the cavity held fixed ([`heal::rounds`]).
fn relax(sim: &mut Simulation, config: &Config) -> Result<()> {
    // Only the sequential samplers honour the frozen cavity.
    let sampler = sim.sampler;
    sim.sampler = crate::engine::Sampler::Naive;
    sim.freeze_cavity = true;
    let run = |sim: &mut Simulation, mcs, temperature| {
        sim.run_mcs(mcs, temperature);
        merge_fragments(sim);
    };
    let outcome = heal::rounds(sim, config, run, |sim| check_relaxed(sim, config));
    sim.freeze_cavity = false;
    sim.sampler = sampler;
    sim.resync_energy();
    outcome
}

/// Every bubble whole and near its target ([`heal::verdict`]).
fn check_relaxed(sim: &Simulation, config: &Config) -> Result<()> {
    let parts = pieces(&sim.grid, sim.cells.len());
    let words = heal::Words {
        cells: "bubbles",
        size: "a bubble's area",
    };
    let frozen = sim.frozen_kinds;
    heal::verdict(
        &sim.cells,
        frozen,
        config,
        |id| parts[id as usize].len(),
        words,
    )
}

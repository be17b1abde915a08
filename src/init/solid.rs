//! The initial 3D foam (docs/3d.md, "Starts"): Voronoi cells of random seeds (monodisperse,
//! or a power diagram of log-normal sizes), a body-centred cubic or simple cubic packing
//! (`geometry::voronoi3`, the packings the measurements' tests use), or a (D, H, W) npy; a
//! spheroidal cavity or an aggregate (a ball of cells in the medium) as in 2D; healed by the
//! 2D start's rounds of hot and cold MCS with the cavity held, fragments merged.

use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::cells::{kind, Cells};
use crate::config::{spheroid_axes, Arrangement, Config, InitSource, TargetRule, Targets};
use crate::engine::{Sampler, Simulation3};
use crate::error::{FrothError, Result};
use crate::geometry::voronoi3::{bcc_seeds, cubic_seeds, voronoi_labels, Seed};
use crate::hamiltonian::{AreaConstraint, Hamiltonian3, Surface3};
use crate::io::npy::read_labels3;
use crate::lattice::{Box3, Grid3, Neighborhood3, FACE_OFFSETS};
use crate::rng::{derive_seed, stream, stream_rng};

/// The 3D energy model of a config for a grid: its cell types' (the study's preset: bubbles
/// and the cavity, from `[model]`), the type's force (Fx, Fy) with Fz = 0.
pub fn hamiltonian3(config: &Config, grid: &Grid3) -> Hamiltonian3 {
    let types = config.cell_types();
    let stencil =
        Neighborhood3::new(config.model.neighbor_order).expect("validated neighbor_order");
    let mut h = Hamiltonian3::new(
        types.j,
        stencil,
        AreaConstraint::new(types.lambda_area),
        grid,
    );
    if types.has_perimeter() {
        h.surface = Some(Surface3 {
            lambda: types.lambda_perimeter,
            target: types.target_perimeter,
        });
    }
    if types.has_force() {
        h.force = Some(types.force.map(|[fx, fy]| [fx, fy, 0.0]));
    }
    h
}

/// A 3D simulation over `ids` (one per site of `shape`, [`Box3::index`] order; id 0 the
/// cavity/medium, the others cells of the start's type).
pub fn assemble3(config: &Config, shape: Box3, ids: &[u32], seed: u64) -> Result<Simulation3> {
    let pad = config.pad_3d();
    for (axis, side) in [
        ("width", shape.width),
        ("height", shape.height),
        ("depth", shape.depth),
    ] {
        if side <= 2 * pad {
            return Err(FrothError::Init(format!(
                "a {}×{}×{} lattice is too small for neighbour order {} / copy order {}: its {axis} must exceed {}",
                shape.width, shape.height, shape.depth, config.model.neighbor_order, config.model.copy_order, 2 * pad
            )));
        }
    }
    let n = ids.iter().copied().max().unwrap_or(0) as usize + 1;
    let types = config.cell_types();
    let mut kinds = vec![types.start; n];
    kinds[0] = kind::CAVITY;
    let target =
        types.target_area[types.start as usize].unwrap_or(f64::from(config.foam.bubble_area));
    let mut targets = vec![target; n];
    targets[0] = ids.iter().filter(|&&id| id == 0).count() as f64;
    let cells = Cells::new(kinds, targets);
    let grid = Grid3::from_ids(shape, pad, cells.wall_id(), ids);
    let ham = hamiltonian3(config, &grid);
    let copy = Neighborhood3::new(config.model.copy_order).expect("validated copy_order");
    let mut sim = Simulation3::new(grid, cells, ham, copy, seed);
    sim.sampler = config.engine.sampler;
    sim.connectivity = types.connectivity;
    sim.connected_kinds = types.connected;
    sim.frozen_kinds = types.frozen;
    Ok(sim)
}

/// Builds the initial 3D foam of a config, healed and checked, ready for MCS 0.
pub fn prepare3(config: &Config) -> Result<Simulation3> {
    let mut sim = match &config.foam.init {
        InitSource::FromNpy { from_npy } => {
            let data = read_labels3(from_npy)?;
            let f = &config.foam;
            let shape = Box3 {
                width: data.width,
                height: data.height,
                depth: data.depth,
                ..config.box3()
            };
            if (f.width, f.height, f.depth) != (data.width, data.height, data.depth) {
                return Err(FrothError::Input {
                    path: from_npy.clone(),
                    message: format!(
                        "holds a {}×{}×{} lattice (shape (D, H, W) = ({}, {}, {})); the config's foam.width × height × depth is {}×{}×{}: set them to the file's",
                        data.width, data.height, data.depth, data.depth, data.height, data.width, f.width, f.height, f.depth
                    ),
                });
            }
            let mut sim = assemble3(
                config,
                shape,
                &data.ids,
                derive_seed(config.seed, stream::DYNAMICS),
            )?;
            type_cells3(&mut sim, config)?;
            apply_targets3(&mut sim, config)?;
            sim
        }
        InitSource::Generated(arrangement) => {
            let shape = config.box3();
            let ids = seeded_labels3(config, *arrangement)?;
            let mut sim = assemble3(config, shape, &ids, derive_seed(config.seed, stream::RELAX))?;
            type_cells3(&mut sim, config)?;
            apply_targets3(&mut sim, config)?;
            relax3(&mut sim, config)?;
            if config.foam.targets == Targets::Rule(TargetRule::AsSeeded) {
                apply_targets3(&mut sim, config)?;
            }
            sim.rng = stream_rng(config.seed, stream::DYNAMICS);
            sim.mcs = 0;
            sim.stats = Default::default();
            sim
        }
        InitSource::FromPng { .. } => unreachable!("refused in 3D by the config check"),
    };
    let cavity = sim.cells.area(0) as f64;
    sim.cells.set_target(0, cavity);
    sim.resync_energy();
    Ok(sim)
}

/// The seeded label field of a generated 3D foam, before healing, in [`Box3::index`] order.
pub fn seeded_labels3(config: &Config, arrangement: Arrangement) -> Result<Vec<u32>> {
    let f = &config.foam;
    let shape = config.box3();
    let area = f64::from(f.bubble_area);
    let mut rng = stream_rng(config.seed, stream::INIT);
    let seeds: Vec<Seed> = match arrangement {
        Arrangement::Bcc => bcc_seeds(shape, f.packing_3d(arrangement)),
        Arrangement::Cubic => cubic_seeds(shape, f.packing_3d(arrangement)),
        Arrangement::Voronoi => voronoi_seeds3(f.cells_3d(), shape, &mut rng),
        Arrangement::Hexagonal => unreachable!("refused in 3D by the config check"),
    };
    // Polydisperse: power-diagram weights, drawn after the seeds.
    let weights = (f.dispersity > 0.0 && arrangement == Arrangement::Voronoi)
        .then(|| lognormal_weights3(seeds.len(), shape.sites(), f.dispersity, &mut rng));
    let centre = [shape.width, shape.height, shape.depth].map(|l| l as f64 / 2.0);
    let (mask, keep, nearest_first): (Vec<bool>, usize, bool) = if let Some(agg) = &config.aggregate
    {
        let (a, b) = spheroid_axes(agg.cells as f64 * area, agg.aspect, false);
        let inside = spheroid_mask(shape, centre, a, b, agg.angle_deg, false);
        (inside.iter().map(|&i| !i).collect(), agg.cells, true)
    } else if config.cavity.area_ratio > 0.0 {
        let cav = &config.cavity;
        let box_shape = cav.shape == crate::geometry::CavityShape::Rectangle;
        let (a, b) = spheroid_axes(cav.area_ratio * area, cav.aspect, box_shape);
        let mask = spheroid_mask(shape, centre, a, b, cav.angle_deg, box_shape);
        let free = mask.iter().filter(|&&m| !m).count();
        let keep = ((free as f64 / area).round() as usize).clamp(1, seeds.len());
        (mask, keep, false)
    } else {
        (vec![false; shape.sites()], seeds.len(), false)
    };
    // The cavity takes the place of the seeds nearest its centre; an aggregate keeps the
    // seeds nearest its centre (stable sorts: ties keep seed order).
    let r2 = |s: &Seed| {
        let d = [s.0 - centre[0], s.1 - centre[1], s.2 - centre[2]];
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    };
    let mut order: Vec<usize> = (0..seeds.len()).collect();
    if nearest_first {
        order.sort_by(|&p, &q| r2(&seeds[p]).total_cmp(&r2(&seeds[q])));
    } else {
        order.sort_by(|&p, &q| r2(&seeds[q]).total_cmp(&r2(&seeds[p])));
    }
    order.truncate(keep);
    if keep == seeds.len() {
        order.sort_unstable();
    }
    let kept: Vec<Seed> = order.iter().map(|&i| seeds[i]).collect();
    let mut ids = match &weights {
        None => voronoi_labels(shape, &kept),
        Some(w) => {
            let kw: Vec<f64> = order.iter().map(|&i| w[i]).collect();
            power_labels(shape, &kept, &kw)
        }
    };
    for (id, &m) in ids.iter_mut().zip(&mask) {
        if m {
            *id = 0;
        }
    }
    super::renumber_in_scan_order(&mut ids);
    if ids.iter().all(|&id| id == 0) {
        return Err(FrothError::Init("no room is left for bubbles".into()));
    }
    Ok(ids)
}

/// Sites inside a spheroid (or a box, `box_shape`) of semi-axes (a, b, b) centred at
/// `centre`, its long axis at `angle_deg` from +x in the xy plane (site centres at
/// half-integers).
fn spheroid_mask(
    shape: Box3,
    centre: [f64; 3],
    a: f64,
    b: f64,
    angle_deg: f64,
    box_shape: bool,
) -> Vec<bool> {
    let (s, c) = angle_deg.to_radians().sin_cos();
    (0..shape.sites())
        .map(|i| {
            let (x, y, z) = shape.coords(i);
            let d = [
                x as f64 + 0.5 - centre[0],
                y as f64 + 0.5 - centre[1],
                z as f64 + 0.5 - centre[2],
            ];
            let u = (c * d[0] + s * d[1]) / a;
            let v = (-s * d[0] + c * d[1]) / b;
            let w = d[2] / b;
            if box_shape {
                u.abs() <= 1.0 && v.abs() <= 1.0 && w.abs() <= 1.0
            } else {
                u * u + v * v + w * w <= 1.0
            }
        })
        .collect()
}

/// `n` random seeds by random sequential addition, at least 0.7 of the mean spacing apart
/// (the exclusion shrinking by 0.8 after 1000 failures in a row, as the 2D start's), distances
/// periodic along periodic axes.
pub fn voronoi_seeds3(n: usize, shape: Box3, rng: &mut Xoshiro256PlusPlus) -> Vec<Seed> {
    let l = [shape.width, shape.height, shape.depth].map(|v| v as f64);
    let spacing = (l[0] * l[1] * l[2] / n.max(1) as f64).cbrt();
    let mut min_d2 = (0.7 * spacing).powi(2);
    // Buckets at least the first exclusion wide (it only shrinks).
    let nb = l.map(|v| ((v / (0.7 * spacing).max(1e-9)).floor() as usize).clamp(1, 1 << 10));
    let bl = [0, 1, 2].map(|a| l[a] / nb[a] as f64);
    let bucket = |p: [f64; 3]| [0, 1, 2].map(|a| ((p[a] / bl[a]) as usize).min(nb[a] - 1));
    let flat = |b: [usize; 3]| (b[2] * nb[1] + b[1]) * nb[0] + b[0];
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); nb[0] * nb[1] * nb[2]];
    let mut seeds: Vec<Seed> = Vec::with_capacity(n);
    let mut failures = 0;
    while seeds.len() < n {
        let p = [
            rng.random::<f64>() * l[0],
            rng.random::<f64>() * l[1],
            rng.random::<f64>() * l[2],
        ];
        let b = bucket(p);
        let mut ok = true;
        'around: for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let mut q = [0usize; 3];
                    for (a, d) in [dx, dy, dz].into_iter().enumerate() {
                        let v = b[a] as i64 + d;
                        q[a] = if shape.periodic[a] {
                            v.rem_euclid(nb[a] as i64) as usize
                        } else if (0..nb[a] as i64).contains(&v) {
                            v as usize
                        } else {
                            continue;
                        };
                    }
                    for &i in &members[flat(q)] {
                        let s = seeds[i];
                        if distance2(p, [s.0, s.1, s.2], l, shape.periodic) < min_d2 {
                            ok = false;
                            break 'around;
                        }
                    }
                }
            }
        }
        if ok {
            members[flat(b)].push(seeds.len());
            seeds.push((p[0], p[1], p[2]));
            failures = 0;
        } else {
            failures += 1;
            if failures > 1000 {
                min_d2 *= 0.8;
                failures = 0;
            }
        }
    }
    seeds
}

fn distance2(p: [f64; 3], q: [f64; 3], l: [f64; 3], periodic: [bool; 3]) -> f64 {
    (0..3)
        .map(|a| {
            let mut d = (p[a] - q[a]).abs();
            if periodic[a] {
                d = d.min(l[a] - d);
            }
            d * d
        })
        .sum()
}

/// Power-diagram weights (squared radii of balls of the drawn volumes) for `n` seeds on
/// `sites` sites, volumes log-normal ([`super::seeds::lognormal_sizes`]).
fn lognormal_weights3(
    n: usize,
    sites: usize,
    sigma: f64,
    rng: &mut Xoshiro256PlusPlus,
) -> Vec<f64> {
    let volumes = super::seeds::lognormal_sizes(n, sites, sigma, rng);
    let radius = |v: f64| (3.0 * v / (4.0 * std::f64::consts::PI)).cbrt();
    volumes.into_iter().map(|v| radius(v).powi(2)).collect()
}

/// Every site labelled 1 + the index of the seed of least power distance |p − s|² − w (ties
/// to the lower index): a Laguerre diagram, each cell convex. Seeds are binned; a site's
/// search widens ring by ring until no unvisited bin can beat the best found.
fn power_labels(shape: Box3, seeds: &[Seed], weights: &[f64]) -> Vec<u32> {
    let l = [shape.width, shape.height, shape.depth].map(|v| v as f64);
    let spacing = (l[0] * l[1] * l[2] / seeds.len().max(1) as f64).cbrt();
    let nb = l.map(|v| ((v / spacing).floor() as usize).clamp(1, 1 << 10));
    let bl = [0, 1, 2].map(|a| l[a] / nb[a] as f64);
    let min_bl = bl.iter().cloned().fold(f64::INFINITY, f64::min);
    let flat = |b: [usize; 3]| (b[2] * nb[1] + b[1]) * nb[0] + b[0];
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); nb[0] * nb[1] * nb[2]];
    for (i, s) in seeds.iter().enumerate() {
        let p = [s.0, s.1, s.2];
        let b = [0, 1, 2].map(|a| ((p[a].rem_euclid(l[a]) / bl[a]) as usize).min(nb[a] - 1));
        members[flat(b)].push(i);
    }
    let w_max = weights.iter().cloned().fold(0.0f64, f64::max);
    let max_ring = *nb.iter().max().expect("three axes") as i64;
    (0..shape.sites())
        .map(|i| {
            let (x, y, z) = shape.coords(i);
            let p = [x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5];
            let b = [0, 1, 2].map(|a| ((p[a] / bl[a]) as usize).min(nb[a] - 1));
            let mut best = (f64::INFINITY, usize::MAX);
            for ring in 0..=max_ring {
                // Every bin of this ring lies at least (ring − 1) bins away.
                let reach = ((ring - 1).max(0) as f64 * min_bl).powi(2) - w_max;
                if reach > best.0 {
                    break;
                }
                for dz in -ring..=ring {
                    for dy in -ring..=ring {
                        for dx in -ring..=ring {
                            if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                                continue;
                            }
                            let mut q = [0usize; 3];
                            let mut inside = true;
                            for (a, d) in [dx, dy, dz].into_iter().enumerate() {
                                let v = b[a] as i64 + d;
                                if shape.periodic[a] {
                                    // Wide rings may wrap onto bins seen before: a repeat.
                                    q[a] = v.rem_euclid(nb[a] as i64) as usize;
                                } else if (0..nb[a] as i64).contains(&v) {
                                    q[a] = v as usize;
                                } else {
                                    inside = false;
                                }
                            }
                            if !inside {
                                continue;
                            }
                            for &s in &members[flat(q)] {
                                let sp = seeds[s];
                                let d = distance2(p, [sp.0, sp.1, sp.2], l, shape.periodic)
                                    - weights[s];
                                if d < best.0 || (d == best.0 && s < best.1) {
                                    best = (d, s);
                                }
                            }
                        }
                    }
                }
            }
            best.1 as u32 + 1
        })
        .collect()
}

/// Gives the start's cells their types by `types.fractions` (a seeded shuffle over the cells
/// with sites, as the 2D start does); `types.start` was given by [`assemble3`].
fn type_cells3(sim: &mut Simulation3, config: &Config) -> Result<()> {
    let t = &config.types;
    if t.fractions.is_empty() {
        return Ok(());
    }
    let types = config.cell_types();
    let ids: Vec<u32> = (1..sim.cells.len() as u32).collect();
    let kinds = super::starts::types_by_fraction(&sim.cells, &ids, config, &types);
    let bubble_area = f64::from(config.foam.bubble_area);
    for (id, k) in kinds {
        sim.cells.set_kind(id, k);
        sim.cells
            .set_target(id, types.target_area[k as usize].unwrap_or(bubble_area));
    }
    sim.resync_energy();
    Ok(())
}

/// Sets every cell's target volume by `foam.targets` (uniform ones are already set).
fn apply_targets3(sim: &mut Simulation3, config: &Config) -> Result<()> {
    if super::set_targets(&mut sim.cells, sim.frozen_kinds, config)? {
        sim.resync_energy();
    }
    Ok(())
}

/// The face-connected pieces of every id: a piece index per site and each piece's id.
pub fn pieces3(shape: Box3, ids: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let mut piece = vec![u32::MAX; ids.len()];
    let mut piece_ids = Vec::new();
    let mut stack = Vec::new();
    for start in 0..ids.len() {
        if piece[start] != u32::MAX {
            continue;
        }
        let p = piece_ids.len() as u32;
        let id = ids[start];
        piece_ids.push(id);
        piece[start] = p;
        stack.push(start);
        while let Some(i) = stack.pop() {
            let (x, y, z) = shape.coords(i);
            for &d in &FACE_OFFSETS {
                if let Some(j) = shape.offset(x, y, z, d) {
                    if piece[j] == u32::MAX && ids[j] == id {
                        piece[j] = p;
                        stack.push(j);
                    }
                }
            }
        }
    }
    (piece, piece_ids)
}

/// Gives every piece of a cell but its largest, site by site, to a face neighbour in another
/// movable cell, until each cell is one piece. Returns the sites moved.
fn merge_fragments3(sim: &mut Simulation3) -> usize {
    let shape = sim.shape();
    let frozen = sim.frozen_kinds;
    let mut moved = 0;
    for _pass in 0..20 {
        let ids = sim.grid.interior();
        let (piece, piece_ids) = pieces3(shape, &ids);
        let mut size = vec![0usize; piece_ids.len()];
        for &p in &piece {
            size[p as usize] += 1;
        }
        let mut largest: Vec<Option<u32>> = vec![None; sim.cells.len()];
        for (p, &id) in piece_ids.iter().enumerate() {
            let l = &mut largest[id as usize];
            if l.is_none_or(|q| size[p] > size[q as usize]) {
                *l = Some(p as u32);
            }
        }
        let movable = |cells: &Cells, id: u32| {
            let k = cells.kind(id);
            kind::is_cell(k) && (frozen >> k) & 1 == 0
        };
        let mut changed = 0;
        for i in 0..ids.len() {
            let id = ids[i];
            if !movable(&sim.cells, id) || largest[id as usize] == Some(piece[i]) {
                continue;
            }
            let (x, y, z) = shape.coords(i);
            let to = FACE_OFFSETS.iter().find_map(|&d| {
                let j = shape.offset(x, y, z, d)?;
                let nb = sim
                    .grid
                    .get(shape.coords(j).0, shape.coords(j).1, shape.coords(j).2);
                (nb != id && movable(&sim.cells, nb)).then_some(nb)
            });
            if let Some(nb) = to {
                sim.force_set(x, y, z, nb);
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

/// Heals a seeded 3D foam with the cavity held (naive sampler, [`super::heal::rounds`]);
/// cells are whole when face-connected.
fn relax3(sim: &mut Simulation3, config: &Config) -> Result<()> {
    let sampler = sim.sampler;
    sim.sampler = Sampler::Naive;
    sim.freeze_cavity = true;
    let run = |sim: &mut Simulation3, mcs, temperature| {
        sim.run_mcs(mcs, temperature);
        merge_fragments3(sim);
    };
    let outcome = super::heal::rounds(sim, config, run, |sim| {
        let ids = sim.grid.interior();
        let (_, piece_ids) = pieces3(sim.shape(), &ids);
        let mut count = vec![0usize; sim.cells.len()];
        for &id in &piece_ids {
            count[id as usize] += 1;
        }
        let words = super::heal::Words {
            cells: "cells",
            size: "a cell's volume",
        };
        super::heal::verdict(
            &sim.cells,
            sim.frozen_kinds,
            config,
            |id| count[id as usize],
            words,
        )
    });
    sim.freeze_cavity = false;
    sim.sampler = sampler;
    sim.resync_energy();
    outcome
}

//! What a start adds to its foam: frozen obstacles placed in the label field, and the types
//! of the start's cells, by fractions (a seeded shuffle) or from a per-site array
//! (docs/cell_types.md, "Starts").

use std::borrow::Cow;
use std::path::Path;

use rand::RngExt;

use crate::cells::{kind, Cells};
use crate::config::{obstacle_sites, CellTypes, Config, InitSource, ObstacleShape};
use crate::engine::Simulation;
use crate::error::{FrothError, Result};
use crate::io::npy::{read_integer_grid, read_mask, Labels};
use crate::rng::{stream, stream_rng};

/// The obstacles of a start: their cell ids, in the order of `[[obstacles]]`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Obstacles {
    pub ids: Vec<u32>,
}

fn input(path: &Path, key: &str, message: String) -> FrothError {
    FrothError::Input {
        path: path.to_path_buf(),
        message: format!("{key}: {message}"),
    }
}

/// Places the config's obstacles in `labels`: each becomes one new cell, its id after the
/// foam's, taking its sites from whatever was there. With `renumber` (a seeded foam, whose ids
/// are froth's own) a foam cell left with no site is dropped and the others keep their order,
/// ids 1, 2, … ; without (a file's foam, whose ids a targets array may name) every foam cell
/// keeps its id, one left with no site with area 0, as an id the file skips.
pub fn place_obstacles<'a>(
    config: &Config,
    labels: &'a Labels,
    renumber: bool,
) -> Result<(Cow<'a, Labels>, Obstacles)> {
    if config.obstacles.is_empty() {
        return Ok((Cow::Borrowed(labels), Obstacles::default()));
    }
    let (w, h) = (labels.width, labels.height);
    let mut masks = Vec::with_capacity(config.obstacles.len());
    for (i, o) in config.obstacles.iter().enumerate() {
        masks.push(match (o.shape, &o.from_npy) {
            (ObstacleShape::Npy, Some(path)) => {
                let key = format!("obstacles[{i}].from_npy");
                let grid = read_mask(path)?;
                if (grid.width, grid.height) != (w, h) {
                    return Err(input(
                        path,
                        &key,
                        format!(
                            "the mask is {}×{} (width × height), the lattice {w}×{h}; it must have the lattice's shape",
                            grid.width, grid.height
                        ),
                    ));
                }
                let mask: Vec<bool> = grid.values.iter().map(|&v| v != 0).collect();
                if !mask.contains(&true) {
                    return Err(input(
                        path,
                        &key,
                        "the mask holds no site (every value is 0)".into(),
                    ));
                }
                Some(mask)
            }
            _ => None,
        });
    }
    let sites = obstacle_sites(&config.obstacles, w, h, &masks)
        .map_err(|(i, m)| FrothError::Init(format!("obstacles[{i}]: {m}")))?;
    let mut ids = labels.ids.clone();
    let n_foam = ids.iter().copied().max().unwrap_or(0) as usize + 1;
    for (i, set) in sites.iter().enumerate() {
        // Marked past every foam id for now; numbered once the foam's ids are settled.
        let mark = (n_foam + i) as u32;
        for &s in set {
            ids[s] = mark;
        }
    }
    let first = if renumber {
        let periodic_y = config.model.boundary_y == crate::lattice::BoundaryY::Periodic;
        make_room(
            &mut ids,
            &labels.ids,
            n_foam,
            w,
            h,
            periodic_y,
            config.foam.bubble_area,
        );
        let mut present = vec![false; n_foam];
        for &id in &ids {
            if (id as usize) < n_foam {
                present[id as usize] = true;
            }
        }
        present[0] = true;
        let mut map = vec![0u32; n_foam];
        let mut next = 0u32;
        for (old, &p) in present.iter().enumerate() {
            if p {
                map[old] = next;
                next += 1;
            }
        }
        for id in &mut ids {
            if (*id as usize) < n_foam {
                *id = map[*id as usize];
            }
        }
        next
    } else {
        n_foam as u32
    };
    for id in &mut ids {
        if *id as usize >= n_foam {
            *id = first + (*id - n_foam as u32);
        }
    }
    let obstacles = Obstacles {
        ids: (0..sites.len() as u32).map(|i| first + i).collect(),
    };
    Ok((
        Cow::Owned(Labels {
            width: w,
            height: h,
            ids,
        }),
        obstacles,
    ))
}

/// A seeded foam makes room for its obstacles as for its cavity: it keeps as many bubbles as
/// the area left to them holds, round(taken / bubble_area) fewer than it had, `taken` the
/// sites the obstacles took from bubbles. The bubbles dropped are those left smallest (ties:
/// the lower id; every bubble left with no site among them); each of their sites goes to the
/// first bubble kept beside it (4 neighbours, +x, −x, +y, −y), round by round until none is
/// left. A bubble whose sites no kept bubble reaches stays. `ids`: the field with the
/// obstacles placed (ids ≥ `n_foam`), `before` the foam as seeded.
fn make_room(
    ids: &mut [u32],
    before: &[u32],
    n_foam: usize,
    w: usize,
    h: usize,
    periodic_y: bool,
    bubble_area: u32,
) {
    let is_bubble = |id: u32| id != 0 && (id as usize) < n_foam;
    let taken = before
        .iter()
        .zip(ids.iter())
        .filter(|&(&b, &a)| is_bubble(b) && !is_bubble(a))
        .count();
    let mut area = vec![0usize; n_foam];
    for &id in ids.iter() {
        if is_bubble(id) {
            area[id as usize] += 1;
        }
    }
    let mut by_area: Vec<u32> = (1..n_foam as u32).collect();
    by_area.sort_by_key(|&id| area[id as usize]);
    let drop_n = (taken as f64 / f64::from(bubble_area)).round() as usize;
    let mut dropped = vec![false; n_foam];
    for &id in &by_area {
        if area[id as usize] == 0 {
            dropped[id as usize] = true;
        }
    }
    for &id in by_area.iter().take(drop_n) {
        dropped[id as usize] = true;
    }
    loop {
        let now = ids.to_vec();
        let mut changed = false;
        for y in 0..h {
            for x in 0..w {
                let id = now[y * w + x];
                if !is_bubble(id) || !dropped[id as usize] {
                    continue;
                }
                for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
                    let nx = (x as i64 + dx).rem_euclid(w as i64) as usize;
                    let ny = y as i64 + dy;
                    let ny = if periodic_y {
                        ny.rem_euclid(h as i64) as usize
                    } else if (0..h as i64).contains(&ny) {
                        ny as usize
                    } else {
                        continue;
                    };
                    let nb = now[ny * w + nx];
                    if is_bubble(nb) && !dropped[nb as usize] {
                        ids[y * w + x] = nb;
                        changed = true;
                        break;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    // Whatever is left of a dropped bubble no kept one reached stays as it is.
}

/// The counts of each of `shares` (in order) among `n` cells: the largest-remainder rounding
/// of f·n, exact in total (the units left after the floors go to the largest remainders, ties
/// to the earlier type).
pub fn largest_remainder_counts(shares: &[f64], n: usize) -> Vec<usize> {
    let exact: Vec<f64> = shares.iter().map(|&f| f * n as f64).collect();
    let mut counts: Vec<usize> = exact.iter().map(|&x| x.floor() as usize).collect();
    let given: usize = counts.iter().sum();
    let mut order: Vec<usize> = (0..shares.len()).collect();
    // A stable sort: equal remainders keep the types' order.
    order.sort_by(|&a, &b| {
        let (ra, rb) = (exact[a] - counts[a] as f64, exact[b] - counts[b] as f64);
        rb.total_cmp(&ra)
    });
    for &k in order.iter().cycle().take(n.saturating_sub(given)) {
        counts[k] += 1;
    }
    counts
}

/// Gives the start's cells their types — by `types.fractions`, by `types.from_npy`, or
/// `types.start` as [`super::assemble`] did — and the obstacles theirs, each cell's target
/// area its type's (an obstacle's: its own area, so that its constant area term is 0).
/// `generated`: a seeded foam (each cell takes the type most of its sites have in an array)
/// rather than a file's (every site of a cell must have the cell's type).
pub fn type_cells(
    sim: &mut Simulation,
    config: &Config,
    obstacles: &Obstacles,
    generated: bool,
) -> Result<()> {
    let t = &config.types;
    if t.fractions.is_empty() && t.from_npy.is_none() && obstacles.ids.is_empty() {
        return Ok(());
    }
    let types = config.cell_types();
    let n = sim.cells.len();
    let mut is_obstacle = vec![false; n];
    for &id in &obstacles.ids {
        is_obstacle[id as usize] = true;
    }
    let foam: Vec<u32> = (1..n as u32)
        .filter(|&id| !is_obstacle[id as usize])
        .collect();
    let index_of = |name: &str| {
        t.cells
            .iter()
            .position(|c| c.name == name)
            .map(|i| i as u8 + 1)
    };
    let idle = idle_type(&types);
    let kinds: Option<Vec<(u32, u8)>> = if !t.fractions.is_empty() {
        Some(types_by_fraction(&sim.cells, &foam, config, &types))
    } else if let Some(path) = &t.from_npy {
        Some(types_from_array(
            sim,
            config,
            path,
            &is_obstacle,
            generated,
            idle,
        )?)
    } else {
        None
    };
    let bubble_area = f64::from(config.foam.bubble_area);
    for (id, k) in kinds.into_iter().flatten() {
        sim.cells.set_kind(id, k);
        sim.cells
            .set_target(id, types.target_area[k as usize].unwrap_or(bubble_area));
    }
    for (o, &id) in config.obstacles.iter().zip(&obstacles.ids) {
        let k = index_of(&o.kind).expect("validated obstacle type");
        sim.cells.set_kind(id, k);
        let area = sim.cells.area(id) as f64;
        sim.cells.set_target(id, area);
    }
    sim.resync_energy();
    Ok(())
}

/// The types `types.from_npy` gives the start's cells (see [`type_cells`]).
fn types_from_array(
    sim: &Simulation,
    config: &Config,
    path: &Path,
    is_obstacle: &[bool],
    generated: bool,
    idle: u8,
) -> Result<Vec<(u32, u8)>> {
    const KEY: &str = "types.from_npy";
    let types = config.cell_types();
    let grid = read_integer_grid(path)?;
    let (w, h) = (sim.grid.width(), sim.grid.height());
    if (grid.width, grid.height) != (w, h) {
        return Err(input(
            path,
            KEY,
            format!(
                "the array is {}×{} (width × height), the lattice {w}×{h}; it must have the lattice's shape",
                grid.width, grid.height
            ),
        ));
    }
    let last = types.names.len() as i128 - 1;
    let listed = || {
        types
            .names
            .iter()
            .enumerate()
            .map(|(k, name)| format!("{k} = {name}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some((i, v)) = grid
        .values
        .iter()
        .enumerate()
        .find(|(_, &v)| !(0..=last).contains(&v))
    {
        return Err(input(
            path,
            KEY,
            format!(
                "{v} at site ({}, {}) is not a type index; allowed 0..={last} ({})",
                i % w,
                i / w,
                listed()
            ),
        ));
    }
    let n = sim.cells.len();
    // votes[id][k]: sites of cell id with type k; the first site of each type, for messages.
    let mut votes = vec![[0u32; kind::COUNT]; n];
    let mut first_at = vec![[usize::MAX; kind::COUNT]; n];
    for (i, &v) in grid.values.iter().enumerate() {
        let (x, y) = (i % w, i / w);
        let id = sim.grid.get(x, y) as usize;
        if is_obstacle[id] || (generated && id == 0) {
            continue;
        }
        let k = v as usize;
        if !generated && id == 0 && k != 0 {
            return Err(input(
                path,
                KEY,
                format!(
                    "site ({x}, {y}) is the medium's (id 0 in the foam) but has type {k} ({}); the medium's sites must be type 0",
                    types.names[k]
                ),
            ));
        }
        votes[id][k] += 1;
        if first_at[id][k] == usize::MAX {
            first_at[id][k] = i;
        }
    }
    let site = |i: usize| format!("({}, {})", i % w, i / w);
    let mut out = Vec::new();
    for id in 1..n {
        if is_obstacle[id] {
            continue;
        }
        let v = &votes[id];
        let sites: u32 = v.iter().sum();
        if sites == 0 {
            out.push((id as u32, idle));
            continue;
        }
        if generated {
            // The most frequent type among the cell's sites of a cell type, ties to the lower.
            let best = (1..kind::COUNT).max_by_key(|&k| (v[k], std::cmp::Reverse(k)));
            match best {
                Some(k) if v[k] > 0 => out.push((id as u32, k as u8)),
                _ => {
                    return Err(input(
                        path,
                        KEY,
                        format!(
                            "every one of cell {id}'s {sites} sites (the first at {}) has type 0, the medium's; each cell needs sites of a cell type (1..={last}: {})",
                            site(first_at[id][0]),
                            listed()
                        ),
                    ))
                }
            }
            continue;
        }
        let present: Vec<usize> = (0..kind::COUNT).filter(|&k| v[k] > 0).collect();
        if present.len() > 1 {
            let parts: Vec<String> = present
                .iter()
                .map(|&k| {
                    format!(
                        "{} site(s) of type {k} ({}, the first at {})",
                        v[k],
                        types.names[k],
                        site(first_at[id][k])
                    )
                })
                .collect();
            return Err(input(
                path,
                KEY,
                format!(
                    "cell {id} has {}; every site of a cell must have the cell's one type",
                    parts.join(" and ")
                ),
            ));
        }
        let k = present[0];
        if k == 0 {
            return Err(input(
                path,
                KEY,
                format!(
                    "cell {id}'s sites (the first at {}) have type 0, the medium's; a cell's sites need its type (1..={last}: {})",
                    site(first_at[id][0]),
                    listed()
                ),
            ));
        }
        out.push((id as u32, k as u8));
    }
    Ok(out)
}

/// Whether a config's foam is seeded by froth (its ids froth's own) rather than read.
pub fn is_generated(config: &Config) -> bool {
    matches!(config.foam.init, InitSource::Generated(_))
}

/// The type a cell with no site takes: it plays no part, so the first type that is not frozen.
pub(super) fn idle_type(types: &CellTypes) -> u8 {
    (1..types.names.len() as u8)
        .find(|&k| (types.frozen >> k) & 1 == 0)
        .unwrap_or(types.start)
}

/// The types of the cells `ids` by `types.fractions`: exact largest-remainder counts over the
/// cells with sites, shared among them by a seeded shuffle; cells without a site get
/// [`idle_type`]. Used by the 2D and the 3D starts.
pub(super) fn types_by_fraction(
    cells: &Cells,
    ids: &[u32],
    config: &Config,
    types: &CellTypes,
) -> Vec<(u32, u8)> {
    let fractions = &config.types.fractions;
    let (alive, empty): (Vec<u32>, Vec<u32>) = ids.iter().partition(|&&id| cells.area(id) > 0);
    let order: Vec<u8> = (1..types.names.len() as u8).collect();
    let shares: Vec<f64> = order
        .iter()
        .map(|&k| {
            fractions
                .get(&types.names[k as usize])
                .copied()
                .unwrap_or(0.0)
        })
        .collect();
    let counts = largest_remainder_counts(&shares, alive.len());
    let mut list: Vec<u8> = order
        .iter()
        .zip(&counts)
        .flat_map(|(&k, &c)| std::iter::repeat_n(k, c))
        .collect();
    // Fisher–Yates on a stream of its own: which cells get which type is a pure function of
    // the seed, and no other stream is disturbed.
    let mut rng = stream_rng(config.seed, stream::TYPES);
    for i in (1..list.len()).rev() {
        let j = rng.random_range(0..=i);
        list.swap(i, j);
    }
    let idle = idle_type(types);
    alive
        .into_iter()
        .zip(list)
        .chain(empty.into_iter().map(|id| (id, idle)))
        .collect()
}

//! What a start holds besides its foam: an aggregate of cells in the medium (`[aggregate]`),
//! frozen obstacles (`[[obstacles]]`), and the keys that type the start's cells
//! (`types.fractions`, `types.from_npy`); docs/cell_types.md, "Starts".

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{Config, InitSource};
use crate::bounds::{self, Int, Real};
use crate::error::{FrothError, Result};
use crate::geometry::{CavityOutline, CavityShape, ObstacleOutline};

/// `[aggregate]`: `cells` cells seeded in an ellipse of `cells × bubble_area` sites centred in
/// the lattice, the medium around them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AggregateConfig {
    pub cells: usize,
    /// Major / minor axis, ≥ 1.
    pub aspect: f64,
    /// Angle of the major axis from +x, degrees.
    pub angle_deg: f64,
}

impl Default for AggregateConfig {
    fn default() -> Self {
        Self {
            cells: 0,
            aspect: 1.0,
            angle_deg: 0.0,
        }
    }
}

impl AggregateConfig {
    /// The aggregate's ellipse in a `width × height` lattice of bubbles of `bubble_area`
    /// sites: the cavity's outline, `cells` bubble areas.
    pub fn outline(&self, bubble_area: u32, width: usize, height: usize) -> CavityOutline {
        CavityOutline::new(
            CavityShape::Ellipse,
            self.cells as f64 * f64::from(bubble_area),
            self.aspect,
            self.angle_deg,
            width,
            height,
        )
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObstacleShape {
    Disc,
    Rectangle,
    /// A mask of the lattice's shape read from `from_npy`.
    Npy,
}

/// One `[[obstacles]]` table: a frozen cell placed in the lattice after the foam is made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleConfig {
    /// The obstacle's cell type: a declared type with `frozen = true`.
    #[serde(rename = "type")]
    pub kind: String,
    pub shape: ObstacleShape,
    /// The centre of a disc or a rectangle (default: the lattice's centre).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// A rectangle's width and height, sites.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<[u64; 2]>,
    /// A boolean or integer mask `[y, x]` of the lattice's shape (non-zero: the obstacle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_npy: Option<PathBuf>,
}

impl ObstacleConfig {
    /// The outline of a disc or a rectangle in a `width × height` lattice (`None`: a mask).
    pub fn outline(&self, width: usize, height: usize) -> Option<ObstacleOutline> {
        let [cx, cy] = self
            .center
            .unwrap_or([width as f64 / 2.0, height as f64 / 2.0]);
        match self.shape {
            ObstacleShape::Disc => Some(ObstacleOutline::Disc {
                cx,
                cy,
                r: self.radius.unwrap_or(0.0),
            }),
            ObstacleShape::Rectangle => {
                let [w, h] = self.size.unwrap_or([0, 0]);
                Some(ObstacleOutline::Rectangle {
                    cx,
                    cy,
                    w: w as usize,
                    h: h as usize,
                })
            }
            ObstacleShape::Npy => None,
        }
    }

    /// The shape in words, for messages.
    fn describe(&self, width: usize, height: usize) -> String {
        match self.outline(width, height) {
            Some(ObstacleOutline::Disc { cx, cy, r }) => {
                format!("a disc of radius {r} at ({cx}, {cy})")
            }
            Some(ObstacleOutline::Rectangle { cx, cy, w, h }) => {
                format!("a {w}×{h} rectangle at ({cx}, {cy})")
            }
            None => "the mask".into(),
        }
    }
}

/// The row-major site indices of every obstacle in a `width × height` lattice, each checked
/// to lie inside it and to overlap no other. `masks[i]` is obstacle i's mask when it is one
/// (read from its file); a mask obstacle without one (`None`: the file not read yet) is left
/// out (an empty set). The error names the obstacle by index, with the reason.
pub fn obstacle_sites(
    obstacles: &[ObstacleConfig],
    width: usize,
    height: usize,
    masks: &[Option<Vec<bool>>],
) -> std::result::Result<Vec<Vec<usize>>, (usize, String)> {
    let mut owner = vec![u32::MAX; width * height];
    let mut all = Vec::with_capacity(obstacles.len());
    for (i, o) in obstacles.iter().enumerate() {
        let sites = match o.outline(width, height) {
            Some(outline) => {
                let outside = |at: String| {
                    (i, format!(
                        "{} does not fit the {width}×{height} lattice: {at} (an obstacle lies inside 0 ≤ x < {width}, 0 ≤ y < {height}; the walls are beyond the bottom and top rows, and the periodic edges are not wrapped)",
                        o.describe(width, height)
                    ))
                };
                let sites = outline
                    .sites_in(width, height)
                    .map_err(|(x, y)| outside(format!("site ({x}, {y}) lies outside it")))?;
                let (cx, cy) = outline.centre();
                let centre_in =
                    (0.0..width as f64).contains(&cx) && (0.0..height as f64).contains(&cy);
                if sites.is_empty() && !centre_in {
                    return Err(outside("its centre lies outside it".into()));
                }
                sites
            }
            None => match masks.get(i).and_then(Option::as_ref) {
                Some(mask) => (0..mask.len()).filter(|&s| mask[s]).collect(),
                None => Vec::new(),
            },
        };
        if sites.is_empty() && o.shape != ObstacleShape::Npy {
            return Err((i, format!("{} holds no site", o.describe(width, height))));
        }
        for &s in &sites {
            if owner[s] != u32::MAX {
                return Err((
                    i,
                    format!(
                        "{} overlaps obstacles[{}] at site ({}, {}); obstacles may not overlap",
                        o.describe(width, height),
                        owner[s],
                        s % width,
                        s / width
                    ),
                ));
            }
            owner[s] = i as u32;
        }
        all.push(sites);
    }
    Ok(all)
}

fn real_in(file: &str, key: &str, v: f64, bound: Real) -> Result<()> {
    bound.check(v).map(drop).map_err(|e| e.at_key(file, key))
}

fn int_in(file: &str, key: &str, v: u64, bound: Int) -> Result<()> {
    bound.check(v).map(drop).map_err(|e| e.at_key(file, key))
}

fn refuse(file: &str, key: &str, message: impl Into<String>) -> Result<()> {
    Err(FrothError::config(file, key, message))
}

/// Checks `types.fractions`, `types.from_npy`, `[aggregate]` and `[[obstacles]]` (after
/// `[types]` itself is known to be sound).
pub(super) fn validate(c: &Config, file: &str) -> Result<()> {
    validate_typing(c, file)?;
    if let Some(a) = &c.aggregate {
        validate_aggregate(c, a, file)?;
    }
    validate_obstacles(c, file)
}

pub(super) fn validate_typing(c: &Config, file: &str) -> Result<()> {
    let t = &c.types;
    let by = if !t.fractions.is_empty() {
        "types.fractions"
    } else if t.from_npy.is_some() {
        "types.from_npy"
    } else {
        return Ok(());
    };
    if t.cells.is_empty() {
        return refuse(
            file,
            by,
            "types the start's cells, but no types are declared ([[types.cells]] tables, name = \"A\", ...)",
        );
    }
    if !t.fractions.is_empty() && t.from_npy.is_some() {
        return refuse(
            file,
            "types.fractions",
            "give either types.fractions (types by shares, shuffled) or types.from_npy (types from an array), not both",
        );
    }
    if !t.start.is_empty() {
        return refuse(
            file,
            "types.start",
            format!("is not used when {by} types the start's cells; remove one of them"),
        );
    }
    let cell_names = || {
        t.cells
            .iter()
            .filter(|c| !c.frozen)
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut sum = 0.0;
    for (name, &f) in &t.fractions {
        let key = format!("types.fractions.{name}");
        if *name == t.medium.name {
            return refuse(
                file,
                &key,
                format!("`{name}` is the medium, cell 0: fractions share the start's cells among the cell types ({})", cell_names()),
            );
        }
        match t.cells.iter().find(|c| &c.name == name) {
            None => {
                return refuse(
                    file,
                    &key,
                    format!(
                        "unknown type `{name}`; the start's cells can be {}",
                        cell_names()
                    ),
                )
            }
            Some(cell) if cell.frozen => {
                return refuse(
                    file,
                    &key,
                    format!("type `{name}` is frozen: frozen cells are placed as [[obstacles]], not shared out among the start's cells ({})", cell_names()),
                )
            }
            Some(_) => {}
        }
        real_in(file, &key, f, bounds::FRACTION)?;
        sum += f;
    }
    if !t.fractions.is_empty() && (sum - 1.0).abs() > 1e-9 {
        let listed: Vec<String> = t
            .fractions
            .iter()
            .map(|(n, f)| format!("{n} = {f}"))
            .collect();
        return refuse(
            file,
            "types.fractions",
            format!("must sum to 1 (±1e-9), got {sum} ({})", listed.join(", ")),
        );
    }
    Ok(())
}

fn validate_aggregate(c: &Config, a: &AggregateConfig, file: &str) -> Result<()> {
    int_in(
        file,
        "aggregate.cells",
        a.cells as u64,
        bounds::AGGREGATE_CELLS,
    )?;
    real_in(file, "aggregate.aspect", a.aspect, bounds::ASPECT)?;
    real_in(
        file,
        "aggregate.angle_deg",
        a.angle_deg,
        bounds::ORIENTATION,
    )?;
    if c.cavity.area_ratio > 0.0 {
        return refuse(
            file,
            "aggregate",
            format!("an aggregate lies in the medium, which takes the cavity's place: set cavity.area_ratio = 0 with [aggregate] (it is {})", c.cavity.area_ratio),
        );
    }
    if !matches!(c.foam.init, InitSource::Generated(_)) {
        return refuse(
            file,
            "aggregate",
            "is seeded with the foam's arrangement: foam.init must be \"hexagonal\" or \"voronoi\", not a file's foam",
        );
    }
    let f = &c.foam;
    let (w, h) = f.lattice_size();
    let seeds = f.seed_count();
    if a.cells > seeds {
        return refuse(
            file,
            "aggregate.cells",
            format!("{} cells are more than the {seeds} seeds of the foam's arrangement on its {w}×{h} lattice; lower aggregate.cells or enlarge the foam (bubbles_x, bubbles_y)", a.cells),
        );
    }
    let fits = |outline: CavityOutline| {
        let (hx, hy) = outline.half_extents();
        2.0 * hx <= w as f64 - 4.0 && 2.0 * hy <= h as f64 - 4.0
    };
    let outline = a.outline(f.bubble_area, w, h);
    if !fits(outline) {
        let (hx, hy) = outline.half_extents();
        let round = AggregateConfig {
            aspect: 1.0,
            ..a.clone()
        };
        let key = if a.aspect > 1.0 && fits(round.outline(f.bubble_area, w, h)) {
            "aggregate.aspect"
        } else {
            "aggregate.cells"
        };
        return refuse(
            file,
            key,
            format!(
                "an aggregate of {} cells of {} sites with aspect {} spans {:.0}×{:.0} sites and does not fit the {w}×{h} lattice (2 sites of margin each side); lower aggregate.cells or aggregate.aspect, or enlarge the foam (bubbles_x, bubbles_y)",
                a.cells, f.bubble_area, a.aspect, 2.0 * hx, 2.0 * hy
            ),
        );
    }
    Ok(())
}

fn validate_obstacles(c: &Config, file: &str) -> Result<()> {
    let t = &c.types;
    let frozen: Vec<&str> = t
        .cells
        .iter()
        .filter(|c| c.frozen)
        .map(|c| c.name.as_str())
        .collect();
    for (i, o) in c.obstacles.iter().enumerate() {
        let at = |key: &str| format!("obstacles[{i}].{key}");
        let listed = if frozen.is_empty() {
            "no type is frozen: declare one in [[types.cells]] with frozen = true".to_string()
        } else {
            format!("the frozen types are {}", frozen.join(", "))
        };
        match t.cells.iter().find(|c| c.name == o.kind) {
            None => {
                return refuse(
                    file,
                    &at("type"),
                    format!("unknown type `{}`; an obstacle's type is a declared frozen type, and {listed}", o.kind),
                )
            }
            Some(cell) if !cell.frozen => {
                return refuse(
                    file,
                    &at("type"),
                    format!("type `{}` is not frozen: an obstacle never moves, so its type needs frozen = true ({listed})", o.kind),
                )
            }
            Some(_) => {}
        }
        let shape = match o.shape {
            ObstacleShape::Disc => "disc",
            ObstacleShape::Rectangle => "rectangle",
            ObstacleShape::Npy => "npy",
        };
        for (key, given, wanted) in [
            ("radius", o.radius.is_some(), o.shape == ObstacleShape::Disc),
            (
                "size",
                o.size.is_some(),
                o.shape == ObstacleShape::Rectangle,
            ),
            (
                "from_npy",
                o.from_npy.is_some(),
                o.shape == ObstacleShape::Npy,
            ),
            ("center", o.center.is_some(), o.shape != ObstacleShape::Npy),
        ] {
            if given && !wanted {
                return refuse(
                    file,
                    &at(key),
                    format!("does not apply to shape = \"{shape}\" (a disc has center and radius, a rectangle center and size = [w, h], an npy mask from_npy)"),
                );
            }
            if !given && wanted && key != "center" {
                return refuse(
                    file,
                    &at(key),
                    format!("is missing: shape = \"{shape}\" needs it"),
                );
            }
        }
        if let Some(r) = o.radius {
            real_in(file, &at("radius"), r, bounds::OBSTACLE_RADIUS)?;
        }
        for v in o.size.iter().flatten() {
            int_in(file, &at("size"), *v, bounds::OBSTACLE_SIDE)?;
        }
        for v in o.center.iter().flatten() {
            real_in(file, &at("center"), *v, bounds::POSITION)?;
        }
    }
    // A generated foam's lattice is known now; a file's foam is checked when it is read.
    if !c.obstacles.is_empty() && matches!(c.foam.init, InitSource::Generated(_)) {
        let (w, h) = c.foam.lattice_size();
        if let Err((i, message)) = obstacle_sites(&c.obstacles, w, h, &[]) {
            return refuse(file, &format!("obstacles[{i}]"), message);
        }
    }
    Ok(())
}

//! The keys of a 3D run (`foam.depth > 0`, docs/3d.md): its lattice, boundaries and starts,
//! the shapes its cavity and aggregate take, and the refusals both ways — a 3D key on a 2D
//! run, a 2D-only thing on a 3D run — each one line naming the key.

use super::validate::{int_in, real_in};
use super::{Arrangement, BoundaryY, Config, FoamConfig, InitSource};
use crate::bounds;
use crate::error::{FrothError, Result};
use crate::lattice::{Box3, Neighborhood3, MAX_ORDER_3D};

impl Config {
    /// Whether this is a 3D run (`foam.depth > 0`).
    pub fn is_3d(&self) -> bool {
        self.foam.depth > 0
    }

    /// The 3D lattice's shape: x and z periodic unless walled, y by `model.boundary_y`.
    pub fn box3(&self) -> Box3 {
        let m = &self.model;
        let periodic =
            |b: Option<BoundaryY>| b.unwrap_or(BoundaryY::Periodic) == BoundaryY::Periodic;
        Box3 {
            width: self.foam.width,
            height: self.foam.height,
            depth: self.foam.depth,
            periodic: [
                periodic(m.boundary_x),
                m.boundary_y == BoundaryY::Periodic,
                periodic(m.boundary_z),
            ],
        }
    }

    /// The ghost layers a 3D lattice needs: the deeper reach of its two stencils.
    pub fn pad_3d(&self) -> usize {
        let reach = |o: usize| Neighborhood3::new(o).map_or(1, |n| n.reach());
        reach(self.model.neighbor_order).max(reach(self.model.copy_order))
    }
}

impl FoamConfig {
    /// Sites of a 3D lattice.
    pub fn sites_3d(&self) -> usize {
        self.width * self.height * self.depth
    }

    /// Cells per axis of a 3D packing: cubes of `bubble_area` sites (simple cubic) or of two
    /// cells each (bcc), as many along each axis as fit to the nearest whole number (≥ 1).
    pub fn packing_3d(&self, arrangement: Arrangement) -> [usize; 3] {
        let per_cube = if arrangement == Arrangement::Bcc {
            2.0
        } else {
            1.0
        };
        let side = (per_cube * f64::from(self.bubble_area)).cbrt();
        [self.width, self.height, self.depth].map(|l| ((l as f64 / side).round() as usize).max(1))
    }

    /// Seeds of a generated 3D start: `bubbles` (or one per `bubble_area` sites) for Voronoi,
    /// the packing's cells for bcc and cubic.
    pub fn cells_3d(&self) -> usize {
        match self.init {
            InitSource::Generated(a @ (Arrangement::Bcc | Arrangement::Cubic)) => {
                let n = self.packing_3d(a);
                n[0] * n[1] * n[2] * if a == Arrangement::Bcc { 2 } else { 1 }
            }
            _ if self.bubbles > 0 => self.bubbles,
            _ => ((self.sites_3d() as f64 / f64::from(self.bubble_area)).round() as usize).max(1),
        }
    }
}

/// The semi-axes (a, b, b) of a 3D cavity or aggregate of `volume` sites: a spheroid (or a
/// box of sides 2a × 2b × 2b, `rectangle`) with its long axis `aspect` times the others.
pub fn spheroid_axes(volume: f64, aspect: f64, box_shape: bool) -> (f64, f64) {
    let b = if box_shape {
        (volume / (8.0 * aspect)).cbrt()
    } else {
        (3.0 * volume / (4.0 * std::f64::consts::PI * aspect)).cbrt()
    };
    (aspect * b, b)
}

fn refuse(file: &str, key: &str, message: impl Into<String>) -> Result<()> {
    Err(FrothError::config(file, key, message.into()))
}

/// A 2D run (`foam.depth = 0`) refuses what only a 3D lattice has.
pub(super) fn refuse_3d_keys(c: &Config, file: &str) -> Result<()> {
    if c.model.boundary_x == Some(BoundaryY::Walls) {
        return refuse(
            file,
            "model.boundary_x",
            "walls in x apply to a 3D run only (foam.depth ≥ 2): a 2D run is periodic in x, its rows slide under shear",
        );
    }
    if c.model.boundary_z == Some(BoundaryY::Walls) {
        return refuse(
            file,
            "model.boundary_z",
            "applies to a 3D run only (set foam.depth ≥ 2 with foam.width and foam.height)",
        );
    }
    if let InitSource::Generated(a @ (Arrangement::Bcc | Arrangement::Cubic)) = c.foam.init {
        return refuse(
            file,
            "foam.init",
            format!(
                "\"{}\" is a 3D start: set foam.depth ≥ 2 (with foam.width and foam.height), or use \"voronoi\" or \"hexagonal\"",
                crate::io::names::variant_name(&a)
            ),
        );
    }
    Ok(())
}

/// A 3D run's own checks, in place of the 2D foam's, cavity's and starts'.
pub(super) fn validate(c: &Config, file: &str) -> Result<()> {
    let f = &c.foam;
    let m = &c.model;
    int_in(file, "foam.depth", f.depth as u64, bounds::DEPTH).map_err(|_| {
        FrothError::config(
            file,
            "foam.depth",
            format!(
                "must be 0 (a 2D run) or an integer in 2..=65536 (a 3D run), got {}",
                f.depth
            ),
        )
    })?;
    if f.width == 0 || f.height == 0 {
        return refuse(
            file,
            "foam.width",
            "a 3D run (foam.depth > 0) needs foam.width and foam.height (sites; no hexagonal sizing in 3D)",
        );
    }
    int_in(file, "foam.width", f.width as u64, bounds::LATTICE_SIDE)?;
    int_in(file, "foam.height", f.height as u64, bounds::LATTICE_SIDE)?;
    let sites = (f.width as u64) * (f.height as u64) * (f.depth as u64);
    if sites > bounds::MAX_SITES_3D {
        return refuse(
            file,
            "foam.depth",
            format!(
                "a {}×{}×{} lattice has {sites} sites, more than a 3D run may have: width × height × depth must be at most 2^30 = {} sites (4 GiB of ids)",
                f.width,
                f.height,
                f.depth,
                bounds::MAX_SITES_3D
            ),
        );
    }
    for (key, order) in [
        ("model.neighbor_order", m.neighbor_order),
        ("model.copy_order", m.copy_order),
    ] {
        if order > MAX_ORDER_3D {
            return refuse(
                file,
                key,
                format!("in a 3D run must be in 1..=7 (cubic shells of 6, 18, 26, 32, 56, 80, 92 neighbours), got {order}"),
            );
        }
    }
    let pad = c.pad_3d();
    for (key, side) in [
        ("foam.width", f.width),
        ("foam.height", f.height),
        ("foam.depth", f.depth),
    ] {
        if side <= 2 * pad {
            return refuse(
                file,
                key,
                format!("{side} sites is too small for neighbour order {} / copy order {} in 3D: each side must exceed {}", m.neighbor_order, m.copy_order, 2 * pad),
            );
        }
    }
    match &f.init {
        InitSource::Generated(Arrangement::Hexagonal) => {
            return refuse(
                file,
                "foam.init",
                "\"hexagonal\" is a 2D start; a 3D run starts from \"voronoi\", \"bcc\", \"cubic\" or { from_npy = \"labels.npy\" } (a (D, H, W) array)",
            )
        }
        InitSource::FromPng { .. } => {
            return refuse(
                file,
                "foam.init",
                "a picture is a 2D foam; a 3D run starts from \"voronoi\", \"bcc\", \"cubic\" or { from_npy = \"labels.npy\" } (a (D, H, W) array)",
            )
        }
        _ => {}
    }
    if c.engine.sampler == crate::engine::Sampler::Stripes {
        return refuse(
            file,
            "engine.sampler",
            "\"stripes\" is not built for 3D runs; use \"naive\", \"skip\" or \"auto\" (naive in 3D)",
        );
    }
    if f.liquid_fraction != 0.0 {
        return refuse(
            file,
            "foam.liquid_fraction",
            "wet foams are not built in 3D; remove it (dry foams only)",
        );
    }
    if !c.obstacles.is_empty() {
        return refuse(
            file,
            "obstacles",
            "obstacles are not built in 3D; remove the [[obstacles]] tables",
        );
    }
    if c.flow.is_some() {
        return refuse(
            file,
            "flow",
            "flow measurements are not built in 3D; remove the [flow] table",
        );
    }
    if c.types.from_npy.is_some() {
        return refuse(
            file,
            "types.from_npy",
            "a per-site array of types is not read in 3D; type a 3D start with types.start or types.fractions",
        );
    }
    super::starts::validate_typing(c, file)?;

    int_in(
        file,
        "foam.bubble_area",
        f.bubble_area as u64,
        bounds::BUBBLE_AREA,
    )?;
    let most = f.sites_3d() / 4;
    if f.bubbles > most {
        return refuse(
            file,
            "foam.bubbles",
            format!(
                "{} bubbles cannot fit a {}×{}×{} lattice: at most {most} (4 sites a bubble)",
                f.bubbles, f.width, f.height, f.depth
            ),
        );
    }
    let voronoi = f.init == InitSource::Generated(Arrangement::Voronoi);
    for (key, set) in [
        ("foam.bubbles", f.bubbles > 0),
        ("foam.dispersity", f.dispersity != 0.0),
    ] {
        if set && !voronoi {
            return refuse(file, key, "applies to a Voronoi start only (init = \"voronoi\"); a packing's cells are sized by bubble_area, a file's foam is the file's");
        }
    }
    super::validate::check_seeding_and_healing(file, f)?;

    let cav = &c.cavity;
    real_in(
        file,
        "cavity.area_ratio",
        cav.area_ratio,
        bounds::AREA_RATIO,
    )?;
    real_in(file, "cavity.aspect", cav.aspect, bounds::ASPECT)?;
    real_in(file, "cavity.angle_deg", cav.angle_deg, bounds::ORIENTATION)?;
    let generated = matches!(f.init, InitSource::Generated(_));
    let seeds = f.cells_3d();
    if generated && cav.area_ratio > 0.0 {
        if cav.area_ratio > 0.5 * seeds as f64 {
            return refuse(
                file,
                "cavity.area_ratio",
                format!("the cavity must leave at least half the foam to bubbles: at most {} for {seeds} bubbles, got {}", 0.5 * seeds as f64, cav.area_ratio),
            );
        }
        let box_shape = cav.shape == crate::geometry::CavityShape::Rectangle;
        let (a, b) = spheroid_axes(
            cav.area_ratio * f64::from(f.bubble_area),
            cav.aspect,
            box_shape,
        );
        fits(c, file, "cavity.area_ratio", "cavity", a, b)?;
    }
    if let Some(agg) = &c.aggregate {
        int_in(
            file,
            "aggregate.cells",
            agg.cells as u64,
            bounds::AGGREGATE_CELLS,
        )?;
        real_in(file, "aggregate.aspect", agg.aspect, bounds::ASPECT)?;
        real_in(
            file,
            "aggregate.angle_deg",
            agg.angle_deg,
            bounds::ORIENTATION,
        )?;
        if cav.area_ratio > 0.0 {
            return refuse(file, "aggregate", format!("an aggregate lies in the medium, which takes the cavity's place: set cavity.area_ratio = 0 with [aggregate] (it is {})", cav.area_ratio));
        }
        if !generated {
            return refuse(file, "aggregate", "is seeded with the foam's arrangement: foam.init must be \"voronoi\", \"bcc\" or \"cubic\", not a file's foam");
        }
        if agg.cells > seeds {
            return refuse(file, "aggregate.cells", format!("{} cells are more than the {seeds} seeds of the foam's arrangement; lower aggregate.cells or enlarge the lattice", agg.cells));
        }
        let (a, b) = spheroid_axes(
            agg.cells as f64 * f64::from(f.bubble_area),
            agg.aspect,
            false,
        );
        fits(c, file, "aggregate.cells", "aggregate", a, b)?;
    }
    Ok(())
}

/// A spheroid of semi-axes (a, b, b), its long axis in the xy plane, must leave 2 sites of
/// margin on every side (its long axis taken in any direction of the plane).
fn fits(c: &Config, file: &str, key: &str, what: &str, a: f64, b: f64) -> Result<()> {
    let f = &c.foam;
    let ok = 2.0 * a <= f.width.min(f.height) as f64 - 4.0 && 2.0 * b <= f.depth as f64 - 4.0;
    if ok {
        return Ok(());
    }
    refuse(
        file,
        key,
        format!(
            "a {what} of semi-axes {a:.1}, {b:.1}, {b:.1} sites does not fit the {}×{}×{} lattice (2 sites of margin each side); lower it or enlarge the lattice",
            f.width, f.height, f.depth
        ),
    )
}

//! Lattice geometry that the config's checks and the initial foam both compute: the depth of
//! the stencils' boundary layers, the lattice that fits hexagonal bubbles, the cavity's
//! outline and mask, the sites of obstacle shapes, and 3D Voronoi packings (`voronoi3`).

mod cavity;
mod obstacle;
pub mod voronoi3;

pub use cavity::{rasterise, CavityOutline, CavityShape};
pub use obstacle::{indices_inside, ObstacleOutline};
pub use voronoi3::{bcc_seeds, cubic_seeds, voronoi_labels};

use crate::lattice::Neighborhood;

/// Ghost/wall depth the stencils of `neighbor_order` (energy) and `copy_order` need.
pub fn stencil_pad(neighbor_order: usize, copy_order: usize) -> usize {
    let e = Neighborhood::new(neighbor_order).expect("validated neighbor_order");
    let c = Neighborhood::new(copy_order).expect("validated copy_order");
    e.reach().max(c.reach())
}

/// Lattice size for `nx × ny` hexagonal bubbles of `area` sites.
pub fn hexagonal_dimensions(nx: usize, ny: usize, area: f64) -> (usize, usize) {
    let a = (2.0 * area / 3f64.sqrt()).sqrt();
    let w = (nx as f64 * a).round().max(1.0) as usize;
    let h = (ny as f64 * a * 3f64.sqrt() / 2.0).round().max(1.0) as usize;
    (w, h)
}

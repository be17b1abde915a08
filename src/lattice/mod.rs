//! The square lattice: id storage with boundary layers, and neighbour stencils.

mod grid;
mod neighborhood;

pub use grid::{BoundaryY, Grid};
pub use neighborhood::{Neighborhood, MAX_ORDER};

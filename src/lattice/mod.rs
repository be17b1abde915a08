//! The square and cubic lattices: id storage with boundary layers, and neighbour stencils.

mod box3;
mod fastdiv;
mod grid;
mod grid3;
pub mod huge;
mod neighborhood;
mod stencil3;

pub use box3::{Box3, Labels3, FACE_OFFSETS};
pub use fastdiv::FastDiv;
pub use grid::{BoundaryY, Geometry, Grid, SiteRead, STORAGE_SLACK};
pub use grid3::{Geometry3, Grid3};
pub use neighborhood::{Neighborhood, MAX_ORDER};
pub use stencil3::{Neighborhood3, MAX_ORDER_3D};

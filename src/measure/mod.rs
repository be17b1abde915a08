//! Measurements: pure functions of the lattice and cell table.

pub mod cavity;
pub mod cells;
pub mod connectivity;
pub mod fields;
pub mod obstacle_force;
pub mod shape;
pub mod solid;
pub mod solid_growth;
pub mod stress;
pub mod t1;
pub mod texture;
pub mod topology;
pub mod types;
pub mod wet;

pub use cavity::{cell_shape, shape_where};
pub use cells::{cell_stats, foam_health, CellStats, FoamHealth};
pub use shape::{shape_of_sites, MomentAccumulator, Shape};
pub use stress::{wall_stress, WallStress};
pub use t1::{changed_pairs, contact_pairs};

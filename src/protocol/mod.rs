//! What a run does over time, as data. A protocol is a program of steps — slide, hold, steady
//! or oscillatory shear, measure, snapshot — with repeat blocks (`program`); the stages a
//! config writes (`stage`) and the kinds it names (`presets`: the study's shear cycles,
//! coarsening, or stages as written) become one; `table` is the config's `[protocol]` table
//! that names them. The experiment (`crate::experiment`) is a driver over the program.

pub mod presets;
pub mod program;
pub mod stage;
pub mod table;

pub use crate::shear::increment_strain as increment;
pub use presets::{measurement_times, program};
pub use program::{Drive, Label, Node, Phase, Program, Step};
pub use stage::{parse_stages, render_stages, SlideTarget, Stage};
pub use table::{ProtocolConfig, ProtocolKind, Spacing};

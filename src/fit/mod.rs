//! Least-squares fits: straight lines with standard errors, exponential relaxation as a line in
//! log(e) over a chosen window, and the mean squared displacement of a track.

mod line;
pub mod msd;
pub mod window;

pub use line::{linear_fit, relaxation_fit, squared_displacement, LinearFit, RelaxationFit};
pub use msd::{msd_fit, MsdFit};
pub use window::{choose_window, EndRule, Window, WindowRules};

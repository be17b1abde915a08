//! Least-squares fits: straight lines with standard errors, exponential relaxation as a line in
//! log(e) over a chosen window, the mean squared displacement of a track, and a sample's mean
//! with its standard error.

mod line;
mod mean;
pub mod msd;
pub mod window;

pub use line::{linear_fit, relaxation_fit, squared_displacement, LinearFit, RelaxationFit};
pub use mean::{mean_se, MeanSe};
pub use msd::{msd_fit, MsdFit};
pub use window::{choose_window, EndRule, Window, WindowRules};

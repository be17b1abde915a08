//! Mean squared displacement (R(t) − R(0))² of a track and the slope of a line fitted to it.

use serde::{Deserialize, Serialize};

use super::{linear_fit, squared_displacement};

/// MSD = a + b·t. In 2-D, free diffusion gives b = 4·D.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MsdFit {
    pub n: usize,
    pub slope: f64,
    pub slope_stderr: f64,
    pub intercept: f64,
    pub r2: f64,
    /// slope / 4 and its error.
    pub diffusion: f64,
    pub diffusion_stderr: f64,
    /// Largest (R − R₀)² reached along the track.
    pub max_squared_displacement: f64,
}

/// Fits the squared displacement of `track` (positions at times `t`) against time.
pub fn msd_fit(t: &[f64], track: &[(f64, f64)]) -> Option<MsdFit> {
    let sd = squared_displacement(track);
    let f = linear_fit(t, &sd)?;
    Some(MsdFit {
        n: f.n,
        slope: f.slope,
        slope_stderr: f.slope_stderr,
        intercept: f.intercept,
        r2: f.r2,
        diffusion: f.slope / 4.0,
        diffusion_stderr: f.slope_stderr / 4.0,
        max_squared_displacement: sd.iter().copied().fold(0.0, f64::max),
    })
}

//! Straight lines with standard errors, and exponential relaxation as a line in log(e).

/// y = intercept + slope·x fitted by ordinary least squares.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LinearFit {
    pub n: usize,
    pub slope: f64,
    pub intercept: f64,
    /// Standard errors from the residual variance (n − 2 degrees of freedom).
    pub slope_stderr: f64,
    pub intercept_stderr: f64,
    /// Coefficient of determination.
    pub r2: f64,
}

/// Fits a line; `None` with fewer than 3 points or no spread in x.
pub fn linear_fit(x: &[f64], y: &[f64]) -> Option<LinearFit> {
    let n = x.len().min(y.len());
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let mx = x[..n].iter().sum::<f64>() / nf;
    let my = y[..n].iter().sum::<f64>() / nf;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (dx, dy) = (x[i] - mx, y[i] - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    if sxx <= 0.0 || !sxx.is_finite() {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ss_res: f64 = (0..n)
        .map(|i| (y[i] - intercept - slope * x[i]).powi(2))
        .sum();
    let s2 = ss_res / (nf - 2.0);
    Some(LinearFit {
        n,
        slope,
        intercept,
        slope_stderr: (s2 / sxx).sqrt(),
        intercept_stderr: (s2 * (1.0 / nf + mx * mx / sxx)).sqrt(),
        r2: if syy > 0.0 { 1.0 - ss_res / syy } else { 1.0 },
    })
}

/// e(t) ≈ e₀·exp(−t/τ), fitted as a line in log(e).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RelaxationFit {
    pub tau: f64,
    pub tau_stderr: f64,
    pub e0: f64,
    pub r2: f64,
    pub n: usize,
}

/// Fits the relaxation time of positive `e` against `t`; non-positive or non-finite values
/// are skipped. `None` if fewer than 3 usable points or e does not decay.
pub fn relaxation_fit(t: &[f64], e: &[f64]) -> Option<RelaxationFit> {
    let (xs, ys): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(e)
        .filter(|(ti, ei)| ti.is_finite() && ei.is_finite() && **ei > 0.0)
        .map(|(&ti, &ei)| (ti, ei.ln()))
        .unzip();
    let fit = linear_fit(&xs, &ys)?;
    if fit.slope >= 0.0 {
        return None;
    }
    Some(RelaxationFit {
        tau: -1.0 / fit.slope,
        tau_stderr: fit.slope_stderr / (fit.slope * fit.slope),
        e0: fit.intercept.exp(),
        r2: fit.r2,
        n: fit.n,
    })
}

/// (R(t) − R(0))² for a track of positions.
pub fn squared_displacement(track: &[(f64, f64)]) -> Vec<f64> {
    let Some(&(x0, y0)) = track.first() else {
        return Vec::new();
    };
    track
        .iter()
        .map(|&(x, y)| (x - x0).powi(2) + (y - y0).powi(2))
        .collect()
}

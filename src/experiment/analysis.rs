//! The fits of a run, from its rows: the relaxation time of the cavity's eccentricity (on
//! half-cycle and on integer-cycle points), the drift of its centre of mass, and the
//! rearrangement count. What `summary.json` holds beside the raw numbers.

use serde::{Deserialize, Serialize};

use super::Row;
use crate::config::{Config, FitPoints, ProtocolKind};
use crate::fit::{choose_window, linear_fit, msd_fit, EndRule, MsdFit, WindowRules};

/// e(t) ≈ e₀·exp(−t/τ) fitted on one set of points over the window of `fit::window`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TauFit {
    /// "half_cycle" or "integer_cycle".
    pub points: String,
    /// τ in MCS; `None` when e does not decay over the window (or too few points).
    pub tau_mcs: Option<f64>,
    pub tau_stderr_mcs: Option<f64>,
    pub tau_cycles: Option<f64>,
    pub tau_stderr_cycles: Option<f64>,
    /// The fitted decay rate −d ln e / dt (1/τ) and its error, in 1/MCS: finite even when
    /// e does not decay, so it averages over replicates without blowing up.
    pub rate_per_mcs: Option<f64>,
    pub rate_stderr_per_mcs: Option<f64>,
    pub e0: Option<f64>,
    pub r2: Option<f64>,
    pub n: usize,
    pub window_start_mcs: Option<u64>,
    pub window_end_mcs: Option<u64>,
    pub ended_by: Option<EndRule>,
}

/// All the fits of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Analysis {
    /// The default fit (`analysis.fit_points`), repeated at top level.
    pub tau_mcs: Option<f64>,
    pub tau_cycles: Option<f64>,
    pub tau_stderr_mcs: Option<f64>,
    pub r2: Option<f64>,
    pub relaxation_half_cycle: TauFit,
    pub relaxation_integer_cycle: TauFit,
    /// ln e just after the transient minus ln e at the end (medians over
    /// `fit_smooth_cycles`): how much the cavity rounded, fit or no fit.
    pub log_e_drop: Option<f64>,
    /// (R_CM − R₀)² against MCS on half-cycle points, fitted with a line.
    pub msd: Option<MsdFit>,
    /// Sum of the `t1` column, and its mean per sub-step.
    pub t1_total: u64,
    pub t1_per_substep: f64,
    /// Mean bubble area in the last row (bubbles stay near their target area).
    pub mean_bubble_area_final: f64,
}

/// Shear cycles: the rows taken at the end of a sub-step (not the extra `measure_every`
/// rows). Other protocols have no sub-steps of fixed length: their rows at zero strain.
fn substep_rows<'a>(config: &Config, rows: &'a [Row]) -> Vec<&'a Row> {
    if config.protocol.kind != ProtocolKind::Cycles {
        return rows.iter().filter(|r| r.strain == 0.0).collect();
    }
    let per = config.protocol.hot_mcs + config.protocol.cold_mcs;
    rows.iter().filter(|r| r.mcs == r.substep * per).collect()
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// The relaxation fit of `rows` on sub-steps that are multiples of `every` (2: half cycles,
/// 4: whole cycles).
pub fn tau_fit(config: &Config, rows: &[Row], every: u64) -> TauFit {
    let mcs_per_cycle = config.mcs_per_cycle() as f64;
    let a = &config.analysis;
    let points: Vec<&Row> = substep_rows(config, rows)
        .into_iter()
        .filter(|r| r.substep % every == 0 && r.eccentricity.is_finite() && r.eccentricity > 0.0)
        .collect();
    let t: Vec<f64> = points.iter().map(|r| r.mcs as f64).collect();
    let e: Vec<f64> = points.iter().map(|r| r.eccentricity).collect();
    // The relaxation fit is the study's, on its half or whole cycles: other protocols have
    // neither (their rows are in the timeseries to fit as they need).
    let cycles = config.protocol.kind == ProtocolKind::Cycles;
    let rules = WindowRules {
        skip: a.fit_skip_cycles * mcs_per_cycle,
        noise_floor: a.fit_noise_floor,
        saturation_margin: a.fit_saturation_margin,
        smooth: a.fit_smooth_cycles * mcs_per_cycle,
        min_points: 6,
    };
    let name = if every == 4 {
        "integer_cycle"
    } else {
        "half_cycle"
    };
    let mut out = TauFit {
        points: name.into(),
        tau_mcs: None,
        tau_stderr_mcs: None,
        tau_cycles: None,
        tau_stderr_cycles: None,
        rate_per_mcs: None,
        rate_stderr_per_mcs: None,
        e0: None,
        r2: None,
        n: 0,
        window_start_mcs: None,
        window_end_mcs: None,
        ended_by: None,
    };
    let Some(w) = choose_window(&t, &e, &rules).filter(|_| cycles) else {
        return out;
    };
    let (tw, lw): (Vec<f64>, Vec<f64>) = (w.start..w.end).map(|i| (t[i], e[i].ln())).unzip();
    out.window_start_mcs = Some(t[w.start] as u64);
    out.window_end_mcs = Some(t[w.end - 1] as u64);
    out.ended_by = Some(w.ended_by);
    out.n = tw.len();
    let Some(f) = linear_fit(&tw, &lw) else {
        return out;
    };
    out.rate_per_mcs = Some(-f.slope);
    out.rate_stderr_per_mcs = Some(f.slope_stderr);
    out.e0 = Some(f.intercept.exp());
    out.r2 = Some(f.r2);
    if f.slope < 0.0 {
        let tau = -1.0 / f.slope;
        let se = f.slope_stderr / (f.slope * f.slope);
        out.tau_mcs = Some(tau);
        out.tau_stderr_mcs = Some(se);
        out.tau_cycles = Some(tau / mcs_per_cycle);
        out.tau_stderr_cycles = Some(se / mcs_per_cycle);
    }
    out
}

/// Every fit of a run from its rows.
pub fn analyse(config: &Config, rows: &[Row]) -> Analysis {
    let half = tau_fit(config, rows, 2);
    let integer = tau_fit(config, rows, 4);
    let default = match config.analysis.fit_points {
        FitPoints::HalfCycle => &half,
        FitPoints::IntegerCycle => &integer,
    };
    let mcs_per_cycle = config.mcs_per_cycle() as f64;
    let cycles = config.protocol.kind == ProtocolKind::Cycles;
    let at_zero: Vec<&Row> = substep_rows(config, rows)
        .into_iter()
        .filter(|r| !cycles || r.substep % 2 == 0)
        .collect();
    let skip = config.analysis.fit_skip_cycles * mcs_per_cycle;
    let smooth = config.analysis.fit_smooth_cycles.max(0.5) * mcs_per_cycle;
    let end = at_zero.last().map_or(0.0, |r| r.mcs as f64);
    let e_in = |lo: f64, hi: f64| {
        median(
            at_zero
                .iter()
                .filter(|r| (lo..=hi).contains(&(r.mcs as f64)) && r.eccentricity > 0.0)
                .map(|r| r.eccentricity)
                .collect(),
        )
    };
    let log_e_drop = match (e_in(skip, skip + smooth), e_in(end - smooth, end)) {
        (Some(a), Some(b)) if cycles && end - smooth > skip => Some(a.ln() - b.ln()),
        _ => None,
    };
    let track: Vec<(f64, f64)> = at_zero
        .iter()
        .filter(|r| r.cavity_x.is_finite() && r.cavity_y.is_finite())
        .map(|r| (r.cavity_x, r.cavity_y))
        .collect();
    let t: Vec<f64> = at_zero
        .iter()
        .filter(|r| r.cavity_x.is_finite() && r.cavity_y.is_finite())
        .map(|r| r.mcs as f64)
        .collect();
    let substeps = rows.last().map_or(0, |r| r.substep);
    let t1_total: u64 = rows.iter().map(|r| r.t1).sum();
    Analysis {
        tau_mcs: default.tau_mcs,
        tau_cycles: default.tau_cycles,
        tau_stderr_mcs: default.tau_stderr_mcs,
        r2: default.r2,
        relaxation_half_cycle: half,
        relaxation_integer_cycle: integer,
        log_e_drop,
        msd: msd_fit(&t, &track),
        t1_total,
        t1_per_substep: if substeps > 0 {
            t1_total as f64 / substeps as f64
        } else {
            0.0
        },
        mean_bubble_area_final: rows.last().map_or(0.0, |r| r.mean_bubble_area),
    }
}

//! The mechanics and diffusion figures of one run:
//!
//! - `rheology` (a run that was sheared): the shear stress along the strain σ = −σxy against
//!   the strain, with the summary's elastic line and plateau; the T1 events beside it; the
//!   statistical elastic strain −U_xy and the normal stress difference σxx − σyy against the
//!   strain; the strain against MCS (unless the timeseries has it: a stage protocol);
//! - `diffusion` (a run with `msd.csv`): the bubbles' mean squared non-affine displacement
//!   against MCS on log–log axes, with the summary's fitted line a + 4·D·t.

use super::chart::{chart, series, Figure, Style};
use crate::experiment::diffusion::MsdPoint;
use crate::experiment::{Row, Summary};

/// Whether the run was sheared at all (a figure of stress against a constant strain says
/// nothing).
pub fn sheared(rows: &[Row]) -> bool {
    rows.iter().any(|r| r.strain != 0.0) && rows.iter().any(|r| r.stress_xy.is_finite())
}

/// The rheology figure; `strain_panel`: with the strain against MCS as its last panel.
pub fn rheology_figure(rows: &[Row], summary: Option<&Summary>, strain_panel: bool) -> Figure {
    let along = |f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64, f64)> {
        rows.iter()
            .filter(|r| r.stress_xy.is_finite())
            .map(|r| (r.strain, f(r), f64::NAN))
            .collect()
    };
    let mut stress = vec![series(
        "measured",
        along(&|r| -r.stress_xy),
        Style::LineMarkers,
        0,
    )];
    if let Some(rh) = summary.and_then(|s| s.rheology.as_ref()) {
        // The fit is reckoned from where shear began: draw it from that row.
        let origin = rows
            .iter()
            .position(|r| r.phase == crate::protocol::Phase::Shear)
            .map(|i| &rows[i.saturating_sub(1)]);
        if let (Some(o), Some(g), Some(p), Some(y)) =
            (origin, rh.modulus, rh.plateau_stress, rh.yield_strain)
        {
            let dir = if rows.last().is_some_and(|l| l.strain < o.strain) {
                -1.0
            } else {
                1.0
            };
            let at = |gamma: f64, sigma: f64| {
                (o.strain + dir * gamma, dir * sigma - o.stress_xy, f64::NAN)
            };
            stress.push(series(
                &format!("elastic G = {g:.3}"),
                vec![at(0.0, 0.0), at(y, g * y)],
                Style::Line,
                1,
            ));
            stress.push(series(
                &format!("plateau, yield γ = {y:.2}"),
                vec![at(y, p), at(rh.strain_sheared, p)],
                Style::Line,
                2,
            ));
        }
    }
    let t1: Vec<(f64, f64, f64)> = rows
        .windows(2)
        .map(|w| {
            let dt = (w[1].mcs - w[0].mcs).max(1) as f64;
            (w[1].strain, w[1].t1 as f64 / dt, f64::NAN)
        })
        .collect();
    let mut figure = Figure {
        panels: vec![
            chart(
                "Shear stress against strain",
                "strain γ",
                "σ = −σxy (line tension / site)",
                stress,
            ),
            chart(
                "T1 rate",
                "strain γ",
                "bubble pairs / MCS",
                vec![series("", t1, Style::Markers, 5)],
            ),
            chart(
                "Elastic strain from the texture",
                "strain γ",
                "−U_xy",
                vec![series("", along(&|r| -r.elastic_xy), Style::LineMarkers, 3)],
            ),
            chart(
                "Normal stress difference",
                "strain γ",
                "σxx − σyy",
                vec![series(
                    "",
                    along(&|r| r.stress_xx - r.stress_yy),
                    Style::LineMarkers,
                    4,
                )],
            ),
        ],
        columns: 3,
        panel_size: (560, 400),
    };
    if strain_panel {
        figure.panels.push(chart(
            "Strain",
            "MCS",
            "γ",
            vec![series(
                "",
                rows.iter()
                    .map(|r| (r.mcs as f64, r.strain, f64::NAN))
                    .collect(),
                Style::Line,
                6,
            )],
        ));
    }
    figure
}

pub fn diffusion_figure(msd: &[MsdPoint], summary: Option<&Summary>) -> Figure {
    let points = |f: &dyn Fn(&MsdPoint) -> f64| -> Vec<(f64, f64, f64)> {
        msd.iter()
            .filter(|p| p.mcs > msd[0].mcs)
            .map(|p| ((p.mcs - msd[0].mcs) as f64, f(p), f64::NAN))
            .collect()
    };
    let mut s = vec![
        series("MSD", points(&|p| p.msd), Style::LineMarkers, 0),
        series("x", points(&|p| p.msd_x), Style::Line, 1),
        series("y", points(&|p| p.msd_y), Style::Line, 2),
    ];
    if let Some(d) = summary.and_then(|s| s.bubble_diffusion.as_ref()) {
        if let (Some(dc), Some(se), Some(a)) = (d.diffusion, d.diffusion_stderr, d.intercept) {
            // The fitted line a + 4·D·t, in the time of the plot (from the first point), where
            // it is positive.
            let t0 = msd[0].mcs as f64;
            let line: Vec<(f64, f64, f64)> = msd
                .iter()
                .map(|p| p.mcs as f64)
                .filter(|&t| t > t0 && a + 4.0 * dc * t > 0.0)
                .map(|t| (t - t0, a + 4.0 * dc * t, f64::NAN))
                .collect();
            let slope = d
                .exponent
                .map_or(String::new(), |e| format!(", late slope {e:.2}"));
            s.push(series(
                &format!("fit a + 4Dt, D = {dc:.2e} ± {se:.1e}{slope}"),
                line,
                Style::Line,
                3,
            ));
        }
    }
    let title = format!(
        "Bubble MSD, non-affine ({} bubbles)",
        msd.first().map_or(0, |p| p.bubbles)
    );
    let mut c = chart(&title, "MCS since the first measurement", "sites²", s);
    // An MSD is read by its slope on log–log axes (ballistic 2, diffusive 1), however the
    // measurements are spaced.
    (c.log_x, c.log_y, c.pinned_axes) = (true, true, true);
    Figure {
        panels: vec![c],
        columns: 1,
        panel_size: (640, 460),
    }
}

//! The `foam` figure: the foam's statistics over the snapshots — N(t) and Ā(t) with their
//! growth exponents, μ₂(t), p(n) at three times, von Neumann's law between the last two
//! snapshots, Lewis's and the Aboav–Weaire law at the last.

use super::chart::{chart, series, Chart, Figure, Series, Style};
use crate::config::Config;
use crate::error::Result;
use crate::experiment::foam::{
    area_of, bulk_bubbles, no_growth_law, topology_of, FoamRow, VON_NEUMANN_MIN_AREA,
};
use crate::io::npy::Labels;
use crate::measure::topology::{aboav_weaire, late_growth, lewis, von_neumann};

/// [`late_growth`] as a line to draw, labelled with its exponent.
fn growth(points: &[(f64, f64)], what: &str, color: usize) -> Option<Series> {
    let g = late_growth(points)?;
    let at = |t: f64| (t, g.prefactor * t.powf(g.alpha), f64::NAN);
    Some(series(
        &format!(
            "{what} ∝ tᵅ, α = {:.3} ± {:.3} (t ≥ {:.0})",
            g.alpha, g.alpha_stderr, g.from
        ),
        vec![at(g.from), at(g.to)],
        Style::Line,
        color,
    ))
}

pub fn foam_figure(
    config: &Config,
    snapshots: &[(u64, Labels)],
    foam: &[FoamRow],
    cell_types: Option<&[u8]>,
) -> Result<Figure> {
    let t = |r: &FoamRow| r.mcs as f64;
    // Held areas: no growth law is drawn, and the von Neumann panel says why.
    let held = no_growth_law(config);
    let n_points: Vec<(f64, f64)> = foam.iter().map(|r| (t(r), r.bubbles as f64)).collect();
    let a_points: Vec<(f64, f64)> = foam
        .iter()
        .filter_map(|r| Some((t(r), r.mean_area?)))
        .collect();
    let with_nan = |p: &[(f64, f64)]| p.iter().map(|&(x, y)| (x, y, f64::NAN)).collect();
    let mut n_series = vec![series(
        "bubbles",
        with_nan(&n_points),
        Style::LineMarkers,
        0,
    )];
    if held.is_none() {
        n_series.extend(growth(&n_points, "N", 1));
    }
    let mut a_series = vec![series("Ā", with_nan(&a_points), Style::LineMarkers, 2)];
    if held.is_none() {
        a_series.extend(growth(&a_points, "Ā", 1));
    }
    // The axes are the data's (`Chart::with_axes_from_data`, applied to every panel of the
    // catalogue): log–log for N(t) and Ā(t) at geometric times.
    let n_chart = chart("Bubbles N(t)", "MCS", "N", n_series);
    let a_chart = chart("Mean area Ā(t)", "MCS", "sites", a_series);
    let mu2 = chart(
        "Second moment of p(n)",
        "MCS",
        "μ₂",
        vec![series(
            "bulk bubbles",
            foam.iter()
                .filter_map(|r| Some((t(r), r.mu2?, f64::NAN)))
                .collect(),
            Style::LineMarkers,
            3,
        )],
    );

    let picks = three(snapshots.len());
    let mut pn = Vec::new();
    for (k, &i) in picks.iter().enumerate() {
        let r = &foam[i];
        let points = [
            (3, r.p3),
            (4, r.p4),
            (5, r.p5),
            (6, r.p6),
            (7, r.p7),
            (8, r.p8),
            (9, r.p9),
        ]
        .iter()
        .map(|&(n, p)| (n as f64, p, f64::NAN))
        .collect();
        pn.push(series(
            &format!("MCS {}", r.mcs),
            points,
            Style::LineMarkers,
            [0, 4, 5][k],
        ));
    }

    let last = snapshots.len() - 1;
    let (_, _, t1) = topology_of(config, &snapshots[last].1, cell_types)?;
    let (_, _, t0) = topology_of(config, &snapshots[last - 1].1, cell_types)?;
    let dt = (snapshots[last].0 - snapshots[last - 1].0) as f64;
    let before = bulk_bubbles(&t0);
    let after = |id: u32| area_of(&t1, id);
    let scatter: Vec<(f64, f64, f64)> = before
        .iter()
        .filter(|&&(id, a0, _)| {
            let a1 = after(id);
            a1 > 0.0 && a0 >= VON_NEUMANN_MIN_AREA && a1 >= VON_NEUMANN_MIN_AREA
        })
        .map(|&(id, a0, n)| (f64::from(n), (after(id) - a0) / dt, f64::NAN))
        .collect();
    let mut vn = vec![series(
        held.as_deref().unwrap_or("bubbles"),
        scatter,
        Style::Markers,
        6,
    )];
    let fit = held
        .is_none()
        .then(|| von_neumann(&before, &after, dt, VON_NEUMANN_MIN_AREA))
        .flatten();
    if let Some(v) = fit {
        let at = |n: f64| (n, v.k * (n - v.n0), f64::NAN);
        vn.push(series(
            &format!(
                "k = {:.3} ± {:.3}, n₀ = {:.2} ± {:.2}",
                v.k, v.k_stderr, v.n0, v.n0_stderr
            ),
            vec![at(3.0), at(10.0)],
            Style::Line,
            1,
        ));
    }

    let bulk = t1.bulk();
    let areas: Vec<(f64, u32)> = bulk
        .iter()
        .map(|&i| (t1.area[i as usize] as f64, t1.sides(i)))
        .collect();
    let lewis_points = lewis(&areas)
        .into_iter()
        .map(|(n, a, _)| (f64::from(n), a, f64::NAN))
        .collect();
    let (aw_points, aw_fit) = aboav_weaire(&t1);
    let mut aw = vec![series(
        "n·m(n)",
        aw_points
            .iter()
            .map(|&(n, nm, _)| (f64::from(n), nm, f64::NAN))
            .collect(),
        Style::Markers,
        7,
    )];
    if let Some(f) = aw_fit {
        let at = |n: f64| (n, f.slope * n + f.intercept, f64::NAN);
        aw.push(series(
            &format!("{:.2} n + {:.2}", f.slope, f.intercept),
            vec![at(3.0), at(10.0)],
            Style::Line,
            1,
        ));
    }
    let at_last = format!("MCS {}", snapshots[last].0);
    Ok(Figure {
        panels: vec![
            n_chart,
            a_chart,
            mu2,
            Chart {
                pinned_axes: true,
                ..chart("Side distribution", "sides n", "p(n)", pn)
            },
            chart(
                &format!(
                    "von Neumann, MCS {}–{}",
                    snapshots[last - 1].0,
                    snapshots[last].0
                ),
                "sides n",
                "dA/dt (sites/MCS)",
                vn,
            ),
            chart(
                &format!("Lewis, {at_last}"),
                "sides n",
                "Āₙ / Ā",
                vec![series("bulk bubbles", lewis_points, Style::LineMarkers, 8)],
            ),
            chart(&format!("Aboav–Weaire, {at_last}"), "sides n", "n·m(n)", aw),
        ],
        columns: 4,
        panel_size: (520, 400),
    })
}

/// The first, middle and last of `n` indices (fewer when n < 3).
pub fn three(n: usize) -> Vec<usize> {
    let mut v = vec![0, n / 2, n.saturating_sub(1)];
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn late_growth_recovers_an_exact_power_law_over_the_late_decades() {
        // Early points off the law (a transient) are outside the late window.
        let mut points = vec![(0.0, 500.0), (1.0, 7.0), (3.0, 9.0)];
        points.extend((1..=12).map(|k| {
            let t = 10f64.powf(f64::from(k) / 3.0);
            (t, 40.0 * t.powf(0.5))
        }));
        let g = late_growth(&points).unwrap();
        assert!((g.alpha - 0.5).abs() < 1e-12, "{g:?}");
        assert!(g.alpha_stderr < 1e-9);
        assert!((g.prefactor - 40.0).abs() < 1e-9);
        assert!((g.from - 100.0).abs() < 1e-9, "{g:?}");
        assert_eq!(late_growth(&points[..3]), None, "too few points");
    }
}

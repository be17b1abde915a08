//! Figures 2–8 of the study and the controls, rearrangement and calibration figures, each as
//! SVG + PNG with its data as CSV beside it.

use std::path::{Path, PathBuf};

use super::data::{log_e, mean_series, msd, stat, t1_per_cycle, Group};
use super::plan::{Point, Scale};
use crate::config::CavityShape;
use crate::error::Result;
use crate::io::{csv_number, csv_records, write_atomic};
use crate::plot::{Chart, Figure, Series, Style};

/// Figures this module draws, by number (1 is the foam cycle, drawn elsewhere).
pub const NUMBERS: [u32; 10] = [2, 3, 4, 5, 6, 7, 8, 9, 10, 11];

/// File stem of figure `n`.
pub fn stem(n: u32) -> &'static str {
    match n {
        1 => "fig1_shear_cycle",
        2 => "fig2_relaxation_vs_angle",
        3 => "fig3_tau_vs_angle",
        4 => "fig4_relaxation_vs_size",
        5 => "fig5_tau_vs_size",
        6 => "fig6_com_tracks",
        7 => "fig7_msd_vs_size",
        8 => "fig8_msd_vs_angle",
        9 => "fig9_controls",
        10 => "fig10_t1",
        _ => "fig11_calibration",
    }
}

/// Whether figure `n` uses the runs of `p` (`t` the default temperature).
pub fn needs(n: u32, p: &Point, s: &Scale, t: f64) -> bool {
    if p.hold_cavity {
        // The held-cavity variant serves the report's claims 5a and 5b only.
        return false;
    }
    let big = p.ratio == s.largest_ratio();
    let ell = p.shape == CavityShape::Ellipse;
    let sheared = s.angles.contains(&p.angle) && p.temperature == t;
    match n {
        2 => big && !p.large_bubbles && sheared,
        3 => big && ell && sheared,
        4..=7 => ell && !p.large_bubbles && p.angle == s.smallest_angle() && p.temperature == t,
        8 => big && ell && !p.large_bubbles && sheared,
        9 | 10 => {
            big && ell
                && !p.large_bubbles
                && (sheared || p.temperature == 0.0 || (p.angle == 0.0 && p.temperature == t))
        }
        11 => {
            big && ell
                && !p.large_bubbles
                && p.temperature > 0.0
                && (p.angle == 0.0 || p.angle == s.smallest_angle() || p.angle == s.largest_angle())
        }
        _ => false,
    }
}

fn find(groups: &[Group], f: impl Fn(&Point) -> bool) -> Option<&Group> {
    groups
        .iter()
        .find(|g| !g.point.hold_cavity && f(&g.point) && !g.runs.is_empty())
}

fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
    write_atomic(path, &csv_records(header, rows)?)
}

fn f(v: f64) -> String {
    csv_number(Some(v))
}

/// A time-series panel: one series per group, mean ± SE of `series` over its runs, and the
/// long-format CSV rows `label, x, mean, se, n`.
fn time_panel(
    title: &str,
    y_label: &str,
    items: &[(String, &Group, usize)],
    series: &dyn Fn(&super::data::RunData) -> Vec<(f64, f64)>,
    rows: &mut Vec<Vec<String>>,
) -> Chart {
    let mut out = Vec::new();
    for (label, g, color) in items {
        let pts = mean_series(&g.runs, series);
        for &(x, m, se) in &pts {
            rows.push(vec![
                title.to_string(),
                label.clone(),
                f(x),
                f(m),
                f(se),
                g.runs.len().to_string(),
            ]);
        }
        out.push(Series {
            label: label.clone(),
            points: pts,
            style: Style::LineMarkers,
            color: *color,
            filled: true,
        });
    }
    Chart {
        title: title.into(),
        x_label: "MCS".into(),
        y_label: y_label.into(),
        series: out,
        log_x: false,
        log_y: false,
        ..Default::default()
    }
}

const TIME_HEADER: [&str; 6] = ["panel", "series", "mcs", "mean", "se", "runs"];

fn angle_items<'a>(
    groups: &'a [Group],
    s: &Scale,
    t: f64,
    shape: CavityShape,
    large: bool,
) -> Vec<(String, &'a Group, usize)> {
    s.angles
        .iter()
        .enumerate()
        .filter_map(|(i, &a)| {
            find(groups, |p| {
                p.shape == shape
                    && p.ratio == s.largest_ratio()
                    && p.large_bubbles == large
                    && p.angle == a
                    && p.temperature == t
            })
            .map(|g| (format!("{a}°"), g, i))
        })
        .collect()
}

fn size_items<'a>(groups: &'a [Group], s: &Scale, t: f64) -> Vec<(String, &'a Group, usize)> {
    s.ratios
        .iter()
        .enumerate()
        .filter_map(|(i, &r)| {
            find(groups, |p| {
                p.shape == CavityShape::Ellipse
                    && p.ratio == r
                    && !p.large_bubbles
                    && p.angle == s.smallest_angle()
                    && p.temperature == t
            })
            .map(|g| (format!("ratio {r}"), g, i))
        })
        .collect()
}

/// τ (mean ± SE over replicates) of `tau` for each item, against `x`.
fn tau_series(
    label: &str,
    items: &[(f64, &Group)],
    tau: &dyn Fn(&crate::experiment::Summary) -> Option<f64>,
    color: usize,
    filled: bool,
    rows: &mut Vec<Vec<String>>,
) -> Series {
    let mut pts = Vec::new();
    for (x, g) in items {
        if let Some(st) = stat(g, tau) {
            let se = if st.n > 1 { st.stderr } else { 0.0 };
            rows.push(vec![
                label.to_string(),
                f(*x),
                f(st.mean),
                f(se),
                st.n.to_string(),
                g.runs.len().to_string(),
            ]);
            pts.push((*x, st.mean, se));
        }
    }
    Series {
        label: label.into(),
        points: pts,
        style: Style::LineMarkers,
        color,
        filled,
    }
}

const TAU_HEADER: [&str; 6] = [
    "series",
    "x",
    "tau_mean_mcs",
    "tau_se_mcs",
    "runs_with_tau",
    "runs",
];

/// Draws figure `n` into `dir`.
pub fn draw(n: u32, groups: &[Group], s: &Scale, t: f64, dir: &Path) -> Result<()> {
    let path = |ext: &str| dir.join(format!("{}.{ext}", stem(n)));
    let stem_path = dir.join(stem(n));
    let fig = match n {
        2 => fig2(groups, s, t, &path)?,
        3 => fig3(groups, s, t, &path)?,
        4 => time_figure(
            &format!("Fig. 4: cavity sizes, ellipse, {}°", s.smallest_angle()),
            "ln e",
            &size_items(groups, s, t),
            &log_e,
            &path,
        )?,
        5 => fig5(groups, s, t, &path)?,
        6 => fig6(groups, s, t, &path)?,
        7 => time_figure(
            &format!(
                "Fig. 7: (R_CM − R₀)², cavity sizes, {}°",
                s.smallest_angle()
            ),
            "(R_CM − R₀)² (sites²)",
            &size_items(groups, s, t),
            &msd,
            &path,
        )?,
        8 => time_figure(
            &format!("Fig. 8: (R_CM − R₀)², ratio {}", s.largest_ratio()),
            "(R_CM − R₀)² (sites²)",
            &angle_items(groups, s, t, CavityShape::Ellipse, false),
            &msd,
            &path,
        )?,
        9 | 10 => controls(n, groups, s, t, &path)?,
        _ => fig11(groups, s, t, &path)?,
    };
    fig.write(&stem_path)
}

/// Figures 4 (ln e, cavity sizes), 7 ((R_CM − R₀)², sizes) and 8 ((R_CM − R₀)², angles): one
/// time panel, its CSV at `path("csv")`.
fn time_figure(
    title: &str,
    y_label: &str,
    items: &[(String, &Group, usize)],
    series: &dyn Fn(&super::data::RunData) -> Vec<(f64, f64)>,
    path: &dyn Fn(&str) -> PathBuf,
) -> Result<Figure> {
    let mut rows = Vec::new();
    let c = time_panel(title, y_label, items, series, &mut rows);
    write_csv(&path("csv"), &TIME_HEADER, &rows)?;
    Ok(Figure::single(c))
}

/// Figure 2: ln e against MCS at three angles, elliptical and rectangular cavities.
fn fig2(groups: &[Group], s: &Scale, t: f64, path: &dyn Fn(&str) -> PathBuf) -> Result<Figure> {
    let mut rows = Vec::new();
    let panels = [CavityShape::Ellipse, CavityShape::Rectangle]
        .iter()
        .map(|&shape| {
            let name = if shape == CavityShape::Ellipse {
                "elliptical"
            } else {
                "rectangular"
            };
            time_panel(
                &format!("Fig. 2: {name} cavity, ratio {}", s.largest_ratio()),
                "ln e",
                &angle_items(groups, s, t, shape, false),
                &log_e,
                &mut rows,
            )
        })
        .collect();
    write_csv(&path("csv"), &TIME_HEADER, &rows)?;
    Ok(Figure {
        panels,
        columns: 2,
        panel_size: (640, 460),
    })
}

/// Figure 3: τ_c against the maximal angle, two bubble sizes.
fn fig3(groups: &[Group], s: &Scale, t: f64, path: &dyn Fn(&str) -> PathBuf) -> Result<Figure> {
    let mut rows = Vec::new();
    let tau_default = |x: &crate::experiment::Summary| x.analysis.tau_mcs;
    let mut series = Vec::new();
    for (large, filled, color) in [(false, false, 0), (true, true, 1)] {
        let items: Vec<(f64, &Group)> = s
            .angles
            .iter()
            .filter_map(|&a| {
                find(groups, |p| {
                    p.shape == CavityShape::Ellipse
                        && p.ratio == s.largest_ratio()
                        && p.large_bubbles == large
                        && p.angle == a
                        && p.temperature == t
                })
                .map(|g| (a, g))
            })
            .collect();
        let area = if large { s.area_large } else { s.area_small };
        series.push(tau_series(
            &format!("bubbles of {area} sites"),
            &items,
            &tau_default,
            color,
            filled,
            &mut rows,
        ));
    }
    write_csv(&path("csv"), &TAU_HEADER, &rows)?;
    Ok(Figure::single(Chart {
        title: "Fig. 3: relaxation time against maximal angle".into(),
        x_label: "maximal shear angle θ (degrees)".into(),
        y_label: "τ_c (MCS)".into(),
        series,
        log_x: false,
        log_y: false,
        ..Default::default()
    }))
}

/// Figure 5: τ_c against cavity size, half-cycle and integer-cycle fits.
fn fig5(groups: &[Group], s: &Scale, t: f64, path: &dyn Fn(&str) -> PathBuf) -> Result<Figure> {
    let mut rows = Vec::new();
    let items: Vec<(f64, &Group)> = size_items(groups, s, t)
        .into_iter()
        .map(|(_, g, _)| (g.point.ratio, g))
        .collect();
    let half = tau_series(
        "half-cycle points",
        &items,
        &|x| x.analysis.relaxation_half_cycle.tau_mcs,
        0,
        true,
        &mut rows,
    );
    let int = tau_series(
        "integer-cycle points",
        &items,
        &|x| x.analysis.relaxation_integer_cycle.tau_mcs,
        1,
        false,
        &mut rows,
    );
    write_csv(&path("csv"), &TAU_HEADER, &rows)?;
    Ok(Figure::single(Chart {
        title: format!(
            "Fig. 5: relaxation time against cavity size ({}°)",
            s.smallest_angle()
        ),
        x_label: "cavity area / bubble area".into(),
        y_label: "τ_c (MCS)".into(),
        series: vec![half, int],
        log_x: false,
        log_y: false,
        ..Default::default()
    }))
}

/// Figure 6: the cavity's centre-of-mass tracks (first replicate), four sizes.
fn fig6(groups: &[Group], s: &Scale, t: f64, path: &dyn Fn(&str) -> PathBuf) -> Result<Figure> {
    let mut rows = Vec::new();
    let mut series = Vec::new();
    for (label, g, color) in size_items(groups, s, t) {
        let r = &g.runs[0];
        let Some(&(_, _, x0, y0)) = r.half.first() else {
            continue;
        };
        let pts: Vec<(f64, f64, f64)> = r
            .half
            .iter()
            .map(|&(_, _, x, y)| (x - x0, y - y0, f64::NAN))
            .collect();
        for (i, &(mcs, _, x, y)) in r.half.iter().enumerate() {
            rows.push(vec![
                label.clone(),
                f(mcs),
                f(x - x0),
                f(y - y0),
                i.to_string(),
            ]);
        }
        series.push(Series {
            label,
            points: pts,
            style: Style::LineMarkers,
            color,
            filled: true,
        });
    }
    write_csv(
        &path("csv"),
        &["series", "mcs", "dx", "dy", "half_cycle"],
        &rows,
    )?;
    Ok(Figure::single(Chart {
        title: "Fig. 6: cavity centre-of-mass tracks (first replicate)".into(),
        x_label: "x − x₀ (sites)".into(),
        y_label: "y − y₀ (sites)".into(),
        series,
        log_x: false,
        log_y: false,
        ..Default::default()
    }))
}

/// Figures 9 (`n` = 9: ln e of the controls beside shear + temperature) and 10 (ln e
/// and T1 rearrangements per cycle).
fn controls(
    n: u32,
    groups: &[Group],
    s: &Scale,
    t: f64,
    path: &dyn Fn(&str) -> PathBuf,
) -> Result<Figure> {
    let mut rows = Vec::new();
    let mut items = Vec::new();
    let base = |p: &Point| {
        p.shape == CavityShape::Ellipse && p.ratio == s.largest_ratio() && !p.large_bubbles
    };
    if let Some(g) = find(groups, |p| base(p) && p.angle == 0.0 && p.temperature == t) {
        items.push((format!("thermal only, T = {t}"), g, 8));
    }
    if let Some(g) = find(groups, |p| {
        base(p) && p.angle == 0.0 && p.temperature == 0.0
    }) {
        items.push(("neither (T = 0, no shear)".to_string(), g, 9));
    }
    for (i, &a) in s.shear_only_angles.iter().enumerate() {
        if let Some(g) = find(groups, |p| base(p) && p.angle == a && p.temperature == 0.0) {
            items.push((format!("shear only {a}°, T = 0"), g, 3 + i));
        }
    }
    let controls = items.clone();
    for (i, &a) in s.angles.iter().enumerate() {
        if let Some(g) = find(groups, |p| base(p) && p.angle == a && p.temperature == t) {
            items.push((format!("{a}° and T = {t}"), g, i));
        }
    }
    Ok(if n == 9 {
        let c = time_panel(
            "Controls: ln e, ellipse ratio 35",
            "ln e",
            &items,
            &log_e,
            &mut rows,
        );
        write_csv(&path("csv"), &TIME_HEADER, &rows)?;
        Figure {
            panels: vec![c],
            columns: 1,
            panel_size: (900, 560),
        }
    } else {
        let sheared: Vec<_> = items[controls.len()..].to_vec();
        let mut with_control = sheared.clone();
        with_control.extend(controls.into_iter().take(1));
        let e = time_panel("ln e", "ln e", &with_control, &log_e, &mut rows);
        let r = time_panel(
            "T1: bubble pairs changing contact per cycle",
            "pairs per cycle",
            &with_control,
            &t1_per_cycle,
            &mut rows,
        );
        write_csv(&path("csv"), &TIME_HEADER, &rows)?;
        Figure {
            panels: vec![e, r],
            columns: 1,
            panel_size: (820, 400),
        }
    })
}

/// Figure 11: the calibration, rounding against temperature without shear and at two angles.
fn fig11(groups: &[Group], s: &Scale, t: f64, path: &dyn Fn(&str) -> PathBuf) -> Result<Figure> {
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut temps: Vec<f64> = s.calibration_temperatures.clone();
    temps.push(t);
    temps.sort_by(f64::total_cmp);
    for (i, &a) in [0.0, s.smallest_angle(), s.largest_angle()]
        .iter()
        .enumerate()
    {
        let items: Vec<(f64, &Group)> = temps
            .iter()
            .filter_map(|&temp| {
                find(groups, |p| {
                    p.shape == CavityShape::Ellipse
                        && p.ratio == s.largest_ratio()
                        && !p.large_bubbles
                        && p.angle == a
                        && p.temperature == temp
                })
                .map(|g| (temp, g))
            })
            .collect();
        let label = if a == 0.0 {
            "no shear (thermal only)".to_string()
        } else {
            format!("{a}°")
        };
        series.push(tau_series(
            &label,
            &items,
            &|x| x.analysis.log_e_drop,
            i,
            true,
            &mut rows,
        ));
    }
    write_csv(
        &path("csv"),
        &[
            "series",
            "temperature",
            "log_e_drop_mean",
            "log_e_drop_se",
            "runs_with_value",
            "runs",
        ],
        &rows,
    )?;
    Ok(Figure::single(Chart {
        title: "Calibration: rounding against temperature".into(),
        x_label: "temperature of the hot phase".into(),
        y_label: "ln e(after transient) − ln e(end)".into(),
        series,
        log_x: false,
        log_y: false,
        ..Default::default()
    }))
}

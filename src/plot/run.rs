//! `froth plot RUN_DIR`: the figures of one run directory, from its files alone (config,
//! timeseries, summary, snapshot lattices), each as SVG + PNG + CSV of the plotted numbers:
//!
//! - `timeseries`: ln e with the summary's fit, the cavity's track, its area, the energy, T1s
//!   and the shear angle against MCS (the cavity panels only when the run has one);
//! - `sides`: the first, middle and last snapshots coloured by number of sides, with a key,
//!   and `sides.gif` through every snapshot;
//! - `foam` (two snapshots or more): N(t) and the mean area Ā(t) on log–log axes with their growth
//!   exponents (Ā, not ⟨A⟩: the font's ⟨ ⟩ read as parentheses at figure sizes), μ₂(t), p(n) at three times, von Neumann's dA/dt against n between the last two
//!   snapshots with its fit, Lewis's and the Aboav–Weaire law at the last snapshot (no growth
//!   law where an area constraint holds the areas: `experiment::foam::no_growth_law`);
//! - `rheology` and `diffusion`: see `plot::rheology`.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::chart::{chart, series, Figure, Series, Style};
use super::foam::{write_gif, write_panels, Rgb};
use super::{ensure_font, FAMILY};
use crate::cells::{kind, Cells};
use crate::config::{Config, FitPoints, ProtocolKind};
use crate::error::{FrothError, Result};
use crate::experiment::foam::{
    area_of, bulk_bubbles, foam_rows, no_growth_law, snapshot_lattices, FoamRow,
    VON_NEUMANN_MIN_AREA,
};
use crate::experiment::output::{read_summary, read_whole_rows};
use crate::experiment::{Row, Summary};
use crate::io::image::render_rgb_with;
use crate::io::npy::Labels;
use crate::io::write_atomic;
use crate::lattice::Grid;
use crate::measure::topology::{aboav_weaire, late_growth, lewis, topology, von_neumann, Topology};

/// Writes the figures of the run in `root` into `out`; returns the files written.
pub fn plot_run(root: &Path, out: &Path) -> Result<Vec<PathBuf>> {
    let config_path = root.join("config.toml");
    if !config_path.is_file() {
        return Err(FrothError::Input {
            path: root.to_path_buf(),
            message: "not a froth run directory (no config.toml)".into(),
        });
    }
    let config = Config::from_file(&config_path)?;
    let rows = read_whole_rows(root)?;
    let summary = read_summary(root).ok();
    std::fs::create_dir_all(out)
        .map_err(|e| FrothError::io(format!("cannot create {}", out.display()), e))?;
    let mut files = Vec::new();
    let mut figure = |name: &str, fig: Figure| -> Result<()> {
        let stem = out.join(name);
        fig.write(&stem)?;
        write_atomic(&stem.with_extension("csv"), &fig.csv()?)?;
        for ext in ["svg", "png", "csv"] {
            files.push(stem.with_extension(ext));
        }
        Ok(())
    };
    figure(
        "timeseries",
        timeseries_figure(&config, &rows, summary.as_ref()),
    )?;

    if super::rheology::sheared(&rows) {
        figure(
            "rheology",
            super::rheology::rheology_figure(&rows, summary.as_ref()),
        )?;
    }
    let msd = read_msd(root)?;
    if msd.len() >= 2 {
        figure(
            "diffusion",
            super::rheology::diffusion_figure(&msd, summary.as_ref()),
        )?;
    }

    let snapshots = if root.join("snapshots").is_dir() {
        snapshot_lattices(root)?
    } else {
        Vec::new()
    };
    if snapshots.len() >= 2 {
        let foam = foam_rows(&config, &snapshots)?;
        figure("foam", foam_figure(&config, &snapshots, &foam)?)?;
    }
    if !snapshots.is_empty() {
        files.extend(side_pictures(&config, &snapshots, out)?);
    }
    Ok(files)
}

/// The run's `msd.csv` (none without it).
fn read_msd(root: &Path) -> Result<Vec<crate::experiment::diffusion::MsdPoint>> {
    let path = root.join("msd.csv");
    if !path.is_file() {
        return Ok(Vec::new());
    }
    let bytes = std::fs::read(&path)
        .map_err(|e| FrothError::io(format!("cannot read {}", path.display()), e))?;
    csv::Reader::from_reader(bytes.as_slice())
        .deserialize()
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| FrothError::Input {
            path,
            message: format!("unreadable row: {e}"),
        })
}

fn timeseries_figure(config: &Config, rows: &[Row], summary: Option<&Summary>) -> Figure {
    let t = |r: &Row| r.mcs as f64;
    let line = |f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64, f64)> {
        rows.iter().map(|r| (t(r), f(r), f64::NAN)).collect()
    };
    let has_cavity = rows.iter().any(|r| r.eccentricity.is_finite());
    let mut panels = Vec::new();
    if has_cavity {
        let mut ln_e = vec![series(
            "measured",
            line(&|r| r.eccentricity.ln()),
            Style::Line,
            0,
        )];
        let fit = summary.map(|s| match config.analysis.fit_points {
            FitPoints::HalfCycle => &s.analysis.relaxation_half_cycle,
            FitPoints::IntegerCycle => &s.analysis.relaxation_integer_cycle,
        });
        if let Some(f) = fit {
            if let (Some(e0), Some(rate), Some(a), Some(b)) =
                (f.e0, f.rate_per_mcs, f.window_start_mcs, f.window_end_mcs)
            {
                let at = |m: u64| (m as f64, e0.ln() - rate * m as f64, f64::NAN);
                let label = match f.tau_mcs {
                    Some(tau) => format!("fit: τ = {tau:.0} MCS"),
                    None => "fit: no decay".to_string(),
                };
                ln_e.push(series(&label, vec![at(a), at(b)], Style::Line, 1));
            }
        }
        panels.push(chart("Cavity eccentricity", "MCS", "ln e", ln_e));
        // The slides carry the cavity back and forth; its own drift shows at zero shear.
        let unsheared: Vec<&Row> = rows.iter().filter(|r| r.shear_angle_deg == 0.0).collect();
        let (track, title) = if unsheared.len() >= 2 {
            (unsheared, "Cavity centre at zero shear")
        } else {
            (rows.iter().collect(), "Cavity centre")
        };
        panels.push(chart(
            title,
            "x (sites, unwrapped)",
            "y (sites)",
            vec![series(
                "centre",
                track
                    .iter()
                    .map(|r| (r.cavity_x, r.cavity_y, f64::NAN))
                    .collect(),
                Style::LineMarkers,
                2,
            )],
        ));
        panels.push(chart(
            "Cavity area",
            "MCS",
            "sites",
            vec![series("", line(&|r| r.cavity_area as f64), Style::Line, 3)],
        ));
    }
    if config.protocol.kind == ProtocolKind::Coarsening {
        // Coarsening spans decades: log–log, MCS 0 left out, T1s as a rate since the
        // measurements are spaced unevenly.
        let later = |f: &dyn Fn(&Row, &Row) -> f64| -> Vec<(f64, f64, f64)> {
            rows.windows(2)
                .map(|w| (t(&w[1]), f(&w[0], &w[1]), f64::NAN))
                .filter(|p| p.1 > 0.0)
                .collect()
        };
        let mut energy = chart(
            "Energy (recomputed)",
            "MCS",
            "H",
            vec![series("", later(&|_, r| r.energy), Style::LineMarkers, 4)],
        );
        let mut t1 = chart(
            "T1 rate between measurements",
            "MCS",
            "bubble pairs / MCS",
            vec![series(
                "",
                later(&|a, b| b.t1 as f64 / (b.mcs - a.mcs).max(1) as f64),
                Style::LineMarkers,
                5,
            )],
        );
        for c in [&mut energy, &mut t1] {
            (c.log_x, c.log_y) = (true, true);
        }
        panels.push(energy);
        panels.push(t1);
        panels.push(chart(
            "Acceptance between measurements",
            "MCS",
            "accepted / attempted",
            vec![series(
                "",
                later(&|_, r| r.acceptance),
                Style::LineMarkers,
                6,
            )],
        ));
        if let Some(c) = panels.last_mut() {
            c.log_x = true;
        }
    } else {
        panels.push(chart(
            "Energy (recomputed)",
            "MCS",
            "H",
            vec![series("", line(&|r| r.energy), Style::Line, 4)],
        ));
        panels.push(chart(
            "T1 events since the previous row",
            "MCS",
            "bubble pairs",
            vec![series("", line(&|r| r.t1 as f64), Style::Markers, 5)],
        ));
        if config.protocol.kind == ProtocolKind::Stages {
            // A stage protocol may shear far past any angle: the strain, and the stress
            // relaxing at constant strain.
            panels.push(chart(
                "Strain",
                "MCS",
                "γ",
                vec![series("", line(&|r| r.strain), Style::Line, 6)],
            ));
            panels.push(chart(
                "Shear stress",
                "MCS",
                "σ = −σxy (line tension / site)",
                vec![series("", line(&|r| -r.stress_xy), Style::LineMarkers, 0)],
            ));
        } else {
            panels.push(chart(
                "Shear angle",
                "MCS",
                "degrees",
                vec![series("", line(&|r| r.shear_angle_deg), Style::Line, 6)],
            ));
        }
    }
    Figure {
        panels,
        columns: 3,
        panel_size: (560, 400),
    }
}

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

fn topology_of(config: &Config, labels: &Labels) -> Result<(Grid, Cells, Topology)> {
    let sim = crate::init::assemble(config, labels, None, 0)?;
    let t = topology(&sim.grid, &sim.cells);
    Ok((sim.grid, sim.cells, t))
}

fn foam_figure(config: &Config, snapshots: &[(u64, Labels)], foam: &[FoamRow]) -> Result<Figure> {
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
    let mut n_chart = chart("Bubbles N(t)", "MCS", "N", n_series);
    let mut a_chart = chart("Mean area Ā(t)", "MCS", "sites", a_series);
    for c in [&mut n_chart, &mut a_chart] {
        c.log_x = true;
        c.log_y = true;
    }
    let mut mu2 = chart(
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
    mu2.log_x = true;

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
    let (_, _, t1) = topology_of(config, &snapshots[last].1)?;
    let (_, _, t0) = topology_of(config, &snapshots[last - 1].1)?;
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
            chart("Side distribution", "sides n", "p(n)", pn),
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
fn three(n: usize) -> Vec<usize> {
    let mut v = vec![0, n / 2, n.saturating_sub(1)];
    v.dedup();
    v
}

/// Colours by number of sides: blues below six, a pale neutral at six, reds above (Paul Tol's
/// colour-blind-safe BuRd scheme); bubbles on a wall or the cavity are grey, the cavity dark.
const SIDE_COLOURS: [(&str, [u8; 3]); 7] = [
    ("≤ 3", [33, 102, 172]),
    ("4", [67, 147, 195]),
    ("5", [146, 197, 222]),
    ("6", [247, 247, 247]),
    ("7", [244, 165, 130]),
    ("8", [214, 96, 77]),
    ("≥ 9", [178, 24, 43]),
];
const BOUNDARY_GREY: [u8; 3] = [190, 190, 190];
const CAVITY_DARK: [u8; 3] = [70, 70, 80];

/// The colour of a bulk bubble with `n` sides in the side pictures.
pub fn side_colour(n: u32) -> [u8; 3] {
    SIDE_COLOURS[(n.clamp(3, 9) - 3) as usize].1
}

/// The foam of `labels` coloured by number of sides, `scale` pixels per site (walls between
/// cells drawn dark when `scale` > 1).
pub fn sides_picture(config: &Config, labels: &Labels, scale: usize) -> Result<Rgb> {
    let (grid, cells, t) = topology_of(config, labels)?;
    let bulk: std::collections::HashSet<u32> = t.bulk().into_iter().collect();
    let (width, height, pixels) = render_rgb_with(&grid, scale, &|id| {
        if cells.kind(id) != kind::BUBBLE {
            CAVITY_DARK
        } else if bulk.contains(&id) {
            side_colour(t.sides(id))
        } else {
            BOUNDARY_GREY
        }
    });
    Ok(Rgb {
        width,
        height,
        pixels,
    })
}

/// The key of the side colours, as a picture `height` pixels tall.
fn side_key(height: usize) -> Result<Rgb> {
    ensure_font();
    let (w, h) = (180usize, height.max(9 * 26 + 20));
    let mut buf = vec![255u8; w * h * 3];
    {
        let root = super::raster::PngBackend::with_buffer(&mut buf, (w as u32, h as u32))
            .into_drawing_area();
        let fail = |e: &dyn std::fmt::Debug| {
            FrothError::io(
                "cannot draw the key",
                std::io::Error::other(format!("{e:?}")),
            )
        };
        let mut entries: Vec<(String, [u8; 3])> = SIDE_COLOURS
            .iter()
            .map(|(l, c)| (format!("{l} sides"), *c))
            .collect();
        entries.push(("on a wall or cavity".into(), BOUNDARY_GREY));
        entries.push(("cavity / medium".into(), CAVITY_DARK));
        for (k, (label, [r, g, b])) in entries.iter().enumerate() {
            let y = 10 + 26 * k as i32;
            root.draw(&Rectangle::new(
                [(8, y), (30, y + 18)],
                RGBColor(*r, *g, *b).filled(),
            ))
            .map_err(|e| fail(&e))?;
            root.draw(&Rectangle::new(
                [(8, y), (30, y + 18)],
                BLACK.stroke_width(1),
            ))
            .map_err(|e| fail(&e))?;
            root.draw(&Text::new(label.as_str(), (36, y + 2), (FAMILY, 13)))
                .map_err(|e| fail(&e))?;
        }
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(Rgb {
        width: w,
        height: h,
        pixels: buf,
    })
}

/// `sides.{png,svg}` (three snapshots and the key) and `sides.gif` (every snapshot, or an
/// evenly spaced 200 of them).
/// Sites across the window that pictures of a large lattice show.
const WINDOW: usize = 300;

/// The lower left `side` × `side` pixels of `rgb` (the lattice's y = 0 is the picture's
/// bottom row).
fn lower_left(rgb: &Rgb, side: usize) -> Rgb {
    let (w, h) = (side.min(rgb.width), side.min(rgb.height));
    let mut pixels = Vec::with_capacity(w * h * 3);
    for row in rgb.height - h..rgb.height {
        let start = row * rgb.width * 3;
        pixels.extend_from_slice(&rgb.pixels[start..start + w * 3]);
    }
    Rgb {
        width: w,
        height: h,
        pixels,
    }
}

fn side_pictures(config: &Config, snapshots: &[(u64, Labels)], out: &Path) -> Result<Vec<PathBuf>> {
    let longest = snapshots
        .iter()
        .map(|(_, l)| l.width.max(l.height))
        .max()
        .unwrap_or(1);
    // Two pixels a site or more draws the walls; a lattice over 600 sites wide is shown by a
    // window of WINDOW × WINDOW sites at its lower left corner, two pixels a site.
    let (scale, window) = if longest > 600 {
        (2, Some(WINDOW))
    } else {
        ((600 / longest).clamp(1, 4), None)
    };
    let picture = |labels: &Labels| -> Result<Rgb> {
        let full = sides_picture(config, labels, scale)?;
        Ok(match window {
            Some(w) => lower_left(&full, w * scale),
            None => full,
        })
    };
    let mut panels = Vec::new();
    for i in three(snapshots.len()) {
        let (mcs, labels) = &snapshots[i];
        let title = match window {
            Some(w) => format!("MCS {mcs} ({w}² of {}×{})", labels.width, labels.height),
            None => format!("MCS {mcs}"),
        };
        panels.push((title, picture(labels)?));
    }
    let key_height = panels.iter().map(|(_, p)| p.height).max().unwrap_or(0);
    panels.push(("Sides".into(), side_key(key_height)?));
    let stem = out.join("sides");
    write_panels(&panels, &stem)?;
    let every = snapshots.len().div_ceil(200).max(1);
    let frames = snapshots
        .iter()
        .step_by(every)
        .map(|(_, l)| picture(l))
        .collect::<Result<Vec<_>>>()?;
    let gif = out.join("sides.gif");
    write_gif(&frames, 25, &gif)?;
    Ok(vec![
        stem.with_extension("png"),
        stem.with_extension("svg"),
        gif,
    ])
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

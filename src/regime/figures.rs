//! The regime map's heat maps over (T, λ), one panel per start, each with its data as CSV:
//! rounding without shear and at every angle, the separation at every angle, bubble health.

use std::path::{Path, PathBuf};

use super::criterion::{separation, Decision};
use super::plan::Scale;
use super::table::{find, start_name, Cell, MapPoint};
use crate::config::Arrangement;
use crate::error::Result;
use crate::io::{csv_records, write_atomic};
use crate::plot::heatmap::{HeatMap, Panel, Scale as ColorScale};
use crate::sweep::GroupStats;

/// A value and its standard error at (start, λ, T), or `None` without data.
type Value<'a> = Box<dyn Fn(Arrangement, f64, f64) -> Option<(f64, f64)> + 'a>;

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

fn axis(values: &[f64]) -> Vec<String> {
    values.iter().map(|v| format!("{v}")).collect()
}

struct Map<'a> {
    stem: String,
    title: String,
    bar: String,
    scale: ColorScale,
    digits: usize,
    value: Value<'a>,
}

/// Draws `m` (one panel per start) and writes its CSV; returns the three files.
fn write_map(
    m: &Map,
    cells: &[Cell],
    s: &Scale,
    decision: &Decision,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let temps = sorted(cells.iter().map(|c| c.point.temperature).collect());
    let lambdas = sorted(s.lambdas.clone());
    let pick = decision.pick();
    let mut panels = Vec::new();
    let mut rows_csv = Vec::new();
    for &start in &s.starts {
        let mut values = Vec::new();
        for &l in &lambdas {
            let mut row = Vec::new();
            for &t in &temps {
                let v = (m.value)(start, l, t);
                if let Some((x, se)) = v {
                    rows_csv.push(vec![
                        start_name(start).to_string(),
                        format!("{l}"),
                        format!("{t}"),
                        format!("{x}"),
                        if se.is_finite() {
                            format!("{se}")
                        } else {
                            String::new()
                        },
                    ]);
                }
                row.push(v.map_or(f64::NAN, |v| v.0));
            }
            values.push(row);
        }
        let marked = pick
            .filter(|c| c.start == start)
            .and_then(|c| {
                let r = lambdas.iter().position(|&l| l == c.lambda)?;
                let k = temps.iter().position(|&t| t == c.temperature)?;
                Some(vec![(r, k)])
            })
            .unwrap_or_default();
        panels.push(Panel {
            title: format!("{}: {} start", m.title, start_name(start)),
            x_label: "temperature T of the hot phase".into(),
            y_label: "area stiffness λ".into(),
            columns: axis(&temps),
            rows: axis(&lambdas),
            values,
            marked,
        });
    }
    let map = HeatMap {
        panels,
        scale: m.scale,
        bar_label: m.bar.clone(),
        digits: m.digits,
        panel_size: ((44 * temps.len() as u32 + 220).max(460), 420),
    };
    let stem = dir.join(&m.stem);
    map.write(&stem)?;
    let bytes = csv_records(
        &["start", "lambda", "temperature", "value", "stderr"],
        &rows_csv,
    )?;
    let csv_path = stem.with_extension("csv");
    write_atomic(&csv_path, &bytes)?;
    Ok(vec![
        stem.with_extension("svg"),
        stem.with_extension("png"),
        csv_path,
    ])
}

/// Stems of every map `draw` writes, for `scale`.
pub fn stems(s: &Scale) -> Vec<String> {
    let mut v = vec!["regime_rounding_no_shear".to_string()];
    for a in s.sheared_angles() {
        v.push(format!("regime_rounding_{a}deg"));
    }
    for a in s.sheared_angles() {
        v.push(format!("regime_separation_{a}deg"));
    }
    v.extend(
        [
            "regime_fragmented",
            "regime_area_mean",
            "regime_area_spread",
        ]
        .map(String::from),
    );
    v
}

/// Pools a health quantity over every angle at (start, λ, T).
fn pooled(cells: &[Cell], start: Arrangement, l: f64, t: f64) -> Vec<&Cell> {
    cells
        .iter()
        .filter(|c| c.point.start == start && c.point.lambda == l && c.point.temperature == t)
        .collect()
}

/// Every heat map of the map, with its CSV; returns the files written.
pub fn draw(cells: &[Cell], s: &Scale, decision: &Decision, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut maps = rounding_maps(cells, s);
    maps.extend(separation_maps(cells, s));
    maps.extend(health_maps(cells));
    let mut files = Vec::new();
    for m in &maps {
        files.extend(write_map(m, cells, s, decision, dir)?);
    }
    Ok(files)
}

/// The ln e drop without shear and at each angle, on one colour scale.
fn rounding_maps<'a>(cells: &'a [Cell], s: &Scale) -> Vec<Map<'a>> {
    let mut maps: Vec<Map> = Vec::new();
    let drop_at = |angle: f64| -> Value {
        Box::new(move |start, l, t| {
            let c = find(
                cells,
                MapPoint {
                    start,
                    lambda: l,
                    temperature: t,
                    angle,
                },
            )?;
            c.drop.map(|g| (g.mean, g.stderr))
        })
    };
    let hi = cells
        .iter()
        .filter_map(|c| c.drop.map(|g| g.mean))
        .fold(0.5, f64::max)
        .min(3.0);
    maps.push(Map {
        stem: "regime_rounding_no_shear".into(),
        title: "ln e drop without shear".into(),
        bar: "ln e drop".into(),
        scale: ColorScale::Sequential { lo: 0.0, hi },
        digits: 2,
        value: drop_at(0.0),
    });
    for a in s.sheared_angles() {
        maps.push(Map {
            stem: format!("regime_rounding_{a}deg"),
            title: format!("ln e drop at {a}°"),
            bar: "ln e drop".into(),
            scale: ColorScale::Sequential { lo: 0.0, hi },
            digits: 2,
            value: drop_at(a),
        });
    }
    maps
}

/// The separation of shear + temperature from the larger control, at each angle.
fn separation_maps<'a>(cells: &'a [Cell], s: &Scale) -> Vec<Map<'a>> {
    let mut maps: Vec<Map> = Vec::new();
    for a in s.sheared_angles() {
        maps.push(Map {
            stem: format!("regime_separation_{a}deg"),
            title: format!("separation at {a}° (SE)"),
            bar: "z".into(),
            scale: ColorScale::Diverging {
                centre: 0.0,
                half: 6.0,
            },
            digits: 1,
            value: Box::new(move |start, l, t| {
                if t == 0.0 {
                    return None;
                }
                let p = MapPoint {
                    start,
                    lambda: l,
                    temperature: t,
                    angle: a,
                };
                let z = separation(
                    find(cells, p),
                    find(cells, p.with(t, 0.0)),
                    find(cells, p.with(0.0, a)),
                );
                (!z.is_nan()).then_some((z, f64::NAN))
            }),
        });
    }
    maps
}

/// The foam's health over all angles: fragmented runs, mean area and its spread.
fn health_maps(cells: &[Cell]) -> Vec<Map<'_>> {
    let mut maps: Vec<Map> = Vec::new();
    maps.push(Map {
        stem: "regime_fragmented".into(),
        title: "runs ending fragmented (all angles)".into(),
        bar: "fraction".into(),
        scale: ColorScale::Sequential { lo: 0.0, hi: 1.0 },
        digits: 2,
        value: Box::new(move |start, l, t| {
            let v = pooled(cells, start, l, t);
            let runs: usize = v.iter().map(|c| c.runs).sum();
            (runs > 0).then(|| {
                let f: usize = v.iter().map(|c| c.fragmented_runs).sum();
                (f as f64 / runs as f64, f64::NAN)
            })
        }),
    });
    maps.push(Map {
        stem: "regime_area_mean".into(),
        title: "mean bubble area / target (all angles)".into(),
        bar: "ratio".into(),
        scale: ColorScale::Diverging {
            centre: 1.0,
            half: 0.1,
        },
        digits: 3,
        value: Box::new(move |start, l, t| {
            let v = pooled(cells, start, l, t);
            let g = GroupStats::of(v.iter().filter_map(|c| c.area_mean.map(|g| g.mean)))?;
            Some((g.mean, g.stderr))
        }),
    });
    let spread_hi = cells
        .iter()
        .filter_map(|c| c.area_spread.map(|g| g.mean))
        .fold(0.05, f64::max);
    maps.push(Map {
        stem: "regime_area_spread".into(),
        title: "spread (SD) of bubble area / target".into(),
        bar: "SD".into(),
        scale: ColorScale::Sequential {
            lo: 0.0,
            hi: spread_hi,
        },
        digits: 2,
        value: Box::new(move |start, l, t| {
            let v = pooled(cells, start, l, t);
            let g = GroupStats::of(v.iter().filter_map(|c| c.area_spread.map(|g| g.mean)))?;
            Some((g.mean, g.stderr))
        }),
    });
    maps
}

//! `froth plot RUN_DIR`: every figure of a run directory, drawn from its files, with the
//! numbers it plots; the side pictures colour each bubble by its measured number of sides.

use std::path::Path;
use std::process::Command;

use froth::experiment::foam::{no_growth_law, snapshot_lattices};
use froth::measure::topology::topology;
use froth::plot::chart::{axis_ticks, format_ticks, ticks_for, Tick};
use froth::plot::heatmap::{HeatMap, Panel, Scale, NO_VALUE_LABEL};
use froth::plot::raster::missing_glyphs;
use froth::plot::run::{side_colour, sides_picture};
use froth::Config;

mod common;

const COARSENING: &str = "seed = 2\n[model]\nboundary_y = \"periodic\"\nlambda_bubble = 0.0\n\
    [foam]\ninit = \"voronoi\"\nbubbles_x = 10\nbubbles_y = 10\nbubble_area = 50\n[cavity]\narea_ratio = 0.0\n\
    [protocol]\nmax_angle_deg = 0.0\ntemperature = 0.0\ncycles = 3\nhot_mcs = 25\ncold_mcs = 25\n\
    [output]\nsnapshot_every = 1\n";

fn froth(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(args)
        .arg(dir)
        .output()
        .unwrap()
}

/// `froth run CONFIG --out RUN`, which must succeed.
fn run_config(cfg: &Path, run: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_froth"))
        .arg("run")
        .arg(cfg)
        .arg("--out")
        .arg(run)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn plot_draws_every_figure_of_a_run_with_its_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("c.toml");
    std::fs::write(&cfg, COARSENING).unwrap();
    let run = tmp.path().join("run");
    run_config(&cfg, &run);
    let o = froth(&["plot"], &run);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let plots = run.join("plots");
    for f in [
        "timeseries.svg",
        "timeseries.png",
        "timeseries.csv",
        "foam.svg",
        "foam.png",
        "foam.csv",
        "sides.svg",
        "sides.png",
        "sides.gif",
    ] {
        let len = std::fs::metadata(plots.join(f)).map_or(0, |m| m.len());
        assert!(len > 100, "{f} written ({len} bytes)");
    }
    // The N(t) panel plots the run's own foam.csv bubble counts.
    let mut reader = csv::Reader::from_path(run.join("foam.csv")).unwrap();
    let bubbles: Vec<(f64, f64)> = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            (r[0].parse().unwrap(), r[1].parse().unwrap())
        })
        .collect();
    assert_eq!(bubbles.len(), 4, "MCS 0, after cycles 1 and 2, and the end");
    assert!(
        bubbles.windows(2).all(|w| w[1].1 <= w[0].1),
        "N(t) falls: {bubbles:?}"
    );
    let mut reader = csv::Reader::from_path(plots.join("foam.csv")).unwrap();
    let plotted: Vec<(f64, f64)> = reader
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[0] == "Bubbles N(t)" && &r[1] == "bubbles")
        .map(|r| (r[2].parse().unwrap(), r[3].parse().unwrap()))
        .collect();
    assert_eq!(plotted, bubbles);
    let timeseries = std::fs::read_to_string(plots.join("timeseries.csv")).unwrap();
    assert!(timeseries.starts_with("panel,series,x,y,y_se\n"));
    assert!(
        !timeseries.contains("Cavity"),
        "no cavity panels without a cavity"
    );

    // A run still going: its last row half written, no summary yet. The whole rows are drawn.
    std::fs::remove_file(run.join("summary.json")).unwrap();
    let mut ts = std::fs::read(run.join("timeseries.csv")).unwrap();
    ts.extend_from_slice(b"4321,3.25,13,co");
    std::fs::write(run.join("timeseries.csv"), &ts).unwrap();
    let o = froth(&["plot", "--out"], &tmp.path().join("live"));
    assert!(
        !o.status.success(),
        "--out needs the run directory after it"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_froth"))
        .arg("plot")
        .arg(&run)
        .arg("--out")
        .arg(tmp.path().join("live"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let live = std::fs::read_to_string(tmp.path().join("live/timeseries.csv")).unwrap();
    assert_eq!(live, timeseries, "the same rows as before the partial one");

    let o = froth(&["plot"], &tmp.path().join("nowhere"));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a froth run directory"));
}

/// At one pixel per site no wall is drawn: each side class's colour covers exactly the sites
/// of the bulk bubbles with that many sides.
#[test]
fn side_pictures_colour_bubbles_by_their_measured_sides() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = Config::from_toml_str(COARSENING, "c.toml", None).unwrap();
    let run = tmp.path().join("run");
    common::run_quietly(&cfg, &run, &froth::Stop::new());
    let snapshots = snapshot_lattices(&run).unwrap();
    let (_, labels) = snapshots.last().unwrap();
    let sim = froth::init::assemble(&cfg, labels, None, 0).unwrap();
    let t = topology(&sim.grid, &sim.cells);
    let picture = sides_picture(&cfg, None, labels, 1).unwrap();
    assert_eq!(
        (picture.width, picture.height),
        (labels.width, labels.height)
    );
    let mut classes = 0;
    for n in 3..=9u32 {
        let expected: u64 = t
            .bulk()
            .iter()
            .filter(|&&i| t.sides(i).clamp(3, 9) == n)
            .map(|&i| t.area[i as usize])
            .sum();
        let colour = side_colour(n);
        let pixels = picture
            .pixels
            .chunks_exact(3)
            .filter(|p| *p == colour)
            .count() as u64;
        assert_eq!(pixels, expected, "{n}-sided bubbles");
        classes += usize::from(expected > 0);
    }
    assert!(classes >= 3, "a disordered foam has several side classes");
}

fn labels(ticks: &[Tick]) -> Vec<String> {
    ticks.iter().map(|t| t.label.clone()).collect()
}

/// Whether every label has the same number of decimals and the same notation.
fn alike(labels: &[String]) -> bool {
    let shape = |l: &String| {
        let mantissa = l.split('e').next().unwrap_or("");
        let decimals = mantissa.split('.').nth(1).map_or(0, str::len);
        (l.contains('e'), decimals)
    };
    let nonzero: Vec<_> = labels.iter().filter(|l| *l != "0").map(shape).collect();
    nonzero.windows(2).all(|w| w[0] == w[1])
}

fn distinct(labels: &[String]) -> bool {
    let mut v = labels.to_vec();
    v.sort();
    v.dedup();
    v.len() == labels.len()
}

/// The axes of issue 28: a mean area held near 63 (labelled "63, 63, 63, 63, 62, 62, 62"
/// before), a log axis from 6e5 to 3e6 (read "3.2e6" beside "794328, 630957").
#[test]
fn tick_labels_are_distinct_and_formatted_alike() {
    let held: Vec<f64> = (0..=9).map(|k| 62.1 + 0.1 * f64::from(k)).collect();
    for log in [false, true] {
        let t = ticks_for(&held, log);
        let l = labels(&t);
        assert!(t.len() >= 3, "log {log}: {l:?}");
        assert!(distinct(&l) && alike(&l), "log {log}: {l:?}");
        assert_eq!(
            l.first().map(String::as_str),
            Some("62.2"),
            "log {log}: {l:?}"
        );
        // Each label is its tick's value.
        for tick in &t {
            let v: f64 = tick.label.parse().unwrap();
            let at = if log { v.log10() } else { v };
            assert!((at - tick.at).abs() < 1e-9, "{tick:?}");
        }
    }
    let wide = ticks_for(&[6e5, 1.2e6, 3e6], true);
    assert_eq!(labels(&wide), ["1e6", "2e6", "3e6"]);
    let energy = ticks_for(&[1.4e6, 2.2e6, 3.5e6], true);
    let l = labels(&energy);
    assert!(
        l.iter().all(|x| x.contains('e')) && alike(&l) && distinct(&l),
        "{l:?}"
    );
    // Decades, and 1-2-5 steps where there are fewer than three of them.
    assert_eq!(
        labels(&ticks_for(&[0.5, 20.0, 3000.0], true)),
        ["1", "10", "100", "1000"]
    );
    assert_eq!(
        labels(&ticks_for(&[10.0, 510.0], true)),
        ["10", "20", "50", "100", "200", "500"]
    );
    // Linear axes: one number of decimals, scientific for the whole axis or none.
    let l = labels(&ticks_for(&[-0.92, -0.7], false));
    assert_eq!(l, ["-0.90", "-0.85", "-0.80", "-0.75", "-0.70"]);
    assert!(alike(&labels(&ticks_for(&[1.0e5, 3.4e5], false))));
    let l = labels(&ticks_for(&[-0.0095, 0.0095], false));
    assert_eq!(
        l,
        ["-0.010", "-0.005", "0.000", "0.005", "0.010"],
        "zero written alike"
    );
    assert_eq!(
        format_ticks(&[0.0, 5e5, 1e6, 1.5e6], true),
        ["0", "0.5e6", "1.0e6", "1.5e6"]
    );
    // Integer data (sides n) get no ticks between integers.
    assert_eq!(labels(&ticks_for(&[5.0, 6.0, 7.0], false)), ["5", "6", "7"]);
    assert!(
        axis_ticks(1.0, 1.0, false, false).is_empty(),
        "an empty range has no ticks"
    );
}

#[test]
fn growth_laws_are_drawn_only_where_areas_may_grow() {
    let mut cfg = Config::from_toml_str(COARSENING, "c.toml", None).unwrap();
    assert_eq!(no_growth_law(&cfg), None, "λ = 0: a coarsening foam");
    cfg.model.lambda_bubble = 1.0;
    assert_eq!(
        no_growth_law(&cfg).as_deref(),
        Some("areas held by λ = 1: no growth law")
    );

    // The figures of both: the dry foam's fits are drawn, the held foam's are not.
    let tmp = tempfile::tempdir().unwrap();
    let mut series_of = Vec::new();
    // Five cycles: enough snapshots for late_growth's window (three in its later half), of a
    // foam large enough to keep bulk bubbles for von Neumann's fit to the end.
    let dry = COARSENING.replace("cycles = 3", "cycles = 5").replace(
        "bubbles_x = 10\nbubbles_y = 10",
        "bubbles_x = 20\nbubbles_y = 20",
    );
    assert!(dry.contains("bubbles_x = 20") && dry.contains("cycles = 5"));
    for (name, text) in [
        ("dry", dry.clone()),
        (
            "held",
            dry.replace("lambda_bubble = 0.0", "lambda_bubble = 1.0"),
        ),
    ] {
        let cfg = tmp.path().join(format!("{name}.toml"));
        std::fs::write(&cfg, text).unwrap();
        let run = tmp.path().join(name);
        run_config(&cfg, &run);
        let o = froth(&["plot"], &run);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut reader = csv::Reader::from_path(run.join("plots/foam.csv")).unwrap();
        let mut series: Vec<(String, String)> = reader
            .records()
            .map(|r| {
                let r = r.unwrap();
                (r[0].to_string(), r[1].to_string())
            })
            .collect();
        series.dedup();
        series_of.push(series);
        // Every glyph of the figures' text is in the font the PNG is drawn with, and no text
        // writes an exponent with a caret.
        for f in ["foam.svg", "timeseries.svg"] {
            let svg = std::fs::read_to_string(run.join("plots").join(f)).unwrap();
            assert!(
                svg.contains("font-family=\"DejaVu Sans, sans-serif\""),
                "{f}"
            );
            for text in svg_texts(&svg) {
                assert_eq!(missing_glyphs(&text), Vec::<char>::new(), "{f}: {text}");
                assert!(!text.contains('^'), "{f}: {text}");
            }
        }
    }
    let has = |s: &[(String, String)], panel: &str, label: &str| {
        s.iter()
            .any(|(p, l)| p.starts_with(panel) && l.starts_with(label))
    };
    let (dry, held) = (&series_of[0], &series_of[1]);
    assert!(has(dry, "von Neumann", "k = "), "{dry:?}");
    assert!(has(dry, "Mean area", "Ā ∝ tᵅ, α = "), "{dry:?}");
    assert!(has(dry, "Bubbles", "N ∝ tᵅ, α = "), "{dry:?}");
    assert!(!has(held, "von Neumann", "k = "), "{held:?}");
    assert!(!held.iter().any(|(_, l)| l.contains('∝')), "{held:?}");
    assert!(
        has(held, "von Neumann", "areas held by λ = 1: no growth law"),
        "the panel says why: {held:?}"
    );
}

/// The text of every `<text>` element of an SVG, unescaped.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .map(|t| {
            t.replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&#39;", "'")
                .replace("&amp;", "&")
        })
        .collect()
}

/// A heat map's grey cells (no value) are keyed under its colour bar; one without them has no
/// such key.
#[test]
fn heat_maps_key_their_grey_cells() {
    let tmp = tempfile::tempdir().unwrap();
    let map = |values: Vec<Vec<f64>>| HeatMap {
        panels: vec![Panel {
            title: "t".into(),
            x_label: "T".into(),
            y_label: "λ".into(),
            columns: vec!["0".into(), "1".into()],
            rows: vec!["1".into()],
            values,
            marked: Vec::new(),
        }],
        scale: Scale::Sequential { lo: 0.0, hi: 1.0 },
        bar_label: "v".into(),
        digits: 2,
        panel_size: (460, 420),
    };
    map(vec![vec![0.5, f64::NAN]])
        .write(&tmp.path().join("gap"))
        .unwrap();
    map(vec![vec![0.5, 0.25]])
        .write(&tmp.path().join("full"))
        .unwrap();
    let text = |stem: &str| svg_texts(&std::fs::read_to_string(tmp.path().join(stem)).unwrap());
    assert!(text("gap.svg").iter().any(|t| t == NO_VALUE_LABEL));
    assert!(!text("full.svg").iter().any(|t| t == NO_VALUE_LABEL));
    assert!(
        text("full.svg").iter().any(|t| t == "0.25"),
        "cells are labelled"
    );
}

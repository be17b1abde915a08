//! `froth plot RUN_DIR`: every figure of a run directory, drawn from its files, with the
//! numbers it plots; the side pictures colour each bubble by its measured number of sides.

use std::path::Path;
use std::process::Command;

use froth::experiment::foam::snapshot_lattices;
use froth::measure::topology::topology;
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

#[test]
fn plot_draws_every_figure_of_a_run_with_its_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("c.toml");
    std::fs::write(&cfg, COARSENING).unwrap();
    let run = tmp.path().join("run");
    let o = Command::new(env!("CARGO_BIN_EXE_froth"))
        .arg("run")
        .arg(&cfg)
        .arg("--out")
        .arg(&run)
        .output()
        .unwrap();
    assert!(o.status.success());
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
    let picture = sides_picture(&cfg, labels, 1).unwrap();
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

//! Bubble tracks: continuous across the periodic edges whether a bubble is carried by slides
//! or moves by itself; the affine part of a slide removed exactly; `tracks.csv` written at
//! every measurement and loadable in one line.

mod common;

use froth::experiment::output::read_tracks;
use froth::experiment::Tracker;
use froth::lattice::{BoundaryY, Grid};
use froth::shear::ShearState;

/// A periodic w × h lattice of medium 0 holding bubble 1: a `side` × `side` square with its
/// lower left site at (x0, y0) (x wrapping).
fn square(w: usize, h: usize, x0: usize, y0: usize, side: usize) -> Grid {
    let mut labels = vec![0u32; w * h];
    for y in y0..y0 + side {
        for x in x0..x0 + side {
            labels[(y % h) * w + x % w] = 1;
        }
    }
    common::grid_from(&labels, w, h, 2, BoundaryY::Periodic, 2)
}

/// A bubble stepping one site at a time along +x across the periodic edge, twice around the
/// lattice, has a track that moves by exactly one site per step.
#[test]
fn a_bubble_moving_across_the_periodic_edge_keeps_a_continuous_track() {
    let mut cells = common::cells(2, 9.0);
    let mut tracker = Tracker::default();
    let mut last: Option<f64> = None;
    const W: usize = 24;
    for step in 0..2 * W + 3 {
        let grid = square(W, 12, (5 + step) % W, 4, 3);
        cells.recount(grid.interior_iter());
        let p = tracker.record(&grid, &cells, step as u64);
        let b = p.iter().find(|p| p.id == 1).unwrap();
        if let Some(x) = last {
            assert!(
                (b.x - x - 1.0).abs() < 1e-12,
                "step {step}: {} after {x}",
                b.x
            );
        }
        assert!((b.y - 5.0).abs() < 1e-12);
        assert_eq!(b.affine_x, 0.0, "no slide");
        last = Some(b.x);
    }
    assert!((last.unwrap() - (6.0 + (2 * W + 2) as f64)).abs() < 1e-12);
}

/// Slides that carry a bubble across the periodic edge, many lattice widths in all, move its
/// track by the mean of its rows' shifts, and all of that is affine: x − affine_x stays put.
#[test]
fn slides_carry_tracks_exactly_and_the_affine_part_is_removed() {
    // Tall enough that a strain of a few carries the square's rows round the lattice several
    // times, wide enough that the sheared square stays narrower than half of it.
    const W: usize = 120;
    const H: usize = 60;
    let mut grid = square(W, H, 3, 2, 4);
    let mut cells = common::cells(2, 16.0);
    cells.recount(grid.interior_iter());
    let mut tracker = Tracker::default();
    let start = tracker.record(&grid, &cells, 0)[0];
    let (x0, y0) = (start.x, start.y);
    let mut shear = ShearState::new(H);
    let mut expected = x0;
    for (k, gamma) in [0.3, 1.1, 2.9, 5.0, -4.0, 7.25].into_iter().enumerate() {
        let before = shear.shifts().to_vec();
        let applied = shear.slide_to(&mut grid, gamma);
        tracker.follow_slide(&grid, &cells, &applied);
        // The square's rows 2..6 moved by their own shifts: its centre by their mean.
        let now = shear.shifts();
        let moved: i64 = (2..6).map(|y| now[y] - before[y]).sum();
        expected += moved as f64 / 4.0;
        let p = tracker.record(&grid, &cells, k as u64 + 1)[0];
        assert!(
            (p.x - expected).abs() < 1e-9,
            "γ {gamma}: {} vs {expected}",
            p.x
        );
        assert!((p.y - y0).abs() < 1e-12);
        assert!(
            (p.x - p.affine_x - x0).abs() < 1e-9,
            "non-affine part moved"
        );
    }
    assert!(
        expected > x0 + 2.0 * W as f64,
        "carried past the edge several times"
    );
}

fn stage_run(stages: &str, dir: &std::path::Path) {
    let text = format!(
        "seed = 3\n[foam]\nbubbles_x = 8\nbubbles_y = 6\nbubble_area = 30\nrelax_mcs = 10\n\
         [cavity]\narea_ratio = 2.0\n[protocol]\nkind = \"stages\"\ntemperature = 0.5\nstages = {stages}\n"
    );
    let cfg = froth::Config::from_toml_str(&text, "t.toml", None).unwrap();
    common::run_quietly(&cfg, dir, &froth::Stop::new());
}

/// A foam slid back and forth by row slides alone (no MCS): every bubble's non-affine
/// position is where it started, to rounding; with walls in y, y does not move at all.
#[test]
fn a_pure_slide_of_a_whole_foam_is_all_affine() {
    let tmp = tempfile::tempdir().unwrap();
    stage_run(
        r#"[ { do = "slide", to_strain = 1.7, steps = 3 }, { do = "measure" },
             { do = "slide", by_deg = -70.0 }, { do = "measure" } ]"#,
        tmp.path(),
    );
    // No MCS runs, so every record is at MCS 0: the three measurements follow one another.
    let points = read_tracks(tmp.path()).unwrap();
    let n = (1..points.len())
        .find(|&i| points[i].id <= points[i - 1].id)
        .unwrap_or(points.len());
    let first: Vec<_> = points[..n].iter().collect();
    assert!(first.len() > 40);
    assert_eq!(points.len(), 3 * first.len(), "start and two measurements");
    for (i, p) in points.iter().enumerate() {
        let p0 = first[i % first.len()];
        assert_eq!(p.id, p0.id);
        assert!((p.x - p.affine_x - p0.x).abs() < 1e-9, "{p:?} from {p0:?}");
        assert!((p.y - p0.y).abs() < 1e-12, "{p:?} from {p0:?}");
    }
    let moved = points[first.len()..2 * first.len()]
        .iter()
        .map(|p| p.affine_x.abs())
        .fold(0.0, f64::max);
    assert!(moved > 30.0, "the slide moved bubbles far: {moved}");
}

/// Every bubble is recorded at every stage measurement (not at `output.measure_every`'s extra
/// rows), with its area and sides; the file loads as CSV with a header.
#[test]
fn tracks_are_written_at_every_measurement() {
    let tmp = tempfile::tempdir().unwrap();
    stage_run(
        r#"[ { do = "shear", rate = 0.01, mcs = 40, measure_every = 10 }, { do = "hold", mcs = 5 }, { do = "measure" } ]"#,
        tmp.path(),
    );
    let text = std::fs::read_to_string(tmp.path().join("tracks.csv")).unwrap();
    assert!(text.starts_with("mcs,id,x,y,affine_x,area,sides,boundary\n"));
    let points = read_tracks(tmp.path()).unwrap();
    let mut times: Vec<u64> = points.iter().map(|p| p.mcs).collect();
    times.dedup();
    assert_eq!(times, vec![0, 10, 20, 30, 40, 45]);
    let rows = froth::experiment::output::read_rows(tmp.path()).unwrap();
    for t in &times {
        let row = rows.iter().find(|r| r.mcs == *t).unwrap();
        let at: Vec<_> = points.iter().filter(|p| p.mcs == *t).collect();
        assert_eq!(at.len(), row.bubbles_alive, "MCS {t}");
        let area: u64 = at.iter().map(|p| p.area).sum();
        assert!((area as f64 / at.len() as f64 - row.mean_bubble_area).abs() < 1e-9);
        assert!(at.iter().all(|p| p.sides <= 12));
        assert!(at.iter().filter(|p| !p.boundary).all(|p| p.sides >= 3));
        assert!(at.iter().any(|p| p.boundary) && at.iter().any(|p| !p.boundary));
    }
}

/// Independent random walks with D = 0.05 sites²/MCS, written as tracks carried by a large
/// random affine slide and a common drift: `bubble_diffusion` removes both and finds D within
/// 3 standard errors, over 4 seeds; the MSD curve is 4·D·t within 10 % at the end.
#[test]
fn diffusion_of_synthetic_random_walks_is_recovered() {
    use rand::{RngExt, SeedableRng};
    use std::fmt::Write;
    let (d_true, bubbles, steps, dt) = (0.05, 300, 40, 25u64);
    for seed in 0..4u64 {
        let tmp = tempfile::tempdir().unwrap();
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut gauss = || {
            let (u, v): (f64, f64) = (rng.random(), rng.random());
            (-2.0 * (1.0 - u).ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        };
        let sd = (2.0 * d_true * dt as f64).sqrt();
        let mut pos: Vec<(f64, f64)> = (0..bubbles).map(|i| (i as f64 * 3.0, 50.0)).collect();
        let mut affine = vec![0.0f64; bubbles];
        let mut text = String::from("mcs,id,x,y,affine_x,area,sides,boundary\n");
        for k in 0..=steps {
            let drift = 0.7 * k as f64;
            for (i, p) in pos.iter().enumerate() {
                let _ = writeln!(
                    text,
                    "{},{},{},{},{},30,6,false",
                    k as u64 * dt,
                    i + 1,
                    p.0 + affine[i] + drift,
                    p.1 - 0.3 * drift,
                    affine[i]
                );
            }
            for (i, p) in pos.iter_mut().enumerate() {
                p.0 += sd * gauss();
                p.1 += sd * gauss();
                affine[i] += 40.0 * gauss();
            }
        }
        std::fs::write(tmp.path().join("tracks.csv"), text).unwrap();
        let mut cfg = froth::Config::default();
        cfg.analysis.msd_points = froth::config::MsdPoints::All;
        let fit = froth::experiment::diffusion::write(tmp.path(), &cfg, &[])
            .unwrap()
            .unwrap();
        assert_eq!((fit.bubbles, fit.points), (bubbles, steps + 1));
        let (d, se) = (fit.diffusion.unwrap(), fit.diffusion_stderr.unwrap());
        assert!(se > 0.0 && se < 0.2 * d_true, "seed {seed}: SE {se}");
        assert!(
            (d - d_true).abs() < 3.0 * se,
            "seed {seed}: D = {d} ± {se}, true {d_true}"
        );
        let t_end = (steps as u64 * dt) as f64;
        assert!(
            (fit.msd_final / (4.0 * d_true * t_end) - 1.0).abs() < 0.1,
            "seed {seed}: MSD {} at the end, 4Dt = {}",
            fit.msd_final,
            4.0 * d_true * t_end
        );
    }
}

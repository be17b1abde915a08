//! Foam topology and statistics on hand-built lattices whose answers are known: a periodic brick
//! wall (every brick six-sided, trivalent vertices: a honeycomb's topology), the same wall with
//! one brick split in two (two 5–7 pairs, counted by hand), von Neumann's law and power laws
//! on exact synthetic data.

mod common;

use froth::engine::Simulation;
use froth::io::npy::Labels;
use froth::measure::topology::{
    aboav_weaire, lewis, power_law, side_stats, topology, von_neumann, Topology,
};

/// Bricks 4 sites wide and 2 tall in rows offset by 2, periodic both ways: `cols` bricks a row,
/// `rows` rows (even, so the offsets match across the periodic edge). Ids from 1.
fn brick_wall(cols: usize, rows: usize) -> Labels {
    let (w, h) = (4 * cols, 2 * rows);
    let mut ids = vec![0u32; w * h];
    for y in 0..h {
        let r = y / 2;
        let offset = 2 * (r % 2);
        for x in 0..w {
            let c = ((x + w - offset) % w) / 4;
            ids[y * w + x] = (r * cols + c + 1) as u32;
        }
    }
    Labels {
        width: w,
        height: h,
        ids,
    }
}

fn simulate(labels: &Labels) -> Simulation {
    let text = "[model]\nboundary_y = \"periodic\"\nneighbor_order = 1\n[foam]\nbubble_area = 8\n[cavity]\narea_ratio = 0.0";
    let cfg = froth::Config::from_toml_str(text, "t.toml", None).unwrap();
    froth::init::assemble(&cfg, labels, None, 1).unwrap()
}

fn topo(labels: &Labels) -> Topology {
    let sim = simulate(labels);
    topology(&sim.grid, &sim.cells)
}

#[test]
fn a_brick_wall_is_a_honeycomb() {
    let t = topo(&brick_wall(6, 8));
    let bulk = t.bulk();
    assert_eq!(
        bulk.len(),
        48,
        "every brick is in the bulk (no walls, no cavity)"
    );
    let sides: Vec<u32> = bulk.iter().map(|&i| t.sides(i)).collect();
    let s = side_stats(&sides).unwrap();
    assert_eq!(s.p, vec![(6, 1.0)]);
    assert_eq!((s.mean, s.mu2), (6.0, 0.0));
    let l = lewis(
        &bulk
            .iter()
            .map(|&i| (t.area[i as usize] as f64, t.sides(i)))
            .collect::<Vec<_>>(),
    );
    assert_eq!(l, vec![(6, 1.0, 48)]);
    let (aw, fit) = aboav_weaire(&t);
    assert_eq!(aw, vec![(6, 36.0, 48)]);
    assert!(fit.is_none(), "one n: no line");
}

#[test]
fn a_split_brick_makes_two_five_seven_pairs() {
    let mut labels = brick_wall(6, 8);
    let n = 48u32;
    // Split brick 8 (row 1) into its bottom and top rows: the top row becomes bubble 49.
    let w = labels.width;
    let target = 8u32;
    let top_row = (0..labels.height)
        .filter(|&y| (0..w).any(|x| labels.ids[y * w + x] == target))
        .max()
        .unwrap();
    for x in 0..w {
        if labels.ids[top_row * w + x] == target {
            labels.ids[top_row * w + x] = n + 1;
        }
    }
    let t = topo(&labels);
    let bulk = t.bulk();
    assert_eq!(bulk.len(), 49);
    let sides: Vec<u32> = bulk.iter().map(|&i| t.sides(i)).collect();
    // The halves have 5 sides each (each other, the two row neighbours, two bricks on one
    // side); the two row neighbours of the split brick gain one each: 7.
    assert_eq!(t.sides(target), 5);
    assert_eq!(t.sides(n + 1), 5);
    let sevens: Vec<u32> = bulk.iter().copied().filter(|&i| t.sides(i) == 7).collect();
    assert_eq!(sevens.len(), 2);
    for &s in &sevens {
        assert!(
            t.neighbours[s as usize].contains(&target)
                && t.neighbours[s as usize].contains(&(n + 1))
        );
    }
    let s = side_stats(&sides).unwrap();
    let total = 49.0;
    assert_eq!(
        s.p,
        vec![(5, 2.0 / total), (6, 45.0 / total), (7, 2.0 / total)]
    );
    assert!(
        (s.mean - 6.0).abs() < 1e-12,
        "a periodic trivalent foam: ⟨n⟩ = 6 (Euler)"
    );
    assert!((s.mu2 - 4.0 / total).abs() < 1e-12);
    // Aboav–Weaire by hand: a half's neighbours are the other half (5), the two sevens and two
    // sixes: n·m(n) = 31. A seven's: the two halves, five sixes: 40. And Σₙ n·m(n)·N(n) over all
    // bubbles is Σ n² = 45·36 + 2·25 + 2·49, so the sixes' n·m(n) is what is left over 45.
    let (aw, fit) = aboav_weaire(&t);
    let six = (45.0 * 36.0 + 2.0 * 25.0 + 2.0 * 49.0 - 2.0 * 31.0 - 2.0 * 40.0) / 45.0;
    assert_eq!(aw.len(), 3);
    assert_eq!((aw[0].0, aw[0].2), (5, 2));
    assert!((aw[0].1 - 31.0).abs() < 1e-12, "{aw:?}");
    assert!((aw[1].1 - six).abs() < 1e-12, "{aw:?}");
    assert!((aw[2].1 - 40.0).abs() < 1e-12, "{aw:?}");
    let fit = fit.unwrap();
    assert!((fit.slope - 4.5).abs() < 0.5, "slope {}", fit.slope);
}

#[test]
fn a_bubble_at_a_wall_or_the_cavity_is_left_out() {
    let mut labels = brick_wall(6, 8);
    // Bubble 20 becomes cavity: its six neighbours now touch the cavity.
    for id in &mut labels.ids {
        if *id == 20 {
            *id = 0;
        }
    }
    let t = topo(&labels);
    let bulk = t.bulk();
    assert_eq!(bulk.len(), 47 - 6);
    assert!(t.boundary.iter().filter(|&&b| b).count() == 6);
}

#[test]
fn von_neumann_recovers_an_exact_law_and_leaves_out_vanishing_and_tiny_bubbles() {
    // dA/dt = 2.5 (n − 6) exactly, over dt = 4.
    let (k, dt) = (2.5, 4.0);
    let mut before = Vec::new();
    let mut after = std::collections::HashMap::new();
    let mut id = 0;
    for n in 3..=9u32 {
        for rep in 0..5 {
            id += 1;
            let a0 = 200.0 + 10.0 * f64::from(rep);
            before.push((id, a0, n));
            after.insert(id, a0 + k * (f64::from(n) - 6.0) * dt);
        }
    }
    // A vanished bubble and a tiny one, which would spoil the fit.
    before.push((1000, 30.0, 3));
    after.insert(1000, 0.0);
    before.push((1001, 3.0, 4));
    after.insert(1001, 1000.0);
    let get = |i: u32| after.get(&i).copied().unwrap_or(0.0);
    let v = von_neumann(&before, &get, dt, 10.0).unwrap();
    assert!((v.k - k).abs() < 1e-9, "{v:?}");
    assert!((v.n0 - 6.0).abs() < 1e-9, "{v:?}");
    assert!(v.k_stderr < 1e-9 && v.n0_stderr < 1e-6, "{v:?}");
    assert_eq!((v.bubbles, v.excluded), (35, 2));
}

#[test]
fn power_laws_give_their_exponent() {
    let pts: Vec<(f64, f64)> = (1..=20)
        .map(|i| (f64::from(i) * 10.0, 3.0 * (f64::from(i) * 10.0).powf(0.5)))
        .collect();
    let (a, se) = power_law(&pts).unwrap();
    assert!((a - 0.5).abs() < 1e-12 && se < 1e-9);
    // A falling count, N ∝ t^−1, with a point at t = 0 left out.
    let mut pts: Vec<(f64, f64)> = (1..=10)
        .map(|i| (f64::from(i), 1000.0 / f64::from(i)))
        .collect();
    pts.push((0.0, 5000.0));
    let (a, _) = power_law(&pts).unwrap();
    assert!((a + 1.0).abs() < 1e-12);
}

/// A dry foam (λ = 0, T = 0, periodic, no cavity) coarsens by von Neumann's law: over 4 seeds,
/// from the first two snapshots of `foam.csv` (MCS 0 and 200), every k > 0 and the mean n₀ lies
/// within 3 standard errors (over seeds) and within 0.3 of 6; the side count of a periodic foam
/// never averages above 6 (Euler, 4-fold vertices only lowering it), and the bubbles decrease.
#[test]
fn a_coarsening_foam_obeys_von_neumann() {
    let tmp = tempfile::tempdir().unwrap();
    let mut n0s = Vec::new();
    for seed in 1..=4u64 {
        let text = format!("seed = {seed}\n[model]\nboundary_y = \"periodic\"\nlambda_bubble = 0.0\n[foam]\ninit = \"voronoi\"\nbubbles_x = 12\nbubbles_y = 12\nbubble_area = 200\n[cavity]\narea_ratio = 0.0\n[protocol]\nmax_angle_deg = 0.0\ntemperature = 0.0\ncycles = 2\nhot_mcs = 25\ncold_mcs = 25\n");
        let cfg = froth::Config::from_toml_str(&text, "t.toml", None).unwrap();
        let dir = tmp.path().join(format!("run{seed}"));
        common::run_quietly(&cfg, &dir, &froth::Stop::new());
        let mut r = csv::Reader::from_path(dir.join("foam.csv")).unwrap();
        let head = r.headers().unwrap().clone();
        let col = |name: &str| head.iter().position(|h| h == name).unwrap();
        let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
        assert_eq!(rows.len(), 3, "snapshots at MCS 0, 200, 400");
        let num = |row: &csv::StringRecord, name: &str| row[col(name)].parse::<f64>().unwrap();
        let bubbles: Vec<f64> = rows.iter().map(|x| num(x, "bubbles")).collect();
        assert!(
            bubbles[0] > bubbles[1] && bubbles[1] > bubbles[2],
            "{bubbles:?}"
        );
        for x in &rows {
            assert!(num(x, "mean_sides") <= 6.0 + 1e-12);
        }
        assert!(num(&rows[1], "von_neumann_k") > 0.0);
        n0s.push(num(&rows[1], "von_neumann_n0"));
        // The summary carries the same foam: its counts, and a von Neumann fit over both
        // intervals pooled (more bubbles than either alone, k > 0, n₀ within 0.5 of 6).
        let summary = froth::experiment::output::read_summary(&dir).unwrap();
        let foam = summary
            .foam
            .expect("a run with snapshots summarises its foam");
        assert_eq!(foam.snapshots, 3);
        assert_eq!(foam.bubbles_initial as f64, bubbles[0]);
        assert_eq!(foam.bubbles_final as f64, bubbles[2]);
        assert_eq!(foam.mu2_final, Some(num(&rows[2], "mu2")));
        let per_interval = num(&rows[1], "von_neumann_bubbles") as usize;
        assert!(foam.von_neumann_points > per_interval, "{foam:?}");
        assert!(foam.von_neumann_k.unwrap() > 0.0);
        assert!((foam.von_neumann_n0.unwrap() - 6.0).abs() < 0.5, "{foam:?}");
    }
    let m = n0s.iter().sum::<f64>() / 4.0;
    let se = (n0s.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 3.0 / 4.0).sqrt();
    assert!(
        (m - 6.0).abs() < 0.3 && (m - 6.0).abs() < 3.0 * se.max(0.02),
        "n0 {n0s:?}"
    );
}

//! The connectivity constraint (`model.connectivity`): a dry foam coarsening at T = 0 pinches
//! off pieces of bubbles now and then in the plain Potts model, and never with the constraint;
//! the constrained dynamics keep areas and the tracked energy exact.

mod common;

use froth::engine::Sampler;
use froth::measure::foam_health;
use froth::{init, Config};

fn coarsening(seed: u64, connectivity: bool) -> Config {
    let text = format!(
        "seed = {seed}\n[model]\nboundary_y = \"periodic\"\nlambda_bubble = 0.0\nconnectivity = {connectivity}\n\
         [foam]\ninit = \"voronoi\"\nbubbles_x = 16\nbubbles_y = 16\nbubble_area = 60\n[cavity]\narea_ratio = 0.0\n\
         [protocol]\nmax_angle_deg = 0.0\ntemperature = 0.0\ncycles = 3\nhot_mcs = 100\ncold_mcs = 100\n\
         [output]\nmeasure_every = 10\nsnapshot_every = 0\n"
    );
    Config::from_toml_str(&text, "c.toml", None).unwrap()
}

/// Rows of the run's timeseries with a fragmented bubble, and the largest count in one row.
fn fragments(cfg: &Config, dir: &std::path::Path) -> (usize, usize) {
    common::run_quietly(cfg, dir, &froth::Stop::new());
    let rows = froth::experiment::output::read_rows(dir).unwrap();
    assert!(rows.len() > 100, "measured every 10 MCS");
    let with = rows.iter().filter(|r| r.bubbles_fragmented > 0).count();
    let most = rows.iter().map(|r| r.bubbles_fragmented).max().unwrap_or(0);
    (with, most)
}

#[test]
fn at_zero_temperature_the_constraint_keeps_every_bubble_whole() {
    let tmp = tempfile::tempdir().unwrap();
    let mut plain_rows = 0;
    for seed in 1..=3 {
        let (with, most) = fragments(
            &coarsening(seed, true),
            &tmp.path().join(format!("kept{seed}")),
        );
        assert_eq!(
            (with, most),
            (0, 0),
            "seed {seed}: no bubble ever in pieces"
        );
        plain_rows += fragments(
            &coarsening(seed, false),
            &tmp.path().join(format!("plain{seed}")),
        )
        .0;
    }
    assert!(
        plain_rows > 0,
        "without the constraint the same foams do fragment (else this test shows nothing)"
    );
}

#[test]
fn constrained_moves_keep_areas_and_energy_exact() {
    for sampler in [Sampler::Naive, Sampler::Skip] {
        let mut cfg = common::small_config();
        cfg.model.connectivity = true;
        cfg.engine.sampler = sampler;
        let mut sim = init::prepare(&cfg).unwrap();
        for t in [2.0, 0.0, 4.0] {
            sim.run_mcs(30, t);
            let mut counted = vec![0i64; sim.cells.len()];
            for id in sim.grid.interior() {
                counted[id as usize] += 1;
            }
            assert_eq!(sim.cells.areas(), &counted[..], "{sampler:?} at T = {t}");
            let full = sim.recompute_energy();
            assert!(
                (sim.energy() - full).abs() < 1e-6 * full.abs(),
                "{sampler:?}: tracked {} vs recomputed {full}",
                sim.energy()
            );
            let health = foam_health(&sim.grid, &sim.cells, sim.frozen_kinds);
            assert_eq!(health.bubbles_fragmented, 0, "{sampler:?} at T = {t}");
        }
        assert!(sim.stats.accepted > 0);
    }
}

#[test]
fn off_by_default_and_the_stripes_sampler_refuses_it() {
    assert!(!Config::default().model.connectivity);
    let e = Config::from_toml_str(
        "[model]\nconnectivity = true\n[engine]\nsampler = \"stripes\"\n",
        "c.toml",
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("sequential samplers only"), "{e}");
}

//! Metropolis dynamics: bookkeeping, the T = 0 limit, and reproducibility.

mod common;

use common::small_config;
use froth::init;
use froth::measure::foam_health;

#[test]
fn areas_and_tracked_energy_stay_exact_over_many_moves() {
    let mut sim = init::prepare(&small_config()).unwrap();
    for t in [3.0, 0.0, 6.0] {
        sim.run_mcs(25, t);
        let ids = sim.grid.interior();
        let mut counted = vec![0i64; sim.cells.len()];
        for &id in &ids {
            counted[id as usize] += 1;
        }
        assert_eq!(
            sim.cells.areas(),
            &counted[..],
            "areas after MCS at T = {t}"
        );
        assert_eq!(counted.iter().sum::<i64>() as usize, sim.grid.sites());
        let full = sim.recompute_energy();
        assert!(
            (sim.energy() - full).abs() < 1e-6 * full.abs(),
            "tracked {} vs recomputed {full}",
            sim.energy()
        );
    }
    assert!(sim.stats.accepted > 0 && sim.stats.evaluated > sim.stats.accepted);
}

#[test]
fn zero_temperature_never_raises_the_energy() {
    // The raw seeded foam, unrelaxed and then heated, so that T = 0 has plenty to do.
    let cfg = small_config();
    let labels = init::seeded_labels(&cfg, froth::config::Arrangement::Voronoi).unwrap();
    let mut sim = init::assemble(&cfg, &labels, None, 7).unwrap();
    sim.run_mcs(5, 20.0);
    let mut previous = sim.recompute_energy();
    let accepted_before = sim.stats.accepted;
    for _ in 0..30 {
        sim.run_mcs(1, 0.0);
        let h = sim.recompute_energy();
        assert!(
            h <= previous + 1e-9,
            "H rose from {previous} to {h} at T = 0"
        );
        previous = h;
    }
    assert!(
        sim.stats.accepted > accepted_before,
        "T = 0 accepted nothing at all"
    );
}

#[test]
fn initial_foams_are_whole_and_near_target() {
    for arrangement in ["hexagonal", "voronoi"] {
        for boundary in ["walls", "periodic"] {
            let text = format!(
                "[model]\nboundary_y = \"{boundary}\"\n[foam]\ninit = \"{arrangement}\"\nbubbles_x = 10\nbubbles_y = 10\nbubble_area = 63\n[cavity]\narea_ratio = 6.0"
            );
            let cfg = froth::Config::from_toml_str(&text, "test.toml", None).unwrap();
            let sim = init::prepare(&cfg).unwrap();
            let health = foam_health(&sim.grid, &sim.cells, sim.frozen_kinds);
            assert_eq!(health.bubbles_fragmented, 0, "{arrangement}/{boundary}");
            assert!(
                health.max_area_deviation <= init::AREA_TOLERANCE,
                "{arrangement}/{boundary}: {health:?}"
            );
            assert!(
                health.bubbles_alive >= 90,
                "{arrangement}/{boundary}: {health:?}"
            );
            let cavity = sim.cells.area(0) as f64;
            assert!(
                (cavity / (6.0 * 63.0) - 1.0).abs() < 0.05,
                "cavity area {cavity}"
            );
        }
    }
}

/// Without an area constraint (λ = 0, a dry coarsening foam) the start-up keeps every bubble
/// whole but lets areas be what the seeding made them; with one, a foam far off its targets is
/// still refused.
#[test]
fn a_foam_without_area_constraint_starts_whole() {
    let text = "[model]\nboundary_y = \"periodic\"\nlambda_bubble = 0.0\n[foam]\ninit = \"voronoi\"\nbubbles_x = 12\nbubbles_y = 12\nbubble_area = 200\nrelax_mcs = 0\n[cavity]\narea_ratio = 0.0";
    let cfg = froth::Config::from_toml_str(text, "test.toml", None).unwrap();
    let sim = init::prepare(&cfg).expect("λ = 0 starts");
    let health = foam_health(&sim.grid, &sim.cells, sim.frozen_kinds);
    assert_eq!(health.bubbles_fragmented, 0, "{health:?}");
    assert_eq!(health.bubbles_alive, 144, "{health:?}");
    assert!(
        health.max_area_deviation > init::AREA_TOLERANCE,
        "the seeded areas are free: {health:?}"
    );
    let stiff = text.replace("lambda_bubble = 0.0", "lambda_bubble = 0.05");
    let cfg = froth::Config::from_toml_str(&stiff, "test.toml", None).unwrap();
    let Err(e) = init::prepare(&cfg) else {
        panic!("λ > 0 checks the areas");
    };
    assert!(e.to_string().contains("deviates"), "{e}");
}

#[test]
fn same_seed_same_trajectory_other_seed_other_trajectory() {
    let run = |seed: u64| {
        let mut cfg = small_config();
        cfg.seed = seed;
        let mut sim = init::prepare(&cfg).unwrap();
        sim.run_mcs(20, 4.0);
        sim.grid.interior()
    };
    assert_eq!(run(11), run(11));
    assert_ne!(run(11), run(12));
}

/// A Voronoi start of N seeds on a W × H lattice has that lattice and N bubbles.
#[test]
fn a_voronoi_start_of_n_seeds_on_any_lattice() {
    let text = "[model]\nboundary_y = \"periodic\"\n[foam]\ninit = \"voronoi\"\nwidth = 96\nheight = 70\nbubbles = 60\nbubble_area = 112\n[cavity]\narea_ratio = 0.0";
    let cfg = froth::Config::from_toml_str(text, "test.toml", None).unwrap();
    let sim = init::prepare(&cfg).unwrap();
    assert_eq!((sim.grid.width(), sim.grid.height()), (96, 70));
    let health = foam_health(&sim.grid, &sim.cells, sim.frozen_kinds);
    assert_eq!(health.bubbles_alive, 60, "{health:?}");
    assert_eq!(health.bubbles_fragmented, 0, "{health:?}");
}

/// Dispersity spreads the seeded sizes: over 4 seeds the coefficient of variation of the start
/// areas at dispersity 0.5 (log-normal: about 0.5) is more than twice the monodisperse one
/// (a Voronoi foam of well-spaced seeds: about 0.1–0.2), and the targets follow the areas.
#[test]
fn dispersity_spreads_the_seeded_sizes() {
    let cv = |dispersity: f64| -> f64 {
        let mut sum = 0.0;
        for seed in 1..=4 {
            let text = format!("seed = {seed}\n[model]\nboundary_y = \"periodic\"\n[foam]\ninit = \"voronoi\"\nbubbles_x = 12\nbubbles_y = 12\nbubble_area = 63\ndispersity = {dispersity}\ntargets = \"as_seeded\"\n[cavity]\narea_ratio = 0.0");
            let cfg = froth::Config::from_toml_str(&text, "test.toml", None).unwrap();
            let sim = init::prepare(&cfg).unwrap();
            let areas: Vec<f64> = sim
                .cells
                .ids_of_kind(froth::cells::kind::BUBBLE)
                .map(|id| sim.cells.area(id) as f64)
                .filter(|&a| a > 0.0)
                .collect();
            for id in sim.cells.ids_of_kind(froth::cells::kind::BUBBLE) {
                if sim.cells.area(id) > 0 {
                    assert_eq!(sim.cells.target(id), sim.cells.area(id) as f64);
                }
            }
            let n = areas.len() as f64;
            let m = areas.iter().sum::<f64>() / n;
            let sd = (areas.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            sum += sd / m;
        }
        sum / 4.0
    };
    let (mono, poly) = (cv(0.0), cv(0.5));
    assert!(
        poly > 2.0 * mono,
        "CV {poly:.3} at dispersity 0.5 vs {mono:.3} at 0"
    );
    assert!((0.3..0.8).contains(&poly), "CV {poly:.3}");
}

/// The bucket search of the (power-)Voronoi labelling finds the same nearest seed as checking
/// every seed, with weights as large as the dispersity gives and without.
#[test]
fn weighted_voronoi_labels_match_brute_force() {
    use froth::init::seeds::{lognormal_weights, nearest_seed_labels, voronoi_seeds};
    use rand::SeedableRng;
    let (w, h) = (90usize, 70usize);
    for (k, periodic_y) in [(1u64, true), (2, false)] {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(k);
        let seeds = voronoi_seeds(80, w, h, periodic_y, &mut rng);
        let weights = lognormal_weights(seeds.len(), w * h, 1.5, &mut rng);
        let mask = vec![false; w * h];
        for wt in [None, Some(weights.as_slice())] {
            let got = nearest_seed_labels(&seeds, wt, w, h, periodic_y, &mask, 0, 1);
            for y in 0..h {
                for x in 0..w {
                    let p = (x as f64 + 0.5, y as f64 + 0.5);
                    let power = |i: usize| {
                        let mut dx = (p.0 - seeds[i].0).abs();
                        dx = dx.min(w as f64 - dx);
                        let mut dy = (p.1 - seeds[i].1).abs();
                        if periodic_y {
                            dy = dy.min(h as f64 - dy);
                        }
                        dx * dx + dy * dy - wt.map_or(0.0, |v| v[i])
                    };
                    let best = (0..seeds.len())
                        .min_by(|&a, &b| power(a).total_cmp(&power(b)).then(a.cmp(&b)))
                        .unwrap();
                    assert_eq!(got[y * w + x], best as u32 + 1, "site ({x}, {y})");
                }
            }
        }
    }
}

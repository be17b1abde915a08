//! The 3D growth law's sign on real runs (issue 25): in a dry 3D foam coarsening at T = 0,
//! bubbles with many faces grow and those with few shrink — Glazier's line
//! dV^{2/3}/dt = k·(F − F₀) has k > 0, over several seeds, each by more than 3 SE.

use std::path::Path;
use std::process::Command;

use froth::measure::solid::SolidCell;
use froth::measure::solid_growth::{glazier_fit, growth_rates};

fn cells(path: &Path) -> Vec<SolidCell> {
    csv::Reader::from_path(path)
        .unwrap()
        .deserialize()
        .map(|r| r.unwrap())
        .collect()
}

/// 240 Voronoi bubbles of 267 sites on 40³ periodic sites, dry (no volume constraint), kept
/// whole, the energy on the 26 neighbours, T = 0; measured at MCS 60 and 120.
const CONFIG: &str = r#"
[model]
boundary_y = "periodic"
lambda_bubble = 0.0
connectivity = true
neighbor_order = 3
[foam]
init = "voronoi"
width = 40
height = 40
depth = 40
bubbles = 240
relax_mcs = 0
[cavity]
area_ratio = 0.0
[protocol]
kind = "coarsening"
temperature = 0.0
mcs = 120
measurements = 2
spacing = "even"
"#;

#[test]
fn bubbles_with_many_faces_grow_over_several_seeds() {
    let tmp = tempfile::tempdir().unwrap();
    for seed in 1..=4u64 {
        let out = tmp.path().join(format!("s{seed}"));
        let config = tmp.path().join(format!("s{seed}.toml"));
        std::fs::write(&config, CONFIG).unwrap();
        let status = Command::new(env!("CARGO_BIN_EXE_froth"))
            .args(["run", "--seed", &seed.to_string(), "--out"])
            .arg(&out)
            .arg(&config)
            .stderr(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success(), "seed {seed}");
        // MCS 60 → 120: past the Voronoi start's first relaxation.
        let snaps = out.join("snapshots");
        let before = cells(&snaps.join("cells_60.csv"));
        let after = cells(&snaps.join("cells_120.csv"));
        let is_bubble: Vec<bool> = (0..=240).map(|id| id > 0).collect();
        let rates = growth_rates(&before, &after, &is_bubble, 60.0);
        let g = glazier_fit(&rates).unwrap();
        eprintln!(
            "seed {seed}: {} bubbles, k = {:.4} ± {:.4}, F0 = {:.2} ± {:.2}",
            g.n, g.k, g.k_stderr, g.f0, g.f0_stderr
        );
        assert!(g.k > 3.0 * g.k_stderr, "seed {seed}: {g:?}");
    }
}

#[test]
fn froth_plot_draws_a_3d_runs_slices_depth_animations_and_coarsening_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(
        &config,
        CONFIG
            .replace("width = 40", "width = 24")
            .replace("height = 40", "height = 20")
            .replace("depth = 40", "depth = 16")
            .replace("bubbles = 240", "bubbles = 40")
            .replace("mcs = 120", "mcs = 20"),
    )
    .unwrap();
    let run = tmp.path().join("run");
    let froth = || Command::new(env!("CARGO_BIN_EXE_froth"));
    let ok = froth()
        .args(["run", "--out"])
        .arg(&run)
        .arg(&config)
        .stderr(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(ok.success());
    let plots = tmp.path().join("plots");
    let ok = froth()
        .arg("plot")
        .arg(&run)
        .arg("--out")
        .arg(&plots)
        .status()
        .unwrap();
    assert!(ok.success());
    for mcs in [0, 10, 20] {
        for f in [
            format!("slices_{mcs}.png"),
            format!("slices_{mcs}.svg"),
            format!("depth_{mcs}.gif"),
        ] {
            assert!(plots.join(&f).is_file(), "{f}");
        }
        // One GIF frame per z.
        let gif = std::fs::read(plots.join(format!("depth_{mcs}.gif"))).unwrap();
        let mut d = gif::DecodeOptions::new()
            .read_info(std::io::Cursor::new(gif))
            .unwrap();
        let mut frames = 0;
        while d.read_next_frame().unwrap().is_some() {
            frames += 1;
        }
        assert_eq!(frames, 16);
    }
    for f in ["coarsening3d.png", "coarsening3d.svg", "coarsening3d.csv"] {
        assert!(plots.join(f).is_file(), "{f}");
    }
    let analysis: serde_json::Value =
        serde_json::from_slice(&std::fs::read(plots.join("analysis3d.json")).unwrap()).unwrap();
    let snaps = analysis["snapshots"].as_array().unwrap();
    assert_eq!(snaps.len(), 3);
    assert_eq!(snaps[0]["bubbles"], 40);
    assert_eq!(snaps[0]["volume_mean"], 24.0 * 20.0 * 16.0 / 40.0);
    assert!(analysis["last_interval"]["glazier"]["k"].is_number());
}

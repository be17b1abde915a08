//! The 3D lattice, energy, engine and run (docs/3d.md): ΔH of every term against a full
//! recomputation on random 3D lattices (a contact matrix over three types and the wall,
//! volume, surface, force; every stencil order 1..7; periodic and walled axes), a cube's
//! volume and surface exact in the energy, the skip sampler's boundary sites exact and its
//! chain the naive one's (within 3 standard errors over 8 seeds), the same seed giving the
//! same bytes, byte-identical resume after stopping after every MCS, a bcc start of 14-faced
//! cells, and bad input refused in one line with exit code 2.

mod common;
use common::mean_se;

use std::path::{Path, PathBuf};
use std::process::Command;

use froth::cells::{kind, Cells};
use froth::engine::{Sampler, Simulation3};
use froth::experiment::{Hooks, Outcome, Progress};
use froth::hamiltonian::{AreaConstraint, Hamiltonian3, Surface3};
use froth::init::solid::prepare3;
use froth::lattice::{Box3, Grid3, Neighborhood3, FACE_OFFSETS};
use froth::{Config, Stop};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

const PERIODICITIES: [[bool; 3]; 4] = [
    [true, true, true],
    [false, false, false],
    [true, false, true],
    [false, true, false],
];

/// The terms a random lattice's energy has.
#[derive(Clone, Copy)]
struct Terms {
    contact: bool,
    volume: bool,
    surface: bool,
    force: bool,
}

/// A random lattice of `n` cells (cell 0 the medium, the others of types 1..=3) with random
/// J (the wall's row too), λ_V, V_t, λ_S, S_t and forces, as `terms` asks.
fn random_sim(shape: Box3, order: usize, n: u32, terms: Terms, seed: u64) -> Simulation3 {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let ids: Vec<u32> = (0..shape.sites()).map(|_| rng.random_range(0..n)).collect();
    let mut kinds = vec![0u8; n as usize];
    for k in kinds.iter_mut().skip(1) {
        *k = rng.random_range(1..=3);
    }
    let targets: Vec<f64> = (0..n).map(|_| rng.random_range(1.0..40.0)).collect();
    let cells = Cells::new(kinds, targets);
    let mut j = [[0.0; kind::COUNT]; kind::COUNT];
    let used = [0usize, 1, 2, 3, kind::WALL as usize];
    if terms.contact {
        for (a, &ka) in used.iter().enumerate() {
            for &kb in &used[a..] {
                let v = rng.random_range(0.0..4.0);
                j[ka][kb] = v;
                j[kb][ka] = v;
            }
        }
    }
    let mut lambda = [0.0; kind::COUNT];
    let mut s_lambda = [0.0; kind::COUNT];
    let mut s_target = [0.0; kind::COUNT];
    let mut force = [[0.0; 3]; kind::COUNT];
    for k in 0..4 {
        if terms.volume {
            lambda[k] = rng.random_range(0.0..2.0);
        }
        s_lambda[k] = rng.random_range(0.0..0.5);
        s_target[k] = rng.random_range(0.0..200.0);
        force[k] = [0, 1, 2].map(|_| rng.random_range(-2.0..2.0));
    }
    let grid = Grid3::from_ids(shape, 2, cells.wall_id(), &ids);
    let stencil = Neighborhood3::new(order).unwrap();
    let mut h = Hamiltonian3::new(j, stencil, AreaConstraint::new(lambda), &grid);
    if terms.surface {
        h.surface = Some(Surface3 {
            lambda: s_lambda,
            target: s_target,
        });
    }
    if terms.force {
        h.force = Some(force);
    }
    Simulation3::new(grid, cells, h, Neighborhood3::new(1).unwrap(), seed)
}

fn shape(periodic: [bool; 3]) -> Box3 {
    Box3 {
        width: 6,
        height: 7,
        depth: 8,
        periodic,
    }
}

#[test]
fn delta_h_is_the_change_of_the_recomputed_energy_for_every_term_order_and_boundary() {
    let all = Terms {
        contact: true,
        volume: true,
        surface: true,
        force: false,
    };
    let alone = [
        Terms {
            volume: false,
            surface: false,
            ..all
        },
        Terms {
            contact: false,
            surface: false,
            ..all
        },
        Terms {
            contact: false,
            volume: false,
            ..all
        },
        all,
    ];
    let mut checked = 0;
    for order in 1..=7 {
        for (p, &periodic) in PERIODICITIES.iter().enumerate() {
            for (t, &terms) in alone.iter().enumerate() {
                let s = shape(periodic);
                let seed = (order * 100 + p * 10 + t) as u64;
                let mut sim = random_sim(s, order, 9, terms, seed);
                let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed + 1);
                for _ in 0..25 {
                    let i = rng.random_range(0..s.sites());
                    let (x, y, z) = s.coords(i);
                    let old = sim.grid.get(x, y, z);
                    let new = (old + rng.random_range(1..9)) % 9;
                    let idx = sim.grid.index(x, y, z);
                    let dh = sim
                        .hamiltonian
                        .delta_h(sim.grid.raw(), &sim.cells, idx, old, new);
                    let before = sim.resync_energy();
                    sim.force_set(x, y, z, new);
                    let tracked = sim.energy();
                    let after = sim.resync_energy();
                    let scale = 1.0 + before.abs();
                    assert!(
                        (after - before - dh).abs() < 1e-9 * scale,
                        "order {order}, periodic {periodic:?}, term set {t}: ΔH {dh}, recomputed {}",
                        after - before
                    );
                    assert!((tracked - after).abs() < 1e-9 * scale);
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 7 * 4 * 4 * 25);
}

/// The force term's ΔH by its definition, from the box's own neighbour rule.
fn force_delta(sim: &Simulation3, f: &[[f64; 3]], at: (usize, usize, usize), new: u32) -> f64 {
    let s = sim.shape();
    let old = sim.grid.get(at.0, at.1, at.2);
    let ids = sim.grid.interior();
    let (fo, fn_) = (
        f[sim.cells.kind(old) as usize],
        f[sim.cells.kind(new) as usize],
    );
    let mut dh = 0.0;
    for &d in &FACE_OFFSETS {
        let Some(j) = s.offset(at.0, at.1, at.2, d) else {
            continue;
        };
        let dv = [d.0 as f64, d.1 as f64, d.2 as f64];
        let dot = |v: [f64; 3]| v[0] * dv[0] + v[1] * dv[1] + v[2] * dv[2];
        if ids[j] != new {
            dh -= dot(fn_);
        }
        if ids[j] != old {
            dh += dot(fo);
        }
    }
    dh
}

#[test]
fn the_force_term_is_the_pixel_based_external_potential_on_every_boundary() {
    let terms = Terms {
        contact: false,
        volume: false,
        surface: false,
        force: true,
    };
    for (p, &periodic) in PERIODICITIES.iter().enumerate() {
        let s = shape(periodic);
        let sim = random_sim(s, 2, 7, terms, 50 + p as u64);
        let f = sim.hamiltonian.force.unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(p as u64);
        let mut nonzero = 0;
        for _ in 0..200 {
            let i = rng.random_range(0..s.sites());
            let (x, y, z) = s.coords(i);
            let old = sim.grid.get(x, y, z);
            let new = (old + rng.random_range(1..7)) % 7;
            let idx = sim.grid.index(x, y, z);
            let dh = sim
                .hamiltonian
                .delta_h(sim.grid.raw(), &sim.cells, idx, old, new);
            let want = force_delta(&sim, &f, (x, y, z), new);
            assert!((dh - want).abs() < 1e-12, "{periodic:?}: {dh} vs {want}");
            nonzero += usize::from(dh != 0.0);
        }
        assert!(nonzero > 150, "the force acts");
    }
}

#[test]
fn the_dynamics_keep_volumes_surfaces_and_energy_exact_with_both_samplers() {
    let all = Terms {
        contact: true,
        volume: true,
        surface: true,
        force: false,
    };
    for (p, &periodic) in PERIODICITIES.iter().enumerate() {
        for sampler in [Sampler::Naive, Sampler::Skip] {
            let mut sim = random_sim(shape(periodic), 3, 6, all, 70 + p as u64);
            sim.sampler = sampler;
            for t in [3.0, 0.0, 1.5] {
                sim.run_mcs(4, t);
                assert!(sim.boundary_is_exact(), "{periodic:?} {sampler:?} T = {t}");
            }
            assert!(sim.stats.accepted > 0);
            let tracked = sim.energy();
            let kept_surfaces = sim.cells.perimeters().to_vec();
            let kept_volumes = sim.cells.areas().to_vec();
            let full = sim.resync_energy();
            assert!(
                (tracked - full).abs() < 1e-8 * full.abs(),
                "{periodic:?} {sampler:?}: tracked {tracked}, recomputed {full}"
            );
            assert_eq!(kept_surfaces, sim.cells.perimeters());
            assert_eq!(kept_volumes, sim.cells.areas());
        }
    }
}

/// Unlike stencil pairs between a k-cube and the rest: Σ over the full stencil of
/// k³ − Π(k − |dᵢ|) (the sites of the cube whose neighbour at d lies outside it).
fn cube_surface(order: usize, k: i64) -> i64 {
    Neighborhood3::new(order)
        .unwrap()
        .offsets()
        .iter()
        .map(|&(x, y, z)| {
            k.pow(3) - (k - x.abs() as i64) * (k - y.abs() as i64) * (k - z.abs() as i64)
        })
        .sum()
}

#[test]
fn a_cubes_volume_and_surface_are_exact_in_the_energy() {
    for order in 1..=7 {
        // A 4-cube in a periodic 12³ medium.
        let s = Box3 {
            width: 12,
            height: 12,
            depth: 12,
            periodic: [true; 3],
        };
        let ids: Vec<u32> = (0..s.sites())
            .map(|i| {
                let (x, y, z) = s.coords(i);
                u32::from((3..7).contains(&x) && (5..9).contains(&y) && (2..6).contains(&z))
            })
            .collect();
        let cells = Cells::new(vec![kind::MEDIUM, kind::BUBBLE], vec![0.0, 50.0]);
        let grid = Grid3::from_ids(s, 2, cells.wall_id(), &ids);
        let mut j = [[0.0; kind::COUNT]; kind::COUNT];
        j[0][1] = 3.0;
        j[1][0] = 3.0;
        let mut lambda = [0.0; kind::COUNT];
        lambda[1] = 2.0;
        let mut h = Hamiltonian3::new(
            j,
            Neighborhood3::new(order).unwrap(),
            AreaConstraint::new(lambda),
            &grid,
        );
        let (mut sl, mut st) = ([0.0; kind::COUNT], [0.0; kind::COUNT]);
        sl[1] = 0.5;
        st[1] = 100.0;
        h.surface = Some(Surface3 {
            lambda: sl,
            target: st,
        });
        let sim = Simulation3::new(grid, cells, h, Neighborhood3::new(1).unwrap(), 1);
        let p = cube_surface(order, 4);
        assert_eq!(sim.cells.area(1), 64);
        assert_eq!(sim.cells.perimeter(1), p, "order {order}");
        assert_eq!(sim.cells.perimeter(0), p);
        if order == 1 {
            assert_eq!(p, 6 * 16, "6k² faces");
        }
        let want =
            3.0 * p as f64 + 2.0 * (64.0f64 - 50.0).powi(2) + 0.5 * (p as f64 - 100.0).powi(2);
        assert_eq!(sim.energy(), want, "order {order}");

        // A 5-cube filling a walled box: every stencil pair reaching out is a wall pair.
        let s = Box3 {
            width: 5,
            height: 5,
            depth: 5,
            periodic: [false; 3],
        };
        let cells = Cells::new(vec![kind::MEDIUM, kind::BUBBLE], vec![0.0, 125.0]);
        let ids = vec![1u32; s.sites()];
        let grid = Grid3::from_ids(s, 2, cells.wall_id(), &ids);
        let mut j = [[0.0; kind::COUNT]; kind::COUNT];
        j[1][kind::WALL as usize] = 1.5;
        j[kind::WALL as usize][1] = 1.5;
        let mut h = Hamiltonian3::new(
            j,
            Neighborhood3::new(order).unwrap(),
            AreaConstraint::new([0.0; kind::COUNT]),
            &grid,
        );
        h.surface = Some(Surface3 {
            lambda: [0.0; kind::COUNT],
            target: [0.0; kind::COUNT],
        });
        let sim = Simulation3::new(grid, cells, h, Neighborhood3::new(1).unwrap(), 1);
        let p = cube_surface(order, 5);
        assert_eq!(sim.cells.perimeter(1), p, "walled, order {order}");
        assert_eq!(sim.energy(), 1.5 * p as f64, "walled, order {order}");
    }
}

/// A small 3D config: a Voronoi foam of 64-site bubbles on 16³, its y faces walls.
fn small_3d(extra: &str) -> Config {
    let cavity = if extra.contains("[cavity]") {
        ""
    } else {
        "[cavity]\narea_ratio = 0.0\n"
    };
    let text = format!(
        "[model]\nneighbor_order = 3\nlambda_bubble = 1.0\n[foam]\ninit = \"voronoi\"\nwidth = 16\nheight = 16\ndepth = 16\nbubble_area = 64\nrelax_mcs = 5\n{cavity}{extra}"
    );
    Config::from_toml_str(&text, "t.toml", None).unwrap()
}

#[test]
fn skip_runs_the_naive_chain() {
    // From one healed start, 8 seeds of each sampler for 12 MCS at T = 2: the energy and the
    // number of accepted copies per attempt agree within 3 standard errors.
    let cfg = small_3d("");
    let start = prepare3(&cfg).unwrap();
    let mut out: [Vec<[f64; 2]>; 2] = [Vec::new(), Vec::new()];
    for (s, sampler) in [Sampler::Naive, Sampler::Skip].into_iter().enumerate() {
        for seed in 0..8u64 {
            let mut sim = start.clone();
            sim.sampler = sampler;
            sim.rng = Xoshiro256PlusPlus::seed_from_u64(1000 + seed);
            sim.run_mcs(12, 2.0);
            assert!(sim.boundary_is_exact());
            let e = sim.correct_energy();
            out[s].push([e, sim.stats.accepted as f64 / sim.stats.attempts as f64]);
        }
    }
    for (q, name) in ["energy", "acceptance"].iter().enumerate() {
        let a: Vec<f64> = out[0].iter().map(|r| r[q]).collect();
        let b: Vec<f64> = out[1].iter().map(|r| r[q]).collect();
        let ((ma, sa), (mb, sb)) = (mean_se(&a), mean_se(&b));
        let z = (ma - mb) / (sa * sa + sb * sb).sqrt();
        assert!(
            z.abs() < 3.0,
            "{name}: naive {ma} ± {sa}, skip {mb} ± {sb} ({z:.2} SE)"
        );
        assert!(sa > 0.0 && sb > 0.0, "{name} varies with the seed");
    }
    // And the start itself moved: the energy fell from the healed start's.
    let e0 = start.recompute_energy();
    assert!(out[0].iter().all(|r| r[0] != e0));
}

#[test]
fn a_bcc_start_has_fourteen_faces_a_cell() {
    // Cubes of 2·256 = 8³ sites: 4 per axis of 32, periodic: the Kelvin packing (with an even
    // cube side no site is equidistant from two seeds).
    let cfg = Config::from_toml_str(
        "[model]\nboundary_y = \"periodic\"\nlambda_bubble = 0.0\n[foam]\ninit = \"bcc\"\nwidth = 32\nheight = 32\ndepth = 32\nbubble_area = 256\nrelax_mcs = 0\n[cavity]\narea_ratio = 0.0",
        "t.toml",
        None,
    )
    .unwrap();
    let exp = froth::experiment::solid::Experiment3::new(&cfg).unwrap();
    let cells = exp.solid_cells();
    let bubbles: Vec<_> = cells.iter().filter(|c| c.id > 0).collect();
    assert_eq!(bubbles.len(), 128);
    for c in &bubbles {
        assert!(c.faces == 14 && c.volume == 256, "{c:?}");
    }
    assert_eq!(exp.first.faces_mean, 14.0);
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("froth-three-d-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Every file of a run directory but `meta.json` (wall-clock), by path.
fn files(root: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().unwrap() != "meta.json" && p.file_name().unwrap() != ".lock" {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

fn run_quietly(cfg: &Config, dir: &Path, stop: &Stop) -> Outcome {
    let mut quiet = |_: &Progress| {};
    froth::experiment::run(
        cfg,
        dir,
        Hooks {
            on_progress: &mut quiet,
            stop,
        },
    )
    .unwrap()
}

fn resume_quietly(dir: &Path, stop: &Stop) -> Outcome {
    let mut quiet = |_: &Progress| {};
    froth::experiment::resume(
        dir,
        Hooks {
            on_progress: &mut quiet,
            stop,
        },
    )
    .unwrap()
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_another_seed_others() {
    let cfg = small_3d("[protocol]\nkind = \"coarsening\"\ntemperature = 1.0\nmcs = 20\nmeasurements = 3\nfirst_mcs = 5\n[engine]\nsampler = \"skip\"");
    let (a, b, c) = (scratch("same-a"), scratch("same-b"), scratch("same-c"));
    run_quietly(&cfg, &a, &Stop::new());
    run_quietly(&cfg, &b, &Stop::new());
    let mut other = cfg.clone();
    other.seed = 2;
    run_quietly(&other, &c, &Stop::new());
    let (fa, fb, fc) = (files(&a), files(&b), files(&c));
    assert!(fa.iter().any(|(p, _)| p == "snapshots/lattice_20.npy"));
    assert_eq!(fa, fb);
    let ts = |f: &[(String, Vec<u8>)]| {
        f.iter()
            .find(|(p, _)| p == "timeseries.csv")
            .unwrap()
            .1
            .clone()
    };
    assert_ne!(ts(&fa), ts(&fc));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["dimensions"], 3);
    assert_eq!(summary["depth"], 16);
    // The lattice is uint32 (D, H, W).
    let npy = std::fs::read(a.join("snapshots/lattice_0.npy")).unwrap();
    let header = String::from_utf8_lossy(&npy[10..80]);
    assert!(
        header.contains("'shape': (16, 16, 16") && header.contains("<u4"),
        "{header}"
    );
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_3d_run_stopped_after_every_mcs_and_resumed_is_byte_identical() {
    // Steady shear of sliding planes, then a hold, with the skip sampler (its boundary sites
    // are in the checkpoint), and shear cycles with the naive one.
    let stages = small_3d(
        "[engine]\nsampler = \"skip\"\n[protocol]\nkind = \"stages\"\ntemperature = 0.8\nstages = [\n  { do = \"shear\", rate = 0.01, mcs = 12, measure_every = 4 },\n  { do = \"snapshot\" },\n  { do = \"hold\", mcs = 6, measure_every = 3 },\n]",
    );
    let cycles = small_3d("[cavity]\narea_ratio = 4.0\naspect = 1.0\n[protocol]\ncycles = 1\nhot_mcs = 2\ncold_mcs = 2\nmax_angle_deg = 9.0");
    for (name, cfg) in [("stages", stages), ("cycles", cycles)] {
        let whole = scratch(&format!("{name}-whole"));
        let split = scratch(&format!("{name}-split"));
        assert!(matches!(
            run_quietly(&cfg, &whole, &Stop::new()),
            Outcome::Complete3(_)
        ));
        let now = Stop::new();
        now.request_now();
        let mut outcome = run_quietly(&cfg, &split, &now);
        let (mut sessions, mut inside) = (1, 0);
        while let Outcome::Interrupted {
            mcs_into_substep, ..
        } = outcome
        {
            inside += usize::from(mcs_into_substep > 0);
            outcome = resume_quietly(&split, &now);
            sessions += 1;
        }
        assert!(matches!(outcome, Outcome::Complete3(_)), "{outcome:?}");
        assert!(
            sessions >= 10 && inside >= 5,
            "{name}: {sessions} sessions, {inside} inside a step"
        );
        let (fw, fs) = (files(&whole), files(&split));
        assert_eq!(fw.len(), fs.len(), "{name}");
        for ((pw, bw), (ps, bs)) in fw.iter().zip(&fs) {
            assert_eq!(pw, ps);
            assert!(bw == bs, "{name}: {pw} differs after resuming");
        }
        let strain: f64 = std::fs::read_to_string(whole.join("summary.json"))
            .unwrap()
            .lines()
            .find(|l| l.contains("strain_final"))
            .and_then(|l| l.split(':').nth(1))
            .map(|v| v.trim().trim_end_matches(',').parse().unwrap())
            .unwrap();
        if name == "stages" {
            assert!(
                (strain - 0.12).abs() < 1e-12,
                "12 MCS at rate 0.01: {strain}"
            );
        }
        let _ = std::fs::remove_dir_all(whole);
        let _ = std::fs::remove_dir_all(split);
    }
}

#[test]
fn bad_3d_input_is_one_line_with_exit_code_2_and_nothing_written() {
    for args in [
        vec!["--set", "model.boundary_z=\"walls\""],
        vec!["--set", "model.boundary_x=\"walls\""],
        vec!["--set", "foam.init=\"cubic\""],
        vec![
            "--set",
            "foam.depth=16",
            "--set",
            "foam.width=16",
            "--set",
            "foam.height=16",
            "--set",
            "foam.init=\"hexagonal\"",
        ],
        vec![
            "--set",
            "foam.depth=1024",
            "--set",
            "foam.width=2048",
            "--set",
            "foam.height=1024",
        ],
    ] {
        let out = scratch("bad");
        let o = Command::new(env!("CARGO_BIN_EXE_froth"))
            .arg("run")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

//! Sweeps: grid expansion, seeds, resume after interruption, and shards that add up to the
//! whole sweep with no run twice.

use froth::Stop;
use std::collections::BTreeSet;
use std::path::Path;

use froth::experiment::output::is_complete;
use froth::sweep::{aggregate, execute, merge_shards, Shard, SweepSpec};

const SWEEP: &str = r#"
replicates = 2
seed = 11
[set]
"protocol.cycles" = 1
"protocol.hot_mcs" = 5
"protocol.cold_mcs" = 5
foam = { bubbles_x = 6, bubbles_y = 6, bubble_area = 30 }
"cavity.area_ratio" = 3
[grid]
"protocol.max_angle_deg" = [9, 18, 27]
cavity.shape = ["ellipse", "rectangle"]
"#;

fn spec() -> SweepSpec {
    SweepSpec::from_toml_str(SWEEP, "s.toml", None).unwrap()
}

#[test]
fn the_grid_is_every_combination_times_replicates_with_distinct_seeds() {
    let runs = spec().runs().unwrap();
    assert_eq!(runs.len(), 3 * 2 * 2);
    let names: BTreeSet<_> = runs.iter().map(|r| r.name.clone()).collect();
    let seeds: BTreeSet<_> = runs.iter().map(|r| r.config.seed).collect();
    assert_eq!((names.len(), seeds.len()), (12, 12));
    let mut combos = BTreeSet::new();
    for r in &runs {
        assert_eq!(r.config.protocol.cycles, 1);
        assert_eq!(r.config.foam.bubble_area, 30);
        assert_eq!(r.index, r.point * 2 + r.replicate);
        combos.insert((
            r.config.protocol.max_angle_deg.to_bits(),
            format!("{:?}", r.config.cavity.shape),
        ));
        // The run's seed comes from the sweep's seed and the run's index only.
        assert_eq!(r.config.seed, froth::sweep::run_seed(11, r.index));
    }
    assert_eq!(combos.len(), 6);
    // Same file, same runs.
    assert_eq!(spec().runs().unwrap(), runs);
}

#[test]
fn bad_sweep_keys_name_the_file_and_key() {
    let cases = [
        (
            "[grid]\n\"protocol.max_angel_deg\" = [9.0]\n",
            "grid.protocol.max_angel_deg",
        ),
        (
            "[grid]\n\"protocol.max_angle_deg\" = 9.0\n",
            "grid.protocol.max_angle_deg",
        ),
        (
            "[grid]\n\"protocol.max_angle_deg\" = [9.0, 50.0]\n",
            "protocol.max_angle_deg",
        ),
        ("[set]\nseed = 3\n", "set.seed"),
        ("replicates = 0\n", "replicates"),
        ("replicate = 3\n", "(document)"),
    ];
    for (text, key) in cases {
        let e = SweepSpec::from_toml_str(text, "bad.toml", None).unwrap_err();
        let msg = e.to_string();
        assert!(e.is_bad_input(), "{msg}");
        assert!(msg.starts_with("bad.toml"), "{msg}");
        assert!(
            msg.contains(&format!("`{key}`")),
            "expected key {key}: {msg}"
        );
    }
}

fn complete_names(out: &Path) -> BTreeSet<String> {
    std::fs::read_dir(out.join("runs"))
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| is_complete(&e.path()))
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn shards_partition_the_sweep_and_merge_into_the_whole() {
    let s = spec();
    let runs = s.runs().unwrap();
    let stop = Stop::new();
    let tmp = tempfile::tempdir().unwrap();
    let mut seen = BTreeSet::new();
    let mut shard_dirs = Vec::new();
    for i in 1..=3 {
        let out = tmp.path().join(format!("shard{i}"));
        let shard = Shard { index: i, count: 3 };
        let report = execute(&runs, &out, shard, 2, &stop, &|_, _, _, _| {}).unwrap();
        let names = complete_names(&out);
        assert_eq!(report.finished, names.len());
        for n in &names {
            assert!(seen.insert(n.clone()), "run {n} ran in two shards");
        }
        shard_dirs.push(out);
    }
    let all: BTreeSet<_> = runs.iter().map(|r| r.name.clone()).collect();
    assert_eq!(seen, all, "the shards together are the whole sweep");

    let merged = tmp.path().join("merged");
    let dirs: Vec<&Path> = shard_dirs.iter().map(|p| p.as_path()).collect();
    assert_eq!(merge_shards(&runs, &dirs, &merged).unwrap(), 12);
    let completeness = aggregate(&runs, &s.keys(), &merged).unwrap();
    assert_eq!(completeness.runs_complete, 12);
    let groups = std::fs::read_to_string(merged.join("groups.csv")).unwrap();
    assert_eq!(groups.lines().count(), 1 + 6);
    assert!(groups
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(3) == Some("2")));
    let sweep = std::fs::read_to_string(merged.join("sweep.csv")).unwrap();
    assert_eq!(sweep.lines().count(), 1 + 12);
    // Merging again copies nothing.
    assert_eq!(merge_shards(&runs, &dirs, &merged).unwrap(), 0);
    "shard".parse::<Shard>().unwrap_err();
    "0/3".parse::<Shard>().unwrap_err();
    "4/3".parse::<Shard>().unwrap_err();
    assert_eq!(
        "2/3".parse::<Shard>().unwrap(),
        Shard { index: 2, count: 3 }
    );
}

#[test]
fn a_rerun_skips_complete_runs_and_finishes_the_rest_identically() {
    let runs = spec().runs().unwrap();
    let stop = Stop::new();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let first = execute(&runs, &out, Shard::WHOLE, 2, &stop, &|_, _, _, _| {}).unwrap();
    assert_eq!((first.finished, first.skipped), (12, 0));
    let run_a = out.join("runs").join(&runs[3].name);
    let reference = std::fs::read(run_a.join("timeseries.csv")).unwrap();
    // An interrupted run: not marked complete (its meta.json gone, as if killed before).
    std::fs::remove_file(run_a.join("meta.json")).unwrap();
    std::fs::remove_file(run_a.join("timeseries.csv")).unwrap();
    // A run killed before it wrote its config.
    let run_b = out.join("runs").join(&runs[7].name);
    std::fs::remove_dir_all(&run_b).unwrap();
    std::fs::create_dir_all(run_b.join("snapshots")).unwrap();
    let second = execute(&runs, &out, Shard::WHOLE, 2, &stop, &|_, _, _, _| {}).unwrap();
    assert_eq!((second.finished, second.skipped), (2, 10));
    assert_eq!(
        std::fs::read(run_a.join("timeseries.csv")).unwrap(),
        reference
    );
    assert!(is_complete(&run_b));
    let third = execute(&runs, &out, Shard::WHOLE, 1, &stop, &|_, _, _, _| {}).unwrap();
    assert_eq!((third.finished, third.skipped), (0, 12));

    // A sweep file changed under a finished run is refused, not silently mixed.
    let mut changed = runs.clone();
    changed[0].config.protocol.hot_mcs = 6;
    let e = execute(&changed, &out, Shard::WHOLE, 1, &stop, &|_, _, _, _| {}).unwrap_err();
    assert!(e.to_string().contains("differs"), "{e}");

    // Comments of a run's config.toml (they change with froth's version) are not values.
    let cfg = out.join("runs").join(&runs[0].name).join("config.toml");
    let text = std::fs::read_to_string(&cfg).unwrap();
    std::fs::write(
        &cfg,
        format!("# an older froth's comment\n{}", text.replace("# ", "#  ")),
    )
    .unwrap();
    let fourth = execute(&runs, &out, Shard::WHOLE, 1, &stop, &|_, _, _, _| {}).unwrap();
    assert_eq!((fourth.finished, fourth.skipped), (0, 12));
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Shards finish their runs and aggregate at the same moments, in every interleaving the
/// scheduler picks: the tables left at the end always hold every run, because each
/// aggregation reads the runs only once it has the directory to itself.
#[test]
fn aggregations_racing_each_other_leave_the_complete_tables() {
    let s = spec();
    let runs = s.runs().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    execute(
        &runs,
        &full,
        Shard::WHOLE,
        2,
        &Stop::new(),
        &|_, _, _, _| {},
    )
    .unwrap();
    aggregate(&runs, &s.keys(), &full).unwrap();
    let expected = std::fs::read_to_string(full.join("sweep.csv")).unwrap();
    for round in 0..10 {
        let out = tmp.path().join(format!("race{round}"));
        std::fs::create_dir_all(out.join("runs")).unwrap();
        std::thread::scope(|scope| {
            for run in &runs {
                let (out, full, runs, keys) = (&out, &full, &runs, s.keys());
                scope.spawn(move || {
                    // The run completes (appears whole, as a rename) then its shard aggregates.
                    let staged = out.join(format!(".{}", run.name));
                    copy_dir(&full.join("runs").join(&run.name), &staged);
                    std::fs::rename(&staged, out.join("runs").join(&run.name)).unwrap();
                    aggregate(runs, &keys, out).unwrap();
                });
            }
        });
        assert_eq!(
            std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
            expected,
            "round {round}: the last aggregation missed a run"
        );
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("sweep.json")).unwrap()).unwrap();
        assert_eq!(json["runs_complete"], 12);
        assert_eq!(json["runs_missing"], serde_json::json!([]));
    }
}

#[test]
fn a_sweep_of_3d_runs_runs_them_and_reports_their_quantities() {
    let text = r#"
replicates = 2
seed = 5
[set]
"model.boundary_y" = "periodic"
"model.neighbor_order" = 3
"model.lambda_bubble" = 0.0
"foam.init" = "voronoi"
"foam.width" = 16
"foam.height" = 16
"foam.depth" = 12
"foam.bubbles" = 60
"foam.bubble_area" = 50
"foam.relax_mcs" = 0
"cavity.area_ratio" = 0.0
"protocol.kind" = "coarsening"
"protocol.mcs" = 30
"protocol.measurements" = 2
"output.snapshot_every" = 0
[grid]
"protocol.temperature" = [0.5, 1.0]
"#;
    let runs = SweepSpec::from_toml_str(text, "s3.toml", None)
        .unwrap()
        .runs()
        .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let report = execute(&runs, &out, Shard::WHOLE, 2, &Stop::new(), &|_, _, _, _| {}).unwrap();
    assert_eq!(report.finished, 4);
    let done = aggregate(&runs, &["protocol.temperature".to_string()], &out).unwrap();
    assert_eq!(done.runs_complete, 4);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"faces_mean_final") && !header.contains(&"tau_mcs"));
    let col = header.iter().position(|&h| h == "bubbles_final").unwrap();
    for (line, run) in csv.lines().skip(1).zip(&runs) {
        // Each row is its run's summary.json: 3D, fewer bubbles than it started with.
        let summary: serde_json::Value = serde_json::from_slice(
            &std::fs::read(out.join("runs").join(&run.name).join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(summary["dimensions"], 3);
        let bubbles: u64 = line.split(',').nth(col).unwrap().parse().unwrap();
        assert_eq!(Some(bubbles), summary["bubbles_final"].as_u64());
        assert!(bubbles < 60);
    }
}

/// A sweep of more runs than [`froth::bounds::SWEEP_RUNS`] is refused before its grid is
/// expanded (6 keys of 30 values used to abort the process allocating 8.6 GB), naming the
/// count; one at the bound is accepted as far as the count goes.
#[test]
fn a_sweep_of_too_many_runs_is_refused_before_it_is_expanded() {
    let values = (0..1000)
        .map(|i| (9.0 + i as f64 * 1e-3).to_string())
        .collect::<Vec<_>>();
    let sweep = |replicates: u32| {
        format!(
            "replicates = {replicates}\n[grid]\n\"protocol.max_angle_deg\" = [{}]\n",
            values.join(", ")
        )
    };
    let e = SweepSpec::from_toml_str(&sweep(10_000), "big.toml", None)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "big.toml: key `grid`: 1000 grid points × 10000 replicates make 10000000 runs, above the 1000000 a sweep may hold; split it into several sweep files"
    );
    assert!(SweepSpec::from_toml_str(&sweep(2), "ok.toml", None).is_ok());
}

/// A run's own directory is not a sweep's: refused before anything is written into it (the
/// sweep's tables and runs used to land beside the run's files).
#[test]
fn a_sweep_into_a_run_directory_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    std::fs::create_dir_all(&run).unwrap();
    std::fs::write(run.join("config.toml"), "seed = 1\n").unwrap();
    let e = execute(
        &spec().runs().unwrap(),
        &run,
        Shard::WHOLE,
        1,
        &Stop::new(),
        &|_, _, _, _| {},
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("is a run directory (it holds config.toml)"),
        "{e}"
    );
    let left: Vec<_> = std::fs::read_dir(&run).unwrap().collect();
    assert_eq!(left.len(), 1, "the sweep wrote into the run's directory");
}

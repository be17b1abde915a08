//! The `froth` binary as a user meets it: commands, run directories, exit codes.

use std::path::{Path, PathBuf};
use std::process::Command;

fn froth() -> Command {
    Command::new(env!("CARGO_BIN_EXE_froth"))
}

/// `froth run CONFIG --out OUT`, its exit status and output.
fn run_into(config: &Path, out: &Path) -> std::process::Output {
    run_into_with(config, out, &[])
}

/// `froth run CONFIG --out OUT` with more arguments after it.
fn run_into_with(config: &Path, out: &Path, more: &[&str]) -> std::process::Output {
    froth()
        .arg("run")
        .arg(config)
        .arg("--out")
        .arg(out)
        .args(more)
        .output()
        .unwrap()
}

fn write_small_config(dir: &Path) -> PathBuf {
    let path = dir.join("small.toml");
    std::fs::write(
        &path,
        "seed = 5\n[foam]\nbubbles_x = 8\nbubbles_y = 8\nbubble_area = 40\n[cavity]\narea_ratio = 4.0\n\
         [protocol]\ncycles = 2\nhot_mcs = 10\ncold_mcs = 10\nmax_angle_deg = 18.0\n",
    )
    .unwrap();
    path
}

#[test]
fn a_run_writes_the_documented_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = write_small_config(tmp.path());
    let out = tmp.path().join("run");
    let status = froth()
        .arg("run")
        .arg(&cfg)
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let ts = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = ts.lines().next().unwrap().split(',').collect();
    for col in [
        "mcs",
        "cycle",
        "shear_angle_deg",
        "temperature",
        "cavity_area",
        "eccentricity",
        "cavity_x",
        "cavity_y",
        "energy",
    ] {
        assert!(header.contains(&col), "timeseries has `{col}`");
    }
    assert_eq!(
        ts.lines().count(),
        1 + 1 + 8,
        "header, MCS 0, one row per sub-step"
    );
    let mcs: Vec<u64> = ts
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(mcs, vec![0, 20, 40, 60, 80, 100, 120, 140, 160]);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["seed"], 5);
    assert_eq!(meta["complete"], true);
    assert!(meta["attempts_per_second"].as_f64().unwrap() > 0.0);
    assert!(meta["width"].as_u64().unwrap() > 0 && meta["height"].as_u64().unwrap() > 0);
    // The resolved config re-runs as is.
    let resolved = froth::Config::from_file(&out.join("config.toml")).unwrap();
    assert_eq!(resolved.seed, 5);
    assert_eq!(resolved.protocol.max_angle_deg, 18.0);
    for mcs in [0, 80, 160] {
        for f in [
            format!("lattice_{mcs}.npy"),
            format!("cells_{mcs}.csv"),
            format!("foam_{mcs}.png"),
        ] {
            assert!(out.join("snapshots").join(&f).is_file(), "snapshot {f}");
        }
    }
    let lattice = froth::io::npy::read_labels(&out.join("snapshots/lattice_160.npy")).unwrap();
    assert_eq!(lattice.width as u64, meta["width"].as_u64().unwrap());
    let cells = std::fs::read_to_string(out.join("snapshots/cells_160.csv")).unwrap();
    assert!(cells.starts_with("id,type,area,perimeter,sides,x,y\n"));
    let total: u64 = cells
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse::<u64>().unwrap())
        .sum();
    assert_eq!(
        total as usize,
        lattice.width * lattice.height,
        "cell areas tile the lattice"
    );
}

#[test]
fn the_same_seed_gives_byte_identical_timeseries() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = write_small_config(tmp.path());
    let mut outputs = Vec::new();
    for (name, seed) in [("a", "5"), ("b", "5"), ("c", "6")] {
        let out = tmp.path().join(name);
        let ok = froth()
            .arg("run")
            .arg(&cfg)
            .args(["--seed", seed, "--out"])
            .arg(&out)
            .status()
            .unwrap();
        assert!(ok.success());
        outputs.push(std::fs::read(out.join("timeseries.csv")).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
    assert_ne!(outputs[0], outputs[2]);
}

#[test]
fn every_instruction_set_level_gives_the_same_trajectory() {
    // The inner loops are compiled for newer x86-64 levels and chosen at run time; the
    // baseline build must give the same bytes, or results would depend on the processor.
    let tmp = tempfile::tempdir().unwrap();
    let small = std::fs::read_to_string(write_small_config(tmp.path())).unwrap();
    // The default model (order-5 energy, 4-neighbour copy, walls) and an 8-neighbour one on a
    // periodic lattice: the two vector ΔH kernels and the gathered neighbour masks, ghost
    // sites included.
    let models = [
        "",
        "[model]\nneighbor_order = 2\ncopy_order = 2\nboundary_y = \"periodic\"\n",
    ];
    for (m, model) in models.iter().enumerate() {
        for sampler in ["naive", "skip", "auto"] {
            let cfg = tmp.path().join(format!("{sampler}-{m}.toml"));
            let text = format!("{small}{model}[engine]\nsampler = \"{sampler}\"\n");
            std::fs::write(&cfg, text).unwrap();
            let mut outputs = Vec::new();
            for baseline in [false, true] {
                let out = tmp.path().join(format!("{sampler}-{m}-{baseline}"));
                let mut cmd = froth();
                cmd.arg("run").arg(&cfg).arg("--out").arg(&out);
                if baseline {
                    cmd.env("FROTH_BASELINE_CPU", "1");
                } else {
                    cmd.env_remove("FROTH_BASELINE_CPU");
                }
                assert!(cmd.status().unwrap().success());
                outputs.push(std::fs::read(out.join("timeseries.csv")).unwrap());
            }
            assert_eq!(outputs[0], outputs[1], "{sampler}, model {m}");
        }
    }
}

#[test]
fn bad_input_exits_2_with_one_line_and_leaves_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "[protocol]\nmax_angle_deg = 50.0\n").unwrap();
    let out = tmp.path().join("never");
    let o = run_into(&bad, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.toml")
            && err.contains("protocol.max_angle_deg")
            && err.contains("[0, 45)")
    );
    assert!(!out.exists(), "no run directory for a bad config");

    let o = froth()
        .args(["run", "/nonexistent/config.toml"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!String::from_utf8(o.stderr).unwrap().contains("panicked"));
}

#[test]
fn config_prints_the_commented_default() {
    let o = froth().arg("config").output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("# "));
    assert_eq!(
        froth::Config::from_toml_str(&text, "stdout", None).unwrap(),
        froth::Config::default()
    );
}

#[test]
fn version_names_the_crate_version() {
    let o = froth().arg("--version").output().unwrap();
    assert!(String::from_utf8(o.stdout)
        .unwrap()
        .contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn unwritable_outputs_and_broken_lattice_files_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = write_small_config(tmp.path());
    let file = tmp.path().join("a_file");
    std::fs::write(&file, "x").unwrap();
    let o = run_into(&cfg, &file.join("run"));
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.starts_with("error: cannot create") && !err.contains("panicked"),
        "{err}"
    );

    let npy = tmp.path().join("broken.npy");
    std::fs::write(&npy, b"\x93NUMPY\x01\x00garbage").unwrap();
    let bad = tmp.path().join("from_broken.toml");
    std::fs::write(&bad, "[foam]\ninit = { from_npy = \"broken.npy\" }\n").unwrap();
    let out = tmp.path().join("never");
    let o = run_into(&bad, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("broken.npy") && err.contains("not a valid .npy file"),
        "{err}"
    );
    assert!(!out.exists());

    let existing = tmp.path().join("full");
    std::fs::create_dir(&existing).unwrap();
    std::fs::write(existing.join("keep.txt"), "mine").unwrap();
    let o = run_into(&cfg, &existing);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(existing.join("keep.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn bench_prints_one_json_line_per_workload() {
    let o = froth()
        .args([
            "bench",
            "--workload",
            "study-63",
            "--mcs",
            "10",
            "--json",
            "--sampler",
            "stripes",
            "--threads",
            "2",
            "--repeat",
            "3",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert_eq!(v["workload"], "study-63");
    assert_eq!(v["sampler"], "stripes");
    assert_eq!(v["threads"], 2);
    assert!(v["mcs"].as_u64().unwrap() >= 10);
    assert!(v["attempts_per_second"].as_f64().unwrap() > 0.0);
    // Three runs: the median one's figures, between the worst and the best.
    assert_eq!(v["runs"], 3);
    let rate = |key: &str| v[key].as_f64().unwrap();
    assert!(rate("worst_attempts_per_second") <= rate("attempts_per_second"));
    assert!(rate("attempts_per_second") <= rate("best_attempts_per_second"));
    // The timed MCS' moves: one attempt per site and MCS, some evaluated, fewer accepted.
    let moves = |key: &str| v["moves"][key].as_u64().unwrap();
    let sites = v["sites"].as_u64().unwrap();
    assert_eq!(moves("attempts"), v["mcs"].as_u64().unwrap() * sites);
    assert!(0 < moves("accepted") && moves("accepted") < moves("evaluated"));
    assert!(moves("evaluated") < moves("attempts"));
    let per_attempt = |n: u64| n as f64 / moves("attempts") as f64;
    assert_eq!(rate("evaluated_fraction"), per_attempt(moves("evaluated")));
    assert_eq!(rate("acceptance"), per_attempt(moves("accepted")));
    let zero = froth()
        .args(["bench", "--workload", "study-63", "--repeat", "0"])
        .output()
        .unwrap();
    assert_eq!(zero.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&zero.stderr).contains("--repeat"));
    let bad = froth()
        .args(["bench", "--workload", "nope"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown workload `nope`"));
}

#[test]
fn set_overrides_keys_records_them_and_refuses_bad_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = write_small_config(tmp.path());
    let out = tmp.path().join("run");
    let o = froth()
        .arg("run")
        .arg(&cfg)
        .args([
            "--set",
            "protocol.cycles=1",
            "--set",
            "protocol.temperature=1.25",
            "--set",
            "foam.init=hexagonal",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let resolved = std::fs::read_to_string(out.join("config.toml")).unwrap();
    for line in [
        "cycles = 1",
        "temperature = 1.25",
        "init = \"hexagonal\"",
        "bubbles_x = 8",
    ] {
        assert!(
            resolved.lines().any(|l| l == line),
            "config.toml lacks `{line}`"
        );
    }
    // The resolved config repeats the run.
    let again = tmp.path().join("again");
    assert!(run_into(&out.join("config.toml"), &again).status.success());
    assert_eq!(
        std::fs::read(out.join("timeseries.csv")).unwrap(),
        std::fs::read(again.join("timeseries.csv")).unwrap()
    );
    let cases: [(&str, &str); 8] = [
        (
            "protocol.temprature=1",
            "key `protocol.temprature`: no such config key; did you mean `protocol.temperature`?",
        ),
        (
            "protocl.temperature=1",
            "`protocl` is not a config section; did you mean `protocol`?",
        ),
        ("protocol.zzz=1", "no such config key (see `froth config`"),
        ("protocol.temperature=-1", "≥ 0"),
        (
            "protocol.temperature=hot",
            "invalid type: string \"hot\", expected a number (e.g. 1.5)",
        ),
        ("protocol.temperature", "KEY=VALUE"),
        ("protocol.cycles=abc", "protocol.cycles"),
        ("seed=3", "--seed"),
    ];
    for (arg, needle) in cases {
        let bad = tmp.path().join("bad");
        let o = froth()
            .arg("run")
            .arg(&cfg)
            .args(["--set", arg, "--out"])
            .arg(&bad)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "--set {arg}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.lines().count(), 1, "one line for --set {arg}: {err}");
        assert!(err.contains(needle), "--set {arg}: {err}");
        assert!(!bad.exists(), "nothing written for --set {arg}");
    }
}

#[test]
fn sweep_set_applies_to_every_run_and_not_to_swept_keys() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = tmp.path().join("s.toml");
    std::fs::write(
        &sweep,
        "replicates = 1\n[set]\n\"protocol.cycles\" = 2\n\"protocol.hot_mcs\" = 5\n\"protocol.cold_mcs\" = 5\n\
         foam = { bubbles_x = 6, bubbles_y = 6, bubble_area = 30 }\n\"cavity.area_ratio\" = 3\n\
         [grid]\n\"protocol.max_angle_deg\" = [9, 27]\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = froth()
        .arg("sweep")
        .arg(&sweep)
        .args(["--jobs", "2", "--set", "protocol.cycles=1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for run in ["p000-r00", "p001-r00"] {
        let text = std::fs::read_to_string(out.join("runs").join(run).join("config.toml")).unwrap();
        assert!(
            text.lines().any(|l| l == "cycles = 1"),
            "{run}: --set wins over [set]"
        );
    }
    let o = froth()
        .arg("sweep")
        .arg(&sweep)
        .args(["--set", "protocol.max_angle_deg=18", "--out"])
        .arg(tmp.path().join("out2"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("swept by the grid"));
}

#[test]
fn a_sweep_run_that_cannot_start_is_named_and_the_rest_are_aggregated() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = tmp.path().join("s.toml");
    // λ = 0.05 leaves a Voronoi start far off its target areas: the start-up check refuses it.
    std::fs::write(
        &sweep,
        "replicates = 1\n[set]\n\"protocol.cycles\" = 1\n\"protocol.hot_mcs\" = 5\n\"protocol.cold_mcs\" = 5\n\
         foam = { bubbles_x = 6, bubbles_y = 6, bubble_area = 30, init = \"voronoi\" }\n\
         \"cavity.area_ratio\" = 3\n[grid]\n\"model.lambda_bubble\" = [2.0, 0.05]\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = froth()
        .arg("sweep")
        .arg(&sweep)
        .args(["--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("error: run p001-r00: initial foam"), "{err}");
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(
        table.lines().count(),
        2,
        "the header and the run that finished"
    );
    assert!(table.lines().nth(1).unwrap().starts_with("p000-r00,"));
}

#[test]
fn bench_peer_foam_needs_nothing_beside_the_checkout() {
    // From a directory with no ../shared/ beside it: the start state is built in.
    let tmp = tempfile::tempdir().unwrap();
    let o = froth()
        .current_dir(tmp.path())
        .args(["bench", "--workload", "peer-foam", "--mcs", "5", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(String::from_utf8(o.stdout).unwrap().trim()).unwrap();
    assert_eq!(v["workload"], "peer-foam");
    assert_eq!(v["sites"], 168 * 168);
    assert_eq!(v["mcs"], 5);
    // Another start state can still be named; a missing one is one line, exit 2.
    let o = froth()
        .current_dir(tmp.path())
        .args([
            "bench",
            "--workload",
            "peer-foam",
            "--peer-labels",
            "missing.npy",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("missing.npy: cannot read"), "{err}");
}

#[test]
fn default_run_directories_never_collide() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = write_small_config(tmp.path());
    // Two runs back to back without --out (the same second, most likely the same
    // millisecond apart from start-up): two directories.
    for _ in 0..2 {
        let o = froth()
            .current_dir(tmp.path())
            .arg("run")
            .arg(&cfg)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let names = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let runs = names(&tmp.path().join("runs"));
    assert_eq!(runs.len(), 2, "{runs:?}");
    for name in &runs {
        // runs/<YYYYmmdd-HHMMSS.mmm>-seed5, with -N when that name was taken.
        let (stamp, rest) = name.split_at(19);
        assert!(
            stamp.chars().enumerate().all(|(i, c)| match i {
                8 => c == '-',
                15 => c == '.',
                _ => c.is_ascii_digit(),
            }),
            "{name}"
        );
        assert!(rest == "-seed5" || rest.starts_with("-seed5-"), "{name}");
        assert!(tmp
            .path()
            .join("runs")
            .join(name)
            .join("meta.json")
            .is_file());
    }
    // Claimed in the same millisecond, names still differ: a counter follows.
    let parent = tmp.path().join("claims");
    let dirs: Vec<PathBuf> = (0..3)
        .map(|_| froth::experiment::output::claim_run_dir(&parent, 9).unwrap())
        .collect();
    assert_eq!(names(&parent).len(), 3, "{dirs:?}");
    // A run that cannot start leaves no directory behind.
    let bad = tmp.path().join("missing_npy.toml");
    std::fs::write(&bad, "[foam]\ninit = { from_npy = \"missing.npy\" }\n").unwrap();
    let o = froth()
        .current_dir(tmp.path())
        .arg("run")
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(names(&tmp.path().join("runs")), runs);
}

#[test]
fn a_run_directory_in_use_says_what_it_holds() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = write_small_config(tmp.path());
    let out = tmp.path().join("run");
    assert!(run_into(&cfg, &out).status.success());
    let before = std::fs::read(out.join("timeseries.csv")).unwrap();
    // The same config again: the complete run would come out the same, so it is left alone.
    let o = run_into(&cfg, &out);
    assert_eq!(o.status.code(), Some(0));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("is already complete; nothing to do"), "{err}");
    assert_eq!(std::fs::read(out.join("timeseries.csv")).unwrap(), before);
    // Another config (here another seed): refused, naming where they differ.
    let o = run_into_with(&cfg, &out, &["--seed", "8"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("holds a complete run of another config (they differ at `seed`)")
            && err.contains("another --out"),
        "{err}"
    );
    let o = run_into_with(&cfg, &out, &["--set", "protocol.temperature=0.25"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("they differ at `protocol.temperature`"),
        "{err}"
    );
    assert_eq!(std::fs::read(out.join("timeseries.csv")).unwrap(), before);
    // Unfinished (no meta.json saying complete): continue it with --resume.
    std::fs::remove_file(out.join("meta.json")).unwrap();
    let o = run_into(&cfg, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!(
            "holds an unfinished run; continue it with `froth run --resume {}`",
            out.display()
        )),
        "{err}"
    );
}

/// A reader that has gone (`froth config | head -1`, `froth bench --json | head -1`) stops
/// the command quietly with exit 0, as other command-line tools do: no panic, no message. The
/// pipe's read end is closed before the command starts, so every write meets a broken pipe.
#[test]
fn a_closed_stdout_pipe_ends_the_command_quietly() {
    for args in [
        &["config"][..],
        &["bench", "--workload", "peer-foam", "--mcs", "2", "--json"][..],
        &["bench", "--workload", "peer-foam", "--mcs", "2"][..],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = froth()
            .args(args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "froth {args:?}: {stderr}");
        assert!(
            stderr.is_empty(),
            "froth {args:?} wrote to stderr: {stderr}"
        );
    }
}

/// Any other failure to write stdout is one line and exit code 1 (Linux's /dev/full refuses
/// every write with "no space left").
#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_is_one_line_and_exit_code_1() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = froth().arg("config").stdout(full).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("cannot write to stdout"), "{stderr}");
}

/// Counts on the command line outside their bounds are one line naming the flag and what is
/// allowed, exit code 2, before anything runs or is written: `froth bench`'s --mcs, --repeat
/// and --threads (100 000 threads used to hang the machine, then abort), and --jobs of the
/// commands that run runs in parallel.
#[test]
fn command_line_counts_out_of_bounds_are_refused_in_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/angle_sweep.toml");
    let out = tmp.path().join("out");
    let out_arg = out.to_str().unwrap();
    let sweep_arg = sweep.to_str().unwrap();
    for (args, allowed) in [
        (
            vec!["bench", "--workload", "peer-foam", "--mcs", "0"],
            "1..=1000000000, got 0",
        ),
        (
            vec!["bench", "--workload", "peer-foam", "--repeat", "0"],
            "1..=1000, got 0",
        ),
        (
            vec!["bench", "--workload", "peer-foam", "--threads", "100000"],
            "0..=1024, got 100000",
        ),
        (
            vec!["sweep", sweep_arg, "--out", out_arg, "--jobs", "0"],
            "1..=4096, got 0",
        ),
        (
            vec!["paper", "--quick", "--out", out_arg, "--jobs", "0"],
            "1..=4096, got 0",
        ),
        (
            vec!["calibrate", "--quick", "--out", out_arg, "--jobs", "5000"],
            "1..=4096, got 5000",
        ),
    ] {
        let o = froth().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "froth {args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "froth {args:?}: {stderr}");
        let flag = args[args.len() - 2];
        assert!(
            stderr.contains(&format!("`{flag}`")) && stderr.contains(allowed),
            "{stderr}"
        );
        assert!(
            o.stdout.is_empty(),
            "froth {args:?} printed before refusing"
        );
        assert!(!out.exists(), "froth {args:?} wrote {}", out.display());
    }
}

/// Messages and progress on stderr never stop a command: a sweep whose stderr reader has gone
/// (`froth sweep … 2>&1 | head -2`) runs to the end and writes its tables (it used to panic
/// at its next progress line, exit 101, no tables), and a run whose stderr is a full disk
/// completes.
#[test]
fn a_lost_stderr_does_not_stop_a_sweep_or_a_run() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = write_small_config(tmp.path());
    let sweep = tmp.path().join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = {:?}\nreplicates = 2\nseed = 1\n[grid]\n\"protocol.max_angle_deg\" = [9.0, 18.0]\n",
            cfg.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = tmp.path().join("sweep");
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = froth()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&out)
        .args(["--jobs", "2"])
        .stderr(writer)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    for table in ["sweep.csv", "groups.csv", "sweep.json"] {
        assert!(out.join(table).is_file(), "no {table}");
    }
    #[cfg(target_os = "linux")]
    {
        let run = tmp.path().join("run");
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = froth()
            .arg("run")
            .arg(&cfg)
            .arg("--out")
            .arg(&run)
            .stderr(full)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0));
        assert!(run.join("summary.json").is_file());
    }
}

/// A lattice read from a file whose picture would pass 16384² pixels is refused before any
/// run directory exists (the config alone cannot know its size).
#[test]
fn a_read_lattice_too_large_to_draw_leaves_nothing_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let (w, h) = (600, 600);
    let ids: Vec<u32> = (0..w * h).map(|i| 1 + u32::from(i % w >= w / 2)).collect();
    let npy = tmp.path().join("big.npy");
    std::fs::write(&npy, froth::io::npy::encode_labels(&ids, w, h).unwrap()).unwrap();
    let cfg = tmp.path().join("big.toml");
    std::fs::write(
        &cfg,
        format!(
            "[foam]\ninit = {{ from_npy = {:?} }}\nrelax_mcs = 0\n[cavity]\narea_ratio = 0.0\n[output]\npng_scale = 32\n",
            npy.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = tmp.path().join("run");
    let o = run_into(&cfg, &out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(
            "key `output.png_scale`: 32 pixels a site make a 600×600 lattice a 19200×19200 picture"
        ),
        "{stderr}"
    );
    assert!(!out.exists());
}

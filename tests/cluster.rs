//! What a batch system does to froth: SIGTERM in the middle of a run and of a sweep, a second
//! process on a run that is still going, shards aggregating at the same moment, shards taken
//! from a Slurm array's environment. Each ends byte-identical to an uninterrupted local run.

#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn froth() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_froth"));
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    // Tests run inside whatever job the machine gives them: no Slurm array of theirs.
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_STEP",
    ] {
        c.env_remove(v);
    }
    c
}

/// Sub-steps of 800 MCS: long enough that a signal lands inside one.
fn long_substeps(dir: &Path) -> PathBuf {
    let path = dir.join("long.toml");
    std::fs::write(
        &path,
        "seed = 5\n[foam]\nbubbles_x = 12\nbubbles_y = 12\nbubble_area = 40\n[cavity]\narea_ratio = 6.0\n\
         [protocol]\ncycles = 2\nhot_mcs = 400\ncold_mcs = 400\nincremental = 3\nmax_angle_deg = 18.0\n\
         [output]\nsnapshot_every = 1\ncheckpoint_every = 4\nmeasure_every = 50\n",
    )
    .unwrap();
    path
}

fn signal(child: &Child, name: &str) {
    assert!(Command::new("kill")
        .args([format!("-{name}"), child.id().to_string()])
        .status()
        .unwrap()
        .success());
}

fn wait_for(path: &Path, child: &mut Child) {
    let t = Instant::now();
    while !path.exists() && t.elapsed() < Duration::from_secs(120) {
        if child.try_wait().unwrap().is_some() {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn finish(child: Child) -> (Option<i32>, String) {
    let o: Output = child.wait_with_output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Every file of two finished run directories, but `meta.json` (wall-clock times), is equal.
fn assert_same_run(a: &Path, b: &Path) {
    let list = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d.join("snapshots"))
            .unwrap()
            .map(|e| format!("snapshots/{}", e.unwrap().file_name().to_string_lossy()))
            .collect();
        for f in std::fs::read_dir(d).unwrap() {
            let f = f.unwrap();
            if f.file_type().unwrap().is_file() {
                v.push(f.file_name().to_string_lossy().into_owned());
            }
        }
        v.retain(|f| f != "meta.json");
        v.sort();
        v
    };
    assert_eq!(
        list(a),
        list(b),
        "the same files, no lock or temporaries left"
    );
    for f in list(a) {
        let same = std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap();
        assert!(
            same,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

fn run_to_end(cfg: &Path, out: &Path) {
    let (code, err) = finish(
        froth()
            .arg("run")
            .arg(cfg)
            .arg("--out")
            .arg(out)
            .spawn()
            .unwrap(),
    );
    assert_eq!(code, Some(0), "{err}");
}

/// Starts `froth run [extra] cfg --out out` and returns once its first checkpoint exists.
fn start_run(cfg: &Path, out: &Path, extra: &[&str]) -> Child {
    let mut child = froth()
        .arg("run")
        .args(extra)
        .arg(cfg)
        .arg("--out")
        .arg(out)
        .spawn()
        .unwrap();
    wait_for(&out.join("checkpoint.bin"), &mut child);
    child
}

#[test]
fn sigterm_inside_a_sub_step_checkpoints_there_and_the_resumed_run_is_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = long_substeps(tmp.path());
    let reference = tmp.path().join("reference");
    run_to_end(&cfg, &reference);
    // With no grace the run stops at the end of the MCS it is in, almost surely inside a
    // sub-step; a signal that lands on a sub-step's last MCS is tried again.
    for attempt in 0..3 {
        let out = tmp.path().join(format!("terminated{attempt}"));
        let child = start_run(&cfg, &out, &["--grace", "0"]);
        std::thread::sleep(Duration::from_millis(150 + 100 * attempt));
        signal(&child, "TERM");
        let (code, err) = finish(child);
        if code == Some(0) {
            continue; // finished before the signal on a fast machine
        }
        assert_eq!(code, Some(143), "128 + SIGTERM: {err}");
        assert!(err.contains("SIGTERM"), "{err}");
        assert!(!out.join("meta.json").exists());
        assert!(
            !out.join("run.lock").exists(),
            "the lock goes with its holder"
        );
        let inside = err.contains("MCS into the next");
        let (code, err) = finish(froth().args(["run", "--resume"]).arg(&out).spawn().unwrap());
        assert_eq!(code, Some(0), "{err}");
        assert_same_run(&reference, &out);
        if inside {
            return;
        }
    }
    panic!("no attempt stopped inside a sub-step");
}

#[test]
fn with_a_grace_period_sigterm_waits_for_the_sub_step() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = long_substeps(tmp.path());
    let out = tmp.path().join("graceful");
    let child = start_run(&cfg, &out, &["--grace", "600"]);
    std::thread::sleep(Duration::from_millis(100));
    signal(&child, "HUP");
    let (code, err) = finish(child);
    if code == Some(0) {
        return;
    }
    assert_eq!(code, Some(129), "128 + SIGHUP: {err}");
    assert!(
        err.contains("interrupted after") && !err.contains("MCS into the next"),
        "stopped between sub-steps: {err}"
    );
}

#[test]
fn a_second_process_on_a_running_run_leaves_it_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = long_substeps(tmp.path());
    let reference = tmp.path().join("reference");
    run_to_end(&cfg, &reference);
    let out = tmp.path().join("busy");
    let mut first = start_run(&cfg, &out, &[]);
    let second = froth()
        .args(["run", "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    if first.try_wait().unwrap().is_none() {
        assert_eq!(second.status.code(), Some(75), "{err}");
        assert!(
            err.contains("another froth process works on this run (pid ")
                && err.contains(&format!("pid {} on ", first.id())),
            "{err}"
        );
        // Nor may a new run be started in it.
        let third = froth()
            .arg("run")
            .arg(&cfg)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(third.status.code(), Some(2));
    }
    let (code, err) = finish(first);
    assert_eq!(code, Some(0), "the first process is undisturbed: {err}");
    assert_same_run(&reference, &out);
}

#[test]
fn a_killed_holder_leaves_a_stale_lock_that_resume_takes_over() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = long_substeps(tmp.path());
    let reference = tmp.path().join("reference");
    run_to_end(&cfg, &reference);
    let out = tmp.path().join("killed");
    let mut child = start_run(&cfg, &out, &[]);
    child.kill().unwrap(); // SIGKILL: the lock file stays, the kernel drops the lock
    child.wait().unwrap();
    let note = std::fs::read_to_string(out.join("run.lock")).unwrap();
    assert!(
        note.starts_with(&format!("pid {} on ", child.id())),
        "{note}"
    );
    let (code, err) = finish(froth().args(["run", "--resume"]).arg(&out).spawn().unwrap());
    assert_eq!(code, Some(0), "{err}");
    assert_same_run(&reference, &out);
}

const SWEEP: &str = "replicates = 2\nseed = 3\n[set]\n\"protocol.cycles\" = 2\n\"protocol.hot_mcs\" = 150\n\"protocol.cold_mcs\" = 150\n\
    foam = { bubbles_x = 8, bubbles_y = 8, bubble_area = 40 }\n\"cavity.area_ratio\" = 4\n\"output.checkpoint_every\" = 1\n\
    [grid]\n\"protocol.max_angle_deg\" = [9, 18]\n";

fn sweep_file(dir: &Path) -> PathBuf {
    let path = dir.join("s.toml");
    std::fs::write(&path, SWEEP).unwrap();
    path
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = froth();
    c.arg("sweep").arg(file).arg("--out").arg(out).args(extra);
    c
}

fn assert_same_sweep(a: &Path, b: &Path) {
    for f in ["sweep.csv", "groups.csv", "sweep.json"] {
        assert_eq!(
            std::fs::read_to_string(a.join(f)).unwrap(),
            std::fs::read_to_string(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    for run in std::fs::read_dir(a.join("runs")).unwrap() {
        let name = run.unwrap().file_name();
        assert_same_run(&a.join("runs").join(&name), &b.join("runs").join(&name));
    }
}

#[test]
fn sigterm_stops_every_run_of_a_sweep_and_the_rerun_is_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let reference = tmp.path().join("reference");
    let (code, err) = finish(sweep(&file, &reference, &["--jobs", "2"]).spawn().unwrap());
    assert_eq!(code, Some(0), "{err}");
    let out = tmp.path().join("terminated");
    let mut child = sweep(&file, &out, &["--jobs", "2", "--grace", "0"])
        .spawn()
        .unwrap();
    wait_for(&out.join("runs/p000-r01/checkpoint.bin"), &mut child);
    std::thread::sleep(Duration::from_millis(100));
    signal(&child, "TERM");
    let (code, err) = finish(child);
    if code != Some(0) {
        assert_eq!(code, Some(143), "{err}");
        assert!(err.contains("interrupted"), "{err}");
        let json = std::fs::read_to_string(out.join("sweep.json")).unwrap();
        assert!(!json.contains("\"runs_missing\": []"), "{json}");
    }
    let (code, err) = finish(
        sweep(&file, &out, &["--jobs", "2", "--require-complete"])
            .spawn()
            .unwrap(),
    );
    assert_eq!(code, Some(0), "{err}");
    assert_same_sweep(&reference, &out);
}

#[test]
fn two_sweeps_on_one_directory_share_the_runs_and_end_complete() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let reference = tmp.path().join("reference");
    let (code, err) = finish(sweep(&file, &reference, &["--jobs", "2"]).spawn().unwrap());
    assert_eq!(code, Some(0), "{err}");
    let out = tmp.path().join("shared");
    let a = sweep(&file, &out, &["--jobs", "1"]).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let b = sweep(&file, &out, &["--jobs", "1"]).spawn().unwrap();
    let (ca, ea) = finish(a);
    let (cb, eb) = finish(b);
    assert_eq!((ca, cb), (Some(0), Some(0)), "{ea}\n{eb}");
    assert!(!ea.contains("error") && !eb.contains("error"), "{ea}\n{eb}");
    assert_same_sweep(&reference, &out);
}

fn slurm_task(c: &mut Command, id: u32, count: u32) -> &mut Command {
    c.env("SLURM_ARRAY_TASK_ID", id.to_string())
        .env("SLURM_ARRAY_TASK_COUNT", count.to_string())
        .env("SLURM_ARRAY_TASK_MIN", "1")
        .env("SLURM_ARRAY_TASK_MAX", count.to_string())
        .env("SLURM_ARRAY_TASK_STEP", "1")
}

#[test]
fn shard_auto_takes_the_slurm_array_and_require_complete_names_what_is_missing() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let out = tmp.path().join("array");
    let o = sweep(&file, &out, &["--shard", "auto"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("SLURM_ARRAY_TASK_ID is not set"));
    let o = slurm_task(&mut sweep(&file, &out, &["--shard", "1/4"]), 1, 2)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("disagrees with this Slurm array of 2 tasks")
    );

    let o = slurm_task(
        &mut sweep(&file, &out, &["--shard", "auto", "--require-complete"]),
        1,
        2,
    )
    .output()
    .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("shard 1 of 2") && err.contains("2 of 4 runs complete"),
        "{err}"
    );
    assert!(err.contains("missing: p000-r01, p001-r01"), "{err}");
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(json["runs_total"], 4);
    assert_eq!(
        json["runs_missing"],
        serde_json::json!(["p000-r01", "p001-r01"])
    );
    let o = sweep(&file, &out, &["--aggregate-only", "--require-complete"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3));
    let o = slurm_task(
        &mut sweep(&file, &out, &["--shard", "auto", "--require-complete"]),
        2,
        2,
    )
    .output()
    .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("4 of 4 runs complete") && !err.contains("missing"),
        "{err}"
    );
    let o = sweep(&file, &tmp.path().join("nowhere"), &["--aggregate-only"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no sweep output here"));
}

#[test]
fn the_documented_array_script_is_the_tested_one() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let script = std::fs::read_to_string(root.join("examples/slurm/sweep-array.sh")).unwrap();
    let docs = std::fs::read_to_string(root.join("docs/sweeps.md")).unwrap();
    assert!(
        docs.contains(&format!("```sh\n{script}```")),
        "docs/sweeps.md shows examples/slurm/sweep-array.sh verbatim"
    );
    let test = std::fs::read_to_string(root.join("tests/slurm/run.sh")).unwrap();
    assert!(test.contains("SCRIPT=\"$ROOT/examples/slurm/sweep-array.sh\""));
    assert!(script.contains("--shard auto") && script.contains("exec froth sweep"));
}

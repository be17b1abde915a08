//! What a batch system does to froth: SIGTERM in the middle of a run and of a sweep, a second
//! process on a run that is still going, shards aggregating at the same moment, shards taken
//! from a Slurm array's environment. Each ends byte-identical to an uninterrupted local run.

#![cfg(unix)]

mod common;

use common::process::{assert_same_run, finish, froth, run_to_end, start_run, wait_for};

use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::Duration;

/// Sub-steps of 800 MCS: long enough that a signal lands inside one; 4 cycles, so that once
/// the first cycle's snapshot is there ([`AFTER_CYCLE_ONE`]) three remain to be interrupted.
fn long_substeps(dir: &Path) -> PathBuf {
    let path = dir.join("long.toml");
    std::fs::write(
        &path,
        "seed = 5\n[foam]\nbubbles_x = 12\nbubbles_y = 12\nbubble_area = 40\n[cavity]\narea_ratio = 6.0\n\
         [protocol]\ncycles = 4\nhot_mcs = 400\ncold_mcs = 400\nincremental = 3\nmax_angle_deg = 18.0\n\
         [output]\nsnapshot_every = 1\ncheckpoint_every = 4\nmeasure_every = 50\n",
    )
    .unwrap();
    path
}

/// The snapshot written after the first cycle of [`long_substeps`] (4 × 800 MCS).
const AFTER_CYCLE_ONE: &str = "snapshots/lattice_3200.npy";

/// Starts [`long_substeps`] with `extra` arguments and returns once its first cycle is done.
fn start_long(cfg: &Path, out: &Path, extra: &[&str]) -> Child {
    let mut child = start_run(cfg, out, extra);
    wait_for(&out.join(AFTER_CYCLE_ONE), &mut child);
    child
}

fn signal(child: &Child, name: &str) {
    assert!(Command::new("kill")
        .args([format!("-{name}"), child.id().to_string()])
        .status()
        .unwrap()
        .success());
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
        let child = start_long(&cfg, &out, &["--grace", "0"]);
        std::thread::sleep(Duration::from_millis(37 * attempt));
        signal(&child, "TERM");
        let (code, err) = finish(child);
        assert_eq!(code, Some(143), "128 + SIGTERM: {err}");
        assert!(err.contains("SIGTERM"), "{err}");
        assert!(!out.join("meta.json").exists());
        assert!(
            !out.join("run.lock").exists(),
            "the lock goes with its holder"
        );
        let inside = err.contains("MCS into the step then running");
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
    let child = start_long(&cfg, &out, &["--grace", "600"]);
    signal(&child, "HUP");
    let (code, err) = finish(child);
    assert_eq!(code, Some(129), "128 + SIGHUP: {err}");
    assert!(
        err.contains("interrupted after") && !err.contains("MCS into the step then running"),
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
    let mut first = start_long(&cfg, &out, &[]);
    let second = froth()
        .args(["run", "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(
        first.try_wait().unwrap().is_none(),
        "three cycles were left"
    );
    {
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

const SWEEP: &str = "replicates = 2\nseed = 3\n[set]\n\"protocol.cycles\" = 16\n\"protocol.hot_mcs\" = 150\n\"protocol.cold_mcs\" = 150\n\
    foam = { bubbles_x = 10, bubbles_y = 10, bubble_area = 40 }\n\"cavity.area_ratio\" = 4\n\"output.checkpoint_every\" = 1\n\"output.snapshot_every\" = 1\n\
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
    // The first cycle of a run of the first pair is done: 15 of its 16 are left.
    wait_for(
        &out.join("runs/p000-r00/snapshots/lattice_1200.npy"),
        &mut child,
    );
    signal(&child, "TERM");
    let (code, err) = finish(child);
    assert_eq!(code, Some(143), "{err}");
    assert!(
        err.contains("2 interrupted"),
        "both runs in flight stopped: {err}"
    );
    let json = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    assert!(!json.contains("\"runs_missing\": []"), "{json}");
    let checkpointed = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|d| d.join("checkpoint.bin").exists() && !d.join("meta.json").exists())
        .count();
    assert_eq!(checkpointed, 2, "each run in flight left its checkpoint");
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

//! A real `froth run` process killed at arbitrary moments and resumed finishes byte-identical
//! to a run never interrupted.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

mod common;

use common::process::{assert_same_run, finish, froth, run_to_end, start_run};

fn config(dir: &Path) -> PathBuf {
    let path = dir.join("long.toml");
    std::fs::write(
        &path,
        "seed = 9\n[foam]\nbubbles_x = 16\nbubbles_y = 16\nbubble_area = 40\n[cavity]\narea_ratio = 10.0\n\
         [protocol]\ncycles = 30\nhot_mcs = 25\ncold_mcs = 25\nmax_angle_deg = 18.0\n\
         [output]\nsnapshot_every = 5\ncheckpoint_every = 1\ncheckpoint_seconds = 0.0\nmeasure_every = 10\n",
    )
    .unwrap();
    path
}

#[test]
fn killed_and_resumed_runs_are_byte_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(tmp.path());
    let reference = tmp.path().join("reference");
    run_to_end(&cfg, &reference);

    let out = tmp.path().join("killed");
    let mut child = start_run(&cfg, &out, &[]);
    let mut kills = 0;
    for delay_ms in [150, 40, 260, 90, 10] {
        std::thread::sleep(Duration::from_millis(delay_ms));
        if child.try_wait().unwrap().is_some() {
            break;
        }
        child.kill().unwrap(); // SIGKILL: no chance to clean up
        child.wait().unwrap();
        kills += 1;
        child = froth().args(["run", "--resume"]).arg(&out).spawn().unwrap();
    }
    assert!(child.wait().unwrap().success());
    assert!(
        kills >= 2,
        "the run was killed mid-way at least twice ({kills})"
    );
    assert_same_run(&reference, &out);
    let again = froth()
        .args(["run", "--resume"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(again.success(), "resuming a complete run is a no-op");
}

/// SIGINT 100 ms after the run has started (its first checkpoint, at MCS 0, is there). A run
/// that finished before its signal (exit 0: a fast machine, or a test process held up) is
/// tried again with the signal at once, when all 30 cycles are still ahead.
#[cfg(unix)]
#[test]
fn ctrl_c_checkpoints_and_exits_130_then_resumes_identically() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(tmp.path());
    let reference = tmp.path().join("reference");
    run_to_end(&cfg, &reference);
    let mut finished_first = Vec::new();
    let out = loop {
        assert!(
            finished_first.len() < 3,
            "every run finished before its SIGINT: {finished_first:?}"
        );
        let out = tmp
            .path()
            .join(format!("interrupted{}", finished_first.len()));
        let child = start_run(&cfg, &out, &[]);
        if finished_first.is_empty() {
            std::thread::sleep(Duration::from_millis(100));
        }
        let pid = child.id().to_string();
        assert!(Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success());
        let (code, err) = finish(child);
        if code == Some(0) && err.contains("done: 30 cycles") {
            finished_first.push(err);
            continue;
        }
        assert_eq!(code, Some(130), "128 + SIGINT: {err}");
        assert!(err.contains("interrupted after"), "{err}");
        break out;
    };
    assert!(
        !out.join("meta.json").exists(),
        "an interrupted run is not marked complete"
    );
    assert!(out.join("checkpoint.bin").exists());
    let (code, err) = finish(froth().args(["run", "--resume"]).arg(&out).spawn().unwrap());
    assert_eq!(code, Some(0), "{err}");
    assert_same_run(&reference, &out);
}

#[test]
fn resume_refuses_what_is_not_a_run_or_was_edited() {
    let tmp = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(["run", "--resume"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a froth run directory"));

    let cfg = config(tmp.path());
    let out = tmp.path().join("edited");
    let mut child = start_run(&cfg, &out, &[]);
    child.kill().unwrap();
    child.wait().unwrap();
    let text = std::fs::read_to_string(out.join("config.toml")).unwrap();
    std::fs::write(
        out.join("config.toml"),
        text.replace("cycles = 30", "cycles = 31"),
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(["run", "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("config.toml was changed"));
}

/// Per-bubble targets (here "as seeded", a polydisperse start) live in the checkpoint: a run
/// stopped and resumed ends byte-identical to one never stopped.
#[test]
fn per_bubble_targets_survive_checkpoint_and_resume() {
    use froth::experiment::{self, Hooks, Outcome};
    use froth::Stop;
    let text = "[foam]\nbubbles_x = 8\nbubbles_y = 8\nbubble_area = 40\ntargets = \"as_seeded\"\n[cavity]\narea_ratio = 4.0\n[protocol]\ncycles = 3\nhot_mcs = 10\ncold_mcs = 10\n[output]\ncheckpoint_every = 1\n";
    let cfg = froth::Config::from_toml_str(text, "t.toml", None).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let never = Stop::new();
    common::run_quietly(&cfg, &whole, &never);
    // Stop after the first sub-step, then resume until done.
    let split = tmp.path().join("split");
    let stop = Stop::new();
    let mut stop_after_one = |p: &experiment::Progress| {
        if p.substep >= 1 {
            stop.request();
        }
    };
    let first = experiment::run(
        &cfg,
        &split,
        Hooks {
            on_progress: &mut stop_after_one,
            stop: &stop,
        },
    )
    .unwrap();
    assert!(matches!(first, Outcome::Interrupted { .. }), "{first:?}");
    common::resume_quietly(&split, &never);
    // The targets are the start areas, and those differ from bubble to bubble.
    let start = std::fs::read_to_string(whole.join("snapshots/cells_0.csv")).unwrap();
    let mut areas: Vec<&str> = start
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(1) == Some("1"))
        .filter_map(|l| l.split(',').nth(2))
        .collect();
    areas.sort();
    areas.dedup();
    assert!(areas.len() > 5, "a polydisperse start: {areas:?}");
    for f in ["timeseries.csv", "summary.json", "snapshots/cells_240.csv"] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(split.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// A run stopped after every single MCS — inside sub-steps, between the pieces of an
/// incremental slide, next to intermediate measurements — and resumed each time from its
/// checkpoint ends byte-identical to one never stopped: the checkpoint keeps the position
/// inside the sub-step and the skip sampler's memory.
#[test]
fn a_run_stopped_after_every_mcs_ends_identical() {
    let text = "seed = 4\n[foam]\nbubbles_x = 6\nbubbles_y = 6\nbubble_area = 30\n[cavity]\narea_ratio = 3.0\n\
        [protocol]\ncycles = 1\nhot_mcs = 5\ncold_mcs = 4\nincremental = 3\nmax_angle_deg = 18.0\ntemperature = 2.0\n\
        [output]\ncheckpoint_every = 0\nmeasure_every = 4\nsnapshot_every = 1\n";
    let cfg = froth::Config::from_toml_str(text, "t.toml", None).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let (sessions, inside) = common::run_whole_and_stopped_after_every_mcs(&cfg, tmp.path());
    assert_eq!(sessions, 4 * 9, "one session per MCS");
    assert_eq!(
        inside,
        4 * 8,
        "all but the sub-steps' last MCS stop inside one"
    );
    assert_same_run(&tmp.path().join("whole"), &tmp.path().join("split"));
}

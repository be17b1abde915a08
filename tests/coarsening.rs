//! The coarsening experiment (`protocol.kind = "coarsening"`): a dry foam left alone loses
//! bubbles, keeps each whole at T = 0, is measured exactly at its schedule's times, stops at a
//! bubble count, and resumes from anywhere inside an interval byte-identically.

use std::path::Path;

mod common;

use common::process::{assert_same_run, froth};
use froth::experiment::output::{read_rows, read_summary};
use froth::experiment::{Hooks, Outcome, Progress};
use froth::protocol::Phase;
use froth::Config;

/// A dry periodic foam of `bubbles` Voronoi bubbles on `side`², no area constraint, kept
/// whole, measured geometrically from MCS 5 to `mcs`.
/// `extra` holds `[protocol]` lines that replace the defaults of the same key.
fn dry(seed: u64, side: usize, bubbles: usize, mcs: u64, extra: &str) -> Config {
    let defaults = ["temperature = 0.0", "measurements = 8", "first_mcs = 5"];
    let given = |line: &str| {
        extra
            .lines()
            .any(|e| e.split('=').next() == line.split('=').next())
    };
    let protocol: String = defaults
        .iter()
        .filter(|l| !given(l))
        .map(|l| format!("{l}\n"))
        .collect();
    let text = format!(
        "seed = {seed}\n[model]\nboundary_y = \"periodic\"\nlambda_bubble = 0.0\nconnectivity = true\n\
         [foam]\ninit = \"voronoi\"\nwidth = {side}\nheight = {side}\nbubbles = {bubbles}\nrelax_mcs = 0\n\
         [cavity]\narea_ratio = 0.0\n\
         [protocol]\nkind = \"coarsening\"\nmcs = {mcs}\n{protocol}{extra}"
    );
    Config::from_toml_str(&text, "t.toml", None).unwrap_or_else(|e| panic!("{e}"))
}

/// Over 3 seeds at T = 0: a row at MCS 0 and at every scheduled time, in the `hold` phase;
/// the bubble count never rises (at T = 0, kept whole, a bubble can only vanish), falls in
/// every interval from MCS 20 on and ends below 60 % of the start; not one
/// bubble is ever in two pieces; the summary says what the run was.
#[test]
fn a_dry_foam_loses_bubbles_at_the_scheduled_times_and_keeps_each_whole() {
    let tmp = tempfile::tempdir().unwrap();
    for seed in 1..=3 {
        let cfg = dry(seed, 120, 240, 600, "");
        let dir = tmp.path().join(format!("run{seed}"));
        let outcome = common::run_quietly(&cfg, &dir, &froth::Stop::new());
        assert!(matches!(outcome, Outcome::Complete(_)));
        let rows = read_rows(&dir).unwrap();
        let times: Vec<u64> = rows.iter().map(|r| r.mcs).collect();
        let mut expected = vec![0];
        expected.extend(froth::protocol::measurement_times(&cfg.protocol));
        assert_eq!(times, expected);
        assert_eq!(
            expected,
            vec![0, 5, 10, 20, 39, 77, 153, 303, 600][..expected.len()]
        );
        assert!(rows[1..].iter().all(|r| r.phase == Phase::Hold));
        let n: Vec<usize> = rows.iter().map(|r| r.bubbles_alive).collect();
        assert!(
            n.windows(2).all(|w| w[1] <= w[0]),
            "seed {seed}: N(t) = {n:?}"
        );
        // From MCS 20 on, every interval loses bubbles (the straight Voronoi walls first
        // bend for a few MCS before the first small bubble vanishes).
        assert!(
            n[3..].windows(2).all(|w| w[1] < w[0]),
            "seed {seed}: N(t) = {n:?}"
        );
        assert!(
            (n[n.len() - 1] as f64) < 0.6 * n[0] as f64,
            "seed {seed}: {n:?}"
        );
        assert!(rows.iter().all(|r| r.bubbles_fragmented == 0));
        let s = read_summary(&dir).unwrap();
        assert_eq!(s.protocol, froth::config::ProtocolKind::Coarsening);
        assert_eq!((s.cycles, s.mcs), (0, 600));
        let foam = s.foam.expect("a coarsening run summarises its foam");
        assert_eq!(foam.snapshots, rows.len());
        assert_eq!(foam.bubbles_final, n[n.len() - 1]);
    }
}

/// `stop_bubbles` ends the run at the first measurement with at most that many bubbles: the
/// row before has more, and the run is complete though short of `mcs`.
#[test]
fn a_run_stops_at_the_first_measurement_with_few_enough_bubbles() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = dry(
        2,
        120,
        240,
        100_000,
        "stop_bubbles = 120\nmeasurements = 40\n",
    );
    let dir = tmp.path().join("run");
    let outcome = common::run_quietly(&cfg, &dir, &froth::Stop::new());
    let Outcome::Complete(summary) = outcome else {
        panic!("{outcome:?}")
    };
    let rows = read_rows(&dir).unwrap();
    let (last, before) = (&rows[rows.len() - 1], &rows[rows.len() - 2]);
    assert!(
        last.bubbles_alive <= 120 && before.bubbles_alive > 120,
        "{rows:?}"
    );
    assert!(summary.mcs < 100_000 && summary.mcs == last.mcs);
    assert!(dir.join("meta.json").is_file());
    assert!(!dir.join("checkpoint.bin").exists());
}

/// Stopped after every MCS — inside its intervals, at T > 0 so that the random stream
/// matters — and resumed each time from its checkpoint, a coarsening run ends byte-identical to
/// one never stopped.
#[test]
fn a_coarsening_run_stopped_after_every_mcs_ends_identical() {
    let cfg = dry(5, 48, 40, 24, "temperature = 0.3\n");
    let tmp = tempfile::tempdir().unwrap();
    let (sessions, _) = common::run_whole_and_stopped_after_every_mcs(&cfg, tmp.path());
    assert_eq!(sessions, 24, "one session per MCS");
    assert_same_run(&tmp.path().join("whole"), &tmp.path().join("split"));
}

/// With `checkpoint_inside_seconds` tiny, every MCS inside an interval writes a checkpoint
/// and the run goes on: more progress reports than intervals, the same timeseries, foam
/// statistics, summary and snapshots, byte for byte, as a run that checkpoints only between
/// intervals.
#[test]
fn checkpoints_inside_an_interval_leave_the_run_unchanged() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = dry(7, 60, 60, 40, "measurements = 3\n");
    let mut often = plain.clone();
    often.output.checkpoint_inside_seconds = 1e-9;
    often.output.checkpoint_seconds = 0.0;
    let run = |cfg: &Config, dir: &Path| {
        let mut reports = 0;
        let mut count = |_: &Progress| reports += 1;
        let stop = froth::Stop::new();
        let hooks = Hooks {
            on_progress: &mut count,
            stop: &stop,
        };
        froth::experiment::run(cfg, dir, hooks).unwrap();
        reports
    };
    let (a, b) = (tmp.path().join("plain"), tmp.path().join("often"));
    assert_eq!(run(&plain, &a), 3);
    assert!(run(&often, &b) > 30, "checkpointed inside the intervals");
    // Everything but the config (which differs in the checkpoint key) and meta.json.
    for f in ["timeseries.csv", "foam.csv", "summary.json"] {
        let read = |d: &Path| std::fs::read(d.join(f)).unwrap();
        assert_eq!(read(&a), read(&b), "{f}");
    }
    for e in std::fs::read_dir(a.join("snapshots")).unwrap() {
        let name = e.unwrap().file_name();
        let read = |d: &Path| std::fs::read(d.join("snapshots").join(&name)).unwrap();
        assert_eq!(read(&a), read(&b), "{name:?}");
    }
}

/// Keys of the other protocol kind, an impossible stop count and an out-of-range first time
/// are refused in one line naming the key, with exit code 2, and leave no run directory.
#[test]
fn bad_coarsening_configs_are_refused_with_exit_code_2() {
    let tmp = tempfile::tempdir().unwrap();
    let base = "[model]\nlambda_bubble = 0.0\n[foam]\nwidth = 60\nheight = 60\nbubbles = 50\n[cavity]\narea_ratio = 0.0\n[protocol]\nkind = \"coarsening\"\nmcs = 100\n";
    let cases = [
        (
            "cycles = 3\n",
            "protocol.cycles",
            "belongs to kind = \"cycles\"",
        ),
        (
            "stop_bubbles = 50\n",
            "protocol.stop_bubbles",
            "below the 50 bubbles",
        ),
        ("first_mcs = 101\n", "protocol.first_mcs", "1..=100"),
        ("measurements = 0\n", "protocol.measurements", "1..=100"),
        ("spacing = \"log\"\n", "protocol.spacing", "even"),
    ];
    for (i, (extra, key, says)) in cases.iter().enumerate() {
        let path = tmp.path().join(format!("bad{i}.toml"));
        std::fs::write(&path, format!("{base}{extra}")).unwrap();
        let out = tmp.path().join(format!("out{i}"));
        let o = froth()
            .args([
                "run",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra}: {err}");
        assert!(err.contains(key) && err.contains(says), "{extra}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!out.exists());
    }
    // And a coarsening key in a shear-cycle run.
    let path = tmp.path().join("cycles.toml");
    std::fs::write(&path, "[protocol]\nmcs = 100\n").unwrap();
    let o = froth()
        .args(["run", path.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("protocol.mcs") && err.contains("belongs to kind = \"coarsening\""),
        "{err}"
    );
}

fn example(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

/// The coarsening and polydisperse-shear examples as shipped parse, and run to the end
/// reduced in size (the coarsening one down to its stop count, the shear one for a cycle).
#[test]
fn the_examples_run_when_reduced() {
    let tmp = tempfile::tempdir().unwrap();
    let mut coarsening = Config::from_file(&example("coarsening.toml")).unwrap();
    assert_eq!(
        coarsening.protocol.kind,
        froth::config::ProtocolKind::Coarsening
    );
    (
        coarsening.foam.width,
        coarsening.foam.height,
        coarsening.foam.bubbles,
    ) = (128, 128, 256);
    coarsening.protocol.stop_bubbles = 16;
    let dir = tmp.path().join("coarsening");
    assert!(matches!(
        common::run_quietly(&coarsening, &dir, &froth::Stop::new()),
        Outcome::Complete(_)
    ));
    let rows = read_rows(&dir).unwrap();
    assert!(rows.last().unwrap().bubbles_alive <= 16);
    assert!(rows.iter().all(|r| r.bubbles_fragmented == 0));

    let mut shear = Config::from_file(&example("polydisperse_shear.toml")).unwrap();
    assert!(shear.foam.dispersity > 0.0);
    shear.protocol.cycles = 1;
    (shear.foam.bubbles_x, shear.foam.bubbles_y) = (8, 8);
    shear.cavity.area_ratio = 4.0;
    let dir = tmp.path().join("shear");
    common::run_quietly(&shear, &dir, &froth::Stop::new());
    assert_eq!(
        read_rows(&dir).unwrap().len(),
        5,
        "MCS 0 and four sub-steps"
    );
}

/// The two-seed 2048² sweep example, reduced with `--set`, runs both seeds (`--jobs 2`) to
/// their stop count, each with its own seed.
#[test]
fn the_large_coarsening_sweep_example_runs_when_reduced() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let sets = [
        "foam.width=96",
        "foam.height=96",
        "foam.bubbles=144",
        "protocol.stop_bubbles=20",
    ];
    let mut cmd = froth();
    cmd.arg("sweep").arg(example("coarsening_2048.toml"));
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd
        .args(["--jobs", "2", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let runs: Vec<_> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(runs.len(), 2);
    let finals: Vec<(u64, usize)> = runs
        .iter()
        .map(|r| {
            let s = read_summary(r).unwrap();
            (s.seed, s.bubbles_alive_final)
        })
        .collect();
    assert!(finals.iter().all(|&(_, n)| n <= 20), "{finals:?}");
    assert_ne!(finals[0].0, finals[1].0);
}

//! `froth fit` refits an old run from its files; `froth sweep` rejects a bad sweep file with
//! one line naming the file and key.

use std::process::Command;

fn froth(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn fit_rewrites_the_summary_from_the_run_files() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("small.toml");
    std::fs::write(
        &cfg,
        "[foam]\nbubbles_x = 8\nbubbles_y = 8\nbubble_area = 40\n[cavity]\narea_ratio = 4.0\n[protocol]\ncycles = 4\nhot_mcs = 20\ncold_mcs = 20\nmax_angle_deg = 27.0\n",
    )
    .unwrap();
    let run = tmp.path().join("run");
    let o = froth(&["run", cfg.to_str().unwrap(), "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = || -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(run.join("summary.json")).unwrap()).unwrap()
    };
    let before = read();
    for key in [
        "tau_mcs",
        "tau_cycles",
        "tau_stderr_mcs",
        "r2",
        "msd",
        "t1_total",
    ] {
        assert!(before.get(key).is_some(), "summary lacks {key}");
    }
    // Refitting unchanged files gives the same summary, and a run without foam.csv (an older
    // one) gains the one it would have written.
    let foam = std::fs::read(run.join("foam.csv")).unwrap();
    assert_eq!(
        String::from_utf8_lossy(&foam).lines().count(),
        1 + 5,
        "MCS 0 and 4 cycles"
    );
    std::fs::remove_file(run.join("foam.csv")).unwrap();
    let refit = froth(&["fit", run.to_str().unwrap()]);
    assert!(refit.status.success());
    assert_eq!(read(), before);
    // Its line is in words: what closed the window, no Rust debug text.
    let line = String::from_utf8(refit.stdout).unwrap();
    let closed = match before["relaxation_half_cycle"]["ended_by"].as_str() {
        Some("saturation") => "closed by saturation",
        Some("noise_floor") => "closed by the noise floor",
        Some("end") => "closed by the end of the run",
        Some("full") => "the whole series after the transient",
        _ => "no relaxation fit",
    };
    assert!(line.contains(closed), "{line}");
    assert!(
        !line.contains("Some(") && !line.contains("(None)"),
        "{line}"
    );
    assert_eq!(std::fs::read(run.join("foam.csv")).unwrap(), foam);
    // The default fit follows `analysis.fit_points`.
    let path = run.join("config.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(
        &path,
        text.replace(
            "fit_points = \"half_cycle\"",
            "fit_points = \"integer_cycle\"",
        ),
    )
    .unwrap();
    assert!(froth(&["fit", run.to_str().unwrap()]).status.success());
    let after = read();
    assert_eq!(
        after["tau_mcs"],
        after["relaxation_integer_cycle"]["tau_mcs"]
    );
    assert_eq!(after["r2"], after["relaxation_integer_cycle"]["r2"]);
    // Not a run directory: one line, exit 2.
    let bad = froth(&["fit", tmp.path().to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not a froth run directory"));
}

#[test]
fn a_bad_sweep_file_is_one_line_naming_file_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("bad.toml");
    std::fs::write(
        &file,
        "replicates = 2\n[grid]\n\"protocol.max_angle\" = [9.0]\n",
    )
    .unwrap();
    let o = froth(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        tmp.path().join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("`grid.protocol.max_angle`"),
        "{err}"
    );
    assert!(
        !tmp.path().join("o").exists(),
        "nothing is written for a bad sweep"
    );
    let shard = froth(&["sweep", file.to_str().unwrap(), "--shard", "3/2"]);
    assert_eq!(shard.status.code(), Some(2));
}

//! docs/open_question.md is generated from the committed runs in docs/data/open_question: the
//! command that wrote it, run again, writes it again byte for byte (a hand edit, or runs
//! changed without regenerating it, fails here).

use std::path::Path;

#[test]
fn the_open_question_section_is_generated_from_the_committed_runs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("open_question.md");
    froth::paper::open_question::write_report(
        &root.join("docs/data/open_question"),
        &out,
        "froth effective-temperature docs/data/open_question --out docs/open_question.md",
    )
    .unwrap();
    let want = std::fs::read_to_string(root.join("docs/open_question.md")).unwrap();
    assert_eq!(std::fs::read_to_string(&out).unwrap(), want);
    assert_eq!(
        std::fs::read(tmp.path().join("figures/open_question.csv")).unwrap(),
        std::fs::read(root.join("docs/figures/open_question.csv")).unwrap()
    );
    let groups =
        froth::paper::open_question::groups(&root.join("docs/data/open_question")).unwrap();
    assert_eq!(groups.len(), 10);
    assert!(groups.iter().all(|g| g.runs == 4 && g.bubble_d.is_some()));
}

/// A directory that is missing, empty or lacks the control is one clear error, exit code 2.
#[test]
fn bad_directories_are_refused_with_exit_code_2() {
    let tmp = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let one_run = root.join("docs/data/open_question/runs/p000-r00");
    for (dir, says) in [
        (tmp.path().join("missing"), "is not a directory"),
        (tmp.path().to_path_buf(), "holds no complete run"),
        (one_run, "needs the thermal control"),
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_froth"))
            .arg("effective-temperature")
            .arg(&dir)
            .arg("--out")
            .arg(tmp.path().join("x.md"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", dir.display());
        assert!(
            err.contains(says) && err.trim().lines().count() == 1,
            "{err}"
        );
        assert!(!tmp.path().join("x.md").exists());
    }
}

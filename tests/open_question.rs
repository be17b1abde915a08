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

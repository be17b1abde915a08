//! The config corpus: every good file parses and round-trips; every bad file fails with the
//! error its first line states (when reading it, or, for what only its files can tell, when
//! building its start).

use std::path::Path;

use froth::config::render_toml;
use froth::Config;

fn corpus(kind: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/configs")
        .join(kind);
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    files
}

#[test]
fn bad_configs_fail_with_the_stated_error() {
    for path in corpus("bad") {
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# error: "))
            .unwrap_or_else(|| panic!("{} lacks a `# error:` first line", path.display()));
        let (err, parsed) = match Config::from_file(&path) {
            Err(e) => (e, false),
            // A file's foam or array is read when the start is built: its message names that
            // file (or the start) rather than the config.
            Ok(cfg) if cfg.is_3d() => (
                froth::init::solid::prepare3(&cfg)
                    .err()
                    .unwrap_or_else(|| panic!("{} builds a start", path.display())),
                true,
            ),
            Ok(cfg) => (
                froth::init::prepare(&cfg)
                    .err()
                    .unwrap_or_else(|| panic!("{} builds a start", path.display())),
                true,
            ),
        };
        let msg = err.to_string();
        assert!(err.is_bad_input());
        assert!(
            parsed || msg.starts_with(&path.display().to_string()),
            "message names the file: {msg}"
        );
        assert!(
            msg.contains(expected),
            "{}:\n  expected `{expected}`\n  got      `{msg}`",
            path.display()
        );
        assert!(!msg.contains('\n'), "one line: {msg}");
    }
}

#[test]
fn good_configs_parse_and_round_trip_through_their_rendering() {
    for path in corpus("good") {
        let cfg = Config::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let again = Config::from_toml_str(&render_toml(&cfg), "rendered", None).unwrap();
        assert_eq!(again, cfg, "{}", path.display());
    }
}

#[test]
fn the_default_rendering_is_the_default() {
    let text = render_toml(&Config::default());
    assert_eq!(
        Config::from_toml_str(&text, "default", None).unwrap(),
        Config::default()
    );
    for key in [
        "j_bubble_bubble",
        "j_bubble_cavity",
        "j_wall",
        "lambda_bubble",
        "lambda_cavity",
        "neighbor_order",
        "copy_order",
        "boundary_y",
        "bubble_area",
    ] {
        assert!(
            text.contains(&format!("\n{key} = ")),
            "resolved config names `{key}`"
        );
    }
}

#[test]
fn relative_npy_paths_resolve_against_the_config_folder() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/configs/good/from_npy.toml");
    let cfg = Config::from_file(&path).unwrap();
    match cfg.foam.init {
        froth::config::InitSource::FromNpy { from_npy } => {
            assert_eq!(from_npy, path.parent().unwrap().join("labels.npy"))
        }
        other => panic!("{other:?}"),
    }
}

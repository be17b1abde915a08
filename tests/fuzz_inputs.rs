//! Fuzzing of every loader: config files, .npy lattices, PNG images and checkpoints, each read
//! from a file as froth reads it. The unmutated input loads to what was written; every mutated
//! one either still loads — and is then a valid input — or is refused with a message that
//! starts with the file's path and says what is wrong. None may panic. The seeds are fixed, so
//! every run tries the same inputs.

mod common;

use std::path::Path;

use froth::config::render_toml;
use froth::experiment::checkpoint;
use froth::io::image::encode_png;
use froth::io::npy::{encode_labels, read_labels, Labels};
use froth::io::png_labels::read_png_labels;
use froth::{Config, Stop};
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError, TestRunner};

fn mutate(mut bytes: Vec<u8>, edits: &[(usize, u8)], cut: usize) -> Vec<u8> {
    if !bytes.is_empty() {
        for &(i, b) in edits {
            let n = bytes.len();
            bytes[i % n] = b;
        }
    }
    bytes.truncate(bytes.len().saturating_sub(cut));
    bytes
}

/// Runs `test` on `cases` values of `strategy` drawn from the fixed `seed` (no regression
/// files written), each with the path of a scratch file `name` in a directory of its own.
/// `test` says whether the input loaded; returns how many did and how many were refused.
fn fuzz<S: Strategy>(
    name: &str,
    cases: u32,
    seed: u64,
    strategy: S,
    test: impl Fn(&Path, S::Value) -> Result<bool, TestCaseError>,
) -> (u32, u32) {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join(name);
    let config = ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let loaded = std::cell::Cell::new([0, 0]);
    TestRunner::new(config)
        .run(&strategy, |value| {
            let mut n = loaded.get();
            n[usize::from(!test(&path, value)?)] += 1;
            loaded.set(n);
            Ok(())
        })
        .unwrap();
    let [loaded, refused] = loaded.get();
    assert_eq!(loaded + refused, cases);
    (loaded, refused)
}

/// Puts `bytes` in the file at `path`. The old file goes first: rewriting one in place makes
/// the file system flush it to disk, milliseconds a case.
fn write(path: &Path, bytes: &[u8]) {
    if path.exists() {
        std::fs::remove_file(path).unwrap();
    }
    std::fs::write(path, bytes).unwrap();
}

/// A refusal is one printable line that names `path` and then says something.
fn names_the_file(error: &froth::FrothError, path: &Path) -> Result<(), TestCaseError> {
    let message = error.to_string();
    let prefix = format!("{}: ", path.display());
    prop_assert!(
        message.starts_with(&prefix) && message.len() > prefix.len() + 5,
        "the message does not name {}: {message}",
        path.display()
    );
    prop_assert!(
        !message.chars().any(char::is_control),
        "more than one line, or bytes of the file quoted raw: {message:?}"
    );
    Ok(())
}

/// A config that loaded is valid, and renders to a text that loads back to it.
fn a_valid_config(config: &Config) -> Result<(), TestCaseError> {
    prop_assert!(config.validate("loaded").is_ok());
    let again = Config::from_toml_str(&render_toml(config), "rendered", None);
    prop_assert!(again.as_ref().is_ok_and(|c| c == config), "{again:?}");
    Ok(())
}

/// Labels that loaded have one id per site.
fn whole_labels(labels: &Labels) -> Result<(), TestCaseError> {
    prop_assert_eq!(labels.ids.len(), labels.width * labels.height);
    Ok(())
}

/// Writes `bytes` to `path` and loads it with `load`: a valid result (true), or an error
/// naming it (false).
fn load_file<T>(
    path: &Path,
    bytes: &[u8],
    load: impl Fn(&Path) -> froth::Result<T>,
    valid: impl Fn(&T) -> Result<(), TestCaseError>,
) -> Result<bool, TestCaseError> {
    write(path, bytes);
    match load(path) {
        Ok(loaded) => valid(&loaded).map(|()| true),
        Err(e) => names_the_file(&e, path).map(|()| false),
    }
}

const NPY_IDS: [u32; 9] = [0, 1, 2, 3, 4, 5, 6, 7, 8];

fn good_npy() -> Vec<u8> {
    encode_labels(&NPY_IDS, 3, 3).unwrap()
}

/// A 3×2 image: top row cavity, 9, (1,2,3); bottom row cavity, 5, 9.
fn good_png() -> Vec<u8> {
    encode_png(
        3,
        2,
        &[0, 0, 0, 9, 9, 9, 1, 2, 3, 0, 0, 0, 5, 5, 5, 9, 9, 9],
    )
    .unwrap()
}

#[test]
fn the_unmutated_inputs_load_to_what_was_written() {
    let tmp = tempfile::tempdir().unwrap();
    let toml = tmp.path().join("fuzz.toml");
    std::fs::write(&toml, render_toml(&Config::default())).unwrap();
    assert_eq!(Config::from_file(&toml).unwrap(), Config::default());

    let npy = tmp.path().join("fuzz.npy");
    std::fs::write(&npy, good_npy()).unwrap();
    let labels = read_labels(&npy).unwrap();
    assert_eq!((labels.width, labels.height), (3, 3));
    assert_eq!(labels.ids, NPY_IDS);

    let png = tmp.path().join("fuzz.png");
    std::fs::write(&png, good_png()).unwrap();
    let labels = read_png_labels(&png, [0, 0, 0]).unwrap();
    assert_eq!((labels.width, labels.height), (3, 2));
    // Ids by first appearance from the bottom-left pixel; the top image row is y = 1.
    assert_eq!(labels.ids, [0, 1, 2, 0, 2, 3]);
}

#[test]
fn config_text_loads_or_names_the_file() {
    let (loaded, refused) = fuzz("fuzz.toml", 400, 1, "\\PC{0,200}", |path, text| {
        load_file(path, text.as_bytes(), Config::from_file, a_valid_config)
    });
    // Next to none is a config (the empty text, comments only).
    assert!(refused > 300, "{loaded} loaded, {refused} refused");
}

/// Printable bytes written over the rendered defaults, and a few cut off the end: most land in
/// comments or values and still load; the rest name the file and a key.
#[test]
fn mutated_configs_load_or_name_the_file_and_key() {
    let edits = proptest::collection::vec((0usize..4000, 32u8..127), 1..6);
    let (loaded, refused) = fuzz(
        "fuzz.toml",
        400,
        2,
        (edits, 0usize..4),
        |path, (edits, cut)| {
            let bytes = mutate(render_toml(&Config::default()).into_bytes(), &edits, cut);
            write(path, &bytes);
            match Config::from_file(path) {
                Ok(c) => a_valid_config(&c).map(|()| true),
                Err(e) => {
                    names_the_file(&e, path)?;
                    // Only a multi-byte character broken (by an edit or the cut) makes the file
                    // unreadable as text; every other refusal names the key.
                    let m = e.to_string();
                    let unreadable = std::str::from_utf8(&bytes).is_err();
                    prop_assert!(
                        m.starts_with(&format!("{}: key `", path.display()))
                            || unreadable && m.contains("cannot read config"),
                        "{m}"
                    );
                    Ok(false)
                }
            }
        },
    );
    assert!(
        loaded > 50 && refused > 150,
        "{loaded} loaded, {refused} refused"
    );
}

/// Edits anywhere in a small file, and (in half the cases) up to 63 bytes cut off its end.
fn damage() -> impl Strategy<Value = (Vec<(usize, u8)>, usize)> {
    (
        proptest::collection::vec((0usize..400, any::<u8>()), 0..6),
        prop_oneof![Just(0usize), 1usize..64],
    )
}

#[test]
fn npy_bytes_load_or_name_the_file() {
    let random = proptest::collection::vec(any::<u8>(), 0..300);
    let (loaded, refused) = fuzz("fuzz.npy", 400, 3, random, |path, bytes| {
        load_file(path, &bytes, read_labels, whole_labels)
    });
    assert_eq!(
        (loaded, refused),
        (0, 400),
        "random bytes lack the .npy magic"
    );
    let (loaded, refused) = fuzz("fuzz.npy", 400, 4, damage(), |path, (edits, cut)| {
        let bytes = mutate(good_npy(), &edits, cut);
        load_file(path, &bytes, read_labels, whole_labels)
    });
    assert!(
        loaded > 20 && refused > 200,
        "{loaded} loaded, {refused} refused"
    );
}

#[test]
fn png_bytes_load_or_name_the_file() {
    let load = |p: &Path| read_png_labels(p, [0, 0, 0]);
    let (loaded, refused) = fuzz("fuzz.png", 400, 5, damage(), |path, (edits, cut)| {
        load_file(path, &mutate(good_png(), &edits, cut), load, whole_labels)
    });
    assert!(
        loaded > 20 && refused > 200,
        "{loaded} loaded, {refused} refused"
    );
}

/// A checkpoint is guarded by a checksum: every damaged one (bytes changed or cut off) is
/// refused by name, and the undamaged one loads at the MCS it was written.
#[test]
fn mutated_checkpoints_are_refused_by_name() {
    let mut cfg = common::small_config();
    cfg.protocol.cycles = 1;
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    // Stopped after its first MCS: a run directory with a checkpoint in it.
    let now = Stop::new();
    now.request_now();
    common::run_quietly(&cfg, &run, &now);
    let path = run.join(checkpoint::FILE_NAME);
    let good = std::fs::read(&path).unwrap();
    let loads = || {
        let resumed = checkpoint::load(&path, &cfg).unwrap();
        assert_eq!(resumed.experiment.sim.mcs, 1);
    };
    loads();
    let edits = proptest::collection::vec((0usize..1 << 20, any::<u8>()), 0..4);
    // Mutated in place: the checkpoint is read from its run directory.
    let (loaded, refused) = fuzz(
        "unused",
        300,
        6,
        (edits, 0usize..4096),
        |_, (edits, cut)| {
            let bytes = mutate(good.clone(), &edits, cut);
            write(&path, &bytes);
            match checkpoint::load(&path, &cfg) {
                Ok(_) => prop_assert!(bytes == good, "a damaged checkpoint was accepted"),
                Err(e) => {
                    prop_assert!(bytes != good, "the undamaged checkpoint was refused: {e}");
                    names_the_file(&e, &path)?;
                }
            }
            Ok(bytes == good)
        },
    );
    assert!(refused > 250, "{loaded} loaded, {refused} refused");
    write(&path, &good);
    loads();
}

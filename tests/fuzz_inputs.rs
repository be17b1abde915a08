//! Fuzzing of every loader: config text, .npy lattices, PNG images and checkpoints. No input
//! may panic; each either loads or gives an error message.

mod common;

use froth::config::render_toml;
use froth::experiment::{checkpoint, Experiment};
use froth::io::image::encode_png;
use froth::io::npy::{decode_labels, encode_labels};
use froth::io::png_labels::decode_png_labels;
use froth::Config;
use proptest::prelude::*;

fn mutate(mut bytes: Vec<u8>, edits: &[(usize, u8)], cut: usize) -> Vec<u8> {
    if !bytes.is_empty() {
        for &(i, b) in edits {
            let n = bytes.len();
            bytes[i % n] = b;
        }
    }
    bytes.truncate(bytes.len().saturating_sub(cut % 4));
    bytes
}

fn small_checkpoint() -> Vec<u8> {
    let mut cfg = common::small_config();
    cfg.protocol.cycles = 1;
    let mut exp = Experiment::new(&cfg).unwrap();
    exp.step();
    checkpoint::encode(&exp, 0, Some(0), 0.0).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn config_text_never_panics(text in "\\PC{0,200}") {
        let _ = Config::from_toml_str(&text, "fuzz.toml", None);
    }

    #[test]
    fn mutated_configs_never_panic(edits in proptest::collection::vec((0usize..4000, 32u8..127), 1..6), cut in 0usize..4) {
        let text = render_toml(&Config::default()).into_bytes();
        let bytes = mutate(text, &edits, cut);
        if let Ok(s) = String::from_utf8(bytes) {
            match Config::from_toml_str(&s, "fuzz.toml", None) {
                Ok(c) => prop_assert!(c.validate("fuzz.toml").is_ok()),
                Err(e) => prop_assert!(e.to_string().starts_with("fuzz.toml: key `")),
            }
        }
    }

    #[test]
    fn npy_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300),
                             edits in proptest::collection::vec((0usize..400, any::<u8>()), 0..6), cut in 0usize..64) {
        let _ = decode_labels(&bytes);
        let good = encode_labels(&[0, 1, 2, 3, 4, 5, 6, 7, 8], 3, 3).unwrap();
        let _ = decode_labels(&mutate(good, &edits, cut));
    }

    #[test]
    fn png_bytes_never_panic(edits in proptest::collection::vec((0usize..400, any::<u8>()), 0..6), cut in 0usize..64) {
        let good = encode_png(3, 2, &[0, 0, 0, 9, 9, 9, 1, 2, 3, 0, 0, 0, 5, 5, 5, 9, 9, 9]).unwrap();
        let _ = decode_png_labels(&mutate(good, &edits, cut), [0, 0, 0]);
    }
}

#[test]
fn mutated_checkpoints_never_panic_and_are_caught() {
    let good = small_checkpoint();
    assert!(checkpoint::decode(&good).is_ok());
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(300));
    runner
        .run(
            &(
                proptest::collection::vec((0usize..1 << 20, any::<u8>()), 1..4),
                0usize..4096,
            ),
            |(edits, cut)| {
                let bytes = mutate(good.clone(), &edits, 0);
                let mut bytes = bytes;
                bytes.truncate(bytes.len().saturating_sub(cut));
                if bytes != good {
                    prop_assert!(
                        checkpoint::decode(&bytes).is_err(),
                        "a damaged checkpoint was accepted"
                    );
                }
                Ok(())
            },
        )
        .unwrap();
}

//! Label fields in and out of numpy files, and starting a run from one.

mod common;

use common::small_config;
use froth::config::InitSource;
use froth::init;
use froth::io::npy::{decode_labels, encode_labels, read_labels};

#[test]
fn labels_round_trip_through_npy() {
    let (w, h) = (7, 3);
    let ids: Vec<u32> = (0..w * h).map(|i| (i * 37 % 11) as u32).collect();
    let bytes = encode_labels(&ids, w, h).unwrap();
    let back = decode_labels(&bytes).unwrap();
    assert_eq!((back.width, back.height), (w, h));
    assert_eq!(back.ids, ids);
}

#[test]
fn a_run_can_start_from_a_saved_lattice() {
    let tmp = tempfile::tempdir().unwrap();
    let sim = init::prepare(&small_config()).unwrap();
    let (w, h) = (sim.grid.width(), sim.grid.height());
    let path = tmp.path().join("labels.npy");
    std::fs::write(&path, encode_labels(&sim.grid.interior(), w, h).unwrap()).unwrap();
    let mut cfg = small_config();
    cfg.foam.init = InitSource::FromNpy {
        from_npy: path.clone(),
    };
    let loaded = init::prepare(&cfg).unwrap();
    assert_eq!(loaded.grid.interior(), sim.grid.interior());
    assert_eq!(loaded.cells.areas(), sim.cells.areas());
    assert_eq!(read_labels(&path).unwrap().ids, sim.grid.interior());
}

#[test]
fn the_peer_start_state_loads() {
    // The copy in the repository and the one built into the binary are the same foam.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/peers/init_labels.npy");
    let labels = read_labels(&path).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), froth::bench::PEER_LABELS_NPY);
    assert_eq!(froth::bench::peer_labels(None).unwrap().ids, labels.ids);
    assert_eq!((labels.width, labels.height), (168, 168));
    // Labels 0..=400, each present: the cavity and 400 bubbles.
    let mut areas = vec![0usize; 401];
    for &id in &labels.ids {
        areas[id as usize] += 1;
    }
    assert_eq!(*labels.ids.iter().max().unwrap(), 400);
    assert!(areas.iter().all(|&a| a > 0), "every label present");
    assert_eq!(areas[0], 3024, "the cavity disk");
    // The bubbles share the rest: a mean area of (168² − 3024) / 400 = 63.
    assert_eq!(areas[1..].iter().sum::<usize>(), 168 * 168 - 3024);
    // The workload's foam builds from it: every site and bubble kept.
    let sim = init::prepare_labels(&froth::bench::peer_config(), &labels).unwrap();
    assert_eq!(sim.grid.sites(), 168 * 168);
    assert_eq!(sim.cells.area(0), 3024);
}

#[test]
fn malformed_files_are_clear_errors() {
    let good = encode_labels(&[1, 2, 3, 4, 5, 6], 3, 2).unwrap();
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (b"not numpy at all".to_vec(), "not a valid .npy file"),
        (good[..good.len() - 5].to_vec(), "truncated"),
        (vec![], "not a valid .npy file"),
    ];
    for (bytes, expected) in cases {
        let err = decode_labels(&bytes).unwrap_err();
        assert!(err.contains(expected), "{err}");
    }
    // A float array and a 1-D array, hand-built headers.
    let header = |descr: &str, shape: &str, payload: usize| {
        let mut h = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
        while (10 + h.len() + 1) % 64 != 0 {
            h.push(' ');
        }
        h.push('\n');
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(h.len() as u16).to_le_bytes());
        b.extend_from_slice(h.as_bytes());
        b.extend(std::iter::repeat_n(0u8, payload));
        b
    };
    assert!(decode_labels(&header("<f8", "(2, 2)", 32))
        .unwrap_err()
        .contains("not an integer type"));
    assert!(decode_labels(&header("<u4", "(4,)", 16))
        .unwrap_err()
        .contains("2-D"));
    let mut negative = header("<i8", "(1, 2)", 0);
    negative.extend_from_slice(&(-3i64).to_le_bytes());
    negative.extend_from_slice(&5i64.to_le_bytes());
    assert!(decode_labels(&negative).unwrap_err().contains("label -3"));
}

#[test]
fn per_bubble_targets_come_from_the_start_or_from_an_array() {
    use froth::config::{TargetRule, Targets};
    use froth::io::npy::encode_values;
    let tmp = tempfile::tempdir().unwrap();
    let sim = init::prepare(&small_config()).unwrap();
    let (w, h) = (sim.grid.width(), sim.grid.height());
    let labels = tmp.path().join("labels.npy");
    std::fs::write(&labels, encode_labels(&sim.grid.interior(), w, h).unwrap()).unwrap();
    let mut cfg = small_config();
    cfg.foam.init = InitSource::FromNpy {
        from_npy: labels.clone(),
    };
    // As seeded: every bubble's target is its area in the file.
    cfg.foam.targets = Targets::Rule(TargetRule::AsSeeded);
    let seeded = init::prepare(&cfg).unwrap();
    for id in seeded.cells.ids_of_kind(froth::cells::kind::BUBBLE) {
        let a = seeded.cells.area(id);
        if a > 0 {
            assert_eq!(seeded.cells.target(id), a as f64, "bubble {id}");
        }
    }
    // From an array: entry id is bubble id's target; entry 0 (the cavity) is not used.
    let n = sim.cells.len();
    let values: Vec<f64> = (0..n).map(|i| 20.0 + i as f64 * 0.5).collect();
    let targets = tmp.path().join("targets.npy");
    std::fs::write(&targets, encode_values(&values).unwrap()).unwrap();
    cfg.foam.targets = Targets::FromNpy {
        from_npy: targets.clone(),
    };
    let given = init::prepare(&cfg).unwrap();
    for id in given.cells.ids_of_kind(froth::cells::kind::BUBBLE) {
        assert_eq!(given.cells.target(id), values[id as usize]);
    }
    assert_eq!(
        given.cells.target(0),
        sim.cells.target(0),
        "the cavity keeps its own"
    );
    // A wrong length, a non-positive target, a 2-D array: one clear error each.
    let cases: [(Vec<u8>, &str); 3] = [
        (encode_values(&values[..n - 1]).unwrap(), "the lattice has"),
        (
            encode_values(
                &values
                    .iter()
                    .enumerate()
                    .map(|(i, &v)| if i == 3 { -1.0 } else { v })
                    .collect::<Vec<_>>(),
            )
            .unwrap(),
            "must be a finite number > 0",
        ),
        (encode_labels(&[1, 2, 3, 4], 2, 2).unwrap(), "1-D array"),
    ];
    for (bytes, needle) in cases {
        std::fs::write(&targets, bytes).unwrap();
        let e = init::prepare(&cfg)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains(needle) && e.contains("targets.npy"), "{e}");
        assert!(e.lines().count() == 1, "{e}");
    }
}

/// Labels index the cell tables, so one far above the sites would ask for gigabytes (a label
/// of 4 000 000 000 on 21 sites aborted the process): labels up to the site count load, any
/// above is one error naming it and the range.
#[test]
fn labels_above_the_site_count_are_refused() {
    let (w, h) = (7, 3);
    let mut ids: Vec<u32> = vec![1; w * h];
    ids[0] = (w * h) as u32;
    assert!(decode_labels(&encode_labels(&ids, w, h).unwrap()).is_ok());
    for too_large in [(w * h) as u32 + 1, 4_000_000_000] {
        ids[5] = too_large;
        let e = decode_labels(&encode_labels(&ids, w, h).unwrap()).unwrap_err();
        assert_eq!(
            e,
            format!("label {too_large} at flat index 5 is outside 0..=21, the lattice's site count (0 = cavity/medium, 1.. = bubbles; number the cells densely)")
        );
    }
}

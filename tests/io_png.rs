//! Labelled PNG images as initial foams.

mod common;

use common::small_config;
use froth::config::InitSource;
use froth::init;
use froth::io::image::encode_png;
use froth::io::png_labels::decode_png_labels;

/// An RGB image of a label field: label 0 black, others a distinct colour each.
fn image_of(ids: &[u32], w: usize, h: usize) -> Vec<u8> {
    let mut px = Vec::with_capacity(w * h * 3);
    for row in (0..h).rev() {
        for x in 0..w {
            let id = ids[row * w + x];
            px.extend_from_slice(&if id == 0 {
                [0, 0, 0]
            } else {
                [(id * 7) as u8, (id * 13) as u8, 100 + id as u8]
            });
        }
    }
    encode_png(w, h, &px).unwrap()
}

#[test]
fn colours_become_labels_bottom_row_first() {
    let (w, h) = (4, 3);
    // y = 0 (bottom) is the last image row.
    let ids = vec![0, 1, 1, 2, 3, 3, 0, 2, 3, 4, 4, 4];
    let decoded = decode_png_labels(&image_of(&ids, w, h), [0, 0, 0]).unwrap();
    assert_eq!((decoded.width, decoded.height), (w, h));
    // Numbered by first appearance from the bottom-left: here the same order.
    assert_eq!(decoded.ids, ids);
}

#[test]
fn a_run_can_start_from_a_png() {
    let tmp = tempfile::tempdir().unwrap();
    let sim = init::prepare(&small_config()).unwrap();
    let (w, h) = (sim.grid.width(), sim.grid.height());
    let path = tmp.path().join("foam.png");
    std::fs::write(&path, image_of(&sim.grid.interior(), w, h)).unwrap();
    let mut cfg = small_config();
    cfg.foam.init = InitSource::FromPng {
        from_png: path,
        cavity_rgb: [0, 0, 0],
    };
    let loaded = init::prepare(&cfg).unwrap();
    let mut a = sim.cells.areas().to_vec();
    let mut b = loaded.cells.areas().to_vec();
    assert_eq!(a[0], b[0], "cavity area");
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b, "the same cells, renumbered");
}

#[test]
fn broken_images_are_clear_errors() {
    let good = image_of(&[1, 2, 3, 0], 2, 2);
    assert!(decode_png_labels(b"GIF89a....", [0; 3])
        .unwrap_err()
        .contains("not a readable PNG"));
    let cut = decode_png_labels(&good[..good.len() - 20], [0; 3]).unwrap_err();
    assert!(
        cut.contains("truncated or corrupt") || cut.contains("not a readable"),
        "{cut}"
    );
}

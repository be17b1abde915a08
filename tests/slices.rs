//! The 3D pictures (`plot::slices`) of a hand-built foam: a BCC packing walled in y with a ball
//! of medium in its middle, drawn as three mid-slices and an animation through depth.

use froth::geometry::{bcc_seeds, voronoi_labels};
use froth::lattice::{Box3, Labels3};
use froth::plot::slices::{write_depth_gif, write_slices};

/// Set FROTH_KEEP_SLICES=DIR to keep the pictures for a look.
fn out_dir() -> (Option<tempfile::TempDir>, std::path::PathBuf) {
    match std::env::var_os("FROTH_KEEP_SLICES") {
        Some(d) => {
            std::fs::create_dir_all(&d).unwrap();
            (None, d.into())
        }
        None => {
            let t = tempfile::tempdir().unwrap();
            let p = t.path().to_path_buf();
            (Some(t), p)
        }
    }
}

#[test]
fn slices_and_depth_gif_of_a_packing_with_a_cavity() {
    let shape = Box3 {
        width: 48,
        height: 40,
        depth: 32,
        periodic: [true, false, true],
    };
    let mut ids = voronoi_labels(shape, &bcc_seeds(shape, [6, 5, 4]));
    for (i, id) in ids.iter_mut().enumerate() {
        let (x, y, z) = shape.coords(i);
        let d2 = (x as f64 - 24.0).powi(2) + (y as f64 - 20.0).powi(2) + (z as f64 - 16.0).powi(2);
        if d2 < 100.0 {
            *id = 0;
        }
    }
    let labels = Labels3::new(shape, &ids).unwrap();
    let (_keep, dir) = out_dir();
    write_slices(labels, &dir.join("slices_0")).unwrap();
    write_depth_gif(labels, 8, &dir.join("depth_0.gif")).unwrap();
    // Scale 320 / 48 = 6 pixels per site; y walled: 6-pixel bands above and below the xy and
    // yz slices' y extents. Panels: xy 288 × (240 + 12), xz 288 × 192, yz (240 + 12) × 192.
    let png = std::fs::read(dir.join("slices_0.png")).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let info = decoder.read_info().unwrap().info().clone();
    assert_eq!(info.width as usize, 10 + 288 + 10 + 288 + 10 + 252 + 10);
    assert_eq!(info.height as usize, 30 + 252 + 10);
    let gif = std::fs::read(dir.join("depth_0.gif")).unwrap();
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(std::io::Cursor::new(gif)).unwrap();
    let mut frames = 0;
    while let Some(f) = d.read_next_frame().unwrap() {
        assert_eq!((f.width, f.height), (288, 252));
        frames += 1;
    }
    assert_eq!(frames, 32, "one frame per z");
}

//! Pictures of a 3D foam: three orthogonal mid-slices side by side (`slices_<mcs>.png`, and the
//! SVG beside it) and the xy slice animated through z (`depth_<mcs>.gif`).
//!
//! Each slice is drawn as the 2D foam pictures are (`io::image`): bubbles in pale colours
//! stable per id, the cavity or medium (id 0) blue, the boundary between two cells a dark line
//! on the pixels of the site before it (when a site is drawn wider than one pixel). A walled
//! face of the box is a grey band outside the slice's edge, so walls, cavity and bubbles read
//! apart; a periodic edge has none. The slices' axes: xy has x to the right and y up (as the
//! 2D pictures), xz has x right and z up, yz has y right and z up.

use std::path::Path;

use super::foam::{write_gif, write_panels, Rgb};
use crate::error::Result;
use crate::io::image::{bubble_rgb, BOUNDARY_RGB, CAVITY_RGB};
use crate::lattice::{Box3, Labels3};

/// The grey of a walled face of the box.
pub const WALL_RGB: [u8; 3] = [128, 128, 136];

/// Pixels across the largest axis the pictures aim for.
const TARGET: usize = 320;

/// A plane through the box: which axis is held at a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// z = const: x right, y up.
    Xy,
    /// y = const: x right, z up.
    Xz,
    /// x = const: y right, z up.
    Yz,
}

impl Plane {
    /// The axes drawn right and up, and the one held.
    fn axes(self) -> (usize, usize, usize) {
        match self {
            Plane::Xy => (0, 1, 2),
            Plane::Xz => (0, 2, 1),
            Plane::Yz => (1, 2, 0),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Plane::Xy => "xy",
            Plane::Xz => "xz",
            Plane::Yz => "yz",
        }
    }
}

fn extent(shape: Box3, axis: usize) -> usize {
    [shape.width, shape.height, shape.depth][axis]
}

/// Pixels per site for pictures of `shape`: the largest axis about [`TARGET`] pixels.
pub fn slice_scale(shape: Box3) -> usize {
    let m = shape.width.max(shape.height).max(shape.depth);
    (TARGET / m.max(1)).clamp(1, 8)
}

/// The colour of cell `id`: the cavity or medium blue, a bubble pale.
fn fill(id: u32) -> [u8; 3] {
    if id == 0 {
        CAVITY_RGB
    } else {
        bubble_rgb(id)
    }
}

/// The slice of `labels` in `plane` at `at` along the held axis, `scale` pixels per site, with
/// a band `scale.max(2)` pixels wide on every walled edge.
pub fn slice_picture(labels: Labels3, plane: Plane, at: usize, scale: usize) -> Rgb {
    let shape = labels.shape;
    let (ar, au, ah) = plane.axes();
    let (nr, nu) = (extent(shape, ar), extent(shape, au));
    let at = at.min(extent(shape, ah) - 1);
    let band = scale.max(2);
    let walled = |a: usize| !shape.periodic[a];
    let (left, right) = if walled(ar) { (band, band) } else { (0, 0) };
    let (bottom, top) = if walled(au) { (band, band) } else { (0, 0) };
    let (pw, ph) = (left + nr * scale + right, top + nu * scale + bottom);
    let mut px = vec![0u8; pw * ph * 3];
    for chunk in px.chunks_mut(3) {
        chunk.copy_from_slice(&WALL_RGB);
    }
    let site = |r: usize, u: usize| -> u32 {
        let mut c = [0usize; 3];
        c[ar] = r;
        c[au] = u;
        c[ah] = at;
        labels.at(c[0], c[1], c[2])
    };
    for u in 0..nu {
        for r in 0..nr {
            let id = site(r, u);
            // Right and up neighbours in the plane, wrapped on periodic axes.
            let right_differs = if r + 1 < nr {
                site(r + 1, u) != id
            } else {
                shape.periodic[ar] && site(0, u) != id
            };
            let up_differs = if u + 1 < nu {
                site(r, u + 1) != id
            } else {
                shape.periodic[au] && site(r, 0) != id
            };
            let base = fill(id);
            let row0 = top + (nu - 1 - u) * scale;
            for j in 0..scale {
                for i in 0..scale {
                    let edge = (right_differs && i == scale - 1) || (up_differs && j == 0);
                    let rgb = if edge && scale > 1 {
                        BOUNDARY_RGB
                    } else {
                        base
                    };
                    let p = ((row0 + j) * pw + left + r * scale + i) * 3;
                    px[p..p + 3].copy_from_slice(&rgb);
                }
            }
        }
    }
    Rgb {
        width: pw,
        height: ph,
        pixels: px,
    }
}

/// The three mid-slices, each with its title: xy at z = D/2, xz at y = H/2, yz at x = W/2.
pub fn mid_slices(labels: Labels3) -> Vec<(String, Rgb)> {
    let s = labels.shape;
    let scale = slice_scale(s);
    [
        (Plane::Xy, s.depth / 2, "z"),
        (Plane::Xz, s.height / 2, "y"),
        (Plane::Yz, s.width / 2, "x"),
    ]
    .into_iter()
    .map(|(plane, at, held)| {
        (
            format!("{} at {held} = {at}", plane.name()),
            slice_picture(labels, plane, at, scale),
        )
    })
    .collect()
}

/// Writes `<stem>.png` and `<stem>.svg`: the three mid-slices side by side, labelled.
pub fn write_slices(labels: Labels3, stem: &Path) -> Result<()> {
    write_panels(&mid_slices(labels), stem)
}

/// Writes `path` (a GIF): the xy slice at z = 0, 1, …, D − 1, `delay_cs` hundredths of a
/// second per frame, looping.
pub fn write_depth_gif(labels: Labels3, delay_cs: u16, path: &Path) -> Result<()> {
    let scale = slice_scale(labels.shape);
    let frames: Vec<Rgb> = (0..labels.shape.depth)
        .map(|z| slice_picture(labels, Plane::Xy, z, scale))
        .collect();
    write_gif(&frames, delay_cs, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pixel(rgb: &Rgb, x: usize, y: usize) -> [u8; 3] {
        let p = (y * rgb.width + x) * 3;
        [rgb.pixels[p], rgb.pixels[p + 1], rgb.pixels[p + 2]]
    }

    #[test]
    fn a_slice_shows_the_sites_of_its_plane_with_walls_outside() {
        // 4 × 3 × 2, walled in y: id = 1 + x on z = 0, id 0 (the medium) on z = 1.
        let shape = Box3 {
            width: 4,
            height: 3,
            depth: 2,
            periodic: [true, false, true],
        };
        let ids: Vec<u32> = (0..shape.sites())
            .map(|i| {
                let (x, _, z) = shape.coords(i);
                if z == 0 {
                    1 + x as u32
                } else {
                    0
                }
            })
            .collect();
        let labels = Labels3::new(shape, &ids).unwrap();
        let xy = slice_picture(labels, Plane::Xy, 0, 1);
        // Walled y: a 2-pixel band above and below, none left and right.
        assert_eq!((xy.width, xy.height), (4, 3 + 4));
        assert_eq!(pixel(&xy, 0, 0), WALL_RGB);
        assert_eq!(pixel(&xy, 2, 3), bubble_rgb(3));
        let xz = slice_picture(labels, Plane::Xz, 1, 1);
        assert_eq!((xz.width, xz.height), (4, 2));
        // z up: the top row is z = 1, the medium.
        assert_eq!(pixel(&xz, 0, 0), CAVITY_RGB);
        assert_eq!(pixel(&xz, 3, 1), bubble_rgb(4));
        let yz = slice_picture(labels, Plane::Yz, 2, 3);
        assert_eq!((yz.width, yz.height), (3 + 3 + 3 * 3, 6));
        assert_eq!(pixel(&yz, 1, 5), WALL_RGB);
        // The boundary between z = 0 (id 3) and z = 1 (the medium): the top pixel row of the
        // lower sites.
        assert_eq!(pixel(&yz, 4, 3), BOUNDARY_RGB);
        assert_eq!(pixel(&yz, 4, 4), bubble_rgb(3));
    }
}

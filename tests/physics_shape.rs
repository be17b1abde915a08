//! Eccentricity and moments of rasterised shapes against their formulas.

use approx::assert_abs_diff_eq;
use froth::geometry::{rasterise, CavityOutline, CavityShape};
use froth::measure::shape_of_sites;

#[test]
fn rectangles_give_one_minus_side_ratio_exactly() {
    for (w, h) in [(10, 5), (7, 21), (30, 30), (1, 4), (64, 33)] {
        let s = shape_of_sites((0..h).flat_map(|y| (0..w).map(move |x| (x, y)))).unwrap();
        let expected = 1.0 - (w.min(h) as f64) / (w.max(h) as f64);
        assert_abs_diff_eq!(s.eccentricity, expected, epsilon = 1e-12);
        assert_abs_diff_eq!(s.l1, (w.max(h) as f64).powi(2) / 12.0, epsilon = 1e-9);
        assert_eq!(s.area, (w * h) as u64);
        assert_abs_diff_eq!(s.x, (w - 1) as f64 / 2.0, epsilon = 1e-12);
    }
}

#[test]
fn rasterised_ellipses_match_the_continuum() {
    // The moments of a filled ellipse give sqrt(l2/l1) = b/a; rasterisation errors are O(1/a).
    for (a, b, angle) in [
        (40.0, 20.0, 0.0),
        (30.0, 10.0, 30.0),
        (25.0, 25.0, 0.0),
        (50.0, 16.6, -60.0),
    ] {
        let (w, h) = (140, 140);
        let area = std::f64::consts::PI * a * b;
        let outline = CavityOutline::new(CavityShape::Ellipse, area, a / b, angle, w, h);
        let mask = rasterise(&outline, w, h);
        let sites = mask
            .iter()
            .enumerate()
            .filter(|(_, &m)| m)
            .map(|(i, _)| ((i % w) as i64, (i / w) as i64));
        let s = shape_of_sites(sites).unwrap();
        assert_abs_diff_eq!(s.eccentricity, 1.0 - b / a, epsilon = 0.02);
        assert!(
            (s.area as f64 / area - 1.0).abs() < 0.02,
            "area {} vs {area}",
            s.area
        );
        if a != b {
            let d = (s.orientation_deg - angle).rem_euclid(180.0);
            assert!(
                d.min(180.0 - d) < 1.0,
                "orientation {} vs {angle}",
                s.orientation_deg
            );
        } else {
            assert!(
                s.eccentricity < 0.01,
                "a disc is round: e = {}",
                s.eccentricity
            );
        }
    }
}

#[test]
fn aligned_rectangular_cavities_have_exact_sides() {
    let outline = CavityOutline::new(CavityShape::Rectangle, 35.0 * 63.0, 2.0, 0.0, 171, 148);
    let mask = rasterise(&outline, 171, 148);
    let sites: Vec<(i64, i64)> = mask
        .iter()
        .enumerate()
        .filter(|(_, &m)| m)
        .map(|(i, _)| ((i % 171) as i64, (i / 171) as i64))
        .collect();
    let s = shape_of_sites(sites.iter().copied()).unwrap();
    let (nx, ny) = (66.0, 33.0); // round(sqrt(2205·2)) = 66, round(2205/66) = 33
    assert_eq!(s.area, (nx * ny) as u64);
    assert_abs_diff_eq!(s.eccentricity, 1.0 - ny / nx, epsilon = 1e-12);
}

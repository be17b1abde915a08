//! The wall-network stress σ = (1/A) Σ w · ℓ ⊗ ℓ / |ℓ| on foams whose answer is known:
//! hand-built lattices of straight walls give their chords and σ exactly; a hexagonal foam is
//! isotropic; sliding its rows shears σ as the affine map of the slide does, oddly in γ; the
//! cavity's walls enter with their weight.

use froth::cells::kind;
use froth::config::{Arrangement, BoundaryY, Config, InitSource};
use froth::io::npy::Labels;
use froth::measure::stress::{chord_stress, wall_chords, wall_stress};
use froth::measure::texture::Sym2;
use froth::shear::ShearState;

/// A foam built from labels (row-major, y = 0 first; id 0 the cavity, here absent).
fn assemble(labels: &Labels, boundary: &str) -> froth::Simulation {
    let text = format!(
        "[model]\nboundary_y = \"{boundary}\"\nneighbor_order = 1\n[foam]\nbubble_area = 8\n[cavity]\narea_ratio = 0.0"
    );
    let cfg = Config::from_toml_str(&text, "t.toml", None).unwrap();
    froth::init::assemble(&cfg, labels, None, 1).unwrap()
}

fn labels(width: usize, height: usize, id: impl Fn(usize, usize) -> u32) -> Labels {
    let mut ids = Vec::with_capacity(width * height);
    for y in 0..height {
        for x in 0..width {
            ids.push(id(x, y));
        }
    }
    Labels { width, height, ids }
}

/// Chords made canonical (pointing into dx > 0, or dy > 0 when dx = 0) and sorted.
fn canonical(mut chords: Vec<(f64, f64, f64)>) -> Vec<(f64, f64, f64)> {
    for c in &mut chords {
        if c.0 < 0.0 || (c.0 == 0.0 && c.1 < 0.0) {
            *c = (-c.0, -c.1, c.2);
        }
    }
    chords.sort_by(|a, b| a.partial_cmp(b).unwrap());
    chords
}

fn close(a: &Sym2, b: &Sym2, tol: f64) -> bool {
    (a.xx - b.xx).abs() < tol && (a.xy - b.xy).abs() < tol && (a.yy - b.yy).abs() < tol
}

/// Four rectangular bubbles 6 wide and 4 tall, 2 × 2 on a periodic 12 × 8 lattice: every
/// corner where they meet is a four-fold vertex, each pair of side-by-side bubbles shares two
/// straight walls (one across the periodic edge), the diagonal pairs none. So 8 chords, four
/// (6, 0) and four (0, 4), and σ = (1/96)(4·6 x⊗x + 4·4 y⊗y) = diag(1/4, 1/6) exactly.
#[test]
fn rectangles_meeting_at_four_fold_vertices_give_their_straight_walls() {
    let lab = labels(12, 8, |x, y| 1 + (x / 6) as u32 + 2 * (y / 4) as u32);
    let sim = assemble(&lab, "periodic");
    let chords = canonical(wall_chords(&sim.grid, &sim.cells, 1.0));
    let mut expected = vec![(0.0, 4.0, 1.0); 4];
    expected.extend([(6.0, 0.0, 1.0); 4]);
    assert_eq!(chords, expected);
    let s = wall_stress(&sim.grid, &sim.cells, 1.0);
    assert_eq!((s.walls, s.skipped), (8, 0));
    let exact = Sym2 {
        xx: 0.25,
        xy: 0.0,
        yy: 1.0 / 6.0,
    };
    assert!(close(&s.sigma, &exact, 1e-12), "{:?}", s.sigma);
}

/// Bricks 4 wide and 2 tall in rows offset by 2, periodic: trivalent vertices, every brick
/// with one vertical wall of length 2 and two horizontal ones of length 2, so 3 walls a brick
/// and σ = (1/8)(2·2 x⊗x + 2 y⊗y) = diag(1/2, 1/4) exactly.
#[test]
fn a_brick_wall_has_three_straight_walls_a_brick() {
    let (cols, rows) = (6, 8);
    let lab = labels(4 * cols, 2 * rows, |x, y| {
        let r = y / 2;
        let c = ((x + 4 * cols - 2 * (r % 2)) % (4 * cols)) / 4;
        (r * cols + c + 1) as u32
    });
    let sim = assemble(&lab, "periodic");
    let chords = canonical(wall_chords(&sim.grid, &sim.cells, 1.0));
    let n = cols * rows;
    let mut expected = vec![(0.0, 2.0, 1.0); n];
    expected.extend(vec![(2.0, 0.0, 1.0); 2 * n]);
    assert_eq!(chords, expected);
    let s = wall_stress(&sim.grid, &sim.cells, 1.0);
    assert_eq!((s.walls, s.skipped), (3 * n, 0));
    let exact = Sym2 {
        xx: 0.5,
        xy: 0.0,
        yy: 0.25,
    };
    assert!(close(&s.sigma, &exact, 1e-12), "{:?}", s.sigma);
}

/// Vertical stripes 3 wide on a 12 × 10 lattice: with periodic y each wall has no vertex and
/// winds once round the lattice, its chord its period (0, 10); between y walls it ends on
/// them, its chord again (0, 10). Either way σ = (1/120) · 4 · 10 y⊗y. A bubble inside
/// another has a closed wall that does not wind: no chord, skipped. One bubble: no wall.
#[test]
fn straight_stripes_and_an_enclosed_bubble() {
    let lab = labels(12, 10, |x, _| 1 + (x / 3) as u32);
    for boundary in ["periodic", "walls"] {
        let sim = assemble(&lab, boundary);
        let chords = canonical(wall_chords(&sim.grid, &sim.cells, 1.0));
        assert_eq!(chords, vec![(0.0, 10.0, 1.0); 4], "{boundary}");
        let s = wall_stress(&sim.grid, &sim.cells, 1.0);
        assert_eq!((s.walls, s.skipped), (4, 0));
        let exact = Sym2 {
            xx: 0.0,
            xy: 0.0,
            yy: 1.0 / 3.0,
        };
        assert!(close(&s.sigma, &exact, 1e-12), "{boundary}: {:?}", s.sigma);
    }
    let island = labels(12, 10, |x, y| {
        if (4..7).contains(&x) && (3..6).contains(&y) {
            2
        } else {
            1
        }
    });
    let sim = assemble(&island, "periodic");
    let s = wall_stress(&sim.grid, &sim.cells, 1.0);
    assert_eq!((s.walls, s.skipped, s.sigma), (0, 1, Sym2::ZERO));
    // Two bubbles in a 2 × 2 checkerboard of squares: every corner where they meet is an
    // a b / b a crossing, passed as if the smaller id held it, so each square of the larger
    // id is enclosed by a closed wall: no chord, both skipped.
    let board = labels(12, 12, |x, y| 1 + ((x / 6 + y / 6) % 2) as u32);
    let sim = assemble(&board, "periodic");
    let s = wall_stress(&sim.grid, &sim.cells, 1.0);
    assert_eq!((s.walls, s.skipped, s.sigma), (0, 2, Sym2::ZERO));
    let one = labels(12, 10, |_, _| 1);
    for boundary in ["periodic", "walls"] {
        let sim = assemble(&one, boundary);
        let s = wall_stress(&sim.grid, &sim.cells, 1.0);
        assert_eq!((s.walls, s.skipped, s.sigma), (0, 0, Sym2::ZERO));
    }
}

fn hexagonal(boundary: BoundaryY, area: u32, cavity: f64) -> froth::Simulation {
    let mut c = Config::default();
    c.foam.init = InitSource::Generated(Arrangement::Hexagonal);
    c.foam.bubbles_x = 8;
    c.foam.bubbles_y = 8;
    c.foam.bubble_area = area;
    c.cavity.area_ratio = cavity;
    c.model.boundary_y = boundary;
    froth::init::prepare(&c).unwrap()
}

/// A periodic hexagonal foam of 8 × 8 bubbles of 80 sites, relaxed: every vertex trivalent,
/// so exactly 3 walls a bubble and none skipped; σ isotropic, |σxy| and |σxx − σyy| under 3 %
/// of the trace (measured 0.4 % and 1.7 %), the trace a honeycomb's, 3·side / area
/// = 0.2081 per site, within 2 % (measured 0.2085).
#[test]
fn a_hexagonal_foam_has_an_isotropic_wall_stress() {
    let sim = hexagonal(BoundaryY::Periodic, 80, 0.0);
    let bubbles = sim.cells.ids_of_kind(kind::BUBBLE).count();
    let s = wall_stress(&sim.grid, &sim.cells, 1.0);
    assert_eq!((s.walls, s.skipped), (3 * bubbles, 0));
    let tr = s.sigma.trace();
    assert!(s.sigma.xy.abs() < 0.03 * tr, "{:?}", s.sigma);
    assert!((s.sigma.xx - s.sigma.yy).abs() < 0.03 * tr, "{:?}", s.sigma);
    let side = (2.0 * 80.0 / (3.0 * 3f64.sqrt())).sqrt();
    let honeycomb = 3.0 * side / 80.0;
    assert!((tr / honeycomb - 1.0).abs() < 0.02, "{tr} vs {honeycomb}");
}

/// Sliding the rows by s(y) = H·γ·(H − 1 − y)/(H − 1) (walls at top and bottom, where the
/// slide is the study's; with periodic y it would tear the foam along the seam) maps the
/// vertices by F = [[1, −g], [0, 1]], g = H·γ/(H − 1), up to lattice rounding. σxy then has
/// the sign and nearly the size of (1/A) Σ Fℓ ⊗ Fℓ / |Fℓ| over the unslid chords ℓ, and is
/// odd in γ. Nearly: a lattice vertex sits between two rows and, where one of them is a single
/// bubble's (a T-shaped junction), moves with the other, so each vertex is off the affine map
/// by up to half the slide between its rows. That leaves σxy up to 16 % short of the affine
/// prediction on bubbles of 80 sites (measured 1.005, 0.996, 0.844, 0.879 of it for γ = 0.1,
/// −0.1, 0.2, −0.2) and 5 % short on bubbles of 200 (measured 0.977, 0.984, 0.963, 0.952):
/// bounds of 20 % and 8 % below, 2 % above. The slide keeps every wall (176) and skips none;
/// σxy(γ) − σxy(0) and σxy(−γ) − σxy(0) cancel within 5 % of either (measured
/// ≤ 2.5 %).
#[test]
fn sliding_the_rows_shears_the_wall_stress_as_the_slide_does() {
    for (area, short) in [(80, 0.20), (200, 0.08)] {
        let base = hexagonal(BoundaryY::Walls, area, 0.0);
        let s0 = wall_stress(&base.grid, &base.cells, 1.0);
        let chords0 = wall_chords(&base.grid, &base.cells, 1.0);
        let h = base.grid.height() as f64;
        let mut sheared = Vec::new();
        for gamma in [0.1, -0.1, 0.2, -0.2] {
            let mut sim = base.clone();
            ShearState::new(sim.grid.height()).slide_to(&mut sim.grid, gamma);
            let s = wall_stress(&sim.grid, &sim.cells, 1.0);
            let g = h * gamma / (h - 1.0);
            let affine: Vec<(f64, f64, f64)> = chords0
                .iter()
                .map(|&(dx, dy, w)| (dx - g * dy, dy, w))
                .collect();
            let predicted = chord_stress(&affine, sim.grid.sites() as f64);
            let ratio = s.sigma.xy / predicted.xy;
            eprintln!(
                "area {area}, γ = {gamma}: σxy {:.6} predicted {:.6} ratio {ratio:.3}",
                s.sigma.xy, predicted.xy
            );
            assert_eq!(s.sigma.xy.signum(), -gamma.signum(), "{:?}", s.sigma);
            assert!(
                ratio > 1.0 - short && ratio < 1.02,
                "area {area}, γ = {gamma}: σ = {:?}, affine {predicted:?}",
                s.sigma
            );
            assert_eq!((s.walls, s.skipped), (s0.walls, 0));
            sheared.push(s.sigma.xy - s0.sigma.xy);
        }
        for pair in sheared.chunks(2) {
            let odd = (pair[0] + pair[1]).abs() / (pair[0] - pair[1]).abs();
            assert!(odd < 0.05, "area {area}: {pair:?}");
        }
    }
}

/// A periodic hexagonal foam around a cavity of 4 bubble areas: the cavity's walls (bubble –
/// cavity chords) enter σ with their weight, σ is affine in it, weight 0 is σ without them,
/// and the walls themselves do not depend on it.
#[test]
fn the_cavity_walls_enter_with_their_weight() {
    let sim = hexagonal(BoundaryY::Periodic, 80, 4.0);
    let area = sim.grid.sites() as f64;
    let marked = wall_chords(&sim.grid, &sim.cells, 0.5);
    let cavity = marked.iter().filter(|c| c.2 == 0.5).count();
    assert!(cavity >= 6, "{cavity} walls round the cavity");
    let bubbles_only: Vec<(f64, f64, f64)> =
        marked.iter().copied().filter(|c| c.2 == 1.0).collect();
    let s: Vec<_> = [0.0, 1.0, 2.0]
        .iter()
        .map(|&w| wall_stress(&sim.grid, &sim.cells, w))
        .collect();
    assert_eq!(s[0].sigma, chord_stress(&bubbles_only, area));
    assert!(s.iter().all(|x| x.walls == marked.len() && x.skipped == 0));
    let perimeter: f64 = marked
        .iter()
        .filter(|c| c.2 == 0.5)
        .map(|c| c.0.hypot(c.1))
        .sum();
    // Σ w ℓ⊗ℓ/|ℓ| has trace Σ w |ℓ|: each unit of weight adds the cavity's chord perimeter.
    for k in 1..3 {
        let step = s[k].sigma.trace() - s[k - 1].sigma.trace();
        assert!(
            (step - perimeter / area).abs() < 1e-12,
            "{step} {}",
            perimeter / area
        );
    }
    assert!(close(
        &s[2].sigma.sub(&s[1].sigma),
        &s[1].sigma.sub(&s[0].sigma),
        1e-12
    ));
    assert!(s[1].sigma.trace() > s[0].sigma.trace() * 1.03, "{:?}", s);
}

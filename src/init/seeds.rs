//! Bubble seeds and the nearest-seed (Voronoi) labelling of the lattice.

use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

/// Lattice size for `nx × ny` hexagonal bubbles of `area` sites.
pub fn hexagonal_dimensions(nx: usize, ny: usize, area: f64) -> (usize, usize) {
    let a = (2.0 * area / 3f64.sqrt()).sqrt();
    let w = (nx as f64 * a).round().max(1.0) as usize;
    let h = (ny as f64 * a * 3f64.sqrt() / 2.0).round().max(1.0) as usize;
    (w, h)
}

/// Seeds on a triangular lattice filling `width × height`: every other row shifted by half.
pub fn hexagonal_seeds(nx: usize, ny: usize, width: usize, height: usize) -> Vec<(f64, f64)> {
    let (sx, sy) = (width as f64 / nx as f64, height as f64 / ny as f64);
    let mut seeds = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let shift = if j % 2 == 1 { 0.5 } else { 0.0 };
        for i in 0..nx {
            seeds.push(((i as f64 + 0.25 + shift) * sx, (j as f64 + 0.5) * sy));
        }
    }
    seeds
}

/// `n` random seeds no closer than a fraction of the mean spacing (random sequential addition,
/// the exclusion shrinking if the domain fills up).
pub fn voronoi_seeds(
    n: usize,
    width: usize,
    height: usize,
    periodic_y: bool,
    rng: &mut Xoshiro256PlusPlus,
) -> Vec<(f64, f64)> {
    let (w, h) = (width as f64, height as f64);
    let spacing = (w * h / n as f64).sqrt();
    let mut min_d2 = (0.7 * spacing).powi(2);
    let mut seeds: Vec<(f64, f64)> = Vec::with_capacity(n);
    let mut failures = 0;
    while seeds.len() < n {
        let p = (rng.random::<f64>() * w, rng.random::<f64>() * h);
        let ok = seeds
            .iter()
            .all(|&q| distance2(p, q, w, h, periodic_y) >= min_d2);
        if ok {
            seeds.push(p);
            failures = 0;
        } else {
            failures += 1;
            if failures > 1000 {
                min_d2 *= 0.8;
                failures = 0;
            }
        }
    }
    seeds
}

/// Squared distance with x periodic and y periodic if asked.
fn distance2(p: (f64, f64), q: (f64, f64), w: f64, h: f64, periodic_y: bool) -> f64 {
    let mut dx = (p.0 - q.0).abs();
    dx = dx.min(w - dx);
    let mut dy = (p.1 - q.1).abs();
    if periodic_y {
        dy = dy.min(h - dy);
    }
    dx * dx + dy * dy
}

/// Labels every unmasked site with `first_id + index` of its nearest seed (site centres at
/// half-integers). Masked sites get `masked_id`. With `weights`, nearest by power distance
/// |p − s|² − weight (a Laguerre diagram: heavier seeds take larger cells, each convex, so
/// connected, or empty). Ties go to the lower index. Uses a bucket grid searched ring by ring.
#[allow(clippy::too_many_arguments)]
pub fn nearest_seed_labels(
    seeds: &[(f64, f64)],
    weights: Option<&[f64]>,
    width: usize,
    height: usize,
    periodic_y: bool,
    mask: &[bool],
    masked_id: u32,
    first_id: u32,
) -> Vec<u32> {
    let (w, h) = (width as f64, height as f64);
    let spacing = (w * h / seeds.len().max(1) as f64).sqrt().max(1.0);
    let nbx = ((w / spacing).floor() as usize).max(1);
    let nby = ((h / spacing).floor() as usize).max(1);
    let (bw, bh) = (w / nbx as f64, h / nby as f64);
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); nbx * nby];
    for (i, &(sx, sy)) in seeds.iter().enumerate() {
        let bx = ((sx / bw) as usize).min(nbx - 1);
        let by = ((sy / bh) as usize).min(nby - 1);
        buckets[by * nbx + bx].push(i as u32);
    }
    let max_ring = nbx.max(nby);
    let weight = |s: u32| weights.map_or(0.0, |w| w[s as usize]);
    // No seed beyond a ring can undercut its distance by more than the largest weight.
    let max_weight = weights.map_or(0.0, |w| w.iter().copied().fold(0.0, f64::max));
    let mut labels = vec![masked_id; width * height];
    for y in 0..height {
        for x in 0..width {
            if mask[y * width + x] {
                continue;
            }
            let p = (x as f64 + 0.5, y as f64 + 0.5);
            let (bx, by) = (
                ((p.0 / bw) as usize).min(nbx - 1) as i64,
                ((p.1 / bh) as usize).min(nby - 1) as i64,
            );
            let mut best = (f64::INFINITY, u32::MAX);
            for ring in 0..=max_ring as i64 {
                for dy in -ring..=ring {
                    for dx in -ring..=ring {
                        if dx.abs() != ring && dy.abs() != ring {
                            continue;
                        }
                        let cx = (bx + dx).rem_euclid(nbx as i64) as usize;
                        let cy = by + dy;
                        let cy = if periodic_y {
                            cy.rem_euclid(nby as i64) as usize
                        } else if (0..nby as i64).contains(&cy) {
                            cy as usize
                        } else {
                            continue;
                        };
                        for &s in &buckets[cy * nbx + cx] {
                            let d = distance2(p, seeds[s as usize], w, h, periodic_y) - weight(s);
                            if d < best.0 || (d == best.0 && s < best.1) {
                                best = (d, s);
                            }
                        }
                    }
                }
                // Everything beyond this ring is at least `ring` buckets away.
                let reach = ring as f64 * bw.min(bh);
                if best.1 != u32::MAX && best.0 <= reach * reach - max_weight {
                    break;
                }
            }
            labels[y * width + x] = first_id + best.1;
        }
    }
    labels
}

/// Power-diagram weights (squared radii) for `n` seeds on `sites` lattice sites, from sizes
/// drawn log-normal with SD `sigma` of log size and mean size `sites / n`: cell i tends to
/// area ∝ its size. Each weight is the squared radius of a disk of that area.
pub fn lognormal_weights(
    n: usize,
    sites: usize,
    sigma: f64,
    rng: &mut Xoshiro256PlusPlus,
) -> Vec<f64> {
    let mean = sites as f64 / n.max(1) as f64;
    (0..n)
        .map(|_| {
            // Box–Muller from two uniforms in (0, 1].
            let (u1, u2) = (1.0 - rng.random::<f64>(), rng.random::<f64>());
            let z = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            let size = mean * (sigma * z - 0.5 * sigma * sigma).exp();
            size / std::f64::consts::PI
        })
        .collect()
}

//! Bubble seeds and the nearest-seed (Voronoi) labelling of the lattice.

use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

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
/// the exclusion shrinking if the domain fills up). A candidate is tested against the seeds in
/// its bucket and the eight around it (buckets at least the exclusion distance wide), which
/// gives the same decisions as testing every seed: the same seeds, in O(n) rather than O(n²)
/// (262 144 seeds took over five minutes the old way).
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
    // The exclusion only shrinks, so buckets sized for the first one serve throughout.
    let buckets = Buckets::new(w, h, min_d2.sqrt());
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); buckets.nx * buckets.ny];
    let mut seeds: Vec<(f64, f64)> = Vec::with_capacity(n);
    let mut failures = 0;
    while seeds.len() < n {
        let p = (rng.random::<f64>() * w, rng.random::<f64>() * h);
        let ok = buckets.around(p, periodic_y).all(|b| {
            members[b]
                .iter()
                .all(|&i| distance2(p, seeds[i], w, h, periodic_y) >= min_d2)
        });
        if ok {
            members[buckets.of(p)].push(seeds.len());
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

/// A grid of nx × ny buckets over a w × h domain, each at least `side` wide and high.
struct Buckets {
    nx: usize,
    ny: usize,
    bw: f64,
    bh: f64,
}

impl Buckets {
    fn new(w: f64, h: f64, side: f64) -> Self {
        let count = |extent: f64| ((extent / side.max(1e-9)).floor() as usize).clamp(1, 1 << 16);
        let (nx, ny) = (count(w), count(h));
        Self {
            nx,
            ny,
            bw: w / nx as f64,
            bh: h / ny as f64,
        }
    }

    fn cell(&self, p: (f64, f64)) -> (usize, usize) {
        (
            ((p.0 / self.bw) as usize).min(self.nx - 1),
            ((p.1 / self.bh) as usize).min(self.ny - 1),
        )
    }

    fn of(&self, p: (f64, f64)) -> usize {
        let (x, y) = self.cell(p);
        y * self.nx + x
    }

    /// The buckets within one of `p`'s, x wrapping, y wrapping when periodic (a bucket may come
    /// twice on a grid under three buckets across, which only repeats a test).
    fn around(&self, p: (f64, f64), periodic_y: bool) -> impl Iterator<Item = usize> + '_ {
        let (cx, cy) = self.cell(p);
        (-1i64..=1).flat_map(move |dy| {
            let y = cy as i64 + dy;
            let y = if periodic_y {
                Some(y.rem_euclid(self.ny as i64) as usize)
            } else {
                (0..self.ny as i64).contains(&y).then_some(y as usize)
            };
            (-1i64..=1).filter_map(move |dx| {
                let x = (cx as i64 + dx).rem_euclid(self.nx as i64) as usize;
                y.map(|y| y * self.nx + x)
            })
        })
    }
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

/// Power-diagram weights (squared radii) for `n` seeds on `sites` lattice sites, from
/// [`lognormal_sizes`]: cell i tends to area ∝ its size. Each weight is the squared radius of
/// a disk of that area.
pub fn lognormal_weights(
    n: usize,
    sites: usize,
    sigma: f64,
    rng: &mut Xoshiro256PlusPlus,
) -> Vec<f64> {
    let sizes = lognormal_sizes(n, sites, sigma, rng);
    sizes
        .into_iter()
        .map(|a| a / std::f64::consts::PI)
        .collect()
}

/// `n` sizes (areas, volumes) drawn log-normal with SD `sigma` of log size and mean
/// `sites / n`.
pub fn lognormal_sizes(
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
            mean * (sigma * z - 0.5 * sigma * sigma).exp()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// Random sequential addition testing every seed: what `voronoi_seeds` did before buckets.
    fn every_seed_tested(
        n: usize,
        width: usize,
        height: usize,
        periodic_y: bool,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Vec<(f64, f64)> {
        let (w, h) = (width as f64, height as f64);
        let mut min_d2 = (0.7 * (w * h / n as f64).sqrt()).powi(2);
        let (mut seeds, mut failures) = (Vec::<(f64, f64)>::new(), 0);
        while seeds.len() < n {
            let p = (rng.random::<f64>() * w, rng.random::<f64>() * h);
            if seeds
                .iter()
                .all(|&q| distance2(p, q, w, h, periodic_y) >= min_d2)
            {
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

    /// The bucketed search gives exactly the seeds of the exhaustive one, periodic or walled in
    /// y, on square, long and tiny domains and when the exclusion has to shrink (a domain
    /// packed past what random addition reaches at the first distance).
    #[test]
    fn buckets_give_the_seeds_of_the_exhaustive_search() {
        for (n, w, h, periodic) in [
            (400, 200, 200, true),
            (400, 200, 200, false),
            (300, 600, 40, true),
            (7, 9, 5, false),
            (2, 3, 3, true),
            (900, 60, 60, false),
        ] {
            let mut a = Xoshiro256PlusPlus::seed_from_u64(n as u64 + w as u64);
            let mut b = a.clone();
            assert_eq!(
                voronoi_seeds(n, w, h, periodic, &mut a),
                every_seed_tested(n, w, h, periodic, &mut b),
                "{n} seeds on {w}×{h}, periodic y: {periodic}"
            );
        }
    }
}

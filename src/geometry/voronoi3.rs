//! 3D Voronoi packings on the lattice: every site labelled by its nearest seed, the seeds of a
//! body-centred cubic packing (Kelvin-like truncated octahedra) and of a simple cubic one.
//! One definition shared by the 3D starts (`init`) and the tests of the 3D measurements.
//!
//! Site `(x, y, z)` stands for the point at its centre, `(x + ½, y + ½, z + ½)`, so seeds live
//! in the continuous box `[0, W) × [0, H) × [0, D)`. Distances are Euclidean, taken to the
//! nearest periodic image along periodic axes and straight across walled ones. A site at
//! exactly the same distance from two seeds goes to the seed listed first (the lower id).

use crate::lattice::Box3;

/// A seed point `(x, y, z)` in lattice units.
pub type Seed = (f64, f64, f64);

/// The id (1..=n, the seed's place in `seeds` plus one) of the nearest seed of every site, in
/// [`Box3::index`] order; ties go to the lower id. Empty `seeds` give all zeros.
///
/// Seeds are binned into boxes about one seed spacing wide, and each site searches the boxes
/// round its own in widening shells until no unvisited box can hold a seed as near as the best
/// one found (`≤`, so a tie is never missed): the same labels as comparing every seed, in time
/// proportional to the sites.
pub fn voronoi_labels(shape: Box3, seeds: &[Seed]) -> Vec<u32> {
    let mut labels = vec![0u32; shape.sites()];
    if seeds.is_empty() {
        return labels;
    }
    let lengths = [shape.width, shape.height, shape.depth].map(|l| l as f64);
    let spacing = (lengths.iter().product::<f64>() / seeds.len() as f64).cbrt();
    let bins: [usize; 3] = lengths.map(|l| ((l / spacing).floor() as usize).max(1));
    let bin_len: [f64; 3] = [0, 1, 2].map(|a| lengths[a] / bins[a] as f64);
    let bin_of = |p: [f64; 3], a: usize| -> usize {
        let b = (p[a].rem_euclid(lengths[a]) / bin_len[a]).floor() as usize;
        b.min(bins[a] - 1)
    };
    // Seeds by bin: `start[b]..start[b + 1]` indexes `order`.
    let flat = |b: [usize; 3]| (b[2] * bins[1] + b[1]) * bins[0] + b[0];
    let n_bins = bins[0] * bins[1] * bins[2];
    let mut count = vec![0usize; n_bins + 1];
    let bin_of_seed: Vec<usize> = seeds
        .iter()
        .map(|&(x, y, z)| {
            let p = [x, y, z];
            flat([bin_of(p, 0), bin_of(p, 1), bin_of(p, 2)])
        })
        .collect();
    for &b in &bin_of_seed {
        count[b + 1] += 1;
    }
    for b in 0..n_bins {
        count[b + 1] += count[b];
    }
    let start = count.clone();
    let mut fill = count;
    let mut order = vec![0usize; seeds.len()];
    for (s, &b) in bin_of_seed.iter().enumerate() {
        order[fill[b]] = s;
        fill[b] += 1;
    }
    let min_bin = bin_len.iter().cloned().fold(f64::INFINITY, f64::min);
    let max_ring = *bins.iter().max().unwrap() as i64;
    for (i, label) in labels.iter_mut().enumerate() {
        let (x, y, z) = shape.coords(i);
        let p = [x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5];
        let home = [bin_of(p, 0), bin_of(p, 1), bin_of(p, 2)].map(|b| b as i64);
        let mut best = (f64::INFINITY, usize::MAX);
        for r in 0..=max_ring {
            // Every box of this shell is at least (r − 1) box widths away along some axis.
            if best.1 != usize::MAX && (r - 1) as f64 * min_bin > best.0.sqrt() {
                break;
            }
            for_shell(r, |d| {
                let mut b = [0usize; 3];
                for a in 0..3 {
                    let v = home[a] + d[a];
                    let n = bins[a] as i64;
                    b[a] = if (0..n).contains(&v) {
                        v as usize
                    } else if shape.periodic[a] {
                        v.rem_euclid(n) as usize
                    } else {
                        return;
                    };
                }
                let f = flat(b);
                for &s in &order[start[f]..start[f + 1]] {
                    let d2 = distance2(shape, lengths, p, seeds[s]);
                    if d2 < best.0 || (d2 == best.0 && s < best.1) {
                        best = (d2, s);
                    }
                }
            });
        }
        *label = best.1 as u32 + 1;
    }
    labels
}

/// Calls `visit` with every offset of Chebyshev length exactly `r`.
fn for_shell(r: i64, mut visit: impl FnMut([i64; 3])) {
    for dz in -r..=r {
        for dy in -r..=r {
            let on_face = dz.abs() == r || dy.abs() == r;
            if on_face {
                for dx in -r..=r {
                    visit([dx, dy, dz]);
                }
            } else if r > 0 {
                visit([-r, dy, dz]);
                visit([r, dy, dz]);
            } else {
                visit([0, dy, dz]);
            }
        }
    }
}

/// Squared distance from site centre `p` to seed `s`, nearest image on periodic axes.
fn distance2(shape: Box3, lengths: [f64; 3], p: [f64; 3], s: Seed) -> f64 {
    let s = [s.0, s.1, s.2];
    let mut d2 = 0.0;
    for a in 0..3 {
        let mut d = (p[a] - s[a]).abs();
        if shape.periodic[a] {
            d = d.rem_euclid(lengths[a]);
            d = d.min(lengths[a] - d);
        }
        d2 += d * d;
    }
    d2
}

/// The centres of an `n[0] × n[1] × n[2]` grid of equal boxes filling `shape`: seeds of a
/// simple cubic packing, each site in the box its centre falls in (no ties).
pub fn cubic_seeds(shape: Box3, n: [usize; 3]) -> Vec<Seed> {
    let s = spacings(shape, n);
    let mut seeds = Vec::with_capacity(n[0] * n[1] * n[2]);
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                seeds.push((
                    (i as f64 + 0.5) * s[0],
                    (j as f64 + 0.5) * s[1],
                    (k as f64 + 0.5) * s[2],
                ));
            }
        }
    }
    seeds
}

/// The seeds of a body-centred cubic packing of `n[0] × n[1] × n[2]` conventional cubes
/// filling `shape`: each cube's corner `(i, j, k)·s` followed by its centre
/// `(i + ½, j + ½, k + ½)·s`, 2·n₀n₁n₂ seeds in z, y, x order. On a periodic box with at least
/// three cubes per axis the Voronoi cells are truncated octahedra (the Kelvin packing), each
/// with 14 faces: 8 hexagons to the cube's corner/centre neighbours, 6 squares along the axes.
pub fn bcc_seeds(shape: Box3, n: [usize; 3]) -> Vec<Seed> {
    let s = spacings(shape, n);
    let mut seeds = Vec::with_capacity(2 * n[0] * n[1] * n[2]);
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let (x, y, z) = (i as f64 * s[0], j as f64 * s[1], k as f64 * s[2]);
                seeds.push((x, y, z));
                seeds.push((x + 0.5 * s[0], y + 0.5 * s[1], z + 0.5 * s[2]));
            }
        }
    }
    seeds
}

fn spacings(shape: Box3, n: [usize; 3]) -> [f64; 3] {
    let l = [shape.width, shape.height, shape.depth];
    [0, 1, 2].map(|a| l[a] as f64 / n[a].max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(shape: Box3, seeds: &[Seed]) -> Vec<u32> {
        let lengths = [shape.width, shape.height, shape.depth].map(|l| l as f64);
        (0..shape.sites())
            .map(|i| {
                let (x, y, z) = shape.coords(i);
                let p = [x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5];
                let mut best = (f64::INFINITY, 0);
                for (s, &seed) in seeds.iter().enumerate() {
                    let d2 = distance2(shape, lengths, p, seed);
                    if d2 < best.0 {
                        best = (d2, s);
                    }
                }
                best.1 as u32 + 1
            })
            .collect()
    }

    /// A small deterministic generator, so the test needs no RNG stream.
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn binned_search_equals_comparing_every_seed() {
        let mut st = 7u64;
        for (periodic, n) in [
            ([true, true, true], 40),
            ([true, false, true], 17),
            ([false, false, false], 5),
            ([true, true, false], 1),
        ] {
            let shape = Box3 {
                width: 19,
                height: 13,
                depth: 11,
                periodic,
            };
            let seeds: Vec<Seed> = (0..n)
                .map(|_| {
                    (
                        19.0 * lcg(&mut st),
                        13.0 * lcg(&mut st),
                        11.0 * lcg(&mut st),
                    )
                })
                .collect();
            assert_eq!(voronoi_labels(shape, &seeds), brute(shape, &seeds));
        }
    }

    #[test]
    fn ties_go_to_the_seed_listed_first() {
        // Seeds at x = 0.5 and 2.5 on a 4-wide periodic ring: the site centres 1.5 and 3.5
        // are 1 from both (3.5 round the ring), so they go to the first seed.
        let shape = Box3 {
            width: 4,
            height: 1,
            depth: 1,
            periodic: [true; 3],
        };
        let seeds = [(0.5, 0.5, 0.5), (2.5, 0.5, 0.5)];
        assert_eq!(voronoi_labels(shape, &seeds), vec![1, 1, 2, 1]);
        assert_eq!(brute(shape, &seeds), vec![1, 1, 2, 1]);
    }

    #[test]
    fn cubic_seeds_cut_the_box_into_equal_boxes() {
        let shape = Box3 {
            width: 12,
            height: 8,
            depth: 6,
            periodic: [true, false, true],
        };
        let labels = voronoi_labels(shape, &cubic_seeds(shape, [3, 2, 2]));
        for (i, &label) in labels.iter().enumerate() {
            let (x, y, z) = shape.coords(i);
            let expected = ((z / 3) * 2 + y / 4) * 3 + x / 4 + 1;
            assert_eq!(label, expected as u32);
        }
    }
}

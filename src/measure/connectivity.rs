//! Connected pieces of cells under first-neighbour adjacency (x periodic, y as the grid says).

use crate::lattice::{BoundaryY, Grid};

/// For every cell id below `n_cells`, the sizes of its connected pieces, largest first.
pub fn pieces(grid: &Grid, n_cells: usize) -> Vec<Vec<usize>> {
    let labels = component_labels(grid);
    let mut sizes: Vec<Vec<usize>> = vec![Vec::new(); n_cells];
    let mut comp_size = vec![0usize; labels.count];
    let mut comp_cell = vec![0u32; labels.count];
    for (i, &c) in labels.labels.iter().enumerate() {
        comp_size[c as usize] += 1;
        comp_cell[c as usize] = labels.ids[i];
    }
    for (c, &size) in comp_size.iter().enumerate() {
        let id = comp_cell[c] as usize;
        if id < n_cells {
            sizes[id].push(size);
        }
    }
    for s in &mut sizes {
        s.sort_unstable_by(|a, b| b.cmp(a));
    }
    sizes
}

/// Component index of every interior site (row-major), with the site ids beside them.
pub struct Components {
    pub labels: Vec<u32>,
    pub ids: Vec<u32>,
    pub count: usize,
}

/// Flood-fills the interior into connected components of equal id.
pub fn component_labels(grid: &Grid) -> Components {
    let (w, h) = (grid.width(), grid.height());
    let ids = grid.interior();
    let mut labels = vec![u32::MAX; w * h];
    let mut count = 0u32;
    let mut stack = Vec::new();
    let periodic_y = grid.boundary_y() == BoundaryY::Periodic;
    for start in 0..w * h {
        if labels[start] != u32::MAX {
            continue;
        }
        let id = ids[start];
        labels[start] = count;
        stack.push(start);
        while let Some(s) = stack.pop() {
            let (x, y) = (s % w, s / w);
            let mut visit = |n: usize| {
                if labels[n] == u32::MAX && ids[n] == id {
                    labels[n] = count;
                    stack.push(n);
                }
            };
            visit(y * w + (x + 1) % w);
            visit(y * w + (x + w - 1) % w);
            if y + 1 < h {
                visit((y + 1) * w + x);
            } else if periodic_y {
                visit(x);
            }
            if y > 0 {
                visit((y - 1) * w + x);
            } else if periodic_y {
                visit((h - 1) * w + x);
            }
        }
        count += 1;
    }
    Components {
        labels,
        ids,
        count: count as usize,
    }
}

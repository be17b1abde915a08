//! Connected pieces of cells under first-neighbour adjacency (x periodic, y as the grid says).

use crate::lattice::{BoundaryY, FastDiv, Grid};

/// For every cell id below `n_cells`, the sizes of its connected pieces, largest first.
pub fn pieces(grid: &Grid, n_cells: usize) -> Vec<Vec<usize>> {
    let labels = component_labels(grid);
    let mut sizes: Vec<Vec<usize>> = vec![Vec::new(); n_cells];
    let mut comp_size = vec![0usize; labels.count];
    for &c in &labels.labels {
        comp_size[c as usize] += 1;
    }
    for (c, &size) in comp_size.iter().enumerate() {
        let id = labels.component_ids[c] as usize;
        if id < n_cells {
            sizes[id].push(size);
        }
    }
    for s in &mut sizes {
        s.sort_unstable_by(|a, b| b.cmp(a));
    }
    sizes
}

/// Component index of every interior site (row-major), and the cell id (or class) of each
/// component.
pub struct Components {
    pub labels: Vec<u32>,
    pub component_ids: Vec<u32>,
    pub count: usize,
}

/// Flood-fills the interior into connected components of equal id.
pub fn component_labels(grid: &Grid) -> Components {
    component_labels_by(grid, |id| id)
}

/// Flood-fills the interior into connected components of sites whose cell ids have equal
/// `class` (the id itself: the cells' pieces; 1 for the cells of chosen types and 0 for the
/// rest: the pieces of their union); `component_ids` holds each component's class.
pub fn component_labels_by(grid: &Grid, class: impl Fn(u32) -> u32) -> Components {
    let (w, h) = (grid.width(), grid.height());
    // A division by multiply: a site's coordinates cost a multiply, not two divisions (this
    // fill runs at every measured row); the ids are read in place, not copied (on 2048² a
    // copy would add 16 MiB to the peak).
    let by_width = FastDiv::new(w.max(1));
    let id_at = |s: usize| {
        let (y, x) = by_width.div_rem(s);
        class(grid.get(x, y))
    };
    let mut labels = vec![u32::MAX; w * h];
    let mut component_ids = Vec::new();
    let mut count = 0u32;
    let mut stack = Vec::new();
    let periodic_y = grid.boundary_y() == BoundaryY::Periodic;
    for start in 0..w * h {
        if labels[start] != u32::MAX {
            continue;
        }
        let id = id_at(start);
        component_ids.push(id);
        labels[start] = count;
        stack.push(start);
        while let Some(s) = stack.pop() {
            let (y, x) = by_width.div_rem(s);
            let mut visit = |n: usize| {
                if labels[n] == u32::MAX && id_at(n) == id {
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
        component_ids,
        count: count as usize,
    }
}

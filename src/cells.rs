//! The cell table: type, area and target area of every cell id.
//!
//! Ids `0..n` are the cells of the lattice (id 0 the cavity or medium, 1.. the bubbles); the
//! id `n` is the wall, a pseudo-cell of its own type so energy lookups never branch on it.

/// Cell types, used as indices into the energy tables: 0 the cavity or medium, 1.. the cell
/// types (1 the bubbles of the study's preset, the first type a config declares), and
/// [`WALL`](kind::WALL), the last index, the wall's.
pub mod kind {
    pub const CAVITY: u8 = 0;
    /// The medium is the cavity's type: one cell, the space around the others.
    pub const MEDIUM: u8 = CAVITY;
    pub const BUBBLE: u8 = 1;
    /// The wall's type, the last index of every table.
    pub const WALL: u8 = (COUNT - 1) as u8;
    /// Entries of every per-type table: the medium, up to [`MAX_CELL_TYPES`] cell types and
    /// the wall.
    pub const COUNT: usize = 16;
    /// Cell types a config may declare besides the medium.
    pub const MAX_CELL_TYPES: usize = COUNT - 2;

    pub fn name(k: u8) -> &'static str {
        match k {
            CAVITY => "cavity",
            BUBBLE => "bubble",
            WALL => "wall",
            _ => "cell",
        }
    }

    /// Whether type `k` is a cell type (neither the medium nor the wall).
    #[inline(always)]
    pub fn is_cell(k: u8) -> bool {
        k != CAVITY && k != WALL
    }
}

/// Read access to the cell table: the table itself, or a view of its parts borrowed while the
/// areas are being updated.
pub trait CellRead {
    fn kind(&self, id: u32) -> u8;
    fn area(&self, id: u32) -> i64;
    fn target(&self, id: u32) -> f64;
    /// The cell's perimeter on the energy's stencil (0 unless a perimeter term keeps it).
    fn perimeter(&self, id: u32) -> i64;
}

/// The table's columns, borrowed apart (see [`Cells::parts_mut`]).
#[derive(Debug, Clone, Copy)]
pub struct CellView<'a> {
    pub kinds: &'a [u8],
    pub areas: &'a [i64],
    pub targets: &'a [f64],
    pub perimeters: &'a [i64],
}

impl CellRead for CellView<'_> {
    #[inline(always)]
    fn kind(&self, id: u32) -> u8 {
        self.kinds[id as usize]
    }
    #[inline(always)]
    fn area(&self, id: u32) -> i64 {
        self.areas[id as usize]
    }
    #[inline(always)]
    fn target(&self, id: u32) -> f64 {
        self.targets[id as usize]
    }
    #[inline(always)]
    fn perimeter(&self, id: u32) -> i64 {
        self.perimeters[id as usize]
    }
}

impl CellRead for Cells {
    #[inline(always)]
    fn kind(&self, id: u32) -> u8 {
        Cells::kind(self, id)
    }
    #[inline(always)]
    fn area(&self, id: u32) -> i64 {
        Cells::area(self, id)
    }
    #[inline(always)]
    fn target(&self, id: u32) -> f64 {
        Cells::target(self, id)
    }
    #[inline(always)]
    fn perimeter(&self, id: u32) -> i64 {
        self.perimeters[id as usize]
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Cells {
    kinds: Vec<u8>,
    areas: Vec<i64>,
    targets: Vec<f64>,
    /// Perimeters on the energy's stencil, kept by the dynamics only while the Hamiltonian
    /// has a perimeter term (all 0 otherwise).
    perimeters: Vec<i64>,
}

impl Cells {
    /// A table for `kinds.len()` lattice cells plus the wall pseudo-cell.
    pub fn new(mut kinds: Vec<u8>, mut targets: Vec<f64>) -> Self {
        assert_eq!(kinds.len(), targets.len());
        kinds.push(kind::WALL);
        targets.push(0.0);
        let areas = vec![0; kinds.len()];
        let perimeters = vec![0; kinds.len()];
        Self {
            kinds,
            areas,
            targets,
            perimeters,
        }
    }

    /// Number of lattice cells (the wall excluded).
    pub fn len(&self) -> usize {
        self.kinds.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The id reserved for wall sites.
    pub fn wall_id(&self) -> u32 {
        self.len() as u32
    }

    #[inline(always)]
    pub fn kind(&self, id: u32) -> u8 {
        self.kinds[id as usize]
    }

    #[inline(always)]
    pub fn area(&self, id: u32) -> i64 {
        self.areas[id as usize]
    }

    #[inline(always)]
    pub fn target(&self, id: u32) -> f64 {
        self.targets[id as usize]
    }

    /// The cell's perimeter on the energy's stencil (kept only with a perimeter term).
    #[inline(always)]
    pub fn perimeter(&self, id: u32) -> i64 {
        self.perimeters[id as usize]
    }

    pub fn set_target(&mut self, id: u32, target: f64) {
        self.targets[id as usize] = target;
    }

    pub fn set_kind(&mut self, id: u32, k: u8) {
        self.kinds[id as usize] = k;
    }

    /// Moves one site from cell `from` to cell `to`.
    #[inline(always)]
    pub fn transfer(&mut self, from: u32, to: u32) {
        self.areas[from as usize] -= 1;
        self.areas[to as usize] += 1;
    }

    /// Recounts every area from the interior ids.
    pub fn recount<'a>(&mut self, ids: impl IntoIterator<Item = &'a u32>) {
        self.areas.iter_mut().for_each(|a| *a = 0);
        for &id in ids {
            self.areas[id as usize] += 1;
        }
    }

    /// Types and targets to read and every area and perimeter counter (the wall's included)
    /// to update, borrowed apart for the samplers' inner loops.
    pub fn parts_mut(&mut self) -> (&[u8], &mut [i64], &[f64], &mut [i64]) {
        (
            &self.kinds,
            &mut self.areas,
            &self.targets,
            &mut self.perimeters,
        )
    }

    /// Every perimeter counter, the wall's included (see [`CellRead::perimeter`]).
    pub fn perimeters_mut(&mut self) -> &mut [i64] {
        &mut self.perimeters
    }

    pub fn perimeters(&self) -> &[i64] {
        &self.perimeters[..self.len()]
    }

    /// Every id's type, area and target, the wall's included (last): one pass over all three.
    pub fn parts(&self) -> (&[u8], &[i64], &[f64]) {
        (&self.kinds, &self.areas, &self.targets)
    }

    /// Every area counter, the wall's included, for the parallel sampler.
    pub fn areas_mut(&mut self) -> &mut [i64] {
        &mut self.areas
    }

    pub fn areas(&self) -> &[i64] {
        &self.areas[..self.len()]
    }

    pub fn kinds(&self) -> &[u8] {
        &self.kinds[..self.len()]
    }

    /// Every id's type, the wall's included (last): what the energy's lookups index.
    pub fn kinds_with_wall(&self) -> &[u8] {
        &self.kinds
    }

    pub fn targets(&self) -> &[f64] {
        &self.targets[..self.len()]
    }

    /// Ids of the cells proper: every cell of a cell type (the bubbles), neither the cavity
    /// or medium nor the wall.
    pub fn cell_ids(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.len() as u32).filter(move |&id| kind::is_cell(self.kind(id)))
    }

    /// Ids of cells of the given type.
    pub fn ids_of_kind(&self, k: u8) -> impl Iterator<Item = u32> + '_ {
        (0..self.len() as u32).filter(move |&id| self.kind(id) == k)
    }
}

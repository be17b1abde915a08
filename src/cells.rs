//! The cell table: type, area and target area of every cell id.
//!
//! Ids `0..n` are the cells of the lattice (id 0 the cavity or medium, 1.. the bubbles); the
//! id `n` is the wall, a pseudo-cell of its own type so energy lookups never branch on it.

/// Cell types, used as indices into the energy tables.
pub mod kind {
    pub const CAVITY: u8 = 0;
    pub const BUBBLE: u8 = 1;
    pub const WALL: u8 = 2;
    pub const COUNT: usize = 3;

    pub fn name(k: u8) -> &'static str {
        match k {
            CAVITY => "cavity",
            BUBBLE => "bubble",
            _ => "wall",
        }
    }
}

/// Read access to the cell table: the table itself, or a view of its parts borrowed while the
/// areas are being updated.
pub trait CellRead {
    fn kind(&self, id: u32) -> u8;
    fn area(&self, id: u32) -> i64;
    fn target(&self, id: u32) -> f64;
}

/// The table's columns, borrowed apart (see [`Cells::parts_mut`]).
#[derive(Debug, Clone, Copy)]
pub struct CellView<'a> {
    pub kinds: &'a [u8],
    pub areas: &'a [i64],
    pub targets: &'a [f64],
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
}

#[derive(Debug, Clone, PartialEq)]
pub struct Cells {
    kinds: Vec<u8>,
    areas: Vec<i64>,
    targets: Vec<f64>,
}

impl Cells {
    /// A table for `kinds.len()` lattice cells plus the wall pseudo-cell.
    pub fn new(mut kinds: Vec<u8>, mut targets: Vec<f64>) -> Self {
        assert_eq!(kinds.len(), targets.len());
        kinds.push(kind::WALL);
        targets.push(0.0);
        let areas = vec![0; kinds.len()];
        Self {
            kinds,
            areas,
            targets,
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

    /// Types and targets to read and every area counter (the wall's included) to update, borrowed
    /// apart for the samplers' inner loops.
    pub fn parts_mut(&mut self) -> (&[u8], &mut [i64], &[f64]) {
        (&self.kinds, &mut self.areas, &self.targets)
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

    pub fn targets(&self) -> &[f64] {
        &self.targets[..self.len()]
    }

    /// Ids of cells of the given type.
    pub fn ids_of_kind(&self, k: u8) -> impl Iterator<Item = u32> + '_ {
        (0..self.len() as u32).filter(move |&id| self.kind(id) == k)
    }
}

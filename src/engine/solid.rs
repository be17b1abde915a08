//! Metropolis dynamics on the cubic lattice: the 2D engine's chain with the 3D lattice,
//! stencils and Hamiltonian (docs/3d.md). An engine of its own, so the 2D hot loops stay
//! exactly as they were (the 2D bench workloads' instruction counts unchanged).
//!
//! Two samplers drive the same chain. `Naive` is the reference: every attempt draws a site
//! and a copy neighbour uniformly. `Skip` keeps the set of boundary sites (sites with at least
//! one unlike copy neighbour, the wall included) exact; an attempt at any other site is a
//! no-op, so it draws the number of such attempts before the next boundary site from the
//! geometric law with p = B/N, then a uniform boundary site and a uniform copy neighbour, and
//! tries that copy as naive would. The MCS clock keeps its meaning.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use super::{Acceptor, MoveStats, Sampler};
use crate::cells::{kind, Cells};
use crate::hamiltonian::Hamiltonian3;
use crate::lattice::{Box3, FastDiv, Grid3, Neighborhood3};

/// The skip sampler's boundary sites, in the order its draws index them (kept in the
/// checkpoint, so a resumed run draws the same sites).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Boundary3Memory {
    pub members: Vec<u32>,
}

/// Sites with at least one unlike copy neighbour, by interior index ([`Box3::index`]).
#[derive(Debug, Clone)]
struct Boundary3 {
    /// Unlike copy neighbours of every site (the wall counts as unlike).
    unlike: Vec<u8>,
    members: Vec<u32>,
    /// Position of each site in `members`, `u32::MAX` when not a member.
    position: Vec<u32>,
}

impl Boundary3 {
    fn build(grid: &Grid3, copy_offsets: &[isize]) -> Self {
        let n = grid.sites();
        let shape = grid.shape();
        let raw = grid.raw();
        let mut unlike = vec![0u8; n];
        let mut members = Vec::new();
        let mut position = vec![u32::MAX; n];
        for (i, u) in unlike.iter_mut().enumerate() {
            let (x, y, z) = shape.coords(i);
            let idx = grid.index(x, y, z);
            let a = raw[idx];
            *u = copy_offsets
                .iter()
                .filter(|&&o| raw[(idx as isize + o) as usize] != a)
                .count() as u8;
            if *u > 0 {
                position[i] = members.len() as u32;
                members.push(i as u32);
            }
        }
        Self {
            unlike,
            members,
            position,
        }
    }

    fn restore(
        grid: &Grid3,
        copy_offsets: &[isize],
        memory: &Boundary3Memory,
    ) -> Result<Self, String> {
        let mut b = Self::build(grid, copy_offsets);
        let mut sorted = memory.members.clone();
        sorted.sort_unstable();
        let mut built = b.members.clone();
        built.sort_unstable();
        if sorted != built {
            return Err("the saved boundary sites are not the lattice's".into());
        }
        b.members = memory.members.clone();
        for (p, &m) in b.members.iter().enumerate() {
            b.position[m as usize] = p as u32;
        }
        Ok(b)
    }

    #[inline(always)]
    fn add(&mut self, i: usize, d: i32) {
        let before = self.unlike[i];
        let after = (before as i32 + d) as u8;
        self.unlike[i] = after;
        match (before, after) {
            (0, a) if a > 0 => self.insert(i),
            (b, 0) if b > 0 => self.remove(i),
            _ => {}
        }
    }

    #[inline(always)]
    fn set(&mut self, i: usize, count: u8) {
        let before = self.unlike[i];
        self.unlike[i] = count;
        if before == 0 && count > 0 {
            self.insert(i);
        } else if before > 0 && count == 0 {
            self.remove(i);
        }
    }

    #[inline(always)]
    fn insert(&mut self, i: usize) {
        self.position[i] = self.members.len() as u32;
        self.members.push(i as u32);
    }

    #[inline(always)]
    fn remove(&mut self, i: usize) {
        let p = self.position[i] as usize;
        let last = self.members.pop().expect("a member to remove");
        if last as usize != i {
            self.members[p] = last;
            self.position[last as usize] = p as u32;
        }
        self.position[i] = u32::MAX;
    }
}

/// A 3D lattice, its cells, its energy and the random stream that drives it.
#[derive(Debug, Clone)]
pub struct Simulation3 {
    pub grid: Grid3,
    pub cells: Cells,
    pub hamiltonian: Hamiltonian3,
    copy_neighborhood: Neighborhood3,
    copy_offsets: Vec<isize>,
    copy_shift: u32,
    width_div: FastDiv,
    height_div: FastDiv,
    pub rng: Xoshiro256PlusPlus,
    /// H tracked incrementally by summing accepted ΔH.
    energy: f64,
    pub mcs: u64,
    pub stats: MoveStats,
    /// While true, no copy may change a cavity site or grow the cavity (the start's healing).
    pub freeze_cavity: bool,
    /// Bit k: sites of type k never change and cells of type k never copy.
    pub frozen_kinds: u16,
    pub sampler: Sampler,
    acceptor: Acceptor,
    boundary: Option<Boundary3>,
    /// Refuse copies that would break a cell in two, judged on the 26 sites around the copy
    /// (see [`Simulation3::keeps_connected`]).
    pub connectivity: bool,
    /// Bit k: while `connectivity` is on, cells of type k are kept in one piece.
    pub connected_kinds: u16,
    /// Storage offsets of the 26 sites around a site, in [`CUBE`] order.
    cube: [isize; 26],
}

/// The 26 sites around a site, (dx, dy, dz), z slowest.
const CUBE: [(i32, i32, i32); 26] = {
    let mut out = [(0, 0, 0); 26];
    let mut n = 0;
    let mut i = 0i32;
    while i < 27 {
        let d = (i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
        if !(d.0 == 0 && d.1 == 0 && d.2 == 0) {
            out[n] = d;
            n += 1;
        }
        i += 1;
    }
    out
};

/// Bit j of entry i: cube sites i and j share a face.
const CUBE_FACES: [u32; 26] = {
    let mut out = [0u32; 26];
    let mut i = 0;
    while i < 26 {
        let mut j = 0;
        while j < 26 {
            let (a, b) = (CUBE[i], CUBE[j]);
            let d = (a.0 - b.0).abs() + (a.1 - b.1).abs() + (a.2 - b.2).abs();
            if d == 1 {
                out[i] |= 1 << j;
            }
            j += 1;
        }
        i += 1;
    }
    out
};

/// The cube sites that share a face with the centre.
const CENTRE_FACES: u32 = {
    let mut m = 0u32;
    let mut i = 0;
    while i < 26 {
        let a = CUBE[i];
        if a.0.abs() + a.1.abs() + a.2.abs() == 1 {
            m |= 1 << i;
        }
        i += 1;
    }
    m
};

/// Whether the cube sites `member` (held by the cell the centre site leaves) that share a
/// face with the centre lie in one face-connected piece of `member` inside the cube: the
/// cell then stays whole without the centre (pieces touching the centre only by an edge or a
/// corner were not joined through it).
pub fn cube_keeps_whole(member: u32) -> bool {
    let faces = member & CENTRE_FACES;
    if faces == 0 {
        return true;
    }
    let mut reach = 1u32 << faces.trailing_zeros();
    loop {
        let mut next = reach;
        let mut r = reach;
        while r != 0 {
            let i = r.trailing_zeros() as usize;
            next |= CUBE_FACES[i] & member;
            r &= r - 1;
        }
        if next == reach {
            break;
        }
        reach = next;
    }
    faces & !reach == 0
}

impl Simulation3 {
    pub fn new(
        grid: Grid3,
        mut cells: Cells,
        hamiltonian: Hamiltonian3,
        copy_neighborhood: Neighborhood3,
        seed: u64,
    ) -> Self {
        assert!(grid.pad() >= copy_neighborhood.reach().max(1));
        cells.recount(grid.interior_iter());
        hamiltonian.recount(&grid, &mut cells);
        let copy_offsets = grid.storage_offsets(copy_neighborhood.offsets());
        let copy_shift = copy_neighborhood.len().next_power_of_two().trailing_zeros();
        let energy = hamiltonian.total(&grid, &cells);
        let g = grid.geometry();
        let cube = CUBE.map(|d| g.offset(d));
        Self {
            width_div: FastDiv::new(grid.width()),
            height_div: FastDiv::new(grid.height()),
            grid,
            cells,
            hamiltonian,
            copy_neighborhood,
            copy_offsets,
            copy_shift,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            energy,
            mcs: 0,
            stats: MoveStats::default(),
            freeze_cavity: false,
            frozen_kinds: 0,
            sampler: Sampler::Naive,
            acceptor: Acceptor::default(),
            boundary: None,
            connectivity: false,
            connected_kinds: 1 << kind::BUBBLE,
            cube,
        }
    }

    pub fn shape(&self) -> Box3 {
        self.grid.shape()
    }

    pub fn copy_neighborhood(&self) -> &Neighborhood3 {
        &self.copy_neighborhood
    }

    /// The incrementally tracked energy.
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// H recomputed from the lattice.
    pub fn recompute_energy(&self) -> f64 {
        self.hamiltonian.total(&self.grid, &self.cells)
    }

    /// Replaces the tracked energy by a full recomputation and returns it.
    pub fn correct_energy(&mut self) -> f64 {
        self.energy = self.recompute_energy();
        self.energy
    }

    /// After an edit of the lattice outside the dynamics (a slide, a start's edits): recounts
    /// volumes and surfaces, drops the skip sampler's sites and recomputes H.
    pub fn resync_energy(&mut self) -> f64 {
        self.boundary = None;
        self.cells.recount(self.grid.interior_iter());
        self.hamiltonian.recount(&self.grid, &mut self.cells);
        self.correct_energy()
    }

    /// The skip sampler's boundary sites in draw order, when it holds them.
    pub fn sampler_memory(&self) -> Option<Boundary3Memory> {
        self.boundary.as_ref().map(|b| Boundary3Memory {
            members: b.members.clone(),
        })
    }

    /// Restores what [`sampler_memory`](Self::sampler_memory) returned, on the same lattice.
    pub fn restore_sampler_memory(&mut self, memory: &Boundary3Memory) -> Result<(), String> {
        self.boundary = Some(Boundary3::restore(&self.grid, &self.copy_offsets, memory)?);
        Ok(())
    }

    /// Whether the skip sampler's boundary sites, when it holds them, are exactly those a
    /// fresh count finds, with their unlike counts and positions (for the tests).
    pub fn boundary_is_exact(&self) -> bool {
        let Some(b) = &self.boundary else {
            return true;
        };
        let fresh = Boundary3::build(&self.grid, &self.copy_offsets);
        let mut kept = b.members.clone();
        kept.sort_unstable();
        let consistent = b
            .members
            .iter()
            .enumerate()
            .all(|(p, &m)| b.position[m as usize] == p as u32);
        kept == fresh.members && b.unlike == fresh.unlike && consistent
    }

    /// The share of sites with an unlike copy neighbour (what the skip sampler draws from).
    pub fn boundary_fraction(&mut self) -> f64 {
        let b = self.boundary_set();
        b.members.len() as f64 / b.unlike.len() as f64
    }

    fn boundary_set(&mut self) -> &Boundary3 {
        if self.boundary.is_none() {
            self.boundary = Some(Boundary3::build(&self.grid, &self.copy_offsets));
        }
        self.boundary.as_ref().expect("just built")
    }

    /// Whether some copies are forbidden by a frozen type or the held cavity.
    fn frozen_now(&self) -> u16 {
        self.frozen_kinds | (u16::from(self.freeze_cavity) << kind::CAVITY)
    }

    /// Runs `n` Monte Carlo steps at temperature `temperature` (0 accepts exactly ΔH ≤ 0).
    pub fn run_mcs(&mut self, n: u64, temperature: f64) {
        self.acceptor.set_temperature(temperature);
        let attempts = n * self.grid.sites() as u64;
        match self.sampler {
            Sampler::Skip => self.run_skip(attempts),
            // `auto` is naive in 3D (docs/3d.md, "Samplers"); `stripes` is refused by the
            // config check.
            _ => {
                self.boundary = None;
                self.run_naive(attempts)
            }
        }
        self.mcs += n;
    }

    /// `attempts` naive attempts: a uniform (site, copy neighbour) each, drawn as one word
    /// below `sites << copy_shift` (slots past the stencil drawn again).
    fn run_naive(&mut self, attempts: u64) {
        let shift = self.copy_shift;
        let draws = (self.grid.sites() as u64) << shift;
        let mask = (1u64 << shift) - 1;
        let stencil = self.copy_offsets.len();
        for _ in 0..attempts {
            let pair = loop {
                let r = self.rng.random_range(0..draws);
                if ((r & mask) as usize) < stencil {
                    break r;
                }
            };
            let site = (pair >> shift) as usize;
            let k = (pair & mask) as usize;
            self.attempt(site, k);
        }
        self.stats.attempts += attempts;
    }

    /// `attempts` attempts of the skip sampler (see the module's comment).
    fn run_skip(&mut self, attempts: u64) {
        let sites = self.grid.sites() as f64;
        let stencil = self.copy_offsets.len() as u64;
        self.boundary_set();
        let mut used = 0u64;
        loop {
            let b = self.boundary.as_ref().expect("built").members.len();
            if b == 0 {
                break;
            }
            let wait = if b as f64 >= sites {
                0
            } else {
                // P(G ≥ g) = (1 − p)^g: G = ⌊ln U / ln(1 − p)⌋, U uniform in (0, 1].
                let u = 1.0 - self.rng.random::<f64>();
                let g = u.ln() / (1.0 - b as f64 / sites).ln();
                if g >= (attempts - used) as f64 {
                    break;
                }
                g as u64
            };
            used += wait + 1;
            if used > attempts {
                break;
            }
            let pick = self.rng.random_range(0..b as u64 * stencil);
            let member = self.boundary.as_ref().expect("built").members[(pick / stencil) as usize];
            self.attempt(member as usize, (pick % stencil) as usize);
        }
        self.stats.attempts += attempts;
    }

    /// One Metropolis attempt: copy the id of copy neighbour `k` into interior site `site`.
    #[inline(always)]
    fn attempt(&mut self, site: usize, k: usize) {
        let (yz, x) = self.width_div.div_rem(site);
        let (z, y) = self.height_div.div_rem(yz);
        let g = self.grid.geometry();
        let idx = g.index(x, y, z);
        let raw = self.grid.raw();
        let new = raw[(idx as isize + self.copy_offsets[k]) as usize];
        let old = raw[idx];
        let wall = self.grid.wall_id();
        if new == old || new == wall {
            return;
        }
        let frozen = self.frozen_now();
        if frozen != 0
            && ((frozen >> self.cells.kind(old)) | (frozen >> self.cells.kind(new))) & 1 != 0
        {
            return;
        }
        self.stats.evaluated += 1;
        let dh = self.hamiltonian.delta_h(raw, &self.cells, idx, old, new);
        if !self.acceptor.accepts(dh, &mut self.rng) {
            return;
        }
        if self.connectivity && !self.keeps_connected(idx, old, new) {
            return;
        }
        self.apply((x, y, z), idx, old, new, dh);
        self.stats.accepted += 1;
    }

    /// Whether copying `new` into the site at `idx` (now `old`) keeps both cells whole: `new`
    /// when a face neighbour of the site is in it, `old` by [`cube_keeps_whole`] on the 26
    /// sites around it (face connectivity, as volumes and faces are counted). Cells of a type
    /// outside `connected_kinds` (the medium, by default) split and join freely.
    fn keeps_connected(&self, idx: usize, old: u32, new: u32) -> bool {
        let raw = self.grid.raw();
        let (mut member, mut new_at_face) = (0u32, false);
        for (i, &off) in self.cube.iter().enumerate() {
            let id = raw[(idx as isize + off) as usize];
            member |= u32::from(id == old) << i;
            new_at_face |= (CENTRE_FACES >> i) & 1 == 1 && id == new;
        }
        let connected = |id: u32| (self.connected_kinds >> self.cells.kind(id)) & 1 != 0;
        (new_at_face || !connected(new)) && (!connected(old) || cube_keeps_whole(member))
    }

    /// Copies `new` into site `at` (storage index `idx`, formerly `old`), keeping ghosts,
    /// volumes, surfaces, energy and the boundary sites in step.
    fn apply(&mut self, at: (usize, usize, usize), idx: usize, old: u32, new: u32, dh: f64) {
        if self.hamiltonian.surface.is_some() {
            let (d_old, d_new) = self
                .hamiltonian
                .surface_changes(self.grid.raw(), idx, old, new);
            let s = self.cells.perimeters_mut();
            s[old as usize] += d_old;
            s[new as usize] += d_new;
        }
        self.grid.set(at.0, at.1, at.2, new);
        self.cells.transfer(old, new);
        self.energy += dh;
        if let Some(b) = self.boundary.as_mut() {
            let shape = self.grid.shape();
            let raw = self.grid.raw();
            let wall = self.grid.wall_id();
            let mut own = 0u8;
            for (&off, &d) in self
                .copy_offsets
                .iter()
                .zip(self.copy_neighborhood.offsets())
            {
                let n = raw[(idx as isize + off) as usize];
                own += u8::from(n != new);
                if n == wall {
                    continue;
                }
                // The stencil is symmetric: the site is in its neighbour's stencil too.
                let j = shape.offset(at.0, at.1, at.2, d).expect("not a wall");
                let delta = i32::from(n != new) - i32::from(n != old);
                if delta != 0 {
                    b.add(j, delta);
                }
            }
            b.set(shape.index(at.0, at.1, at.2), own);
        }
    }

    /// Sets one site outside the dynamics, keeping volumes, surfaces and the tracked energy
    /// exact.
    pub fn force_set(&mut self, x: usize, y: usize, z: usize, new: u32) {
        let idx = self.grid.index(x, y, z);
        let old = self.grid.at(idx);
        if old == new {
            return;
        }
        let dh = self
            .hamiltonian
            .delta_h(self.grid.raw(), &self.cells, idx, old, new);
        self.boundary = None;
        self.apply((x, y, z), idx, old, new, dh);
    }
}

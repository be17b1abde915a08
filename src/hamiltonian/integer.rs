//! The Hamiltonian in integer arithmetic, for the common cases where every J, λ and target area
//! is an integer and there is no perimeter or force term: ΔH is then an exact integer, computed
//! from neighbour counts and one packed (λ, A − A_target) record per cell, with no floating
//! point. Three shapes of J: one J for every pair (one count, the difference of the two ids'),
//! the cells of one type beside the medium (a wet foam's bubbles and liquid, a foam with a
//! cavity of its own J, an aggregate in medium: both ids' counts and the walls in reach, still
//! no type lookups), and any other contact matrix (each neighbour's type looked up). It equals
//! the floating-point ΔH exactly (every term is an integer far below 2⁵³), so the dynamics are
//! the same bit for bit.

use super::Hamiltonian;
use crate::cells::{kind, Cells};
use crate::lattice::SiteRead;

#[derive(Debug, Clone, Default)]
pub struct IntegerEnergy {
    /// J between two cells (of the one type, when J is not uniform).
    j: i64,
    /// J's departures for pairs with the medium, when J is not uniform.
    medium: Option<MediumContact>,
    /// Any other contact matrix, integer between the types present: ΔH then looks up each
    /// neighbour's type ([`Adhesion::contact_delta`](super::Adhesion::contact_delta)).
    by_type: bool,
    /// Per cell id (the wall included), with e = A − A_target and λ its type's: the area
    /// energy change of losing a site, λ((e−1)² − e²) = λ(1 − 2e), of gaining one,
    /// λ(1 + 2e), and 2λ, by which both move when e does.
    cells: Vec<[i64; 3]>,
}

/// With every cell of one type k beside the medium (id 0): the medium's J against the cells'.
/// ΔH of a copy between two cells is then J(k, k)·(#old − #new) over the stencil, as with
/// uniform J; a copy into the medium adds D(N − 2·#new − w) + E·w and one out of it subtracts
/// D(N − 2·#old − w) + E·w, with N the stencil's size and w its wall sites (docs/wet_foams.md,
/// "Speed", derives it).
#[derive(Debug, Clone, Copy)]
struct MediumContact {
    /// J(k, medium) − J(k, k).
    d: i64,
    /// J(medium, wall) − J(k, wall).
    e: i64,
    /// The stencil's size.
    n: i64,
}

/// The medium's cell id.
const MEDIUM_ID: u32 = 0;

impl IntegerEnergy {
    /// The integer form of `hamiltonian` for the current `cells`, if it has one.
    pub fn new(hamiltonian: &Hamiltonian, cells: &Cells) -> Option<Self> {
        if hamiltonian.has_extra_terms() {
            return None;
        }
        let adhesion = &hamiltonian.adhesion;
        let (j, medium, by_type) = match adhesion.uniform_j() {
            Some(j) => (as_int(j)?, None, false),
            None => match medium_contact(adhesion, cells) {
                Some((j, medium)) => (j, Some(medium), false),
                None if integer_between_present(adhesion, cells) => (0, None, true),
                None => return None,
            },
        };
        // Built before every sampler call (once per MCS in the experiment): λ by type first,
        // then one pass over the cells.
        let lambdas: [Option<i32>; kind::COUNT] =
            std::array::from_fn(|k| as_int(hamiltonian.area.lambda(k as u8)));
        let (kinds, areas, targets) = cells.parts();
        let mut records = Vec::with_capacity(kinds.len());
        for ((&kind, &area), &target) in kinds.iter().zip(areas).zip(targets) {
            let lambda = lambdas[kind as usize]?;
            let target = as_int(target)?;
            let area = i32::try_from(area).ok()?;
            let (lambda, e) = (lambda as i64, area as i64 - target as i64);
            records.push([lambda * (1 - 2 * e), lambda * (1 + 2 * e), 2 * lambda]);
        }
        debug_assert_eq!(
            records.len(),
            cells.len() + 1,
            "a record per id and the wall"
        );
        Some(Self {
            j: j as i64,
            medium,
            by_type,
            cells: records,
        })
    }

    /// Whether ΔH looks up the neighbours' types ([`IntegerEnergy::delta_from_contact`]): a
    /// contact matrix of more than one cell type.
    pub fn by_type(&self) -> bool {
        self.by_type
    }

    /// ΔH of copying `new` into a site now `old` whose boundary energy changes by `contact`
    /// ([`Adhesion::contact_delta`](super::Adhesion::contact_delta)).
    #[inline(always)]
    pub fn delta_from_contact(&self, contact: i64, old: u32, new: u32) -> i64 {
        contact + self.cells[old as usize][0] + self.cells[new as usize][1]
    }

    /// Whether J differs for the medium's pairs: ΔH then needs both neighbour counts
    /// ([`IntegerEnergy::delta_from_counts`]), not only their difference.
    pub fn by_medium(&self) -> bool {
        self.medium.is_some()
    }

    /// ΔH of copying `new` into the site at storage index `site`, currently `old`.
    #[inline(always)]
    pub fn delta_h<R: SiteRead + ?Sized>(
        &self,
        hamiltonian: &Hamiltonian,
        cells: &Cells,
        ids: &R,
        site: usize,
        old: u32,
        new: u32,
    ) -> i64 {
        let adhesion = &hamiltonian.adhesion;
        if self.by_type() {
            let kinds = cells.kinds_with_wall();
            let contact = adhesion.contact_delta(ids, kinds, site, old, new);
            return self.delta_from_contact(contact, old, new);
        }
        if self.by_medium() {
            let (n_old, n_new) = adhesion.count_each(ids, site, old, new);
            return self.delta_from_counts(n_old, n_new, adhesion.walls_near(site), old, new);
        }
        let d = adhesion.count_difference(ids, site, old, new);
        self.delta_from_count(d, old, new)
    }

    /// ΔH of copying `new` into a site now `old`, whose stencil holds `n_old` sites of `old`
    /// (itself excluded), `n_new` of `new` and `walls` of the wall, when
    /// [`IntegerEnergy::by_medium`]. `walls` is only read for a copy into or out of the medium.
    #[inline(always)]
    pub fn delta_from_counts(&self, n_old: i32, n_new: i32, walls: i32, old: u32, new: u32) -> i64 {
        let MediumContact { d, e, n } = self.medium.unwrap_or(MediumContact { d: 0, e: 0, n: 0 });
        let (sign, count) = match (old == MEDIUM_ID, new == MEDIUM_ID) {
            (false, true) => (1, n_new),
            (true, false) => (-1, n_old),
            _ => (0, 0),
        };
        let walls = walls as i64;
        let medium = sign * (d * (n - 2 * count as i64 - walls) + e * walls);
        self.delta_from_count(n_old - n_new, old, new) + medium
    }

    /// ΔH of copying `new` into a site now `old`, whose stencil holds `d` more sites of `old`
    /// (itself excluded) than of `new`.
    #[inline(always)]
    pub fn delta_from_count(&self, d: i32, old: u32, new: u32) -> i64 {
        self.j * d as i64 + self.cells[old as usize][0] + self.cells[new as usize][1]
    }

    /// Records that one site passed from cell `old` to cell `new`.
    #[inline(always)]
    pub fn transfer(&mut self, old: u32, new: u32) {
        let [loss, gain, step] = &mut self.cells[old as usize];
        *loss += *step;
        *gain -= *step;
        let [loss, gain, step] = &mut self.cells[new as usize];
        *loss -= *step;
        *gain += *step;
    }
}

/// With every cell of one type k beside the medium and the J involved integers: J(k, k) and the
/// medium's departures. `None` otherwise (a fractional J there fails the contact-matrix form
/// too, which checks the same pairs and more).
fn medium_contact(adhesion: &super::Adhesion, cells: &Cells) -> Option<(i32, MediumContact)> {
    // One type for every cell but the medium, which is id 0 (of the medium's type, or of the
    // cells' own when there is no medium).
    let k = if cells.len() > 1 {
        cells.kind(1)
    } else {
        kind::BUBBLE
    };
    if !(1..cells.len() as u32).all(|id| cells.kind(id) == k)
        || ![kind::MEDIUM, k].contains(&cells.kind(MEDIUM_ID))
    {
        return None;
    }
    let j = |a: u8, b: u8| adhesion.integer_j(a, b).map(i64::from);
    let (jkk, jkw) = (j(k, k)?, j(k, kind::WALL)?);
    let contact = match cells.kind(MEDIUM_ID) == kind::MEDIUM {
        true => MediumContact {
            d: j(k, kind::MEDIUM)? - jkk,
            e: j(kind::MEDIUM, kind::WALL)? - jkw,
            n: adhesion.neighborhood().len() as i64,
        },
        false => MediumContact { d: 0, e: 0, n: 0 },
    };
    Some((jkk as i32, contact))
}

/// Whether J is an integer between every two of the types the cells and the wall have.
fn integer_between_present(adhesion: &super::Adhesion, cells: &Cells) -> bool {
    let mut present = 1u32 << kind::WALL;
    for id in 0..cells.len() as u32 {
        present |= 1 << cells.kind(id);
    }
    let types = || (0..kind::COUNT as u8).filter(|&k| present >> k & 1 != 0);
    types().all(|a| types().all(|b| adhesion.integer_j(a, b).is_some()))
}

/// `v` as an `i32` when it is an integer of moderate size (ΔH then stays exact in `i64` and
/// in `f64`).
pub(super) fn as_int(v: f64) -> Option<i32> {
    let i = v as i32;
    (i as f64 == v && v.abs() < 1e6).then_some(i)
}

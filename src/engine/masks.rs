//! Which copy neighbours of a site hold a given pair of ids, as bit masks: what an accepted
//! copy needs to update the skip sampler's candidate set.

use super::cpu::{self, Level};

/// The copy stencil's storage offsets, with an 8-lane form for AVX2 gathers when the stencil
/// has at most 8 offsets and the processor has AVX2.
#[derive(Debug, Clone)]
pub(super) struct NeighbourMasks<'a> {
    offsets: &'a [isize],
    /// Offsets as 32-bit lanes, unused lanes 0 (the site itself, masked off).
    lanes: Option<[i32; 8]>,
}

impl<'a> NeighbourMasks<'a> {
    pub fn new(offsets: &'a [isize]) -> Self {
        let fits = offsets.len() <= 8 && offsets.iter().all(|&o| i32::try_from(o).is_ok());
        let lanes = (fits && cpu::level() != Level::Baseline).then(|| {
            let mut lanes = [0i32; 8];
            for (lane, &o) in lanes.iter_mut().zip(offsets) {
                *lane = o as i32;
            }
            lanes
        });
        Self { offsets, lanes }
    }

    /// Bit k of the first mask is set when copy neighbour k of the site at storage index
    /// `idx` holds `a`, of the second when it holds `b`. The stencil of `idx` must lie inside
    /// `ids` (every interior site's does: the padding is as deep as the copy reach).
    #[inline(always)]
    pub fn masks(&self, ids: &[u32], idx: usize, a: u32, b: u32) -> (u64, u64) {
        #[cfg(target_arch = "x86_64")]
        if let Some(lanes) = &self.lanes {
            debug_assert!(self.offsets.iter().all(|&o| {
                let at = idx as isize + o;
                at >= 0 && (at as usize) < ids.len()
            }));
            // SAFETY: `lanes` exists only where `cpu::level` found AVX2; the gathered
            // addresses are `idx` plus stencil offsets (or `idx` itself), inside `ids` as the
            // caller guarantees.
            let (ma, mb) = unsafe { masks_avx2(ids.as_ptr().add(idx), lanes, a, b) };
            let keep = (1u64 << self.offsets.len()) - 1;
            return (ma & keep, mb & keep);
        }
        let (mut ma, mut mb) = (0u64, 0u64);
        for (k, &off) in self.offsets.iter().enumerate() {
            let nb = ids[(idx as isize + off) as usize];
            ma |= ((nb == a) as u64) << k;
            mb |= ((nb == b) as u64) << k;
        }
        (ma, mb)
    }
}

/// The 8 lanes' masks by one gather and two compares.
///
/// # Safety
/// Needs AVX2; `centre` plus every lane's offset must be inside one allocation of ids.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn masks_avx2(centre: *const u32, lanes: &[i32; 8], a: u32, b: u32) -> (u64, u64) {
    use std::arch::x86_64::*;
    let index = _mm256_loadu_si256(lanes.as_ptr() as *const __m256i);
    let ids = _mm256_i32gather_epi32::<4>(centre as *const i32, index);
    let eq_a = _mm256_cmpeq_epi32(ids, _mm256_set1_epi32(a as i32));
    let eq_b = _mm256_cmpeq_epi32(ids, _mm256_set1_epi32(b as i32));
    (
        _mm256_movemask_ps(_mm256_castsi256_ps(eq_a)) as u32 as u64,
        _mm256_movemask_ps(_mm256_castsi256_ps(eq_b)) as u32 as u64,
    )
}

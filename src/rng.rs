//! Seed derivation: every random stream of a run is a pure function of the base seed and the
//! stream's index, so results do not depend on thread counts or scheduling.

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// Named streams of one run.
pub mod stream {
    /// Seeds of the initial foam (Voronoi seeds).
    pub const INIT: u64 = 1;
    /// Relaxation of the seeded foam.
    pub const RELAX: u64 = 2;
    /// The dynamics of the experiment.
    pub const DYNAMICS: u64 = 3;
}

/// SplitMix64 finaliser: a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A 64-bit seed for stream `index` of base seed `base`.
pub fn derive_seed(base: u64, index: u64) -> u64 {
    mix(mix(base).wrapping_add(index.wrapping_mul(0x9e37_79b9_7f4a_7c15)))
}

pub fn stream_rng(base: u64, index: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(derive_seed(base, index))
}

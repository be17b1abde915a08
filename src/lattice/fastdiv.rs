//! Division by a run-time constant through one widening multiply: exact for dividends and
//! divisors below 2^32 (the lattice's storage indices), and much cheaper than a hardware
//! division in the per-attempt path.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FastDiv {
    divisor: u64,
    /// ⌈2^64 / divisor⌉ (the wrap to 0 for divisor 1 is handled in `div`).
    multiplier: u64,
}

impl FastDiv {
    pub fn new(divisor: usize) -> Self {
        assert!(
            divisor > 0 && (divisor as u64) < 1 << 32,
            "divisor out of range"
        );
        let d = divisor as u64;
        Self {
            divisor: d,
            multiplier: (u64::MAX / d).wrapping_add(1),
        }
    }

    /// `n / divisor` for `n < 2^32`.
    #[inline(always)]
    pub fn div(&self, n: usize) -> usize {
        debug_assert!((n as u64) < 1 << 32);
        if self.divisor == 1 {
            return n;
        }
        ((n as u128 * self.multiplier as u128) >> 64) as usize
    }

    /// `(n / divisor, n % divisor)` for `n < 2^32`.
    #[inline(always)]
    pub fn div_rem(&self, n: usize) -> (usize, usize) {
        let q = self.div(n);
        (q, n - q * self.divisor as usize)
    }
}

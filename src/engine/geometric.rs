//! Exact geometric variates for a fixed success probability p: the number of failed Bernoulli
//! trials before the first success, P(G ≥ g) = (1 − p)^g.
//!
//! Thresholds ⌊(1 − p)^g·2⁶⁴⌋ turn one 64-bit random word into G by counting how many it lies
//! under; a word under every threshold means G ≥ g_max, and since G is memoryless the rest is
//! drawn afresh. No logarithm per draw.

use rand::Rng;

#[derive(Debug, Clone)]
pub struct Geometric {
    thresholds: Vec<u64>,
    /// G for every word whose top `TOP_BITS` bits are the index, when the whole range they
    /// leave gives the same G; `AMBIGUOUS` where a threshold falls inside it. Almost every draw
    /// ends with this one lookup (the table is 4 KiB, so it stays in the first-level cache).
    by_top_bits: Box<[u8; 1 << TOP_BITS]>,
}

const AMBIGUOUS: u8 = u8::MAX;
const TOP_BITS: u32 = 12;

impl Default for Geometric {
    fn default() -> Self {
        Self::new(1.0)
    }
}

impl Geometric {
    pub fn new(p: f64) -> Self {
        let q = (1.0 - p).clamp(0.0, 1.0);
        let mut thresholds = Vec::new();
        let mut t = 1.0f64;
        while thresholds.len() < 256 {
            t *= q;
            let v = crate::rng::word_threshold(t);
            if v == 0 {
                break;
            }
            thresholds.push(v);
        }
        // Thresholds decrease with g, so the number above a word falls as the word grows: one
        // sweep each over the ranges' lowest and highest words.
        let low = 64 - TOP_BITS;
        let counts = |last_word: bool| {
            let mut g = thresholds.len();
            (0..1u64 << TOP_BITS)
                .map(|b| {
                    let r = (b << low) | if last_word { (1 << low) - 1 } else { 0 };
                    while g > 0 && thresholds[g - 1] <= r {
                        g -= 1;
                    }
                    g
                })
                .collect::<Vec<_>>()
        };
        let (first, last) = (counts(false), counts(true));
        // p = 1 (no threshold): every draw is G = 0.
        let mut by_top_bits = Box::new([AMBIGUOUS; 1 << TOP_BITS]);
        for (slot, (&g, &g_last)) in by_top_bits.iter_mut().zip(first.iter().zip(&last)) {
            if thresholds.is_empty() {
                *slot = 0;
            } else if g == g_last && g < thresholds.len() && g < AMBIGUOUS as usize {
                *slot = g as u8;
            }
        }
        Self {
            thresholds,
            by_top_bits,
        }
    }

    #[inline(always)]
    pub fn sample<R: Rng>(&self, rng: &mut R) -> u64 {
        let first = rng.next_u64();
        self.sample_from(first, rng)
    }

    /// A variate and a uniform word independent of it, both from the uniform word `first`:
    /// when its top bits alone decide the variate (almost every draw), the word is the other
    /// bits, shifted up (uniform to 2^(TOP_BITS − 64)); otherwise the variate takes `first`
    /// (and maybe more words) and the word is drawn afresh.
    #[inline(always)]
    pub fn sample_with_spare<R: Rng>(&self, first: u64, rng: &mut R) -> (u64, u64) {
        let fast = self.by_top_bits[(first >> (64 - TOP_BITS)) as usize];
        if fast != AMBIGUOUS {
            (fast as u64, first << TOP_BITS)
        } else {
            let g = self.sample_from(first, rng);
            (g, rng.next_u64())
        }
    }

    /// A variate whose first uniform word, `first`, was drawn ahead (any uniform word drawn
    /// independently of what it decides will do); further words, rarely needed, come from `rng`.
    #[inline(always)]
    pub fn sample_from<R: Rng>(&self, first: u64, rng: &mut R) -> u64 {
        let mut total = 0u64;
        let mut r = first;
        loop {
            let fast = self.by_top_bits[(r >> (64 - TOP_BITS)) as usize];
            if fast != AMBIGUOUS {
                return total + fast as u64;
            }
            let g = self.thresholds.iter().take_while(|&&t| r < t).count();
            total += g as u64;
            if g < self.thresholds.len() {
                return total;
            }
            r = rng.next_u64();
        }
    }
}

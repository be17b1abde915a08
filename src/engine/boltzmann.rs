//! Metropolis acceptance with a table of exp(−ΔH/T) for integer ΔH (the common case of integer
//! J, λ and target areas); other ΔH fall back to `exp`. Table entries are computed by the same
//! expression as the fallback, so the two paths agree bit for bit.

use rand::{Rng, RngExt};

use crate::rng::word_threshold;

const TABLE_LEN: usize = 4096;

#[derive(Debug, Clone)]
pub struct Acceptor {
    temperature: f64,
    table: Vec<f64>,
    /// ⌊table[i]·2⁶⁴⌋: a uniform 64-bit word below it has the table's probability.
    thresholds: Box<[u64; TABLE_LEN]>,
}

impl Default for Acceptor {
    fn default() -> Self {
        Self {
            temperature: 0.0,
            table: Vec::new(),
            thresholds: Box::new([0; TABLE_LEN]),
        }
    }
}

impl Acceptor {
    /// Prepares the table for `temperature` (no work if it is already current).
    pub fn set_temperature(&mut self, temperature: f64) {
        if self.temperature == temperature && !self.table.is_empty() {
            return;
        }
        self.temperature = temperature;
        self.table = (0..TABLE_LEN)
            .map(|i| boltzmann(i as f64, temperature))
            .collect();
        for (t, &p) in self.thresholds.iter_mut().zip(&self.table) {
            *t = word_threshold(p);
        }
    }

    /// The same decision from a uniform 64-bit word drawn ahead, whether or not the move is
    /// uphill: accepted when ΔH ≤ 0 or the word lies below ⌊exp(−ΔH/T)·2⁶⁴⌋. Always consuming
    /// the word lets both tests be combined without a branch on the sign of ΔH.
    #[inline(always)]
    pub fn accepts_word(&self, dh: f64, word: u64) -> bool {
        let i = dh as i64;
        if i as f64 == dh && i < TABLE_LEN as i64 {
            (dh <= 0.0) | (word < self.thresholds[i.max(0) as usize])
        } else {
            dh <= 0.0 || word < word_threshold(boltzmann(dh, self.temperature))
        }
    }

    /// The Metropolis decision for a move of energy change `dh` at the prepared temperature:
    /// always downhill or flat; uphill with probability exp(−ΔH/T), a uniform drawn only then;
    /// never uphill at T = 0.
    #[inline(always)]
    pub fn accepts<R: Rng>(&self, dh: f64, rng: &mut R) -> bool {
        if dh <= 0.0 {
            true
        } else if self.temperature > 0.0 {
            rng.random::<f64>() < self.probability(dh)
        } else {
            false
        }
    }

    /// [`Acceptor::accepts_word`] for an integer ΔH: the same decision, with no conversion.
    #[inline(always)]
    pub fn accepts_word_integer(&self, dh: i64, word: u64) -> bool {
        if dh < TABLE_LEN as i64 {
            (dh <= 0) | (word < self.thresholds[dh.max(0) as usize])
        } else {
            word < word_threshold(boltzmann(dh as f64, self.temperature))
        }
    }

    /// Probability of accepting an uphill move `dh > 0`.
    #[inline(always)]
    pub fn probability(&self, dh: f64) -> f64 {
        let i = dh as usize;
        if i as f64 == dh && i < TABLE_LEN {
            self.table[i]
        } else {
            boltzmann(dh, self.temperature)
        }
    }
}

#[inline(always)]
fn boltzmann(dh: f64, temperature: f64) -> f64 {
    if temperature > 0.0 {
        (-dh / temperature).exp()
    } else {
        0.0
    }
}

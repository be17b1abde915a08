//! Claims 5a and 5b: smaller cavities round faster (Figs. 4, 5), and the relaxation of small
//! cavities slows down and saturates (Fig. 4); each for the study's free cavity and again for
//! a cavity held at its initial area.

use super::{closed_early, drop, g_stat, pm, rate, sci, tau, z, z_text, Claim, Ctx};
use crate::paper::data::Group;
use crate::regime::thresholds::Z_DIFFERENT;

/// 5a: smaller cavities round faster.
pub struct SmallerFaster {
    /// The variant that holds the cavity at its initial area.
    pub held: bool,
}

/// 5b: the relaxation of small cavities slows down and saturates.
pub struct SmallSaturate {
    pub held: bool,
}

fn variant(held: bool) -> &'static str {
    if held {
        " — variant: the cavity held at its initial area (λ_cavity = λ_bubble)"
    } else {
        " — the study's free cavity (λ_cavity = 0)"
    }
}

/// The group of each cavity size, smallest first.
fn sizes<'a>(c: &Ctx<'a>, held: bool) -> [Option<&'a Group>; 4] {
    c.s.ratios.map(|r| c.size(r, held))
}

/// The measured reason shared by 5a and 5b: the cavities that vanished.
fn diagnosis(c: &Ctx, held: bool) -> String {
    let s = c.s;
    let cells: Vec<String> = s
        .ratios
        .iter()
        .zip(sizes(c, held))
        .map(|(r, g)| {
            format!(
                "ratio {r}: {} runs with a cavity, {} vanished, ln e drop {}",
                g.map_or(0, |g| g.runs.len()),
                g.map_or(0, |g| g.vanished),
                pm(g_stat(g, drop), 3)
            )
        })
        .collect();
    let vanished: usize = sizes(c, held)
        .iter()
        .map(|g| g.map_or(0, |g| g.vanished))
        .sum();
    format!(
        "{}. {}.",
        if vanished > 0 {
            format!("{vanished} cavities vanished (absorbed by the bubbles) and enter no mean; the runs that remain decide the comparison")
        } else {
            "no cavity vanished, so the verdict stands on the measured rates and fit windows themselves".to_string()
        },
        cells.join("; ")
    )
}

impl SmallerFaster {
    /// The rates, the index of the smallest cavity with two replicates or more (small ones
    /// can vanish; 0 if none has) and the z of it against the largest.
    fn compared(&self, c: &Ctx) -> (Vec<Option<crate::sweep::GroupStats>>, usize, Option<f64>) {
        let rates: Vec<_> = sizes(c, self.held)
            .iter()
            .map(|&g| g_stat(g, rate))
            .collect();
        let first = (0..rates.len())
            .find(|&i| rates[i].is_some_and(|g| g.n > 1))
            .unwrap_or(0);
        let largest = rates.len() - 1;
        let zz = z(rates[first], rates[largest]);
        (rates, first, zz)
    }
}

impl Claim for SmallerFaster {
    fn id(&self) -> &'static str {
        if self.held {
            "5a held"
        } else {
            "5a"
        }
    }
    fn statement(&self) -> String {
        format!(
            "smaller cavities round faster (Figs. 4, 5){}",
            variant(self.held)
        )
    }
    fn measured(&self, c: &Ctx) -> String {
        let s = c.s;
        let (rates, first, zz) = self.compared(c);
        let taus: Vec<_> = sizes(c, self.held)
            .iter()
            .map(|&g| g_stat(g, tau))
            .collect();
        let largest = taus.len() - 1;
        let z_tau = z(taus[largest], taus[first]);
        let cells: Vec<String> = s
            .ratios
            .iter()
            .zip(rates.iter().zip(&taus))
            .map(|(r, (ra, ta))| format!("ratio {r}: rate {}, τ_c {} MCS", sci(*ra), pm(*ta, 0)))
            .collect();
        format!("{}; z(ratio {} vs {}) = {}; the same comparison of τ_c over the runs that have one (a selection: runs whose e did not decay drop out) gives z = {} (rule, on rates: the smallest cavity with two replicates or more faster than the largest by > {Z_DIFFERENT} SE, and no cavity significantly faster than the next smaller one)", cells.join("; "), s.ratios[first], s.largest_ratio(), z_text(zz), z_text(z_tau))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        let (rates, _, zz) = self.compared(c);
        zz.map(|v| {
            v > Z_DIFFERENT
                && rates
                    .windows(2)
                    .all(|w| z(w[1], w[0]).is_none_or(|v| v <= Z_DIFFERENT))
        })
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        diagnosis(c, self.held)
    }
}

impl SmallSaturate {
    /// (runs, runs whose fit window was closed early) of each size, smallest first.
    fn saturated(&self, c: &Ctx) -> [Option<(usize, usize)>; 4] {
        sizes(c, self.held).map(|g| {
            g.map(|g| {
                let k = g.runs.iter().filter(|x| closed_early(x)).count();
                (g.runs.len(), k)
            })
        })
    }
}

impl Claim for SmallSaturate {
    fn id(&self) -> &'static str {
        if self.held {
            "5b held"
        } else {
            "5b"
        }
    }
    fn statement(&self) -> String {
        format!(
            "the relaxation of small cavities slows down and saturates (Fig. 4){}",
            variant(self.held)
        )
    }
    fn measured(&self, c: &Ctx) -> String {
        let ratios = c.s.ratios;
        let sat: Vec<String> = ratios
            .iter()
            .zip(self.saturated(c))
            .map(|(r, x)| {
                let (n, k) = x.unwrap_or((0, 0));
                format!("ratio {r}: {k}/{n}")
            })
            .collect();
        let gone: Vec<String> = ratios
            .iter()
            .zip(sizes(c, self.held))
            .map(|(r, g)| {
                let (n, k) = g.map_or((0, 0), |g| (g.runs.len() + g.vanished, g.vanished));
                format!("ratio {r}: {k}/{n}")
            })
            .collect();
        format!("runs whose fit window was closed by saturation or the noise floor: {} (rule: at least half of the smallest cavity's runs, more than the largest's); runs whose cavity disappeared altogether (the bubbles absorbed it; such runs enter no fit or mean): {}", sat.join(", "), gone.join(", "))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        let frac = self
            .saturated(c)
            .map(|x| x.map(|(n, k)| k as f64 / n.max(1) as f64));
        let [smallest, .., largest] = frac;
        let (smallest, largest) = (smallest?, largest?);
        Some(smallest >= 0.5 && smallest > largest)
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        diagnosis(c, self.held)
    }
}

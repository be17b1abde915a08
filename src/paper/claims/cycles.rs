//! Claim 6: fits on half-cycle and on integer-cycle points agree (Fig. 5).

use super::{g_stat, sci, z, z_text, Claim, Ctx};
use crate::regime::thresholds::Z_DIFFERENT;
use crate::sweep::GroupStats;

pub struct HalfAndIntegerAgree;

/// Per cavity size: (ratio, half-cycle rate, integer-cycle rate, z of their difference).
fn rates(c: &Ctx) -> Vec<(f64, Option<GroupStats>, Option<GroupStats>, Option<f64>)> {
    c.s.ratios
        .iter()
        .map(|&r| {
            let g = c.size(r, false);
            let h = g_stat(g, |x| x.analysis.relaxation_half_cycle.rate_per_mcs);
            let i = g_stat(g, |x| x.analysis.relaxation_integer_cycle.rate_per_mcs);
            (r, h, i, z(h, i))
        })
        .collect()
}

impl Claim for HalfAndIntegerAgree {
    fn id(&self) -> &'static str {
        "6"
    }
    fn statement(&self) -> String {
        "fits on half-cycle and on integer-cycle points agree (Fig. 5)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let cells: Vec<String> = rates(c)
            .into_iter()
            .map(|(r, h, i, zz)| {
                format!("ratio {r}: {} vs {} (z = {})", sci(h), sci(i), z_text(zz))
            })
            .collect();
        format!("rates /MCS, half vs integer: {} (both fits use the same runs, so agreement is expected and the test is weak)", cells.join("; "))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        // Points without two replicates to compare are left out; two compared points at least.
        let zs: Vec<f64> = rates(c).into_iter().filter_map(|x| x.3).collect();
        (zs.len() >= 2).then(|| zs.iter().all(|v| v.abs() <= Z_DIFFERENT))
    }
}

//! Claim 6: fits on half-cycle and on integer-cycle points agree (Fig. 5).

use super::{g_stat, sci, z_text, Claim, Compared, Ctx};
use crate::regime::thresholds::Z_DIFFERENT;

pub struct HalfAndIntegerAgree;

/// Per cavity size: the rate fitted on half-cycle points (`a`) against integer-cycle ones (`b`).
fn rates(c: &Ctx) -> Vec<Compared> {
    c.s.ratios
        .iter()
        .map(|&r| {
            let g = c.size(r, false);
            let h = g_stat(g, |x| x.analysis.relaxation_half_cycle.rate_per_mcs);
            let i = g_stat(g, |x| x.analysis.relaxation_integer_cycle.rate_per_mcs);
            Compared::new(r, h, i)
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
            .map(|x| {
                format!(
                    "ratio {}: {} vs {} (z = {})",
                    x.at,
                    sci(x.a),
                    sci(x.b),
                    z_text(x.z)
                )
            })
            .collect();
        format!("rates /MCS, half vs integer: {} (both fits use the same runs, so agreement is expected and the test is weak)", cells.join("; "))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        // Points without two replicates to compare are left out; two compared points at least.
        let zs: Vec<f64> = rates(c).into_iter().filter_map(|x| x.z).collect();
        (zs.len() >= 2).then(|| zs.iter().all(|v| v.abs() <= Z_DIFFERENT))
    }
}

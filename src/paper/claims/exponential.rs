//! Claim 2: the relaxation is close to exponential (straight in ln e).

use super::{closed_early, drop, g_stat, pm, r2, Claim, Ctx};
use crate::regime::thresholds::ROUNDS_LOG_DROP;

pub struct Exponential;

/// The least mean R² of the per-run fits that counts as a straight line in ln e.
const MIN_R2: f64 = 0.8;

/// Whether the cavity rounds at `a` (mean ln e drop above the threshold).
fn rounds(c: &Ctx, a: f64) -> bool {
    g_stat(c.ell(a), drop).is_some_and(|d| d.mean > ROUNDS_LOG_DROP)
}

impl Claim for Exponential {
    fn id(&self) -> &'static str {
        "2"
    }
    fn statement(&self) -> String {
        "the relaxation is close to exponential (straight in ln e)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let cells: Vec<String> =
            c.s.angles
                .iter()
                .map(|&a| {
                    let g = c.ell(a);
                    format!(
                        "{a}°: R² {} (ln e drop {})",
                        pm(g_stat(g, r2), 2),
                        pm(g_stat(g, drop), 2)
                    )
                })
                .collect();
        format!("mean R² of the per-run fits, where the cavity rounds: {} (rule: R² ≥ {MIN_R2} wherever it rounds, and it must round somewhere)", cells.join("; "))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        // The mean R² at each angle where both are measured and the cavity rounds.
        let fits: Vec<f64> =
            c.s.angles
                .iter()
                .filter_map(|&a| {
                    let g = c.ell(a);
                    match (g_stat(g, r2), g_stat(g, drop)) {
                        (Some(r2), Some(d)) if d.mean > ROUNDS_LOG_DROP => Some(r2.mean),
                        _ => None,
                    }
                })
                .collect();
        Some(!fits.is_empty() && fits.iter().all(|&r| r >= MIN_R2))
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        let cells: Vec<String> = c
            .s
            .angles
            .iter()
            .map(|&a| {
                let g = c.ell(a);
                let early = g.map_or(0, |g| g.runs.iter().filter(|x| closed_early(x)).count());
                format!(
                    "{a}°: R² {}, ln e drop {}, fit windows closed early (saturation or noise floor) in {early} of {} runs",
                    pm(g_stat(g, r2), 2),
                    pm(g_stat(g, drop), 3),
                    g.map_or(0, |g| g.runs.len())
                )
            })
            .collect();
        let low: Vec<String> =
            c.s.angles
                .iter()
                .filter(|&&a| rounds(c, a) && g_stat(c.ell(a), r2).is_some_and(|r| r.mean < MIN_R2))
                .map(|a| format!("{a}°"))
                .collect();
        format!(
            "{}. {}.",
            if !c.s.angles.iter().any(|&a| rounds(c, a)) {
                "the cavity rounds (drop > the threshold) at no angle, so there is no decay to call exponential".to_string()
            } else if low.is_empty() {
                format!("R² is at least {MIN_R2} wherever the cavity rounds")
            } else {
                format!(
                    "where the cavity rounds, R² falls below {MIN_R2} at {}",
                    low.join(", ")
                )
            },
            cells.join("; ")
        )
    }
}

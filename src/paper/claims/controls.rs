//! Claim 8: neither temperature nor shear alone rounds the cavity; both together do (the
//! study's summary).

use super::{drop, g_stat, pm, Claim, Ctx};
use crate::regime::thresholds::ROUNDS_LOG_DROP;
use crate::sweep::GroupStats;

pub struct NeitherAlone;

/// The ln e drops the claim compares.
struct Drops {
    /// Temperature alone (no shear, default T).
    thermal: Option<GroupStats>,
    /// Neither (no shear, T = 0).
    neither: Option<GroupStats>,
    /// Shear alone (T = 0) at each of the shear-only angles.
    shear: Vec<(f64, Option<GroupStats>)>,
    /// Both, at the largest angle.
    both: Option<GroupStats>,
}

fn rounds(d: &GroupStats) -> bool {
    d.mean > ROUNDS_LOG_DROP
}

fn stays(d: &GroupStats) -> bool {
    d.mean <= ROUNDS_LOG_DROP
}

impl Drops {
    fn of(c: &Ctx) -> Self {
        let at = |angle, temperature| g_stat(c.ellipse(angle, temperature), drop);
        Self {
            thermal: at(0.0, c.t),
            neither: at(0.0, 0.0),
            shear: c
                .s
                .shear_only_angles
                .iter()
                .map(|&a| (a, at(a, 0.0)))
                .collect(),
            both: g_stat(c.ell(c.s.largest_angle()), drop),
        }
    }
}

impl Claim for NeitherAlone {
    fn id(&self) -> &'static str {
        "8"
    }
    fn statement(&self) -> String {
        "neither temperature nor shear alone rounds the cavity; both together do (Summary)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let (d, t) = (Drops::of(c), c.t);
        let mut cells = vec![
            format!("thermal only (T = {t}): {}", pm(d.thermal, 3)),
            format!("neither: {}", pm(d.neither, 3)),
        ];
        for (a, x) in &d.shear {
            cells.push(format!("shear only {a}°: {}", pm(*x, 3)));
        }
        cells.push(format!(
            "both ({}°, T = {t}): {}",
            c.s.largest_angle(),
            pm(d.both, 3)
        ));
        format!("ln e drop after the transient: {} (rule: controls ≤ {ROUNDS_LOG_DROP}, combined > {ROUNDS_LOG_DROP})", cells.join("; "))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        let d = Drops::of(c);
        let controls = std::iter::once(d.thermal).chain(d.shear.iter().map(|x| x.1));
        super::every(
            controls
                .map(|x| x.map(|x| stays(&x)))
                .chain([d.both.map(|x| rounds(&x))]),
        )
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        let d = Drops::of(c);
        let mut parts = Vec::new();
        if d.thermal.is_some_and(|x| rounds(&x)) {
            parts.push(format!("temperature alone rounds ({})", pm(d.thermal, 3)));
        }
        for (a, x) in &d.shear {
            if x.is_some_and(|x| rounds(&x)) {
                parts.push(format!("shear alone rounds at {a}° ({})", pm(*x, 3)));
            }
        }
        if d.both.is_some_and(|x| stays(&x)) {
            parts.push(format!(
                "shear and temperature together do not round at {}° ({})",
                c.s.largest_angle(),
                pm(d.both, 3)
            ));
        }
        let parts = if parts.is_empty() {
            "every part holds at the defaults".to_string()
        } else {
            parts.join("; ")
        };
        format!("{parts}; the table of shear and temperature against either alone above gives each angle.")
    }
}

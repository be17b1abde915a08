//! Claim 3: larger angles round faster (Figs. 2, 3).

use super::{drop, g_stat, pm, rate, sci, z, z_text, Claim, Ctx};
use crate::regime::thresholds::Z_DIFFERENT;
use crate::sweep::GroupStats;

pub struct LargerAnglesFaster;

/// The rate at each angle, smallest first.
fn rates(c: &Ctx) -> [Option<GroupStats>; 3] {
    c.s.angles.map(|a| g_stat(c.ell(a), rate))
}

impl Claim for LargerAnglesFaster {
    fn id(&self) -> &'static str {
        "3"
    }
    fn statement(&self) -> String {
        "larger angles round faster (Figs. 2, 3)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let [a0, a1, a2] = c.s.angles;
        let [r0, r1, r2] = rates(c);
        format!(
            "rates {a0}° {}, {a1}° {}, {a2}° {} /MCS; z({a2}° vs {a0}°) = {}",
            sci(r0),
            sci(r1),
            sci(r2),
            z_text(z(r2, r0))
        )
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        let [r0, r1, r2] = rates(c);
        let (x, y, w, zz) = (r0?, r1?, r2?, z(r2, r0)?);
        Some(x.mean < y.mean && y.mean < w.mean && zz > Z_DIFFERENT)
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        let s = c.s;
        let r = rates(c);
        let steps: Vec<String> = s
            .angles
            .windows(2)
            .zip(r.windows(2))
            .map(|(a, w)| format!("{}° → {}°: z = {}", a[0], a[1], z_text(z(w[1], w[0]))))
            .collect();
        let cells: Vec<String> = s
            .angles
            .iter()
            .zip(&r)
            .map(|(a, g)| {
                format!(
                    "{a}°: rate {} /MCS, ln e drop {}",
                    sci(*g),
                    pm(g_stat(c.ell(*a), drop), 3)
                )
            })
            .collect();
        format!(
            "the rate must grow from angle to angle and the largest beat the smallest by more than {Z_DIFFERENT} SE; measured steps {}. {}.",
            steps.join(", "),
            cells.join("; ")
        )
    }
}

//! Claim 4: larger bubbles round faster, in MCS (Fig. 3).

use super::{drop, g_stat, pm, rate, sci, t1, z, z_text, Claim, Ctx};
use crate::config::CavityShape;
use crate::paper::data::Group;
use crate::regime::thresholds::Z_DIFFERENT;

pub struct LargerBubblesFaster;

/// The defaults at `a` with small and with large bubbles.
fn pair<'a>(c: &Ctx<'a>, a: f64) -> (Option<&'a Group>, Option<&'a Group>) {
    let large = c.sheared(CavityShape::Ellipse, c.s.largest_ratio(), true, a);
    (c.ell(a), large)
}

/// One cell per angle, from the groups there with small and with large bubbles.
fn per_angle(c: &Ctx, cell: impl Fn(f64, Option<&Group>, Option<&Group>) -> String) -> Vec<String> {
    c.s.angles
        .iter()
        .map(|&a| {
            let (small, large) = pair(c, a);
            cell(a, small, large)
        })
        .collect()
}

impl Claim for LargerBubblesFaster {
    fn id(&self) -> &'static str {
        "4"
    }
    fn statement(&self) -> String {
        "larger bubbles round faster, in MCS (Fig. 3)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let s = c.s;
        let cells = per_angle(c, |a, small, large| {
            let (small, large) = (g_stat(small, rate), g_stat(large, rate));
            format!(
                "{a}°: {} sites {} vs {} sites {} (z = {})",
                s.area_small,
                sci(small),
                s.area_large,
                sci(large),
                z_text(z(large, small))
            )
        });
        format!(
            "rates /MCS: {} (rule: larger bubbles faster by > {Z_DIFFERENT} SE at every angle)",
            cells.join("; ")
        )
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        super::every(c.s.angles.iter().map(|&a| {
            let (small, large) = pair(c, a);
            z(g_stat(large, rate), g_stat(small, rate)).map(|v| v > Z_DIFFERENT)
        }))
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        let s = c.s;
        let cells = per_angle(c, |a, small, large| {
            format!(
                "{a}°: ln e drop {} sites {} vs {} sites {}; T1 pairs per sub-step {} vs {}",
                s.area_small,
                pm(g_stat(small, drop), 3),
                s.area_large,
                pm(g_stat(large, drop), 3),
                pm(g_stat(small, t1), 1),
                pm(g_stat(large, t1), 1)
            )
        });
        let fewer = s.angles.iter().all(|&a| {
            let (small, large) = pair(c, a);
            match (g_stat(small, t1), g_stat(large, t1)) {
                (Some(x), Some(y)) => y.mean < x.mean,
                _ => false,
            }
        });
        format!(
            "{}. {}.",
            if fewer {
                "at every angle the larger bubbles rearrange less (fewer T1 pairs per sub-step), and their cavity rounds no faster"
            } else {
                "the T1 counts do not order with bubble size at every angle"
            },
            cells.join("; ")
        )
    }
}

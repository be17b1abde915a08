//! Claim 9: bubbles stay whole, areas near target (a requirement of the model).

use super::{pm, Claim, Ctx};
use crate::experiment::Summary;
use crate::sweep::GroupStats;

pub struct BubblesWhole;

/// Every complete run's summary.
fn runs<'a>(c: &Ctx<'a>) -> Vec<&'a Summary> {
    c.groups
        .iter()
        .flat_map(|g| g.runs.iter().map(|r| &r.summary))
        .collect()
}

fn fragmented_runs(runs: &[&Summary]) -> usize {
    runs.iter()
        .filter(|r| r.bubbles_fragmented_final > 0)
        .count()
}

impl Claim for BubblesWhole {
    fn id(&self) -> &'static str {
        "9"
    }
    fn statement(&self) -> String {
        "bubbles stay whole, areas near target (model requirement)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let s = c.s;
        let runs = runs(c);
        let frag = runs
            .iter()
            .map(|r| r.bubbles_fragmented_final)
            .max()
            .unwrap_or(0);
        let areas = GroupStats::of(c.groups.iter().flat_map(|g| {
            let target = f64::from(if g.point.large_bubbles {
                s.area_large
            } else {
                s.area_small
            });
            g.runs
                .iter()
                .map(move |r| r.summary.analysis.mean_bubble_area_final / target)
        }));
        format!("{} runs; runs ending with a fragmented bubble: {}, at most {frag} bubble(s); mean bubble area / target area at the end {}", runs.len(), fragmented_runs(&runs), pm(areas, 3))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        // At most one run in 20 may end with a fragmented bubble.
        let runs = runs(c);
        Some(fragmented_runs(&runs) * 20 <= runs.len())
    }
}

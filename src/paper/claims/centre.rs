//! Claims 7a and 7b: the smaller the cavity, the more its centre of mass moves (Fig. 6); no
//! significant diffusion of the cavity, at any size or angle (Figs. 7, 8).

use super::{above_zero, g_stat, msd_slope, pm, sci, z, z_text, Claim, Ctx};
use crate::paper::data::Group;
use crate::regime::thresholds::Z_DIFFERENT;
use crate::sweep::GroupStats;

/// 7a: the smaller the cavity, the more its centre of mass moves.
pub struct SmallerWanders;

/// 7b: no significant diffusion of the cavity.
pub struct NoDiffusion;

/// The largest (R_CM − R₀)² along the run, of each cavity size, smallest first.
fn wander(c: &Ctx) -> [Option<GroupStats>; 4] {
    c.s.ratios.map(|r| {
        g_stat(c.size(r, false), |x| {
            x.analysis.msd.map(|m| m.max_squared_displacement)
        })
    })
}

/// The measured reason shared by 7a and 7b: each size's displacement and slope.
fn diagnosis(c: &Ctx) -> String {
    let s = c.s;
    let cells: Vec<String> = s
        .ratios
        .iter()
        .zip(wander(c))
        .map(|(&r, m)| {
            let g = c.size(r, false);
            format!(
                "ratio {r}: {} runs, largest (R_CM − R₀)² {}, slope {} sites²/MCS",
                g.map_or(0, |g| g.runs.len()),
                pm(m, 1),
                sci(g_stat(g, msd_slope))
            )
        })
        .collect();
    let sig: Vec<String> = s
        .ratios
        .iter()
        .filter(|&&r| g_stat(c.size(r, false), msd_slope).is_some_and(|d| above_zero(&d)))
        .map(|r| format!("ratio {r}"))
        .collect();
    format!(
        "runs whose cavity vanished are left out; the slope of (R_CM − R₀)² is above 0 by more than {Z_DIFFERENT} SE at {} (at 9°). {}.",
        super::listed(&sig, "no size"),
        cells.join("; ")
    )
}

impl SmallerWanders {
    /// The smallest cavity's against the largest's.
    fn z(&self, c: &Ctx) -> Option<f64> {
        let [smallest, .., largest] = wander(c);
        z(smallest, largest)
    }
}

impl Claim for SmallerWanders {
    fn id(&self) -> &'static str {
        "7a"
    }
    fn statement(&self) -> String {
        "the smaller the cavity, the more its centre of mass moves (Fig. 6)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let s = c.s;
        let cells: Vec<String> = s
            .ratios
            .iter()
            .zip(wander(c))
            .map(|(r, m)| format!("ratio {r}: {}", pm(m, 1)))
            .collect();
        format!(
            "largest (R_CM − R₀)² along the run, sites²: {}; z(ratio {} vs {}) = {}",
            cells.join("; "),
            s.smallest_ratio(),
            s.largest_ratio(),
            z_text(self.z(c))
        )
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        self.z(c).map(|v| v > Z_DIFFERENT)
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        diagnosis(c)
    }
}

impl NoDiffusion {
    /// Every size at the smallest angle, then the largest cavity at the other angles, with
    /// the slope of (R_CM − R₀)² of each.
    fn slopes<'a>(&self, c: &Ctx<'a>) -> Vec<(String, Option<GroupStats>)> {
        let s = c.s;
        let [a0, a1, a2] = s.angles;
        let mut groups: Vec<(String, Option<&'a Group>)> = s
            .ratios
            .iter()
            .map(|&r| (format!("ratio {r}, {a0}°"), c.size(r, false)))
            .collect();
        groups.extend(
            [a1, a2]
                .iter()
                .map(|&a| (format!("ratio {}, {a}°", s.largest_ratio()), c.ell(a))),
        );
        groups
            .into_iter()
            .map(|(label, g)| (label, g_stat(g, msd_slope)))
            .collect()
    }
}

impl Claim for NoDiffusion {
    fn id(&self) -> &'static str {
        "7b"
    }
    fn statement(&self) -> String {
        "no significant diffusion of the cavity, at any size or angle (Figs. 7, 8)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let cells: Vec<String> = self
            .slopes(c)
            .into_iter()
            .map(|(label, d)| {
                let sig = d.is_some_and(|d| above_zero(&d));
                format!(
                    "{label}: {} sites²/MCS{}",
                    sci(d),
                    if sig { " (significant)" } else { "" }
                )
            })
            .collect();
        format!(
            "slope of (R_CM − R₀)² against MCS: {} (rule: no slope above 0 by > {Z_DIFFERENT} SE)",
            cells.join("; ")
        )
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        super::every(
            self.slopes(c)
                .into_iter()
                .map(|(_, d)| d.map(|d| !above_zero(&d))),
        )
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        diagnosis(c)
    }
}
